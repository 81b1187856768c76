// Helpers for the API tests: a real zhestd on loopback in a temporary
// folder, and HTTP clients that show exactly what went over the wire
// (no automatic decompression, no path normalisation).
import { spawn } from 'node:child_process';
import { existsSync } from 'node:fs';
import { copyFile, mkdtemp, rm } from 'node:fs/promises';
import http from 'node:http';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { after, before } from 'node:test';
import { fileURLToPath } from 'node:url';

export const repoRoot = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
// ZHESTD points the tests at another build (a sanitizer one, say).
export const zhestd = process.env.ZHESTD || path.join(repoRoot, 'build', 'zhestd');

// The first start synthesises the whole lexicon (slow on a busy machine,
// and make test runs test files side by side); a sanitizer build seeds
// several times slower still: ZHEST_START_MS.
const START_TIMEOUT_MS = Number(process.env.ZHEST_START_MS) || 180000;
const STOP_TIMEOUT_MS = 10000;
// A database that this build has already created and seeded (make test
// makes it once, tests/api/seed-db.mjs), copied for each daemon so that each
// test file does not synthesise the whole lexicon again. Unset, every daemon
// seeds its own.
const SEED_DB = process.env.ZHEST_SEED_DB;

// Copies ZHEST_SEED_DB to `db` where it is set, so that a daemon on `db`
// starts without synthesising the lexicon; else leaves `db` to be created.
export async function copySeed(db) {
  if (SEED_DB) await copyFile(SEED_DB, db);
}

// Starts zhestd (opts.zhestd, or the build under test) on a free port with
// a fresh database in a temporary folder. opts.args are appended, so they
// override the defaults (the last --web wins). Resolves to { url, port, tmp, stop(), stderr() }; stop()
// sends SIGTERM, waits for the exit, removes the folder, and rejects unless
// the daemon exited with code 0. The database is opts.db, else one in the
// folder; one that does not exist yet starts as a copy of ZHEST_SEED_DB
// where that is set, unless opts.fresh asks for the first start itself.
export async function startServer(opts = {}) {
  const tmp = await mkdtemp(path.join(os.tmpdir(), 'zhest-api-'));
  const db = opts.db ?? path.join(tmp, 'zhest.db');
  if (!opts.fresh && !existsSync(db)) await copySeed(db);
  const args = [
    '--port', '0', '--bind', '127.0.0.1',
    '--db', db,
    '--web', path.join(repoRoot, 'web'),
    '--schema', process.env.ZHEST_SCHEMA || path.join(repoRoot, 'schema'),
    ...(opts.args ?? []),
  ];
  const child = spawn(opts.zhestd ?? zhestd, args, { stdio: ['ignore', 'ignore', 'pipe'] });
  let log = '';
  child.stderr.setEncoding('utf8');
  child.stderr.on('data', (s) => { log += s; });
  const exited = new Promise((resolve) => {
    child.on('exit', (code, signal) => resolve({ code, signal }));
    child.on('error', (err) => resolve({ code: null, signal: null, err }));
  });

  let port;
  try {
    port = await waitForListening(child, () => log, exited);
  } catch (err) {
    child.kill('SIGKILL');
    await exited;
    await rm(tmp, { recursive: true, force: true });
    throw err;
  }

  async function stop() {
    if (child.exitCode === null && child.signalCode === null) child.kill('SIGTERM');
    const timer = setTimeout(() => child.kill('SIGKILL'), STOP_TIMEOUT_MS);
    const { code, signal } = await exited;
    clearTimeout(timer);
    await rm(tmp, { recursive: true, force: true });
    if (code !== 0) {
      throw new Error(`zhestd exited with ${code ?? signal}; its stderr:\n${log}`);
    }
    return code;
  }

  return { url: `http://127.0.0.1:${port}`, port, tmp, stop, stderr: () => log };
}

// For a test file: startServer(opts) before its first test, stop() after
// its last. The object returned gets the server's fields (url, port, tmp,
// stop, stderr) once it has started.
export function fileServer(opts = {}) {
  const srv = {};
  before(async () => { Object.assign(srv, await startServer(opts)); });
  after(async () => { await srv.stop?.(); });
  return srv;
}

// Resolves to the port once the daemon says it is listening; rejects with
// its stderr if it exits or stays silent for START_TIMEOUT_MS.
function waitForListening(child, log, exited) {
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => {
      reject(new Error(`zhestd did not start in ${START_TIMEOUT_MS} ms; stderr:\n${log()}`));
    }, START_TIMEOUT_MS);
    const check = () => {
      const m = /listening on http:\/\/[\d.]+:(\d+)/.exec(log());
      if (m) {
        clearTimeout(timer);
        child.stderr.off('data', check);
        resolve(Number(m[1]));
      }
    };
    child.stderr.on('data', check);
    exited.then(({ code, signal, err }) => {
      clearTimeout(timer);
      reject(new Error(`zhestd ${err ? `failed: ${err.message}` : `exited with ${code ?? signal}`}` +
                       ` before listening; stderr:\n${log()}`));
    });
  });
}

function reply(status, headers, body) {
  return { status, headers, body, json: () => JSON.parse(body.toString('utf8')) };
}

// One request with node:http, which leaves the body as sent (gzip stays
// gzip). Resolves to { status, headers (lower-case names), body: Buffer,
// json() }.
export function request(url, { method = 'GET', headers = {}, body } = {}) {
  return new Promise((resolve, reject) => {
    const req = http.request(url, { method, headers, agent: false }, (res) => {
      const chunks = [];
      res.on('data', (c) => chunks.push(c));
      res.on('end', () => resolve(reply(res.statusCode, res.headers, Buffer.concat(chunks))));
      res.on('error', reject);
    });
    req.on('error', reject);
    req.end(body);
  });
}

export function get(url, headers = {}) {
  return request(url, { headers });
}

// Parses "HTTP/1.1 200 OK\r\nName: value\r\n...\r\n\r\nbody".
function parseResponse(buf) {
  const end = buf.indexOf('\r\n\r\n');
  if (end < 0) return null;
  const [statusLine, ...lines] = buf.subarray(0, end).toString('latin1').split('\r\n');
  const headers = {};
  for (const line of lines) {
    const i = line.indexOf(':');
    headers[line.slice(0, i).trim().toLowerCase()] = line.slice(i + 1).trim();
  }
  return { status: Number(statusLine.split(' ')[1]), headers, body: buf.subarray(end + 4) };
}

// Sends bytes that fetch and node:http refuse to (raw targets such as
// /..%2f.., absolute-form URIs, odd methods, endless bodies) and reads one
// response. `parts` is a string, a Buffer, or an array of them written one
// after another (writes after the server has answered are dropped).
// Resolves to { status, headers, body: Buffer, json() }, status 0 when the
// server closed without answering.
export function rawRequest(port, parts, { timeoutMs = 5000 } = {}) {
  const queue = Array.isArray(parts) ? [...parts] : [parts];
  return new Promise((resolve, reject) => {
    const sock = net.connect(port, '127.0.0.1');
    let data = Buffer.alloc(0);
    let settled = false;
    const finish = () => {
      if (settled) return;
      settled = true;
      clearTimeout(timer);
      sock.destroy();
      const r = parseResponse(data);
      resolve(r ? reply(r.status, r.headers, r.body) : reply(0, {}, data));
    };
    const timer = setTimeout(finish, timeoutMs);
    const writeNext = () => {
      if (settled || sock.destroyed || queue.length === 0) return;
      sock.write(queue.shift(), writeNext);
    };
    sock.on('connect', writeNext);
    sock.on('data', (c) => {
      data = Buffer.concat([data, c]);
      const r = parseResponse(data);
      const len = r && Number(r.headers['content-length']);
      if (r && Number.isFinite(len) && r.body.length >= len) {
        data = data.subarray(0, data.length - (r.body.length - len));
        finish();
      }
    });
    sock.on('end', finish);
    sock.on('close', finish);
    sock.on('error', (err) => {
      if (err.code === 'EPIPE' || err.code === 'ECONNRESET') finish();
      else if (!settled) { settled = true; clearTimeout(timer); reject(err); }
    });
  });
}
