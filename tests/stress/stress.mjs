// Load and crash tests (issue 13), bounded and on loopback only; figures
// are printed, and the run fails only on lost or corrupted data or on
// errors under load.
//
// 1. wrk at 256 connections for STRESS_SECONDS (60) each on a motion, a
//    sentence and a search, against a zhestd whose per-address limit is
//    raised as for a reverse proxy in front (--max-conns-per-ip 1024):
//    requests/s, p50/p99 latency, socket errors and non-2xx answers.
// 2. STRESS_CYCLES (40) cycles of: start zhestd on one database, write
//    signs from two clients until a kill -9 at a random moment, then
//    PRAGMA integrity_check (sqlite3); at the end every write that was
//    answered 201 must be there.
import { execFile, execFileSync, spawn } from 'node:child_process';
import { promisify } from 'node:util';
import { mkdtemp, rm } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';

import { repoRoot, startServer, zhestd } from '../api/lib.mjs';

const SECONDS = Number(process.env.STRESS_SECONDS ?? 60);
const CYCLES = Number(process.env.STRESS_CYCLES ?? 40);
const schema = path.join(repoRoot, 'schema');
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
let failed = false;

// Asynchronous, so that node keeps reading zhestd's log meanwhile (a full
// pipe would block the daemon's writes).
async function wrk(url) {
  const { stdout: out } = await promisify(execFile)('wrk',
    ['-t2', '-c256', `-d${SECONDS}s`, '--latency', '--timeout', '10s', url], { encoding: 'utf8', maxBuffer: 1 << 24 });
  const num = (re) => { const m = re.exec(out); return m ? m[1] : null; };
  const errors = /Socket errors: connect (\d+), read (\d+), write (\d+), timeout (\d+)/.exec(out);
  const socketErrors = errors ? errors.slice(1).reduce((a, b) => a + Number(b), 0) : 0;
  const non2xx = Number(num(/Non-2xx or 3xx responses: (\d+)/) ?? 0);
  return { rps: num(/Requests\/sec:\s+([\d.]+)/), p50: num(/\s50%\s+(\S+)/), p99: num(/\s99%\s+(\S+)/),
           requests: num(/(\d+) requests in/), socketErrors, non2xx };
}

async function load() {
  const srv = await startServer({ args: ['--max-conns', '1024', '--max-conns-per-ip', '1024'] });
  try {
    const signs = (await (await fetch(`${srv.url}/api/v1/signs?limit=200`)).json()).signs.filter((s) => s.kind === 'sign');
    const targets = {
      motion: `${srv.url}/api/v1/signs/${signs[0].id}/motion`,
      sentence: `${srv.url}/api/v1/sequence?signs=${signs.slice(0, 5).map((s) => s.id).join(',')}`,
      search: `${srv.url}/api/v1/signs?q=${encodeURIComponent('пр')}&limit=20`,
    };
    for (const [name, url] of Object.entries(targets)) {
      if ((await fetch(url)).status !== 200) throw new Error(`${name}: not 200 before the load`);
      const r = await wrk(url);
      console.log(`wrk ${name}: ${r.requests} requests, ${r.rps} req/s, p50 ${r.p50}, p99 ${r.p99}, ` +
                  `socket errors ${r.socketErrors}, non-2xx ${r.non2xx}`);
      if (r.socketErrors || r.non2xx) failed = true;
    }
  } finally {
    await srv.stop();
  }
}

const entry = (gloss) => ({
  gloss, words: [gloss.toLowerCase()], kind: 'sign', provenance: 'written by make stress',
  description: { phases: [{ dominant: { handshape: 'flat', palm: 'self', fingers: 'left',
    location: { level: 'chest', side: 'centre', contact: false } } }] },
});

// Starts zhestd on db and resolves to { child, url } once it listens.
function start(db, port) {
  return new Promise((resolve, reject) => {
    const child = spawn(zhestd, ['--port', String(port), '--db', db, '--schema', schema,
      '--web', path.join(repoRoot, 'web'), '--max-jobs-per-ip', '8'], { stdio: ['ignore', 'ignore', 'pipe'] });
    let log = '';
    child.stderr.on('data', (c) => {
      log += c;
      if (/listening on/.test(log)) resolve({ child, url: `http://127.0.0.1:${port}` });
    });
    child.on('exit', (code) => reject(new Error(`zhestd exited ${code} before listening:\n${log}`)));
  });
}

async function writer(url, token, cycle, who, acked, stop) {
  for (let i = 0; !stop.now; i++) {
    const gloss = `СТРЕС ${cycle} ${who} ${i}`;
    try {
      const res = await fetch(`${url}/api/v1/signs`, {
        method: 'POST',
        headers: { 'content-type': 'application/json', authorization: `Bearer ${token}`, 'idempotency-key': `s-${cycle}-${who}-${i}` },
        body: JSON.stringify(entry(gloss)),
      });
      if (res.status === 201) acked.push({ id: (await res.json()).id, gloss });
    } catch {
      return; // killed
    }
  }
}

async function crashes() {
  const dir = await mkdtemp(path.join(os.tmpdir(), 'zhest-stress-'));
  const db = path.join(dir, 'zhest.db');
  const acked = [];
  let integrityOk = 0;
  try {
    const first = await startServer({ args: ['--db', db] }); // seeds the database once
    const port = first.port;
    await first.stop().catch(() => {});
    const token = execFileSync(zhestd, ['token', 'create', 'stress', '--db', db, '--schema', schema], { encoding: 'utf8' }).trim();
    for (let cycle = 0; cycle < CYCLES; cycle++) {
      const { child, url } = await start(db, port);
      const stop = { now: false };
      const writers = [0, 1].map((w) => writer(url, token, cycle, w, acked, stop));
      await sleep(500 + Math.random() * 1500);
      child.kill('SIGKILL');
      stop.now = true;
      await Promise.all(writers);
      await new Promise((r) => (child.exitCode !== null || child.signalCode ? r() : child.on('exit', r)));
      const check = execFileSync('sqlite3', [db, 'PRAGMA integrity_check;'], { encoding: 'utf8' }).trim();
      if (check === 'ok') integrityOk++;
      else { failed = true; console.log(`cycle ${cycle}: integrity_check: ${check}`); }
    }
    const { child, url } = await start(db, port);
    let missing = 0;
    for (const { id, gloss } of acked) {
      const r = await fetch(`${url}/api/v1/signs/${id}`);
      if (r.status !== 200 || (await r.json()).gloss !== gloss) missing++;
    }
    child.kill('SIGTERM');
    console.log(`kill -9: ${CYCLES} cycles, integrity_check ok ${integrityOk}/${CYCLES}, ` +
                `${acked.length} writes answered 201, ${missing} of them missing`);
    if (missing || acked.length === 0) failed = true;
  } finally {
    await rm(dir, { recursive: true, force: true });
  }
}

await load();
await crashes();
process.exit(failed ? 1 : 0);
