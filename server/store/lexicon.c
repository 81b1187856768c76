/* lexicon: the dictionary's answers kept per generation (see lexicon.h).
 *
 * One mutex guards a chained hash table of answers, the missing ones too
 * (most phrases a text tries are no entry). Bounded: past LEXICON_MAX
 * answers it starts again empty, which a dictionary of a few thousand
 * words and letters does not reach. */
#include "store/lexicon.h"

#include <errno.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#define LEXICON_BUCKETS 4096
#define LEXICON_MAX 65536

/* What is asked: a word, a letter, a phrase's first word, a sign by id,
 * the posture. */
enum ask { ASK_WORD, ASK_LETTER, ASK_HEAD, ASK_SIGN, ASK_POSTURE };

struct answer {
    struct answer *next;
    uint64_t hash;
    enum ask ask;
    int64_t id;      /* asked: the sign (ASK_SIGN), else 0 */
    int64_t found;   /* the sign found (not ASK_SIGN) */
    int rc;          /* 0 or -ENOENT */
    struct store_sign sign; /* ASK_SIGN: its names */
    char text[];     /* ASK_WORD, ASK_LETTER: the folded word */
};

struct lexicon {
    pthread_mutex_t lock;
    unsigned gen;
    size_t n;
    struct answer *buckets[LEXICON_BUCKETS];
};

int lexicon_new(struct lexicon **out)
{
    struct lexicon *lx = calloc(1, sizeof(*lx));

    if (!lx)
        return -ENOMEM;
    if (pthread_mutex_init(&lx->lock, NULL) != 0) {
        free(lx);
        return -ENOMEM;
    }
    *out = lx;
    return 0;
}

/* Forgets every answer. Called with the lock held. */
static void forget(struct lexicon *lx)
{
    for (size_t i = 0; i < LEXICON_BUCKETS; i++) {
        while (lx->buckets[i]) {
            struct answer *a = lx->buckets[i];

            lx->buckets[i] = a->next;
            free(a);
        }
    }
    lx->n = 0;
}

void lexicon_free(struct lexicon *lx)
{
    if (!lx)
        return;
    forget(lx);
    pthread_mutex_destroy(&lx->lock);
    free(lx);
}

/* FNV-1a of the question. */
static uint64_t hash_of(enum ask ask, int64_t id, const char *text)
{
    uint64_t h = 1469598103934665603ull ^ (uint64_t)ask;

    h = (h ^ (uint64_t)id) * 1099511628211ull;
    for (const unsigned char *p = (const unsigned char *)text; *p; p++)
        h = (h ^ *p) * 1099511628211ull;
    return h;
}

/* The kept answer to the question, or NULL. Called with the lock held. */
static const struct answer *find(const struct lexicon *lx, uint64_t h, enum ask ask, int64_t id,
                                 const char *text)
{
    const struct answer *a = lx->buckets[h % LEXICON_BUCKETS];

    while (a && (a->hash != h || a->ask != ask || a->id != id || strcmp(a->text, text) != 0))
        a = a->next;
    return a;
}

/* The names of a sign, from the store. */
static int read_sign(struct store *st, int64_t id, struct store_sign *out)
{
    struct store_sign full;
    int rc = store_sign_get(st, id, &full);

    memset(out, 0, sizeof(*out));
    if (rc < 0)
        return rc;
    out->id = full.id;
    memcpy(out->gloss, full.gloss, sizeof(out->gloss));
    memcpy(out->kind, full.kind, sizeof(out->kind));
    out->verified = full.verified;
    out->demo = full.demo;
    out->revision = full.revision;
    store_sign_clear(&full);
    return 0;
}

/* Asks the store; only a found or a missing answer is worth keeping. */
static int ask_store(struct store *st, enum ask ask, int64_t id, const char *text, int64_t *found,
                     struct store_sign *sign)
{
    switch (ask) {
    case ASK_SIGN:
        return read_sign(st, id, sign);
    case ASK_POSTURE:
        return store_posture_id(st, found);
    case ASK_HEAD:
        return store_phrase_head(st, text, found);
    default:
        return store_word_sign(st, text, ask == ASK_LETTER, found);
    }
}

/* The answer to a question, kept or asked of the store and then kept.
 * *found (the others) or *sign (ASK_SIGN) get it. */
static int answer(struct lexicon *lx, struct store *st, unsigned gen, enum ask ask, int64_t id,
                  const char *text, int64_t *found, struct store_sign *sign)
{
    uint64_t h = hash_of(ask, id, text);
    size_t tlen = strlen(text) + 1;
    const struct answer *a;
    struct answer *kept;
    int rc;

    if (!lx)
        return ask_store(st, ask, id, text, found, sign);
    pthread_mutex_lock(&lx->lock);
    if (lx->gen != gen) {
        forget(lx);
        lx->gen = gen;
    }
    a = find(lx, h, ask, id, text);
    if (a) {
        rc = a->rc;
        if (ask == ASK_SIGN)
            *sign = a->sign;
        else
            *found = a->found;
        pthread_mutex_unlock(&lx->lock);
        return rc;
    }
    pthread_mutex_unlock(&lx->lock);
    rc = ask_store(st, ask, id, text, found, sign);
    if (rc < 0 && rc != -ENOENT)
        return rc;
    kept = calloc(1, sizeof(*kept) + tlen);
    if (!kept)
        return rc;
    *kept = (struct answer){.hash = h, .ask = ask, .id = id, .rc = rc,
                            .found = ask != ASK_SIGN && rc == 0 ? *found : 0};
    if (ask == ASK_SIGN)
        kept->sign = *sign;
    memcpy(kept->text, text, tlen);
    pthread_mutex_lock(&lx->lock);
    /* Kept only under the generation it was asked in, once. */
    if (lx->gen != gen || find(lx, h, ask, id, text)) {
        free(kept);
        kept = NULL;
    } else if (lx->n == LEXICON_MAX) {
        forget(lx);
    }
    if (kept) {
        kept->next = lx->buckets[h % LEXICON_BUCKETS];
        lx->buckets[h % LEXICON_BUCKETS] = kept;
        lx->n++;
    }
    pthread_mutex_unlock(&lx->lock);
    return rc;
}

int lexicon_word(struct lexicon *lx, struct store *st, unsigned gen, const char *folded, int letter,
                 int64_t *id)
{
    return answer(lx, st, gen, letter ? ASK_LETTER : ASK_WORD, 0, folded, id, NULL);
}

int lexicon_phrase_head(struct lexicon *lx, struct store *st, unsigned gen, const char *word)
{
    int64_t id;

    return answer(lx, st, gen, ASK_HEAD, 0, word, &id, NULL);
}

int lexicon_sign(struct lexicon *lx, struct store *st, unsigned gen, int64_t id,
                 struct store_sign *out)
{
    return answer(lx, st, gen, ASK_SIGN, id, "", NULL, out);
}

int lexicon_posture(struct lexicon *lx, struct store *st, unsigned gen, struct store_sign *out)
{
    int64_t id;
    int rc = answer(lx, st, gen, ASK_POSTURE, 0, "", &id, NULL);

    return rc < 0 ? rc : lexicon_sign(lx, st, gen, id, out);
}
