// Recorded signs from BVH motion capture: `zhestd sign import` and POST
// /api/v1/signs.bvh store a recording as a sign marked recorded in its
// provenance. Round trip: a sign's motion.bvh imported again plays with
// every bone within 1 mm of the original (the page's FK, web/js/skeleton.js).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import { writeFile } from 'node:fs/promises';
import path from 'node:path';

import { startServer, zhestd, repoRoot } from './lib.mjs';
import { createSkeleton, forwardKinematics, boneEnd } from '../../web/js/skeleton.js';

const schema = process.env.ZHEST_SCHEMA || path.join(repoRoot, 'schema');
let srv;
let token;
let db;

before(async () => {
  srv = await startServer();
  db = path.join(srv.tmp, 'zhest.db');
  token = execFileSync(zhestd, ['token', 'create', 'recorder', '--db', db, '--schema', schema],
    { encoding: 'utf8' }).trim();
});

after(async () => {
  await srv?.stop();
});

const getJson = async (p) => {
  const res = await fetch(srv.url + p);
  assert.equal(res.status, 200, p);
  return res.json();
};

/** The largest distance between the same bone's start or end in two Motion JSONs. */
async function worstBoneDistance(a, b) {
  const avatar = await getJson('/api/v1/avatars/default');
  const skel = createSkeleton(avatar.skeleton);
  assert.deepEqual(a.bones, b.bones);
  assert.equal(a.frames.length, b.frames.length);
  let worst = 0;
  const pose = (row) => new Float32Array(row.map((d) => (d * Math.PI) / 180));
  a.frames.forEach((row, f) => {
    const ga = forwardKinematics(skel, pose(row));
    const gb = forwardKinematics(skel, pose(b.frames[f]));
    skel.bones.forEach((_, i) => {
      const ea = boneEnd(skel, ga, i);
      const eb = boneEnd(skel, gb, i);
      worst = Math.max(worst, Math.hypot(ea[0] - eb[0], ea[1] - eb[1], ea[2] - eb[2]),
        Math.hypot(ga[i][12] - gb[i][12], ga[i][13] - gb[i][13], ga[i][14] - gb[i][14]));
    });
  });
  return worst;
}

test('zhestd sign import: a sign exported as BVH and imported again is the same motion within 1 mm', async () => {
  const original = await getJson('/api/v1/signs/2/motion');
  const bvh = await (await fetch(`${srv.url}/api/v1/signs/2/motion.bvh`)).text();
  const file = path.join(srv.tmp, 'pryvit.bvh');
  await writeFile(file, bvh);
  const r = spawnSync(zhestd, ['sign', 'import', file, '--gloss', 'ЗАПИС', '--word', 'запис', '--word', 'запис привіт',
    '--provenance', 'exported by the test', '--db', db, '--schema', schema], { encoding: 'utf8' });
  assert.equal(r.status, 0, r.stderr);
  const id = Number(r.stdout.trim());
  assert.ok(id > 0, r.stdout);
  const sign = await getJson(`/api/v1/signs/${id}`);
  assert.equal(sign.gloss, 'ЗАПИС');
  assert.deepEqual(sign.words, ['запис', 'запис привіт']);
  assert.match(sign.provenance, /^recorded: motion capture .*pryvit\.bvh \(BVH, 55 joints, 70 frames at 30 fps/);
  assert.match(sign.provenance, /exported by the test$/);
  const again = await getJson(`/api/v1/signs/${id}/motion`);
  const worst = await worstBoneDistance(original, again);
  console.log(`round trip through BVH: largest bone difference ${worst.toExponential(2)} m`);
  assert.ok(worst < 1e-3, `${worst} m`);
  // A recorded sign is a sign like any other: sentences and search find it.
  const seq = await getJson(`/api/v1/sequence?text=${encodeURIComponent('запис')}`);
  assert.equal(seq.segments.find((s) => s.kind === 'sign').sign, id);
});

test('zhestd sign import refuses what it cannot store, saying why', () => {
  const run = (args) => spawnSync(zhestd, ['sign', 'import', ...args, '--db', db, '--schema', schema], { encoding: 'utf8' });
  const missing = run([path.join(srv.tmp, 'nope.bvh'), '--gloss', 'X', '--word', 'x']);
  assert.equal(missing.status, 2);
  assert.match(missing.stderr, /nope\.bvh: No such file/);
  const noGloss = run([path.join(repoRoot, 'README.md'), '--word', 'x']);
  assert.equal(noGloss.status, 2);
  assert.match(noGloss.stderr, /gloss: a gloss of 1 to 64 characters/);
  const notBvh = run([path.join(repoRoot, 'README.md'), '--gloss', 'X', '--word', 'x']);
  assert.equal(notBvh.status, 2);
  assert.match(notBvh.stderr, /bvh: line 1: expected HIERARCHY/);
});

const UNMAPPED = `HIERARCHY
ROOT Root
{
  OFFSET 0 90 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Bone1
  {
    OFFSET 0 10 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 10 0
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.033333333
0 90 0 0 0 0 0 0 0
0 90 0 0 0 0 10 0 0
`;

test('POST /api/v1/signs.bvh: token-guarded, stores a recorded sign, refuses a rig whose bones do not map', async () => {
  const bvh = await (await fetch(`${srv.url}/api/v1/signs/48/motion.bvh`)).text();
  const url = (q) => `${srv.url}/api/v1/signs.bvh?${new URLSearchParams(q)}`;
  const q = { gloss: 'ДЯКУЮ-ЗАПИС', words: 'дякую запис,спасибі запис', provenance: 'the API test' };
  const none = await fetch(url(q), { method: 'POST', body: bvh });
  assert.equal(none.status, 401);
  const auth = { authorization: `Bearer ${token}` };
  const res = await fetch(url(q), { method: 'POST', body: bvh, headers: auth });
  assert.equal(res.status, 201);
  const sign = await res.json();
  assert.equal(res.headers.get('location'), `/api/v1/signs/${sign.id}`);
  assert.deepEqual(sign.words, ['дякую запис', 'спасибі запис']);
  assert.match(sign.provenance, /^recorded: motion capture uploaded to POST \/api\/v1\/signs\.bvh/);
  const worst = await worstBoneDistance(await getJson('/api/v1/signs/48/motion'), await getJson(`/api/v1/signs/${sign.id}/motion`));
  assert.ok(worst < 1e-3, `${worst} m`);

  const before = (await getJson('/api/v1/health')).signs;
  const bad = await fetch(url(q), { method: 'POST', body: UNMAPPED, headers: auth });
  assert.equal(bad.status, 400);
  const err = (await bad.json()).error;
  assert.equal(err.field, 'bvh');
  assert.match(err.message, /do not map to the bones signing needs \(hips, leftUpperArm, .*rightHand\)/);
  assert.match(err.message, /joints that match no bone: Root, Bone1/);
  for (const [query, field] of [[{ ...q, gloss: '' }, 'gloss'], [{ gloss: 'X' }, 'words'], [{ ...q, avatar: 'nobody' }, 'avatar']]) {
    const r = await fetch(url(query), { method: 'POST', body: bvh, headers: auth });
    assert.equal(r.status, 400);
    assert.equal((await r.json()).error.field, field);
  }
  const notBvh = await fetch(url(q), { method: 'POST', body: '{"json": true}', headers: auth });
  assert.equal(notBvh.status, 400);
  assert.match((await notBvh.json()).error.message, /expected HIERARCHY/);
  assert.equal((await getJson('/api/v1/health')).signs, before, 'nothing was written');
});
