// What every browser test shares: headless Chromium with software WebGL 2
// (SwiftShader), a zhestd (a fresh one, or ZHEST_URL's), pages that record
// console errors and page errors, and the artifacts folder.
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { chromium } from 'playwright-core';

export const ARTIFACTS = new URL('../artifacts/', import.meta.url);
export const CHROMIUM_ARGS = [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--no-first-run',
  '--use-gl=angle', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
];

/**
 * SwiftShader reports its own performance notes ("GPU stall due to
 * ReadPixels") whenever a screenshot reads the canvas back; they come from
 * the test's screenshots, not from the page.
 */
const driverNote = (text) => /GL Driver Message \(OpenGL, Performance/.test(text);

/**
 * A zhestd: ZHEST_URL's (ZHEST_DB its database, for tokens), or a fresh one on a
 * free port. {url, db, zhestd, schema, stop}.
 */
export async function server() {
  const { startServer, zhestd, repoRoot } = await import('../api/lib.mjs');
  const schema = process.env.ZHEST_SCHEMA || path.join(repoRoot, 'schema');
  if (process.env.ZHEST_URL) {
    return { url: process.env.ZHEST_URL, db: process.env.ZHEST_DB, zhestd, schema, stop: async () => {} };
  }
  const srv = await startServer();
  return { ...srv, db: path.join(srv.tmp, 'zhest.db'), zhestd, schema };
}

export function launch() {
  mkdirSync(ARTIFACTS, { recursive: true });
  return chromium.launch({ executablePath: '/usr/bin/chromium', args: CHROMIUM_ARGS });
}

/** A new page whose console errors, warnings, page errors and failed requests go into `problems`. */
export async function watchedPage(browser, problems, viewport = { width: 1200, height: 820 }) {
  const page = await browser.newPage({ viewport });
  page.on('console', (m) => {
    if (m.type() === 'error' || (m.type() === 'warning' && !driverNote(m.text()))) {
      problems.push(`${page.url()}: console ${m.type()}: ${m.text()}`);
    }
  });
  page.on('pageerror', (e) => problems.push(`${page.url()}: pageerror: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()}`));
  return page;
}

/** A zhestd, a browser and one watched page on it (see watchedPage). */
export async function open(problems, viewport) {
  const srv = await server();
  const browser = await launch();
  const page = await watchedPage(browser, problems, viewport);
  return { srv, browser, page };
}

/** Undoes open(), whatever part of it succeeded. */
export async function close({ browser, srv } = {}) {
  await browser?.close();
  await srv?.stop();
}

export function saveArtifact(name, png) {
  writeFileSync(new URL(name, ARTIFACTS), png);
}

const AXE = readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');

/** axe-core's violations on `page` as it stands, as "rule: targets" lines (WCAG A and AA and best practice). */
export async function axeViolations(page) {
  // evaluated over the devtools protocol: the pages' Content-Security-Policy
  // (scripts from their origin only) refuses an injected <script>, rightly
  await page.evaluate(AXE);
  const found = await page.evaluate(async () => (await window.axe.run(document)).violations);
  return found.map((v) => `${v.id}: ${v.nodes.map((n) => n.target.join(' ')).join(', ')}`);
}
