// Motion out of zhest in other formats, from a real zhestd: motion.bvh read
// by this file's own BVH reader (written from the format's description:
// T(offset or position channels) · rotations in the listed order, degrees)
// lands every bone where the page's FK (web/js/skeleton.js) puts it for the
// Motion JSON; animation.glb passes the Khronos validator.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';

import { fileServer } from './lib.mjs';
import { createSkeleton, forwardKinematics } from '../../web/js/skeleton.js';

const require = createRequire(import.meta.url);
const validator = require('gltf-validator');

const srv = fileServer();

/** {joints: [{name, parent, offset, channels, end}], frameTime, frames: [[...]]} */
function parseBvh(text) {
  const tok = text.split(/\s+/).filter(Boolean);
  let i = 0;
  const joints = [];
  const stack = [];
  assert.equal(tok[i++], 'HIERARCHY');
  do {
    const t = tok[i++];
    if (t === 'ROOT' || t === 'JOINT') {
      joints.push({ name: tok[i++], parent: stack.at(-1) ?? -1, channels: [], end: null });
      assert.equal(tok[i++], '{');
      stack.push(joints.length - 1);
    } else if (t === 'End') {
      assert.deepEqual(tok.slice(i, i + 3), ['Site', '{', 'OFFSET']);
      joints[stack.at(-1)].end = tok.slice(i + 3, i + 6).map(Number);
      assert.equal(tok[i + 6], '}');
      i += 7;
    } else if (t === 'OFFSET') {
      joints[stack.at(-1)].offset = tok.slice(i, i + 3).map(Number);
      i += 3;
    } else if (t === 'CHANNELS') {
      const n = Number(tok[i++]);
      joints[stack.at(-1)].channels = tok.slice(i, i + n);
      i += n;
    } else {
      assert.equal(t, '}');
      stack.pop();
    }
  } while (stack.length);
  assert.deepEqual(tok.slice(i, i + 2), ['MOTION', 'Frames:']);
  const nframes = Number(tok[i + 2]);
  assert.deepEqual(tok.slice(i + 3, i + 5), ['Frame', 'Time:']);
  const frameTime = Number(tok[i + 5]);
  const values = tok.slice(i + 6).map(Number);
  const width = joints.reduce((n, j) => n + j.channels.length, 0);
  assert.equal(values.length, nframes * width);
  const frames = [];
  for (let f = 0; f < nframes; f++) frames.push(values.slice(f * width, (f + 1) * width));
  return { joints, frameTime, frames };
}

/** 3x3 rotation about axis 'X' | 'Y' | 'Z' by deg, row-major. */
function axisRotation(axis, deg) {
  const a = (deg * Math.PI) / 180;
  const c = Math.cos(a);
  const s = Math.sin(a);
  if (axis === 'X') return [[1, 0, 0], [0, c, -s], [0, s, c]];
  if (axis === 'Y') return [[c, 0, s], [0, 1, 0], [-s, 0, c]];
  return [[c, -s, 0], [s, c, 0], [0, 0, 1]];
}

const mul = (a, b) => a.map((row) => [0, 1, 2].map((c) => row[0] * b[0][c] + row[1] * b[1][c] + row[2] * b[2][c]));
const apply = (m, v) => m.map((row) => row[0] * v[0] + row[1] * v[1] + row[2] * v[2]);

/** Every joint's world position in frame f of a parsed BVH. */
function bvhPositions(bvh, f) {
  const world = [];
  let at = 0;
  for (const j of bvh.joints) {
    const t = [...j.offset];
    let r = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
    for (const ch of j.channels) {
      const v = bvh.frames[f][at++];
      if (ch.endsWith('position')) t['XYZ'.indexOf(ch[0])] = v;
      else r = mul(r, axisRotation(ch[0], v));
    }
    if (j.parent < 0) {
      world.push({ p: t, r });
    } else {
      const p = world[j.parent];
      const q = apply(p.r, t);
      world.push({ p: [p.p[0] + q[0], p.p[1] + q[1], p.p[2] + q[2]], r: mul(p.r, r) });
    }
  }
  return world;
}

async function getJson(path) {
  const res = await fetch(`${srv.url}${path}`);
  assert.equal(res.status, 200, path);
  return res.json();
}

async function compareBvh(bvhPath, jsonPath) {
  const res = await fetch(`${srv.url}${bvhPath}`);
  assert.equal(res.status, 200);
  assert.match(res.headers.get('content-type'), /^text\/plain/);
  const bvh = parseBvh(await res.text());
  const motion = await getJson(jsonPath);
  const avatar = await getJson('/api/v1/avatars/default');
  const skel = createSkeleton(avatar.skeleton);
  const bones = avatar.skeleton.bones;
  assert.equal(bvh.joints.length, 55);
  assert.deepEqual([...bvh.joints.map((j) => j.name)].sort(), [...bones.map((b) => b.name)].sort());
  for (const j of bvh.joints) {
    const b = bones[skel.index.get(j.name)];
    const rot = j.channels.filter((c) => c.endsWith('rotation')).map((c) => c[0]).join('');
    assert.equal(rot, b.order, `${j.name}: channels in the bone's order`);
    assert.equal(bvh.joints[j.parent]?.name, bones[b.parent]?.name, `${j.name}: parent`);
    const isLeaf = !bones.some((c) => c.parent === skel.index.get(j.name));
    assert.deepEqual(j.end, isLeaf ? b.tail.map((v) => Number(v.toFixed(6))) : null, `${j.name}: End Site at the tail`);
  }
  assert.equal(bvh.frames.length, motion.frames.length);
  assert.ok(Math.abs(bvh.frameTime - 1 / motion.fps) < 1e-6);
  let worst = 0;
  for (let f = 0; f < motion.frames.length; f++) {
    const pose = new Float32Array(motion.frames[f].map((d) => (d * Math.PI) / 180));
    const fk = forwardKinematics(skel, pose);
    bvhPositions(bvh, f).forEach((w, k) => {
      const g = fk[skel.index.get(bvh.joints[k].name)];
      worst = Math.max(worst, Math.hypot(w.p[0] - g[12], w.p[1] - g[13], w.p[2] - g[14]));
    });
  }
  console.log(`${bvhPath}: ${bvh.frames.length} frames, largest joint difference ${worst.toExponential(2)} m`);
  assert.ok(worst < 1e-3, `${worst} m`);
}

test('motion.bvh of a sign: the 55 bones, their orders and tails, and the pose of the Motion JSON', async () => {
  await compareBvh('/api/v1/signs/2/motion.bvh', '/api/v1/signs/2/motion');
});

test('motion.bvh of a sequence, by GET and POST, is the sequence of the Motion JSON', async () => {
  await compareBvh('/api/v1/sequence/motion.bvh?signs=48,60&speed=1.5', '/api/v1/sequence?signs=48,60&speed=1.5');
  const post = await fetch(`${srv.url}/api/v1/sequence/motion.bvh`, { method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify({ signs: [48, 60], speed: 1.5 }) });
  const get = await fetch(`${srv.url}/api/v1/sequence/motion.bvh?signs=48,60&speed=1.5`);
  assert.equal(await post.text(), await get.text());
  const bad = await fetch(`${srv.url}/api/v1/sequence/motion.bvh?signs=999999`);
  assert.equal(bad.status, 400);
  assert.equal((await bad.json()).error.field, 'signs[0]');
});

test('animation.glb and animation.vrma pass the glTF validator without errors and carry one animation', async () => {
  for (const path of ['/api/v1/signs/48/animation.glb', '/api/v1/sequence/animation.glb?text=мама',
    '/api/v1/signs/48/animation.vrma', '/api/v1/sequence/animation.vrma?signs=48,60']) {
    const res = await fetch(`${srv.url}${encodeURI(path)}`);
    assert.equal(res.status, 200);
    assert.match(res.headers.get('content-type'), /^model\/gltf-binary/);
    const bytes = new Uint8Array(await res.arrayBuffer());
    const report = await validator.validateBytes(bytes, { uri: 'animation.glb', maxIssues: 100 });
    const { numErrors, messages } = report.issues;
    console.log(`${path}: ${bytes.length} bytes, ${numErrors} errors, ${report.issues.numWarnings} warnings`);
    assert.equal(numErrors, 0, JSON.stringify(messages.filter((m) => m.severity === 0), null, 1));
    assert.equal(report.info.animationCount, 1);
  }
  const missing = await fetch(`${srv.url}/api/v1/signs/999999/animation.glb`);
  assert.equal(missing.status, 404);
});
