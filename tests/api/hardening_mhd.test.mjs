// What libmicrohttpd 0.9.75 answers by itself, over a real daemon (issue
// 13): each malformed request is sent from its own loopback address, so
// that its access-log line can be told from the others' (a request MHD
// refuses before any callback of ours leaves a line with no target). For
// each: the status, the JSON error shape where zhestd answers first, MHD's
// HTML where it cannot (libmicrohttpd's bodies are compiled in), a log line
// with that status, and the server closing the connection at once rather
// than holding it until a deadline (10 s for headers, 15 s idle).
import assert from 'node:assert/strict';
import net from 'node:net';
import { after, before, describe, test } from 'node:test';

import { startServer } from './lib.mjs';

let server;

before(async () => {
  server = await startServer();
});

after(async () => {
  await server?.stop();
});

// Sends bytes from localAddress and reads until the server closes the
// connection (or 8 s pass: below both deadlines). Resolves to the status
// of the first answer (0: none), its headers and body, and how long the
// connection stayed open.
function exchange(localAddress, bytes) {
  return new Promise((resolve, reject) => {
    const t0 = Date.now();
    const sock = net.connect({ port: server.port, host: '127.0.0.1', localAddress });
    let data = Buffer.alloc(0);
    let done = false;
    const finish = (closedByServer) => {
      if (done) return;
      done = true;
      clearTimeout(timer);
      sock.destroy();
      const end = data.indexOf('\r\n\r\n');
      const head = end < 0 ? '' : data.subarray(0, end).toString('latin1');
      const [statusLine = '', ...lines] = head.split('\r\n');
      const headers = {};
      for (const line of lines) {
        const i = line.indexOf(':');
        headers[line.slice(0, i).trim().toLowerCase()] = line.slice(i + 1).trim();
      }
      const body = end < 0 ? Buffer.alloc(0) : data.subarray(end + 4, end + 4 + Number(headers['content-length'] ?? 0));
      resolve({ status: Number(statusLine.split(' ')[1] ?? 0) || 0, headers, body, ms: Date.now() - t0, closedByServer });
    };
    const timer = setTimeout(() => finish(false), 8000);
    sock.on('connect', () => sock.write(bytes));
    sock.on('data', (c) => { data = Buffer.concat([data, c]); });
    sock.on('end', () => finish(true));
    sock.on('close', () => finish(true));
    sock.on('error', (err) => {
      if (err.code === 'ECONNRESET' || err.code === 'EPIPE') finish(true);
      else if (!done) { done = true; clearTimeout(timer); reject(err); }
    });
  });
}

// The access-log line of the client at ip (waits a little: MHD logs a
// connection when it has closed it).
async function logLine(ip, re) {
  for (let i = 0; i < 200; i++) {
    const line = server.stderr().split('\n').find((l) => l.startsWith(`${ip} `) && re.test(l));
    if (line) return line;
    await new Promise((r) => setTimeout(r, 30));
  }
  assert.fail(`no line ${re} from ${ip} in\n${server.stderr().split('\n').filter((l) => l.startsWith(`${ip} `)).join('\n')}`);
}

function assertJsonError(r, status, code, field) {
  assert.equal(r.status, status, r.body.toString().slice(0, 200));
  assert.match(r.headers['content-type'] ?? '', /^application\/json/);
  const { error } = JSON.parse(r.body.toString());
  assert.equal(error.code, code);
  assert.equal(typeof error.message, 'string');
  if (field !== undefined) assert.equal(error.field, field);
}

function assertClosedSoon(r) {
  assert.ok(r.closedByServer, 'the server closes the connection');
  assert.ok(r.ms < 5000, `closed after ${r.ms} ms`);
}

const h = (lines, body = '') => `${lines.join('\r\n')}\r\n\r\n${body}`;

describe('within MHD\'s buffer zhestd answers first, in the JSON shape', () => {
  test('a target of 20 KiB is 414 uri_too_long', async () => {
    const r = await exchange('127.0.0.11', h([`GET /api/v1/health?x=${'a'.repeat(20000)} HTTP/1.1`, 'Host: x']));
    assertJsonError(r, 414, 'uri_too_long');
    await logLine('127.0.0.11', /"GET \/api\/v1\/health\?x=a+\S*" 414 /);
  });

  test('40 KiB of headers are 431 headers_too_large', async () => {
    const r = await exchange('127.0.0.12', h(['GET /api/v1/health HTTP/1.1', 'Host: x', `X-Big: ${'a'.repeat(40000)}`]));
    assertJsonError(r, 431, 'headers_too_large');
    await logLine('127.0.0.12', /"GET \/api\/v1\/health" 431 /);
  });

  test('a chunked body, even one chunk of 2^64 - 1 bytes, is 411 before a byte of it is read', async () => {
    const r = await exchange('127.0.0.13', h(['POST /api/v1/synthesize HTTP/1.1', 'Host: x',
      'Content-Type: application/json', 'Transfer-Encoding: chunked'], 'ffffffffffffffff\r\nabc'));
    assertJsonError(r, 411, 'length_required', 'Transfer-Encoding');
    assertClosedSoon(r);
    await logLine('127.0.0.13', /"POST \/api\/v1\/synthesize" 411 /);
  });
});

// libmicrohttpd 0.9.75 writes these answers itself, with bodies compiled
// into the library, before any callback of ours may answer: the status is
// right and the connection closed, but the body stays MHD's HTML.
describe('what only MHD can answer: its status, a log line, the connection closed', () => {
  test('a target beyond MHD\'s 128 KiB buffer is 414, logged with no target', async () => {
    const r = await exchange('127.0.0.14', h([`GET /api/v1/health?x=${'a'.repeat(200000)} HTTP/1.1`, 'Host: x']));
    assert.equal(r.status, 414);
    assert.match(r.headers['content-type'] ?? 'text/html', /^text\/html/);
    assertClosedSoon(r);
    await logLine('127.0.0.14', /"-" 414 0 [\d.]+ms \(closed without a request that could be read; libmicrohttpd answered it\)/);
  });

  test('headers beyond MHD\'s buffer are 431, logged with the target', async () => {
    const r = await exchange('127.0.0.15', h(['GET /api/v1/health?probe=big HTTP/1.1', 'Host: x', `X-Big: ${'a'.repeat(200000)}`]));
    assert.equal(r.status, 431);
    assertClosedSoon(r);
    await logLine('127.0.0.15', /"- \/api\/v1\/health\?probe=big" 431 /);
  });

  test('a malformed Content-Length is 400, logged with the target', async () => {
    const r = await exchange('127.0.0.16', h(['POST /api/v1/synthesize?probe=length HTTP/1.1', 'Host: x',
      'Content-Type: application/json', 'Content-Length: 12abc'], '{}'));
    assert.equal(r.status, 400);
    assertClosedSoon(r);
    await logLine('127.0.0.16', /"- \/api\/v1\/synthesize\?probe=length" 400 /);
  });

  test('an HTTP/2.0 request line is 505', async () => {
    const r = await exchange('127.0.0.17', h(['GET /api/v1/health HTTP/2.0', 'Host: x']));
    assert.equal(r.status, 505);
    assertClosedSoon(r);
    await logLine('127.0.0.17', /"-" 505 0 .*libmicrohttpd answered it/);
  });

  test('a garbage request line with a space in it is 400', async () => {
    const r = await exchange('127.0.0.18', '\x01\x02 garbage\r\n\r\n');
    assert.equal(r.status, 400);
    assertClosedSoon(r);
    await logLine('127.0.0.18', /"-" 400 0 .*libmicrohttpd answered it/);
  });

  test('a request line of one word gets no answer: MHD closes at once, and the line says 0', async () => {
    const r = await exchange('127.0.0.19', 'garbage\r\n\r\n');
    assert.equal(r.status, 0);
    assertClosedSoon(r);
    await logLine('127.0.0.19', /"-" 0 0 [\d.]+ms \(closed without a request that could be read\)$/);
  });

  test('after all of them the server answers as before', async () => {
    const r = await exchange('127.0.0.20', h(['GET /api/v1/health HTTP/1.1', 'Host: x', 'Connection: close']));
    assert.equal(r.status, 200);
    assert.equal(JSON.parse(r.body.toString()).status, 'ok');
  });
});
