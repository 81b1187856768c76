// Authoring and the inventory: GET /api/v1/inventory, and POST, PUT and
// DELETE /api/v1/signs with bearer tokens made by `zhestd token create`,
// against a real zhestd with a fresh database.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import path from 'node:path';
import { startServer, zhestd, repoRoot } from './lib.mjs';

let srv;
let token;

const call = async (method, p, { body, auth = token, raw } = {}) => {
  const headers = { 'content-type': 'application/json' };
  if (auth) headers.authorization = `Bearer ${auth}`;
  const res = await fetch(srv.url + p, { method, headers, body: raw ?? (body && JSON.stringify(body)) });
  const text = await res.text();
  return { status: res.status, headers: res.headers, body: text ? JSON.parse(text) : null };
};

const description = (level = 'chest') => ({
  phases: [{
    dominant: { handshape: 'flat', palm: 'self', fingers: 'left', location: { level, side: 'centre', contact: false } },
    movement: { direction: 'down', size: 0.08, repeat: 2 },
    face: { brows: 'raised' },
  }],
});
const entry = (over = {}) => ({
  gloss: 'ТЕСТ', words: ['тест', 'перевірка'], kind: 'sign', description: description(),
  provenance: 'written by the API test', ...over,
});

before(async () => {
  srv = await startServer();
  token = execFileSync(zhestd, ['token', 'create', 'api-test', '--db', path.join(srv.tmp, 'zhest.db'),
    '--schema', path.join(repoRoot, 'schema')], { encoding: 'utf8' }).trim();
});
after(async () => { await srv.stop(); });

test('a token is printed once and looks random', () => {
  assert.match(token, /^zt_[0-9a-f]{64}$/);
});

test('the inventory has every set of the paper with uk and en labels', async () => {
  const { status, headers, body } = await call('GET', '/api/v1/inventory', { auth: null });
  assert.equal(status, 200);
  assert.equal(headers.get('access-control-allow-origin'), '*');
  for (const set of ['fingers', 'finger_states', 'mutual_positions', 'palm_orientations', 'palm_relations',
    'finger_directions', 'finger_relations', 'location_levels', 'location_sides', 'movement_directions',
    'movement_paths', 'movement_speeds']) {
    assert.ok(body.sets[set]?.length > 0, set);
    for (const m of body.sets[set]) {
      assert.match(m.id, /^[a-z_]+$/);
      assert.match(m.uk, /[а-яіїєґ]/i, `${set}.${m.id} uk`);
      assert.ok(m.en.length > 0);
    }
  }
  // the paper's five, then the two double bendings that HamNoSys writes (hamdoublebent, hamdoublehooked)
  assert.deepEqual(body.sets.finger_states.map((m) => m.id),
    ['straight', 'straight_horizontal', 'bent', 'half_bent', 'pressed', 'double_bent', 'double_hooked']);
  assert.equal(body.sets.location_levels.length, 12);
  // the paper's 15, and the 8 diagonals out of the frontal plane that HamNoSys writes (ol ... di)
  assert.equal(body.sets.movement_directions.length, 23);
  assert.deepEqual(body.sets.movement_directions.slice(15).map((m) => m.id), ['away_left', 'away_right',
    'self_left', 'self_right', 'up_away', 'up_self', 'down_away', 'down_self']);
  const shapes = new Set(body.handshapes.map((h) => h.id));
  for (const h of ['fist', 'flat', 'index', 'index_middle', 'v', 'four', 'pinch', 'all_pinch', 'open_pinch', 'c', 'open_c', 'flat_c'])
    assert.ok(shapes.has(h), h);
});

test('writes need a token: 401 without, 403 with a wrong one, no CORS grant', async () => {
  const none = await call('POST', '/api/v1/signs', { body: entry(), auth: null });
  assert.equal(none.status, 401);
  assert.equal(none.body.error.code, 'unauthorized');
  assert.equal(none.headers.get('access-control-allow-origin'), null);
  const wrong = await call('POST', '/api/v1/signs', { body: entry(), auth: 'zt_' + '0'.repeat(64) });
  assert.equal(wrong.status, 403);
  assert.equal(wrong.body.error.code, 'forbidden');
  const notBearer = await fetch(srv.url + '/api/v1/signs', { method: 'POST', headers: { authorization: `Basic ${token}`, 'content-type': 'application/json' }, body: '{}' });
  assert.equal(notBearer.status, 401);
});

test('POST makes a sign: 201, Location, synthesised motion, searchable', async () => {
  const made = await call('POST', '/api/v1/signs', { body: entry() });
  assert.equal(made.status, 201, JSON.stringify(made.body));
  assert.equal(made.headers.get('location'), `/api/v1/signs/${made.body.id}`);
  assert.equal(made.body.revision, 1);
  assert.equal(made.body.verified, false);
  assert.deepEqual(made.body.description, description());
  const motion = await call('GET', `/api/v1/signs/${made.body.id}/motion`, { auth: null });
  assert.equal(motion.status, 200);
  assert.ok(motion.body.frames.length > 20);
  const browsUp = motion.body.morphs.names.indexOf('browInnerUp');
  assert.ok(motion.body.morphs.frames.some((f) => f[browsUp] > 0.5), 'the face moves');
  const found = await call('GET', '/api/v1/signs?q=' + encodeURIComponent('ПЕРЕВ'), { auth: null });
  assert.deepEqual(found.body.signs.map((s) => s.id), [made.body.id]);
});

test('PUT changes it: the revision increases and the motion follows', async () => {
  const made = await call('POST', '/api/v1/signs', { body: entry({ gloss: 'ЗМІНА', words: ['зміна'] }) });
  const before = await call('GET', `/api/v1/signs/${made.body.id}/motion`, { auth: null });
  const put = await call('PUT', `/api/v1/signs/${made.body.id}`, { body: entry({ gloss: 'ЗМІНА', words: ['зміна', 'інша'], description: description('forehead') }) });
  assert.equal(put.status, 200, JSON.stringify(put.body));
  assert.equal(put.body.revision, 2);
  assert.deepEqual(put.body.words, ['зміна', 'інша']);
  const after = await call('GET', `/api/v1/signs/${made.body.id}/motion`, { auth: null });
  assert.notDeepEqual(after.body.frames[0], before.body.frames[0]);
  assert.notEqual(after.headers.get('etag'), before.headers.get('etag'));
});

test('DELETE removes it: 204, then 404; the neutral posture stays', async () => {
  const made = await call('POST', '/api/v1/signs', { body: entry({ gloss: 'ГЕТЬ', words: ['геть'] }) });
  const del = await call('DELETE', `/api/v1/signs/${made.body.id}`);
  assert.equal(del.status, 204);
  assert.equal((await call('GET', `/api/v1/signs/${made.body.id}`)).status, 404);
  assert.equal((await call('DELETE', `/api/v1/signs/${made.body.id}`)).status, 404);
  const posture = (await call('GET', '/api/v1/signs')).body.signs.find((s) => s.kind === 'posture');
  const keep = await call('DELETE', `/api/v1/signs/${posture.id}`);
  assert.equal(keep.status, 409);
  assert.equal((await call('PUT', `/api/v1/signs/${posture.id}`, { body: entry() })).status, 409);
});

test('bad bodies are 400s naming the field, and write nothing', async () => {
  const count = async () => (await call('GET', '/api/v1/signs?limit=1')).body.total;
  const total = await count();
  const cases = [
    [{ raw: '{"gloss": ' }, null, 'invalid_json'],
    [{ raw: '[1,2]' }, null, 'invalid'],
    [{ raw: '{"gloss":"А","gloss":"Б"}' }, null, 'invalid_json'],
    [{ body: entry({ gloss: '' }) }, 'gloss'],
    [{ body: entry({ gloss: 'Я'.repeat(65) }) }, 'gloss'],
    [{ body: entry({ words: [] }) }, 'words'],
    [{ body: entry({ words: ['ok', 5] }) }, 'words[1]'],
    [{ body: entry({ kind: 'posture' }) }, 'kind'],
    [{ body: entry({ provenance: undefined }) }, 'provenance'],
    [{ body: entry({ verified: 'yes' }) }, 'verified'],
    [{ body: entry({ colour: 'red' }) }, 'colour'],
    [{ body: entry({ description: undefined }) }, 'description'],
    [{ body: entry({ description: { phases: [] } }) }, 'description.phases'],
    [{ body: entry({ description: { phases: [{ dominant: { handshape: 'flat', palm: 'self', fingers: 'up', location: { level: 'knee' } } }] } }) },
      'description.phases[0].dominant.location.level'],
    [{ body: entry({ description: { phases: [description().phases[0], { dominant: { handshape: 'nope', palm: 'self', fingers: 'up', location: { level: 'chest' } } }] } }) },
      'description.phases[1].dominant.handshape'],
    [{ body: entry({ description: { phases: [{ dominant: { handshape: 'flat', palm: 'up', fingers: 'up', location: { level: 'chest' } } }] } }) },
      'description.phases[0].dominant.fingers'],
  ];
  for (const [req, field, code = 'invalid'] of cases) {
    const r = await call('POST', '/api/v1/signs', req);
    assert.equal(r.status, 400, JSON.stringify(req).slice(0, 80));
    assert.equal(r.body.error.code, code);
    if (field) assert.equal(r.body.error.field, field, JSON.stringify(r.body));
    assert.ok(r.body.error.message.length > 0);
  }
  assert.equal(await count(), total, 'nothing half-written');
});

test('writes to unknown ids are 404s; other methods 405 with Allow', async () => {
  assert.equal((await call('PUT', '/api/v1/signs/999999', { body: entry() })).status, 404);
  const r = await call('PATCH', '/api/v1/signs/1', { body: entry() });
  assert.equal(r.status, 405);
  assert.match(r.headers.get('allow'), /PUT/);
  const post = await call('DELETE', '/api/v1/signs');
  assert.equal(post.status, 405);
  assert.match(post.headers.get('allow'), /POST/);
});
