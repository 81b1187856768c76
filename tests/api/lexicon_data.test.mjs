// The seed data (schema/seed/inventory.json, schema/seed/lexicon.json)
// against the ids of server/notation/phon.c and the rules of schema/NOTATION.md.
// Reads the files directly; no daemon. Every check below can fail: the
// validator's own test at the end feeds it broken descriptions.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';

const root = new URL('../../', import.meta.url);
const read = (p) => readFileSync(new URL(p, root), 'utf8');
const inventory = JSON.parse(read('schema/seed/inventory.json'));
const lexicon = JSON.parse(read('schema/seed/lexicon.json'));
const demos = JSON.parse(read('schema/seed/signs.json'));

// --- server/notation/phon.c: the id tables and the set names, in order -------------
function parsePhon(src) {
  const tables = {};
  for (const m of src.matchAll(/static const char \*const (\w+)\[\]\s*=\s*\{([^}]*)\};/g))
    tables[m[1]] = [...m[2].matchAll(/"([^"]*)"/g)].map((x) => x[1]);
  const sets = [];
  for (const m of src.matchAll(/\[PHON_\w+\]\s*=\s*SET\("(\w+)",\s*(\w+)\)/g)) {
    assert.ok(tables[m[2]], `phon.c: table ${m[2]} of set ${m[1]} not found`);
    sets.push({ name: m[1], ids: tables[m[2]] });
  }
  return sets;
}
const phonSets = parsePhon(read('server/notation/phon.c'));
const phon = Object.fromEntries(phonSets.map((s) => [s.name, s.ids]));
const nsets = (read('server/notation/phon.h').match(/enum phon_set \{([^}]*)\}/)[1].match(/PHON_\w+/g) || [])
  .filter((x) => x !== 'PHON_NSETS').length;

const CYRILLIC = /[\u0400-\u04FF]/;
const ALPHABET = [...'АБВГҐДЕЄЖЗИІЇЙКЛМНОПРСТУФХЦЧШЩЬЮЯ'];
const TRANSLIT = ['a', 'b', 'v', 'h', 'g', 'd', 'e', 'ye', 'zh', 'z', 'y', 'i', 'yi', 'j', 'k', 'l', 'm', 'n',
  'o', 'p', 'r', 's', 't', 'u', 'f', 'kh', 'ts', 'ch', 'sh', 'shch', 'soft', 'yu', 'ya'];
const BASE = ['fist', 'flat', 'index', 'index_middle', 'v', 'four', 'pinch', 'all_pinch', 'open_pinch', 'c',
  'open_c', 'flat_c'];
const HAND_FINGERS = ['index', 'middle', 'ring', 'little'];
// reference/anatomy.md: the proposed [MCP, PIP, DIP] per state, and the joints' active ranges
const STATE_RANGES = {
  straight: [[0, 0], [0, 0], [0, 0]],
  straight_horizontal: [[85, 90], [0, 0], [0, 0]],
  half_bent: [[30, 50], [45, 55], [20, 25]],
  bent: [[0, 25], [90, 95], [70, 70]],
  pressed: [[85, 90], [95, 100], [60, 70]],
  // not in anatomy.md: HamNoSys's words for its bending diacritics
  // (double-bent: an angle at the knuckle and at the middle joint, the end
  // joint left nearly straight; double-hooked: the knuckle nearly straight,
  // the two end joints bent tighter than the hook of "bent")
  double_bent: [[40, 60], [85, 95], [0, 20]],
  double_hooked: [[0, 15], [95, 100], [71, 80]],
};
const JOINT_RANGES = [[0, 90], [0, 100], [0, 80]];
// the six axes shared by palm orientations and finger directions
const AXIS = { down: [0, -1, 0], up: [0, 1, 0], away: [0, 0, 1], self: [0, 0, -1], left: [1, 0, 0], right: [-1, 0, 0] };
const parallel = (a, b) => { const p = AXIS[a], q = AXIS[b]; return Math.abs(p[0] * q[0] + p[1] * q[1] + p[2] * q[2]) > 0.99; };

const ids = (set) => (inventory.sets[set] || []).map((m) => m.id);
const handshapeIds = new Set((inventory.handshapes || []).map((h) => h.id));
const twoHandedMoves = new Set((inventory.sets.movement_directions || []).filter((m) => m.hands === 2).map((m) => m.id));

// --- the notation validator (schema/NOTATION.md) ---------------------------
const is = (set, v) => typeof v === 'string' && ids(set).includes(v);
const num = (v, lo, hi) => typeof v === 'number' && Number.isFinite(v) && v >= lo && v <= hi;
function extraKeys(obj, allowed, path, errs) {
  for (const k of Object.keys(obj)) if (!allowed.includes(k)) errs.push(`${path}.${k}: unknown field`);
}
function checkShape(hs, path, errs) {
  if (typeof hs === 'string') {
    if (!handshapeIds.has(hs)) errs.push(`${path}: unknown handshape ${hs}`);
    return;
  }
  if (!hs || typeof hs !== 'object' || Array.isArray(hs)) return errs.push(`${path}: not a handshape`);
  extraKeys(hs, ['fingers', 'mutual', 'thumb'], path, errs);
  if (!hs.fingers || typeof hs.fingers !== 'object') errs.push(`${path}.fingers: missing`);
  else for (const [f, st] of Object.entries(hs.fingers)) {
    if (!HAND_FINGERS.includes(f)) errs.push(`${path}.fingers.${f}: not a finger (index..little)`);
    if (!is('finger_states', st)) errs.push(`${path}.fingers.${f}: unknown finger state ${st}`);
  }
  if (hs.mutual !== undefined && !is('mutual_positions', hs.mutual)) errs.push(`${path}.mutual: unknown`);
  if (hs.thumb !== undefined && !is('thumb_positions', hs.thumb)) errs.push(`${path}.thumb: unknown`);
}
function checkHand(h, path, errs) {
  if (!h || typeof h !== 'object') return errs.push(`${path}: missing`);
  extraKeys(h, ['handshape', 'palm', 'fingers', 'location', 'distance'], path, errs);
  checkShape(h.handshape, `${path}.handshape`, errs);
  if (!is('palm_orientations', h.palm)) errs.push(`${path}.palm: unknown ${h.palm}`);
  if (!is('finger_directions', h.fingers)) errs.push(`${path}.fingers: unknown ${h.fingers}`);
  if (AXIS[h.palm] && AXIS[h.fingers] && parallel(h.palm, h.fingers))
    errs.push(`${path}.palm: parallel to the finger direction (${h.palm}/${h.fingers})`);
  const l = h.location;
  if (!l || typeof l !== 'object') errs.push(`${path}.location: missing`);
  else {
    extraKeys(l, ['level', 'side', 'contact'], `${path}.location`, errs);
    if (!is('location_levels', l.level)) errs.push(`${path}.location.level: unknown ${l.level}`);
    if (!is('location_sides', l.side)) errs.push(`${path}.location.side: unknown ${l.side}`);
    if (typeof l.contact !== 'boolean') errs.push(`${path}.location.contact: not a boolean`);
    if (l.contact === true && l.level === 'above_head') errs.push(`${path}.location: contact above the head`);
    if (l.contact === true && h.distance !== undefined) errs.push(`${path}.distance: with contact`);
  }
  if (h.distance !== undefined && !num(h.distance, 0.02, 0.6)) errs.push(`${path}.distance: not 0.02..0.6`);
}
// what each palm relation implies for the dominant (right) and the other hand's palm
const RELATION_PALMS = {
  facing_horizontal: [['left'], ['right']], facing_touching: [['left'], ['right']],
  facing_vertical_pads: [['left'], ['right']], up_down_stacked: [['up', 'down'], ['up', 'down']],
  up_down_touching: [['up', 'down'], ['up', 'down']], up_backs_touching: [['up'], ['up']],
  both_self_apart: [['self'], ['self']], down_index_sides: [['down'], ['down']], away_index_sides: [['away'], ['away']],
};
const RELATION_FINGERS = {
  towards_horizontal_touching: ['left'], towards_horizontal_apart: ['left'],
  towards_vertical_apart: ['up', 'down'], towards_vertical_touching: ['up', 'down'],
  opposite_horizontal_touching: ['right'], opposite_horizontal_apart: ['right'],
};
function validate(desc) {
  const errs = [];
  if (!desc || typeof desc !== 'object') return ['description: not an object'];
  extraKeys(desc, ['hands', 'symmetry', 'phases'], 'description', errs);
  const hands = desc.hands === undefined ? 1 : desc.hands;
  if (hands !== 1 && hands !== 2) errs.push('hands: not 1 or 2');
  if (desc.symmetry !== undefined) {
    if (!is('symmetries', desc.symmetry)) errs.push(`symmetry: unknown ${desc.symmetry}`);
    if (hands !== 2) errs.push('symmetry: in a one-handed sign');
  }
  if (!Array.isArray(desc.phases) || desc.phases.length < 1 || desc.phases.length > 8)
    return [...errs, 'phases: not 1..8 key states'];
  desc.phases.forEach((ph, i) => {
    const p = `phases[${i}]`;
    extraKeys(ph, ['dominant', 'other', 'relation', 'finger_relation', 'movement', 'face', 'head', 'hold'], p, errs);
    checkHand(ph.dominant, `${p}.dominant`, errs);
    if (ph.other !== undefined) {
      if (hands !== 2) errs.push(`${p}.other: in a one-handed sign`);
      checkHand(ph.other, `${p}.other`, errs);
    }
    if (ph.relation !== undefined) {
      if (!is('palm_relations', ph.relation)) errs.push(`${p}.relation: unknown ${ph.relation}`);
      if (hands !== 2) errs.push(`${p}.relation: in a one-handed sign`);
      const want = RELATION_PALMS[ph.relation];
      if (want && ph.dominant && !want[0].includes(ph.dominant.palm))
        errs.push(`${p}.dominant.palm: ${ph.dominant.palm} contradicts the relation ${ph.relation}`);
      if (want && ph.other && !want[1].includes(ph.other.palm))
        errs.push(`${p}.other.palm: ${ph.other.palm} contradicts the relation ${ph.relation}`);
      if (/^up_down/.test(ph.relation) && ph.other && ph.dominant && ph.other.palm === ph.dominant.palm)
        errs.push(`${p}.other.palm: ${ph.relation} needs one palm up and one down`);
    }
    if (ph.finger_relation !== undefined) {
      if (!is('finger_relations', ph.finger_relation)) errs.push(`${p}.finger_relation: unknown ${ph.finger_relation}`);
      if (hands !== 2) errs.push(`${p}.finger_relation: in a one-handed sign`);
      const want = RELATION_FINGERS[ph.finger_relation];
      if (want && ph.dominant && !want.includes(ph.dominant.fingers))
        errs.push(`${p}.dominant.fingers: contradicts the finger relation ${ph.finger_relation}`);
    }
    const m = ph.movement;
    if (m !== undefined) {
      const q = `${p}.movement`;
      extraKeys(m, ['direction', 'path', 'wrist', 'size', 'repeat', 'speed'], q, errs);
      const kinds = ['direction', 'path', 'wrist'].filter((k) => m[k] !== undefined);
      if (kinds.length !== 1) errs.push(`${q}: needs exactly one of direction, path, wrist (has ${kinds.join(', ') || 'none'})`);
      if (m.direction !== undefined) {
        if (!is('movement_directions', m.direction)) errs.push(`${q}.direction: unknown ${m.direction}`);
        if (twoHandedMoves.has(m.direction) && hands !== 2) errs.push(`${q}.direction: two-handed in a one-handed sign`);
      }
      if (m.path !== undefined && !is('movement_paths', m.path)) errs.push(`${q}.path: unknown ${m.path}`);
      if (m.wrist !== undefined && !is('wrist_movements', m.wrist)) errs.push(`${q}.wrist: unknown ${m.wrist}`);
      if (m.size !== undefined && !num(m.size, 0.02, 0.5)) errs.push(`${q}.size: not 0.02..0.5`);
      if (m.repeat !== undefined && !(Number.isInteger(m.repeat) && m.repeat >= 1 && m.repeat <= 6))
        errs.push(`${q}.repeat: not 1..6`);
      if (m.speed !== undefined && !is('movement_speeds', m.speed)) errs.push(`${q}.speed: unknown ${m.speed}`);
    }
    if (ph.face !== undefined) {
      if (!ph.face || typeof ph.face !== 'object') errs.push(`${p}.face: not an object`);
      else for (const [seg, v] of Object.entries(ph.face)) {
        if (!['brows', 'eyes', 'mouth'].includes(seg)) errs.push(`${p}.face.${seg}: unknown segment`);
        else if (!is(seg, v)) errs.push(`${p}.face.${seg}: unknown ${v}`);
      }
    }
    if (ph.head !== undefined && !is('head_movements', ph.head)) errs.push(`${p}.head: unknown ${ph.head}`);
    if (ph.hold !== undefined && !num(ph.hold, 0, 2)) errs.push(`${p}.hold: not 0..2`);
  });
  return errs;
}

const signs = lexicon.signs || [];
const letters = signs.filter((s) => s.kind === 'letter');
const proper = signs.filter((s) => s.kind === 'sign');
const byGloss = Object.fromEntries(signs.map((s) => [s.gloss, s]));
const phasesOf = (s) => (s.description && s.description.phases) || [];
const moves = (s) => phasesOf(s).some((p) => p.movement);

// --- the inventory ---------------------------------------------------------
test('phon.c parses into every set that phon.h declares', () => {
  assert.ok(nsets >= 19, `phon.h sets: ${nsets}`);
  assert.equal(phonSets.length, nsets);
  for (const s of phonSets) assert.ok(s.ids.length > 0, s.name);
  assert.deepEqual(phon.finger_states,
    ['straight', 'straight_horizontal', 'bent', 'half_bent', 'pressed', 'double_bent', 'double_hooked']);
});

test('the inventory has every set of phon.c, with the same ids in the same order', () => {
  assert.equal(typeof inventory.about, 'string');
  assert.deepEqual(Object.keys(inventory.sets), phonSets.map((s) => s.name));
  for (const s of phonSets) assert.deepEqual(ids(s.name), s.ids, `set ${s.name}`);
});

test('every member has a Ukrainian and an English label', () => {
  for (const [name, members] of Object.entries(inventory.sets))
    for (const m of members) {
      assert.ok(typeof m.uk === 'string' && m.uk.trim() && CYRILLIC.test(m.uk), `${name}.${m.id}.uk: ${m.uk}`);
      assert.ok(typeof m.en === 'string' && m.en.trim(), `${name}.${m.id}.en`);
    }
});

test('the paper\'s labels are the Ukrainian terms', () => {
  const uk = (set, id) => inventory.sets[set].find((m) => m.id === id).uk;
  assert.equal(uk('finger_states', 'straight_horizontal'), 'випрямлений в горизонтальному положенні');
  assert.equal(uk('finger_states', 'pressed'), 'притиснутий до долоні чи інших пальців');
  assert.equal(uk('palm_orientations', 'self'), 'до себе');
  assert.equal(uk('location_levels', 'above_head'), 'над маківкою');
  assert.equal(uk('movement_directions', 'alternate_up_down'), 'по черзі угору й униз');
  assert.equal(uk('movement_speeds', 'slow'), 'повільно (плавно)');
  assert.equal(uk('movement_paths', 'stepped'), 'східчасто');
});

test('finger-state angles lie within reference/anatomy.md', () => {
  for (const st of inventory.sets.finger_states) {
    assert.ok(Array.isArray(st.angles) && st.angles.length === 3, `${st.id}: [MCP, PIP, DIP]`);
    st.angles.forEach((a, j) => {
      assert.ok(num(a, ...JOINT_RANGES[j]), `${st.id} joint ${j}: ${a} outside the joint's range`);
      const [lo, hi] = STATE_RANGES[st.id][j];
      assert.ok(a >= lo && a <= hi, `${st.id} joint ${j}: ${a} outside ${lo}..${hi}`);
    });
  }
});

test('two-handed relations and movements say so', () => {
  for (const set of ['palm_relations', 'finger_relations'])
    for (const m of inventory.sets[set]) assert.equal(m.hands, 2, `${set}.${m.id}`);
  assert.deepEqual([...twoHandedMoves].sort(),
    ['alternate_up_down', 'apart_horizontal', 'apart_vertical', 'together_horizontal', 'together_vertical']);
  for (const set of ['palm_orientations', 'finger_directions'])
    for (const m of inventory.sets[set]) assert.equal(m.hands, undefined, `${set}.${m.id}`);
});

test('paths and directions state their conventions', () => {
  const en = (set, id) => inventory.sets[set].find((m) => m.id === id).en;
  assert.match(en('movement_paths', 'circle_cw'), /clockwise.*viewer/);
  assert.match(en('movement_paths', 'circle_ccw'), /counter-clockwise.*viewer/);
  for (const p of inventory.sets.movement_paths) assert.ok(p.en.length > 12, `path ${p.id}: ${p.en}`);
  assert.match(en('movement_directions', 'left'), /signer/);
  assert.match(en('movement_directions', 'away'), /viewer/);
});

test('handshapes: the twelve HamNoSys base forms and valid definitions', () => {
  const hs = inventory.handshapes;
  assert.ok(Array.isArray(hs));
  assert.equal(handshapeIds.size, hs.length, 'handshape ids unique');
  for (const id of BASE) {
    const h = hs.find((x) => x.id === id);
    assert.ok(h, `base form ${id}`);
    assert.equal(h.hamnosys, true, `${id} is a HamNoSys base form`);
  }
  for (const h of hs) {
    assert.equal(typeof h.hamnosys, 'boolean', h.id);
    assert.ok(CYRILLIC.test(h.uk || ''), `${h.id}.uk`);
    assert.ok((h.en || '').trim(), `${h.id}.en`);
    assert.deepEqual(Object.keys(h.fingers || {}).sort(), [...HAND_FINGERS].sort(), `${h.id}: all four fingers`);
    for (const f of HAND_FINGERS) assert.ok(phon.finger_states.includes(h.fingers[f]), `${h.id}.${f}: ${h.fingers[f]}`);
    assert.ok(phon.mutual_positions.includes(h.mutual), `${h.id}.mutual: ${h.mutual}`);
    assert.ok(phon.thumb_positions.includes(h.thumb), `${h.id}.thumb: ${h.thumb}`);
    if (h.id.startsWith('letter_'))
      assert.ok(TRANSLIT.some((t) => h.id === `letter_${t}` || h.id.startsWith(`letter_${t}_`)), `${h.id}: transliteration`);
  }
  const f = Object.fromEntries(hs.map((h) => [h.id, h]));
  assert.ok(HAND_FINGERS.every((x) => f.fist.fingers[x] === 'pressed'));
  assert.ok(HAND_FINGERS.every((x) => f.flat.fingers[x] === 'straight') && f.flat.mutual === 'together');
  assert.equal(f.v.mutual, 'spread');
  assert.equal(f.index_middle.mutual, 'together');
  assert.equal(f.pinch.thumb, 'touch_index');
  assert.equal(f.all_pinch.mutual, 'pads');
});

// --- the lexicon ------------------------------------------------------------
const shapeOf = (s) => {
  const hs = phasesOf(s)[0].dominant.handshape;
  return typeof hs === 'string' ? inventory.handshapes.find((h) => h.id === hs) : hs;
};

test('the 33 letters, in alphabet order, unverified, with sources and confidence', () => {
  assert.deepEqual(letters.map((s) => s.gloss), ALPHABET);
  for (const s of letters) {
    assert.equal(s.verified, false, s.gloss);
    assert.deepEqual(s.words, [s.gloss.toLowerCase()], s.gloss);
    assert.match(s.provenance, /sources? [A-D]|no source/i, `${s.gloss}: sources`);
    assert.match(s.provenance, /confidence (high|med|low)/i, `${s.gloss}: confidence`);
    assert.match(s.provenance, /not verified/, s.gloss);
    assert.equal(s.description.hands ?? 1, 1, s.gloss);
    for (const p of phasesOf(s)) {
      // In front of the shoulder (dactyl.md), but the letters that point
      // down at the chest, where the elbow can stay down and bent; their
      // provenance says so.
      const down = p.dominant.fingers === 'down';
      assert.deepEqual(p.dominant.location, { level: down ? 'chest' : 'neck_shoulders', side: 'right', contact: false }, s.gloss);
      if (down) assert.match(s.provenance, /formed at the chest/, `${s.gloss}: says why it is at the chest`);
      assert.ok(num(p.dominant.distance, 0.2, 0.4), `${s.gloss}: distance`);
    }
  }
});

test('letter orientations and shapes follow reference/dactyl.md', () => {
  const d = (g) => phasesOf(byGloss[g])[0].dominant;
  for (const g of ['Г', 'Л', 'М', 'П', 'Т']) assert.equal(d(g).fingers, 'down', `${g} points down`);
  for (const g of ['Л', 'М', 'П', 'Т']) assert.equal(d(g).palm, 'self', `${g}: back to the viewer`);
  for (const g of ['Е', 'Ж', 'С', 'Ф', 'Ч', 'Є']) assert.equal(d(g).palm, 'left', `${g} side-on`);
  for (const g of ['Б', 'В', 'Д', 'Н', 'О', 'Р', 'У', 'Х', 'Ш', 'Ю', 'Я']) {
    assert.equal(d(g).palm, 'away', `${g} palm to the viewer`);
    assert.equal(d(g).fingers, 'up', `${g} fingers up`);
  }
  const sh = (g) => shapeOf(byGloss[g]);
  assert.equal(sh('А').thumb, 'side');
  assert.ok(HAND_FINGERS.every((x) => sh('А').fingers[x] === 'pressed'));
  assert.equal(sh('Б').fingers.index, 'straight');
  assert.equal(sh('Б').thumb, 'holds');
  assert.equal(sh('Г').thumb, 'out');
  assert.equal(sh('Г').fingers.index, 'straight');
  assert.ok(HAND_FINGERS.every((x) => sh('Е').fingers[x] === 'half_bent') && sh('Е').mutual === 'pads');
  assert.equal(sh('Н').thumb, 'touch_ring');
  assert.deepEqual([sh('Н').fingers.index, sh('Н').fingers.middle, sh('Н').fingers.little], ['straight', 'straight', 'straight']);
  assert.equal(sh('О').thumb, 'touch_index');
  assert.deepEqual([sh('О').fingers.middle, sh('О').fingers.ring, sh('О').fingers.little], ['straight', 'straight', 'straight']);
  assert.equal(sh('Р').thumb, 'touch_middle');
  assert.equal(sh('Я').mutual, 'stacked');
  assert.equal(phasesOf(byGloss['В'])[0].dominant.handshape, 'flat');
  assert.equal(phasesOf(byGloss['С'])[0].dominant.handshape, 'c');
  // И = the RSL Ы shape (index and little), І = the RSL И shape (ring and little)
  assert.deepEqual(HAND_FINGERS.map((x) => sh('И').fingers[x]), ['straight', 'pressed', 'pressed', 'straight']);
  assert.deepEqual(HAND_FINGERS.map((x) => sh('І').fingers[x]), ['pressed', 'pressed', 'straight', 'straight']);
  for (const g of ['И', 'І']) assert.match(byGloss[g].provenance, /mapping chosen.*easy to swap/, g);
});

test('Ш states the conflict between the sources', () => {
  const p = byGloss['Ш'].provenance;
  assert.match(p, /conflict/i);
  assert.match(p, /sources A, B/);
  assert.match(p, /source D/);
  assert.match(p, /verify/);
});

test('the moving letters move', () => {
  for (const g of ['Д', 'З', 'Й', 'К', 'Ц', 'Щ', 'Ґ', 'Ї', 'Ь']) assert.ok(moves(byGloss[g]), `${g} has a movement`);
  for (const g of ['Ц', 'Щ']) assert.equal(phasesOf(byGloss[g])[0].movement.direction, 'down', g);
  for (const g of ['Й', 'Ь']) assert.equal(phasesOf(byGloss[g])[0].movement.wrist, 'twist', g);
  for (const g of ['А', 'Б', 'В', 'О', 'Ш', 'Я']) assert.ok(!moves(byGloss[g]), `${g} is still`);
});

test('at least 50 signs proper, every entry unverified with a provenance', () => {
  assert.ok(proper.length >= 50, `signs: ${proper.length}`);
  for (const s of signs) {
    assert.ok(['letter', 'sign'].includes(s.kind), `${s.gloss}: kind ${s.kind}`);
    assert.equal(s.verified, false, s.gloss);
    assert.ok(typeof s.provenance === 'string' && s.provenance.length > 30, `${s.gloss}: provenance`);
    assert.ok(CYRILLIC.test(s.gloss) || /^\d+$/.test(s.gloss), `${s.gloss}: gloss`);
  }
});

test('every description follows NOTATION.md and uses only inventory ids', () => {
  for (const s of signs) assert.deepEqual(validate(s.description), [], s.gloss);
});

test('glosses are unique across lexicon.json and signs.json', () => {
  const all = [...signs, ...demos.signs].map((s) => s.gloss);
  const dup = all.filter((g, i) => all.indexOf(g) !== i);
  assert.deepEqual(dup, []);
  for (const g of ['ПОМАХ', 'ТАК', 'НІ']) assert.ok(!byGloss[g], `${g} belongs to the demonstrations`);
});

test('words are lower-case search keys', () => {
  for (const s of signs) {
    assert.ok(Array.isArray(s.words) && s.words.length > 0, `${s.gloss}: words`);
    assert.equal(new Set(s.words).size, s.words.length, `${s.gloss}: duplicate words`);
    for (const w of s.words) {
      assert.equal(typeof w, 'string');
      assert.ok(w.length > 0 && w === w.trim(), `${s.gloss}: "${w}"`);
      assert.equal(w, w.toLocaleLowerCase('uk'), `${s.gloss}: "${w}" not lower case`);
      assert.ok(!/[\u2019\u02BC\u02BB`]/.test(w), `${s.gloss}: "${w}": the apostrophe is U+0027`);
    }
    assert.ok(!/[\u2019\u02BC]/.test(s.gloss), `${s.gloss}: the apostrophe is U+0027`);
  }
});

test('the dictionary covers the basic vocabulary', () => {
  const words = new Set(proper.flatMap((s) => s.words));
  const need = ['я', 'ти', 'він', 'вона', 'ми', 'ви', 'вони', 'мій', 'моє', 'привіт', 'дякую', 'будь ласка',
    'вибачте', 'до побачення', 'добрий день', 'хто', 'що', 'де', 'коли', 'чому', 'як', 'скільки', 'мама', 'тато',
    "сім'я", 'брат', 'сестра', 'дитина', 'син', 'донька', 'бабуся', 'дідусь', 'знати', 'не знати', 'хотіти', 'могти',
    'любити', 'робити', 'їсти', 'пити', 'спати', 'працювати', 'вчитися', 'говорити', 'бачити', 'допомагати', 'йти',
    'дім', 'вода', 'їжа', 'школа', 'робота', 'друг', 'книга', 'день', 'ніч', 'час', 'гроші', 'лікар'];
  for (const w of need) assert.ok(words.has(w), `no sign for "${w}"`);
  const numbers = ['ОДИН', 'ДВА', 'ТРИ', 'ЧОТИРИ', "П'ЯТЬ", 'ШІСТЬ', 'СІМ', 'ВІСІМ', "ДЕВ'ЯТЬ", 'ДЕСЯТЬ'];
  numbers.forEach((g, i) => {
    assert.ok(byGloss[g], g);
    assert.ok(byGloss[g].words.includes(String(i + 1)), `${g}: "${i + 1}"`);
  });
});

test('the signs use the notation\'s range', () => {
  const phases = proper.flatMap(phasesOf);
  const mv = phases.map((p) => p.movement).filter(Boolean);
  const two = proper.filter((s) => s.description.hands === 2);
  assert.ok(two.length >= 10, `two-handed: ${two.length}`);
  assert.ok(two.some((s) => phasesOf(s).some((p) => p.relation)), 'a palm relation');
  assert.ok(two.some((s) => phasesOf(s).some((p) => p.other)), 'an explicit other hand');
  assert.ok(mv.some((m) => twoHandedMoves.has(m.direction)), 'a two-handed movement');
  for (const sp of ['slow', 'fast', 'intermittent']) assert.ok(mv.some((m) => m.speed === sp), `speed ${sp}`);
  for (const pre of ['circle', 'semicircle', 'wave', 'stepped'])
    assert.ok(mv.some((m) => (m.path || '').startsWith(pre)), `a ${pre} path`);
  assert.ok(mv.some((m) => m.repeat > 1), 'repetition');
  assert.ok(mv.some((m) => m.wrist), 'a wrist movement');
  assert.ok(phases.some((p) => p.dominant.location.contact), 'a contact');
  assert.ok(phases.some((p) => typeof p.dominant.handshape === 'object'), 'an explicit handshape');
  const faces = phases.map((p) => p.face || {});
  assert.ok(faces.some((f) => f.brows === 'raised') && faces.some((f) => f.brows === 'frown'), 'brows');
  assert.ok(faces.some((f) => f.mouth === 'smile'), 'smile');
  for (const h of ['nod', 'shake']) assert.ok(phases.some((p) => p.head === h), `head ${h}`);
  for (const g of ['ХТО', 'ЩО', 'ДЕ', 'КОЛИ', 'ЧОМУ', 'ЯК', 'СКІЛЬКИ'])
    assert.ok(phasesOf(byGloss[g]).some((p) => p.face && p.face.brows === 'raised'), `${g}: brows raised`);
  assert.ok(phasesOf(byGloss['НЕ ЗНАТИ']).some((p) => p.face && p.face.brows === 'frown'), 'НЕ ЗНАТИ frowns');
});

test('the validator refuses what NOTATION.md refuses', () => {
  const ok = {
    hands: 1, phases: [{ dominant: { handshape: 'flat', palm: 'away', fingers: 'up',
      location: { level: 'chest', side: 'right', contact: false }, distance: 0.3 } }],
  };
  assert.deepEqual(validate(ok), []);
  const bad = (edit, re) => {
    const d = structuredClone(ok);
    edit(d, d.phases[0], d.phases[0].dominant);
    const errs = validate(d);
    assert.ok(errs.some((e) => re.test(e)), `expected ${re}, got ${JSON.stringify(errs)}`);
  };
  bad((d, p, h) => { h.handshape = 'claw'; }, /handshape/);
  bad((d, p, h) => { h.handshape = { fingers: { index: 'curly' } }; }, /fingers\.index/);
  bad((d, p, h) => { h.palm = 'up'; }, /parallel/);
  bad((d, p, h) => { h.palm = 'down'; }, /parallel/);
  bad((d, p, h) => { h.fingers = 'sideways'; }, /fingers/);
  bad((d, p, h) => { h.location.level = 'knee'; }, /level/);
  bad((d, p, h) => { h.location.side = 'middle'; }, /side/);
  bad((d, p, h) => { delete h.location.contact; }, /contact/);
  bad((d, p, h) => { h.location.contact = true; }, /distance/);
  bad((d, p, h) => { delete h.distance; h.location = { level: 'above_head', side: 'centre', contact: true }; }, /above the head/);
  bad((d, p) => { p.relation = 'facing_touching'; }, /relation: in a one-handed/);
  bad((d, p) => { p.finger_relation = 'towards_horizontal_apart'; }, /finger_relation: in a one-handed/);
  bad((d, p) => { p.movement = { direction: 'together_horizontal' }; }, /two-handed/);
  bad((d, p) => { p.movement = { direction: 'up', path: 'curve' }; }, /exactly one/);
  bad((d, p) => { p.movement = { path: 'spiral' }; }, /path/);
  bad((d, p) => { p.movement = { direction: 'up', size: 2 }; }, /size/);
  bad((d, p) => { p.movement = { direction: 'up', repeat: 9 }; }, /repeat/);
  bad((d, p) => { p.movement = { direction: 'up', speed: 'quick' }; }, /speed/);
  bad((d, p) => { p.movement = { wrist: 'flick' }; }, /wrist/);
  bad((d, p) => { p.face = { brows: 'up' }; }, /brows/);
  bad((d, p) => { p.face = { nose: 'wrinkle' }; }, /segment/);
  bad((d, p) => { p.head = 'spin'; }, /head/);
  bad((d, p) => { p.hold = 5; }, /hold/);
  bad((d, p, h) => { h.distance = 0.9; }, /distance/);
  bad((d, p) => { p.other = structuredClone(p.dominant); }, /other: in a one-handed/);
  bad((d) => { d.symmetry = 'mirror'; }, /symmetry/);
  bad((d) => { d.hands = 3; }, /hands/);
  bad((d) => { d.phases = []; }, /phases/);
  bad((d, p) => { delete p.dominant; }, /dominant: missing/);
  bad((d, p) => { p.tempo = 1; }, /unknown field/);
  bad((d, p) => { d.hands = 2; p.relation = 'facing_touching'; }, /contradicts the relation/);
});

// --- phrases, provenance in Ukrainian, wording -------------------------------
const phrases = JSON.parse(read('schema/seed/phrases.json')).signs;
const everyEntry = [...signs, ...phrases, ...demos.signs];

test('phrases: entries of several words in the notation, unverified, with provenance', () => {
  assert.ok(phrases.length >= 4, `phrases: ${phrases.length}`);
  for (const s of phrases) {
    assert.equal(s.kind, 'sign', s.gloss);
    assert.equal(s.verified, false, s.gloss);
    assert.ok(s.words.some((w) => w.includes(' ')), `${s.gloss}: a phrase of several words`);
    for (const w of s.words) assert.equal(w, w.toLocaleLowerCase('uk'), `${s.gloss}: "${w}"`);
    assert.deepEqual(validate(s.description), [], s.gloss);
    assert.match(s.provenance, /not verified/, s.gloss);
  }
  const all = everyEntry.map((s) => s.gloss);
  assert.deepEqual(all.filter((g, i) => all.indexOf(g) !== i), [], 'glosses unique across the seed files');
});

test('every entry has its provenance in English and in Ukrainian', () => {
  // The share of a text's letters that are Cyrillic: glosses and quoted
  // letters aside, English prose has few, Ukrainian prose most.
  const cyrillic = (t) => { const l = t.match(/\p{L}/gu); return l.filter((c) => CYRILLIC.test(c)).length / l.length; };
  for (const s of everyEntry) {
    assert.ok(typeof s.provenance === 'string' && cyrillic(s.provenance) < 0.2, `${s.gloss}: provenance in English`);
    assert.ok(typeof s.provenance_uk === 'string' && s.provenance_uk.length > 30, `${s.gloss}: provenance_uk`);
    assert.ok(cyrillic(s.provenance_uk) > 0.8, `${s.gloss}: provenance_uk in Ukrainian`);
  }
  for (const s of signs.filter((x) => /not verified/.test(x.provenance)))
    assert.match(s.provenance_uk, /не перевірено/, s.gloss);
});

test('one word, one sign: the demonstrations share no word with the dictionary', () => {
  const fold = (w) => w.toLocaleLowerCase('uk');
  const keys = (s) => [s.gloss, ...s.words].map(fold);
  const dictionary = new Set([...signs, ...phrases].filter((s) => s.kind !== 'letter').flatMap(keys));
  for (const d of demos.signs) for (const w of keys(d)) assert.ok(!dictionary.has(w), `${d.gloss}: "${w}"`);
  const owner = new Map();
  // я їм (I eat) and їм (to them) are two words spelt alike.
  const homonyms = new Set(['їм']);
  for (const s of [...signs, ...phrases].filter((x) => x.kind !== 'letter'))
    for (const w of keys(s)) {
      if (!homonyms.has(w)) assert.ok(!owner.has(w) || owner.get(w) === s.gloss, `"${w}": ${owner.get(w)} and ${s.gloss}`);
      owner.set(w, s.gloss);
    }
});

test('the inventory says up one way and names no source codes', () => {
  for (const [name, members] of Object.entries(inventory.sets))
    for (const m of members) {
      assert.ok(!/(?<!\p{L})(вверх|догори|донизу)(?!\p{L})/u.test(m.uk), `${name}.${m.id}: ${m.uk}`);
    }
  for (const h of inventory.handshapes) {
    assert.ok(!/джерела|source [A-D]\b/u.test(`${h.uk} ${h.en}`), `${h.id}: ${h.uk} / ${h.en}`);
    assert.ok(!/(?<!\p{L})(вверх|догори|донизу)(?!\p{L})/u.test(h.uk), `${h.id}: ${h.uk}`);
  }
});
