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
