#include "notation/morph.h"

#include <errno.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hunspell/hunspell.h>

#include "notation/text.h"

struct morph {
    Hunhandle *h;
    pthread_mutex_t lock; /* Hunspell keeps state between the steps of a look-up */
};

int morph_open(const char *path, struct morph **out)
{
    char aff[4096], dic[4096];
    struct morph *m;

    if (snprintf(aff, sizeof(aff), "%s.aff", path) >= (int)sizeof(aff) ||
        snprintf(dic, sizeof(dic), "%s.dic", path) >= (int)sizeof(dic))
        return -ENAMETOOLONG;
    /* Hunspell_create makes an empty speller from missing files. */
    if (access(aff, R_OK) != 0 || access(dic, R_OK) != 0)
        return -ENOENT;
    m = calloc(1, sizeof(*m));
    if (!m)
        return -ENOMEM;
    m->h = Hunspell_create(aff, dic);
    if (!m->h) {
        free(m);
        return -ENOMEM;
    }
    /* Words go in and lemmas come out in the dictionary's SET encoding. */
    if (strcmp(Hunspell_get_dic_encoding(m->h), "UTF-8") != 0) {
        Hunspell_destroy(m->h);
        free(m);
        return -ENOTSUP;
    }
    pthread_mutex_init(&m->lock, NULL);
    *out = m;
    return 0;
}

void morph_free(struct morph *m)
{
    if (!m)
        return;
    Hunspell_destroy(m->h);
    pthread_mutex_destroy(&m->lock);
    free(m);
}

int morph_lemmas(struct morph *m, const char *word, char (*out)[MORPH_WORD_MAX], int *n)
{
    char folded[MORPH_WORD_MAX], **list = NULL;
    int count;

    *n = 0;
    if (!m || text_fold(word, folded, sizeof(folded)) < 0)
        return 0;
    pthread_mutex_lock(&m->lock);
    count = Hunspell_stem(m->h, &list, word);
    for (int i = 0; i < count && *n < MORPH_LEMMAS_MAX; i++) {
        int k = 0;

        if (text_fold(list[i], out[*n], MORPH_WORD_MAX) < 0 || strcmp(out[*n], folded) == 0)
            continue;
        while (k < *n && strcmp(out[k], out[*n]) != 0)
            k++;
        if (k == *n)
            (*n)++;
    }
    Hunspell_free_list(m->h, &list, count);
    pthread_mutex_unlock(&m->lock);
    return 0;
}
