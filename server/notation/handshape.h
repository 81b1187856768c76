/* handshape: the paper's finger states, mutual position and thumb
 * position as joint angles of the generalised hand (reference/anatomy.md),
 * the key states that synthesis poses on any avatar. */
#ifndef ZHEST_HANDSHAPE_H
#define ZHEST_HANDSHAPE_H

#include "notation/phon.h"

/* A handshape resolved from the inventory. flex[f] is the flexion in
 * degrees of finger f's MCP, PIP and DIP (index..little; the thumb's entry
 * is unused), spread[f] the MCP abduction in degrees (positive away from
 * the middle finger). */
struct handshape {
    float flex[FINGER_N][3];
    float spread[FINGER_N];
    int mutual; /* enum phon_mutual */
    int thumb;  /* enum phon_thumb */
};

/* Fills `shape` from per-finger states (enum phon_finger_state for index..
 * little; the thumb's state is ignored, the thumb position rules it), the
 * mutual position and the thumb position, with the angles of
 * reference/anatomy.md's table. */
void handshape_make(const int state[FINGER_N], int mutual, int thumb, struct handshape *shape);

#endif
