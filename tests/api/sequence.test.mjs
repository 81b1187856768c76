// Sentences: GET and POST /api/v1/sequence against a real zhestd: the
// neutral posture at both ends, a transition before every sign, text
// matched through the dictionary and fingerspelled where it has no sign,
// the options, identical bytes for identical requests, and bad input.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, get } from './lib.mjs';

let srv;
let signs;
const q = (s) => encodeURIComponent(s);
const getJson = async (p, headers) => {
  const r = await get(srv.url + p, headers);
  return { status: r.status, headers: r.headers, raw: r.body, body: JSON.parse(r.body.toString('utf8')) };
};
const post = async (body, raw) => {
  const res = await fetch(srv.url + '/api/v1/sequence', { method: 'POST', headers: { 'content-type': 'application/json' }, body: raw ?? JSON.stringify(body) });
  return { status: res.status, headers: res.headers, body: await res.json() };
};
const byGloss = (g) => signs.find((s) => s.gloss === g);

before(async () => {
  srv = await startServer();
  signs = (await getJson('/api/v1/signs?limit=200')).body.signs;
});
after(async () => { await srv.stop(); });

function checkShape(m) {
  assert.equal(m.fps > 0, true);
  const segs = m.segments;
  assert.equal(segs[0].kind, 'posture');
  assert.equal(segs.at(-1).kind, 'posture');
  assert.equal(segs[0].start, 0);
  assert.equal(segs.at(-1).end, m.frames.length - 1);
  for (let i = 1; i < segs.length; i++) assert.equal(segs[i].start, segs[i - 1].end + 1, `segment ${i} follows`);
  // A transition before every sign and letter, and one back to the posture.
  for (let i = 1; i < segs.length - 1; i++) {
    if (segs[i].kind === 'transition') assert.notEqual(segs[i + 1].kind, 'transition');
    else assert.equal(segs[i - 1].kind, 'transition', `a transition before segment ${i}`);
  }
  assert.equal(segs.at(-2).kind, 'transition');
  assert.deepEqual(m.frames[0], m.frames.at(-1), 'starts and ends in the neutral posture');
  for (const f of m.frames) assert.equal(f.length, m.bones.length * 3);
  assert.equal(m.morphs.frames.length, m.frames.length);
}

test('GET with sign ids: neutral, transitions, signs, neutral', async () => {
  const a = byGloss('ДЯКУЮ'), b = byGloss('МАМА');
  const { status, body, headers } = await getJson(`/api/v1/sequence?signs=${a.id},${b.id}`);
  assert.equal(status, 200);
  assert.equal(headers['access-control-allow-origin'], '*');
  checkShape(body);
  const kinds = body.segments.map((s) => s.kind);
  assert.deepEqual(kinds, ['posture', 'transition', 'sign', 'transition', 'sign', 'transition', 'posture']);
  assert.deepEqual(body.segments.filter((s) => s.kind === 'sign').map((s) => s.gloss), ['ДЯКУЮ', 'МАМА']);
  for (const t of body.segments.filter((s) => s.kind === 'transition')) {
    assert.ok(t.end - t.start + 1 >= 3, 'a transition has frames');
    assert.ok(Number.isInteger(t.via) && t.via >= 0);
  }
});

test('signs may be named by word or gloss', async () => {
  const { status, body } = await getJson(`/api/v1/sequence?signs=${q('дякую')},${q('МАМА')}`);
  assert.equal(status, 200);
  assert.deepEqual(body.segments.filter((s) => s.kind === 'sign').map((s) => s.gloss), ['ДЯКУЮ', 'МАМА']);
});

test('identical GETs give identical bytes and ETag, and revalidate to 304', async () => {
  const p = `/api/v1/sequence?signs=${byGloss('ДЯКУЮ').id},${byGloss('ТАТО').id}&speed=1.5`;
  const a = await get(srv.url + p), b = await get(srv.url + p);
  assert.equal(a.status, 200);
  assert.ok(a.body.equals(b.body));
  assert.equal(a.headers.etag, b.headers.etag);
  const c = await get(srv.url + p, { 'if-none-match': a.headers.etag });
  assert.equal(c.status, 304);
  const gz = await get(srv.url + p, { 'accept-encoding': 'gzip' });
  assert.equal(gz.headers['content-encoding'], 'gzip');
});

test('text: words matched case-insensitively, apostrophes alike, punctuation ignored, the rest fingerspelled', async () => {
  const { status, body } = await post({ text: 'Дякую, МАМА!  сім’я ... Вода?' });
  assert.equal(status, 200, JSON.stringify(body));
  checkShape(body);
  assert.deepEqual(body.words.map((w) => [w.text, w.fingerspelled]),
    [['Дякую', false], ['МАМА', false], ['сім’я', false], ['Вода', false]]);
  const apostrophes = await post({ text: "сім'я сімʼя" });
  assert.deepEqual(apostrophes.body.segments.filter((s) => s.kind === 'sign').map((s) => s.gloss), ["СІМ'Я", "СІМ'Я"]);
  const spelled = await post({ text: 'мама Оля' });
  const letters = spelled.body.segments.filter((s) => s.kind === 'letter');
  assert.deepEqual(letters.map((s) => s.gloss), ['О', 'Л', 'Я']);
  assert.ok(letters.every((s) => s.word === 1));
  assert.deepEqual(spelled.body.words, [
    { text: 'мама', how: 'word', fingerspelled: false, sign: byGloss('МАМА').id, gloss: 'МАМА' },
    { text: 'Оля', how: 'fingerspelled', fingerspelled: true },
  ]);
  const viaGet = await getJson(`/api/v1/sequence?text=${q('мама Оля')}`);
  assert.deepEqual(viaGet.body.segments, spelled.body.segments);
});

test('options: fps and speed rescale, the left hand mirrors, smooth transitions differ', async () => {
  const id = byGloss('ДЯКУЮ').id;
  const base = (await getJson(`/api/v1/sequence?signs=${id}`)).body;
  const slow = (await getJson(`/api/v1/sequence?signs=${id}&speed=0.5`)).body;
  const fps60 = (await getJson(`/api/v1/sequence?signs=${id}&fps=60`)).body;
  assert.equal(fps60.fps, 60);
  assert.ok(Math.abs(slow.frames.length - 2 * base.frames.length) <= 2, `${slow.frames.length} vs ${base.frames.length}`);
  assert.ok(Math.abs(fps60.frames.length - 2 * base.frames.length) <= 2);
  const left = (await getJson(`/api/v1/sequence?signs=${id}&hand=left`)).body;
  const sign = base.segments.find((s) => s.kind === 'sign');
  const mid = Math.floor((sign.start + sign.end) / 2);
  const bi = (n) => base.bones.indexOf(n) * 3;
  assert.ok(Math.abs(left.frames[mid][bi('leftLowerArm') + 1] + base.frames[mid][bi('rightLowerArm') + 1]) < 0.05);
  const smooth = (await post({ signs: [id], transition: 'smooth' })).body;
  const t = base.segments[1];
  assert.equal(smooth.segments[1].end - smooth.segments[1].start, t.end - t.start, 'same k');
  assert.notDeepEqual(smooth.frames[t.start + 1], base.frames[t.start + 1]);
});

test('bad input: unknown signs name their position; limits are 413 or 400', async () => {
  let r = await getJson('/api/v1/sequence?signs=1,999999,2');
  assert.equal(r.status, 400);
  assert.equal(r.body.error.field, 'signs[1]');
  r = await getJson(`/api/v1/sequence?signs=${q('нісенітниця')}`);
  assert.equal(r.body.error.field, 'signs[0]');
  r = await getJson('/api/v1/sequence');
  assert.equal(r.status, 400);
  r = await getJson('/api/v1/sequence?signs=1&speed=5');
  assert.equal(r.body.error.field, 'speed');
  r = await getJson('/api/v1/sequence?signs=1&fps=0');
  assert.equal(r.body.error.field, 'fps');
  r = await getJson('/api/v1/sequence?signs=1&hand=both');
  assert.equal(r.body.error.field, 'hand');
  r = await getJson('/api/v1/sequence?signs=1&transition=fast');
  assert.equal(r.body.error.field, 'transition');
  r = await getJson('/api/v1/sequence?signs=' + Array(101).fill(1).join(','));
  assert.equal(r.status, 413);
  let p = await post({ signs: Array(101).fill(1) });
  assert.equal(p.status, 413);
  p = await post({ text: 'мама '.repeat(500) });
  assert.equal(p.status, 413);
  p = await post({ text: 'hello' });
  assert.equal(p.status, 400);
  assert.equal(p.body.error.field, 'text');
  assert.match(p.body.error.message, /hello/);
  p = await post({ text: '!!! ...' });
  assert.equal(p.status, 400);
  p = await post({ signs: [1], text: 'мама' });
  assert.equal(p.status, 400);
  p = await post({ signs: [1], colour: 'red' });
  assert.equal(p.body.error.field, 'colour');
  p = await post(null, '{"signs": [1]');
  assert.equal(p.status, 400);
  assert.equal(p.body.error.code, 'invalid_json');
  p = await post({ signs: 'ДЯКУЮ' });
  assert.equal(p.body.error.field, 'signs');
});

// Where each phase is held: one key per phase of the description, inside
// the sign's segment, increasing, the first at the segment's start; the
// single sign's motion has the same keys.
test('sign segments carry the frames of their phases\' key states', async () => {
  const gloss = ['ГЛУХИЙ', 'ДЯКУЮ', 'ДІМ'];
  for (const speed of [1, 0.5]) {
    const m = (await getJson(`/api/v1/sequence?signs=${q(gloss.join(','))}&speed=${speed}`)).body;
    const segs = m.segments.filter((s) => s.kind === 'sign');
    assert.equal(segs.length, gloss.length);
    for (const seg of segs) {
      const desc = (await getJson(`/api/v1/signs/${seg.sign}`)).body.description;
      assert.equal(seg.keys.length, desc.phases.length, `${seg.gloss}: one key per phase`);
      assert.equal(seg.keys[0], seg.start, `${seg.gloss}: the first key opens the segment`);
      for (let i = 0; i < seg.keys.length; i++) {
        assert.ok(seg.keys[i] >= seg.start && seg.keys[i] <= seg.end, `${seg.gloss}: key ${i} in the segment`);
        if (i) assert.ok(seg.keys[i] > seg.keys[i - 1], `${seg.gloss}: keys increase`);
      }
    }
    const single = (await getJson(`/api/v1/signs/${segs[0].sign}/motion`)).body.segments[0];
    assert.equal(single.keys.length, segs[0].keys.length);
    assert.equal(single.keys[0], 0);
    // At speed 1 each key frame shows the phase's key state as the sign's
    // own motion holds it at its key, however the sentence shortened the rest.
    for (const seg of speed === 1 ? segs : []) {
      const own = (await getJson(`/api/v1/signs/${seg.sign}/motion`)).body;
      const ownKeys = own.segments[0].keys;
      seg.keys.forEach((k, i) => assert.deepEqual(m.frames[k], own.frames[ownKeys[i]], `${seg.gloss}: phase ${i} at its key frame`));
    }
  }
});
