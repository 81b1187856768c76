#include "model/mesh.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

int mesh_check_parts(const struct mesh *m)
{
    uint32_t next = 0;

    if (m->nparts < 0 || m->nimages < 0 || (m->nparts > 0 && !m->parts) || (m->nimages > 0 && !m->images))
        return -EINVAL;
    for (int i = 0; i < m->nparts; i++) {
        const struct mesh_part *p = &m->parts[i];

        if (p->first_tri != next || p->ntris > m->ntris - next || p->image < -1 || p->image >= m->nimages)
            return -EINVAL;
        next += p->ntris;
    }
    if (m->nparts > 0 && next != m->ntris)
        return -EINVAL;
    for (int i = 0; i < m->nimages; i++) {
        const struct mesh_image *img = &m->images[i];

        if (!img->data || img->len == 0 ||
            (strcmp(img->mime, "image/png") != 0 && strcmp(img->mime, "image/jpeg") != 0))
            return -EINVAL;
    }
    return 0;
}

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
    free(m->parts);
    for (int i = 0; i < m->nimages && m->images; i++)
        free(m->images[i].data);
    free(m->images);
    memset(m, 0, sizeof(*m));
}

