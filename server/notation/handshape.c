#include "notation/handshape.h"

#include <string.h>

/* [MCP, PIP, DIP] flexion of each finger state, degrees (anatomy.md). */
static const float state_flex[FSTATE_N][3] = {
    [FSTATE_STRAIGHT] = {0, 0, 0},
    [FSTATE_STRAIGHT_HORIZONTAL] = {88, 0, 0},
    [FSTATE_BENT] = {15, 92, 70},
    [FSTATE_HALF_BENT] = {40, 50, 22},
    [FSTATE_PRESSED] = {88, 98, 65},
    [FSTATE_DOUBLE_BENT] = {50, 90, 15},
    [FSTATE_DOUBLE_HOOKED] = {10, 100, 75},
};

/* Spread, degrees, positive away from the middle finger (for the middle
 * itself, towards the index): a fan symmetric about the hand's axis, which
 * runs between the middle and ring knuckles, 10 degrees between neighbours. */
static const float spread_deg[FINGER_N] = {0, 15, 5, 5, 15};

/* Stacked (Я): the middle finger crosses over the back of the index. The
 * index bends at the knuckle and turns towards the middle (negative spread)
 * so that it passes under; the middle turns as far as it can towards the
 * index. */
static const float stacked_spread[FINGER_N] = {0, -15, 10, 0, 0};
static const float stacked_mcp[FINGER_N] = {0, 25, 0, 0, 0};

static float mutual_spread(int mutual, int finger, int state)
{
    if (mutual == MUTUAL_SPREAD && state != FSTATE_PRESSED)
        return spread_deg[finger]; /* folded fingers lie together in the palm */
    if (mutual == MUTUAL_STACKED)
        return stacked_spread[finger];
    return 0.0f;
}

void handshape_make(const int state[FINGER_N], int mutual, int thumb, struct handshape *shape)
{
    memset(shape, 0, sizeof(*shape));
    shape->mutual = mutual;
    shape->thumb = thumb;
    for (int f = FINGER_INDEX; f < FINGER_N; f++) {
        /* An unknown state folds the finger, the notation's default. */
        int st = state[f] >= 0 && state[f] < FSTATE_N ? state[f] : FSTATE_PRESSED;

        memcpy(shape->flex[f], state_flex[st], sizeof(shape->flex[f]));
        shape->spread[f] = mutual_spread(mutual, f, st);
        if (mutual == MUTUAL_STACKED)
            shape->flex[f][0] += stacked_mcp[f];
    }
}

