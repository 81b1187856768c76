/* phon: the formal inventory of paper §4 as C enums, and the stable string
 * ids that the notation, the seed data and GET /api/v1/inventory share.
 * The labels (uk, en) and per-member data (finger angles, handshape
 * definitions) live in schema/seed/inventory.json; a unit test checks
 * that the file and these tables list the same ids. */
#ifndef ZHEST_PHON_H
#define ZHEST_PHON_H

#include <stddef.h>

#include <cglm/cglm.h>

enum phon_set {
    PHON_FINGER,           /* thumb, index, middle, ring, little */
    PHON_FINGER_STATE,     /* paper: five finger states */
    PHON_MUTUAL,           /* mutual position of fingers and palm */
    PHON_THUMB,            /* where the thumb is (zhest's refinement of the thumb's state) */
    PHON_PALM,             /* palm orientation, one hand */
    PHON_PALM_RELATION,    /* palm orientation, two-handed relations */
    PHON_DIRECTION,        /* finger direction, one hand */
    PHON_DIRECTION_RELATION, /* finger direction, two-handed relations */
    PHON_LEVEL,            /* location: horizontal levels */
    PHON_SIDE,             /* location: left, centre, right */
    PHON_MOVE,             /* movement directions */
    PHON_PATH,             /* movement paths */
    PHON_SPEED,            /* movement speeds */
    PHON_WRIST,            /* wrist-only movements */
    PHON_SYMMETRY,         /* two-handed movement: mirror, parallel, alternate */
    PHON_BROWS,            /* face segments */
    PHON_EYES,
    PHON_MOUTH,
    PHON_HEAD,             /* head movements */
    PHON_NSETS
};

enum phon_finger { FINGER_THUMB, FINGER_INDEX, FINGER_MIDDLE, FINGER_RING, FINGER_LITTLE, FINGER_N };

enum phon_finger_state {
    FSTATE_STRAIGHT,            /* випрямлений */
    FSTATE_STRAIGHT_HORIZONTAL, /* випрямлений в горизонтальному положенні: bent at the knuckle only */
    FSTATE_BENT,                /* зігнутий: hooked */
    FSTATE_HALF_BENT,           /* напівзігнутий: rounded */
    FSTATE_PRESSED,             /* притиснутий до долоні чи інших пальців */
    FSTATE_DOUBLE_BENT,         /* двічі зігнутий: at the knuckle and the middle joint (hamdoublebent) */
    FSTATE_DOUBLE_HOOKED,       /* двічі загнутий: hooked tight at both end joints (hamdoublehooked) */
    FSTATE_N
};

enum phon_mutual {
    MUTUAL_SPREAD,       /* розведені */
    MUTUAL_TOGETHER,     /* зведені (стиснуті) */
    MUTUAL_STACKED,      /* лежать один на одному (crossed, as in Я) */
    MUTUAL_PADS,         /* притиснені подушечками (tips gathered at the thumb) */
    MUTUAL_PRESSED_OVER, /* притиснені один поверх іншого (інших) */
    MUTUAL_N
};

enum phon_thumb {
    THUMB_SIDE,          /* straight along the side of the index finger (А, В) */
    THUMB_OUT,           /* straight, out to the side (Г, У, L) */
    THUMB_ACROSS,        /* across the folded fingers (fist) */
    THUMB_HOLDS,         /* holding down the folded fingers' tips (Б, Д, И, К) */
    THUMB_TOUCH_INDEX,   /* tip to the index fingertip (О, Ч, pinch) */
    THUMB_TOUCH_MIDDLE,  /* tip to the middle fingertip (Р, Ж) */
    THUMB_TOUCH_RING,    /* tip to the ring fingertip (Н) */
    THUMB_TOUCH_LITTLE,  /* tip to the little fingertip */
    THUMB_OPPOSED,       /* opposite the fingers, not touching (С, open pinch) */
    THUMB_N
};

enum phon_palm { PALM_DOWN, PALM_UP, PALM_SELF, PALM_AWAY, PALM_LEFT, PALM_RIGHT, PALM_N };

enum phon_palm_relation {
    PREL_FACING_HORIZONTAL,     /* одна до одної горизонтально */
    PREL_UP_DOWN_STACKED,       /* одна вверх, інша вниз, одна над іншою */
    PREL_FACING_VERTICAL_PADS,  /* одна до іншої вертикально, торкаючись подушечками */
    PREL_UP_BACKS_TOUCHING,     /* вверх, торкаючись тильною та внутрішньою сторонами */
    PREL_BOTH_SELF_APART,       /* дві долоні до себе, не торкаючись */
    PREL_FACING_TOUCHING,       /* одна до одної з торканням */
    PREL_UP_DOWN_TOUCHING,      /* одна вверх, інша вниз, торкаючись */
    PREL_DOWN_INDEX_SIDES,      /* обидві вниз з торканням сторонами вказівних */
    PREL_AWAY_INDEX_SIDES,      /* обидві від себе з торканням сторонами вказівних */
    PREL_N
};

enum phon_direction { DIR_DOWN, DIR_UP, DIR_AWAY, DIR_SELF, DIR_LEFT, DIR_RIGHT, DIR_N };

enum phon_direction_relation {
    DREL_TOWARDS_H_TOUCHING,    /* горизонтально, назустріч з торканням */
    DREL_TOWARDS_H_APART,       /* горизонтально, назустріч без торкання */
    DREL_TOWARDS_V_APART,       /* вертикально, назустріч без торкання */
    DREL_TOWARDS_V_TOUCHING,    /* вертикально, назустріч з торканням */
    DREL_OPPOSITE_H_TOUCHING,   /* горизонтально, в протилежні сторони з торканням */
    DREL_OPPOSITE_H_APART,      /* горизонтально, в протилежні сторони без торкання */
    DREL_N
};

enum phon_level {
    LEVEL_ABOVE_HEAD, LEVEL_FOREHEAD, LEVEL_BROWS, LEVEL_EYES_EARS, LEVEL_CHEEKS, LEVEL_MOUTH,
    LEVEL_CHIN, LEVEL_UNDER_CHIN, LEVEL_NECK_SHOULDERS, LEVEL_CHEST, LEVEL_WAIST, LEVEL_BELOW_WAIST,
    LEVEL_N
};

enum phon_side { SIDE_LEFT, SIDE_CENTRE, SIDE_RIGHT, SIDE_N };

enum phon_move {
    MOVE_LEFT, MOVE_RIGHT, MOVE_UP, MOVE_DOWN, MOVE_UP_LEFT, MOVE_UP_RIGHT, MOVE_DOWN_RIGHT,
    MOVE_DOWN_LEFT, MOVE_TOGETHER_H, MOVE_APART_H, MOVE_TOGETHER_V, MOVE_APART_V,
    MOVE_ALTERNATE_UP_DOWN, MOVE_SELF, MOVE_AWAY,
    /* the diagonals out of the frontal plane (HamNoSys ol, or, il, ir, uo, ui, do, di) */
    MOVE_AWAY_LEFT, MOVE_AWAY_RIGHT, MOVE_SELF_LEFT, MOVE_SELF_RIGHT, MOVE_UP_AWAY, MOVE_UP_SELF,
    MOVE_DOWN_AWAY, MOVE_DOWN_SELF, MOVE_N
};

enum phon_path {
    PATH_SEMICIRCLE_DOWN, PATH_SEMICIRCLE_UP, PATH_SEMICIRCLE_AWAY, PATH_SEMICIRCLE_SELF,
    PATH_CIRCLE_CW, PATH_CIRCLE_CCW, PATH_RHOMBUS, PATH_WAVE_SHALLOW, PATH_WAVE_DEEP, PATH_CURVE,
    PATH_STEPPED,
    PATH_CIRCLE_H_CW, PATH_CIRCLE_H_CCW, /* horizontal circles, as seen from above */
    PATH_CIRCLE_FORWARD, PATH_CIRCLE_BACKWARD, /* sagittal circles, by the top's way */
    PATH_SEMICIRCLE_LEFT, PATH_SEMICIRCLE_RIGHT, /* arcs bulging sideways, travelling up */
    PATH_ZIGZAG,
    PATH_N
};

enum phon_speed { SPEED_NORMAL, SPEED_FAST, SPEED_SLOW, SPEED_INTERMITTENT, SPEED_N };
/* finger play: the fingers flex and stretch in turn (HamNoSys hamfingerplay) */
enum phon_wrist { WRIST_TWIST, WRIST_NOD, WRIST_WAG, WRIST_FINGER_PLAY, WRIST_N };
enum phon_symmetry { SYM_MIRROR, SYM_PARALLEL, SYM_ALTERNATE, SYM_N };
enum phon_brows { BROWS_NEUTRAL, BROWS_RAISED, BROWS_FROWN, BROWS_N };
enum phon_eyes { EYES_OPEN, EYES_WIDE, EYES_SQUINT, EYES_CLOSED, EYES_N };
enum phon_mouth {
    MOUTH_NEUTRAL, MOUTH_SMILE, MOUTH_FROWN, MOUTH_OPEN, MOUTH_ROUND, MOUTH_PUCKER, MOUTH_PUFF,
    MOUTH_N
};
enum phon_head { HEAD_NONE, HEAD_NOD, HEAD_SHAKE, HEAD_TILT_LEFT, HEAD_TILT_RIGHT, HEAD_N };

/* The name of a set as the inventory JSON and the API call it
 * ("finger_states", "palm_orientations", ...). */
const char *phon_set_name(int set);

/* The number of members of a set, and the id of one ("straight", ...). */
int phon_count(int set);
const char *phon_id(int set, int member);

/* The member of `set` whose id is `id`, or -1. */
int phon_find(int set, const char *id);

/* The world unit vector of a palm orientation (enum phon_palm) or a finger
 * direction (enum phon_direction) for the signer: down -Y, up +Y, self -Z
 * (towards the body; the signer faces +Z), away +Z, left +X (the signer's
 * left), right -X. The two enums list these axes in different orders. An
 * id outside its enum gives the zero vector. */
void phon_palm_axis(int palm, vec3 out);
void phon_direction_axis(int dir, vec3 out);


#endif
