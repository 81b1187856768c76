// Motion JSON bound to a skeleton by name, and the player's clock, with a
// fake clock and scheduler so that no browser is needed.
import { test } from 'node:test';
import assert from 'node:assert/strict';

import { bindMotion } from '../../web/js/motion.js';
import { Player } from '../../web/js/player.js';
import { createSkeleton } from '../../web/js/skeleton.js';
import { SKELETON } from './glb-fixture.mjs';

const DEG = Math.PI / 180;

test('channels are matched by name; unknown ones are skipped, missing ones rest', () => {
  const skeleton = createSkeleton(SKELETON);
  const motion = {
    fps: 25,
    bones: ['arm', 'tail'],
    frames: [[10, 20, 30, 1, 2, 3], [40, 50, 60, 4, 5, 6]],
    morphs: { names: ['mouthSmileLeft', 'jawOpen'], frames: [[0.3, 0.1], [0.4, 0.9]] },
  };
  const clip = bindMotion(motion, skeleton, ['jawOpen']);
  assert.equal(clip.fps, 25);
  assert.equal(clip.frameCount, 2);
  const pose = clip.pose(1, new Float32Array(6));
  [0, 0, 0, 40, 50, 60].forEach((d, k) => assert.ok(Math.abs(pose[k] - d * DEG) < 1e-6, `pose[${k}]`));
  assert.deepEqual([...clip.morphs(0, new Float32Array(1))].map((w) => +w.toFixed(6)), [0.1]);
  // Frames out of range clamp to the clip.
  assert.ok(Math.abs(clip.pose(7, pose)[3] - 40 * DEG) < 1e-6);
});

/** A player on a clock the test moves by hand. */
function fakePlayer() {
  const clock = { t: 0, pending: [] };
  const frames = [];
  const playing = [];
  const player = new Player({
    onFrame: (f) => frames.push(f),
    onPlaying: (p) => playing.push(p),
    now: () => clock.t,
    schedule: (cb) => clock.pending.push(cb),
  });
  /** Advances time by ms and runs the scheduled callbacks once. */
  const advance = (ms) => {
    clock.t += ms;
    const due = clock.pending.splice(0);
    due.forEach((cb) => cb());
  };
  return { player, frames, playing, advance };
}

test('plays at its frame rate, dropping frames when late, and stops on the last one', () => {
  const { player, frames, playing, advance } = fakePlayer();
  player.load(10, 30);
  player.play();
  advance(34); // frame 1 is due at 33.3 ms
  advance(100); // 134 ms: frame 4
  assert.deepEqual(frames, [0, 1, 4]);
  advance(1000);
  assert.equal(player.frame, 9);
  assert.equal(player.playing, false);
  assert.deepEqual(playing, [true, false]);
});

test('a clip loaded to play at once shows frame 1 at the first tick, never a still of frame 0 first', () => {
  const { player, frames, playing, advance } = fakePlayer();
  player.load(10, 30, true);
  assert.deepEqual(frames, []); // nothing drawn before the first tick
  assert.equal(player.playing, true);
  assert.deepEqual(playing, [true]);
  advance(0);
  assert.deepEqual(frames, [1]);
  advance(34); // then on the clip's clock: frame 2 at 33.3 ms more
  assert.deepEqual(frames, [1, 2]);
  advance(1000);
  assert.equal(player.frame, 9);
  assert.equal(player.playing, false);
  // At half speed the first tick is still frame 1, the next one 66.7 ms on.
  const half = fakePlayer();
  half.player.rate = 0.5;
  half.player.load(10, 30, true);
  half.advance(0);
  half.advance(40);
  assert.deepEqual(half.frames, [1]);
  half.advance(30);
  assert.deepEqual(half.frames, [1, 2]);
  // A clip of one frame has nothing to play: it is shown, stopped.
  const one = fakePlayer();
  one.player.load(1, 30, true);
  assert.deepEqual(one.frames, [0]);
  assert.equal(one.player.playing, false);
});

test('pause holds the frame; play resumes from it, and from the start once ended', () => {
  const { player, advance } = fakePlayer();
  player.load(10, 30);
  player.play();
  advance(70);
  player.pause();
  advance(500);
  assert.equal(player.frame, 2);
  player.play();
  advance(34);
  assert.equal(player.frame, 3);
  player.seek(9);
  player.pause();
  player.play();
  assert.equal(player.frame, 0);
});

test('rate scales the clock from the current frame; loop starts over', () => {
  const { player, advance } = fakePlayer();
  player.load(10, 30);
  player.rate = 2;
  player.play();
  advance(100); // 6 frames at double speed
  assert.equal(player.frame, 6);
  player.rate = 0.5;
  assert.equal(player.frame, 6);
  advance(200); // 3 more frames at half speed
  assert.equal(player.frame, 9);
  assert.equal(player.playing, false);
  player.loop = true;
  player.rate = 1;
  player.play();
  advance(340); // 10.2 frames from 0: wrapped to frame 0, still playing
  assert.equal(player.playing, true);
  assert.equal(player.frame, 0);
  advance(100);
  assert.equal(player.frame, 3);
});
