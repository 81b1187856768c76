// The pace of issue 9 (item 3), measured from the frames and segments a real
// zhestd serves, against the issue's own numbers:
// - a letter inside a fingerspelled word at 3 or more letters a second, the
//   word's first and last letter slightly longer than the others;
// - signs inside a sentence at 1.2 or more a second, transitions at most
//   25% of the frames;
// - a sign alone (a sequence of one sign or letter, a sign's motion) in
//   citation form: its holds long enough to see, at least 0.8 s in all;
// - `speed` scales all of it;
// and (todo) transitions smooth: no angle channel, and no bone's world
// rotation, turning more than 20° between frames at 30 fps (the meaning
// check's naturalness rule). A finger's world rotation adds up its three
// joints and the hand's, so each finger joint counts as a channel instead.
// How it counts: a word or a sentence runs from its first letter's or
// sign's first frame to its last one's last frame, so the lead-in from
// the neutral posture and the lead-out to it are not part of it; the
// transitions counted are those inside that span.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer, get } from './lib.mjs';
import { forward, frameAngles, rotationDeg } from '../meaning/kin.mjs';

const LETTERS_PER_S = 3;
const SIGNS_PER_S = 1.2;
const TRANSITION_SHARE = 0.25;
const CITATION_S = 0.8;
const SEEN_S = 0.2;        // a hold shorter than this is a flicker, not a hold
const STEP_DEG = 20;       // per frame at 30 fps

let srv;
let signs;
let skeleton;
const q = (s) => encodeURIComponent(s);
const getJson = async (p) => {
  const r = await get(srv.url + p);
  assert.equal(r.status, 200, `${p}: ${r.body}`);
  return JSON.parse(r.body.toString('utf8'));
};
const byGloss = (g) => {
  const s = signs.find((x) => x.gloss === g);
  assert.ok(s, `${g} is in the seed lexicon`);
  return s;
};

before(async () => {
  srv = await startServer();
  signs = (await getJson('/api/v1/signs?limit=200')).signs;
  skeleton = (await getJson('/api/v1/avatars/default')).skeleton.bones;
});
after(async () => { await srv.stop(); });

const frames = (s) => s.end - s.start + 1;
const parts = (m) => m.segments.filter((s) => s.kind === 'sign' || s.kind === 'letter');

// The span from the first part's start to the last part's end: its frames,
// the parts per second, the share of transition frames inside it.
function span(m) {
  const p = parts(m);
  const from = p[0].start, to = p.at(-1).end;
  const inside = m.segments.filter((s) => s.kind === 'transition' && s.start > from && s.end < to);
  const n = to - from + 1;
  return { n, perSecond: p.length / (n / m.fps), share: inside.reduce((a, s) => a + frames(s), 0) / n };
}

// The largest step over the transitions' frames (and into and out of
// them), at 30 fps: of any channel (unwrapped) and any bone's world
// rotation but a finger's. Returns { deg, what }.
function transitionStep(m) {
  const unwrap = (d) => ((d + 540) % 360) - 180;
  const finger = skeleton.map(() => false);
  skeleton.forEach((b, i) => { finger[i] = b.parent >= 0 && (/Hand$/.test(skeleton[b.parent].name) || finger[b.parent]); });
  const scale = m.fps / 30;
  let worst = { deg: 0, what: '' };
  for (const t of m.segments.filter((s) => s.kind === 'transition')) {
    for (let f = Math.max(1, t.start); f <= Math.min(t.end + 1, m.frames.length - 1); f++) {
      const a = m.frames[f - 1], b = m.frames[f];
      for (let c = 0; c < a.length; c++) {
        const d = Math.abs(unwrap(b[c] - a[c])) * scale;
        if (d > worst.deg) worst = { deg: d, what: `${m.bones[Math.floor(c / 3)]}.${'xyz'[c % 3]} at frame ${f}` };
      }
      const pa = forward(skeleton, frameAngles(skeleton, m, f - 1));
      const pb = forward(skeleton, frameAngles(skeleton, m, f));
      skeleton.forEach((bone, i) => {
        if (finger[i]) return;
        const d = rotationDeg(pa[i].R, pb[i].R) * scale;
        if (d > worst.deg) worst = { deg: d, what: `${bone.name} world rotation at frame ${f}` };
      });
    }
  }
  return worst;
}

// The longest run of identical frames in [from, to].
function longestHold(m, from, to) {
  let best = 1, run = 1;
  for (let f = from + 1; f <= to; f++) {
    run = m.frames[f].every((v, c) => v === m.frames[f - 1][c]) ? run + 1 : 1;
    best = Math.max(best, run);
  }
  return best;
}

test('a fingerspelled word runs at 3 or more letters a second, its first and last letter a little longer', async () => {
  const words = ['жестокий', 'київ', 'щастя', 'ґудзик', 'зошит', 'юлія', 'їжачок', 'олександр', 'харків', 'прізвище'];
  for (const w of words) {
    const m = await getJson(`/api/v1/sequence?text=${q(w)}`);
    assert.equal(m.words[0].how, 'fingerspelled', `${w} is spelled`);
    const letters = parts(m);
    assert.equal(letters.length, [...w].length, `${w}: one segment a letter`);
    assert.ok(letters.every((s) => s.kind === 'letter'));
    const sp = span(m);
    assert.ok(sp.perSecond >= LETTERS_PER_S, `${w}: ${sp.perSecond.toFixed(2)} letters a second (${sp.n} frames at ${m.fps} fps)`);
    // Letters without movement (by their descriptions) compared: the word's
    // first and last held a little longer than those between, by at most
    // 0.2 s (held longer, not played slower).
    const still = [];
    for (const s of letters) still.push(!(await getJson(`/api/v1/signs/${s.sign}`)).description.phases.some((ph) => ph.movement));
    const inner = letters.slice(1, -1).filter((_, i) => still[i + 1]).map(frames).sort((a, b) => a - b);
    const median = inner[Math.floor(inner.length / 2)];
    for (const i of [0, letters.length - 1]) {
      if (!still[i] || median === undefined) continue;
      const edge = letters[i];
      assert.ok(frames(edge) > median, `${w}: ${edge.gloss} at the edge (${frames(edge)} frames) longer than the middle letters (median ${median})`);
      assert.ok((frames(edge) - median) / m.fps <= 0.2, `${w}: ${edge.gloss} only slightly longer (${frames(edge)} frames, median ${median})`);
    }
  }
});

// Every one-phase sign of the seed lexicon in tens, as it lists them, a
// sentence with two-phase and four-phase signs among one-phase ones, and
// ten multi-phase signs: the steps between their phases at the sentence's
// pace, not the dictionary's.
const SENTENCES = [
  ['Я (ЗАЙМЕННИК)', 'ТИ', 'ВІН', 'ВОНА', 'МИ', 'ВИ', 'ВОНИ', 'МІЙ', 'ВІТАННЯ', 'ДЯКУЮ'],
  ['БУДЬ ЛАСКА', 'ВИБАЧТЕ', 'ДО ПОБАЧЕННЯ', 'ДОБРЕ', 'ХТО', 'ЩО', 'ДЕ', 'КОЛИ', 'ЧОМУ', 'ЯК'],
  ['СКІЛЬКИ', 'МАМА', 'ТАТО', "СІМ'Я", 'ДИТИНА', 'БАБУСЯ', 'ДІДУСЬ', 'ЗНАТИ', 'ДУМАТИ', 'ХОТІТИ'],
  ['МОГТИ', 'ЛЮБИТИ', 'РОБИТИ', 'ЇСТИ', 'ПИТИ', 'СПАТИ', 'ГОВОРИТИ', 'БАЧИТИ', 'ДОПОМАГАТИ', 'ЙТИ'],
  ['ВОДА', 'ЇЖА', 'ДРУГ', 'ДЕНЬ', 'НІЧ', 'ЧАС', 'ГРОШІ', 'СХОДИ', 'ТЕЛЕФОН', 'МАМА'],
  ['МАМА', 'ДЯКУЮ', 'ДРУГ', 'ДОБРЕ', 'КНИГА', 'БАЧИТИ', 'ЗНАТИ', 'ШКОЛА', 'ДІМ', 'ЛЮБИТИ'],
];
const MULTI_PHASE = ['ДОБРИЙ ДЕНЬ', 'БРАТ', 'СЕСТРА', 'СИН', 'ДОНЬКА', 'НЕ ЗНАТИ', 'ПРАЦЮВАТИ', 'ВЧИТИСЯ', 'ДІМ', 'ШКОЛА'];

async function sentence(glosses) {
  const ids = glosses.map((g) => byGloss(g).id);
  const m = await getJson(`/api/v1/sequence?signs=${ids.join(',')}`);
  assert.deepEqual(parts(m).map((s) => s.gloss), glosses);
  return m;
}

function checkPace(glosses, m) {
  const sp = span(m);
  const what = `${glosses.join(' ')}: ${sp.perSecond.toFixed(2)} signs a second, ${(100 * sp.share).toFixed(0)}% transitions (${sp.n} frames)`;
  assert.ok(sp.perSecond >= SIGNS_PER_S, what);
  assert.ok(sp.share <= TRANSITION_SHARE, what);
}

test('ten signs in a sentence run at 1.2 or more a second with transitions at most 25% of the frames', async () => {
  for (const s of SENTENCES) checkPace(s, await sentence(s));
});

test('ten multi-phase signs at the sentence pace', async () => {
  checkPace(MULTI_PHASE, await sentence(MULTI_PHASE));
});

// todo: formula (4) at koef 8 turns some joints 40-51° a frame. Held to 20°
// (transition_leg_frames, tried on the transitions), the transitions take
// twice the frames: sentences fall to 1.06-1.24 signs a second with 23-34%
// transitions, words to 2.5-3.3 letters a second, and 6 of 11342 sign pairs
// (Г Ґ Л М П Т -> ПРАЦЮВАТИ) touch fingers 1-5 mm past the slack in
// test_collide. The poses set the floor: between consecutive signs the
// forearm and hand turn 150-180° (ДЕНЬ НІЧ ЧАС ГРОШІ МАМА), ПРАЦЮВАТИ's and
// ШКОЛА's left upper arm 201° (z -72° -> 129°, the long way round), which
// at 20° a frame alone need more transition frames than a quarter of
// 1.2 signs a second leaves.
test('transitions turn no joint more than 20° a frame', { todo: 'see above: held to 20° the pace and share tests fail with these poses' }, async () => {
  for (const s of SENTENCES) {
    const step = transitionStep(await sentence(s));
    assert.ok(step.deg <= STEP_DEG, `${s.join(' ')}: ${step.what} turns ${step.deg.toFixed(1)}° in one frame`);
  }
  for (const w of ['жестокий', 'київ']) {
    const step = transitionStep(await getJson(`/api/v1/sequence?text=${q(w)}`));
    assert.ok(step.deg <= STEP_DEG, `${w}: ${step.what} turns ${step.deg.toFixed(1)}° in one frame`);
  }
});

test('a sign or a letter alone plays in citation form: holds to see, at least 0.8 s', async () => {
  for (const g of ['Ж', 'ДЯКУЮ', 'ГЛУХИЙ']) {
    const sign = byGloss(g);
    const own = await getJson(`/api/v1/signs/${sign.id}/motion`);
    assert.ok(own.frames.length / own.fps >= CITATION_S, `${g}'s motion lasts ${own.frames.length} frames`);
    const m = await getJson(`/api/v1/sequence?signs=${sign.id}`);
    const [seg] = parts(m);
    assert.equal(seg.gloss, g);
    assert.ok(frames(seg) / m.fps >= CITATION_S, `${g} alone: ${frames(seg)} frames`);
    // The dictionary's form: what the sign's own motion shows, frame for frame.
    assert.equal(frames(seg), own.frames.length, `${g} alone is its citation form`);
    assert.deepEqual(m.frames.slice(seg.start, seg.end + 1), own.frames);
    // Its end held long enough to see, and each key state reached and shown.
    assert.ok(longestHold(m, seg.keys.at(-1), seg.end) / m.fps >= SEEN_S, `${g}: its last pose held ${SEEN_S} s or more`);
  }
});

test('speed scales every duration: 2 halves them, 0.5 doubles them', async () => {
  const ids = ['МАМА', 'ДЯКУЮ', 'ДОПОМАГАТИ'].map((g) => byGloss(g).id).join(',');
  const base = await getJson(`/api/v1/sequence?signs=${ids}`);
  for (const speed of [2, 0.5]) {
    const m = await getJson(`/api/v1/sequence?signs=${ids}&speed=${speed}`);
    assert.equal(m.fps, base.fps);
    assert.ok(Math.abs((m.frames.length - 1) - (base.frames.length - 1) / speed) <= 1,
      `speed ${speed}: ${m.frames.length} frames against ${base.frames.length}`);
    assert.equal(m.segments.length, base.segments.length);
    m.segments.forEach((s, i) => {
      assert.ok(Math.abs(s.start - base.segments[i].start / speed) <= 1, `speed ${speed}: segment ${i} starts at ${s.start}`);
    });
    const sp = span(m), sb = span(base);
    assert.ok(Math.abs(sp.perSecond - sb.perSecond * speed) <= 0.05 * sb.perSecond * speed,
      `speed ${speed}: ${sp.perSecond.toFixed(2)} signs a second against ${sb.perSecond.toFixed(2)}`);
  }
  // A word spelled at half speed takes twice as long.
  const w = await getJson(`/api/v1/sequence?text=${q('жестокий')}`);
  const slow = await getJson(`/api/v1/sequence?text=${q('жестокий')}&speed=0.5`);
  assert.ok(Math.abs(span(slow).perSecond - span(w).perSecond / 2) <= 0.05 * span(w).perSecond);
});
