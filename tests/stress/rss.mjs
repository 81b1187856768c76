// The memory bound (issue 13): zhestd's peak RSS through RSS_SENTENCES
// (1,000) distinct heavy sentences, RSS_CONCURRENCY (4) at a time, against
// the bound the README documents (RSS_BOUND_MIB, 256). Each sentence is a
// random list of 10 to 40 of the seed signs at 60 fps, a speed of 0.5 or
// 0.75 and smooth transitions, up to the frame budget (one the server
// refuses as 413 is sent again shorter), so no two share a cache entry and
// every answer is built. Bounded and on loopback; prints the figures and
// fails when the peak is over the bound.
import { spawn } from 'node:child_process';
import { mkdtemp, readFile, rm } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';

import { repoRoot, zhestd } from '../api/lib.mjs';

const SENTENCES = Number(process.env.RSS_SENTENCES ?? 1000);
const CONCURRENCY = Number(process.env.RSS_CONCURRENCY ?? 4);
const BOUND_MIB = Number(process.env.RSS_BOUND_MIB ?? 256);

// kB of a field of /proc/PID/status (VmRSS now, VmHWM the peak so far).
async function statusKb(pid, field) {
  const m = new RegExp(`^${field}:\\s+(\\d+) kB`, 'm').exec(await readFile(`/proc/${pid}/status`, 'utf8'));
  return m ? Number(m[1]) : 0;
}

function start(dir) {
  return new Promise((resolve, reject) => {
    const child = spawn(zhestd, ['--port', '0', '--db', path.join(dir, 'zhest.db'),
      '--schema', path.join(repoRoot, 'schema'), '--web', path.join(repoRoot, 'web'),
      '--max-jobs-per-ip', String(CONCURRENCY)], { stdio: ['ignore', 'ignore', 'pipe'] });
    let log = '';
    child.stderr.on('data', (c) => {
      log += c;
      const m = /listening on (http:\/\/[\d.:]+)/.exec(log);
      if (m) resolve({ child, url: m[1] });
      if (log.length > 1 << 20) log = log.slice(-4096); // the access log is not kept
    });
    child.on('exit', (code) => reject(new Error(`zhestd exited ${code} before listening:\n${log}`)));
  });
}

// A random pick of n of ids (Fisher-Yates on a copy).
function pick(ids, n) {
  const a = [...ids];
  for (let i = a.length - 1; i > 0; i--) {
    const j = Math.floor(Math.random() * (i + 1));
    [a[i], a[j]] = [a[j], a[i]];
  }
  return a.slice(0, n);
}

const dir = await mkdtemp(path.join(os.tmpdir(), 'zhest-rss-'));
// Seeded by a first start, so that the peak measured is the serving one's.
const seeding = await start(dir);
seeding.child.kill('SIGTERM');
await new Promise((r) => (seeding.child.exitCode !== null ? r() : seeding.child.on('exit', r)));
const { child, url } = await start(dir);
let failed = false;
try {
  const { signs } = await (await fetch(`${url}/api/v1/signs?limit=200`)).json();
  const ids = signs.filter((s) => s.kind === 'sign').map((s) => s.id);
  const startKb = await statusKb(child.pid, 'VmRSS');
  const seen = new Set();
  const t0 = Date.now();
  let next = 0;
  let built = 0;
  let refused = 0;
  let bytes = 0;
  let other = 0;
  const one = async () => {
    for (let n = 10 + Math.floor(Math.random() * 31); n >= 2; n = Math.floor(n * 0.7)) {
      let q;
      do q = `signs=${pick(ids, n).join(',')}&fps=60&speed=${Math.random() < 0.5 ? '0.5' : '0.75'}&transition=smooth`;
      while (seen.has(q));
      seen.add(q);
      const res = await fetch(`${url}/api/v1/sequence?${q}`);
      const body = await res.arrayBuffer();
      if (res.status === 200) { built++; bytes += body.byteLength; return; }
      if (res.status === 413) { refused++; continue; }
      if (res.status === 503) { other++; await new Promise((r) => setTimeout(r, 200)); continue; }
      throw new Error(`${res.status} for ${q}: ${Buffer.from(body).toString().slice(0, 200)}`);
    }
  };
  await Promise.all(Array.from({ length: CONCURRENCY }, async () => {
    while (next < SENTENCES) {
      next++;
      await one();
    }
  }));
  const peakKb = await statusKb(child.pid, 'VmHWM');
  const endKb = await statusKb(child.pid, 'VmRSS');
  const mib = (kb) => (kb / 1024).toFixed(0);
  console.log(`rss: ${built} distinct sentences built (${(bytes / 1e6).toFixed(0)} MB of JSON, ` +
              `${refused} refused 413 first and sent shorter, ${other} busy 503 retried) in ` +
              `${((Date.now() - t0) / 1000).toFixed(0)} s, ${CONCURRENCY} at a time; RSS ${mib(startKb)} MiB ` +
              `before, ${mib(endKb)} MiB after, peak ${mib(peakKb)} MiB (bound ${BOUND_MIB} MiB)`);
  if (peakKb > BOUND_MIB * 1024) failed = true;
} finally {
  child.kill('SIGTERM');
  await new Promise((r) => (child.exitCode !== null ? r() : child.on('exit', r)));
  await rm(dir, { recursive: true, force: true });
}
process.exit(failed ? 1 : 0);
