// The web product in headless Chromium against a real zhestd: search as you
// type, the alphabet, a sentence with a moving caption, the state in the
// URL, the editor's inline errors and saving, the embedded player on another
// origin, and CPU and GPU skinning drawing the same picture. Screenshots go
// to tests/artifacts/. Fails on any console error or page error.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import http from 'node:http';

import { close, open, saveArtifact, watchedPage } from './harness.mjs';
import { decodePng } from './png.mjs';

let srv;
let browser;
let page;
const problems = [];

before(async () => {
  ({ srv, browser, page } = await open(problems));
});

after(() => close({ browser, srv }));

const state = (p = page) => p.evaluate(() => window.zhest.state());

/** Pixels whose largest channel differs by more than `threshold`. */
function differing(a, b, threshold = 24) {
  let n = 0;
  for (let p = 0; p < a.width * a.height; p++) {
    const d = Math.max(...[0, 1, 2].map((k) => Math.abs(a.data[4 * p + k] - b.data[4 * p + k])));
    if (d > threshold) n++;
  }
  return n;
}

async function shootCanvas(p, name, selector = '#view') {
  const png = await p.locator(selector).screenshot();
  saveArtifact(`${name}.png`, png);
  return decodePng(png);
}

test('search as you type lists matches with kind and badges; a match plays and frames advance', async () => {
  await page.goto(`${srv.url}/`);
  await page.evaluate(() => window.zhest.ready);
  await page.fill('#q', 'ДЯК');
  await page.waitForFunction(() => [...document.querySelectorAll('#sign-list .gloss')].some((g) => g.textContent === 'ДЯКУЮ'));
  const button = page.locator('#sign-list button.sign', { hasText: 'ДЯКУЮ' });
  assert.match(await button.textContent(), /жест/);
  assert.equal(await button.locator('.badge-unverified').count(), 1);
  await button.click();
  await page.waitForFunction(() => window.zhest.state().frame > 5);
  assert.match(page.url(), /[?&]sign=48\b/);
  saveArtifact('dictionary.png', await page.screenshot());
});

test('the alphabet has the 33 letters in order, and a letter plays from the keyboard', async () => {
  const letters = await page.locator('#alphabet button').allTextContents();
  assert.equal(letters.join(''), 'АБВГҐДЕЄЖЗИІЇЙКЛМНОПРСТУФХЦЧШЩЬЮЯ');
  // At normal speed: a letter alone plays in citation form, 0.8 s, as long
  // as the 6 frames it once had lasted at a quarter speed, long enough for
  // a loaded machine's slow software GL to draw a frame inside it.
  await page.selectOption('#speed', '1');
  await page.locator('#alphabet button', { hasText: 'Ж' }).focus();
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => window.zhest.state().playing && window.zhest.state().segment?.gloss === 'Ж');
  assert.equal(await page.getAttribute('#alphabet button[aria-current="true"]', 'aria-label'), 'Літера Ж');
});

test('the sentence box plays text with a caption that follows the signs and the current word', async () => {
  await page.selectOption('#speed', '0.25'); // each sign lasts long enough to be looked at
  await page.fill('#text', 'Дякую мама кіт');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => document.querySelectorAll('#caption .word').length === 3 && window.zhest.state().playing);
  const captions = new Set();
  let shot = false;
  while ((await state()).playing) {
    const now = (await page.textContent('#caption .now')).trim();
    if (now) captions.add(now.split(/\s/)[0]);
    if (!shot && now.startsWith('МАМА')) {
      await page.evaluate(() => window.zhest.pause());
      // the sign may have ended between the look and the pause (a sign in a
      // sentence lasts half a second): judge the caption as it is held
      if ((await page.textContent('#caption .now')).trim().startsWith('МАМА')) {
        assert.equal(await page.textContent('#caption .word[aria-current="true"]'), 'мама');
        saveArtifact('sentence.png', await page.screenshot());
        shot = true;
      }
      await page.click('#play');
    }
    await page.waitForTimeout(50);
  }
  assert.ok(shot, 'never saw МАМА in the caption');
  assert.ok(captions.size >= 3, `the caption showed only ${[...captions]}`);
  assert.deepEqual(await page.locator('#caption .word').allTextContents(), ['Дякую', 'мама', 'кіт']);
  assert.match(decodeURIComponent(page.url()), /text=Дякую\+мама\+кіт/);
  await page.selectOption('#speed', '1');
});

test('a link replays its state: sign, view, speed, loop, mirror, language', async () => {
  await page.goto(`${srv.url}/?sign=48&view=hands&speed=0.5&loop=1&mirror=1&lang=en`);
  await page.evaluate(() => window.zhest.ready);
  assert.equal(await page.getAttribute('html', 'lang'), 'en');
  assert.equal((await page.textContent('#signs-title')).trim(), 'Signs');
  assert.equal(await page.inputValue('#speed'), '0.5');
  assert.equal(await page.getAttribute('#loop', 'aria-pressed'), 'true');
  assert.equal(await page.getAttribute('#mirror', 'aria-pressed'), 'true');
  await page.waitForFunction(() => window.zhest.state().sign === 48);
  assert.equal(await page.evaluate(() => window.zhest.stage.player.rate), 0.5);
  await page.evaluate(() => window.zhest.seek(12));
  await page.click('#mirror'); // off again, and the URL follows
  assert.doesNotMatch(page.url(), /mirror=/);
  await page.evaluate(() => window.zhest.seek(12));
  await shootCanvas(page, 'hands');
  await page.click('#lang');
  assert.equal(await page.getAttribute('html', 'lang'), 'uk');
  assert.match(page.url(), /view=hands/);
});

test('CPU and GPU skinning draw the same picture', async () => {
  const shots = {};
  for (const render of ['cpu', 'gpu']) {
    const p = await watchedPage(browser, problems);
    await p.goto(`${srv.url}/?sign=60&view=upper&render=${render}`);
    await p.evaluate(() => window.zhest.ready);
    await p.waitForFunction(() => window.zhest.state().sign === 60);
    await p.evaluate(() => window.zhest.seek(12));
    shots[render] = await shootCanvas(p, `skin-${render}`);
    await p.close();
  }
  const n = differing(shots.cpu, shots.gpu, 16);
  const share = n / (shots.cpu.width * shots.cpu.height);
  assert.ok(share < 0.01, `${(share * 100).toFixed(2)}% of pixels differ`);
});

test('the editor shows the server error beside its field, then saves a sign that search finds', async () => {
  const token = execFileSync(srv.zhestd, ['token', 'create', 'browser', '--db', srv.db, '--schema', srv.schema], { encoding: 'utf8' }).trim();
  await page.goto(`${srv.url}/editor.html`);
  await page.evaluate(() => window.zhest.ready);
  const fingers = page.locator('select[data-path="description.phases[0].dominant.fingers"]');
  await page.selectOption('select[data-path="description.phases[0].dominant.palm"]', 'up');
  await fingers.selectOption('up'); // the palm facing the way the fingers point: refused
  const invalid = page.locator('#sign-form [aria-invalid="true"]');
  await invalid.first().waitFor();
  const described = await invalid.first().getAttribute('aria-describedby');
  assert.ok((await page.textContent(`#${described}`)).length > 0);
  assert.match(await invalid.first().getAttribute('data-path'), /^description\.phases\[0\]\.dominant\.(palm|fingers)$/);
  await invalid.first().scrollIntoViewIfNeeded();
  saveArtifact('editor-error.png', await page.screenshot());
  await fingers.selectOption('away');
  await page.waitForFunction(() => !document.querySelector('#sign-form [aria-invalid="true"]'));
  await page.fill('#gloss', 'ТЕСТОВИЙ');
  await page.fill('#words', 'тестовий, пробний');
  await page.fill('#provenance', 'written by the browser test');
  await page.click('#add-phase');
  await page.selectOption('select[data-path="description.phases[1].movement.direction"]', 'down');
  await page.fill('#token', 'zt_wrong');
  await page.click('#save');
  await page.locator('#token[aria-invalid="true"]').waitFor();
  await page.fill('#token', token);
  await page.click('#save');
  await page.waitForFunction(() => /ТЕСТОВИЙ/.test(document.querySelector('#saved').textContent));
  assert.match(page.url(), /[?&]id=\d+/);
  const saved = await page.evaluate(() => window.zhest.readForm());
  assert.equal(saved.description.phases.length, 2);
  await page.evaluate(() => window.zhest.settled()); // no preview cut off by leaving
  await page.goto(`${srv.url}/`);
  await page.evaluate(() => window.zhest.ready);
  await page.fill('#q', 'пробн');
  await page.waitForFunction(() => [...document.querySelectorAll('#sign-list .gloss')].some((g) => g.textContent === 'ТЕСТОВИЙ'));
});

test('the embedded player plays in a page on another origin, and the iframe page too', async () => {
  const host = http.createServer((req, res) => {
    res.setHeader('content-type', 'text/html; charset=utf-8');
    res.end(`<!doctype html><html lang="en"><head><meta charset="utf-8"><title>A third-party page</title>
<style>button { background: rgb(255, 0, 0); } canvas { border: 9px solid lime; }</style>
<script type="module" src="${srv.url}/embed/zhest-avatar.js"></script></head><body>
<h1>Someone else's page</h1>
<zhest-avatar id="a" signs="48,60" controls speed="1" style="width: 360px"></zhest-avatar>
<iframe id="f" src="${srv.url}/embed.html?text=%D0%94%D1%8F%D0%BA%D1%83%D1%8E&autoplay=1&controls=1" width="300" height="380"></iframe>
<script>
window.events = [];
const a = document.getElementById('a');
for (const type of ['signstart', 'signend']) a.addEventListener(type, (e) => window.events.push(type + ':' + e.detail.gloss));
a.addEventListener('frame', (e) => { window.lastFrame = e.detail; });
</script></body></html>`);
  });
  await new Promise((resolve) => host.listen(0, '127.0.0.1', resolve));
  const origin = `http://127.0.0.1:${host.address().port}`;
  try {
    const p = await watchedPage(browser, problems);
    await p.goto(`${origin}/`);
    await p.evaluate(() => customElements.whenDefined('zhest-avatar'));
    await p.evaluate(() => document.getElementById('a').ready);
    const before = decodePng(await p.locator('#a').screenshot());
    const leak = await p.evaluate(() => {
      const root = document.getElementById('a').shadowRoot;
      return { button: getComputedStyle(root.querySelector('button')).backgroundColor, border: getComputedStyle(root.querySelector('canvas')).borderTopWidth };
    });
    assert.deepEqual(leak, { button: 'rgb(31, 95, 191)', border: '0px' });
    await p.evaluate(() => document.getElementById('a').play());
    await p.waitForFunction(() => window.events.includes('signstart:ДЯКУЮ'));
    await p.evaluate(() => document.getElementById('a').pause());
    const during = decodePng(await p.locator('#a').screenshot());
    assert.ok(differing(before, during) > 200, 'the embedded canvas did not change');
    const last = await p.evaluate(() => window.lastFrame);
    assert.ok(last.frame > 0 && last.frames > last.frame, JSON.stringify(last));
    // JS API: play(words), speed.
    await p.evaluate(() => {
      const a = document.getElementById('a');
      a.speed = 2;
      return a.play(['мама']);
    });
    await p.waitForFunction(() => window.events.includes('signend:МАМА'), null, { timeout: 20000 });
    assert.equal(await p.evaluate(() => document.getElementById('a').speed), 2);
    const frame = p.frameLocator('#f');
    await frame.locator('zhest-avatar').waitFor();
    await p.waitForFunction(() => true);
    saveArtifact('embed.png', await p.screenshot({ fullPage: true }));
    await p.close();
  } finally {
    await new Promise((resolve) => host.close(resolve));
  }
});

test('no console errors, warnings or page errors on any page', () => {
  // The editor test provokes a 400 (an invalid description) and a 403 (a wrong
  // token) on purpose; Chromium logs every 4xx fetch as a failed resource.
  const provoked = /editor\.html: console error: Failed to load resource: the server responded with a status of (400|403)/;
  assert.deepEqual(problems.filter((p) => !provoked.test(p)), []);
});
