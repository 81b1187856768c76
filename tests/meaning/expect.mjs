// What a description asks for, read from schema/NOTATION.md and the
// inventory's words: per phase and hand, the handshape's finger states and
// thumb, the palm and finger directions (lists of acceptable ids), the
// location and the movement. The dominant hand is the right one.

export const DIRS = {
  up: [0, 1, 0], down: [0, -1, 0], self: [0, 0, -1], away: [0, 0, 1], left: [1, 0, 0], right: [-1, 0, 0],
};
const MIRROR = {
  left: 'right', right: 'left', up_left: 'up_right', up_right: 'up_left',
  down_left: 'down_right', down_right: 'down_left',
};
export const mirrorId = (id) => MIRROR[id] ?? id;

// Palm relations set both palms: [dominant (right), other (left)] lists.
const PALM_RELATIONS = {
  facing_horizontal: [['left'], ['right']],
  up_down_stacked: [['up', 'down'], ['up', 'down']],
  facing_vertical_pads: [['left'], ['right']],
  up_backs_touching: [['up'], ['up']],
  both_self_apart: [['self'], ['self']],
  facing_touching: [['left'], ['right']],
  up_down_touching: [['down'], ['up']],
  down_index_sides: [['down'], ['down']],
  away_index_sides: [['away'], ['away']],
};
// Finger relations: towards each other (the right hand's fingers to the
// left), vertically towards each other (one down, one up), or outwards.
const FINGER_RELATIONS = {
  towards_horizontal_touching: [['left'], ['right']],
  towards_horizontal_apart: [['left'], ['right']],
  towards_vertical_apart: [['up', 'down'], ['up', 'down']],
  towards_vertical_touching: [['up', 'down'], ['up', 'down']],
  opposite_horizontal_touching: [['right'], ['left']],
  opposite_horizontal_apart: [['right'], ['left']],
};

// Whether a phase's relations say the two hands touch (true), are apart
// (false) or say nothing (null); from the inventory's words.
const TOUCHING = new Set(['facing_vertical_pads', 'up_backs_touching', 'facing_touching', 'up_down_touching',
  'down_index_sides', 'away_index_sides', 'towards_horizontal_touching', 'towards_vertical_touching',
  'opposite_horizontal_touching']);
const APART = new Set(['facing_horizontal', 'up_down_stacked', 'both_self_apart', 'towards_horizontal_apart',
  'towards_vertical_apart', 'opposite_horizontal_apart']);
function handsTouch(ph) {
  const ids = [ph.relation, ph.finger_relation].filter(Boolean);
  if (ids.some((id) => TOUCHING.has(id))) return true;
  if (ids.some((id) => APART.has(id))) return false;
  return null;
}

// The finger states and thumb of a handshape (an inventory id or an
// explicit shape; fingers left out are pressed, the thumb is side).
export function resolveHandshape(hs, handshapes) {
  const def = typeof hs === 'string' ? handshapes.get(hs) : hs;
  if (!def) throw new Error(`unknown handshape ${hs}`);
  const fingers = {};
  for (const f of ['index', 'middle', 'ring', 'little']) fingers[f] = def.fingers?.[f] ?? 'pressed';
  return { id: typeof hs === 'string' ? hs : 'explicit', fingers, thumb: def.thumb ?? 'side', mutual: def.mutual };
}

function mirrorHand(h) {
  return {
    ...h,
    palm: mirrorId(h.palm),
    fingers: mirrorId(h.fingers),
    location: h.location && { ...h.location, side: mirrorId(h.location.side) },
  };
}

// Per phase: { hands: [{ bones: 'right'|'left', role, shape, palm: [ids],
// fingers: [ids], location, distance }], movement, wristMove }.
export function expectations(desc, handshapes) {
  const two = (desc.hands ?? 1) === 2;
  let lastShape = null;
  return desc.phases.map((ph) => {
    const dom = ph.dominant;
    const hands = [];
    const roles = two ? [['dominant', dom, 'right'], ['other', ph.other ?? mirrorHand(dom), 'left']] : [['dominant', dom, 'right']];
    roles.forEach(([role, h, bones], k) => {
      const shape = resolveHandshape(h.handshape ?? lastShape?.[k], handshapes);
      let palm = [h.palm];
      let fingers = [h.fingers];
      if (ph.relation && PALM_RELATIONS[ph.relation]) palm = PALM_RELATIONS[ph.relation][k];
      if (ph.finger_relation && FINGER_RELATIONS[ph.finger_relation]) fingers = FINGER_RELATIONS[ph.finger_relation][k];
      hands.push({ role, bones, shape, shapeId: h.handshape, palm, fingers, location: h.location, distance: h.distance });
    });
    lastShape = hands.map((h) => h.shapeId);
    return { hands, movement: ph.movement, wristMove: ph.movement?.wrist, touch: handsTouch(ph), face: ph.face, head: ph.head };
  });
}
