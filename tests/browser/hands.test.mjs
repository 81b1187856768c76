// Hands that read in front of the face at the embed's size, 320x400:
// handshapes held with the dominant hand before the mouth, drawn in the upper-body view
// and in the face close-up (tests/artifacts/hands-face.png, for a human to
// look at), and the tonal separation measured where the hand's outline
// crosses the face: which pixel shows hand or face comes from the skinned
// mesh itself (its triangles rasterised with a depth test in the page), not
// from the picture, so the measure cannot follow the shading it judges.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';

import { close, open, saveArtifact } from './harness.mjs';
import { decodePng } from './png.mjs';

const WIDTH = 320;
const HEIGHT = 400;
// Handshapes held before the face, synthesised from the notation: a fist
// seen from the thumb side, the О ring, a V, a flat hand with its back (nails
// and knuckles) to the viewer, and an index finger across the mouth.
const AT_FACE = { level: 'mouth', side: 'centre', contact: false };
const SHAPES = [
  { name: 'fist', dominant: { handshape: 'fist', palm: 'self', fingers: 'up', location: AT_FACE } },
  { name: 'О', dominant: { handshape: 'letter_o', palm: 'left', fingers: 'up', location: AT_FACE } },
  { name: 'V', dominant: { handshape: 'v', palm: 'away', fingers: 'up', location: AT_FACE } },
  { name: 'flat', dominant: { handshape: 'flat', palm: 'self', fingers: 'up', location: AT_FACE } },
  { name: 'index', dominant: { handshape: 'index', palm: 'left', fingers: 'up', location: AT_FACE } },
];
const HAND = 1;
const FACE = 2;
// Pixels sampled on each side of an outline crossing: past the one pixel
// antialiasing mixes, inside the band a viewer's eye uses to find the edge.
const REACH = 3;
// CIE L* steps: about 1 is just noticeable side by side. An outline pixel
// whose hand side differs from the face behind by less than LOST_DL (a few
// such steps) is one where the hand melts into the face at a glance; at
// most a quarter of the outline may melt, and the median crossing must show
// a step of MIN_MEDIAN_DL, the contrast of a clearly drawn edge.
const LOST_DL = 6;
const MAX_LOST = 0.25;
const MIN_MEDIAN_DL = 15;

let srv;
let browser;
let page;
const problems = [];

before(async () => {
  ({ srv, browser, page } = await open(problems, { width: 700, height: 700 }));
  await page.goto(`${srv.url}/?view=upper`);
  await page.evaluate(() => window.zhest.ready);
  await page.addStyleTag({
    // Pinned to the corner so that the canvas sits on whole pixels.
    content: `#view { position: fixed !important; left: 0; top: 0; z-index: 9; border-radius: 0 !important;
      width: ${WIDTH}px !important; height: ${HEIGHT}px !important; min-height: 0 !important; }`,
  });
});

after(() => close({ browser, srv }));

/**
 * Per pixel of the canvas, what the frontmost triangle of the skinned mesh
 * belongs to: HAND (bound mostly to a hand or finger bone), FACE (the head,
 * jaw or eyes) or 0, from the CPU-skinned positions and the camera's matrix.
 */
function coverage(args) {
  const [w, h, hand, face] = args;
  const { stage } = window.zhest;
  const { skin, mesh, skeleton } = stage.avatar;
  const vp = stage.camera.matrix(w / h);
  const n = skin.positions.length / 3;
  const sx = new Float32Array(n), sy = new Float32Array(n), sz = new Float32Array(n);
  const kind = new Uint8Array(n);
  const handBone = /^(left|right)(Hand|Thumb|Index|Middle|Ring|Little)/;
  const faceBone = /^(head|jaw|leftEye|rightEye)$/;
  for (let i = 0; i < n; i++) {
    const x = skin.positions[3 * i], y = skin.positions[3 * i + 1], z = skin.positions[3 * i + 2];
    const cw = vp[3] * x + vp[7] * y + vp[11] * z + vp[15];
    sx[i] = (((vp[0] * x + vp[4] * y + vp[8] * z + vp[12]) / cw) * 0.5 + 0.5) * w;
    sy[i] = (0.5 - ((vp[1] * x + vp[5] * y + vp[9] * z + vp[13]) / cw) * 0.5) * h;
    sz[i] = (vp[2] * x + vp[6] * y + vp[10] * z + vp[14]) / cw;
    const name = skeleton.bones[mesh.joints[4 * i]].name;
    kind[i] = handBone.test(name) ? hand : faceBone.test(name) ? face : 0;
  }
  const depth = new Float32Array(w * h).fill(Infinity);
  const id = new Uint8Array(w * h);
  const ix = mesh.indices;
  for (let t = 0; t < ix.length; t += 3) {
    const a = ix[t], b = ix[t + 1], c = ix[t + 2];
    const area = (sx[b] - sx[a]) * (sy[c] - sy[a]) - (sx[c] - sx[a]) * (sy[b] - sy[a]);
    if (!(Math.abs(area) > 1e-9)) continue;
    const x0 = Math.max(0, Math.floor(Math.min(sx[a], sx[b], sx[c])));
    const x1 = Math.min(w - 1, Math.ceil(Math.max(sx[a], sx[b], sx[c])));
    const y0 = Math.max(0, Math.floor(Math.min(sy[a], sy[b], sy[c])));
    const y1 = Math.min(h - 1, Math.ceil(Math.max(sy[a], sy[b], sy[c])));
    for (let py = y0; py <= y1; py++) {
      for (let px = x0; px <= x1; px++) {
        const qx = px + 0.5, qy = py + 0.5;
        const l1 = ((sx[c] - sx[b]) * (qy - sy[b]) - (sy[c] - sy[b]) * (qx - sx[b])) / area;
        const l2 = ((sx[a] - sx[c]) * (qy - sy[c]) - (sy[a] - sy[c]) * (qx - sx[c])) / area;
        const l3 = 1 - l1 - l2;
        if (l1 < 0 || l2 < 0 || l3 < 0) continue;
        const z = l1 * sz[a] + l2 * sz[b] + l3 * sz[c];
        const k = py * w + px;
        if (z < depth[k]) {
          depth[k] = z;
          id[k] = kind[a];
        }
      }
    }
  }
  return id.join('');
}

/** CIE L* of an sRGB pixel. */
function lightness(r, g, b) {
  const lin = (c) => ((c /= 255) <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4);
  const y = 0.2126 * lin(r) + 0.7152 * lin(g) + 0.0722 * lin(b);
  return y > 216 / 24389 ? 116 * Math.cbrt(y) - 16 : (24389 / 27) * y;
}

/**
 * Where the hand's outline runs over the face: every step from a HAND pixel
 * to a FACE pixel along a row or a column with REACH pixels of the same kind
 * on either side. Each crossing's separation is the largest L* difference
 * between the face REACH pixels out and a hand pixel within REACH in, so a
 * tonal step and a drawn outline both count.
 */
function crossings(png, id) {
  const L = (k) => lightness(png.data[4 * k], png.data[4 * k + 1], png.data[4 * k + 2]);
  const out = [];
  for (const [dx, dy] of [[1, 0], [-1, 0], [0, 1], [0, -1]]) {
    for (let y = REACH; y < HEIGHT - REACH - 1; y++) {
      for (let x = REACH; x < WIDTH - REACH - 1; x++) {
        const at = (i) => (y + dy * i) * WIDTH + x + dx * i;
        let ok = true;
        for (let i = 0; i < REACH && ok; i++) ok = id[at(-i)] === HAND && id[at(1 + i)] === FACE;
        if (!ok) continue;
        const face = L(at(REACH));
        let best = 0;
        for (let i = 0; i < REACH; i++) best = Math.max(best, Math.abs(L(at(-i)) - face));
        out.push(best);
      }
    }
  }
  return out.sort((a, b) => a - b);
}

/** The coverage of the frame shown now (sent as a string of digits: a long array crawls through the protocol). */
async function readCoverage() {
  return Uint8Array.from(await page.evaluate(coverage, [WIDTH, HEIGHT, HAND, FACE]), (c) => c.charCodeAt(0) - 48);
}

/**
 * Loads the synthesised clip of `shape` and stops at its frame with the most
 * hand outline over the face (found from the coverage alone, never from the
 * picture). Returns that frame's coverage.
 */
async function holdBeforeFace(shape) {
  const frames = await synthesize(shape.dominant);
  let best = { frame: 0, edge: -1, id: null };
  for (let f = 0; f < frames; f += Math.max(1, Math.floor(frames / 12))) {
    await page.evaluate((x) => window.zhest.seek(x), f);
    const id = await readCoverage();
    let edge = 0;
    for (let k = 1; k < id.length; k++) if (id[k] + id[k - 1] === HAND + FACE) edge++;
    if (edge > best.edge) best = { frame: f, edge, id };
  }
  await page.evaluate((x) => window.zhest.seek(x), best.frame);
  return best.id;
}

/** Loads the synthesised one-phase clip of `dominant` and returns its frame count. */
async function synthesize(dominant) {
  return page.evaluate(async (description) => {
    const res = await fetch('/api/v1/synthesize', {
      method: 'POST',
      headers: { 'content-type': 'application/json' },
      body: JSON.stringify({ description }),
    });
    if (!res.ok) throw new Error(`synthesize: ${res.status} ${await res.text()}`);
    window.zhest.stage.load(await res.json());
    return window.zhest.state().frames;
  }, { phases: [{ dominant, hold: 0.5 }] });
}

/** The canvas as PNG bytes. */
function shot() {
  return page.screenshot({ clip: { x: 0, y: 0, width: WIDTH, height: HEIGHT } });
}

async function sheet(tiles) {
  const grid = await browser.newPage({ viewport: { width: SHAPES.length * (WIDTH + 4), height: 200 } });
  await grid.setContent(`<!doctype html><meta charset="utf-8"><style>
    body { margin: 0; font: 600 16px system-ui, sans-serif; background: #fff; }
    main { display: grid; grid-template-columns: repeat(${SHAPES.length}, ${WIDTH}px); gap: 4px; }
    figure { margin: 0; } img { display: block; } figcaption { text-align: center; padding: 2px 0 6px; }
    </style><main>${tiles
      .map((t) => `<figure><img src="data:image/png;base64,${t.png.toString('base64')}"><figcaption>${t.caption}</figcaption></figure>`)
      .join('')}</main>`);
  saveArtifact('hands-face.png', await grid.screenshot({ fullPage: true }));
  await grid.close();
}

test('a handshape before the face stands apart from the face at 320x400', { timeout: 180000 }, async () => {
  const tiles = [];
  const measured = {};
  for (const view of ['upper', 'face']) {
    await page.evaluate((v) => window.zhest.view(v), view);
    for (const shape of SHAPES) {
      const id = await holdBeforeFace(shape);
      const png = await shot();
      const image = decodePng(png);
      assert.equal(image.width, WIDTH);
      assert.equal(image.height, HEIGHT);
      const seps = crossings(image, id);
      const median = seps.length ? seps[seps.length >> 1] : NaN;
      const lost = seps.filter((d) => d < LOST_DL).length / seps.length;
      const p25 = seps[seps.length >> 2];
      measured[`${shape.name} (${view})`] = { crossings: seps.length, median, lost };
      console.log(`${shape.name} (${view}): ${seps.length} outline pixels over the face, dL* p25 ${p25?.toFixed(1)} median ${median.toFixed(1)}, melted ${(100 * lost).toFixed(0)}%`);
      tiles.push({ png, caption: `${shape.name} (${view})` });
    }
  }
  await sheet(tiles);
  for (const [name, m] of Object.entries(measured)) {
    // The frame must really put the hand before the face, or it proves nothing.
    assert.ok(m.crossings >= 20, `${name}: only ${m.crossings} outline pixels over the face`);
    assert.ok(m.lost <= MAX_LOST, `${name}: ${(100 * m.lost).toFixed(0)}% of the outline melts into the face`);
    assert.ok(m.median >= MIN_MEDIAN_DL, `${name}: median dL* ${m.median.toFixed(1)} < ${MIN_MEDIAN_DL}`);
  }
  assert.deepEqual(problems, []);
});

