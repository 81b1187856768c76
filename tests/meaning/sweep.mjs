// The inventory sweep through /synthesize: every palm x fingers pair at a
// neutral site (chest centre, no contact; pairs with the palm facing along
// the fingers are refused by the notation and left out), every level x side
// x contact with a flat hand, every movement direction and path, the arcs
// and waves sent other ways and the circles drawn as ellipses.
const FLAT = 'flat';
const PARALLEL = { up: 'down', down: 'up', left: 'right', right: 'left', self: 'away', away: 'self' };

export function sweepCases(inventory) {
  const ids = (set) => inventory.sets[set].map((x) => x.id);
  const cases = [];
  const one = (hand, extra = {}) => ({ hands: 1, phases: [{ dominant: hand, ...extra }] });
  for (const palm of ids('palm_orientations')) {
    for (const fingers of ids('finger_directions')) {
      if (fingers === palm || PARALLEL[palm] === fingers) continue;
      cases.push({ name: `sweep palm=${palm} fingers=${fingers}`, description: one({ handshape: FLAT, palm, fingers, location: { level: 'chest', side: 'centre', contact: false } }) });
    }
  }
  for (const level of ids('location_levels')) {
    for (const side of ids('location_sides')) {
      for (const contact of [false, true]) {
        // A flat hand, palm to the body, held as the lexicon holds it
        // there: fingers across the body at the trunk (МІЙ, ЛЮБИТИ on the
        // chest), down at the thigh, up elsewhere. Fingers up with the palm
        // on the chest or waist would need the wrist bent past its range;
        // that orientation is swept at the chest by the pairs above.
        const fingers = { chest: 'left', waist: 'left', below_waist: 'down' }[level] ?? 'up';
        cases.push({
          name: `sweep ${level} ${side}${contact ? ' contact' : ''}`,
          // Contact above the head is refused by the notation.
          mayRefuse: contact && level === 'above_head',
          description: one({ handshape: FLAT, palm: 'self', fingers, location: { level, side, contact } }),
        });
      }
    }
  }
  const at = { handshape: FLAT, palm: 'down', fingers: 'away', location: { level: 'chest', side: 'right', contact: false } };
  for (const m of inventory.sets.movement_directions) {
    const two = m.hands === 2;
    cases.push({
      name: `sweep movement ${m.id}`,
      description: { hands: two ? 2 : 1, phases: [{ dominant: at, movement: { direction: m.id, size: 0.15 } }] },
    });
  }
  for (const p of inventory.sets.movement_paths) {
    cases.push({ name: `sweep path ${p.id}`, description: one(at, { movement: { path: p.id, size: 0.15 } }) });
  }
  // arcs and waves sent other ways: up, down, away and two diagonals, each
  // across the arc's bulge
  const along = { semicircle_up: 'up down', semicircle_down: 'up down', semicircle_left: 'left right',
    semicircle_right: 'left right', wave_shallow: '', wave_deep: '', zigzag: '' };
  for (const [path, bulge] of Object.entries(along)) {
    for (const travel of ['up', 'down', 'away', 'up_left', 'down_away']) {
      if (bulge.split(' ').includes(travel)) continue;
      cases.push({ name: `sweep path ${path} travel ${travel}`, description: one(at, { movement: { path, travel, size: 0.15 } }) });
    }
  }
  // circles drawn as ellipses, along each of the four axes of each plane
  const axes = { circle_cw: ['left', 'up', 'up_left', 'up_right'], circle_horizontal_cw: ['left', 'away', 'away_left', 'away_right'],
    circle_forward: ['away', 'up', 'up_away', 'up_self'] };
  for (const [path, list] of Object.entries(axes)) {
    for (const ellipse of list) {
      cases.push({ name: `sweep path ${path} ellipse ${ellipse}`, description: one(at, { movement: { path, ellipse, size: 0.15 } }) });
    }
  }
  return cases;
}
