// The layout of server/ shows its architecture: folders in layers, each
// including only the folders below it, and no two modules including each
// other. Read from the sources' own #include lines.
import assert from 'node:assert/strict';
import { readdirSync, readFileSync, statSync } from 'node:fs';
import path from 'node:path';
import test from 'node:test';

import { repoRoot } from './lib.mjs';

// Top to bottom; "." is server/ itself (main.c, api.c). net/ is beside the
// rest: only the top level uses it.
const LAYERS = ['.', 'store', 'engine', 'formats', 'notation', 'model', 'net'];
const BELOW = {
  '.': ['store', 'engine', 'formats', 'notation', 'model', 'net'],
  store: ['engine', 'formats', 'notation', 'model'],
  engine: ['notation', 'model'],
  formats: ['notation', 'model'],
  notation: [],
  model: [],
  net: [],
};

const server = path.join(repoRoot, 'server');

function sources() {
  const out = [];
  for (const dir of LAYERS) {
    for (const name of readdirSync(path.join(server, dir))) {
      const rel = path.join(dir, name);
      if (statSync(path.join(server, rel)).isFile() && /\.[ch]$/.test(name)) out.push(path.normalize(rel));
    }
  }
  return out;
}

function includes(rel) {
  return [...readFileSync(path.join(server, rel), 'utf8').matchAll(/^#include "([^"]+)"/gm)].map((m) => m[1]);
}

test('every folder of server/ is a known layer', () => {
  for (const name of readdirSync(server)) {
    if (statSync(path.join(server, name)).isDirectory()) assert.ok(LAYERS.includes(name), `server/${name}/ is not in LAYERS`);
  }
});

test('each folder includes only itself and the folders below it', () => {
  const bad = [];
  for (const rel of sources()) {
    const from = path.dirname(rel);
    for (const inc of includes(rel)) {
      const to = path.dirname(inc);
      if (to !== from && !BELOW[from].includes(to)) bad.push(`${rel} includes ${inc}`);
    }
  }
  assert.deepEqual(bad, []);
});

test('no two modules include each other, directly or in a circle', () => {
  const mod = (rel) => rel.replace(/\.[ch]$/, '');
  const graph = new Map();
  for (const rel of sources()) {
    const m = mod(rel);
    if (!graph.has(m)) graph.set(m, new Set());
    for (const inc of includes(rel)) if (mod(inc) !== m) graph.get(m).add(mod(inc));
  }
  const state = new Map();
  const cycles = [];
  const visit = (m, trail) => {
    if (state.get(m) === 'done') return;
    if (state.get(m) === 'open') { cycles.push([...trail.slice(trail.indexOf(m)), m].join(' -> ')); return; }
    state.set(m, 'open');
    for (const n of graph.get(m) ?? []) visit(n, [...trail, m]);
    state.set(m, 'done');
  };
  for (const m of graph.keys()) visit(m, []);
  assert.deepEqual(cycles, []);
});
