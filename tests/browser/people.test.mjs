// The page for real people (issue 10), at a desktop size (1280x800) and a
// phone size (390x844) in headless Chromium against a real zhestd: a layout
// with nothing overlapping and the stage in view when something plays,
// errors on the stage in the page's language with the avatar in the neutral
// posture, a server that goes away and comes back, the keyboard (skip link,
// search first, Space and Enter on the stage, focus rings), axe-core on every
// page, the wording, captions through transitions, the hands view following
// the hands, the editor's errors, and the README's embedding snippet as
// written. Screenshots go to tests/artifacts/people-*.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import http from 'node:http';

import { axeViolations, launch, saveArtifact, server, watchedPage } from './harness.mjs';

const VIEWPORTS = { desktop: { width: 1280, height: 800 }, phone: { width: 390, height: 844 } };

let srv;
let browser;
const problems = [];
// Chromium logs every 4xx fetch; these tests provoke them (an unknown sign, a wrong token...).
const provoked = /console error: Failed to load resource: the server responded with a status of 4\d\d/;

before(async () => {
  srv = await server();
  browser = await launch();
});

after(async () => {
  await browser?.close();
  await srv?.stop();
});

async function open(viewport, path = '/') {
  const page = await watchedPage(browser, problems, viewport);
  await page.goto(`${srv.url}${path}`);
  await page.evaluate(async () => {
    if (window.zhest) return window.zhest.ready;
    await customElements.whenDefined('zhest-avatar'); // /embed.html
    return document.querySelector('zhest-avatar').ready;
  });
  return page;
}

const shot = async (page, name) => saveArtifact(`people-${name}.png`, await page.screenshot());
const state = (page) => page.evaluate(() => window.zhest.state());
const box = (page, selector) => page.locator(selector).first().evaluate((el) => el.getBoundingClientRect().toJSON());
const overlap = (a, b) => a.left < b.right - 0.5 && b.left < a.right - 0.5 && a.top < b.bottom - 0.5 && b.top < a.bottom - 0.5;

/** The avatar's width as skinned now, in metres: about 1.6 in the T-pose, under 0.8 in the neutral posture. */
const avatarWidth = (page) =>
  page.evaluate(() => {
    const { stage } = window.zhest;
    stage.draw();
    const p = stage.avatar.skin.positions;
    let lo = Infinity, hi = -Infinity;
    for (let i = 0; i < p.length; i += 3) {
      lo = Math.min(lo, p[i]);
      hi = Math.max(hi, p[i]);
    }
    return hi - lo;
  });

const signId = (page, gloss) =>
  page.evaluate(async (g) => (await (await fetch(`/api/v1/signs?q=${encodeURIComponent(g)}`)).json()).signs.find((s) => s.gloss === g).id, gloss);

for (const [name, viewport] of Object.entries(VIEWPORTS)) {
  test(`${name}: nothing overlaps, nothing scrolls sideways, and a sign from the list plays in view`, async () => {
    const page = await open(viewport);
    const sizes = [viewport, ...(name === 'phone' ? [{ width: 360, height: 740 }] : [])];
    for (const size of sizes) {
      await page.setViewportSize(size);
      assert.ok(await page.evaluate(() => document.documentElement.scrollWidth <= innerWidth), `sideways scroll at ${size.width} px`);
      const parts = ['#q', '#editor-link', '#lang', '.signs', '#stage', '.alphabet-box'];
      const boxes = await Promise.all(parts.map((s) => box(page, s)));
      for (let i = 0; i < parts.length; i++) {
        for (let j = i + 1; j < parts.length; j++) {
          assert.ok(!overlap(boxes[i], boxes[j]), `${parts[i]} overlaps ${parts[j]} at ${size.width} px`);
        }
      }
      const controls = await page.locator('#stage button:visible, #stage input:visible, #stage select:visible').evaluateAll((els) =>
        els.map((el) => ({ id: el.id || el.textContent, ...el.getBoundingClientRect().toJSON() })),
      );
      for (let i = 0; i < controls.length; i++) {
        for (let j = i + 1; j < controls.length; j++) {
          assert.ok(!overlap(controls[i], controls[j]), `${controls[i].id} overlaps ${controls[j].id} at ${size.width} px`);
        }
      }
      saveArtifact(`people-layout-${size.width}.png`, await page.screenshot({ fullPage: true }));
    }
    await page.setViewportSize(viewport);
    await page.evaluate(() => window.scrollTo(0, 0));
    const button = page.locator('#sign-list button.sign[data-kind="sign"]').first();
    await button.click();
    await page.waitForFunction(() => window.zhest.state().playing);
    const canvas = await box(page, '#view');
    assert.ok(canvas.top >= -1 && canvas.bottom <= viewport.height + 1, `the stage is out of view: ${JSON.stringify(canvas)}`);
    const play = await box(page, '#play');
    assert.ok(play.bottom <= viewport.height, 'the play button is below the screen');
    await page.evaluate(() => window.zhest.pause());
    await shot(page, `playing-${name}`);
    await page.close();
  });

  test(`${name}: an unknown sign is said on the stage in the page's language; the avatar stands in the neutral posture`, async () => {
    const page = await open(viewport, '/?sign=99999');
    assert.equal((await state(page)).message, 'Такого жесту в словнику немає.');
    const msg = await box(page, '#status');
    const canvas = await box(page, '#view');
    assert.ok(msg.top >= canvas.top && msg.bottom <= canvas.bottom && msg.left >= canvas.left && msg.right <= canvas.right, 'the message is not on the stage');
    assert.ok(msg.top >= 0 && msg.bottom <= viewport.height, 'the message is out of view');
    assert.ok((await avatarWidth(page)) < 0.9, 'the avatar is not in the neutral posture');
    await shot(page, `unknown-sign-${name}`);
    assert.deepEqual(await axeViolations(page), [], 'with the message shown');
    await page.goto(`${srv.url}/?sign=99999&lang=en`);
    await page.evaluate(() => window.zhest.ready);
    assert.equal((await state(page)).message, 'The dictionary has no such sign.');
    await page.close();
  });
}

test('the avatar rests in the neutral posture on load, not in a T-pose', async () => {
  const page = await open(VIEWPORTS.desktop);
  const s = await state(page);
  assert.equal(s.frames, 0, 'something is loaded');
  const width = await avatarWidth(page);
  assert.ok(width < 0.9, `the avatar is ${width.toFixed(2)} m wide`);
  const tpose = await page.evaluate(() => {
    const { stage } = window.zhest;
    stage.avatar.skin.update(null, null);
    const p = stage.avatar.skin.positions;
    let lo = Infinity, hi = -Infinity;
    for (let i = 0; i < p.length; i += 3) [lo, hi] = [Math.min(lo, p[i]), Math.max(hi, p[i])];
    return hi - lo;
  });
  assert.ok(tpose > 1.2, `the measure cannot tell: the T-pose is ${tpose.toFixed(2)} m wide`);
  await page.close();
});

test('a word that cannot be shown is said on the stage, and the avatar goes back to the neutral posture', async () => {
  const page = await open(VIEWPORTS.phone);
  await page.fill('#text', 'Привіт hello');
  await page.press('#text', 'Enter');
  // past the loading message ("Завантаження: Привіт hello…"), which names the word too
  await page.waitForFunction(() => window.zhest.state().message.includes('«hello»'));
  assert.equal((await state(page)).message, 'Слово «hello» не вдається показати: немає ні жесту, ні літери «h».');
  assert.ok((await avatarWidth(page)) < 0.9);
  const msg = await box(page, '#status');
  assert.ok(msg.top >= 0 && msg.bottom <= VIEWPORTS.phone.height, 'the message is out of view');
  await shot(page, 'unknown-word-phone');
  await page.close();
});

test('a server that is down is said on the stage, and the sign plays once it is back', async () => {
  const page = await open(VIEWPORTS.desktop);
  const id = await signId(page, 'ДЯКУЮ');
  await page.fill('#q', 'дякую');
  const button = page.locator(`#sign-list button[data-sign="${id}"]`);
  await button.waitFor();
  await page.route('**/api/v1/**', (route) => route.abort('connectionrefused'));
  await button.click();
  await page.waitForFunction(() => window.zhest.state().message.startsWith('Сервер не відповідає'));
  assert.ok((await avatarWidth(page)) < 0.9);
  await shot(page, 'server-down');
  await page.unroute('**/api/v1/**');
  await page.waitForFunction((i) => window.zhest.state().sign === i, id, { timeout: 20000 });
  await shot(page, 'server-back');
  await page.close();
});

test('keyboard: search is the first Tab stop, then the skip link to the stage; Space and Enter play and pause without scrolling', async () => {
  const page = await open(VIEWPORTS.phone);
  await page.keyboard.press('Tab');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'q');
  await page.keyboard.press('Tab');
  assert.equal(await page.evaluate(() => document.activeElement.getAttribute('href')), '#view');
  await shot(page, 'skip-link');
  await page.keyboard.press('Enter');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'view');
  const canvas = await box(page, '#view');
  assert.ok(canvas.top >= -1 && canvas.bottom <= VIEWPORTS.phone.height + 1, 'the skip link left the avatar out of view');
  const y = await page.evaluate(() => window.scrollY);
  await page.evaluate(() => (window.zhest.stage.player.rate = 0.25));
  await page.keyboard.press(' ');
  await page.waitForFunction(() => window.zhest.state().playing);
  assert.equal(await page.evaluate(() => window.scrollY), y, 'Space scrolled the page');
  await page.keyboard.press('Enter');
  assert.equal((await state(page)).playing, false);
  await page.keyboard.press('Enter');
  assert.equal((await state(page)).playing, true);
  await page.evaluate(() => window.zhest.pause());
  await page.close();
});

test('focus rings are not clipped by the scrolled list', async () => {
  const page = await open(VIEWPORTS.desktop);
  await page.focus('#q');
  await page.keyboard.press('Tab'); // the skip link
  await page.keyboard.press('Tab'); // the editor link
  await page.keyboard.press('Tab'); // the language
  await page.keyboard.press('Tab'); // the first sign
  const fit = await page.evaluate(() => {
    const button = document.activeElement;
    const style = getComputedStyle(button);
    const ring = parseFloat(style.outlineWidth) + parseFloat(style.outlineOffset);
    const b = button.getBoundingClientRect();
    const list = button.closest('.sign-list').getBoundingClientRect();
    return { sign: button.classList.contains('sign'), ring, inside: b.left - ring >= list.left && b.right + ring <= list.right && b.top - ring >= list.top };
  });
  assert.equal(fit.sign, true);
  assert.ok(fit.ring >= 3, 'no focus ring');
  assert.equal(fit.inside, true, 'the focus ring is cut off by the list');
  saveArtifact('people-focus.png', await page.locator('.signs').screenshot());
  await page.close();
});

for (const [name, viewport] of Object.entries(VIEWPORTS)) {
  test(`${name}: axe-core finds no violations on /, /editor.html and /embed.html`, async () => {
    for (const path of ['/', '/editor.html', '/embed.html?signs=48']) {
      const page = await open(viewport, path);
      if (path === '/') {
        await page.fill('#text', 'Дякую мамо');
        await page.press('#text', 'Enter');
        await page.waitForFunction(() => window.zhest.state().frames > 0);
        await page.evaluate(() => window.zhest.pause());
      }
      assert.deepEqual(await axeViolations(page), [], path);
      await page.close();
    }
  });
}

test('wording: «не перевірено», «Дякую, мамо», no «Погруддя», fingerspelled words, no posture in the list, provenance shown', async () => {
  const page = await open(VIEWPORTS.desktop);
  assert.equal(await page.locator('#sign-list .badge-unverified').first().textContent(), 'не перевірено');
  assert.equal(await page.getAttribute('#text', 'placeholder'), 'напр. Дякую, мамо');
  assert.equal(await page.textContent('[data-view="upper"]'), 'До стегон');
  assert.equal(await page.locator('#sign-list [data-kind="posture"]').count(), 0);
  await page.fill('#q', 'положення');
  await page.waitForFunction(() => document.querySelector('#signs-total').textContent === 'Нічого не знайдено');
  await page.fill('#q', '');
  await page.fill('#text', 'кіт');
  await page.press('#text', 'Enter');
  await page.waitForFunction(() => document.querySelector('#caption .word'));
  assert.equal(await page.getAttribute('#caption .word', 'title'), 'показано дактилюванням');
  await page.fill('#q', 'дякую');
  await page.locator('#sign-list button.sign', { hasText: 'ДЯКУЮ' }).click();
  await page.waitForFunction(() => document.querySelector('#provenance').textContent !== '');
  assert.match(await page.textContent('#provenance'), /^Джерело: \S/);
  await page.evaluate(() => window.zhest.pause());
  await shot(page, 'provenance');
  await page.close();
});

test('a sentence caption stays on the current or the next sign through transitions, with its badge', async () => {
  const page = await open(VIEWPORTS.desktop);
  await page.fill('#text', 'Дякую мама кіт');
  await page.press('#text', 'Enter');
  await page.waitForFunction(() => document.querySelectorAll('#caption .word').length === 3);
  const seen = await page.evaluate(() => {
    const { stage } = window.zhest;
    const signs = stage.clip.segments.filter((s) => s.kind === 'sign' || s.kind === 'letter');
    const out = [];
    for (let f = 0; f < stage.clip.frameCount; f += 2) {
      window.zhest.seek(f);
      const next = signs.find((s) => f <= s.end) || signs[signs.length - 1];
      const now = document.querySelector('#caption .now');
      out.push({ f, want: next.gloss, gloss: now.querySelector('.gloss')?.textContent, badge: now.querySelector('.badge')?.textContent });
    }
    return out;
  });
  for (const s of seen) {
    assert.equal(s.gloss, s.want, `frame ${s.f}`);
    assert.ok(s.badge, `no badge at frame ${s.f}`);
  }
  await shot(page, 'sentence-caption');
  await page.close();
});

test('the hands view follows the hands: a head-level sign stays in frame', async () => {
  const page = await open(VIEWPORTS.desktop, '/?view=hands');
  const id = await signId(page, 'ТЕЛЕФОН');
  await page.evaluate((i) => window.zhest.play(i), id);
  await page.waitForFunction(() => window.zhest.state().frames > 0);
  const outside = await page.evaluate(async () => {
    const { boneEnd, forwardKinematics } = await import('/js/skeleton.js');
    const { stage } = window.zhest;
    const { skeleton } = stage.avatar;
    const sign = stage.clip.segments.find((s) => s.kind === 'sign');
    const pose = new Float32Array(3 * skeleton.bones.length);
    const bad = [];
    for (let f = sign.start; f <= sign.end; f++) {
      window.zhest.seek(f);
      stage.draw();
      const g = forwardKinematics(skeleton, stage.clip.pose(f, pose));
      const m = stage.camera.viewProj;
      for (const bone of ['rightHand', 'rightMiddleDistal', 'rightIndexDistal']) {
        const [x, y, z] = boneEnd(skeleton, g, skeleton.index.get(bone));
        const w = m[3] * x + m[7] * y + m[11] * z + m[15];
        const ndc = [(m[0] * x + m[4] * y + m[8] * z + m[12]) / w, (m[1] * x + m[5] * y + m[9] * z + m[13]) / w];
        if (Math.abs(ndc[0]) > 1 || Math.abs(ndc[1]) > 1) bad.push(`${bone} at frame ${f}: ${ndc.map((v) => v.toFixed(2))}`);
      }
    }
    window.zhest.seek(Math.round((sign.start + sign.end) / 2));
    return bad;
  });
  assert.deepEqual(outside, []);
  saveArtifact('people-hands-telefon.png', await page.locator('#view').screenshot());
  await page.close();
});

test('the editor keeps each error, in Ukrainian, until its field changes; it is wholly translated; it links to the saved sign', async () => {
  const page = await open(VIEWPORTS.desktop, '/editor.html');
  const size = 'input[data-path="description.phases[0].movement.size"]';
  await page.selectOption('select[data-path="description.phases[0].movement.direction"]', 'up');
  await page.fill(size, '0.9');
  await page.fill('#gloss', 'ПРОБА');
  await page.click('#save'); // no token, and the preview of the size still on its way
  await page.waitForFunction(() => document.querySelector('#token-err').textContent !== '');
  await page.waitForTimeout(1500); // longer than the preview takes
  await page.evaluate(() => window.zhest.settled());
  const sizeId = await page.getAttribute(size, 'id');
  assert.equal(await page.textContent(`#${sizeId}-err`), 'Має бути число від 0,02 до 0,5.');
  assert.equal(await page.textContent('#token-err'), 'Потрібен токен доступу.');
  assert.equal(await page.getAttribute(size, 'aria-invalid'), 'true');
  assert.match(await page.textContent('#status'), /^Сервер не прийняв опис: Розмір, м: має бути число від 0,02 до 0,5\.$/);
  await shot(page, 'editor-errors');
  assert.deepEqual(await axeViolations(page), [], 'with the errors shown');
  await page.click('#lang');
  assert.equal(await page.textContent(`#${await page.getAttribute(size, 'id')}-err`), 'Must be a number from 0.02 to 0.5.');
  assert.equal(await page.textContent('#token-err'), 'An access token is needed.');
  const inventory = await page.evaluate(async () => (await (await fetch('/api/v1/inventory')).json()).sets.symmetries.map((m) => m.en));
  assert.deepEqual((await page.locator('#symmetry option').allTextContents()).slice(1), inventory);
  await shot(page, 'editor-english');
  await page.click('#lang');
  await page.fill(size, '0.2');
  await page.evaluate(() => window.zhest.settled());
  assert.equal(await page.textContent(`#${await page.getAttribute(size, 'id')}-err`), '');
  assert.equal(await page.textContent('#token-err'), 'Потрібен токен доступу.', 'the token error went with another field');
  const token = execFileSync(srv.zhestd, ['token', 'create', 'people', '--db', srv.db, '--schema', srv.schema], { encoding: 'utf8' }).trim();
  await page.fill('#token', token);
  assert.equal(await page.textContent('#token-err'), '');
  await page.fill('#words', 'проба');
  await page.fill('#provenance', 'written by the browser test');
  await page.fill('#provenance_uk', 'написав браузерний тест');
  await page.click('#save');
  await page.locator('#saved-link').waitFor();
  const href = await page.getAttribute('#saved-link', 'href');
  const id = Number(/sign=(\d+)/.exec(href)[1]);
  assert.equal(await page.textContent('#saved-link'), 'Відкрити «ПРОБА» у словнику');
  await shot(page, 'editor-saved');
  await Promise.all([page.waitForURL(/\/\?sign=\d+/), page.click('#saved-link')]);
  await page.waitForFunction(() => window.zhest);
  await page.evaluate(() => window.zhest.ready);
  await page.waitForFunction((i) => window.zhest.state().sign === i, id);
  // The dictionary shows the provenance in both languages, each marked with its language.
  await page.locator('#provenance [lang="en"]').waitFor();
  assert.equal(await page.textContent('#provenance [lang="uk"]'), 'написав браузерний тест');
  assert.equal(await page.textContent('#provenance [lang="en"]'), 'written by the browser test');
  await page.evaluate(() => window.zhest.pause());
  await shot(page, 'saved-sign');
  await page.close();
});

/** The README's embedding snippet, as written, for this daemon. */
function readmeSnippet() {
  const readme = readFileSync(new URL('../../README.md', import.meta.url), 'utf8');
  const section = readme.slice(readme.indexOf('## Embedding'), readme.indexOf('or an iframe'));
  const code = section.split('\n').filter((l) => l.startsWith('    ')).map((l) => l.slice(4)).join('\n');
  assert.match(code, /<zhest-avatar/);
  return code.replaceAll('http://HOST:8080', srv.url);
}

test('the README snippet works as written on another origin: calls in order, speed kept, 320x400, an error event and message, timings readable', async () => {
  const pages = {
    '/': `<!doctype html><html lang="en"><head><meta charset="utf-8"><title>A third-party page</title></head><body>
<main><h1>Someone else's page</h1>
<script>window.seen = []; window.errors = [];</script>
${readmeSnippet()}
<zhest-avatar id="b" style="width: 200px; height: 250px"></zhest-avatar>
<script>
document.querySelector('zhest-avatar').addEventListener('signstart', (e) => seen.push(e.detail.gloss));
const b = document.getElementById('b');
b.addEventListener('error', (e) => errors.push(e.detail));
b.play(['hello']).catch((e) => errors.push('rejected ' + e.code));
</script></main></body></html>`,
    // A script before the definition sets a property: kept on upgrade.
    '/late': `<!doctype html><html lang="en"><head><meta charset="utf-8"><title>Late</title></head><body>
<zhest-avatar signs="48"></zhest-avatar>
<script>document.querySelector('zhest-avatar').speed = 0.75;</script>
<script src="${srv.url}/embed/zhest-avatar.js"></script></body></html>`,
  };
  const host = http.createServer((req, res) => {
    res.setHeader('content-type', 'text/html; charset=utf-8');
    res.end(pages[req.url] || '');
  });
  await new Promise((resolve) => host.listen(0, '127.0.0.1', resolve));
  const origin = `http://127.0.0.1:${host.address().port}`;
  const mine = [];
  try {
    const p = await watchedPage(browser, mine, VIEWPORTS.desktop);
    await p.goto(`${origin}/`);
    await p.waitForFunction(() => window.errors.length === 2);
    const [a, b] = await p.locator('zhest-avatar').evaluateAll((els) => els.map((e) => [e.offsetWidth, e.offsetHeight]));
    assert.deepEqual(a, [320, 400], 'the default size');
    assert.deepEqual(b, [200, 250], 'the size the page set');
    await p.evaluate(() => document.querySelector('zhest-avatar').ready);
    await p.evaluate(() => new Promise((r) => setTimeout(r, 500)));
    const after = await p.evaluate(() => {
      const a = document.querySelector('zhest-avatar');
      return { speed: a.speed, playing: a.stage.player.playing, frames: a.stage.player.count };
    });
    // play(['мама']), then pause(), then speed = 0.5: МАМА loaded and paused at half speed.
    assert.deepEqual({ speed: after.speed, playing: after.playing }, { speed: 0.5, playing: false });
    assert.ok(after.frames > 0);
    const errors = await p.evaluate(() => window.errors);
    assert.equal(errors[0].code, 'unknown_sign');
    assert.equal(errors[0].message, 'Не вдалося показати: Такого жесту в словнику немає.');
    assert.equal(errors[1], 'rejected unknown_sign');
    assert.equal(await p.locator('#b').evaluate((el) => el.shadowRoot.querySelector('.msg').textContent), errors[0].message);
    const timings = await p.evaluate((api) =>
      performance.getEntriesByType('resource').filter((e) => e.name.startsWith(api)).map((e) => ({ name: e.name, start: e.responseStart })),
    `${srv.url}/api/v1/`);
    assert.ok(timings.length > 0);
    for (const t of timings) assert.ok(t.start > 0, `no timing for ${t.name}: Timing-Allow-Origin missing`);
    await p.evaluate(() => document.querySelector('zhest-avatar').play());
    await p.waitForFunction(() => window.seen.includes('МАМА'), null, { timeout: 30000 });
    saveArtifact('people-embed.png', await p.screenshot());
    await p.goto(`${origin}/late`);
    await p.waitForFunction(() => customElements.get('zhest-avatar'));
    assert.equal(await p.evaluate(() => document.querySelector('zhest-avatar').speed), 0.75);
    await p.evaluate(() => document.querySelector('zhest-avatar').ready);
    assert.equal(await p.evaluate(() => document.querySelector('zhest-avatar').stage.player.rate), 0.75);
    await p.close();
  } finally {
    await new Promise((resolve) => host.close(resolve));
  }
  assert.deepEqual(mine.filter((m) => !provoked.test(m)), []);
});

test('no console errors, warnings or page errors but the provoked ones', () => {
  const offline = /request failed: .*\/api\/v1\/|net::ERR_CONNECTION_REFUSED|ERR_FAILED/;
  assert.deepEqual(problems.filter((p) => !provoked.test(p) && !offline.test(p)), []);
});
