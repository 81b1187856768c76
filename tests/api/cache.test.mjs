// The answer cache against a real zhestd: keys that keep the whole request
// (two long texts that differ only past 4 KB of key get their own
// answers), options normalised (an absent default is the default), a write
// to the dictionary seen at once, and content-addressed answers under
// /api/v1/answers/{sha-256} served as immutable.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { createHash } from 'node:crypto';
import { execFileSync } from 'node:child_process';
import path from 'node:path';
import { startServer, get, zhestd, repoRoot } from './lib.mjs';

let srv;
const q = (s) => encodeURIComponent(s);
const seq = (text, extra = '') => get(`${srv.url}/api/v1/sequence?text=${q(text)}${extra}`);
const words = (r) => JSON.parse(r.body.toString('utf8')).words.map((w) => w.text);
const post = (body) => fetch(`${srv.url}/api/v1/sequence`, {
  method: 'POST', headers: { 'content-type': 'application/json' }, body,
});

before(async () => { srv = await startServer(); });
after(async () => { await srv.stop(); });

test('two long texts that differ only at their end get their own words (issue 13, defect 5)', async () => {
  const head = Array(97).fill('мама').join(' ');
  const a = await seq(`${head} бв г`);
  const b = await seq(`${head} б вг`);
  assert.equal(a.status, 200);
  assert.equal(b.status, 200);
  assert.deepEqual(words(a).slice(-2), ['бв', 'г']);
  assert.deepEqual(words(b).slice(-2), ['б', 'вг']);
  assert.notEqual(a.headers.etag, b.headers.etag);
});

test('an answer names its content address; that URL serves the same bytes as immutable', async () => {
  const a = await seq('мама тато');
  assert.equal(a.status, 200);
  const digest = createHash('sha256').update(a.body).digest('hex').slice(0, 32);
  assert.equal(a.headers['content-location'], `/api/v1/answers/${digest}`);
  const named = await get(srv.url + a.headers['content-location']);
  assert.equal(named.status, 200);
  assert.ok(named.body.equals(a.body));
  assert.equal(named.headers['cache-control'], 'public, max-age=31536000, immutable');
  assert.match(named.headers['content-type'], /^application\/json/);
  const gz = await get(srv.url + a.headers['content-location'], { 'accept-encoding': 'gzip' });
  assert.equal(gz.headers['content-encoding'], 'gzip');
  const motion = await get(`${srv.url}/api/v1/signs/1/motion`);
  assert.equal(motion.status, 200);
  assert.equal(motion.headers['content-location'],
    `/api/v1/answers/${createHash('sha256').update(motion.body).digest('hex').slice(0, 32)}`);
});

test('an unknown content address is a 404 in the error shape', async () => {
  const r = await get(`${srv.url}/api/v1/answers/${'0'.repeat(32)}`);
  assert.equal(r.status, 404);
  assert.equal(JSON.parse(r.body).error.code, 'unknown_answer');
});

test('options are compared as values: speed=1 is no speed, and POST spacing does not matter', async () => {
  const a = await seq('мама', '&speed=1&fps=30'), b = await seq('мама');
  assert.equal(a.headers['content-location'], b.headers['content-location']);
  const slow = await seq('мама', '&speed=0.5');
  assert.notEqual(slow.headers['content-location'], b.headers['content-location']);
  const c = await post('{"signs": ["мама", "тато"]}'), d = await post('{ "signs" : [ "мама","тато" ] , "speed": 1 }');
  assert.equal(c.status, 200);
  assert.equal(c.headers.get('content-location'), d.headers.get('content-location'));
  assert.deepEqual(await c.json(), await d.json());
});

test('a write to the dictionary is seen by the next identical request', async () => {
  const token = execFileSync(zhestd, ['token', 'create', 'cache-test', '--db', path.join(srv.tmp, 'zhest.db'),
    '--schema', path.join(repoRoot, 'schema')], { encoding: 'utf8' }).trim();
  const before = await seq('кешу');
  assert.equal(before.status, 200);
  assert.equal(JSON.parse(before.body).words[0].fingerspelled, true);
  const made = await fetch(`${srv.url}/api/v1/signs`, {
    method: 'POST',
    headers: { 'content-type': 'application/json', authorization: `Bearer ${token}` },
    body: JSON.stringify({
      gloss: 'КЕШ', words: ['кешу'], kind: 'sign', provenance: 'written by the cache test',
      description: { phases: [{ dominant: { handshape: 'flat', palm: 'self', fingers: 'up',
        location: { level: 'chin', side: 'centre', contact: false } } }] },
    }),
  });
  assert.equal(made.status, 201);
  const after = await seq('кешу');
  assert.equal(JSON.parse(after.body).words[0].fingerspelled, false);
  assert.notEqual(after.headers['content-location'], before.headers['content-location']);
});

test('the words and signs sentences have met are kept only while the dictionary stays as it was', async () => {
  // Each request is a new text, so that no kept answer hides what the
  // lexicon (store/lexicon.h) remembers of «лексикон» and of its sign.
  const token = execFileSync(zhestd, ['token', 'create', 'lexicon-test', '--db', path.join(srv.tmp, 'zhest.db'),
    '--schema', path.join(repoRoot, 'schema')], { encoding: 'utf8' }).trim();
  const write = (method, url, body) => fetch(srv.url + url, {
    method, headers: { 'content-type': 'application/json', authorization: `Bearer ${token}` },
    body: body && JSON.stringify(body),
  });
  const first = async (text) => {
    const r = await seq(text);
    assert.equal(r.status, 200);
    return JSON.parse(r.body).words[0];
  };
  const sign = (gloss) => ({
    gloss, words: ['лексикон'], kind: 'sign', provenance: 'written by the lexicon test',
    description: { phases: [{ dominant: { handshape: 'flat', palm: 'self', fingers: 'up',
      location: { level: 'chin', side: 'centre', contact: false } } }] },
  });
  assert.equal((await first('лексикон мама')).fingerspelled, true);
  const made = await write('POST', '/api/v1/signs', sign('ЛЕКСИКОН'));
  assert.equal(made.status, 201);
  const id = (await made.json()).id;
  const signed = await first('лексикон тато');
  assert.equal(signed.fingerspelled, false);
  assert.equal(signed.sign, id);
  assert.equal(signed.gloss, 'ЛЕКСИКОН');
  assert.equal((await write('PUT', `/api/v1/signs/${id}`, sign('СЛОВНИК'))).status, 200);
  const renamed = await seq('лексикон дякую');
  assert.equal(JSON.parse(renamed.body).words[0].gloss, 'СЛОВНИК');
  assert.equal(JSON.parse(renamed.body).segments.find((s) => s.sign === id).gloss, 'СЛОВНИК');
  assert.equal((await write('DELETE', `/api/v1/signs/${id}`)).status, 204);
  assert.equal((await first('лексикон привіт')).fingerspelled, true);
});
