#include "notation/phon.h"

#include <string.h>

static const char *const finger[] = {"thumb", "index", "middle", "ring", "little"};
static const char *const finger_state[] = {"straight", "straight_horizontal", "bent", "half_bent",
                                           "pressed", "double_bent", "double_hooked"};
static const char *const mutual[] = {"spread", "together", "stacked", "pads", "pressed_over"};
static const char *const thumb[] = {"side", "out", "across", "holds", "touch_index",
                                    "touch_middle", "touch_ring", "touch_little", "opposed"};
static const char *const palm[] = {"down", "up", "self", "away", "left", "right"};
static const char *const palm_relation[] = {
    "facing_horizontal", "up_down_stacked", "facing_vertical_pads", "up_backs_touching",
    "both_self_apart",   "facing_touching", "up_down_touching",     "down_index_sides",
    "away_index_sides"};
static const char *const direction[] = {"down", "up", "away", "self", "left", "right"};
static const char *const direction_relation[] = {
    "towards_horizontal_touching", "towards_horizontal_apart",  "towards_vertical_apart",
    "towards_vertical_touching",   "opposite_horizontal_touching", "opposite_horizontal_apart"};
static const char *const level[] = {"above_head", "forehead",  "brows",          "eyes_ears",
                                    "cheeks",     "mouth",     "chin",           "under_chin",
                                    "neck_shoulders", "chest", "waist",          "below_waist"};
static const char *const side[] = {"left", "centre", "right"};
static const char *const move[] = {"left",      "right",      "up",          "down",
                                   "up_left",   "up_right",   "down_right",  "down_left",
                                   "together_horizontal", "apart_horizontal", "together_vertical",
                                   "apart_vertical", "alternate_up_down", "self", "away",
                                   "away_left", "away_right", "self_left", "self_right",
                                   "up_away", "up_self", "down_away", "down_self"};
static const char *const path[] = {"semicircle_down", "semicircle_up", "semicircle_away",
                                   "semicircle_self", "circle_cw",     "circle_ccw",
                                   "rhombus",         "wave_shallow",  "wave_deep",
                                   "curve",           "stepped",       "circle_horizontal_cw",
                                   "circle_horizontal_ccw", "circle_forward", "circle_backward",
                                   "semicircle_left", "semicircle_right", "zigzag"};
static const char *const speed[] = {"normal", "fast", "slow", "intermittent"};
static const char *const wrist[] = {"twist", "nod", "wag", "finger_play"};
static const char *const symmetry[] = {"mirror", "parallel", "alternate"};
static const char *const brows[] = {"neutral", "raised", "frown"};
static const char *const eyes[] = {"open", "wide", "squint", "closed"};
static const char *const mouth[] = {"neutral", "smile", "frown", "open", "round", "pucker", "puff"};
static const char *const head[] = {"none", "nod", "shake", "tilt_left", "tilt_right"};

#define SET(name, ids) {name, ids, (int)(sizeof(ids) / sizeof(ids[0]))}

static const struct {
    const char *name;
    const char *const *ids;
    int n;
} sets[PHON_NSETS] = {
    [PHON_FINGER] = SET("fingers", finger),
    [PHON_FINGER_STATE] = SET("finger_states", finger_state),
    [PHON_MUTUAL] = SET("mutual_positions", mutual),
    [PHON_THUMB] = SET("thumb_positions", thumb),
    [PHON_PALM] = SET("palm_orientations", palm),
    [PHON_PALM_RELATION] = SET("palm_relations", palm_relation),
    [PHON_DIRECTION] = SET("finger_directions", direction),
    [PHON_DIRECTION_RELATION] = SET("finger_relations", direction_relation),
    [PHON_LEVEL] = SET("location_levels", level),
    [PHON_SIDE] = SET("location_sides", side),
    [PHON_MOVE] = SET("movement_directions", move),
    [PHON_PATH] = SET("movement_paths", path),
    [PHON_SPEED] = SET("movement_speeds", speed),
    [PHON_WRIST] = SET("wrist_movements", wrist),
    [PHON_SYMMETRY] = SET("symmetries", symmetry),
    [PHON_BROWS] = SET("brows", brows),
    [PHON_EYES] = SET("eyes", eyes),
    [PHON_MOUTH] = SET("mouth", mouth),
    [PHON_HEAD] = SET("head_movements", head),
};

const char *phon_set_name(int set)
{
    return set >= 0 && set < PHON_NSETS ? sets[set].name : NULL;
}

int phon_count(int set)
{
    return set >= 0 && set < PHON_NSETS ? sets[set].n : 0;
}

const char *phon_id(int set, int member)
{
    if (set < 0 || set >= PHON_NSETS || member < 0 || member >= sets[set].n)
        return NULL;
    return sets[set].ids[member];
}

int phon_find(int set, const char *id)
{
    if (!id || set < 0 || set >= PHON_NSETS)
        return -1;
    for (int i = 0; i < sets[set].n; i++)
        if (strcmp(sets[set].ids[i], id) == 0)
            return i;
    return -1;
}

/* The six axes in enum phon_palm's order. */
static const float palm_axes[PALM_N][3] = {
    [PALM_DOWN] = {0, -1, 0}, [PALM_UP] = {0, 1, 0},   [PALM_SELF] = {0, 0, -1},
    [PALM_AWAY] = {0, 0, 1},  [PALM_LEFT] = {1, 0, 0}, [PALM_RIGHT] = {-1, 0, 0},
};

/* enum phon_direction's members as palm ids (the same axes, reordered). */
static const int direction_palm[DIR_N] = {
    [DIR_DOWN] = PALM_DOWN, [DIR_UP] = PALM_UP,     [DIR_AWAY] = PALM_AWAY,
    [DIR_SELF] = PALM_SELF, [DIR_LEFT] = PALM_LEFT, [DIR_RIGHT] = PALM_RIGHT,
};

void phon_palm_axis(int palm, vec3 out)
{
    glm_vec3_zero(out);
    if (palm >= 0 && palm < PALM_N)
        glm_vec3_copy((float *)palm_axes[palm], out);
}

void phon_direction_axis(int dir, vec3 out)
{
    glm_vec3_zero(out);
    if (dir >= 0 && dir < DIR_N)
        phon_palm_axis(direction_palm[dir], out);
}
