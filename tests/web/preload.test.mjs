// The iframe embed names its whole module graph in <link rel="modulepreload">,
// so that the browser fetches the modules at once instead of one import
// level after another. The graph is read from the modules' own import
// specifiers (static imports and zhest-avatar.js's list of dynamic ones).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const WEB = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..', 'web');

/** The relative module specifiers a module names ('./x.js', '../js/y.js', '../vendor/z.mjs'). */
function specifiers(file) {
  const text = readFileSync(path.join(WEB, file), 'utf8');
  return [...text.matchAll(/['"](\.\.?\/[\w./-]+\.m?js)['"]/g)].map((m) => m[1]);
}

/** Every module reachable from `entry`, as paths below web/. */
function graph(entry) {
  const seen = new Set();
  const visit = (file) => {
    if (seen.has(file)) return;
    seen.add(file);
    for (const s of specifiers(file)) visit(path.posix.normalize(path.posix.join(path.posix.dirname(file), s)));
  };
  visit(entry);
  return seen;
}

test('embed.html preloads exactly the modules the embed loads', () => {
  const html = readFileSync(path.join(WEB, 'embed.html'), 'utf8');
  const entry = html.match(/<script type="module" src="([^"]+)"/)[1];
  const preloaded = [...html.matchAll(/<link rel="modulepreload" href="([^"]+)">/g)].map((m) => m[1]);
  const modules = graph(entry);
  assert.ok(modules.has('vendor/meshopt_decoder.mjs') && modules.has('js/stage.js'), [...modules].join(' '));
  modules.delete(entry);
  assert.deepEqual([...preloaded].sort(), [...modules].sort());
});
