// Avatar choice (issue 11): the dictionary's picker lists the avatars of GET
// /api/v1/avatars, and choosing the compact one loads that avatar's model
// (its height is the compact skeleton's, from the API, not the default's),
// remembers it in the URL, and plays the sign with motion asked for that
// avatar; the embed takes avatar=ID the same way; an id no avatar has is
// said in words on the page and in the embed. Screenshots of both avatars
// signing go to tests/artifacts/avatars-*.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';

import { close, open, saveArtifact, watchedPage } from './harness.mjs';

const problems = [];
// Chromium logs every 4xx fetch; the unknown avatar provokes them.
const provoked = /console error: Failed to load resource: the server responded with a status of 4\d\d/;
let srv;
let browser;

before(async () => {
  let page; // each test opens its own
  ({ srv, browser, page } = await open(problems));
  await page.close();
});

after(() => close({ browser, srv }));

const api = async (path) => (await fetch(`${srv.url}/api/v1/${path}`)).json();

/**
 * The top of the head in the rest pose, in metres, from the API's skeleton
 * alone: at rest every rotation is the identity (the conventions), so a
 * bone's start is the sum of the offsets down to it, and the head's tail
 * reaches the crown.
 */
function crownHeight(skeleton) {
  const { bones } = skeleton;
  const at = (i) => (i < 0 ? 0 : bones[i].offset[1] + at(bones[i].parent));
  const head = bones.findIndex((b) => b.name === 'head');
  return at(head) + bones[head].tail[1];
}

/** The avatar's bind-pose mesh as the page skinned it: the highest vertex, in metres. */
const meshTop = (stage) =>
  stage.evaluate((s) => {
    s.avatar.skin.update(null, null);
    const p = s.avatar.skin.positions;
    let top = -Infinity;
    for (let i = 1; i < p.length; i += 3) top = Math.max(top, p[i]);
    return top;
  });

/** The URLs of the motions `page` asks for from now on. */
function motionRequests(page) {
  const seen = [];
  page.on('request', (r) => {
    if (/\/api\/v1\/(sequence|signs\/\d+\/motion)/.test(r.url())) seen.push(new URL(r.url()));
  });
  return seen;
}

/** Waits until the stage (its clip looping) plays past frame 5, then pauses there and returns the frame. */
async function playsOn(page, stage) {
  await page.waitForFunction((s) => s.player.playing && s.player.frame > 5, stage, { timeout: 60000 });
  return stage.evaluate((s) => {
    s.player.pause();
    s.draw();
    return s.player.frame;
  });
}

const HELLO = async () => (await api('signs?q=привіт&limit=1')).signs[0];

test('the page\'s picker lists the avatars; choosing compact loads its model, keeps it in the URL and plays its motion', async () => {
  const [{ avatars }, compact, fallback, hello] = await Promise.all([
    api('avatars'), api('avatars/compact'), api('avatars/default'), HELLO(),
  ]);
  const crown = { compact: crownHeight(compact.skeleton), default: crownHeight(fallback.skeleton) };
  // The two must be told apart by height, or this test could not fail.
  assert.ok(crown.default - crown.compact > 0.1, JSON.stringify(crown));

  const page = await watchedPage(browser, problems, { width: 1200, height: 820 });
  await page.goto(`${srv.url}/?sign=${hello.id}&view=front&loop=1`); // looping: a loaded machine may not see a short sign play
  await page.evaluate(() => window.zhest.ready);
  const options = await page.locator('#avatar option').evaluateAll((os) => os.map((o) => [o.value, o.textContent]));
  assert.deepEqual(options, avatars.map((a) => [a.id, a.name]));
  assert.equal(await page.locator('#avatar').inputValue(), avatars[0].id);
  const stage = await page.evaluateHandle(() => window.zhest.stage);
  const before = await meshTop(stage);
  assert.ok(Math.abs(before - crown.default) < 0.01, `the default avatar's mesh reaches ${before} m, its crown ${crown.default} m`);

  const asked = motionRequests(page);
  await page.locator('#avatar').selectOption('compact');
  await page.waitForFunction(() => window.zhest.stage.avatar?.id === 'compact' && window.zhest.state().playing, null, { timeout: 60000 });
  assert.equal(new URL(page.url()).searchParams.get('avatar'), 'compact');
  const top = await meshTop(stage);
  console.log(`# mesh tops: default ${before.toFixed(3)} m, compact ${top.toFixed(3)} m; crowns from the API ${crown.default.toFixed(3)}, ${crown.compact.toFixed(3)}`);
  assert.ok(Math.abs(top - crown.compact) < 0.01, `the compact avatar's mesh reaches ${top} m, its crown ${crown.compact} m`);
  const bones = await stage.evaluate((s) => s.avatar.skeleton.bones.length);
  assert.equal(bones, compact.skeleton.bones.length);
  // The sign was asked for again, for the compact avatar, and plays.
  assert.ok(asked.length > 0, 'no motion was asked for after the switch');
  assert.ok(asked.every((u) => u.searchParams.get('avatar') === 'compact'), asked.map(String).join(' '));
  assert.ok(asked.some((u) => u.pathname.endsWith('/sequence') && u.searchParams.get('signs') === String(hello.id)));
  const frame = await playsOn(page, stage);
  assert.ok(frame > 5);
  saveArtifact('avatars-compact.png', await page.locator('#view').screenshot());

  // The link remembers the choice: a reload shows compact, chosen in the picker.
  await page.reload();
  await page.evaluate(() => window.zhest.ready);
  assert.equal(await page.locator('#avatar').inputValue(), 'compact');
  assert.equal(await page.evaluate(() => window.zhest.stage.avatar.id), 'compact');
  await page.locator('#avatar').selectOption('default');
  await page.waitForFunction(() => window.zhest.stage.avatar?.id === 'default' && window.zhest.state().playing, null, { timeout: 60000 });
  await playsOn(page, await page.evaluateHandle(() => window.zhest.stage));
  saveArtifact('avatars-default.png', await page.locator('#view').screenshot());
  await page.close();
  assert.deepEqual(problems, []);
});

test('the embed takes avatar=compact: its model and the motion asked for it', async () => {
  const [compact, hello] = await Promise.all([api('avatars/compact'), HELLO()]);
  const page = await watchedPage(browser, problems, { width: 400, height: 500 });
  const asked = motionRequests(page);
  await page.goto(`${srv.url}/embed.html?avatar=compact&signs=${hello.id}&autoplay=1&loop=1&view=front`);
  await page.evaluate(async () => {
    await customElements.whenDefined('zhest-avatar');
    return document.querySelector('zhest-avatar').ready;
  });
  const stage = await page.evaluateHandle(() => document.querySelector('zhest-avatar').stage);
  assert.equal(await stage.evaluate((s) => s.avatar.id), 'compact');
  assert.ok(asked.length > 0 && asked.every((u) => u.searchParams.get('avatar') === 'compact'), asked.map(String).join(' '));
  await playsOn(page, stage);
  saveArtifact('avatars-embed-compact.png', await page.screenshot());
  const top = await meshTop(stage);
  assert.ok(Math.abs(top - crownHeight(compact.skeleton)) < 0.01, `the embed's mesh reaches ${top} m`);
  await page.close();
  assert.deepEqual(problems, []);
});

test('an avatar id that does not exist is said in words on the page and in the embed, and another can be chosen', async () => {
  const mine = [];
  const page = await watchedPage(browser, mine, { width: 1200, height: 820 });
  await page.goto(`${srv.url}/?avatar=no-such-avatar`);
  await page.evaluate(() => window.zhest.ready);
  const status = page.locator('#status');
  assert.match(await status.getAttribute('class'), /\berror\b/);
  // The page's words (strings.js: err.unknown_avatar), not a blank stage or a raw code.
  assert.equal((await status.locator('.text').textContent()).trim(), 'Такого аватара немає.');
  // The picker still lists the avatars, none chosen, and choosing one shows it.
  assert.equal(await page.locator('#avatar option').count(), (await api('avatars')).avatars.length);
  assert.equal(await page.locator('#avatar').evaluate((s) => s.selectedIndex), -1);
  await page.locator('#avatar').selectOption('compact');
  await page.waitForFunction(() => window.zhest.stage.avatar?.id === 'compact', null, { timeout: 60000 });
  assert.equal(await page.evaluate(() => window.zhest.state().message), '');
  await page.close();

  const embed = await watchedPage(browser, mine, { width: 400, height: 500 });
  await embed.goto(`${srv.url}/embed.html?avatar=no-such-avatar&signs=1&lang=en`);
  const said = await embed.evaluate(async () => {
    await customElements.whenDefined('zhest-avatar');
    const el = document.querySelector('zhest-avatar');
    const code = await el.ready.then(() => null, (e) => e.code);
    return { code, text: el.shadowRoot.querySelector('.msg').textContent };
  });
  assert.equal(said.code, 'unknown_avatar');
  assert.match(said.text, /There is no such avatar\./);
  await embed.close();
  assert.deepEqual(mine.filter((p) => !provoked.test(p)), []);
});
