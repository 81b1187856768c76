// Writes the seed corpora of the fuzz harnesses into the folder given:
// <dir>/desc (every description of schema/seed), <dir>/text (the words and
// glosses of the seed lexicon, the texts of README.md's examples, a text of
// exactly 100 words), <dir>/query (speeds and sign lists, good and bad) and
// <dir>/clip (a clip that imports and the shapes clip import refuses).
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const out = process.argv[2];
if (!out) throw new Error('usage: node tests/fuzz/seeds.mjs DIR');

const corpora = { desc: [], text: [], query: [], clip: [] };
for (const file of ['lexicon.json', 'signs.json']) {
  const { signs } = JSON.parse(readFileSync(path.join(root, 'schema', 'seed', file), 'utf8'));
  for (const s of signs) {
    if (s.description) corpora.desc.push(JSON.stringify(s.description));
    corpora.text.push([s.gloss, ...(s.words ?? [])].join(' '));
    corpora.query.push([s.gloss, ...(s.words ?? [])].join(','));
  }
}
const readme = readFileSync(path.join(root, 'README.md'), 'utf8');
for (const m of readme.matchAll(/"text":\s*"([^"]+)"|text=([^'&]+)/g)) corpora.text.push(m[1] ?? m[2]);
corpora.text.push(Array(100).fill('мама').join(' '), Array(101).fill('мама').join(' '), "сім'я сімʼя сім’я");
corpora.query.push('0.25', '1', '4', '2.5', '0x1p-2', ' 1', '1e0', ',,,,', '12,ДЯКУЮ,34', '48,60');
corpora.clip.push(
  JSON.stringify({ fps: 30, bones: ['rightUpperArm', 'rightLowerArm'], frames: [[0, 0, 0, 0, 0, 0], [0, 0, 20, 10, 0, 0], [0, 0, 45, 20, 0, 0]] }),
  JSON.stringify({ fps: 0, bones: ['hips'], frames: [[0, 0, 0], [0, 0, 1]] }),
  JSON.stringify({ fps: 30, bones: ['hips'], frames: [[0, 0, 0], [0, 'x', 0]] }),
);

for (const [name, seeds] of Object.entries(corpora)) {
  const dir = path.join(out, name);
  mkdirSync(dir, { recursive: true });
  seeds.forEach((s, i) => writeFileSync(path.join(dir, `seed-${String(i).padStart(4, '0')}`), s));
}
console.log(Object.entries(corpora).map(([k, v]) => `${k}: ${v.length} seeds`).join(', '));
