// Recorded clips re-estimate koef (paper §5): `zhestd clip import` stores a
// recorded transition, and transitions in sentences take the new tempo
// after a restart; the default koef (8 frames per metre) holds until then.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import { mkdtemp, rm, writeFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { startServer, zhestd, repoRoot } from './lib.mjs';

const schema = process.env.ZHEST_SCHEMA || path.join(repoRoot, 'schema');
const getJson = async (srv, p) => (await fetch(srv.url + p)).json();

test('a recorded clip twice as slow as the default tempo doubles koef and the transitions', async () => {
  const dir = await mkdtemp(path.join(os.tmpdir(), 'zhest-clips-'));
  const db = path.join(dir, 'zhest.db');
  try {
    let srv = await startServer({ db });
    const health = await getJson(srv, '/api/v1/health');
    assert.equal(health.koef, 8); // TRANSITION_KOEF_DEFAULT
    assert.equal(health.clips, 0);
    const seq = await getJson(srv, `/api/v1/sequence?signs=${encodeURIComponent('ДЯКУЮ')}`);
    const t = seq.segments[1];
    assert.equal(t.kind, 'transition');
    await srv.stop();

    // The same transition, recorded at half the speed: every frame twice.
    const span = seq.frames.slice(t.start - 1, t.end + 2);
    const clip = { fps: 30, bones: seq.bones, frames: span.flatMap((f) => [f, f]).slice(1) };
    const file = path.join(dir, 'clip.json');
    await writeFile(file, JSON.stringify(clip));
    const out = execFileSync(zhestd, ['clip', 'import', file, '--name', 'slow', '--db', db, '--schema', schema], { encoding: 'utf8' });
    const koef = Number(/koef ([\d.]+)/.exec(out)[1]);
    assert.ok(koef > 1.6 * health.koef && koef < 2.4 * health.koef, out);

    srv = await startServer({ db });
    const after = await getJson(srv, '/api/v1/health');
    assert.equal(after.clips, 1);
    assert.ok(Math.abs(after.koef - koef) < 0.01);
    const slower = await getJson(srv, `/api/v1/sequence?signs=${encodeURIComponent('ДЯКУЮ')}`);
    const t2 = slower.segments[1];
    const ratio = (t2.end - t2.start + 1) / (t.end - t.start + 1);
    assert.ok(ratio > 1.6 && ratio < 2.4, `transition ${t.end - t.start + 1} -> ${t2.end - t2.start + 1} frames`);
    await srv.stop();
  } finally {
    await rm(dir, { recursive: true, force: true });
  }
});

test('bad clips are refused with the field named, and nothing is stored', async () => {
  const dir = await mkdtemp(path.join(os.tmpdir(), 'zhest-clips-'));
  const db = path.join(dir, 'zhest.db');
  try {
    const srv = await startServer({ db });
    await srv.stop();
    for (const [clip, field] of [[{ fps: 0, bones: ['hips'], frames: [[0, 0, 0], [0, 0, 1]] }, 'fps'],
      [{ fps: 30, bones: ['hips'], frames: [[0, 0, 0]] }, 'frames'],
      [{ fps: 30, bones: ['hips'], frames: [[0, 0, 0], [0, 0]] }, 'frames[1]'],
      [{ fps: 30, bones: ['hips'], frames: [[0, 0, 0], [0, 'x', 0]] }, 'frames[1][1]'],
      // Names of another rig would import silently as the rest pose.
      [{ fps: 30, bones: ['Hips', 'LeftArm'], frames: [[0, 0, 0, 0, 0, 0], [0, 0, 1, 0, 0, 1]] },
        'not bones of the avatar: Hips (bones[0]), LeftArm (bones[1])'],
      [{ fps: 30, bones: ['hips', 'LeftArm'], frames: [[0, 0, 0, 0, 0, 0], [0, 0, 1, 0, 0, 1]] },
        'not bones of the avatar: LeftArm (bones[1])']]) {
      const file = path.join(dir, 'bad.json');
      await writeFile(file, JSON.stringify(clip));
      const r = spawnSync(zhestd, ['clip', 'import', file, '--db', db, '--schema', schema], { encoding: 'utf8' });
      assert.equal(r.status, 2, r.stderr);
      assert.ok(r.stderr.includes(field), r.stderr);
    }
    const again = await startServer({ db });
    assert.equal((await getJson(again, '/api/v1/health')).clips, 0);
    await again.stop();
  } finally {
    await rm(dir, { recursive: true, force: true });
  }
});

// A BVH rig of the dance-capture family (Mixamo's names without a prefix,
// centimetres, T-pose, ZXY), both arms and the spine; `move(f)` gives the
// left forearm's Y rotation at frame f, every other channel 0.
function danceBvh(fps, nframes, move) {
  const joints = [['Hips', null, [0, 95, 0]], ['Spine', 'Hips', [0, 10, 0]], ['Spine1', 'Spine', [0, 12, 0]],
    ['Spine2', 'Spine1', [0, 12, 0]], ['Neck', 'Spine2', [0, 14, 0]], ['Head', 'Neck', [0, 9, 0], [0, 18, 0]]];
  for (const [side, s] of [['Left', 1], ['Right', -1]]) {
    joints.push([`${side}Shoulder`, 'Spine2', [2.5 * s, 11.5, 0]], [`${side}Arm`, `${side}Shoulder`, [15.5 * s, 1.5, 0]],
      [`${side}ForeArm`, `${side}Arm`, [28 * s, 0, 0]], [`${side}Hand`, `${side}ForeArm`, [25 * s, 0, 0], [9 * s, 0, 0]]);
  }
  return rigBvh(joints, fps, nframes, (j, f) => (joints[j][0] === 'LeftForeArm' ? [0, 0, move(f)] : [0, 0, 0]));
}

// BVH text of joints [name, parent, offset, end site?] (parents first),
// root with position channels; rot(j, f) gives joint j's Z, X, Y degrees.
function rigBvh(joints, fps, nframes, rot) {
  const write = (j, pad) => {
    const [name, parent, off, end] = joints[j];
    let t = `${pad}${parent ? 'JOINT' : 'ROOT'} ${name}\n${pad}{\n${pad}  OFFSET ${off.join(' ')}\n` +
      `${pad}  CHANNELS ${parent ? 3 : 6}${parent ? '' : ' Xposition Yposition Zposition'} Zrotation Xrotation Yrotation\n`;
    joints.forEach((k, i) => { if (k[1] === name) t += write(i, pad + '  '); });
    if (end) t += `${pad}  End Site\n${pad}  {\n${pad}    OFFSET ${end.join(' ')}\n${pad}  }\n`;
    return `${t}${pad}}\n`;
  };
  const rows = [];
  for (let f = 0; f < nframes; f++) rows.push([...joints[0][2], ...joints.flatMap((_, j) => rot(j, f))].join(' '));
  return `HIERARCHY\n${write(0, '')}MOTION\nFrames: ${nframes}\nFrame Time: ${1 / fps}\n${rows.join('\n')}\n`;
}

test('a BVH clip feeds koef as the same motion in Motion JSON does; a rig that does not map is refused', async () => {
  const dir = await mkdtemp(path.join(os.tmpdir(), 'zhest-clips-'));
  const db = path.join(dir, 'zhest.db');
  const clip = (file) => spawnSync(zhestd, ['clip', 'import', file, '--db', db, '--schema', schema], { encoding: 'utf8' });
  const koefOf = (r) => Number(/koef ([\d.]+)/.exec(r.stdout)[1]);
  try {
    const srv = await startServer({ db });
    await srv.stop();
    // The left forearm turns 90 degrees about the vertical in a third of a
    // second. The default skeleton's farthest bone end past the elbow is the
    // middle fingertip, 0.44 m out along the arm and 0.01 m forward
    // (skeleton.c: elbow x 0.46, middle distal 0.877 + 0.023, z 0.01), so it
    // travels the chord L = 2 r sin(45°): koef = 10 frames / L.
    const expected = 10 / (2 * Math.hypot(0.44, 0.01) * Math.sin(Math.PI / 4));
    // Recorded at 60 fps: 21 frames, resampled to 11 at 30.
    await writeFile(path.join(dir, 'turn.bvh'), danceBvh(60, 21, (f) => 90 * f / 20));
    const fromBvh = clip(path.join(dir, 'turn.bvh'));
    assert.equal(fromBvh.status, 0, fromBvh.stderr);
    assert.match(fromBvh.stdout, /from 1 recorded clip$/m);
    assert.ok(Math.abs(koefOf(fromBvh) - expected) < 0.01, `${fromBvh.stdout} vs ${expected}`);

    // Joints of no rig we know: refused with their names, nothing stored.
    await writeFile(path.join(dir, 'odd.bvh'), rigBvh([['Root', null, [0, 90, 0]], ['Bone1', 'Root', [0, 10, 0]],
      ['Bone2', 'Bone1', [0, 10, 0], [0, 10, 0]]], 30, 3, (j, f) => [0, 0, 10 * f]));
    const odd = clip(path.join(dir, 'odd.bvh'));
    assert.equal(odd.status, 2, odd.stderr);
    assert.match(odd.stderr, /bvh: .*hips, leftUpperArm, leftLowerArm, leftHand.*Root, Bone1, Bone2/);

    // The same turn as Motion JSON at 30 fps: the estimate over both is the
    // same koef, and the count shows the refused clip was not stored.
    await writeFile(path.join(dir, 'turn.json'), JSON.stringify({
      fps: 30, bones: ['leftLowerArm'], frames: Array.from({ length: 11 }, (_, f) => [0, 9 * f, 0]) }));
    const fromJson = clip(path.join(dir, 'turn.json'));
    assert.equal(fromJson.status, 0, fromJson.stderr);
    assert.match(fromJson.stdout, /from 2 recorded clips$/m);
    assert.ok(Math.abs(koefOf(fromJson) - expected) < 0.01, `${fromJson.stdout} vs ${expected}`);
    console.log(`koef by hand ${expected.toFixed(4)}, from the BVH clip ${koefOf(fromBvh)}, with the JSON clip ${koefOf(fromJson)}; refused: ${odd.stderr.trim()}`);
  } finally {
    await rm(dir, { recursive: true, force: true });
  }
});
