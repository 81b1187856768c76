// Writes the seed corpora of the fuzz harnesses into the folder given:
// <dir>/desc (every description of schema/seed), <dir>/text (the words and
// glosses of the seed lexicon, the texts of README.md's examples, a text of
// exactly 100 words), <dir>/query (speeds and sign lists, good and bad),
// <dir>/clip (a clip that imports and the shapes clip import refuses),
// <dir>/hamnosys (every string of tests/hamnosys/corpus.tsv, read and
// refused ones), <dir>/sigml (the same signs as SiGML, with a face, and a
// document of several), <dir>/bvh (the BVH files of the tests: the unit
// tests' C strings and the API tests' template strings) and <dir>/sequence
// (fuzz_sequence's requests: a first byte for GET or POST and the route,
// then a query string or a body, made of the seed signs and texts) and
// <dir>/gltfin (VRM 0.x figures made from the format's layout, as the API
// tests make them: with the VRM extension, named as Mixamo's, with textures,
// and with textures compressed by EXT_meshopt_compression).
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import { compressGlb, makeVrm0 } from '../api/vrm0.mjs';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const out = process.argv[2];
if (!out) throw new Error('usage: node tests/fuzz/seeds.mjs DIR');

const corpora = { desc: [], text: [], query: [], clip: [], hamnosys: [], sigml: [], bvh: [], sequence: [], gltfin: [makeVrm0(), makeVrm0({ mixamo: true }), makeVrm0({ texture: true }), await compressGlb(makeVrm0({ texture: true }))] };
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

// HamNoSys: the corpus rows are symbol names; the strings are their code points.
const read = (rel) => readFileSync(path.join(root, rel), 'utf8');
const rows = (rel) => read(rel).split('\n').filter((l) => l && !l.startsWith('#')).map((l) => l.split('\t'));
const code = new Map(rows('tests/hamnosys/symbols.tsv').slice(1)
  .map(([name, cp]) => [name, String.fromCodePoint(parseInt(cp.slice(2), 16))]));
const signs = rows('tests/hamnosys/corpus.tsv').map(([names]) => names.split(' ').filter(Boolean));
for (const names of signs) {
  if (names.every((n) => code.has(n))) corpora.hamnosys.push(names.map((n) => code.get(n)).join(''));
}
const hnsSign = (gloss, names, face = '') =>
  `  <hns_sign gloss="${gloss}">\n${face}    <hamnosys_manual>\n${names.map((n) => `      <${n}/>\n`).join('')}` +
  '    </hamnosys_manual>\n  </hns_sign>\n';
const face = '    <hamnosys_nonmanual>\n      <hnm_eyebrows tag="RB"/>\n      <hnm_head tag="NO"/>\n' +
  '      <hnm_extra tag="zhest_mouth_o"/>\n    </hamnosys_nonmanual>\n';
signs.forEach((names, i) => {
  corpora.sigml.push(`<?xml version="1.0" encoding="UTF-8"?>\n<sigml>\n${hnsSign(`S${i}`, names, i % 3 ? '' : face)}</sigml>\n`);
});
corpora.sigml.push(`<sigml>\n${signs.slice(0, 5).map((n, i) => hnsSign(`ДЯКУЮ${i}`, n)).join('')}</sigml>`);

// BVH: the files the tests write out, as C string literals or JS template strings.
const unC = (lit) => lit.match(/"((?:[^"\\]|\\.)*)"/g).map((q) => JSON.parse(q)).join('');
for (const m of read('tests/unit/test_bvh.c').matchAll(/(?:"(?:[^"\\\n]|\\.)*"\s*)+/g)) {
  const text = unC(m[0]);
  if (text.includes('HIERARCHY')) corpora.bvh.push(text);
}
for (const file of ['tests/api/recorded.test.mjs', 'tests/api/export.test.mjs']) {
  for (const m of read(file).matchAll(/`(HIERARCHY[^`]*)`/g)) {
    if (!m[1].includes('${')) corpora.bvh.push(m[1]);
  }
}

// Sequences: byte 0 bit 0 POST, bits 1-2 the route (0 JSON, 1 BVH, 2 GLB,
// 3 VRMA), bit 3 Accept motionbin; then the query string or the body.
const glosses = JSON.parse(read('schema/seed/signs.json')).signs.map((s) => s.gloss);
const texts = corpora.text.slice(-20);
corpora.sequence.push(
  '\x00signs=1,2', `\x00signs=${glosses.slice(0, 5).join(',')}&fps=60&speed=0.25&transition=smooth`,
  '\x02signs=1,2,3&hand=left', '\x04signs=2&avatar=default', '\x06signs=2', '\x08signs=1,2',
  `\x00text=${texts[0]}`, '\x00text=Дякую, мамо&speed=2', '\x00signs=,,,,', '\x00signs=1&speed=0x1p-2',
  `\x00signs=${Array(101).fill('1').join(',')}`,
  `\x01${JSON.stringify({ signs: [1, glosses[0], 'мама'], fps: 30, speed: 0.5, transition: 'linear' })}`,
  `\x01${JSON.stringify({ text: Array(100).fill('мама').join(' ') })}`,
  `\x03${JSON.stringify({ signs: [2, 3], hand: 'left' })}`, `\x09${JSON.stringify({ text: 'Привіт' })}`,
  `\x01${JSON.stringify({ signs: [], extra: 1 })}`,
  ...texts.map((t) => `\x01${JSON.stringify({ text: t })}`),
);

for (const [name, seeds] of Object.entries(corpora)) {
  const dir = path.join(out, name);
  mkdirSync(dir, { recursive: true });
  seeds.forEach((s, i) => writeFileSync(path.join(dir, `seed-${String(i).padStart(4, '0')}`), s));
}
console.log(Object.entries(corpora).map(([k, v]) => `${k}: ${v.length} seeds`).join(', '));
