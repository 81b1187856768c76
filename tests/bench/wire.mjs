// The avatar on the wire and the embed's first moving frame (make bench;
// figures printed, nothing asserted), in one run with the machine's load
// before and after (the box is shared: absolute numbers move, ratios less):
// - model.glb's bytes, raw and gzip: the compressed default against
//   ?compress=none (the plain floats of before), and how far the decoded
//   mesh lies from the full-precision one;
// - the iframe embed (/embed.html?signs=...&autoplay=1, each run in a fresh
//   browser context, so a cold cache) from its navigation to its first
//   moving frame (the first 'frame' event past frame 0), this build against
//   today's code path: the tree of BENCH_OLD_REF (default 5c2b05c, main
//   before the compressed GLB), built into build/bench-old/ on first use and
//   served from a second port. Runs alternate between the two; medians of
//   BENCH_RUNS (5) each, on loopback and through a throttled link
//   (devtools network emulation: 20 Mbit/s, 20 ms latency).
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { gunzipSync } from 'node:zlib';

import { get, repoRoot, startServer } from '../api/lib.mjs';
import { compareForms } from '../api/glbforms.mjs';
import { launch } from '../browser/harness.mjs';

const OLD_REF = process.env.BENCH_OLD_REF || '5c2b05c';
const RUNS = Number(process.env.BENCH_RUNS || 5);
const LINKS = [
  { name: 'loopback', conditions: null },
  { name: '20 Mbit/s, 20 ms', conditions: { offline: false, latency: 20, downloadThroughput: 20e6 / 8, uploadThroughput: 10e6 / 8 } },
];
const SIGN = 'дякую';

const load = () => os.loadavg().map((x) => x.toFixed(2)).join(' ');
const median = (xs) => [...xs].sort((a, b) => a - b)[xs.length >> 1];
const kb = (n) => `${(n / 1000).toFixed(1)} KB`;

/**
 * The old tree's daemon and web/, built once per commit under
 * build/bench-old/; null (the comparison skipped) when it cannot be had,
 * say in a shallow clone.
 */
function oldBuild() {
  try {
    return buildOld();
  } catch (err) {
    console.log(`old build ${OLD_REF}: skipped (${err.message.split('\n')[0]})`);
    return null;
  }
}

function buildOld() {
  const commit = execFileSync('git', ['-C', repoRoot, 'rev-parse', '--short', OLD_REF], { encoding: 'utf8' }).trim();
  const dir = path.join(repoRoot, 'build', 'bench-old', commit);
  const bin = path.join(dir, 'build', 'zhestd');
  if (!existsSync(bin)) {
    mkdirSync(dir, { recursive: true });
    console.log(`building ${OLD_REF} (${commit}) into ${path.relative(repoRoot, dir)} ...`);
    execFileSync('sh', ['-c', `git -C "${repoRoot}" archive ${commit} | tar -x -C "${dir}"`]);
    execFileSync('make', ['-C', dir, '--no-print-directory', '-s', 'build/zhestd'], { stdio: ['ignore', 'ignore', 'inherit'] });
  }
  return { commit, dir, bin };
}

async function wireFigures(srv) {
  const url = `${srv.url}/api/v1/avatars/default/model.glb`;
  const packedGz = (await get(url, { 'accept-encoding': 'gzip' })).body;
  const plainGz = (await get(`${url}?compress=none`, { 'accept-encoding': 'gzip' })).body;
  const packed = gunzipSync(packedGz);
  const plain = gunzipSync(plainGz);
  const d = await compareForms(new Uint8Array(plain), new Uint8Array(packed));
  const mm = (m) => `${(m * 1000).toFixed(3)} mm`;
  console.log(`model.glb, default avatar (${d.vertices} vertices, ${d.targets} morph targets):`);
  console.log(`  plain (?compress=none): ${plain.length} B raw, ${plainGz.length} B gzip`);
  console.log(`  compressed (default):   ${packed.length} B raw, ${packedGz.length} B gzip`);
  console.log(`  ratio plain / compressed: raw ${(plain.length / packed.length).toFixed(1)}x, ` +
              `gzip ${(plainGz.length / packedGz.length).toFixed(1)}x; on the wire ${kb(packedGz.length)} (bound 300 KB)`);
  console.log(`  error against the plain mesh: position ${mm(d.position)}, morph offset ${mm(d.morph)}, ` +
              `morphed position ${mm(d.morphed)} (max over vertices and targets); normals ${d.normalDegrees.toFixed(2)} deg`);
}

/** One cold embed: ms from the iframe's navigation to its first moving frame, and the bytes it fetched by then. */
async function firstMovingFrame(browser, srv, sign, conditions) {
  const context = await browser.newContext({ viewport: { width: 520, height: 640 } });
  try {
    const page = await context.newPage();
    // Both builds fire 'frame' from <zhest-avatar> as each frame is shown.
    await page.addInitScript(() => {
      const dispatch = EventTarget.prototype.dispatchEvent;
      EventTarget.prototype.dispatchEvent = function (e) {
        if (e.type === 'frame' && e.detail?.frame > 0 && window.firstMoving === undefined) {
          window.firstMoving = performance.now();
          window.bytesBefore = performance.getEntriesByType('resource').reduce((n, r) => n + r.transferSize, 0) +
            performance.getEntriesByType('navigation')[0].transferSize;
        }
        return dispatch.call(this, e);
      };
    });
    if (conditions) {
      const cdp = await context.newCDPSession(page);
      await cdp.send('Network.enable');
      await cdp.send('Network.emulateNetworkConditions', conditions);
    }
    const src = `/embed.html?signs=${sign}&autoplay=1`;
    await page.route(`${srv.url}/bench/host.html`, (route) => route.fulfill({
      contentType: 'text/html; charset=utf-8',
      body: `<!doctype html><meta charset="utf-8"><iframe src="${src}" width="480" height="600"></iframe>`,
    }));
    await page.goto(`${srv.url}/bench/host.html`);
    const frame = page.frames().find((f) => f.url().includes('/embed.html'));
    await frame.waitForFunction(() => window.firstMoving !== undefined, null, { timeout: 180000, polling: 50 });
    return await frame.evaluate(() => ({ ms: window.firstMoving, bytes: window.bytesBefore }));
  } finally {
    await context.close();
  }
}

async function signId(srv) {
  const r = await get(`${srv.url}/api/v1/signs?q=${encodeURIComponent(SIGN)}`);
  return JSON.parse(r.body).signs[0].id;
}

console.log(`machine load (1/5/15 min) before: ${load()}; ${os.cpus().length} cores`);
const old = oldBuild();
const srv = await startServer();
const oldSrv = old && await startServer({ zhestd: old.bin, args: ['--web', path.join(old.dir, 'web'), '--schema', path.join(old.dir, 'schema')] });
let browser = await launch();

/** firstMovingFrame, tried again (in a new browser if it died) when a run fails. */
async function measured(b, conditions) {
  for (let attempt = 1; ; attempt++) {
    try {
      return await firstMovingFrame(browser, b.srv, b.sign, conditions);
    } catch (err) {
      if (attempt === 3) throw err;
      console.log(`  (${b.name}: a run failed, tried again: ${err.message.split('\n')[0]})`);
      if (!browser.isConnected()) browser = await launch();
    }
  }
}

try {
  await wireFigures(srv);
  const builds = [{ name: 'new', srv, sign: await signId(srv) }];
  if (old) builds.push({ name: `old (${old.commit})`, srv: oldSrv, sign: await signId(oldSrv) });
  console.log(`embed, first moving frame with a cold cache (headless Chromium, SwiftShader), median of ${RUNS} runs each:`);
  for (const link of LINKS) {
    const times = builds.map(() => []);
    const bytes = builds.map(() => []);
    for (let r = 0; r < RUNS; r++) {
      for (const [i, b] of builds.entries()) {
        const m = await measured(b, link.conditions);
        times[i].push(m.ms);
        bytes[i].push(m.bytes);
      }
    }
    const [tNew, tOld] = times.map(median);
    builds.forEach((b, i) => console.log(`  ${link.name}, ${b.name}: ${median(times[i]).toFixed(0)} ms ` +
      `(runs ${times[i].map((t) => t.toFixed(0)).join(', ')}), ${kb(median(bytes[i]))} fetched by then`));
    if (old) console.log(`  ${link.name}: ratio new / old ${(tNew / tOld).toFixed(2)} (target 0.5 or less)`);
  }
} finally {
  await browser.close();
  await srv.stop();
  await oldSrv?.stop();
}
console.log(`machine load after: ${load()}`);
