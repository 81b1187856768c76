// make interop: Blender (Debian's package, run headless) imports zhestd's
// avatars and a sign's animation with its own glTF importer, and the bone
// positions it shows agree with the project's forward kinematics
// (tests/meaning/kin.mjs) within 1 mm: at rest and posed at frames of the
// animation, for the default avatar, the compact one, and a VRM 0.x
// figure imported through POST /api/v1/avatars. Not part of make test
// (Blender is large); run `make interop`.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFile, writeFile } from 'node:fs/promises';
import path from 'node:path';

import { request, startServer, zhestd, repoRoot } from '../api/lib.mjs';
import { makeVrm0 } from '../api/vrm0.mjs';
import { forward, frameAngles } from '../meaning/kin.mjs';

const BLENDER = process.env.BLENDER || 'blender';
const TOL = 0.001;
let srv;

before(async () => {
  srv = await startServer();
});
after(async () => { await srv?.stop(); });

const getJson = async (p) => {
  const r = await request(srv.url + p);
  assert.equal(r.status, 200, `${p}: ${r.body}`);
  return r.json();
};

test('Blender imports the avatars and a sign\'s animation with bone positions within 1 mm of the FK', { timeout: 900000 }, async () => {
  const schema = process.env.ZHEST_SCHEMA || path.join(repoRoot, 'schema');
  const token = execFileSync(zhestd, ['token', 'create', 'interop', '--db', path.join(srv.tmp, 'zhest.db'), '--schema', schema],
    { encoding: 'utf8' }).trim();
  const up = await request(`${srv.url}/api/v1/avatars?name=Box`, {
    method: 'POST', headers: { authorization: `Bearer ${token}` }, body: makeVrm0(),
  });
  assert.equal(up.status, 201, up.body.toString());

  const sign = (await getJson(`/api/v1/signs?q=${encodeURIComponent('дякую')}`)).signs[0];
  const jobs = [];
  const expect = {};
  for (const id of ['default', 'compact', 'box']) {
    const skeleton = (await getJson(`/api/v1/avatars/${id}`)).skeleton.bones;
    const motion = await getJson(`/api/v1/signs/${sign.id}/motion?avatar=${id}`);
    const file = path.join(srv.tmp, `${id}.glb`);
    await writeFile(file, (await request(`${srv.url}/api/v1/signs/${sign.id}/animation.glb?avatar=${id}`)).body);
    const n = motion.frames.length;
    const frames = [0, Math.floor(n / 3), Math.floor(n / 2), n - 1];
    jobs.push({ name: id, file, fps: motion.fps, frames });
    const pos = (angles) => Object.fromEntries(forward(skeleton, angles).map((g, i) => [skeleton[i].name, g.t]));
    expect[id] = {
      bones: skeleton.length,
      rest: pos([]),
      frames: Object.fromEntries(frames.map((f) => [f, pos(frameAngles(skeleton, motion, f))])),
    };
  }
  const jobFile = path.join(srv.tmp, 'jobs.json');
  const outFile = path.join(srv.tmp, 'blender.json');
  await writeFile(jobFile, JSON.stringify(jobs));
  execFileSync(BLENDER, ['-b', '-noaudio', '--factory-startup', '--python', path.join(repoRoot, 'tests', 'interop', 'blender_pose.py'),
    '--', jobFile, outFile], { stdio: ['ignore', 'ignore', 'inherit'], timeout: 840000 });
  const got = JSON.parse(await readFile(outFile, 'utf8'));

  const worst = (a, b) => Math.max(...Object.keys(b).map((name) => {
    assert.ok(a[name], `Blender has no bone ${name}`);
    return Math.hypot(...[0, 1, 2].map((k) => a[name][k] - b[name][k]));
  }));
  for (const g of got) {
    const e = expect[g.name];
    assert.equal(g.bones, e.bones, `${g.name}: bones`);
    const restErr = worst(g.rest, e.rest);
    // Blender's importer puts the animation's time 0 at frame 0 (at the
    // scene's 30 fps, set before the import).
    const errs = Object.keys(e.frames).map((f) => worst(g.frames[f], e.frames[f]));
    console.log(`${g.name}: ${g.bones} bones, rest within ${(restErr * 1000).toFixed(3)} mm, ` +
      `posed at frames ${Object.keys(e.frames).join(', ')} within ${errs.map((x) => (x * 1000).toFixed(3)).join(', ')} mm ` +
      `(action ${g.action}, frames ${g.frame_range})`);
    assert.ok(restErr < TOL, `${g.name}: rest ${restErr} m`);
    errs.forEach((x, k) => assert.ok(x < TOL, `${g.name}: frame ${Object.keys(e.frames)[k]} ${x} m`));
  }
});
