// Self-test of the meaning check's measures on poses built by hand, whose
// palm, finger direction, flexion and wrist bend follow from DESIGN.md §2
// on paper (no server: a small skeleton made here).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { eulerMatrix, apply, forward } from './kin.mjs';
import { flexClass, measureHand, thumbCheck, wristBend } from './hand.mjs';

// One arm per side, the trunk a single bone; offsets in metres.
function skeleton() {
  const bones = [{ name: 'hips', parent: -1, offset: [0, 1, 0], tail: [0, 0.4, 0], order: 'ZXY' }];
  for (const [side, s] of [['right', -1], ['left', 1]]) {
    const add = (name, parent, offset, tail, order = 'ZXY') => {
      bones.push({ name: side + name, parent: bones.findIndex((b) => b.name === (parent === 'hips' ? 'hips' : side + parent)), offset, tail, order });
    };
    add('UpperArm', 'hips', [s * 0.2, 0.4, 0], [s * 0.3, 0, 0]);
    add('LowerArm', 'UpperArm', [s * 0.3, 0, 0], [s * 0.25, 0, 0], 'YXZ');
    add('Hand', 'LowerArm', [s * 0.25, 0, 0], [s * 0.09, 0, 0]);
    add('ThumbMetacarpal', 'Hand', [s * 0.015, -0.01, 0.022], [s * 0.03, -0.005, 0.02]);
    add('ThumbProximal', 'ThumbMetacarpal', [s * 0.03, -0.005, 0.02], [s * 0.025, 0, 0.01]);
    add('ThumbDistal', 'ThumbProximal', [s * 0.025, 0, 0.01], [s * 0.02, 0, 0.005]);
    [['Index', 0.03], ['Middle', 0.01], ['Ring', -0.01], ['Little', -0.03]].forEach(([f, z]) => {
      add(f + 'Proximal', 'Hand', [s * 0.09, 0, z], [s * 0.045, 0, 0]);
      add(f + 'Intermediate', f + 'Proximal', [s * 0.045, 0, 0], [s * 0.027, 0, 0]);
      add(f + 'Distal', f + 'Intermediate', [s * 0.027, 0, 0], [s * 0.022, 0, 0]);
    });
  }
  return bones;
}
const SK = skeleton();
const pose = (angles = {}) => forward(SK, SK.map((b) => angles[b.name] ?? [0, 0, 0]));
const near = (a, b, msg) => a.forEach((x, i) => assert.ok(Math.abs(x - b[i]) < 1e-6, `${msg}: ${a} vs ${b}`));

test('Euler order ABC is R_A · R_B · R_C on column vectors, angles given as (x, y, z)', () => {
  // ZXY, x = 90, z = 90: Rx turns +X to itself, then Rz turns it to +Y.
  near(apply(eulerMatrix([90, 0, 90], 'ZXY'), [1, 0, 0]), [0, 1, 0], 'ZXY');
  // XZY: Rz first turns +X to +Y, then Rx turns +Y to +Z.
  near(apply(eulerMatrix([90, 0, 90], 'XZY'), [1, 0, 0]), [0, 0, 1], 'XZY');
  near(apply(eulerMatrix([0, 90, 0], 'ZXY'), [1, 0, 0]), [0, 0, -1], 'Ry');
});

test('rest pose: palms down, the right fingers along -X, the left along +X, every finger straight', () => {
  const p = pose();
  const r = measureHand(SK, p, 'right');
  const l = measureHand(SK, p, 'left');
  near(p[SK.findIndex((b) => b.name === 'rightHand')].t, [-0.75, 1.4, 0], 'right wrist');
  near(r.palm, [0, -1, 0], 'right palm');
  near(l.palm, [0, -1, 0], 'left palm');
  near(r.fingerDir.index, [-1, 0, 0], 'right index');
  near(l.fingerDir.little, [1, 0, 0], 'left little');
  near(r.axis, [-1, 0, 0], 'right axis');
  for (const f of ['index', 'middle', 'ring', 'little']) assert.equal(flexClass(r.flex[f]), 'straight');
  assert.ok(r.local(r.thumbTip).r > 0.03 && l.local(l.thumbTip).r > 0.03, 'the thumb is on the +Z side');
});

test('the right forearm turned -90° about its axis faces the palm away (+Z); the upper arm turned 90° about Y points the fingers away', () => {
  // Rx(-90) · (0, -1, 0) = (0, 0, 1).
  near(measureHand(SK, pose({ rightLowerArm: [-90, 0, 0] }), 'right').palm, [0, 0, 1], 'palm away');
  // Ry(90) · (-1, 0, 0) = (0, 0, 1); the palm stays down.
  const h = measureHand(SK, pose({ rightUpperArm: [0, 90, 0] }), 'right');
  near(h.fingerDir.middle, [0, 0, 1], 'fingers away');
  near(h.palm, [0, -1, 0], 'palm down');
  // The left forearm +90° about X: Rx(90) · (0, -1, 0) = (0, 0, -1), towards self.
  near(measureHand(SK, pose({ leftLowerArm: [90, 0, 0] }), 'left').palm, [0, 0, -1], 'left palm self');
});

test('finger flexion classes from MCP/PIP/DIP angles (Z on the right hand, -Z on the left)', () => {
  const bend = (side, f, [a, b, c]) => {
    const k = side === 'right' ? 1 : -1;
    return { [`${side}${f}Proximal`]: [0, 0, k * a], [`${side}${f}Intermediate`]: [0, 0, k * b], [`${side}${f}Distal`]: [0, 0, k * c] };
  };
  const p = pose({ ...bend('right', 'Index', [88, 0, 0]), ...bend('right', 'Middle', [15, 92, 70]), ...bend('right', 'Ring', [40, 50, 22]), ...bend('right', 'Little', [88, 98, 65]), ...bend('left', 'Index', [88, 0, 0]), ...bend('left', 'Little', [40, 50, 22]) });
  const r = measureHand(SK, p, 'right');
  const l = measureHand(SK, p, 'left');
  near(r.flex.middle.map((x) => Math.round(x)), [15, 92, 70], 'right middle angles');
  assert.equal(flexClass(r.flex.index), 'straight_horizontal');
  assert.equal(flexClass(r.flex.middle), 'bent');
  assert.equal(flexClass(r.flex.ring), 'half_bent');
  assert.equal(flexClass(r.flex.little), 'pressed');
  assert.equal(flexClass(l.flex.index), 'straight_horizontal');
  assert.equal(flexClass(l.flex.little), 'half_bent');
  // A finger bent 88° at the knuckle points along the palm normal (down).
  assert.ok(r.fingerDir.index[1] < -0.99, `index ${r.fingerDir.index}`);
});

test('wrist bend: flexion towards the palm and radial deviation towards the thumb, both hands', () => {
  const w = wristBend(SK, pose({ rightHand: [0, 15, 30], leftHand: [0, -15, -30] }), 'right');
  // ZXY with x = 0: Rz(30) · Ry(15); the axis bends 30° to the palm, and
  // its sideways component is sin 15°: 15° of deviation in the flexed
  // hand's plane (not atan2(sin15, cos15·cos30) ≈ 17.2°, its angle in the
  // forearm's plane, which grows without bound as the flexion nears 90°).
  assert.ok(Math.abs(w.flexion - 30) < 0.01, `flexion ${w.flexion}`);
  assert.ok(Math.abs(w.radial - 15) < 0.01, `radial ${w.radial}, wanted 15`);
  const steep = wristBend(SK, pose({ rightHand: [0, 15, 80] }), 'right');
  assert.ok(Math.abs(steep.radial - 15) < 0.01, `radial at 80° of flexion ${steep.radial}, wanted 15`);
  const l = wristBend(SK, pose({ leftHand: [0, -15, -30] }), 'left');
  assert.ok(Math.abs(l.flexion - 30) < 0.01, `left flexion ${l.flexion}`);
  assert.ok(l.radial > 14, `left radial ${l.radial}`);
  assert.ok(wristBend(SK, pose({ rightHand: [0, -20, 0] }), 'right').radial < -19.9, 'ulnar is negative');
});

test('thumb positions read from the thumb tip in the hand\'s own coordinates (u along the axis, n to the palm side, r to the thumb side)', () => {
  // A hand whose world axes are its own: knuckles at u = 9 cm, the index on
  // the thumb side (r = 3 cm); fingertips straight ahead, 9 cm further.
  const knuckles = [0.03, 0.01, -0.01, -0.03].map((r) => [0.09, 0, r]);
  const tips = Object.fromEntries(['index', 'middle', 'ring', 'little'].map((f, k) => [f, [0.18, 0, knuckles[k][2]]]));
  const hand = (tip) => ({
    thumbBase: [0.015, 0, 0.022], thumbTip: tip, tips, knuckles,
    local: ([u, n, r]) => ({ u, n, r }),
    foldedDist: (q) => Math.hypot(q[0] - 0.08, q[1] - 0.04, q[2] - 0.01),
  });
  const ok = (tip, want) => thumbCheck(hand(tip), want).ok;
  // Along the index's side: 14° off the axis, in the palm's plane.
  assert.ok(ok([0.095, 0, 0.042], 'side'));
  assert.ok(!ok([0.095, 0, 0.042], 'out'));
  // Out at about 80° from the axis.
  assert.ok(ok([0.03, 0, 0.11], 'out'));
  assert.ok(!ok([0.03, 0, 0.11], 'side'));
  // Over the palm inside the index's line; on the folded fingers.
  assert.ok(ok([0.07, 0.03, 0.0], 'across'));
  assert.ok(!ok([0.07, 0.03, 0.05], 'across'));
  assert.ok(ok([0.08, 0.03, 0.01], 'holds'));
  // Tip to tip with the index, not with the middle finger.
  assert.ok(ok([0.18, 0.005, 0.03], 'touch_index'));
  assert.ok(!ok([0.18, 0.005, 0.03], 'touch_middle'));
  // Opposite the fingers, 4 cm from the index tip.
  assert.ok(ok([0.15, 0.03, 0.03], 'opposed'));
  assert.ok(!ok([0.18, 0.005, 0.03], 'opposed'));
});
