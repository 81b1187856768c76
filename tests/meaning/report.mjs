// The meaning run: starts a real zhestd, measures every seed sign and a
// sweep of the inventory through /synthesize, prints every failure and
// writes tests/artifacts/meaning-report.txt with a count per check.
//   node tests/meaning/report.mjs               print, compare with known-failures.json
//   node tests/meaning/report.mjs --write-known  rewrite known-failures.json from today's run
//   node tests/meaning/report.mjs --only ДЯКУЮ   only the entries whose name contains the text
//                                                (prints them; the report file is left alone)
import { mkdir, readFile, writeFile } from 'node:fs/promises';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { request, startServer, repoRoot } from '../api/lib.mjs';
import { parseGlb } from './glb.mjs';
import { evaluate, makeContext } from './checks.mjs';
import { sweepCases } from './sweep.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
export const KNOWN_PATH = path.join(here, 'known-failures.json');
export const REPORT_PATH = path.join(repoRoot, 'tests', 'artifacts', 'meaning-report.txt');

// One request on its own connection (lib.mjs, agent: false): a kept-alive
// socket that the daemon closes while this process measures would fail.
async function getJson(url, { method = 'GET', body } = {}) {
  const headers = body ? { 'content-type': 'application/json' } : {};
  const r = await request(url, { method, headers, body });
  return { status: r.status, body: r.json() };
}

// The measuring context of the server's default avatar.
export async function avatarContext(base) {
  const avatar = (await getJson(`${base}/avatars/default`)).body;
  // The plain floats: this reader is independent of the page's and has no meshopt decoder.
  const glb = (await request(`${base}/avatars/default/model.glb?compress=none`)).body;
  const inventory = (await getJson(`${base}/inventory`)).body;
  return { ctx: makeContext(avatar.skeleton.bones, parseGlb(glb), inventory), inventory };
}

// Yields what each of `loads` (functions returning promises) resolves to,
// in order, the next one started before this one is handed over: the daemon
// synthesises the next motion while this process measures the last. One
// request at a time is in flight, within the daemon's per-address limit.
async function* ahead(loads) {
  const start = (i) => {
    if (i >= loads.length) return null;
    const p = loads[i]();
    p.catch(() => {}); // awaited below; not an unhandled rejection meanwhile
    return p;
  };
  let next = start(0);
  for (let i = 0; i < loads.length; i++) {
    const got = await next;
    next = start(i + 1);
    yield got;
  }
}

// Runs everything against a zhestd at `base` (.../api/v1). Returns
// { failures, errors, skipped, entries, sites }. `only` keeps the
// entries whose name contains it; `context` is avatarContext(base)'s
// answer where the caller has it already.
export async function runMeaning(base, only = '', context = null) {
  const { ctx, inventory } = context ?? await avatarContext(base);
  const failures = [];
  const errors = [];
  const skipped = [];
  let entries = 0;
  const list = [];
  for (let offset = 0; ; ) {
    const page = (await getJson(`${base}/signs?limit=50&offset=${offset}`)).body;
    list.push(...page.signs);
    offset += page.signs.length;
    if (!page.signs.length || offset >= page.total) break;
  }
  const signs = list.filter((s) => s.gloss.includes(only)).map((s) => async () => {
    const sign = (await getJson(`${base}/signs/${s.id}`)).body;
    return { s, sign, motion: sign.description ? (await getJson(`${base}/signs/${s.id}/motion`)).body : null };
  });
  for await (const { s, sign, motion } of ahead(signs)) {
    if (!sign.description) { skipped.push(`${s.gloss}: no description (hand-keyed)`); continue; }
    entries++;
    try {
      failures.push(...evaluate(ctx, s.gloss, sign.description, motion));
    } catch (err) {
      errors.push(`${s.gloss}: ${err.stack}`);
    }
  }
  const cases = sweepCases(inventory).filter((c) => c.name.includes(only)).map((c) => async () =>
    ({ c, r: await getJson(`${base}/synthesize`, { method: 'POST', body: JSON.stringify({ description: c.description }) }) }));
  for await (const { c, r } of ahead(cases)) {
    if (r.status !== 200) {
      if (c.mayRefuse) skipped.push(`${c.name}: refused (${r.body.error?.message})`);
      else failures.push({ entry: c.name, phase: '-', hand: '-', check: 'synthesize', measured: `${r.status} ${JSON.stringify(r.body.error)}`, wanted: '200 and a motion' });
      continue;
    }
    entries++;
    try {
      failures.push(...evaluate(ctx, c.name, c.description, r.body));
    } catch (err) {
      errors.push(`${c.name}: ${err.stack}`);
    }
  }
  return { failures, errors, skipped, entries, sites: ctx.sites };
}

// The key of a failure in known-failures.json: entry and check.
export const pairKey = (f) => `${f.entry} | ${f.check}`;

export function formatReport(run, known) {
  const lines = [];
  const byCheck = {};
  const byEntry = {};
  for (const f of run.failures) {
    byCheck[f.check] = (byCheck[f.check] ?? 0) + 1;
    byEntry[f.entry] = (byEntry[f.entry] ?? 0) + 1;
  }
  const pairs = [...new Set(run.failures.map(pairKey))];
  const knownSet = new Set(known);
  const fresh = pairs.filter((p) => !knownSet.has(p));
  const passing = known.filter((p) => !pairs.includes(p));
  lines.push(`meaning check: ${run.entries} entries measured, ${run.failures.length} failures in ${pairs.length} entry+check pairs`);
  lines.push(`KNOWN FAILURES listed: ${known.length} (new: ${fresh.length}, listed but now passing: ${passing.length})`);
  const entriesOf = (c) => new Set(run.failures.filter((f) => f.check === c).map((f) => f.entry)).size;
  lines.push('', 'failures per check (failures, entries failing it):');
  for (const [c, n] of Object.entries(byCheck).sort((a, b) => b[1] - a[1])) lines.push(`  ${c.padEnd(16)} ${String(n).padStart(4)}  ${String(entriesOf(c)).padStart(4)}`);
  lines.push('', 'worst entries (failures):');
  for (const [e, n] of Object.entries(byEntry).sort((a, b) => b[1] - a[1]).slice(0, 20)) lines.push(`  ${String(n).padStart(3)}  ${e}`);
  if (fresh.length) lines.push('', 'NEW failures (not in known-failures.json):', ...fresh.map((p) => `  ${p}`));
  if (passing.length) lines.push('', 'listed in known-failures.json but passing now (remove them):', ...passing.map((p) => `  ${p}`));
  if (run.errors.length) lines.push('', 'ERRORS (the check itself failed):', ...run.errors.map((e) => `  ${e}`));
  const r = (v) => (Array.isArray(v) ? `(${v.map((x) => x.toFixed(3)).join(', ')})` : typeof v === 'number' ? v.toFixed(3) : v);
  lines.push('', 'landmarks (rest pose, metres; tests/meaning/sites.mjs says how each is found):');
  for (const [k, v] of Object.entries(run.sites.landmarks)) lines.push(`  ${k.padEnd(12)} ${r(v)}`);
  lines.push('', 'sites: level, wanted height, accepted heights, left site x, centre band, side band (metres)');
  for (const [k, L] of Object.entries(run.sites.levels)) {
    lines.push(`  ${k.padEnd(15)} y ${r(L.y)}  ${r(L.lo)}..${Number.isFinite(L.hi) ? r(L.hi) : 'up'}  x ${r(L.sideX)}  centre |x| ≤ ${r(L.centreHalf)}  side |x| ${r(L.sideMin)}..${r(L.outer)}`);
  }
  lines.push('', 'skipped:', ...run.skipped.map((s) => `  ${s}`));
  lines.push('', 'every failure (entry | phase @frame | hand | check: measured; wanted):');
  for (const f of run.failures) {
    lines.push(`  ${f.entry} | ${f.phase}${f.frame !== undefined ? ` @${f.frame}` : ''} | ${f.hand} | ${f.check}: ${f.measured}; wanted ${f.wanted}`);
  }
  return { text: lines.join('\n') + '\n', fresh, passing, pairs };
}

export async function readKnown() {
  try {
    return JSON.parse(await readFile(KNOWN_PATH, 'utf8')).failures;
  } catch (err) {
    if (err.code === 'ENOENT') return [];
    throw err;
  }
}

export async function writeReport(text) {
  await mkdir(path.dirname(REPORT_PATH), { recursive: true });
  await writeFile(REPORT_PATH, text);
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const at = process.argv.indexOf('--only');
  const only = at > 0 ? process.argv[at + 1] ?? '' : '';
  const server = await startServer();
  let run;
  try {
    run = await runMeaning(`${server.url}/api/v1`, only);
  } finally {
    await server.stop();
  }
  const known = await readKnown();
  const rep = formatReport(run, only ? known.filter((p) => p.split(' | ')[0].includes(only)) : known);
  if (!only) await writeReport(rep.text);
  process.stdout.write(rep.text);
  if (process.argv.includes('--write-known') && !only) {
    const body = {
      about: 'entry | check pairs that fail the meaning check today (tests/meaning). The test fails on a pair not listed and on a listed pair that passes. Regenerate: node tests/meaning/report.mjs --write-known',
      failures: rep.pairs.sort(),
    };
    await writeFile(KNOWN_PATH, JSON.stringify(body, null, 1) + '\n');
    console.log(`wrote ${rep.pairs.length} pairs to ${KNOWN_PATH}`);
  }
  if (run.errors.length) process.exitCode = 1;
}
