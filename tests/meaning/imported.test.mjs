// One sign set for an imported body too: the VRM 0.x box figure of
// tests/api/vrm0.mjs (1.60 m, no upper chest, no jaw), posted to
// POST /api/v1/avatars, signs contact signs synthesised from its own
// proportions, and each contact must land on that figure's own skin at the
// named site, measured on its own skinned mesh by the meaning check
// (sites.mjs), not by server/engine/body.c, within the check's tolerances
// (as bodies.test.mjs does for the built-in avatars).
//
// Which sites the figure has: its morphs are only jawOpen, the eye blinks
// and the smiles (its blend shape groups A, Blink, Joy), so the forehead,
// brows and cheeks (brow and cheekPuff morphs) cannot be found on it. It
// is built with its boxes' faces as 1 cm grids (makeVrm0's step), so that
// there is skin to touch between the corners; then the blink gives the eye
// line, the smile the mouth (the head box's lower front edge) and the chin
// (the lowest front skin of the head near the midline, that same edge),
// and the trunk's skin the chest, the neck and shoulders.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import path from 'node:path';
import { request, repoRoot, startServer, zhestd } from '../api/lib.mjs';
import { makeVrm0 } from '../api/vrm0.mjs';
import { parseGlb } from './glb.mjs';
import { evaluate, makeContext } from './checks.mjs';

// Seed signs with a contact at the chin, the ear, the chest (centre, and
// left and right) or the neck and shoulders.
const SIGNS = ['ДІДУСЬ', 'ДЯКУЮ', 'ТЕЛЕФОН', 'МІЙ', 'ХОТІТИ', 'ВИБАЧТЕ', 'ЛЮБИТИ', 'ЛІКАР'];
const PLACE = new Set(['contact', 'height', 'side', 'clear', 'location']);

// Where synthesis for this figure misses today, as the check measured it
// (2026-12-18 on main e32088b): each such sign is a todo with its
// figures, not a looser tolerance.
const TODO = {
  ДІДУСЬ: 'chin: the fingers stop 2.6 cm from the skin (wanted ≤ 1.5 cm)',
  ТЕЛЕФОН: 'eyes_ears: the contact at y 155.9 cm, 3.8 cm above the eye line of the blink morph (wanted ±3 cm)',
  ВИБАЧТЕ: 'chest: at the end hold no skin within 6 cm of the hand (wanted touching)',
  ЛЮБИТИ: 'chest left/right: dominant hand 2.3 cm off the skin at x 4.5 cm (wanted 8..31), other hand at y 116.1 cm (3.9 cm low) and x -8.0 cm',
  // (ЛІКАР's height misses on the built-in avatars too: known-failures.json.)
  ЛІКАР: 'neck_shoulders: contact at y 127.4 cm (7.6 cm below the shoulder top 135 cm), x 6.7 cm (wanted 8..31), 1.9 cm off the skin',
};

let server;
let base;
let id;
let ctx;
before(async () => {
  server = await startServer();
  base = `${server.url}/api/v1`;
  const token = execFileSync(zhestd, ['token', 'create', 'avatars', '--db', path.join(server.tmp, 'zhest.db'),
    '--schema', process.env.ZHEST_SCHEMA || path.join(repoRoot, 'schema')], { encoding: 'utf8' }).trim();
  const r = await request(`${base}/avatars?name=Box%20figure`, {
    method: 'POST',
    headers: { 'content-type': 'model/gltf-binary', authorization: `Bearer ${token}` },
    body: makeVrm0({ step: 0.01 }),
  });
  assert.equal(r.status, 201, r.body.toString());
  id = r.json().id;
  const av = await getJson(`/avatars/${id}`);
  const glb = parseGlb((await request(`${base}/avatars/${id}/model.glb?compress=none`)).body);
  ctx = makeContext(av.skeleton.bones, glb, await getJson('/inventory'));
});
after(async () => { await server?.stop(); });

const getJson = async (p) => {
  const r = await request(base + p);
  assert.equal(r.status, 200, `${p}: ${r.body}`);
  return r.json();
};

test('the imported figure\'s sites are found on its own mesh', () => {
  const { levels } = ctx.sites;
  // The figure's own chest and shoulders (vrm0.mjs: the chest's flat front
  // runs from 1.10 to 1.33 m, the upper arm's top is at 1.35 m), not the
  // built-in avatars'; the chin is the head box's lower edge (1.41 m); the
  // sites of morphs it lacks are not found.
  assert.ok(levels.chest && levels.neck_shoulders && levels.chin && levels.eyes_ears, Object.keys(levels).join(' '));
  assert.ok(Math.abs(levels.chin.y - 1.41) < 0.01, `chin at ${levels.chin.y}`);
  assert.ok(levels.chest.y > 1.15 && levels.chest.y < 1.25, `chest at ${levels.chest.y}`);
  assert.ok(Math.abs(levels.neck_shoulders.y - 1.35) < 0.01, `shoulders at ${levels.neck_shoulders.y}`);
  for (const l of ['cheeks', 'forehead', 'brows']) assert.equal(levels[l], undefined, l);
});

for (const gloss of SIGNS) {
  test(`${gloss} lands at its sites on the imported figure's own skin`, { todo: TODO[gloss] }, async () => {
    const found = (await getJson(`/signs?q=${encodeURIComponent(gloss.toLowerCase())}`)).signs.find((s) => s.gloss === gloss);
    assert.ok(found, `no sign ${gloss}`);
    const sign = await getJson(`/signs/${found.id}`);
    const motion = await getJson(`/signs/${found.id}/motion?avatar=${id}`);
    assert.equal(motion.avatar, id);
    const failures = evaluate(ctx, gloss, sign.description, motion).filter((f) => PLACE.has(f.check))
      .map((f) => `${f.phase} ${f.hand} ${f.check}: ${f.measured}; wanted ${f.wanted}`);
    assert.deepEqual(failures, []);
  });
}
