// HTTP figures (printed, nothing asserted; run by `make bench`), every one
// beside what it is compared with in the same run, and the machine's load
// before and after (the box is shared: absolute numbers move, ratios less):
// - the GLB's size, plain and gzip;
// - a sign's motion and a cached five-word sentence (gzip), zhestd against
//   nginx serving the very same gzip bytes with gzip_static;
// - the sentence's content-addressed URL (immutable) against the same;
// - uncached ten-word sentences, every request a different text: the JSON
//   form against the binary one, with the planned transitions kept warm,
//   and the daemon's CPU time per request (user + system, from /proc), which
//   the other work on a shared machine moves less than requests per second;
// - with ZHESTD_OLD=path/to/an/older/zhestd, the cached sentence and the
//   uncached JSON and binary ones on that build too, new / old; it reads
//   the schema and web root of ZHESTD_OLD_ROOT, else of the tree it was
//   built in (ROOT/build/zhestd, as wire.mjs builds build/bench-old/REF/)
//   when that has a schema/, else this tree's (an older build may not
//   start on a newer schema).
// Both servers log every request to a file. wrk and nginx come from
// `make deps-bench`; a part is skipped without them.
import { execFile, execFileSync, spawn } from 'node:child_process';
import { chmod, mkdtemp, readFile, rm, writeFile } from 'node:fs/promises';
import { closeSync, existsSync, openSync } from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { promisify } from 'node:util';
import { gunzipSync, gzipSync } from 'node:zlib';
import { get, repoRoot, zhestd } from '../api/lib.mjs';

const WRK_SECONDS = Number(process.env.WRK_SECONDS || 5);
const WARM_SECONDS = Number(process.env.WARM_SECONDS || 8);
const VOCABULARY = 30; // dictionary words the uncached texts are drawn from
const BINARY = 'application/vnd.zhest.motion';
const run = promisify(execFile);

function has(cmd, args) {
  try {
    execFileSync(cmd, args, { stdio: 'ignore' });
    return true;
  } catch (err) {
    return err.status !== undefined && err.code !== 'ENOENT'; // wrk --version exits 1
  }
}

const load = () => os.loadavg().map((x) => x.toFixed(2)).join(' ');

async function wrk(url, { headers = [], script, connections = 32, seconds = WRK_SECONDS } = {}) {
  const args = ['-t2', `-c${connections}`, `-d${seconds}s`, '--latency'];
  for (const h of headers) args.push('-H', h);
  if (script) args.push('-s', script);
  const { stdout } = await run('wrk', [...args, url], { encoding: 'utf8' });
  const rps = /Requests\/sec:\s+([\d.]+)/.exec(stdout);
  const n = /(\d+) requests in/.exec(stdout);
  const p99 = /99%\s+([\d.]+\w+)/.exec(stdout);
  const non2xx = /Non-2xx or 3xx responses:\s+(\d+)/.exec(stdout);
  return { rps: rps ? Number(rps[1]) : NaN, p99: p99 ? p99[1] : '?', bad: non2xx ? Number(non2xx[1]) : 0,
    requests: n ? Number(n[1]) : NaN };
}

// The CPU seconds process pid has used (Linux: utime + stime, in ticks of 1/100 s).
async function cpuSeconds(pid) {
  const f = (await readFile(`/proc/${pid}/stat`, 'utf8')).split(') ')[1].split(' ');
  return (Number(f[11]) + Number(f[12])) / 100;
}

// wrk as above, with the daemon's CPU milliseconds per request.
async function wrkCpu(srv, url, opts) {
  const before = await cpuSeconds(srv.pid);
  const r = await wrk(url, opts);
  r.cpuMs = ((await cpuSeconds(srv.pid)) - before) * 1000 / r.requests;
  return r;
}

const fmt = (r) => `${r.rps.toFixed(0)} req/s (p99 ${r.p99}${r.bad ? `, ${r.bad} non-2xx` : ''}` +
  `${r.cpuMs ? `, ${r.cpuMs.toFixed(2)} ms CPU a request` : ''})`;
const ratio = (a, b) => (a.rps / b.rps).toFixed(2);

function freePort() {
  return new Promise((resolve) => {
    const s = net.createServer().listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}

async function waitPort(port) {
  for (let i = 0; i < 600; i++) {
    const up = await new Promise((r) => net.connect(port, '127.0.0.1')
      .on('connect', function () { this.end(); r(true); }).on('error', () => r(false)));
    if (up) return;
    await new Promise((r) => setTimeout(r, 100));
  }
  throw new Error(`nothing listens on ${port}`);
}

// Every wrk connection comes from one address, as behind a proxy: the
// per-address limits and the pool's queue are raised so that the figures
// measure the work and not 503s (on a build that has these options).
const POOL_ARGS = ['--max-jobs-per-ip', '64', '--queue', '64'];
const poolArgs = (bin) => (execFileSync(bin, ['--help'], { encoding: 'utf8' }).includes('--max-jobs-per-ip') ? POOL_ARGS : []);

// The source tree whose schema/ and web/ build `bin` is served with.
function treeOf(bin) {
  if (process.env.ZHESTD_OLD_ROOT) return process.env.ZHESTD_OLD_ROOT;
  const built = path.resolve(path.dirname(bin), '..');
  return existsSync(path.join(built, 'schema')) ? built : repoRoot;
}

// zhestd `bin` on a fresh database in dir, its log in a file (as nginx's),
// with the schema and web root of the tree `root`.
async function startDaemon(bin, dir, extra = [], root = repoRoot) {
  const port = await freePort();
  const log = openSync(path.join(dir, 'zhestd.log'), 'w');
  const child = spawn(bin, ['--port', String(port), '--bind', '127.0.0.1', '--db', path.join(dir, 'zhest.db'),
    '--web', path.join(root, 'web'), '--schema', path.join(root, 'schema'), '--max-conns-per-ip', '512',
    ...extra],
  { stdio: ['ignore', 'ignore', log] });
  closeSync(log);
  const exited = new Promise((r) => child.on('exit', r));
  const early = exited.then(async (code) => {
    throw new Error(`${bin} exited (${code}) before it listened: ${await readFile(path.join(dir, 'zhestd.log'), 'utf8')}`);
  });
  await Promise.race([waitPort(port), early]);
  early.catch(() => {}); // exiting later is stop()'s
  return { url: `http://127.0.0.1:${port}`, pid: child.pid, stop: () => { child.kill('SIGTERM'); return exited; } };
}

// nginx on loopback serving dir with gzip_static; resolves to stop().
async function startNginx(dir, port) {
  const conf = path.join(dir, 'nginx.conf');
  await writeFile(conf, `worker_processes 2; daemon off; pid ${dir}/nginx.pid; error_log ${dir}/error.log;
events { worker_connections 1024; }
http { access_log ${dir}/access.log; gzip_static on; default_type application/json;
  server { listen 127.0.0.1:${port}; root ${dir}; location / { etag on; } } }\n`);
  const child = spawn('nginx', ['-c', conf, '-p', dir], { stdio: 'ignore' });
  await waitPort(port);
  return () => new Promise((r) => { child.on('exit', r); child.kill('SIGQUIT'); });
}

// A wrk script asking for a new ten-word text every request. Each wrk
// thread seeds its own generator (setup numbers them): seeded alike, the
// second thread asked the first one's texts again, answered from the cache.
async function textScript(dir, words, accept) {
  const file = path.join(dir, `texts-${accept ? 'bin' : 'json'}.lua`);
  await writeFile(file, `local words = {${words.map((w) => `"${encodeURIComponent(w)}"`).join(',')}}
local threads = 0
function setup(thread) threads = threads + 1; thread:set("id", threads) end
function init(args) math.randomseed(${Date.now() % 100000} + 7919 * id) end
request = function()
  local t = {}
  for i = 1, 10 do t[i] = words[math.random(#words)] end
  return wrk.format(nil, "/api/v1/sequence?text=" .. table.concat(t, "%20"))
end\n`);
  return file;
}

const gz = ['Accept-Encoding: gzip'];
const SENTENCE = `/api/v1/sequence?text=${encodeURIComponent('Дякую мама тато друг привіт')}`;

// The figures of one build; `nginx` (a folder) gets the bytes nginx serves.
async function measure(bin, tmp, { nginx, label, root }) {
  const dir = await mkdtemp(path.join(tmp, `${label}-`));
  const srv = await startDaemon(bin, dir, poolArgs(bin), root);
  const out = {};
  try {
    const signs = JSON.parse((await get(`${srv.url}/api/v1/signs?limit=200`)).body).signs;
    const words = signs.filter((s) => s.kind === 'sign' && !/\s/.test(s.words[0])).map((s) => s.words[0]).slice(0, VOCABULARY);
    const id = signs.find((s) => s.gloss === 'ДЯКУЮ').id;
    const motionUrl = `${srv.url}/api/v1/signs/${id}/motion`;
    const motion = await get(motionUrl);
    const seq = await get(srv.url + SENTENCE);
    const seqGz = await get(srv.url + SENTENCE, { 'accept-encoding': 'gzip' });
    out.sizes = `motion ${motion.body.length} B; sentence ${seq.body.length} B, ${seqGz.body.length} B gzip` +
      ` (${JSON.parse(seq.body).frames.length} frames)`;
    if (label === 'new') {
      const glb = await get(`${srv.url}/api/v1/avatars/default/model.glb`);
      const glbGz = await get(`${srv.url}/api/v1/avatars/default/model.glb`, { 'accept-encoding': 'gzip' });
      out.glb = `glb ${glb.body.length} B, ${glbGz.body.length} B gzip (${(glb.body.length / glbGz.body.length).toFixed(1)}x smaller, ` +
        `${gunzipSync(glbGz.body).equals(glb.body) ? 'same bytes unzipped' : 'DIFFERENT bytes unzipped'})`;
      const bin = await get(srv.url + SENTENCE, { accept: BINARY, 'accept-encoding': 'gzip' });
      out.sizes += `; binary ${gunzipSync(bin.body).length} B, ${bin.body.length} B gzip`;
      out.contentLocation = seq.headers['content-location'];
    }
    if (nginx) {
      const motionGz = await get(motionUrl, { 'accept-encoding': 'gzip' });
      await writeFile(path.join(nginx, `${label}-motion.json`), motion.body);
      await writeFile(path.join(nginx, `${label}-motion.json.gz`),
        motionGz.headers['content-encoding'] === 'gzip' ? motionGz.body : gzipSync(motion.body));
      await writeFile(path.join(nginx, `${label}-seq.json`), seq.body);
      await writeFile(path.join(nginx, `${label}-seq.json.gz`), seqGz.body);
    }
    out.motion = await wrk(motionUrl, { headers: gz });
    out.cached = await wrk(srv.url + SENTENCE, { headers: gz });
    if (out.contentLocation) out.named = await wrk(srv.url + out.contentLocation, { headers: gz });
    const jsonScript = await textScript(dir, words, false);
    out.uncachedCold = await wrk(srv.url, { headers: gz, script: jsonScript, connections: 16 });
    await wrk(srv.url, { headers: gz, script: jsonScript, connections: 16, seconds: WARM_SECONDS });
    out.uncached = await wrkCpu(srv, srv.url, { headers: gz, script: jsonScript, connections: 16 });
    const binScript = await textScript(dir, words, true);
    out.uncachedBinary = await wrkCpu(srv, srv.url, { headers: [...gz, `Accept: ${BINARY}`], script: binScript, connections: 16 });
  } finally {
    await srv.stop();
  }
  return out;
}

if (!has('wrk', ['--version'])) {
  console.log('wrk: not installed; requests per second skipped (make deps-bench)');
  process.exit(0);
}
console.log(`load average before: ${load()} (${os.cpus().length} CPUs)`);
const tmp = await mkdtemp(path.join(os.tmpdir(), 'zhest-bench-'));
try {
  const withNginx = has('nginx', ['-v']);
  const nginxDir = withNginx ? await mkdtemp(path.join(tmp, 'nginx-')) : null;
  // nginx's workers drop root for nobody, who must be able to read the files.
  if (nginxDir) await Promise.all([chmod(tmp, 0o755), chmod(nginxDir, 0o755)]);
  const now = await measure(zhestd, tmp, { nginx: nginxDir, label: 'new' });
  console.log(now.glb);
  console.log(`sizes: ${now.sizes}`);
  console.log(`motion_gzip ${fmt(now.motion)}`);
  console.log(`sentence_cached_gzip ${fmt(now.cached)}`);
  console.log(`sentence_content_addressed_gzip ${fmt(now.named)} (${now.contentLocation})`);
  console.log(`uncached_10_words_json_cold ${fmt(now.uncachedCold)}`);
  console.log(`uncached_10_words_json_warm ${fmt(now.uncached)}; warm / cold ${ratio(now.uncached, now.uncachedCold)}`);
  console.log(`uncached_10_words_binary_warm ${fmt(now.uncachedBinary)}; binary / json ${ratio(now.uncachedBinary, now.uncached)}`);
  if (withNginx) {
    const port = await freePort();
    const stop = await startNginx(nginxDir, port);
    try {
      const ngMotion = await wrk(`http://127.0.0.1:${port}/new-motion.json`, { headers: gz });
      const ngSeq = await wrk(`http://127.0.0.1:${port}/new-seq.json`, { headers: gz });
      console.log(`nginx_motion_gzip_static ${fmt(ngMotion)}; zhestd / nginx ${ratio(now.motion, ngMotion)}`);
      console.log(`nginx_sentence_gzip_static ${fmt(ngSeq)}; zhestd cached / nginx ${ratio(now.cached, ngSeq)}, ` +
        `content-addressed / nginx ${ratio(now.named, ngSeq)}`);
      const bytes = async (f) => (await readFile(path.join(nginxDir, f))).length;
      console.log(`nginx serves the same bytes: motion ${await bytes('new-motion.json.gz')} B gzip, sentence ${await bytes('new-seq.json.gz')} B gzip`);
    } finally {
      await stop();
    }
  } else {
    console.log('nginx: not installed; the comparison is skipped (make deps-bench)');
  }
  if (process.env.ZHESTD_OLD) {
    const oldRoot = treeOf(process.env.ZHESTD_OLD);
    const old = await measure(process.env.ZHESTD_OLD, tmp, { label: 'old', root: oldRoot });
    console.log(`old build (${process.env.ZHESTD_OLD}, schema and web of ${oldRoot}): sizes ${old.sizes}`);
    console.log(`old_sentence_cached_gzip ${fmt(old.cached)}; new / old ${ratio(now.cached, old.cached)}`);
    console.log(`old_motion_gzip ${fmt(old.motion)}; new / old ${ratio(now.motion, old.motion)}`);
    console.log(`old_uncached_10_words_json_warm ${fmt(old.uncached)}; new / old ${ratio(now.uncached, old.uncached)}, ` +
      `CPU a request old / new ${(old.uncached.cpuMs / now.uncached.cpuMs).toFixed(2)}`);
    console.log(`old_uncached_10_words_binary_warm ${fmt(old.uncachedBinary)}; new / old ${ratio(now.uncachedBinary, old.uncachedBinary)}, ` +
      `CPU a request old / new ${(old.uncachedBinary.cpuMs / now.uncachedBinary.cpuMs).toFixed(2)}`);
  }
} finally {
  await rm(tmp, { recursive: true, force: true });
  console.log(`load average after: ${load()}`);
}
