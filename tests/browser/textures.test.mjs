// An imported avatar with base-colour textures drawn on the page (issue 11):
// the VRM 0.x box figure of tests/api/vrm0.mjs with its shirt (an image in
// the GLB: left half blue, right half yellow) and belt (a data URI, grey
// under a pink factor), posted to a real zhestd and shown in headless
// Chromium. The shirt's colours must appear on the stage where the same
// figure without textures shows none of them. Screenshots go to
// tests/artifacts/textures-*.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';

import { launch, saveArtifact, server, watchedPage } from './harness.mjs';
import { decodePng } from './png.mjs';
import { makeVrm0, SHIRT_BLUE, SHIRT_YELLOW } from '../api/vrm0.mjs';

let srv;
let browser;
const problems = [];

before(async () => {
  srv = await server();
  browser = await launch();
  const token = execFileSync(srv.zhestd, ['token', 'create', 'textures', '--db', srv.db, '--schema', srv.schema], { encoding: 'utf8' }).trim();
  for (const [name, texture] of [['Shirt figure', true], ['Plain figure', false]]) {
    const r = await fetch(`${srv.url}/api/v1/avatars?name=${encodeURIComponent(name)}`, {
      method: 'POST', headers: { authorization: `Bearer ${token}`, 'content-type': 'model/gltf-binary' }, body: makeVrm0({ texture }),
    });
    assert.equal(r.status, 201, await r.text());
  }
});

after(async () => {
  await browser?.close();
  await srv?.stop();
});

/** The stage of avatar `id` seen from the front, decoded; the screenshot saved as textures-ID[-RENDER].png. */
async function stageOf(id, render = '') {
  const page = await watchedPage(browser, problems, { width: 900, height: 900 });
  await page.goto(`${srv.url}/?avatar=${id}&view=front${render ? `&render=${render}` : ''}`);
  await page.evaluate(() => window.zhest.ready);
  await page.evaluate(() => window.zhest.stage.draw());
  const png = await page.locator('#view').screenshot();
  saveArtifact(`textures-${id}${render ? `-${render}` : ''}.png`, png);
  const status = await page.locator('#status .text').textContent();
  await page.close();
  return { image: decodePng(png), status };
}

/** The pixels whose hue is that of `rgb` (each channel's share within 0.08, not dark), and their mean. */
function pixelsLike(image, rgb) {
  const share = (c) => c.map((x) => x / (c[0] + c[1] + c[2] || 1));
  const want = share(rgb);
  const found = [];
  for (let i = 0; i < image.data.length; i += 4) {
    const px = [image.data[i], image.data[i + 1], image.data[i + 2]];
    if (px[0] + px[1] + px[2] < 90) continue;
    const got = share(px);
    if (got.every((g, k) => Math.abs(g - want[k]) < 0.08)) found.push(px);
  }
  const mean = [0, 1, 2].map((k) => Math.round(found.reduce((s, p) => s + p[k], 0) / (found.length || 1)));
  return { n: found.length, mean };
}

test('an imported avatar\'s base-colour textures are drawn on the page', async () => {
  const shirt = await stageOf('shirt-figure');
  const plain = await stageOf('plain-figure');
  const blue = pixelsLike(shirt.image, SHIRT_BLUE);
  const yellow = pixelsLike(shirt.image, SHIRT_YELLOW);
  console.log(`# shirt: ${blue.n} blue pixels (mean ${blue.mean}), ${yellow.n} yellow (mean ${yellow.mean}) of ${shirt.image.width}x${shirt.image.height}`);
  console.log(`# plain: ${pixelsLike(plain.image, SHIRT_BLUE).n} blue, ${pixelsLike(plain.image, SHIRT_YELLOW).n} yellow`);
  // Both halves of the shirt's image show on its boxes, as a few hundred
  // pixels at least; the figure without textures has neither colour.
  assert.ok(blue.n > 300, `only ${blue.n} pixels of the shirt's blue`);
  assert.ok(yellow.n > 300, `only ${yellow.n} pixels of the shirt's yellow`);
  assert.ok(pixelsLike(plain.image, SHIRT_BLUE).n < 20 && pixelsLike(plain.image, SHIRT_YELLOW).n < 20);
  assert.equal(shirt.status.trim(), '');
  // The same in the vertex shader's skinning.
  const gpu = await stageOf('shirt-figure', 'gpu');
  assert.ok(pixelsLike(gpu.image, SHIRT_BLUE).n > 300 && pixelsLike(gpu.image, SHIRT_YELLOW).n > 300);
  assert.deepEqual(problems, []);
});
