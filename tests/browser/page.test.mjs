// The dictionary page in headless Chromium (software WebGL 2 through
// SwiftShader) against a real zhestd: the avatar is drawn, a sign plays and
// the picture moves, the controls work from the keyboard, and the page logs
// no error. Screenshots go to tests/artifacts/ for a human to look at.
// ZHEST_URL=http://127.0.0.1:PORT runs it against a daemon already running.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';

import { close, open, saveArtifact } from './harness.mjs';
import { decodePng } from './png.mjs';

const VIEWS = ['front', 'side', 'threequarter'];

let srv;
let browser;
let page;
const problems = [];

before(async () => {
  ({ srv, browser, page } = await open(problems));
  await page.goto(`${srv.url}/`);
  await page.evaluate(() => window.zhest.ready);
});

after(() => close({ browser, srv }));

/** The canvas as decoded RGBA, saved as tests/artifacts/<name>.png. */
async function shoot(name) {
  const png = await page.locator('#view').screenshot();
  saveArtifact(`${name}.png`, png);
  return decodePng(png);
}

/** Per pixel: does it differ from the background (the top-left corner)? */
function mask(img) {
  const bg = img.data.subarray(0, 3);
  const out = new Uint8Array(img.width * img.height);
  for (let p = 0; p < out.length; p++) {
    const d = Math.max(...[0, 1, 2].map((k) => Math.abs(img.data[4 * p + k] - bg[k])));
    out[p] = d > 24 ? 1 : 0;
  }
  return out;
}

/** How many of the pixels in rows [0, rows) are set in mask `m`. */
function countRows(m, width, rows) {
  let n = 0;
  for (let p = 0; p < width * rows; p++) n += m[p];
  return n;
}

function changedPixels(a, b) {
  let n = 0;
  for (let p = 0; p < a.width * a.height; p++) {
    const d = Math.max(...[0, 1, 2].map((k) => Math.abs(a.data[4 * p + k] - b.data[4 * p + k])));
    if (d > 24) n++;
  }
  return n;
}

const state = () => page.evaluate(() => window.zhest.state());

/**
 * Lets the sign play to `fraction` of its frames (or its end), pauses it in
 * the same task (a click would land frames later in software GL) and shoots.
 */
async function pauseAfter(fraction, name) {
  await page.waitForFunction((x) => {
    const s = window.zhest.state();
    if (s.frame < s.frames * x && s.playing) return false;
    window.zhest.pause();
    return true;
  }, fraction);
  return { frame: (await state()).frame, img: await shoot(name) };
}
const setView = (name) => page.evaluate((v) => window.zhest.view(v), name);

test('the page is Ukrainian and its controls are labelled', async () => {
  assert.equal(await page.getAttribute('html', 'lang'), 'uk');
  assert.equal((await page.textContent('#play')).trim(), 'Відтворити');
  assert.equal((await page.textContent('#signs-title')).trim(), 'Жести');
  assert.ok(await page.getAttribute('#view', 'aria-label'));
  assert.ok((await page.locator('#sign-list button.sign').count()) > 0, 'the list of signs is empty');
});

test('the canvas uses WebGL 2 at the display resolution', async () => {
  const size = await page.evaluate(() => {
    const c = document.querySelector('#view');
    const webgl2 = c.getContext('webgl2') !== null; // null if the page had made another kind
    return { webgl2, w: c.width, h: c.height, cw: c.clientWidth, ch: c.clientHeight, dpr: devicePixelRatio };
  });
  assert.equal(size.webgl2, true);
  assert.equal(size.w, Math.round(size.cw * size.dpr));
  assert.equal(size.h, Math.round(size.ch * size.dpr));
});

test('the avatar at rest is drawn, and symmetric in the front view', async () => {
  const s = await state();
  assert.equal(s.loaded, true);
  assert.equal(s.playing, false);
  for (const v of VIEWS) {
    await setView(v);
    await shoot(`rest-${v}`);
  }
  await setView('front');
  const img = await shoot('rest-front');
  const m = mask(img);
  // The floor lies in the lower part of the front view; above it only the figure.
  const rows = Math.floor(img.height * 0.6);
  const figure = countRows(m, img.width, rows);
  assert.ok(figure > img.width * rows * 0.01, `only ${figure} figure pixels: the canvas is blank`);
  // The neutral posture is mirror-symmetric about x = 0, the centre column.
  let both = 0, either = 0;
  for (let y = 0; y < rows; y++) {
    for (let x = 0; x < img.width / 2; x++) {
      const l = m[y * img.width + x], r = m[y * img.width + img.width - 1 - x];
      both += l & r;
      either += l | r;
    }
  }
  assert.ok(both / either > 0.8, `rest pose is not mirror-symmetric (overlap ${(both / either).toFixed(2)})`);
});

test('a sign chosen from the list with the keyboard plays, and the figure moves', async () => {
  // A sign proper, not a one-frame posture.
  const button = page.locator('#sign-list button.sign[data-kind="sign"]').first();
  // At a quarter speed, so that a loaded machine's slow software GL frames
  // cannot carry the sign past both pauses.
  await page.selectOption('#speed', '0.25');
  await button.focus();
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => window.zhest.state().playing);
  // Screenshots are slow in software GL, so each is taken paused: a quarter
  // of the way in, then after playing on for another quarter.
  const first = await pauseAfter(0.25, 'playing-a');
  await page.click('#play');
  const second = await pauseAfter(0.5, 'playing-b');
  assert.ok(second.frame > first.frame, `played from frame ${first.frame} to ${second.frame}`);
  const changed = changedPixels(first.img, second.img);
  assert.ok(changed > 200, `only ${changed} pixels changed while the sign played`);
  const s = await state();
  assert.equal(String(s.sign), await button.getAttribute('data-sign'));
  assert.equal(await button.getAttribute('aria-current'), 'true');
  await page.selectOption('#speed', '1');
  const caption = await page.textContent('#caption');
  assert.ok(caption.includes((await button.locator('.gloss').textContent()).trim()), caption);
});

test('pause holds the frame, play goes on', async () => {
  // At a quarter speed, so that the sign cannot end before a click lands in software GL.
  await page.evaluate(() => { window.zhest.stage.player.rate = 0.25; window.zhest.seek(0); });
  await page.click('#play');
  await page.waitForFunction(() => window.zhest.state().frame > 2);
  await page.click('#play');
  const paused = await state();
  assert.equal(paused.playing, false);
  assert.equal((await page.textContent('#play')).trim(), 'Відтворити');
  await page.waitForTimeout(300);
  assert.equal((await state()).frame, paused.frame);
  await page.click('#play');
  assert.equal((await state()).playing, true);
  assert.equal((await page.textContent('#play')).trim(), 'Пауза');
  await page.evaluate(() => { window.zhest.stage.player.rate = 1; });
});

test('mid-sign screenshots from three sides', async () => {
  const { frames } = await state();
  await page.evaluate((f) => window.zhest.seek(f), Math.floor(frames / 2));
  for (const v of VIEWS) {
    await setView(v);
    const img = await shoot(`mid-${v}`);
    assert.ok(countRows(mask(img), img.width, img.height) > 0);
  }
  await setView('front');
  saveArtifact('page.png', await page.screenshot({ fullPage: true }));
});

test('no console errors, warnings or page errors', () => {
  assert.deepEqual(problems, []);
});
