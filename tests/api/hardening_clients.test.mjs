// Hardening (issue 13) against abusive clients, over a real daemon with
// small limits so that each case is reached in a few seconds: costly
// requests in a bounded pool (503 + Retry-After past a client's share, while
// /health and cached answers keep answering), request deadlines (a request
// trickled in a byte at a time is cut with a 408), slow clients from several
// loopback addresses that cannot starve a fresh one, and a log that stays
// whole lines with the connection-limit message rate-limited.
import assert from 'node:assert/strict';
import net from 'node:net';
import { after, before, describe, test } from 'node:test';

import { get, startServer } from './lib.mjs';

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// A sentence that takes the pool a while: 100 distinct-ish signs, smooth.
async function heavyQuery(url, salt) {
  const list = (await get(`${url}/api/v1/signs?limit=200`)).json().signs.filter((s) => s.kind === 'sign');
  const ids = Array.from({ length: 100 }, (_, i) => list[(i * 7 + salt) % list.length].id);
  return `${url}/api/v1/sequence?signs=${ids.join(',')}&transition=smooth`;
}

// Opens a connection from localAddress that sends `head` one byte every
// `everyMs`, never finishing. Resolves to { socket, closed: Promise<data> }.
function trickle(port, localAddress, head, everyMs) {
  return new Promise((resolve) => {
    const socket = net.connect({ port, host: '127.0.0.1', localAddress });
    let data = '';
    let i = 0;
    let timer;
    const closed = new Promise((done) => socket.on('close', () => { clearInterval(timer); done(data); }));
    socket.on('data', (c) => { data += c; });
    socket.on('error', () => {});
    socket.on('connect', () => {
      timer = setInterval(() => { if (i < head.length) socket.write(head[i++]); }, everyMs);
      resolve({ socket, closed });
    });
    socket.on('close', () => resolve({ socket, closed }));
  });
}

describe('costly requests run in a bounded pool', () => {
  let srv;
  before(async () => { srv = await startServer({ args: ['--workers', '1', '--queue', '4', '--max-jobs-per-ip', '1'] }); });
  after(async () => { await srv?.stop(); });

  test('past a client\'s share: 503 with Retry-After at once; /health and cached answers do not wait', async () => {
    const queries = [];
    for (let salt = 0; salt < 4; salt++) queries.push(await heavyQuery(srv.url, salt));
    const cached = queries.pop();
    assert.equal((await get(cached)).status, 200); // now in the cache
    // three at once from one address with a share of one: whichever comes
    // second is refused at once, while the first is still being built
    const answers = Promise.all(queries.map((q) => get(q)));
    await sleep(100);
    const health = [];
    for (let i = 0; i < 5; i++) {
      const h0 = Date.now();
      assert.equal((await get(`${srv.url}/api/v1/health`)).status, 200);
      health.push(Date.now() - h0);
    }
    const c0 = Date.now();
    assert.equal((await get(cached)).status, 200);
    const statuses = (await answers).map((r) => r.status);
    console.log(`# statuses ${statuses.join(', ')}; /health ${health.join(', ')} ms and a cached sentence ` +
                `${Date.now() - c0} ms while sentences are built`);
    assert.ok(statuses.includes(200), statuses.join());
    const busy = (await answers).filter((r) => r.status === 503);
    assert.ok(busy.length >= 1, statuses.join());
    for (const r of busy) {
      assert.equal(r.headers['retry-after'], '2');
      assert.equal(r.json().error.code, 'busy');
    }
  });
});

describe('request deadlines, and the log', () => {
  let srv;
  before(async () => {
    srv = await startServer({ args: ['--header-timeout', '2', '--body-timeout', '2', '--max-conns-per-ip', '4'] });
  });
  after(async () => { await srv?.stop(); });

  test('a kept-alive connection with no next request is closed at the deadline without a 408', async () => {
    // A 408 written to it could be read by a client that reuses the
    // connection just then as the answer to its next request.
    const data = await new Promise((resolve, reject) => {
      const sock = net.connect({ port: srv.port, host: '127.0.0.1', localAddress: '127.0.0.9' });
      let got = '';
      sock.on('connect', () => sock.write('GET /api/v1/health HTTP/1.1\r\nHost: x\r\n\r\n'));
      sock.on('data', (c) => { got += c.toString('latin1'); });
      sock.on('close', () => resolve(got));
      sock.on('error', (err) => (err.code === 'ECONNRESET' ? resolve(got) : reject(err)));
      setTimeout(() => { sock.destroy(); resolve(`${got}(still open after 8 s)`); }, 8000);
    });
    assert.match(data, /^HTTP\/1\.1 200 /);
    assert.equal(data.match(/HTTP\/1\.1 /g).length, 1, data.slice(0, 400));
    assert.ok(!data.includes('still open'), 'closed at the 2 s deadline');
    const line = /^127\.0\.0\.9 "-" 0 0 [\d.]+ms \(no next request after the answer in 2s\)/m;
    for (let i = 0; i < 100 && !line.test(srv.stderr()); i++) await sleep(20);
    assert.match(srv.stderr(), line);
  });

  test('headers trickled in a byte every 300 ms are cut after the 2 s header deadline with a JSON 408', async () => {
    const t0 = Date.now();
    const { closed } = await trickle(srv.port, '127.0.0.1', 'GET /api/v1/health HTTP/1.1\r\nHost: x\r\nX-Slow: ' + 'a'.repeat(200), 300);
    const data = await closed;
    const ms = Date.now() - t0;
    assert.match(data, /^HTTP\/1\.1 408 /);
    const body = JSON.parse(data.slice(data.indexOf('\r\n\r\n') + 4));
    assert.equal(body.error.code, 'request_timeout');
    assert.ok(ms >= 1900 && ms < 6000, `${ms} ms`); // not the 15 s idle timeout: bytes kept coming
    const line = /"-" 408 0 [\d.]+ms \(the request did not arrive in 2s\)/;
    for (let i = 0; i < 50 && !line.test(srv.stderr()); i++) await sleep(20);
    assert.match(srv.stderr(), line);
  });

  test('a body trickled after its headers is cut after the body deadline', async () => {
    const head = 'POST /api/v1/synthesize HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: 500\r\n\r\n';
    const socket = net.connect(srv.port, '127.0.0.1');
    let data = '';
    socket.on('data', (c) => { data += c; });
    socket.on('error', () => {});
    await new Promise((r) => socket.on('connect', r));
    socket.write(head);
    const timer = setInterval(() => socket.write('{'), 300);
    const t0 = Date.now();
    await new Promise((r) => socket.on('close', r));
    clearInterval(timer);
    assert.match(data, /^HTTP\/1\.1 408 /);
    assert.ok(Date.now() - t0 < 6000);
  });

  test('the per-address limit message is rate-limited, and every line is whole', async () => {
    const held = [];
    for (let i = 0; i < 4; i++) held.push(await trickle(srv.port, '127.0.0.1', 'G', 100000));
    const t0 = Date.now();
    const refused = [];
    for (let i = 0; i < 200; i++) {
      refused.push(new Promise((resolve) => {
        const s = net.connect(srv.port, '127.0.0.1');
        const timer = setTimeout(() => s.destroy(), 3000); // bounded even if never refused
        s.on('error', () => {});
        s.on('close', () => { clearTimeout(timer); resolve(); });
      }));
    }
    await Promise.all(refused);
    const seconds = Math.ceil((Date.now() - t0) / 1000) + 1;
    for (const { socket } of held) socket.destroy();
    await sleep(200);
    const lines = srv.stderr().split('\n').filter(Boolean);
    const limit = lines.filter((l) => /limit/i.test(l) && /^zhestd: http:/.test(l));
    assert.ok(limit.length >= 1, 'MHD said nothing of the limit');
    assert.ok(limit.length <= seconds, `${limit.length} limit lines in ${seconds} s`);
    const shape = /^(zhestd: .+|[\d.-]+ "[^"]*" \d+ \d+ [\d.]+ms( \(.+\))?)$/;
    for (const line of lines) assert.match(line, shape);
  });
});

describe('slow clients from several addresses', () => {
  let srv;
  before(async () => { srv = await startServer({ args: ['--max-conns', '64', '--max-conns-per-ip', '12', '--header-timeout', '4'] }); });
  after(async () => { await srv?.stop(); });

  test('4 addresses x 20 trickling connections: /health from a fifth answers 10 of 10', async () => {
    const head = 'GET /api/v1/health HTTP/1.1\r\nHost: x\r\nX-Slow: ' + 'a'.repeat(1000);
    const conns = [];
    for (let a = 2; a <= 5; a++) {
      for (let i = 0; i < 20; i++) conns.push(trickle(srv.port, `127.0.0.${a}`, head, 200));
    }
    const opened = await Promise.all(conns);
    await sleep(300);
    const times = [];
    let ok = 0;
    for (let i = 0; i < 10; i++) {
      const t0 = Date.now();
      const r = await get(`${srv.url}/api/v1/health`);
      times.push(Date.now() - t0);
      if (r.status === 200) ok++;
      await sleep(300);
    }
    console.log(`# /health under 80 trickling connections: ${times.join(', ')} ms`);
    assert.equal(ok, 10);
    for (const { socket } of opened) socket.destroy();
  });
});
