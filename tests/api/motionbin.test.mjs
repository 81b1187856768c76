// The binary Motion form (application/vnd.zhest.motion) against a real
// zhestd, read by the page's own decoder (web/js/motionbin.js): offered by
// Accept, the same numbers as the JSON form, words and segments alike,
// gzip when accepted, JSON for everyone else.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { gunzipSync } from 'node:zlib';
import { startServer, get } from './lib.mjs';
import { MOTION_BINARY, decodeMotion } from '../../web/js/motionbin.js';

let srv;
const BIN = { accept: MOTION_BINARY };
const arrayBuffer = (buf) => buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength);

before(async () => { srv = await startServer(); });
after(async () => { await srv.stop(); });

function sameMotion(bin, json) {
  assert.equal(bin.fps, json.fps);
  assert.equal(bin.avatar, json.avatar);
  assert.deepEqual(bin.bones, json.bones);
  assert.deepEqual(bin.morphs.names, json.morphs.names);
  assert.deepEqual(bin.segments, json.segments);
  assert.equal(bin.frames.length, json.frames.length);
  json.frames.forEach((row, f) => {
    assert.equal(bin.frames[f].length, row.length);
    // float32 of a hundredth of a degree: within a millionth of a degree or so.
    row.forEach((d, c) => assert.ok(Math.abs(bin.frames[f][c] - d) < 1e-4, `frame ${f} channel ${c}: ${bin.frames[f][c]} vs ${d}`));
  });
  json.morphs.frames.forEach((row, f) => {
    row.forEach((w, c) => assert.ok(Math.abs(bin.morphs.frames[f][c] - w) < 1e-6, `morph frame ${f} ${c}`));
  });
}

test('a sign\'s motion: binary by Accept, the same numbers as the JSON', async () => {
  const url = `${srv.url}/api/v1/signs/2/motion`;
  const json = await get(url);
  const bin = await get(url, BIN);
  assert.equal(bin.status, 200);
  assert.equal(bin.headers['content-type'], MOTION_BINARY);
  assert.match(bin.headers.vary, /Accept(,|$)/);
  assert.match(json.headers.vary, /Accept, Accept-Encoding/);
  assert.match(json.headers['content-type'], /^application\/json/);
  assert.ok(bin.body.length < json.body.length, `${bin.body.length} binary bytes, ${json.body.length} JSON`);
  sameMotion(decodeMotion(arrayBuffer(bin.body)), JSON.parse(json.body));
});

test('a sentence in binary keeps its words and segments; gzip when accepted', async () => {
  const url = `${srv.url}/api/v1/sequence?text=${encodeURIComponent('Дякую, мама! Жзц')}`;
  const json = JSON.parse((await get(url)).body);
  const gz = await get(url, { ...BIN, 'accept-encoding': 'gzip' });
  assert.equal(gz.headers['content-encoding'], 'gzip');
  const motion = decodeMotion(arrayBuffer(gunzipSync(gz.body)));
  assert.deepEqual(motion.words, json.words);
  sameMotion(motion, json);
});

test('JSON stays the default: no Accept, */*, or the binary at q=0', async () => {
  const url = `${srv.url}/api/v1/signs/2/motion`;
  for (const accept of [undefined, '*/*', `${MOTION_BINARY};q=0, application/json`]) {
    const r = await get(url, accept ? { accept } : {});
    assert.match(r.headers['content-type'], /^application\/json/, String(accept));
  }
});

test('the decoder refuses what is not a binary motion', () => {
  assert.throws(() => decodeMotion(new TextEncoder().encode('{"fps":30}').buffer), /not a zhest binary motion/);
  const bad = new Uint8Array(24);
  bad.set(new TextEncoder().encode('ZHM1'));
  bad[4] = 1;
  assert.throws(() => decodeMotion(bad.buffer), /wrong length/);
});
