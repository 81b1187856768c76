// The /api/v1 routes of the foundation: health, avatars, the GLB, the
// dictionary and motions, against a real zhestd with a fresh database.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer } from './lib.mjs';

let srv;
const json = async (path, init) => {
  const res = await fetch(srv.url + path, init);
  return { status: res.status, headers: res.headers, body: await res.json() };
};

before(async () => { srv = await startServer({ fresh: true }); }); // the first start seeds
after(async () => { await srv.stop(); });

test('health reports the seeded dictionary', async () => {
  const { status, body } = await json('/api/v1/health');
  assert.equal(status, 200);
  assert.equal(body.status, 'ok');
  assert.match(body.version, /^\d+\.\d+\.\d+$/);
  assert.ok(body.signs >= 4, `signs: ${body.signs}`);
});

test('the default avatar is listed and described', async () => {
  const list = await json('/api/v1/avatars');
  assert.equal(list.status, 200);
  const def = list.body.avatars.find((a) => a.id === 'default');
  assert.ok(def, 'default avatar listed');
  assert.equal(def.model, '/api/v1/avatars/default/model.glb');

  const { status, body } = await json('/api/v1/avatars/default');
  assert.equal(status, 200);
  const bones = body.skeleton.bones;
  assert.equal(bones.length, 55);
  const names = new Set(bones.map((b) => b.name));
  for (const n of ['hips', 'head', 'jaw', 'leftEye', 'rightHand', 'leftThumbDistal', 'rightLittleDistal', 'leftToes'])
    assert.ok(names.has(n), n);
  bones.forEach((b, i) => {
    assert.ok(b.parent < i && b.parent >= (i === 0 ? -1 : 0), `${b.name} parent ${b.parent}`);
    assert.match(b.order, /^(XYZ|XZY|YXZ|YZX|ZXY|ZYX)$/);
    assert.equal(b.offset.length, 3);
    assert.equal(b.tail.length, 3);
  });
  assert.ok(body.morphs.length >= 12);
  for (const m of body.morphs) assert.match(m, /^[a-z]+[A-Za-z]*$/);
  for (const s of ['brows', 'eyes', 'mouth', 'cheeks']) {
    assert.ok(body.morph_segments[s]?.length > 0, s);
    for (const m of body.morph_segments[s]) assert.ok(body.morphs.includes(m), m);
  }
  assert.ok(body.capsules.some((c) => c.bone === 'leftLowerArm' && c.radius > 0.02 && c.radius < 0.08));
  assert.ok(body.mesh.triangles >= 10000);
});

test('model.glb is a glTF binary', async () => {
  const res = await fetch(srv.url + '/api/v1/avatars/default/model.glb');
  assert.equal(res.status, 200);
  assert.equal(res.headers.get('content-type'), 'model/gltf-binary');
  const buf = Buffer.from(await res.arrayBuffer());
  assert.equal(buf.toString('latin1', 0, 4), 'glTF');
  assert.equal(buf.readUInt32LE(4), 2);
  assert.equal(buf.readUInt32LE(8), buf.length);
});

test('an unknown avatar is a 404 naming the id', async () => {
  for (const path of ['/api/v1/avatars/nobody', '/api/v1/avatars/nobody/model.glb']) {
    const { status, body } = await json(path);
    assert.equal(status, 404);
    assert.equal(body.error.code, 'unknown_avatar');
    assert.equal(body.error.field, 'id');
  }
});

test('the dictionary lists the neutral posture and the demonstrations', async () => {
  const { status, body } = await json('/api/v1/signs?limit=200');
  assert.equal(status, 200);
  assert.ok(body.total >= 4);
  const posture = body.signs.find((s) => s.kind === 'posture');
  assert.ok(posture, 'neutral posture');
  assert.equal(posture.gloss, 'ПОЧАТКОВЕ ПОЛОЖЕННЯ');
  const demos = body.signs.filter((s) => s.demo);
  assert.ok(demos.length >= 2 && demos.length <= 3, `demos: ${demos.length}`);
  for (const d of demos) assert.equal(d.verified, false);
});

test('search is a case-insensitive prefix match on words and glosses', async () => {
  const fold = (s) => s.toLowerCase();
  let first;
  for (const q of ['прив', 'ПРИВ', 'Привіт']) {
    const { body } = await json('/api/v1/signs?q=' + encodeURIComponent(q));
    const glosses = body.signs.map((s) => s.gloss);
    assert.ok(glosses.includes('ВІТАННЯ'), `${q}: ${glosses}`);
    for (const s of body.signs)
      assert.ok([s.gloss, ...s.words].some((w) => fold(w).startsWith(fold(q))), `${q} found ${s.gloss}`);
    assert.equal(body.total, body.signs.length);
    first ??= glosses;
    if (q !== 'Привіт') assert.deepEqual(glosses, first, 'case does not matter');
  }
  const alt = await json('/api/v1/signs?q=' + encodeURIComponent('здрастуйте'));
  assert.ok(alt.body.signs.some((s) => s.gloss === 'ВІТАННЯ'), 'found by another of its words');
  const none = await json('/api/v1/signs?q=' + encodeURIComponent('щось'));
  assert.equal(none.body.total, 0);
  assert.deepEqual(none.body.signs, []);
});

test('search pages with limit and offset', async () => {
  const all = (await json('/api/v1/signs?limit=200')).body;
  const page = (await json('/api/v1/signs?limit=2&offset=1')).body;
  assert.equal(page.limit, 2);
  assert.equal(page.offset, 1);
  assert.equal(page.total, all.total);
  assert.deepEqual(page.signs.map((s) => s.id), all.signs.slice(1, 3).map((s) => s.id));
});

test('bad search parameters are 400s naming the field', async () => {
  for (const [qs, field] of [['limit=0', 'limit'], ['limit=abc', 'limit'], ['limit=100000', 'limit'],
    ['offset=-1', 'offset'], ['offset=1e3', 'offset'], ['q=%FF%FE', 'q']]) {
    const { status, body } = await json('/api/v1/signs?' + qs);
    assert.equal(status, 400, qs);
    assert.equal(body.error.field, field, qs);
  }
});

test('a sign has its provenance; unknown ids are 404s', async () => {
  const list = (await json('/api/v1/signs?q=' + encodeURIComponent('так'))).body;
  const { status, body } = await json('/api/v1/signs/' + list.signs[0].id);
  assert.equal(status, 200);
  assert.equal(body.gloss, 'ТАК');
  assert.match(body.provenance, /demonstration/i);
  assert.equal(body.hand_keyed, true);
  for (const id of ['999999', '0', 'abc', '-1', '1.5', '99999999999999999999']) {
    const r = await json('/api/v1/signs/' + id);
    assert.equal(r.status, 404, id);
    assert.equal(r.body.error.code, 'unknown_sign', id);
  }
});

test('a motion is Motion JSON that starts and ends in the neutral posture', async () => {
  const signs = (await json('/api/v1/signs')).body.signs;
  const neutral = (await json(`/api/v1/signs/${signs.find((s) => s.kind === 'posture').id}/motion`)).body;
  const bones = (await json('/api/v1/avatars/default')).body.skeleton.bones.map((b) => b.name);
  assert.equal(neutral.frames.length, 1);
  for (const s of signs.filter((x) => x.demo)) {
    const { status, body } = await json(`/api/v1/signs/${s.id}/motion?avatar=default`);
    assert.equal(status, 200);
    assert.equal(body.fps, 30);
    assert.equal(body.avatar, 'default');
    assert.deepEqual(body.bones, bones);
    assert.ok(body.frames.length >= 30, `${s.gloss}: ${body.frames.length} frames`);
    for (const f of body.frames) {
      assert.equal(f.length, bones.length * 3);
      for (const a of f) assert.ok(Number.isFinite(a) && Math.abs(a) <= 180);
    }
    assert.deepEqual(body.frames[0], neutral.frames[0], 'starts in the neutral posture');
    assert.deepEqual(body.frames.at(-1), neutral.frames[0], 'ends in the neutral posture');
    const mid = body.frames[Math.floor(body.frames.length / 2)];
    assert.notDeepEqual(mid, neutral.frames[0], 'moves');
    assert.equal(body.morphs.frames.length, body.frames.length);
    assert.ok(body.morphs.names.length >= 12);
    assert.deepEqual(body.segments, [{ kind: 'sign', sign: s.id, gloss: s.gloss, start: 0, end: body.frames.length - 1 }]);
  }
});

test('a motion for an unknown avatar is a 400 naming avatar', async () => {
  const id = (await json('/api/v1/signs')).body.signs[0].id;
  const { status, body } = await json(`/api/v1/signs/${id}/motion?avatar=ghost`);
  assert.equal(status, 400);
  assert.equal(body.error.field, 'avatar');
});

test('wrong methods are 405 with Allow, unknown routes 404', async () => {
  const r = await json('/api/v1/health', { method: 'DELETE' });
  assert.equal(r.status, 405);
  assert.equal(r.body.error.code, 'method_not_allowed');
  assert.match(r.headers.get('allow'), /GET/);
  for (const path of ['/api/v1/nothing', '/api/v2/health', '/api/v1/signs/1/motion/extra', '/api/v1/']) {
    const n = await json(path);
    assert.equal(n.status, 404, path);
    assert.equal(n.body.error.code, 'not_found', path);
  }
});
