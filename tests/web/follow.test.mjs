// The hands view's track: a sphere around the raised hands in each frame,
// on a small skeleton whose joint positions are worked out by hand.
import { test } from 'node:test';
import assert from 'node:assert/strict';

import { handTrack } from '../../web/js/follow.js';
import { createSkeleton } from '../../web/js/skeleton.js';

// hips at y 1.0; each arm hangs from a shoulder at y 1.5, x ±0.2: the wrist
// 0.6 m below it, the middle finger 0.2 m further (its tail).
const bone = (name, parent, offset, tail = [0, 0, 0]) => ({ name, parent, offset, tail, order: 'XYZ' });
const skeleton = createSkeleton({
  bones: [
    bone('hips', -1, [0, 1, 0]),
    bone('rightShoulder', 0, [-0.2, 0.5, 0]),
    bone('rightHand', 1, [0, -0.6, 0]),
    bone('rightMiddleDistal', 2, [0, -0.1, 0], [0, -0.1, 0]),
    bone('leftShoulder', 0, [0.2, 0.5, 0]),
    bone('leftHand', 4, [0, -0.6, 0]),
    bone('leftMiddleDistal', 5, [0, -0.1, 0], [0, -0.1, 0]),
  ],
});
const REST = { centre: [0, 1.3, 0.2], radius: 0.25 };

/** A clip of `n` frames; raise(f) gives [right, left] shoulder angles about X in radians. */
function clip(n, raise) {
  return {
    frameCount: n,
    pose(f, out) {
      out.fill(0);
      const [r, l] = raise(f);
      out[3 * 1] = r;
      out[3 * 4] = l;
      return out;
    },
  };
}

const close = (a, b, eps = 1e-6) => Math.abs(a - b) < eps;

test('hands at rest: the view keeps its own framing', () => {
  const track = handTrack(clip(5, () => [0, 0]), skeleton, REST);
  assert.equal(track.length, 5);
  for (const t of track) assert.deepEqual(t, REST);
});

test('the right arm raised straight up: the camera aims at its hand above the head, the resting left hand left out', () => {
  // Rotated by pi about X, the arm points up: wrist at (-0.2, 2.1, 0), fingertip at (-0.2, 2.3, 0).
  const track = handTrack(clip(30, () => [Math.PI, 0]), skeleton, REST);
  const t = track[15];
  assert.ok(close(t.centre[0], -0.2) && close(t.centre[1], 2.2) && close(t.centre[2], 0, 1e-5), String(t.centre));
  // Half the 0.2 m box plus the margin, but no less than a close-up.
  assert.ok(close(t.radius, 0.16), String(t.radius));
});

test('both hands raised: the sphere holds both; a jump is smoothed over the window', () => {
  const both = handTrack(clip(20, () => [Math.PI, Math.PI]), skeleton, REST)[10];
  assert.ok(close(both.centre[0], 0) && close(both.centre[1], 2.2), String(both.centre));
  assert.ok(both.radius >= Math.hypot(0.4, 0.2) / 2 && both.radius < 0.4, String(both.radius));
  // The right hand jumps from rest to above the head at frame 10: the centre glides, frame by frame.
  const track = handTrack(clip(21, (f) => [f < 10 ? 0 : Math.PI, 0]), skeleton, REST);
  const ys = track.map((t) => t.centre[1]);
  for (let f = 1; f < ys.length; f++) assert.ok(ys[f] >= ys[f - 1] - 1e-9, `the centre went down at frame ${f}`);
  assert.ok(ys[9] > REST.centre[1] && ys[9] < 2.2, `no glide: ${ys[9]}`);
  // Around the jump the sphere is wide enough for both places.
  assert.ok(track[10].radius > 0.4, String(track[10].radius));
});
