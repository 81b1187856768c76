// HTTP figures (printed, nothing asserted; run by `make bench`):
// - the GLB's size, plain and gzip;
// - requests per second with wrk for a sign's motion (identity, gzip, 304);
// - a sentence: cached (one URL) against uncached (every request a new
//   speed, so it is built each time), and nginx serving the same bytes
//   precompressed with gzip_static, in the same run, with the ratios.
// wrk and nginx come from `make deps-bench`; a part is skipped without them.
import { execFile, execFileSync, spawn } from 'node:child_process';
import { mkdtemp, rm, writeFile } from 'node:fs/promises';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { promisify } from 'node:util';
import { gunzipSync, gzipSync } from 'node:zlib';
import { startServer, get } from '../api/lib.mjs';

const WRK_SECONDS = 5;
const run = promisify(execFile);

function has(cmd, args) {
  try {
    execFileSync(cmd, args, { stdio: 'ignore' });
    return true;
  } catch (err) {
    return err.status !== undefined && err.code !== 'ENOENT'; // wrk --version exits 1
  }
}

// Runs wrk against url (asynchronously, so that this process keeps reading
// the daemon's access log: a full pipe would stall the daemon).
async function wrk(url, { headers = [], script } = {}) {
  const args = ['-t2', '-c32', `-d${WRK_SECONDS}s`, '--latency'];
  for (const h of headers) args.push('-H', h);
  if (script) args.push('-s', script);
  const { stdout } = await run('wrk', [...args, url], { encoding: 'utf8' });
  const rps = /Requests\/sec:\s+([\d.]+)/.exec(stdout);
  const p99 = /99%\s+([\d.]+\w+)/.exec(stdout);
  return { rps: rps ? Number(rps[1]) : NaN, p99: p99 ? p99[1] : '?' };
}

const fmt = (r) => `${r.rps.toFixed(0)} req/s (p99 ${r.p99})`;

function freePort() {
  return new Promise((resolve) => {
    const s = net.createServer().listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}

// nginx on loopback serving dir with gzip_static; resolves to stop().
async function startNginx(dir, port) {
  const conf = path.join(dir, 'nginx.conf');
  await writeFile(conf, `worker_processes 2; daemon off; pid ${dir}/nginx.pid; error_log ${dir}/error.log;
events { worker_connections 1024; }
http { access_log off; gzip_static on; default_type application/json;
  server { listen 127.0.0.1:${port}; root ${dir}; location / { etag on; } } }\n`);
  const child = spawn('nginx', ['-c', conf, '-p', dir], { stdio: 'ignore' });
  for (let i = 0; i < 50; i++) {
    if (await new Promise((r) => net.connect(port, '127.0.0.1').on('connect', function () { this.end(); r(true); }).on('error', () => r(false)))) break;
    await new Promise((r) => setTimeout(r, 100));
  }
  return () => new Promise((r) => { child.on('exit', r); child.kill('SIGQUIT'); });
}

// Every wrk connection comes from one address, as behind a proxy: the
// per-address limits and the pool's queue are raised so that the figures
// measure the work and not 503s.
const srv = await startServer({ args: ['--max-conns-per-ip', '512', '--max-jobs-per-ip', '64', '--queue', '64'] });
const tmp = await mkdtemp(path.join(os.tmpdir(), 'zhest-bench-'));
try {
  const glbUrl = `${srv.url}/api/v1/avatars/default/model.glb`;
  const plain = await get(glbUrl);
  const gz = await get(glbUrl, { 'accept-encoding': 'gzip' });
  console.log(`glb_bytes ${plain.body.length}`);
  console.log(`glb_gzip_bytes ${gz.body.length} (${(plain.body.length / gz.body.length).toFixed(1)}x smaller, ` +
    `${gunzipSync(gz.body).equals(plain.body) ? 'same bytes unzipped' : 'DIFFERENT bytes unzipped'})`);

  const found = JSON.parse((await get(`${srv.url}/api/v1/signs?q=${encodeURIComponent('дякую')}`)).body);
  const id = found.signs[0].id;
  const motionUrl = `${srv.url}/api/v1/signs/${id}/motion`;
  const motion = await get(motionUrl);
  console.log(`motion_bytes ${motion.body.length} (${JSON.parse(motion.body).frames.length} frames)`);
  const seqPath = `/api/v1/sequence?text=${encodeURIComponent('Дякую мама тато друг')}`;
  const seq = await get(srv.url + seqPath);
  console.log(`sequence_bytes ${seq.body.length} (${JSON.parse(seq.body).frames.length} frames)`);

  if (!has('wrk', ['--version'])) {
    console.log('wrk: not installed; requests per second skipped (make deps-bench)');
  } else {
    const a = await wrk(motionUrl);
    const b = await wrk(motionUrl, { headers: ['Accept-Encoding: gzip'] });
    const c = await wrk(motionUrl, { headers: [`If-None-Match: ${motion.headers.etag}`] });
    console.log(`motion_rps_identity ${fmt(a)}`);
    console.log(`motion_rps_gzip ${fmt(b)}, ratio to identity ${(b.rps / a.rps).toFixed(2)}`);
    console.log(`motion_rps_304 ${fmt(c)}, ratio to identity ${(c.rps / a.rps).toFixed(2)}`);

    const gzHeader = ['Accept-Encoding: gzip'];
    const cached = await wrk(srv.url + seqPath, { headers: gzHeader });
    const script = path.join(tmp, 'uncached.lua');
    await writeFile(script, `request = function()
  return wrk.format(nil, "${seqPath}&speed=" .. string.format("%.4f", 0.25 + math.random() * 3.7))
end\n`);
    const uncached = await wrk(srv.url + seqPath, { headers: gzHeader, script });
    console.log(`sequence_rps_cached_gzip ${fmt(cached)}`);
    console.log(`sequence_rps_uncached_gzip ${fmt(uncached)}, cached/uncached ${(cached.rps / uncached.rps).toFixed(1)}x`);

    if (!has('nginx', ['-v'])) {
      console.log('nginx: not installed; the comparison is skipped (make deps-bench)');
    } else {
      await writeFile(path.join(tmp, 'seq.json'), seq.body);
      await writeFile(path.join(tmp, 'seq.json.gz'), gzipSync(seq.body, { level: 9 }));
      const port = await freePort();
      const stop = await startNginx(tmp, port);
      try {
        const ng = await wrk(`http://127.0.0.1:${port}/seq.json`, { headers: gzHeader });
        console.log(`nginx_gzip_static_rps ${fmt(ng)}; zhestd cached / nginx ${(cached.rps / ng.rps).toFixed(2)}`);
      } finally {
        await stop();
      }
    }
  }
} finally {
  await srv.stop();
  await rm(tmp, { recursive: true, force: true });
}
