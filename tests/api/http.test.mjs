// The HTTP layer of zhestd over a real daemon: caching (ETag / 304,
// Cache-Control), gzip, CORS, error bodies, limits, static files that
// cannot leave web/, the access log, options and a clean shutdown. Only
// /api/v1/health and the error contract of DESIGN.md §5 are assumed of the
// api; static files come from a temporary copy of web/ with fixtures added.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { cp, mkdir, mkdtemp, readFile, rm, symlink, utimes, writeFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';
import zlib from 'node:zlib';

import { get, rawRequest, repoRoot, request, startServer, zhestd } from './lib.mjs';

const SECRET = 'zhest-test-secret-outside-web';
const BIG_JS = `export const words = ${JSON.stringify(Array.from({ length: 400 }, (_, i) => `слово${i}`))};\n`;
const BIG_JSON = JSON.stringify({ frames: Array.from({ length: 300 }, (_, i) => [i, i / 7, -i]) });

let site;   // the temporary folder: site/web is the copy, site/Makefile a decoy
let server;

// A copy of web/ with known files, and beside it files that must never be
// served, reachable only through the symbolic links planted inside.
async function makeSite() {
  const dir = await mkdtemp(path.join(os.tmpdir(), 'zhest-site-'));
  const web = path.join(dir, 'web');
  await cp(path.join(repoRoot, 'web'), web, { recursive: true });
  await mkdir(path.join(web, 'fixture'), { recursive: true });
  await writeFile(path.join(web, 'fixture', 'big.js'), BIG_JS);
  await writeFile(path.join(web, 'fixture', 'data.json'), BIG_JSON);
  await writeFile(path.join(web, 'fixture', 'small.txt'), 'small\n');
  await writeFile(path.join(web, 'fixture', 'index.html'), '<!doctype html><title>fixture</title>\n');
  await writeFile(path.join(dir, 'Makefile'), `${SECRET}\n`);
  await writeFile(path.join(dir, 'secret.txt'), `${SECRET}\n`);
  await symlink(path.join(dir, 'secret.txt'), path.join(web, 'fixture', 'leak.txt'));
  await symlink(dir, path.join(web, 'fixture', 'up'));
  return dir;
}

before(async () => {
  site = await makeSite();
  server = await startServer({ args: ['--web', path.join(site, 'web')] });
});

after(async () => {
  await server?.stop();
  await rm(site, { recursive: true, force: true });
});

function assertJsonError(r, status, code) {
  assert.equal(r.status, status, r.body.toString());
  assert.match(r.headers['content-type'], /^application\/json/);
  const body = r.json();
  assert.equal(typeof body.error, 'object');
  assert.equal(typeof body.error.message, 'string');
  if (code) assert.equal(body.error.code, code);
}

function assertStrongEtag(r) {
  assert.match(r.headers.etag ?? '', /^"[^"]+"$/);
}

describe('caching', () => {
  test('static files carry a strong ETag, Cache-Control and nosniff, and answer 304', async () => {
    const first = await get(`${server.url}/fixture/small.txt`);
    assert.equal(first.status, 200);
    assert.equal(first.body.toString(), 'small\n');
    assert.match(first.headers['content-type'], /^text\/plain/);
    assertStrongEtag(first);
    assert.ok(first.headers['cache-control']);
    assert.equal(first.headers['x-content-type-options'], 'nosniff');

    const again = await get(`${server.url}/fixture/small.txt`, { 'If-None-Match': first.headers.etag });
    assert.equal(again.status, 304);
    assert.equal(again.body.length, 0);
    assert.equal(again.headers.etag, first.headers.etag);

    const listed = await get(`${server.url}/fixture/small.txt`, { 'If-None-Match': `"other", W/${first.headers.etag}` });
    assert.equal(listed.status, 304);
    const stale = await get(`${server.url}/fixture/small.txt`, { 'If-None-Match': '"not-it"' });
    assert.equal(stale.status, 200);
  });

  test('"/" and a folder with a trailing slash serve their index.html', async () => {
    const r = await get(`${server.url}/fixture/`);
    assert.equal(r.status, 200);
    assert.match(r.headers['content-type'], /^text\/html/);
    assert.match(r.body.toString(), /fixture/);
  });

  test('a changed static file gets a new ETag', async () => {
    const file = path.join(site, 'web', 'fixture', 'changing.txt');
    await writeFile(file, 'one\n');
    const one = await get(`${server.url}/fixture/changing.txt`);
    await writeFile(file, 'two\n');
    const later = new Date(Date.now() + 5000);
    await utimes(file, later, later);
    const two = await get(`${server.url}/fixture/changing.txt`, { 'If-None-Match': one.headers.etag });
    assert.equal(two.status, 200);
    assert.equal(two.body.toString(), 'two\n');
    assert.notEqual(two.headers.etag, one.headers.etag);
  });

  test('GET /api/v1/health carries an ETag and Cache-Control and answers 304', async () => {
    const first = await get(`${server.url}/api/v1/health`);
    assert.equal(first.status, 200);
    assert.match(first.headers['content-type'], /^application\/json; charset=utf-8$/);
    assert.equal(first.json().status, 'ok');
    assertStrongEtag(first);
    assert.ok(first.headers['cache-control']);
    const again = await get(`${server.url}/api/v1/health`, { 'If-None-Match': first.headers.etag });
    assert.equal(again.status, 304);
    assert.equal(again.body.length, 0);
    const any = await get(`${server.url}/api/v1/health`, { 'If-None-Match': '*' });
    assert.equal(any.status, 304);
  });

  test('HEAD answers the headers of GET without a body', async () => {
    const full = await get(`${server.url}/fixture/big.js`);
    const head = await request(`${server.url}/fixture/big.js`, { method: 'HEAD' });
    assert.equal(head.status, 200);
    assert.equal(head.body.length, 0);
    assert.equal(head.headers.etag, full.headers.etag);
    assert.equal(head.headers['content-length'], String(full.body.length));
  });
});

describe('gzip', () => {
  for (const [name, type] of [['big.js', /^text\/javascript/], ['data.json', /^application\/json/]]) {
    test(`${name} is gzip-compressed when accepted, with Vary`, async () => {
      const plain = await get(`${server.url}/fixture/${name}`);
      const gz = await get(`${server.url}/fixture/${name}`, { 'Accept-Encoding': 'gzip, deflate, br' });
      assert.equal(plain.status, 200);
      assert.equal(plain.headers['content-encoding'], undefined);
      assert.equal(gz.status, 200);
      assert.match(gz.headers['content-type'], type);
      assert.equal(gz.headers['content-encoding'], 'gzip');
      assert.match(gz.headers.vary ?? '', /Accept-Encoding/i);
      assert.match(plain.headers.vary ?? '', /Accept-Encoding/i);
      assert.ok(gz.body.length < plain.body.length);
      assert.deepEqual(zlib.gunzipSync(gz.body), plain.body);
      assert.notEqual(gz.headers.etag, plain.headers.etag, 'two encodings, two strong ETags');
      assertStrongEtag(gz);

      const cached = await get(`${server.url}/fixture/${name}`, { 'Accept-Encoding': 'gzip', 'If-None-Match': gz.headers.etag });
      assert.equal(cached.status, 304);
    });
  }

  test('gzip;q=0 means identity', async () => {
    const r = await get(`${server.url}/fixture/big.js`, { 'Accept-Encoding': 'gzip;q=0' });
    assert.equal(r.status, 200);
    assert.equal(r.headers['content-encoding'], undefined);
    assert.equal(r.body.toString(), BIG_JS);
  });
});

describe('CORS', () => {
  test('public GETs carry Access-Control-Allow-Origin: *', async () => {
    for (const p of ['/api/v1/health', '/fixture/small.txt']) {
      const r = await get(`${server.url}${p}`, { Origin: 'https://example.org' });
      assert.equal(r.headers['access-control-allow-origin'], '*', p);
    }
  });

  test('a POST carries no CORS grant', async () => {
    const r = await request(`${server.url}/api/v1/signs`, {
      method: 'POST',
      headers: { 'Content-Type': 'application/json', Origin: 'https://example.org' },
      body: '{"gloss":"ТЕСТ"}',
    });
    assert.ok(r.status >= 200 && r.status < 600);
    assert.equal(r.headers['access-control-allow-origin'], undefined);
  });

  test('a preflight allows reading only', async () => {
    const r = await request(`${server.url}/api/v1/health`, {
      method: 'OPTIONS',
      headers: { Origin: 'https://example.org', 'Access-Control-Request-Method': 'GET' },
    });
    assert.equal(r.status, 204);
    assert.equal(r.headers['access-control-allow-origin'], '*');
    const methods = r.headers['access-control-allow-methods'] ?? '';
    assert.match(methods, /GET/);
    assert.doesNotMatch(methods, /POST|PUT|DELETE/);
  });
});

describe('errors', () => {
  test('an unknown static file is a 404 JSON error', async () => {
    assertJsonError(await get(`${server.url}/no/such/file.js`), 404, 'not_found');
  });

  test('an unknown /api route is a 404 JSON error', async () => {
    assertJsonError(await get(`${server.url}/api/v1/no-such-route`), 404, 'not_found');
  });

  test('POST to a static file is a 405 JSON error with Allow', async () => {
    const r = await request(`${server.url}/fixture/small.txt`, { method: 'POST', body: 'x' });
    assertJsonError(r, 405);
    assert.match(r.headers.allow, /GET/);
  });

  test('an unknown method on a static file is a 405', async () => {
    const r = await rawRequest(server.port, 'BREW /fixture/small.txt HTTP/1.1\r\nHost: x\r\n\r\n');
    assertJsonError(r, 405);
  });
});

describe('limits', () => {
  test('a Content-Length above the cap is refused with 413 before the body is sent', async () => {
    const r = await rawRequest(server.port,
      'POST /api/v1/signs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n' +
      'Content-Length: 10000000\r\n\r\n');
    assertJsonError(r, 413);
  });

  test('a chunked body is refused with 411 before it is read, even a chunk of 2^64 - 1 bytes', async () => {
    const chunked = await rawRequest(server.port,
      'POST /api/v1/signs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n' +
      'Transfer-Encoding: chunked\r\n\r\n2\r\n{}\r\n0\r\n\r\n');
    assertJsonError(chunked, 411, 'length_required');
    const huge = await rawRequest(server.port,
      'POST /api/v1/synthesize HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n' +
      'Transfer-Encoding: chunked\r\n\r\nffffffffffffffff\r\nabc', { timeoutMs: 3000 });
    assertJsonError(huge, 411, 'length_required');
  });
});

describe('static files stay beneath web/', () => {
  const attempts = [
    '/../Makefile', '/%2e%2e/Makefile', '/%2e%2e%2fMakefile', '/..%2fMakefile', '/..%2FMakefile',
    '/fixture/../../Makefile', '/web/../../etc/passwd', '//etc/passwd', '/%2F%2Fetc%2Fpasswd',
    '/fixture/%2e%2e/%2e%2e/secret.txt', '/fixture/..\\..\\secret.txt', '/fixture\\..\\..\\Makefile',
    '/%5c..%5cMakefile', '/fixture/small.txt%00.html', '/%00', '/fixture/./small.txt',
    '/fixture/leak.txt', '/fixture/up/secret.txt', '/fixture/up/Makefile', '/fixture/up',
    '/.%2e/Makefile', '/etc/passwd',
  ];
  for (const target of attempts) {
    test(`GET ${target} is refused`, async () => {
      const r = await rawRequest(server.port, `GET ${target} HTTP/1.1\r\nHost: x\r\n\r\n`);
      assert.ok(r.status >= 400 && r.status < 500, `status ${r.status}`);
      assert.ok(!r.body.includes(SECRET), 'the secret leaked');
      assert.ok(!r.body.includes('root:'), '/etc/passwd leaked');
    });
  }

  test('absolute-form and asterisk targets are refused', async () => {
    for (const target of ['http://127.0.0.1/../Makefile', 'http://x/fixture/small.txt', '*']) {
      const r = await rawRequest(server.port, `GET ${target} HTTP/1.1\r\nHost: x\r\n\r\n`);
      assert.ok(r.status >= 400 && r.status < 500, `${target}: status ${r.status}`);
    }
  });

  test('the files the symbolic links point at do exist (so the refusals above mean something)', async () => {
    assert.equal(await readFile(path.join(site, 'web', 'fixture', 'leak.txt'), 'utf8'), `${SECRET}\n`);
  });
});

describe('the access log', () => {
  test('every request leaves one line on stderr', async () => {
    await get(`${server.url}/api/v1/health?probe=access-log`);
    const line = /127\.0\.0\.1 "GET \/api\/v1\/health\?probe=access-log" 200 \d+ [\d.]+ms/;
    for (let i = 0; i < 50 && !line.test(server.stderr()); i++) await new Promise((r) => setTimeout(r, 20));
    assert.match(server.stderr(), line);
  });
});

describe('the daemon', () => {
  test('SIGTERM stops it with exit code 0', async () => {
    const s = await startServer({ args: ['--web', path.join(site, 'web')] });
    assert.equal((await get(`${s.url}/api/v1/health`)).status, 200);
    assert.equal(await s.stop(), 0);
    assert.match(s.stderr(), /listening on http:\/\/127\.0\.0\.1:\d+/);
  });

  test('--help exits 0 and --version prints the version', () => {
    const help = spawnSync(zhestd, ['--help'], { encoding: 'utf8' });
    assert.equal(help.status, 0);
    assert.match(help.stdout, /--port/);
    const version = spawnSync(zhestd, ['--version'], { encoding: 'utf8' });
    assert.equal(version.status, 0);
    assert.match(version.stdout, /^zhestd \S+/);
  });

  for (const args of [['--port', '70000'], ['--port', 'abc'], ['--port', '-1'], ['--threads', '0'],
                      ['--max-body', '12Q'], ['--no-such-option'], ['no-such-command']]) {
    test(`zhestd ${args.join(' ')} exits 2 with a message`, () => {
      const r = spawnSync(zhestd, args, { encoding: 'utf8', timeout: 5000 });
      assert.equal(r.status, 2, r.stderr);
      assert.match(r.stderr, /zhestd: /);
    });
  }
});
