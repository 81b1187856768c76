// The meaning check of one synthesised motion against its description:
// at each phase's key frame and at the end hold, palm, finger direction,
// place at the named site, finger flexion and thumb, the hands' relation,
// movement, face and head; over every frame, the naturalness rules
// (natural.mjs). Returns a list of failures {entry, phase, hand,
// check, measured, wanted}.
import { angleDeg, carryPoint, forward, frameAngles, len, makeSkinner, mainBone, sub } from './kin.mjs';
import { cm, flexClass, measureHand, thumbCheck, boneIndex, FINGERS } from './hand.mjs';
import { DIRS, expectations } from './expect.mjs';
import { findSites } from './sites.mjs';
import { checkFrames } from './natural.mjs';
import { checkFaceHead } from './face.mjs';

const ANGLE_TOL = 30;
const CONTACT_GAP = 0.015;      // metres: a contact touches the skin within this
const CLEAR_GAP = 0.005;        // and a hand without contact keeps this clear
const SPREAD_MIN = 8;           // degrees between spread neighbouring fingers
const TOGETHER_MAX = 6;         // and at most between fingers held together
const ARM = /^(left|right)(Shoulder|UpperArm|LowerArm|Hand|Thumb|Index|Middle|Ring|Little)/;
const HAND = /^(left|right)(Hand|Thumb|Index|Middle|Ring|Little)/;

// Everything measured once per avatar: skeleton, mesh, sites, vertex sets.
export function makeContext(skeleton, mesh, inventory) {
  const mb = mainBone(mesh, skeleton);
  const handVerts = { left: [], right: [] };
  const body = [];
  for (let v = 0; v < mesh.count; v++) {
    const n = skeleton[mb[v]].name;
    const m = HAND.exec(n);
    if (m) handVerts[m[1]].push(v);
    else if (!ARM.test(n)) body.push(v);
  }
  const rest = forward(skeleton, []);
  return {
    skeleton, mesh, rest,
    at: boneIndex(skeleton),
    skin: makeSkinner(mesh, skeleton),
    sites: findSites(mesh, skeleton),
    handVerts, body,
    handshapes: new Map(inventory.handshapes.map((h) => [h.id, h])),
  };
}


// A spatial hash of points (Float64Array xyz) for nearest-point queries.
function grid(points, cell = 0.03) {
  const map = new Map();
  const key = (x, y, z) => `${Math.floor(x / cell)},${Math.floor(y / cell)},${Math.floor(z / cell)}`;
  for (let i = 0; i < points.length; i += 3) {
    const k = key(points[i], points[i + 1], points[i + 2]);
    if (!map.has(k)) map.set(k, []);
    map.get(k).push(i);
  }
  return { map, cell, points };
}
// The body's posed skin in a grid, made once per pose.
const bodyGrids = new WeakMap();
function bodyGrid(ctx, pose) {
  if (!bodyGrids.has(pose)) bodyGrids.set(pose, grid(ctx.skin(pose, ctx.body)));
  return bodyGrids.get(pose);
}

function nearestIn(g, p, reach = 1) {
  let best = Infinity;
  const c = [0, 1, 2].map((k) => Math.floor(p[k] / g.cell));
  for (let dx = -reach; dx <= reach; dx++) for (let dy = -reach; dy <= reach; dy++) for (let dz = -reach; dz <= reach; dz++) {
    const list = g.map.get(`${c[0] + dx},${c[1] + dy},${c[2] + dz}`);
    if (!list) continue;
    for (const i of list) best = Math.min(best, Math.hypot(g.points[i] - p[0], g.points[i + 1] - p[1], g.points[i + 2] - p[2]));
  }
  return best;
}

const fmtDir = (v) => `(${v.map((x) => x.toFixed(2)).join(', ')})`;
const best = (v, ids) => Math.min(...ids.map((id) => angleDeg(v, DIRS[id])));

// The checks of one hand at one frame.
function checkHand(ctx, pose, h, out, where, endHold) {
  const m = measureHand(ctx.skeleton, pose, h.bones);
  const fail = (check, measured, wanted) => out.push({ ...where, hand: h.role, check, measured, wanted });
  const palmErr = best(m.palm, h.palm);
  if (palmErr > ANGLE_TOL) fail('palm', `${fmtDir(m.palm)}, ${palmErr.toFixed(0)}° off`, `${h.palm.join('|')} within ${ANGLE_TOL}°`);
  const straight = FINGERS.filter((f) => h.shape.fingers[f] === 'straight');
  let dir = m.axis;
  if (straight.length) {
    dir = straight.map((f) => m.fingerDir[f]).reduce((p, d) => p.map((x, k) => x + d[k]), [0, 0, 0]);
  }
  const fingErr = best(dir, h.fingers);
  if (fingErr > ANGLE_TOL) {
    fail('fingers', `${fmtDir(dir.map((x) => x / len(dir)))} (${straight.length ? straight.join('+') : 'hand axis'}), ${fingErr.toFixed(0)}° off`,
      `${h.fingers.join('|')} within ${ANGLE_TOL}°`);
  }
  for (const f of FINGERS) {
    const got = flexClass(m.flex[f]);
    if (got !== h.shape.fingers[f]) {
      fail('finger_flexion', `${f} ${got} (${m.flex[f].map((a) => a.toFixed(0)).join('/')}°)`, `${f} ${h.shape.fingers[f]} (${h.shape.id})`);
    }
  }
  // Mutual position of neighbouring straight fingers: spread apart by 8° or
  // more, or together within 6° (reference/anatomy.md: a spread of about
  // 10..20° at the MCP for index and little, less for middle and ring).
  const pairs = FINGERS.slice(1).map((f, k) => [FINGERS[k], f]).filter(([a, b]) => straight.includes(a) && straight.includes(b));
  if (pairs.length && (h.shape.mutual === 'spread' || h.shape.mutual === 'together')) {
    const gaps = pairs.map(([a, b]) => angleDeg(m.fingerDir[a], m.fingerDir[b]));
    const bad = h.shape.mutual === 'spread' ? Math.max(...gaps) < SPREAD_MIN : Math.max(...gaps) > TOGETHER_MAX;
    if (bad) {
      fail('mutual', `${pairs.map(([a, b], k) => `${a}-${b} ${gaps[k].toFixed(0)}°`).join(', ')}`,
        `${h.shape.mutual} (${h.shape.mutual === 'spread' ? `≥ ${SPREAD_MIN}°` : `≤ ${TOGETHER_MAX}°`} between neighbours, ${h.shape.id})`);
    }
  }
  const th = thumbCheck(m, h.shape.thumb);
  if (!th.ok) fail('thumb', th.measured, `thumb ${h.shape.thumb} (${h.shape.id})`);
  if (h.location && !endHold?.skipLocation) checkPlace(ctx, pose, h, fail);
}

// The hand's place at its site: with contact the middle of the hand's
// vertices that touch the body's skin, without it the hand's vertex nearest
// to the site point (carried by the site's bone when the trunk or head
// moves); its height within the level's interval and its x on the named
// side.
function checkPlace(ctx, pose, h, fail) {
  const { level, side, contact } = h.location;
  const L = ctx.sites.levels[level];
  if (!L) { fail('location', `unknown level ${level}`, 'an inventory level'); return; }
  const hand = ctx.skin(pose, ctx.handVerts[h.bones]);
  const sx = side === 'left' ? L.sideX : side === 'right' ? -L.sideX : 0;
  const site = carryPoint(pose, ctx.rest, ctx.at.get(L.bone), [sx, L.y, 0.1]);
  const lift = site[1] - L.y;
  let p;
  if (contact) {
    // The contact point: the middle of the hand's vertices that touch (lie
    // within the gap of the nearest plus 5 mm), so that a flat palm on the
    // face counts where it lies, not at the nose tip that it meets first.
    const g = bodyGrid(ctx, pose);
    const gaps = [];
    let gap = Infinity;
    for (let i = 0; i < hand.length; i += 3) {
      const d = nearestIn(g, [hand[i], hand[i + 1], hand[i + 2]]);
      gaps.push(d);
      gap = Math.min(gap, d);
    }
    if (gap > CONTACT_GAP) fail('contact', gap === Infinity ? 'no skin within 6 cm' : `${cm(gap)} cm from the skin`, `touching (≤ ${cm(CONTACT_GAP)} cm)`);
    const c = [0, 0, 0];
    let n = 0;
    gaps.forEach((d, k) => {
      if (d > gap + 0.005) return;
      n++;
      for (let j = 0; j < 3; j++) c[j] += hand[k * 3 + j];
    });
    p = c.map((x) => x / n);
  } else {
    // Without contact the hand stays clear of the skin (NOTATION: at least
    // 1 cm; 5 mm is failed).
    const g = bodyGrid(ctx, pose);
    let gap = Infinity;
    for (let i = 0; i < hand.length; i += 3) gap = Math.min(gap, nearestIn(g, [hand[i], hand[i + 1], hand[i + 2]]));
    if (gap < CLEAR_GAP) fail('clear', `${cm(gap)} cm from the skin`, `no contact: ≥ ${cm(CLEAR_GAP)} cm clear`);
    let dmin = Infinity;
    let pick = 0;
    for (let i = 0; i < hand.length; i += 3) {
      const d = Math.hypot(hand[i] - site[0], hand[i + 1] - site[1], hand[i + 2] - site[2]);
      if (d < dmin) { dmin = d; pick = i; }
    }
    p = [hand[pick], hand[pick + 1], hand[pick + 2]];
  }
  const lo = L.lo + lift;
  const hi = L.hi + lift;
  if (p[1] < lo || p[1] > hi) {
    fail('height', `${contact ? 'contact' : 'nearest'} point at y ${cm(p[1])} cm (${cm(p[1] - L.y - lift)} cm off)`,
      `${level}: y ${cm(lo)}..${Number.isFinite(hi) ? cm(hi) : '∞'} cm`);
  }
  const x = p[0];
  const inBand = side === 'centre' ? Math.abs(x) <= L.centreHalf
    : side === 'left' ? x >= L.sideMin && x <= L.outer : x <= -L.sideMin && x >= -L.outer;
  if (!inBand) {
    const band = side === 'centre' ? `|x| ≤ ${cm(L.centreHalf)}` : side === 'left' ? `x ${cm(L.sideMin)}..${cm(L.outer)}` : `x ${cm(-L.outer)}..${cm(-L.sideMin)}`;
    fail('side', `x ${cm(x)} cm`, `${side} at ${level}: ${band} cm`);
  }
}

// The two hands touch (within the contact gap) or stay apart (1 cm or
// more) as the phase's relation says.
const APART_GAP = 0.01;
function checkTouch(ctx, pose, ph, out, where) {
  if (ph.touch === null || ph.hands.length < 2) return;
  const right = ctx.skin(pose, ctx.handVerts.right);
  const g = grid(ctx.skin(pose, ctx.handVerts.left));
  let gap = Infinity;
  for (let i = 0; i < right.length; i += 3) gap = Math.min(gap, nearestIn(g, [right[i], right[i + 1], right[i + 2]]));
  const shown = gap === Infinity ? 'more than 6 cm apart' : `${cm(gap)} cm apart`;
  if (ph.touch && gap > CONTACT_GAP) out.push({ ...where, hand: 'both', check: 'hands_touch', measured: shown, wanted: `touching (≤ ${cm(CONTACT_GAP)} cm)` });
  if (!ph.touch && gap < APART_GAP) out.push({ ...where, hand: 'both', check: 'hands_touch', measured: shown, wanted: `apart (≥ ${cm(APART_GAP)} cm)` });
}

// Movement of the last phase, from its key frame to the end of the sign:
// each moving wrist's farthest point from where it started lies in the
// movement's direction (within the tolerance) at half the size or more, so
// repetitions count too; a path that closes (circle, rhombus) ends where
// it started and reaches half its size. Paths that travel go the
// inventory's way: to the signer's left for the right hand (towards the
// midline; the waves and the zigzag too), the arcs that bulge sideways up,
// curve up-left, stepped down-left, or the movement's "travel". The other
// hand moves as the mirror image (mirror, alternate; always for together /
// apart) or the same way (parallel).
const CLOSED = new Set(['circle_cw', 'circle_ccw', 'rhombus']);
const PATH_TRAVEL = {
  semicircle_down: [1, 0, 0], semicircle_up: [1, 0, 0], semicircle_away: [1, 0, 0], semicircle_self: [1, 0, 0],
  semicircle_left: [0, 1, 0], semicircle_right: [0, 1, 0],
  wave_shallow: [1, 0, 0], wave_deep: [1, 0, 0], zigzag: [1, 0, 0], curve: [1, 1, 0], stepped: [1, -1, 0],
};
const MOVE_DIRS = {
  ...DIRS,
  up_left: [1, 1, 0], up_right: [-1, 1, 0], down_left: [1, -1, 0], down_right: [-1, -1, 0],
  away_left: [1, 0, 1], away_right: [-1, 0, 1], self_left: [1, 0, -1], self_right: [-1, 0, -1],
  up_away: [0, 1, 1], up_self: [0, 1, -1], down_away: [0, -1, 1], down_self: [0, -1, -1],
  together_horizontal: [1, 0, 0], apart_horizontal: [-1, 0, 0],
};
const BOTH_HANDS = new Set(['together_horizontal', 'apart_horizontal']);
// A circle drawn as an ellipse spans at least 1.5 times as much along its
// long axis as across it, in the circle's plane (its normal per path).
const PLANE_NORMAL = {
  circle_cw: [0, 0, 1], circle_ccw: [0, 0, 1], circle_horizontal_cw: [0, 1, 0], circle_horizontal_ccw: [0, 1, 0],
  circle_forward: [1, 0, 0], circle_backward: [1, 0, 0],
};
const unit = (v) => v.map((x) => x / (len(v) || 1));
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
function checkEllipse(points, mv, mirrored, where, push) {
  const normal = PLANE_NORMAL[mv.path];
  if (!mv.ellipse || !normal || !MOVE_DIRS[mv.ellipse]) return;
  const long = unit(MOVE_DIRS[mv.ellipse].map((x, k) => (k === 0 && mirrored ? -x : x)));
  const across = unit(cross(normal, long));
  const span = (v) => Math.max(...points.map((p) => dot(p, v))) - Math.min(...points.map((p) => dot(p, v)));
  const [a, b] = [span(long), span(across)];
  if (a < 1.5 * b) push({ ...where, check: 'movement', measured: `${mv.path} as an ellipse along ${mv.ellipse}: spans ${cm(a)} cm along it, ${cm(b)} cm across`, wanted: 'at least 1.5 times as much along it as across' });
}
function checkMovement(ctx, poses, from, to, mv, two, symmetry, push) {
  if (!mv || mv.wrist || to <= from) return;
  const size = mv.size ?? 0.1;
  const hands = two ? ['right', 'left'] : ['right'];
  for (const side of hands) {
    const wr = (f) => poses[f][ctx.at.get(side + 'Hand')].t;
    const role = side === 'right' ? 'dominant' : 'other';
    let far = [0, 0, 0];
    for (let f = from; f <= to; f++) {
      const d = sub(wr(f), wr(from));
      if (len(d) > len(far)) far = d;
    }
    const points = [];
    for (let f = from; f <= to; f++) points.push(wr(f));
    checkEllipse(points, mv, side === 'left' && symmetry !== 'parallel', { phase: 'movement', frame: from, hand: role }, push);
    if (mv.path && CLOSED.has(mv.path)) {
      const back = len(sub(wr(to), wr(from)));
      if (back > 0.03 || len(far) < size * 0.5) {
        push({ phase: 'movement', frame: from, hand: role, check: 'movement', measured: `${mv.path}: ends ${cm(back)} cm from its start, reaches ${cm(len(far))} cm`, wanted: `closed (≤ 3 cm), reaching ≥ ${cm(size * 0.5)} cm` });
      }
      // a circle's farthest point lies across it from the point it starts at
      const opposite = mv.start && MOVE_DIRS[mv.start]?.map((x, k) => (k === 0 && side === 'left' ? x : -x));
      if (opposite && angleDeg(far, opposite) > ANGLE_TOL) {
        push({ phase: 'movement', frame: from, hand: role, check: 'movement', measured: `${mv.path} from ${mv.start}: the farthest point ${fmtDir(far.map((x) => x / (len(far) || 1)))}`, wanted: `across from ${mv.start} within ${ANGLE_TOL}°` });
      }
      continue;
    }
    // an arc or a wave sent another way ("travel") goes that way
    let want = mv.path ? (mv.travel ? MOVE_DIRS[mv.travel] : PATH_TRAVEL[mv.path]) : MOVE_DIRS[mv.direction];
    if (!want) continue;
    if (side === 'left' && (symmetry !== 'parallel' || BOTH_HANDS.has(mv.direction))) want = [-want[0], want[1], want[2]];
    const err = angleDeg(far, want);
    if (err > ANGLE_TOL || len(far) < size * 0.5) {
      push({ phase: 'movement', frame: from, hand: role, check: 'movement', measured: `${mv.path ?? mv.direction}: the wrist's farthest point ${fmtDir(far.map((x) => x / (len(far) || 1)))} at ${cm(len(far))} cm, ${err.toFixed(0)}° off`, wanted: `${fmtDir(want)} within ${ANGLE_TOL}°, ≥ ${cm(size * 0.5)} cm` });
    }
  }
}

// Evaluates one motion (the sign segment of it) against a description.
export function evaluate(ctx, entry, desc, motion) {
  const out = [];
  const push = (r) => out.push({ entry, ...r });
  const exp = expectations(desc, ctx.handshapes);
  const seg = motion.segments.find((s) => s.kind === 'sign') ?? { start: 0, end: motion.frames.length - 1 };
  const poses = motion.frames.map((_, f) => forward(ctx.skeleton, frameAngles(ctx.skeleton, motion, f)));
  const two = (desc.hands ?? 1) === 2;
  const keys = seg.keys;
  if (!Array.isArray(keys) || keys.length !== exp.length) {
    push({ phase: '-', hand: '-', check: 'keys', measured: JSON.stringify(keys ?? null), wanted: `${exp.length} key frames in the sign's segment` });
  }
  exp.forEach((ph, i) => {
    const f = Array.isArray(keys) && Number.isInteger(keys[i]) ? keys[i] : (i === 0 ? seg.start : null);
    if (f === null || f < 0 || f >= poses.length) return;
    for (const h of ph.hands) checkHand(ctx, poses[f], h, out, { entry, phase: String(i), frame: f });
    checkTouch(ctx, poses[f], ph, out, { entry, phase: String(i), frame: f });
  });
  exp.forEach((ph, i) => {
    if (!Array.isArray(keys) || !Number.isInteger(keys[i])) return;
    const to = Number.isInteger(keys[i + 1]) ? keys[i + 1] : Math.min(seg.end, poses.length - 1);
    checkFaceHead(ctx, motion, poses, ph, keys[i], to, { phase: String(i), frame: keys[i] }, push);
  });
  // The end hold: the last phase's key state, its place unless its
  // movement carried the hand away on purpose.
  const last = exp[exp.length - 1];
  const endF = Math.min(seg.end, poses.length - 1);
  const mv = last.movement;
  const moved = mv && !mv.wrist && !(mv.path && CLOSED.has(mv.path));
  for (const h of last.hands) checkHand(ctx, poses[endF], h, out, { entry, phase: 'end', frame: endF }, { skipLocation: moved });
  if (!moved) checkTouch(ctx, poses[endF], last, out, { entry, phase: 'end', frame: endF });
  const lastKey = Array.isArray(keys) ? keys[exp.length - 1] : null;
  if (Number.isInteger(lastKey)) checkMovement(ctx, poses, lastKey, endF, mv, two, desc.symmetry ?? 'mirror', push);
  const held = { ...motion, frames: motion.frames.slice(seg.start, endF + 1) };
  checkFrames(ctx, held, poses.slice(seg.start, endF + 1), exp, two, (r) => push({ ...r, frame: r.frame + seg.start }));
  return out;
}
