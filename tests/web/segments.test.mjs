// Which sign is being made at a frame, and the start/end events the
// embedded player and the captions follow.
import { test } from 'node:test';
import assert from 'node:assert/strict';

import { SegmentTracker, segmentAt, segmentNear } from '../../web/js/segments.js';

const SEGMENTS = [
  { kind: 'posture', start: 0, end: 0 },
  { kind: 'transition', start: 1, end: 9 },
  { kind: 'sign', gloss: 'ДЯКУЮ', start: 10, end: 19, word: 0 },
  { kind: 'transition', start: 20, end: 24 },
  { kind: 'letter', gloss: 'К', start: 25, end: 27, word: 1 },
  { kind: 'letter', gloss: 'І', start: 28, end: 30, word: 1 },
  { kind: 'posture', start: 31, end: 31 },
];

test('segmentAt finds signs and letters only', () => {
  assert.equal(segmentAt(SEGMENTS, 0), null);
  assert.equal(segmentAt(SEGMENTS, 5), null);
  assert.equal(segmentAt(SEGMENTS, 10).gloss, 'ДЯКУЮ');
  assert.equal(segmentAt(SEGMENTS, 27).gloss, 'К');
});

test('segmentNear names the sign being made, in a transition the next one, at the end the last one', () => {
  const near = (f) => segmentNear(SEGMENTS, f)?.gloss;
  assert.deepEqual([0, 5, 10, 19, 20, 24, 26, 28, 31].map(near), ['ДЯКУЮ', 'ДЯКУЮ', 'ДЯКУЮ', 'ДЯКУЮ', 'К', 'К', 'К', 'І', 'І']);
  assert.equal(segmentNear([{ kind: 'posture', start: 0, end: 0 }], 0), null);
});

test('the tracker reports starts and ends in order, skipped ones too, and restarts on a jump back', () => {
  const log = [];
  const t = new SegmentTracker({ start: (s) => log.push(`+${s.gloss}`), end: (s) => log.push(`-${s.gloss}`) });
  t.reset(SEGMENTS);
  [0, 4, 12, 15, 22, 29, 31].forEach((f) => t.update(f));
  assert.deepEqual(log, ['+ДЯКУЮ', '-ДЯКУЮ', '+К', '-К', '+І', '-І']);
  log.length = 0;
  t.update(12);
  t.update(11);
  assert.deepEqual(log, ['+ДЯКУЮ']);
  t.update(26);
  t.update(12);
  assert.deepEqual(log, ['+ДЯКУЮ', '-ДЯКУЮ', '+К', '-К', '+ДЯКУЮ']);
});

test('a one-sign clip that loops starts again', () => {
  const log = [];
  const t = new SegmentTracker({ start: (s) => log.push(`+${s.gloss}`), end: (s) => log.push(`-${s.gloss}`) });
  t.reset([{ kind: 'sign', gloss: 'ТАК', start: 0, end: 9 }]);
  [0, 5, 9, 0, 3].forEach((f) => t.update(f));
  assert.deepEqual(log, ['+ТАК', '-ТАК', '+ТАК']);
});
