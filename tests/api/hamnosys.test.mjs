// HamNoSys and SiGML over the API: POST /api/v1/synthesize and /signs with
// {"hamnosys"} or {"sigml"}, POST /api/v1/sequence with a SiGML document,
// GET /api/v1/signs/{id} with its HamNoSys and /signs/{id}.sigml, and
// `zhestd sign import FILE.sigml`, against a real zhestd with a fresh
// database.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import { writeFileSync } from 'node:fs';
import path from 'node:path';
import { startServer, zhestd, repoRoot } from './lib.mjs';

let srv;
let token;

// The symbols by name, as the HamNoSys 4 font's code points (the shared
// reference list, tests/hamnosys/symbols.tsv).
const code = {
  hamfist: 0xE000, hamflathand: 0xE001, hamfinger2: 0xE002, hamextfingeru: 0xE020, hamextfingero: 0xE029,
  hamextfingerur: 0xE021, hampalmu: 0xE038, hampalmd: 0xE03C, hampalml: 0xE03E, hamchest: 0xE052,
  hamnose: 0xE045, hamtouch: 0xE0D1, hammoveo: 0xE089, hammoved: 0xE084, hamsmallmod: 0xE0C6,
  hamrepeatfromstart: 0xE0D8, hamcirclei: 0xE093, hamseqbegin: 0xE0E0, hamlrat: 0xE059,
  hamshoulders: 0xE051, hamcircleo: 0xE092, hamclockl: 0xE0B2, hammoveol: 0xE088, hammover: 0xE082, hammoveu: 0xE080,
  hamarcu: 0xE0BA, hamarcl: 0xE0B9, hamcircleu: 0xE095, hamellipsev: 0xE0C2,
};
const ham = (...names) => String.fromCodePoint(...names.map((n) => code[n]));
const sign = (gloss, manual, nonmanual = '') =>
  `<hns_sign gloss="${gloss}">${nonmanual ? `<hamnosys_nonmanual>${nonmanual}</hamnosys_nonmanual>` : ''}` +
  `<hamnosys_manual>${manual.map((n) => `<${n}/>`).join('')}</hamnosys_manual></hns_sign>`;

const call = async (method, p, { body, auth } = {}) => {
  const headers = { 'content-type': 'application/json' };
  if (auth) headers.authorization = `Bearer ${auth}`;
  const res = await fetch(srv.url + p, { method, headers, body: body && JSON.stringify(body) });
  const text = await res.text();
  const json = (res.headers.get('content-type') || '').includes('json');
  return { status: res.status, headers: res.headers, body: json && text ? JSON.parse(text) : text };
};

before(async () => {
  // one worker and one job a client: a request the cache cannot answer while another is being built
  // is refused (503) at once, which shows whether a SiGML sentence was answered from the cache
  srv = await startServer({ args: ['--workers', '1', '--max-jobs-per-ip', '1'] });
  token = execFileSync(zhestd, ['token', 'create', 'hamnosys-test', '--db', path.join(srv.tmp, 'zhest.db'),
    '--schema', path.join(repoRoot, 'schema')], { encoding: 'utf8' }).trim();
});
after(async () => { await srv.stop(); });

test('synthesize takes HamNoSys and says what it read', async () => {
  // flat hand, fingers up, palm away (the glyph seen from above), chest touched; away, small, twice
  const r = await call('POST', '/api/v1/synthesize', {
    body: { hamnosys: ham('hamflathand', 'hamextfingeru', 'hampalmu', 'hamchest', 'hamtouch', 'hammoveo',
      'hamsmallmod', 'hamrepeatfromstart') },
  });
  assert.equal(r.status, 200);
  assert.ok(r.body.frames.length > 10);
  const p = r.body.description.phases[0];
  assert.equal(p.dominant.handshape, 'flat');
  assert.equal(p.dominant.fingers, 'up');
  assert.equal(p.dominant.palm, 'away');
  assert.deepEqual(p.dominant.location, { level: 'chest', side: 'centre', contact: true });
  assert.equal(p.movement.direction, 'away');
  assert.equal(p.movement.repeat, 2);
  assert.deepEqual(r.body.approximations, []);
});

test('synthesize lists each approximated symbol by position', async () => {
  const r = await call('POST', '/api/v1/synthesize', {
    body: { hamnosys: ham('hamfinger2', 'hamextfingerur', 'hampalml', 'hamnose') },
  });
  assert.equal(r.status, 200);
  assert.deepEqual(r.body.approximations.map((a) => [a.position, a.symbol]),
    [[1, 'hamextfingerur'], [3, 'hamnose']]);
  assert.equal(r.body.description.phases[0].dominant.fingers, 'up');
});

test('a string it cannot read is a 400 naming the position and the symbol', async () => {
  let r = await call('POST', '/api/v1/synthesize', { body: { hamnosys: ham('hamflathand', 'hampalmu', 'hamextfingeru') } });
  assert.equal(r.status, 400);
  assert.equal(r.body.error.field, 'hamnosys');
  assert.match(r.body.error.message, /symbol 1 \(hampalmu\)/);
  r = await call('POST', '/api/v1/synthesize', {
    body: { hamnosys: ham('hamflathand', 'hamextfingero', 'hampalmd', 'hamchest', 'hamseqbegin', 'hammoved') },
  });
  assert.equal(r.status, 400);
  assert.match(r.body.error.message, /symbol 4 \(hamseqbegin\).*not closed/);
  r = await call('POST', '/api/v1/synthesize', { body: { hamnosys: `${ham('hamflathand')}\u{E0FF}` } });
  assert.equal(r.status, 400);
  assert.match(r.body.error.message, /symbol 1 \(U\+E0FF\)/);
  r = await call('POST', '/api/v1/synthesize', { body: { hamnosys: ham('hamflathand'), description: {} } });
  assert.equal(r.status, 400);
  r = await call('POST', '/api/v1/synthesize', { body: { hamnosys: 12 } });
  assert.equal(r.status, 400);
  assert.equal(r.body.error.field, 'hamnosys');
});

test('synthesize takes SiGML with its non-manual tier', async () => {
  const sigml = `<sigml>${sign('ТАК', ['hamfist', 'hamextfingero', 'hampalmd', 'hamchest', 'hammoved'],
    '<hnm_eyebrows tag="RB"/><hnm_head tag="NO"/><hnm_mouthpicture picture="tak"/>')}</sigml>`;
  const r = await call('POST', '/api/v1/synthesize', { body: { sigml } });
  assert.equal(r.status, 200);
  const p = r.body.description.phases[0];
  assert.equal(p.dominant.handshape, 'fist');
  assert.equal(p.face.brows, 'raised');
  assert.equal(p.head, 'nod');
  assert.deepEqual(r.body.approximations.map((a) => a.symbol), ['hnm_mouthpicture']);
  const bad = await call('POST', '/api/v1/synthesize', { body: { sigml: '<sigml><hns_sign>\n<hamnosys_manual><hamfoo/>' } });
  assert.equal(bad.status, 400);
  assert.equal(bad.body.error.field, 'sigml');
  assert.match(bad.body.error.message, /line 2.*hamfoo/);
});

test('a circle starts where its clock position says, an arc travels any level way, a straight movement may leave the frontal plane', async () => {
  // a circle about the axis away from the body, starting at its point on the signer's left: the
  // hand sets off from its key state, half a lap later it is a diameter (0.1 m) to the right
  const r = await call('POST', '/api/v1/synthesize', {
    body: { hamnosys: ham('hamflathand', 'hamextfingero', 'hampalmd', 'hamchest', 'hamcircleo', 'hamclockl') },
  });
  assert.equal(r.status, 200);
  assert.deepEqual(r.body.description.phases[0].movement, { path: 'circle_ccw', start: 'left' });
  assert.deepEqual(r.body.approximations, []);
  const d = await call('POST', '/api/v1/synthesize', {
    body: { hamnosys: ham('hamflathand', 'hamextfingero', 'hampalmd', 'hamchest', 'hammoveol') },
  });
  assert.equal(d.body.description.phases[0].movement.direction, 'away_left');
  assert.deepEqual(d.body.approximations, []);
  const circle = (start) => ({ hands: 1, phases: [{ dominant: { handshape: 'flat', palm: 'down', fingers: 'away',
    location: { level: 'chest', side: 'right', contact: false } }, movement: { path: 'circle_cw', start } }] });
  const bad = await call('POST', '/api/v1/synthesize', { body: { description: circle('away') } });
  assert.equal(bad.status, 400);
  assert.equal(bad.body.error.field, 'description.phases[0].movement.start');
  const straight = circle('left');
  straight.phases[0].movement = { direction: 'up', start: 'left' };
  const onLine = await call('POST', '/api/v1/synthesize', { body: { description: straight } });
  assert.equal(onLine.status, 400);
  assert.equal(onLine.body.error.field, 'description.phases[0].movement.start');
  assert.equal((await call('POST', '/api/v1/synthesize', { body: { description: circle('down_left') } })).status, 200);
  // an arc after a movement to the signer's right travels right; a bulge that goes the way it
  // travels has no native path
  const arc = await call('POST', '/api/v1/synthesize', {
    body: { hamnosys: ham('hamflathand', 'hamextfingero', 'hampalmd', 'hamchest', 'hammover', 'hamarcu') },
  });
  assert.deepEqual(arc.body.description.phases[0].movement, { path: 'semicircle_up', travel: 'right' });
  assert.deepEqual(arc.body.approximations, []);
  const upArc = await call('POST', '/api/v1/synthesize', {
    body: { hamnosys: ham('hamflathand', 'hamextfingero', 'hampalmd', 'hamchest', 'hammoveu', 'hamarcu') },
  });
  assert.deepEqual(upArc.body.approximations.map((a) => a.symbol), ['hammoveu']);
  const wrongWay = circle('left');
  wrongWay.phases[0].movement = { path: 'semicircle_up', travel: 'up' };
  const refused = await call('POST', '/api/v1/synthesize', { body: { description: wrongWay } });
  assert.equal(refused.status, 400);
  assert.equal(refused.body.error.field, 'description.phases[0].movement.travel');
  // an arc that bulges sideways, travelling away: hamarcl after hammoveo, and back in HamNoSys
  const side = await call('POST', '/api/v1/synthesize', {
    body: { hamnosys: ham('hamflathand', 'hamextfingero', 'hampalmd', 'hamchest', 'hammoveo', 'hamarcl') },
  });
  assert.equal(side.status, 200, JSON.stringify(side.body));
  assert.deepEqual(side.body.description.phases[0].movement, { path: 'semicircle_left', travel: 'away' });
  assert.deepEqual(side.body.approximations, []);
  // an ellipse: a horizontal circle whose long axis goes away from the body (hamellipsev seen from above)
  const oval = await call('POST', '/api/v1/synthesize', {
    body: { hamnosys: ham('hamflathand', 'hamextfingero', 'hampalmd', 'hamchest', 'hamcircleu', 'hamellipsev') },
  });
  assert.equal(oval.status, 200, JSON.stringify(oval.body));
  assert.deepEqual(oval.body.description.phases[0].movement, { path: 'circle_horizontal_ccw', ellipse: 'away' });
  assert.deepEqual(oval.body.approximations, []);
  const flat = circle('left');
  flat.phases[0].movement = { path: 'circle_cw', ellipse: 'away' }; // not in the frontal plane
  const offPlane = await call('POST', '/api/v1/synthesize', { body: { description: flat } });
  assert.equal(offPlane.status, 400);
  assert.equal(offPlane.body.error.field, 'description.phases[0].movement.ellipse');
  const sideways = circle('left');
  sideways.phases[0].movement = { path: 'semicircle_left', travel: 'right' };
  const along = await call('POST', '/api/v1/synthesize', { body: { description: sideways } });
  assert.equal(along.status, 400);
  assert.equal(along.body.error.field, 'description.phases[0].movement.travel');
});

test('a SiGML document of several signs is a sentence, each sign with what it became', async () => {
  // ОДИН: index finger up, palm left, at the chest; КОЛО: flat hand, fingers away, palm down, a
  // circle towards the body; ЗУБИ at the teeth, which the notation has only as the mouth's level
  const sigml = `<sigml>${sign('ОДИН', ['hamfinger2', 'hamextfingeru', 'hampalml', 'hamchest'])}` +
    `${sign('КОЛО', ['hamflathand', 'hamextfingero', 'hampalmd', 'hamchest', 'hamcirclei'])}` +
    `${sign('ЗУБИ', ['hamfinger2', 'hamextfingeru', 'hampalml', 'hamteeth', 'hamtouch'])}</sigml>`;
  const r = await call('POST', '/api/v1/sequence', { body: { sigml } });
  assert.equal(r.status, 200);
  const signs = r.body.segments.filter((s) => s.kind === 'sign');
  assert.deepEqual(signs.map((s) => s.gloss), ['ОДИН', 'КОЛО', 'ЗУБИ']);
  assert.deepEqual(signs.map((s) => s.word), [0, 1, 2]);
  assert.ok(signs.every((s) => s.sign === undefined), 'made from the notation: no stored sign id');
  assert.ok(signs[1].end - signs[1].start > signs[0].end - signs[0].start, 'the circle takes longer');
  assert.deepEqual(r.body.words.map((w) => [w.text, w.how]), [['ОДИН', 'sigml'], ['КОЛО', 'sigml'], ['ЗУБИ', 'sigml']]);
  assert.deepEqual(r.body.words[0].approximations, []);
  assert.deepEqual(r.body.words[1].approximations, []);
  assert.deepEqual(r.body.words[2].approximations.map((a) => [a.position, a.symbol]), [[3, 'hamteeth']]);

  // the cache: the same document is the same answer; another last sign, another answer
  const again = await call('POST', '/api/v1/sequence', { body: { sigml } });
  assert.equal(again.headers.get('content-location'), r.headers.get('content-location'));
  const other = await call('POST', '/api/v1/sequence', {
    body: { sigml: sigml.replace('hamteeth', 'hamchin') },
  });
  assert.equal(other.status, 200);
  assert.notEqual(other.headers.get('content-location'), r.headers.get('content-location'));
  assert.deepEqual(other.body.words[2].approximations, []);
});

test('a SiGML sentence differing only in spacing, attribute order and comments is answered from the cache', async () => {
  const signs = [sign('ОДИН', ['hamfinger2', 'hamextfingeru', 'hampalml', 'hamchest']),
    sign('КОЛО', ['hamflathand', 'hamextfingero', 'hampalmd', 'hamchest', 'hamcirclei'])];
  const sigml = `<sigml>${signs.join('')}</sigml>`;
  const first = await call('POST', '/api/v1/sequence', { body: { sigml } });
  assert.equal(first.status, 200);
  // the same signs as another editor writes them
  const same = `<?xml version="1.0" encoding="UTF-8"?>\n<!-- two signs -->\n<sigml>\n` +
    signs.map((s) => s.replace('<hns_sign gloss=', '<hns_sign\n    timing="1" gloss=').replace(/></g, '>\n  <')
      .replace('<hamnosys_manual>', '<hamnosys_manual> <!-- manual -->')).join('\n') + '\n</sigml>\n';
  const list = (await call('GET', '/api/v1/signs?limit=200')).body.signs.filter((s) => s.kind === 'sign');
  const busy = (salt) => fetch(`${srv.url}/api/v1/sequence?signs=` +
    `${Array.from({ length: 100 }, (_, i) => list[(i * 7 + salt) % list.length].id).join(',')}&transition=smooth`);
  const unseen = (n) => call('POST', '/api/v1/sequence', {
    body: { sigml: `<sigml>${sign(`НОВИЙ-${n}`, ['hamfist', 'hamextfingeru', 'hampalml', 'hamchest'])}</sigml>` },
  });
  // while a long sentence holds this client's one job: an unseen document is refused, the
  // reformatted one is answered (from the cache), and an unseen one is refused again after it
  // (so the long sentence was still being built); tried again if the window closed too soon
  let seen = null;
  for (let attempt = 0; attempt < 12 && !seen; attempt++) {
    const long = busy(attempt);
    let before;
    for (let i = 0; i < 100 && (before = await unseen(`${attempt}-${i}`)).status !== 503; i++)
      await new Promise((r) => setTimeout(r, 20));
    const again = await call('POST', '/api/v1/sequence', { body: { sigml: same } });
    const after = await unseen(`${attempt}-after`);
    if (before.status === 503 && after.status === 503) seen = again;
    await (await long).arrayBuffer();
  }
  assert.ok(seen, 'the long sentence never held the pool while the documents were sent');
  assert.equal(seen.status, 200, JSON.stringify(seen.body));
  assert.equal(seen.headers.get('content-location'), first.headers.get('content-location'));
  assert.deepEqual(seen.body, first.body);
});

test('a SiGML sentence that cannot be read names the sign and the symbol', async () => {
  const good = sign('ОДИН', ['hamfinger2', 'hamextfingeru', 'hampalml', 'hamchest']);
  const refused = async (sigml, re, extra = {}) => {
    const r = await call('POST', '/api/v1/sequence', { body: { sigml, ...extra } });
    assert.equal(r.status, 400, JSON.stringify(r.body));
    assert.equal(r.body.error.field, Object.keys(extra).length ? 'signs' : 'sigml');
    assert.match(r.body.error.message, re);
  };
  // the second sign has no finger direction before its palm: symbol 1 of sign 2
  await refused(`<sigml>${good}${sign('ДВА', ['hamflathand', 'hampalmd', 'hamchest'])}</sigml>`,
    /^sign 2 \(ДВА\): symbol 1 \(hampalmd\)/);
  // an element that is no HamNoSys symbol, in sign 3
  await refused(`<sigml>${good}${good}${sign('ТРИ', ['hamflathand', 'hamfoo'])}</sigml>`,
    /sign 3 \(ТРИ\): <hamfoo>/);
  await refused(`<sigml><hamgestural_sign gloss="X"/></sigml>`, /sign 1: <hamgestural_sign>/);
  await refused('<sigml>', /line 1/);
  await refused(`<sigml>${good}</sigml>`, /one of signs, text and sigml/, { text: 'так' });
  const num = await call('POST', '/api/v1/sequence', { body: { sigml: 5 } });
  assert.equal(num.status, 400);
  assert.equal(num.body.error.field, 'sigml');
});

test('a sign stored from SiGML keeps its notation and reads back in HamNoSys and SiGML', async () => {
  const sigml = `<sigml>${sign('ТЕСТ-Х', ['hamfinger2', 'hamextfingeru', 'hampalml', 'hamlrat', 'hamshoulders',
    'hammoved'], '<hnm_eyebrows tag="FU"/>')}</sigml>`;
  const r = await call('POST', '/api/v1/signs', {
    auth: token,
    body: { sigml, words: ['тест-х'], provenance: 'written by the HamNoSys API test' },
  });
  assert.equal(r.status, 201, JSON.stringify(r.body));
  assert.equal(r.body.gloss, 'ТЕСТ-Х');
  assert.equal(r.body.description.phases[0].dominant.handshape, 'index');
  assert.equal(r.body.hamnosys, ham('hamfinger2', 'hamextfingeru', 'hampalml', 'hamlrat', 'hamshoulders', 'hammoved'));
  assert.deepEqual(r.body.approximations, []);
  const x = await call('GET', `/api/v1/signs/${r.body.id}.sigml`);
  assert.equal(x.status, 200);
  assert.match(x.headers.get('content-type'), /xml/);
  assert.match(x.body, /<hns_sign gloss="ТЕСТ-Х">/);
  assert.match(x.body, /<hnm_eyebrows tag="FU"\/>/);
  assert.match(x.body, /<hamfinger2\/>\s*<hamextfingeru\/>\s*<hampalml\/>\s*<hamlrat\/>\s*<hamshoulders\/>\s*<hammoved\/>/);
  const h = await call('POST', '/api/v1/signs', {
    auth: token,
    body: { gloss: 'ТЕСТ-Г', hamnosys: ham('hamfist', 'hamextfingero', 'hampalmd', 'hamchest'), words: ['тест-г'],
      provenance: 'written by the HamNoSys API test' },
  });
  assert.equal(h.status, 201, JSON.stringify(h.body));
  assert.equal(h.body.description.phases[0].dominant.handshape, 'fist');
});

test('every seed sign with a description has its HamNoSys; hand-keyed ones have none', async () => {
  const list = await call('GET', '/api/v1/signs?limit=200');
  for (const s of list.body.signs) {
    const d = await call('GET', `/api/v1/signs/${s.id}`);
    if (d.body.description) assert.ok(d.body.hamnosys.length >= 4, `${s.gloss}: ${d.body.hamnosys}`);
    else assert.equal(d.body.hamnosys, null);
  }
  const posture = list.body.signs.find((s) => s.kind === 'posture');
  const x = await call('GET', `/api/v1/signs/${posture.id}.sigml`);
  assert.equal(x.status, 404);
  assert.equal((await call('GET', '/api/v1/signs/99999.sigml')).status, 404);
});

test('zhestd sign import FILE.sigml stores every sign with its provenance, or none', async () => {
  const db = path.join(srv.tmp, 'zhest.db'), schema = path.join(repoRoot, 'schema');
  const run = (name, xml, ...args) => {
    const file = path.join(srv.tmp, name);
    writeFileSync(file, xml);
    return spawnSync(zhestd, ['sign', 'import', file, ...args, '--db', db, '--schema', schema], { encoding: 'utf8' });
  };
  const two = `<sigml>${sign('ІМПОРТ-А', ['hamfinger2', 'hamextfingeru', 'hampalml', 'hamlrat', 'hamshoulders'])}` +
    `${sign('ІМПОРТ-Б', ['hamflathand', 'hamextfingero', 'hampalmd', 'hamnose', 'hamtouch'])}</sigml>`;
  const r = run('two.sigml', two, '--provenance', 'written by the test');
  assert.equal(r.status, 0, r.stderr);
  const lines = r.stdout.trim().split('\n').map((l) => l.split('\t'));
  assert.deepEqual(lines.map((l) => [l[1], l[2]]), [['ІМПОРТ-А', '0 approximated'], ['ІМПОРТ-Б', '1 approximated']]);
  const a = (await call('GET', `/api/v1/signs/${lines[0][0]}`)).body;
  assert.equal(a.gloss, 'ІМПОРТ-А');
  assert.deepEqual(a.words, ['імпорт-а']);
  assert.match(a.provenance, /^imported from SiGML: .*two\.sigml, sign 1 of 2 \(HamNoSys 4\)\. written by the test$/);
  const d = a.description.phases[0].dominant;
  assert.deepEqual([d.handshape, d.fingers, d.palm, d.location.level, d.location.side], ['index', 'up', 'left', 'neck_shoulders', 'right']);
  const b = (await call('GET', `/api/v1/signs/${lines[1][0]}`)).body;
  assert.match(b.provenance, /sign 2 of 2 \(HamNoSys 4\); approximated: hamnose \(location: /);
  const seq = await call('GET', `/api/v1/sequence?signs=${encodeURIComponent('імпорт-а')}`);
  assert.equal(seq.status, 200);
  assert.equal(seq.body.segments.find((s) => s.kind === 'sign').sign, Number(lines[0][0]));

  // refusals, each naming the sign; nothing of the document is stored
  const count = async () => {
    const r = await call('GET', '/api/v1/signs?limit=1');
    assert.equal(r.status, 200, JSON.stringify(r.body));
    return r.body.total;
  };
  const before = await count();
  const bad = run('bad.sigml', `<sigml>${sign('ІМПОРТ-В', ['hamfist', 'hamextfingeru', 'hampalml', 'hamchest'])}` +
    `${sign('ІМПОРТ-Г', ['hamfist', 'hampalml'])}</sigml>`);
  assert.equal(bad.status, 2);
  assert.match(bad.stderr, /bad\.sigml: sign 2 \(ІМПОРТ-Г\): symbol 1 \(hampalml\)/);
  const again = run('again.sigml', two);
  assert.equal(again.status, 2);
  assert.match(again.stderr, /sign 1 \(ІМПОРТ-А\): the dictionary has a sign for "імпорт-а" already/);
  const twice = run('twice.sigml', `<sigml>${sign('ІМПОРТ-Д', ['hamfist', 'hamextfingeru', 'hampalml', 'hamchest'])}` +
    `${sign('імпорт-д', ['hamfist', 'hamextfingeru', 'hampalml', 'hamchest'])}</sigml>`);
  assert.equal(twice.status, 2);
  assert.match(twice.stderr, /sign 2 \(імпорт-д\): the same gloss as a sign before it/);
  const noGloss = run('nogloss.sigml', '<sigml><hns_sign><hamnosys_manual><hamfist/><hamextfingeru/><hampalml/></hamnosys_manual></hns_sign></sigml>');
  assert.equal(noGloss.status, 2);
  assert.match(noGloss.stderr, /sign 1: no gloss/);
  const notXml = run('not.sigml', 'hello');
  assert.equal(notXml.status, 2);
  assert.match(notXml.stderr, /not\.sigml: line 1/);
  const withWord = run('w.sigml', two, '--word', 'x');
  assert.equal(withWord.status, 2);
  assert.match(withWord.stderr, /a SiGML file names its signs/);
  assert.equal(await count(), before);
});
