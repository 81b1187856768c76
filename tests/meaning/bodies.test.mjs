// One sign set for many bodies: the two built-in avatars (the default and
// "compact", shorter, with shorter arms, smaller hands and a larger head
// for its height) sign the same descriptions, each from its own
// proportions. Every site is measured on each avatar's own mesh by the
// meaning check (sites.mjs: from its morphs and skin, not from server code),
// and each sign's contacts must land on that avatar's own chin, cheeks,
// forehead, eyes, chest and waist, within the check's tolerances.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { request, startServer } from '../api/lib.mjs';
import { parseGlb } from './glb.mjs';
import { evaluate, makeContext } from './checks.mjs';

// Seed signs with a contact at the face or the body, one or more per level.
const SIGNS = ['ДІДУСЬ', 'МАМА', 'СЕСТРА', 'ДОНЬКА', 'ТЕЛЕФОН', 'ЧОМУ', 'ВЧИТИСЯ', 'МІЙ', 'ХОТІТИ', 'ВИБАЧТЕ'];
// What says where a hand is: touching the skin, at the level's height, on
// the named side, clear of the skin without contact.
const PLACE = new Set(['contact', 'height', 'side', 'clear', 'location']);
const AVATARS = ['default', 'compact'];

let server;
let base;
before(async () => {
  server = await startServer();
  base = `${server.url}/api/v1`;
});
after(async () => { await server.stop(); });

const getJson = async (p) => {
  const r = await request(base + p);
  assert.equal(r.status, 200, `${p}: ${r.body}`);
  return r.json();
};

test('the same signs land at the same body sites on both built-in avatars, measured on each one\'s own mesh', async () => {
  const inventory = await getJson('/inventory');
  const ctx = {};
  for (const id of AVATARS) {
    const av = await getJson(`/avatars/${id}`);
    const glb = parseGlb((await request(`${base}/avatars/${id}/model.glb?compress=none`)).body);
    ctx[id] = makeContext(av.skeleton.bones, glb, inventory);
  }
  // The bodies really differ: the chin some 15 cm lower, the hand shorter
  // by more than a tenth.
  const chin = (id) => ctx[id].sites.levels.chin.y;
  const handLen = (id) => {
    const r = ctx[id].rest;
    const at = ctx[id].at;
    return Math.hypot(...[0, 1, 2].map((k) => r[at.get('leftMiddleDistal')].t[k] - r[at.get('leftHand')].t[k]));
  };
  assert.ok(chin('default') - chin('compact') > 0.12, `chins at ${chin('default')} and ${chin('compact')}`);
  assert.ok(handLen('compact') < 0.88 * handLen('default'), `hands ${handLen('default')} and ${handLen('compact')}`);

  const failures = [];
  let differ = 0;
  for (const gloss of SIGNS) {
    const found = (await getJson(`/signs?q=${encodeURIComponent(gloss.toLowerCase())}`)).signs.find((s) => s.gloss === gloss);
    assert.ok(found, `no sign ${gloss}`);
    const sign = await getJson(`/signs/${found.id}`);
    const frames = {};
    for (const id of AVATARS) {
      const motion = await getJson(`/signs/${found.id}/motion?avatar=${id}`);
      assert.equal(motion.avatar, id);
      frames[id] = motion.frames;
      for (const f of evaluate(ctx[id], gloss, sign.description, motion)) {
        if (PLACE.has(f.check)) failures.push(`${id} ${gloss} ${f.phase} ${f.hand} ${f.check}: ${f.measured}; wanted ${f.wanted}`);
      }
    }
    // Each avatar gets its own joint angles, not the other's.
    const a = frames.default[Math.floor(frames.default.length / 2)];
    const b = frames.compact[Math.floor(frames.compact.length / 2)];
    if (a.some((x, k) => Math.abs(x - b[k]) > 1)) differ++;
  }
  assert.deepEqual(failures, []);
  assert.ok(differ >= SIGNS.length - 1, `only ${differ} of ${SIGNS.length} signs have other angles on the compact avatar`);
});
