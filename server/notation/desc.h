/* desc: the formal description of a sign (schema/NOTATION.md) parsed from
 * JSON and validated against the inventory, with errors that name the
 * offending field's path, e.g. "phases[1].dominant.location.level". */
#ifndef ZHEST_DESC_H
#define ZHEST_DESC_H

#include <stddef.h>

#include <jansson.h>

#include "notation/handshape.h"
#include "notation/inv.h"
#include "notation/phon.h"

#define DESC_MAX_PHASES 8
#define DESC_FIELD_MAX 128
#define DESC_MESSAGE_MAX 256

/* A movement: a direction or a path (engine/movement.h makes it a
 * trajectory). */
struct desc_movement {
    int direction; /* enum phon_move, or -1 */
    int path;      /* enum phon_path, or -1 */
    float size;    /* metres: the distance of a direction, the diameter of a circle, ... */
    int repeat;    /* 1..6 */
    int speed;     /* enum phon_speed */
    int start;     /* a circle's starting point: 1 + the enum phon_move seen from its centre;
                    * 0 (as zeroed structs have it): the path's own start */
    int travel;    /* the way an arc or a wave travels: 1 + enum phon_move; 0: its own (left) */
    int ellipse;   /* a circle drawn as an ellipse: 1 + the enum phon_move its long axis goes
                    * (the size), the short one half as long; 0: a circle */
    int repetition; /* how repetitions follow each other: enum desc_repetition */
    int amplitude;  /* enum desc_amplitude: steady, or growing or shrinking over the movement */
    int manner;     /* enum desc_manner: plain, tense or halting */
};

/* Repetitions from the start (the hand goes back to it between them), each
 * from where the last ended, or each the last one backwards. */
enum desc_repetition { DESC_REPEAT_FROM_START, DESC_REPEAT_CONTINUE, DESC_REPEAT_REVERSE, DESC_REPEAT_N };
enum desc_amplitude { DESC_AMP_STEADY, DESC_AMP_INCREASING, DESC_AMP_DECREASING, DESC_AMP_N };
/* Tense: slower, held before and after each stroke; halting: at speed up
 * to its end, then stopped dead and held (HamNoSys hamtense, hamhalt). */
enum desc_manner { DESC_MANNER_PLAIN, DESC_MANNER_TENSE, DESC_MANNER_HALT, DESC_MANNER_N };

struct desc_hand {
    struct handshape shape;
    int palm;     /* enum phon_palm */
    int fingers;  /* enum phon_direction */
    int level;    /* enum phon_level */
    int side;     /* enum phon_side, the signer's own */
    int contact;
    float distance; /* metres in front of the body without contact; 0: default */
};

struct desc_phase {
    struct desc_hand hand[2]; /* [0] the dominant hand, [1] the other */
    int other_given;          /* 0: hand[1] is the mirror image of hand[0] */
    int relation;             /* enum phon_palm_relation, or -1 */
    int finger_relation;      /* enum phon_direction_relation, or -1 */
    int has_movement;
    struct desc_movement movement; /* direction or path */
    int wrist;                /* enum phon_wrist instead of a movement, or -1 */
    int brows, eyes, mouth;   /* face segments (enum phon_brows, ...), or -1 */
    int head;                 /* enum phon_head */
    float hold;               /* seconds */
};

struct desc {
    int hands;    /* 1 or 2 */
    int symmetry; /* enum phon_symmetry */
    int nphases;
    struct desc_phase phase[DESC_MAX_PHASES];
};

struct desc_error {
    char field[DESC_FIELD_MAX];
    char message[DESC_MESSAGE_MAX];
};

/* Parses and checks description j. On failure err names the field and
 * says what is wrong. Returns 0 or -EINVAL. */
int desc_parse(const json_t *j, const struct inventory *inv, struct desc *d,
               struct desc_error *err);

/* Fills err (printf-style message). Returns -EINVAL, for `return
 * desc_fail(...)`. */
int desc_fail(struct desc_error *err, const char *field, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

#endif
