// Contact sheets for a human to check the signs against their descriptions
// and /work/shared/reference/dactyl.md: each of the 33 letters held, in a
// hands close-up (letters.png), from the front with the face (letters-front.png)
// and from the side (letters-side.png); every seed sign at each of its
// phases' key frames (sign-keys.png); the pointing signs from the front and
// the side (pointing.png); ~12 signs caught mid-sign (signs.png). Asserts
// only that every tile was drawn.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';

import { close, open, saveArtifact } from './harness.mjs';

const POINTING = ['Я (ЗАЙМЕННИК)', 'ТИ', 'ВІН', 'ВОНА', 'МИ', 'ВИ', 'ВОНИ', 'ДЕ'];
const SAMPLE_SIGNS = ['ВІТАННЯ', 'ДЯКУЮ', 'МАМА', 'ТАТО', 'БУДЬ ЛАСКА', 'ДОБРЕ', 'ДРУГ', 'ЇСТИ', 'ПИТИ', 'КНИГА', 'ДІМ', 'ЛЮБИТИ'];

let srv;
let browser;
let page;
const problems = [];

before(async () => {
  ({ srv, browser, page } = await open(problems, { width: 900, height: 900 }));
  await page.goto(`${srv.url}/?view=hands`);
  await page.evaluate(() => window.zhest.ready);
  await page.addStyleTag({ content: '#view { height: 420px !important; width: 420px !important; min-height: 0 !important; }' });
});

after(() => close({ browser, srv }));

/** The canvas as it stands, as a PNG data URL. */
const shot = async () => `data:image/png;base64,${(await page.locator('#view').screenshot()).toString('base64')}`;

/**
 * Plays sign `id` (from the neutral posture and back), stops at `fraction`
 * of the sign itself and returns a PNG data URL of the canvas in each of
 * `views` (the one the page shows when none is named).
 */
async function stills(id, fraction, views = [null]) {
  await page.evaluate((i) => window.zhest.play(i), id);
  await page.evaluate((x) => {
    const sign = window.zhest.stage.clip.segments.find((s) => s.kind === 'sign' || s.kind === 'letter');
    window.zhest.seek(Math.floor(sign.start + (sign.end - sign.start + 1) * x));
  }, fraction);
  const out = [];
  for (const v of views) {
    if (v) await page.evaluate((name) => window.zhest.view(name), v);
    out.push(await shot());
  }
  return out;
}

/**
 * Plays sign `id` and returns one PNG data URL per key frame of the sign's
 * segment (its `keys`: where each phase's key state is reached), each a few
 * frames in, where the key state is held.
 */
async function keyStills(id) {
  await page.evaluate((i) => window.zhest.play(i), id);
  const keys = await page.evaluate(() => {
    const sign = window.zhest.stage.clip.segments.find((s) => s.kind === 'sign' || s.kind === 'letter');
    return sign.keys.map((k) => Math.min(k + 2, sign.end));
  });
  const out = [];
  for (const k of keys) {
    await page.evaluate((f) => window.zhest.seek(f), k);
    out.push(await shot());
  }
  return out;
}

/** Lays the tiles out as a captioned grid on a blank page and screenshots it. */
async function sheet(name, tiles, columns) {
  const grid = await browser.newPage({ viewport: { width: columns * 214, height: 200 } });
  await grid.setContent(`<!doctype html><meta charset="utf-8"><style>
    body { margin: 0; font: 600 16px system-ui, sans-serif; background: #fff; }
    main { display: grid; grid-template-columns: repeat(${columns}, 210px); gap: 4px; padding: 2px; }
    figure { margin: 0; } img { width: 210px; height: 210px; display: block; }
    figcaption { text-align: center; padding: 2px 0 6px; }</style><main>${tiles
      .map((t) => `<figure><img src="${t.src}"><figcaption>${t.gloss}</figcaption></figure>`)
      .join('')}</main>`);
  saveArtifact(name, await grid.screenshot({ fullPage: true }));
  await grid.close();
}

test('a held frame of each of the 33 letters, and 12 signs mid-sign', { timeout: 240000 }, async () => {
  const { signs } = await page.evaluate(async () => (await fetch('/api/v1/signs?limit=200')).json());
  const letters = signs.filter((s) => s.kind === 'letter');
  assert.equal(letters.length, 33);
  // Each letter played once and drawn in the three views of its sheets.
  const views = ['hands', 'upper', 'side'];
  const sheets = { hands: [], upper: [], side: [] };
  for (const l of letters) {
    // The letter's key state is held from about a third of the clip on.
    const srcs = await stills(l.id, 0.45, views);
    views.forEach((v, k) => sheets[v].push({ gloss: l.gloss, src: srcs[k] }));
  }
  await sheet('letters.png', sheets.hands, 7);
  const sample = SAMPLE_SIGNS.map((g) => signs.find((s) => s.gloss === g)).filter(Boolean);
  await page.evaluate(() => window.zhest.view('upper'));
  const signTiles = [];
  for (const s of sample) signTiles.push({ gloss: s.gloss, src: (await stills(s.id, 0.5))[0] });
  await sheet('signs.png', signTiles, 4);
  assert.ok(signTiles.length >= 10);
  for (const [view, name] of [['upper', 'letters-front.png'], ['side', 'letters-side.png']]) {
    const t = sheets[view];
    await sheet(name, t, 7);
    assert.equal(t.length, 33);
  }
  assert.deepEqual(problems, []);
});

test('every seed sign at its phases\' key frames, and the pointing signs front and side', { timeout: 480000 }, async () => {
  const { signs } = await page.evaluate(async () => (await fetch('/api/v1/signs?limit=200')).json());
  const lexical = signs.filter((s) => s.kind === 'sign');
  await page.evaluate(() => window.zhest.view('upper'));
  const tiles = [];
  for (const s of lexical) {
    const stills = await keyStills(s.id);
    stills.forEach((src, k) => tiles.push({ gloss: stills.length > 1 ? `${s.gloss} ${k + 1}` : s.gloss, src }));
  }
  await sheet('sign-keys.png', tiles, 10);
  assert.ok(tiles.length >= lexical.length);
  const front = [];
  const side = [];
  for (const g of POINTING) {
    const s = signs.find((x) => x.gloss === g);
    if (!s) continue;
    const [a, b] = await stills(s.id, 0.3, ['upper', 'side']);
    front.push({ gloss: `${g} (front)`, src: a });
    side.push({ gloss: `${g} (side)`, src: b });
  }
  const pointing = [...front, ...side];
  await sheet('pointing.png', pointing, POINTING.length);
  assert.ok(pointing.length >= 14);
  assert.deepEqual(problems, []);
});
