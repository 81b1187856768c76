// Hardening (issue 13), over a real daemon: the validation gaps the audit
// found, the frame budget of a sentence checked before it is built, one
// daemon per port, the security headers of the pages, writes refused from
// other origins or as simple (form-like) requests, and implausible recorded
// clips refused (MHD's own limits: hardening_mhd.test.mjs).
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtemp, readdir, readFile, rm, writeFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';

import { copySeed, get, rawRequest, repoRoot, request, startServer, zhestd } from './lib.mjs';

const schema = process.env.ZHEST_SCHEMA || path.join(repoRoot, 'schema');
let server;
let signIds; // every seed sign of kind "sign", by id

before(async () => {
  server = await startServer();
  const list = (await get(`${server.url}/api/v1/signs?limit=200`)).json();
  signIds = list.signs.filter((s) => s.kind === 'sign').map((s) => s.id);
});

after(async () => {
  await server?.stop();
});

function assertJsonError(r, status, field) {
  assert.equal(r.status, status, r.body.toString().slice(0, 300));
  assert.match(r.headers['content-type'] ?? '', /^application\/json/);
  const { error } = r.json();
  assert.equal(typeof error.code, 'string');
  assert.equal(typeof error.message, 'string');
  if (field !== undefined) assert.equal(error.field, field);
  return error;
}

const post = (p, body, headers = {}) => request(`${server.url}${p}`, {
  method: 'POST',
  headers: { 'Content-Type': 'application/json', ...headers },
  body: typeof body === 'string' ? body : JSON.stringify(body),
});

describe('validation gaps of the audit', () => {
  test('signs=,,,, and lists with empty items are 400, not an empty sentence', async () => {
    for (const list of [',,,,', `${signIds[0]},,${signIds[1]}`, `,${signIds[0]}`, `${signIds[0]},`]) {
      assertJsonError(await get(`${server.url}/api/v1/sequence?signs=${list}`), 400, 'signs');
    }
    assert.equal((await get(`${server.url}/api/v1/sequence?signs=${signIds[0]},${signIds[1]}`)).status, 200);
  });

  test('speed takes plain decimals only: not 0x1p-2, " 1", "+1", "1e0" or ".5"', async () => {
    for (const speed of ['0x1p-2', '%201', '%2B1', '1e0', '.5', '1.', 'inf', 'nan', '0.25%20']) {
      assertJsonError(await get(`${server.url}/api/v1/sequence?signs=${signIds[0]}&speed=${speed}`), 400, 'speed');
    }
    for (const speed of ['0.25', '1', '2.5', '4']) {
      assert.equal((await get(`${server.url}/api/v1/sequence?signs=${signIds[0]}&speed=${speed}`)).status, 200, speed);
    }
  });

  test('q is at most 200 characters, counted as characters', async () => {
    assertJsonError(await get(`${server.url}/api/v1/signs?q=${'a'.repeat(201)}`), 400, 'q');
    assert.equal((await get(`${server.url}/api/v1/signs?q=${'a'.repeat(200)}`)).status, 200);
    // 200 Cyrillic letters are 400 bytes and still allowed
    assert.equal((await get(`${server.url}/api/v1/signs?q=${encodeURIComponent('м'.repeat(200))}`)).status, 200);
  });

  test('a NUL hidden in a query value (limit=5%00) is 400 naming the parameter', async () => {
    assertJsonError(await get(`${server.url}/api/v1/signs?limit=5%00`), 400, 'limit');
    assertJsonError(await get(`${server.url}/api/v1/sequence?signs=${signIds[0]}&hand=right%00x`), 400, 'hand');
    assert.equal((await get(`${server.url}/api/v1/signs?limit=5`)).status, 200);
  });

  test('/synthesize refuses unknown top-level fields, as /sequence does', async () => {
    const sign = (await get(`${server.url}/api/v1/signs/${signIds[0]}`)).json();
    assert.equal((await post('/api/v1/synthesize', { description: sign.description })).status, 200);
    assertJsonError(await post('/api/v1/synthesize', { description: sign.description, colour: 'red' }), 400, 'colour');
  });

  test('HTTP/1.1 without Host is 400 in the JSON shape; HTTP/1.0 needs none', async () => {
    assertJsonError(await rawRequest(server.port, 'GET /api/v1/health HTTP/1.1\r\n\r\n'), 400, 'Host');
    const old = await rawRequest(server.port, 'GET /api/v1/health HTTP/1.0\r\n\r\n');
    assert.equal(old.status, 200);
  });
});

describe('cost bounded before work', () => {
  test('a sentence over 6000 frames at its fps and speed is 413 before it is built', async () => {
    const many = Array.from({ length: 100 }, (_, i) => signIds[i % signIds.length]).join(',');
    const t0 = Date.now();
    const r = await get(`${server.url}/api/v1/sequence?signs=${many}&fps=60&speed=0.25&transition=smooth`);
    const ms = Date.now() - t0;
    const error = assertJsonError(r, 413, 'signs');
    assert.match(error.message, /6000/);
    console.log(`# 100 signs at 60 fps, speed 0.25: 413 in ${ms} ms`);
    // the same signs at a rate that fits, and one sign at the extreme rate, are built
    const one = await get(`${server.url}/api/v1/sequence?signs=${signIds[0]}&fps=60&speed=0.25`);
    assert.equal(one.status, 200);
    assert.ok(one.json().frames.length <= 6000);
  });

  test('a description whose movements alone last over 30 s is refused', async () => {
    const phase = {
      dominant: { handshape: 'letter_i', palm: 'away', fingers: 'up',
                  location: { level: 'neck_shoulders', side: 'right', contact: false }, distance: 0.3 },
      movement: { direction: 'away', size: 0.3, repeat: 6, speed: 'slow' },
      hold: 2,
    };
    const t0 = Date.now();
    const r = await post('/api/v1/synthesize', { description: { hands: 1, phases: Array(8).fill(phase) } });
    console.log(`# 8 phases of slow repeated movement: ${r.status} in ${Date.now() - t0} ms`);
    assertJsonError(r, 400, 'description.phases');
    assert.equal((await post('/api/v1/synthesize', { description: { hands: 1, phases: [phase] } })).status, 200);
  });
});

describe('one daemon per port', () => {
  test('a second zhestd on a bound port exits 1 with a clear message', async () => {
    const dir = await mkdtemp(path.join(os.tmpdir(), 'zhest-port-'));
    try {
      await copySeed(path.join(dir, 'z.db')); // to the port without seeding first
      const r = spawnSync(zhestd, ['--port', String(server.port), '--db', path.join(dir, 'z.db'),
        '--web', path.join(repoRoot, 'web'), '--schema', schema], { encoding: 'utf8', timeout: 60000 });
      assert.equal(r.status, 1, r.stderr);
      assert.match(r.stderr, /already in use/);
      assert.doesNotMatch(r.stderr, /listening on/);
    } finally {
      await rm(dir, { recursive: true, force: true });
    }
    // the first one still answers every request
    for (let i = 0; i < 10; i++) assert.equal((await get(`${server.url}/api/v1/health`)).status, 200);
  });
});

describe('pages and writes', () => {
  const csp = (r) => r.headers['content-security-policy'] ?? '';

  test('the dictionary and the editor carry a CSP without inline script, and may not be framed', async () => {
    for (const p of ['/', '/index.html', '/editor.html']) {
      const r = await get(`${server.url}${p}`);
      assert.equal(r.status, 200, p);
      // WebAssembly (the page's meshopt decoder) may compile; no JavaScript eval.
      assert.match(csp(r), /script-src 'self' 'wasm-unsafe-eval'(;|$)/, p);
      assert.doesNotMatch(csp(r), /script-src[^;]*unsafe-inline/, p);
      assert.match(csp(r), /frame-ancestors 'none'/, p);
      assert.equal(r.headers['x-frame-options'], 'DENY', p);
      assert.ok(r.headers['referrer-policy'], p);
    }
  });

  test('the embed page carries a CSP but may be framed anywhere', async () => {
    const r = await get(`${server.url}/embed.html`);
    assert.equal(r.status, 200);
    assert.match(csp(r), /script-src 'self'/);
    assert.doesNotMatch(csp(r), /frame-ancestors/);
    assert.equal(r.headers['x-frame-options'], undefined);
  });

  test('no page of web/ has an inline script or event handler (the CSP would block it)', async () => {
    const pages = (await readdir(path.join(repoRoot, 'web'))).filter((f) => f.endsWith('.html'));
    assert.ok(pages.length >= 3);
    for (const page of pages) {
      const html = await readFile(path.join(repoRoot, 'web', page), 'utf8');
      for (const m of html.matchAll(/<script\b([^>]*)>([\s\S]*?)<\/script>/gi)) {
        assert.match(m[1], /\bsrc=/, `${page}: inline script`);
        assert.equal(m[2].trim(), '', `${page}: inline script`);
      }
      assert.doesNotMatch(html, /\son[a-z]+\s*=/i, `${page}: event handler attribute`);
      assert.doesNotMatch(html, /javascript:/i, page);
    }
  });

  test('a write without Content-Type: application/json is 415 (a cross-origin form or text/plain)', async () => {
    for (const type of [undefined, 'text/plain', 'application/x-www-form-urlencoded', 'multipart/form-data; boundary=x']) {
      const headers = type ? { 'Content-Type': type } : {};
      const r = await request(`${server.url}/api/v1/synthesize`, { method: 'POST', headers, body: '{"description":{}}' });
      assertJsonError(r, 415, 'Content-Type');
    }
    assert.equal((await post('/api/v1/synthesize', { description: {} }, { 'Content-Type': 'application/json; charset=utf-8' })).status, 400);
  });

  test('a write whose Origin is another site is 403; this site\'s own Origin passes', async () => {
    for (const origin of ['https://evil.example', 'null', `http://127.0.0.1:${server.port + 1}`]) {
      assertJsonError(await post('/api/v1/synthesize', { description: {} }, { Origin: origin }), 403, 'Origin');
    }
    const own = await post('/api/v1/synthesize', { description: {} }, { Origin: server.url });
    assertJsonError(own, 400); // past the origin check: the description is what is wrong
    assert.notEqual(own.json().error.field, 'Origin');
  });
});

describe('recorded clips', () => {
  test('a clip far slower than any signer (koef 11,665 frames/m) is refused; koef stays', async () => {
    const dir = await mkdtemp(path.join(os.tmpdir(), 'zhest-koef-'));
    const db = path.join(dir, 'zhest.db');
    try {
      const srv = await startServer({ db });
      const koef = (await get(`${srv.url}/api/v1/health`)).json().koef;
      const seq = (await get(`${srv.url}/api/v1/sequence?signs=${signIds[0]}`)).json();
      await srv.stop();
      const t = seq.segments[1];
      // the recorded transition of a sentence, each frame held 400 times over
      // (thousands of frames per metre)
      const span = seq.frames.slice(t.start - 1, t.end + 2);
      const slow = { fps: 30, bones: seq.bones, frames: span.flatMap((f) => Array(400).fill(f)).slice(0, 3600) };
      const file = path.join(dir, 'slow.json');
      await writeFile(file, JSON.stringify(slow));
      const r = spawnSync(zhestd, ['clip', 'import', file, '--db', db, '--schema', schema], { encoding: 'utf8' });
      assert.equal(r.status, 2, r.stdout + r.stderr);
      assert.match(r.stderr, /frames: .*koef must be 2 to 120/);
      const again = await startServer({ db });
      const health = (await get(`${again.url}/api/v1/health`)).json();
      await again.stop();
      assert.equal(health.clips, 0);
      assert.equal(health.koef, koef);
    } finally {
      await rm(dir, { recursive: true, force: true });
    }
  });
});

describe('the word limit of a text', () => {
  test('a word of 41 letters is 400 even when its bytes fit; 40 letters are spelled', async () => {
    const text = (n) => `${'м'.repeat(n)}`;
    assertJsonError(await post('/api/v1/sequence', { text: text(41) }), 400, 'text');
    assertJsonError(await post('/api/v1/sequence', { text: 'a'.repeat(41) }), 400, 'text');
    const ok = await post('/api/v1/sequence', { text: text(40) });
    assert.equal(ok.status, 200, ok.body.toString().slice(0, 200));
    assert.equal(ok.json().words[0].fingerspelled, true);
  });
});
