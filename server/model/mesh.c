#include "model/mesh.h"

#include <stdlib.h>
#include <string.h>

void mesh_free(struct mesh *m)
{
    free(m->pos);
    free(m->nrm);
    free(m->uv);
    free(m->color);
    free(m->idx);
    free(m->joints);
    free(m->weights);
    free(m->morph_names);
    free(m->morph_pos);
    memset(m, 0, sizeof(*m));
}

