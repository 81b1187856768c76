// Measures of one hand in a posed skeleton, from forward kinematics alone:
// palm normal, finger and hand-axis directions, per-finger flexion, the
// thumb's place, the wrist's bend. Conventions (DESIGN.md §2): at rest the
// palms face down (-Y), the right arm lies along -X and the left along +X,
// the thumb is on the +Z side of either hand.
import { add, angleDeg, apply, dot, mul, norm, sub, transpose, len } from './kin.mjs';

export const FINGERS = ['index', 'middle', 'ring', 'little'];
const cap = (s) => s[0].toUpperCase() + s.slice(1);

// Index of every bone by name.
export function boneIndex(skeleton) {
  return new Map(skeleton.map((b, i) => [b.name, i]));
}

// The world point at the end of bone i (its tail, d_i in its own frame).
export function tailPoint(skeleton, pose, i) {
  return add(pose[i].t, apply(pose[i].R, skeleton[i].tail));
}

// The hand's measures. side = 'right' | 'left'. Returns { palm, axis,
// fingerDir: {index..little}, flex: {index: [mcp, pip, dip], ...},
// thumbTip, local (a function world -> hand coordinates u, n, r: along the
// hand's axis, towards the palm side, towards the thumb side) }.
export function measureHand(skeleton, pose, side) {
  const at = boneIndex(skeleton);
  const b = (name) => at.get(side + name);
  const s = side === 'right' ? -1 : 1;
  const hand = pose[b('Hand')];
  const palm = apply(hand.R, [0, -1, 0]);
  const knuckles = FINGERS.map((f) => pose[b(cap(f) + 'Proximal')].t);
  const mid = knuckles.reduce((p, k) => add(p, k), [0, 0, 0]).map((x) => x / 4);
  const axis = norm(sub(mid, hand.t));
  const fingerDir = {};
  const flex = {};
  const tips = {};
  // Flexion of a joint: the child bone's rest direction (s, 0, 0) seen in
  // the parent's frame, its angle towards the palm side (-Y).
  const bend = (parent, child) => {
    const d = apply(mul(transpose(pose[parent].R), pose[child].R), [s, 0, 0]);
    return Math.atan2(-d[1], s * d[0]) * 180 / Math.PI;
  };
  for (const f of FINGERS) {
    const p = b(cap(f) + 'Proximal');
    const m = b(cap(f) + 'Intermediate');
    const d = b(cap(f) + 'Distal');
    tips[f] = tailPoint(skeleton, pose, d);
    fingerDir[f] = norm(sub(tips[f], pose[p].t));
    flex[f] = [bend(b('Hand'), p), bend(p, m), bend(m, d)];
  }
  const thumbTip = tailPoint(skeleton, pose, b('ThumbDistal'));
  // Distance from a point to the two outer bones of the folded (not
  // straight) fingers: where a thumb that holds them lies.
  const segs = [];
  for (const f of FINGERS) {
    const m = b(cap(f) + 'Intermediate');
    const d = b(cap(f) + 'Distal');
    if (flex[f][1] < 30) continue;
    segs.push([pose[m].t, pose[d].t], [pose[d].t, tips[f]]);
  }
  const foldedDist = (q) => Math.min(Infinity, ...segs.map(([a, c]) => segmentDist(q, a, c)));
  const thumbBase = pose[b('ThumbMetacarpal')].t;
  const local = (w) => {
    const q = apply(transpose(hand.R), sub(w, hand.t));
    return { u: s * q[0], n: -q[1], r: q[2] };
  };
  return { palm, axis, fingerDir, flex, tips, thumbTip, thumbBase, knuckles, wrist: hand.t, local, foldedDist };
}

function segmentDist(q, a, c) {
  const ab = sub(c, a);
  const t = Math.max(0, Math.min(1, dot(sub(q, a), ab) / (dot(ab, ab) || 1)));
  return len(sub(q, add(a, ab.map((x) => x * t))));
}

// Flexion classes of reference/anatomy.md, [MCP, PIP, DIP] at the middle of
// each range; a finger is the class nearest to its angles.
export const FLEX_CLASSES = {
  straight: [0, 0, 0],
  straight_horizontal: [87.5, 0, 0],
  half_bent: [40, 50, 22.5],
  bent: [12.5, 92.5, 70],
  pressed: [87.5, 97.5, 65],
};

export function flexClass(angles) {
  let best = null;
  let bestD = Infinity;
  for (const [id, ref] of Object.entries(FLEX_CLASSES)) {
    const d = Math.hypot(angles[0] - ref[0], angles[1] - ref[1], angles[2] - ref[2]);
    if (d < bestD) { bestD = d; best = id; }
  }
  return best;
}

// Whether the thumb is in thumb position `want` (inventory ids), measured
// in the hand's own coordinates. Returns { ok, measured } where measured
// says what was found. The thresholds read the inventory's words:
// side = along the index's side, out = about 90° from the hand's axis, in
// the palm's plane; across = in front of the palm, its tip inside the
// index finger's line (over the folded fingers); holds = its tip on a folded finger; touch_X = its tip
// at finger X's tip; opposed = in front of the palm facing the fingers,
// apart from them.
export function thumbCheck(h, want) {
  const T = h.local(h.thumbTip);
  const B = h.local(h.thumbBase);
  const v = [T.u - B.u, T.n - B.n, T.r - B.r];
  const spread = angleDeg(v, [1, 0, 0]);
  const tipDist = Object.fromEntries(FINGERS.map((f) => [f, len(sub(h.thumbTip, h.tips[f]))]));
  const indexR = h.local(h.knuckles[0]).r;
  const folded = h.foldedDist(h.thumbTip);
  const measured = `${want === 'holds' ? `${cm(folded)} cm from the folded fingers, ` : ''}tip u ${cm(T.u)} n ${cm(T.n)} r ${cm(T.r)} cm, ${spread.toFixed(0)}° off the axis, ` +
    `to the tips ${FINGERS.map((f) => cm(tipDist[f])).join('/')} cm`;
  let ok;
  if (want === 'side') ok = spread < 45 && T.n < 0.025 && T.r > 0;
  else if (want === 'out') ok = spread >= 55 && spread <= 125 && T.n < 0.03;
  else if (want === 'across') ok = T.n > 0.01 && T.r < indexR;
  else if (want === 'holds') ok = T.n > 0.01 && h.foldedDist(h.thumbTip) < 0.025;
  else if (want.startsWith('touch_')) ok = tipDist[want.slice(6)] < 0.02;
  else if (want === 'opposed') ok = T.n > 0.01 && tipDist.index >= 0.015 && tipDist.index <= 0.09;
  else throw new Error(`unknown thumb position ${want}`);
  return { ok, measured };
}

export const cm = (m) => (m * 100).toFixed(1);

// The wrist's bend: the hand's axis in the forearm's frame, as flexion
// (towards the palm, + ) / extension (-) and radial (towards the thumb, +)
// / ulnar (-) deviation, degrees.
export function wristBend(skeleton, pose, side) {
  const at = boneIndex(skeleton);
  const s = side === 'right' ? -1 : 1;
  const fore = pose[at.get(side + 'LowerArm')];
  const hand = pose[at.get(side + 'Hand')];
  const d = apply(mul(transpose(fore.R), hand.R), [s, 0, 0]);
  return {
    flexion: Math.atan2(-d[1], s * d[0]) * 180 / Math.PI,
    // deviation in the flexed hand's own plane (flexion first, then
    // deviation, as the wrist's two axes stack): asin of the axis' sideways
    // component, not its angle in the forearm's plane, which grows without
    // bound as the flexion nears 90 degrees
    radial: Math.asin(Math.max(-1, Math.min(1, d[2]))) * 180 / Math.PI,
  };
}

