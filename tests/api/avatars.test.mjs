// Bring your own avatar: POST /api/v1/avatars (token; the body a GLB) and
// `zhestd avatar import` read a VRM 1.0 or VRM 0.x humanoid into an avatar
// in the conventions, which signs are then synthesised on. Fixtures: a VRM
// 0.x file written by tests/api/vrm0.mjs from the format's layout (facing
// -Z, in centimetres, byte weights, a sparse morph), and the default
// avatar's own model.glb (VRM 1.0) imported again. Bad files are refused
// with the field named, and leave the avatar list as it was.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import { writeFile } from 'node:fs/promises';
import path from 'node:path';

import { rawRequest, request, startServer, zhestd, repoRoot } from './lib.mjs';
import { createRequire } from 'node:module';

import { compressGlb, makeVrm0, naturalBones, pack, TEXTURED } from './vrm0.mjs';
import { parseGlb } from '../meaning/glb.mjs';
import { encodePng } from '../browser/png.mjs';
import { encodeGreyJpeg } from './jpeg.mjs';

const validator = createRequire(import.meta.url)('gltf-validator');

const schema = process.env.ZHEST_SCHEMA || path.join(repoRoot, 'schema');
let srv;
let token;

before(async () => {
  srv = await startServer();
  token = execFileSync(zhestd, ['token', 'create', 'avatars', '--db', path.join(srv.tmp, 'zhest.db'), '--schema', schema],
    { encoding: 'utf8' }).trim();
});
after(async () => { await srv?.stop(); });

const getJson = async (p) => {
  const r = await request(srv.url + p);
  assert.equal(r.status, 200, `${p}: ${r.body}`);
  return r.json();
};
const post = (body, name, auth = true) => request(`${srv.url}/api/v1/avatars${name ? `?name=${encodeURIComponent(name)}` : ''}`, {
  method: 'POST',
  headers: { 'content-type': 'model/gltf-binary', ...(auth ? { authorization: `Bearer ${token}` } : {}) },
  body,
});

// Rest positions (bone starts) by name from an avatar's skeleton JSON.
function restStarts(bones) {
  const out = {};
  const at = [];
  bones.forEach((b, i) => {
    at[i] = b.parent < 0 ? b.offset : b.offset.map((x, k) => x + at[b.parent][k]);
    out[b.name] = at[i];
  });
  return out;
}

// A GLB with its JSON changed by edit(json).
function editGlb(buf, edit) {
  const jlen = buf.readUInt32LE(12);
  const json = JSON.parse(buf.subarray(20, 20 + jlen).toString('utf8'));
  const blen = buf.readUInt32LE(20 + jlen);
  edit(json);
  return pack(json, buf.subarray(28 + jlen, 28 + jlen + blen));
}

// A GLB's JSON and BIN chunk, and the bytes of bufferView v.
function chunks(buf) {
  const jlen = buf.readUInt32LE(12);
  const json = JSON.parse(buf.subarray(20, 20 + jlen).toString('utf8'));
  const bin = buf.subarray(28 + jlen, 28 + jlen + buf.readUInt32LE(20 + jlen));
  const view = (v) => bin.subarray(json.bufferViews[v].byteOffset ?? 0, (json.bufferViews[v].byteOffset ?? 0) + json.bufferViews[v].byteLength);
  return { json, bin, view };
}

const ids = async () => (await getJson('/api/v1/avatars')).avatars.map((a) => a.id);
const near = (a, b, eps) => a.every((x, k) => Math.abs(x - b[k]) <= eps);

test('POST /api/v1/avatars: a VRM 0.x humanoid (facing -Z, in centimetres) becomes an avatar in the conventions', async () => {
  const file = makeVrm0();
  assert.equal((await post(file, 'Box figure', false)).status, 401);
  const r = await post(file, 'Box figure');
  assert.equal(r.status, 201, r.body.toString());
  const made = r.json();
  assert.equal(made.id, 'box-figure');
  assert.equal(r.headers.location, '/api/v1/avatars/box-figure');

  const av = await getJson('/api/v1/avatars/box-figure');
  const got = restStarts(av.skeleton.bones);
  const want = naturalBones();
  // Every bone where the figure has it, turned to face +Z with its left
  // hand on +X, in metres, its thumb's joints renamed from VRM 0.x's; it
  // has no upper chest or jaw, which VRM makes optional.
  for (const [name, start] of Object.entries(want)) {
    assert.ok(got[name], `${name} is missing`);
    assert.ok(near(got[name], start, 2e-3), `${name} at ${got[name]}, wanted ${start}`);
  }
  assert.equal(got.upperChest, undefined);
  assert.equal(got.jaw, undefined);
  assert.equal(av.skeleton.bones.length, 53);
  assert.ok(got.leftHand[0] > 0.6 && got.leftToes[2] > got.leftFoot[2]);

  // Its blend shape groups as ARKit morphs: A the open jaw, Blink and Joy
  // split into the face's own left and right halves.
  for (const m of ['jawOpen', 'eyeBlinkLeft', 'eyeBlinkRight', 'mouthSmileLeft', 'mouthSmileRight']) {
    assert.ok(av.morphs.includes(m), `no morph ${m}: ${av.morphs}`);
  }
  const glb = parseGlb((await request(`${srv.url}/api/v1/avatars/box-figure/model.glb?compress=none`)).body);
  for (const [name, side] of [['eyeBlinkLeft', 1], ['eyeBlinkRight', -1]]) {
    const d = glb.morphs[name];
    let moved = 0;
    for (let v = 0; v < glb.count; v++) {
      if (Math.hypot(d[3 * v], d[3 * v + 1], d[3 * v + 2]) < 1e-6) continue;
      moved++;
      assert.ok(side * glb.positions[3 * v] > -0.0101, `${name} moves a vertex at x ${glb.positions[3 * v]}`);
    }
    assert.ok(moved > 0, `${name} moves nothing`);
  }

  // Signs are synthesised on it: a contact at the chin, and a sentence.
  const list = await getJson('/api/v1/signs?q=' + encodeURIComponent('дідусь'));
  const motion = await getJson(`/api/v1/signs/${list.signs[0].id}/motion?avatar=box-figure`);
  assert.equal(motion.avatar, 'box-figure');
  assert.deepEqual(motion.bones, av.skeleton.bones.map((b) => b.name));
  assert.ok(motion.frames.length > 5);
  const seq = await getJson(`/api/v1/sequence?signs=${list.signs[0].id},${list.signs[0].id}&avatar=box-figure`);
  assert.ok(seq.frames.length > motion.frames.length);
});

// Each morph of an avatar as the set of the vertices it moves, (position, delta) in mm, sorted.
async function movedByMorph(id) {
  const glb = parseGlb((await request(`${srv.url}/api/v1/avatars/${id}/model.glb?compress=none`)).body);
  const out = {};
  for (const [name, d] of Object.entries(glb.morphs)) {
    const moved = [];
    for (let v = 0; v < glb.count; v++) {
      if (Math.hypot(d[3 * v], d[3 * v + 1], d[3 * v + 2]) < 1e-6) continue;
      moved.push([...glb.positions.subarray(3 * v, 3 * v + 3), ...d.subarray(3 * v, 3 * v + 3)].map((x) => Math.round(x * 1e4) / 10).join(' '));
    }
    out[name] = moved.sort();
  }
  return out;
}

test('morphs are read from every primitive: the head a second primitive of the body, with or without targets on the first', async () => {
  const one = await post(makeVrm0(), 'One primitive');
  assert.equal(one.status, 201, one.body.toString());
  const want = await movedByMorph(one.json().id);
  // The reference: one primitive, whose morphs the first test checks vertex by vertex.
  assert.deepEqual(Object.keys(want).sort(), ['eyeBlinkLeft', 'eyeBlinkRight', 'jawOpen', 'mouthSmileLeft', 'mouthSmileRight']);
  assert.ok(Object.values(want).every((m) => m.length > 0), JSON.stringify(want));
  for (const split of ['both', 'later']) {
    const r = await post(makeVrm0({ split }), `Split ${split}`);
    assert.equal(r.status, 201, r.body.toString());
    assert.deepEqual((await getJson(`/api/v1/avatars/${r.json().id}`)).morphs.map((m) => (typeof m === 'string' ? m : m.name)).sort(),
      Object.keys(want).sort(), split);
    assert.deepEqual(await movedByMorph(r.json().id), want, split);
  }
});

test('the figure compressed by the meshoptimizer package\'s encoder (EXT_meshopt_compression) imports as the plain one', async () => {
  const file = await compressGlb(makeVrm0({ texture: true }));
  assert.ok(file.length < makeVrm0({ texture: true }).length);
  const r = await post(file, 'Packed box');
  assert.equal(r.status, 201, r.body.toString());
  const got = restStarts((await getJson(`/api/v1/avatars/${r.json().id}`)).skeleton.bones);
  for (const [name, start] of Object.entries(naturalBones())) {
    assert.ok(got[name] && near(got[name], start, 2e-3), `${name} at ${got[name]}, wanted ${start}`);
  }
  const { json, view } = chunks((await request(`${srv.url}/api/v1/avatars/${r.json().id}/model.glb?compress=none`)).body);
  assert.deepEqual(json.images.map((img, k) => view(img.bufferView).equals(TEXTURED[k].png())), [true, true]);
  // Compressed bytes that do not decode are refused with the view named.
  const broken = editGlb(file, (j) => { j.bufferViews[0].extensions.EXT_meshopt_compression.byteLength = 8; });
  const bad = await post(broken, 'Broken');
  assert.equal(bad.status, 400, bad.body.toString());
  assert.equal(bad.json().error.field, 'bufferViews[0].extensions.EXT_meshopt_compression');
});

test('a glTF humanoid without VRM, its nodes named as Mixamo\'s, becomes the same avatar', async () => {
  const r = await post(makeVrm0({ mixamo: true }), 'Mixamo box');
  assert.equal(r.status, 201, r.body.toString());
  const got = restStarts((await getJson(`/api/v1/avatars/${r.json().id}`)).skeleton.bones);
  for (const [name, start] of Object.entries(naturalBones())) {
    assert.ok(got[name] && near(got[name], start, 2e-3), `${name} at ${got[name]}, wanted ${start}`);
  }
  const bad = await post(makeVrm0({ mixamo: true, rename: { leftIndexProximal: 'finger' } }), 'Bad');
  assert.equal(bad.status, 400);
  assert.equal(bad.json().error.field, 'nodes');
  assert.match(bad.json().error.message, /leftIndexProximal/);
});

test('the default avatar\'s own model.glb (VRM 1.0) imported again gives back its skeleton and morphs, in both forms', async () => {
  const def = await getJson('/api/v1/avatars/default');
  // The plain form (?compress=none), and the compressed one zhestd serves
  // by default (EXT_meshopt_compression, KHR_mesh_quantization), decoded on import.
  for (const [query, name, eps] of [['?compress=none', 'Round trip', 1e-5], ['', 'Compressed round trip', 1e-5]]) {
    const file = (await request(`${srv.url}/api/v1/avatars/default/model.glb${query}`)).body;
    const r = await post(file, name);
    assert.equal(r.status, 201, r.body.toString());
    const back = await getJson(`/api/v1/avatars/${r.json().id}`);
    assert.equal(back.skeleton.bones.length, def.skeleton.bones.length);
    def.skeleton.bones.forEach((b, i) => {
      const c = back.skeleton.bones[i];
      assert.equal(c.name, b.name);
      assert.equal(c.parent, b.parent);
      assert.ok(near(c.offset, b.offset, eps), `${name}: ${b.name}: ${c.offset} vs ${b.offset}`);
    });
    assert.deepEqual(back.morphs, def.morphs);
    assert.deepEqual(back.mesh, def.mesh);
  }
  // The compressed form's skin is the plain one's within its quantisation
  // (about 0.1 mm): each vertex of the re-imported avatar's plain GLB.
  const plain = parseGlb((await request(`${srv.url}/api/v1/avatars/round-trip/model.glb?compress=none`)).body);
  const packed = parseGlb((await request(`${srv.url}/api/v1/avatars/compressed-round-trip/model.glb?compress=none`)).body);
  let worst = 0;
  for (let k = 0; k < plain.positions.length; k += 3) {
    worst = Math.max(worst, Math.hypot(...[0, 1, 2].map((c) => plain.positions[k + c] - packed.positions[k + c])));
  }
  console.log(`# compressed model.glb imported: ${plain.count} vertices, worst position ${(worst * 1000).toFixed(3)} mm from the plain one's`);
  assert.ok(worst < 2e-4, `${worst} m`);
});

test('base-colour textures are kept: the images\' bytes as sent, drawn on their triangles at TEXCOORD_0, in both forms of model.glb', async () => {
  const r = await post(makeVrm0({ texture: true }), 'Shirt figure');
  assert.equal(r.status, 201, r.body.toString());
  const url = `${srv.url}/api/v1/avatars/${r.json().id}/model.glb`;
  const plain = (await request(`${url}?compress=none`)).body;
  const packed = (await request(url)).body;
  for (const bytes of [plain, packed]) {
    const { json, view } = chunks(bytes);
    // The shirt's image was in the file's BIN chunk, the belt's a data URI:
    // both are bufferViews now, the same PNG bytes.
    assert.equal(json.images.length, 2);
    json.images.forEach((img, k) => {
      assert.equal(img.mimeType, 'image/png');
      assert.ok(view(img.bufferView).equals(TEXTURED[k].png()), `image ${k} changed`);
    });
    // One primitive per run of triangles: the shirt's two boxes (24
    // triangles), the belt's one (12), drawn with textures 0 and 1.
    const prims = json.meshes[0].primitives;
    const tex = (p) => json.materials[p.material].pbrMetallicRoughness.baseColorTexture?.index;
    const drawn = prims.filter((p) => tex(p) !== undefined).map((p) => [json.textures[tex(p)].source, json.accessors[p.indices].count / 3]);
    assert.deepEqual(drawn.sort(), [[0, 24], [1, 12]]);
    assert.equal(prims.reduce((n, p) => n + json.accessors[p.indices].count / 3, 0), (await getJson(`/api/v1/avatars/${r.json().id}`)).mesh.triangles);
    const report = await validator.validateBytes(new Uint8Array(bytes), { maxIssues: 50 });
    assert.equal(report.issues.numErrors, 0, JSON.stringify(report.issues.messages.filter((m) => m.severity === 0)));
  }
  // The compressed form imported again keeps the images too.
  const again = await post(packed, 'Shirt again');
  assert.equal(again.status, 201, again.body.toString());
  const back = chunks((await request(`${srv.url}/api/v1/avatars/${again.json().id}/model.glb`)).body);
  assert.deepEqual(back.json.images.map((img, k) => back.view(img.bufferView).equals(TEXTURED[k].png())), [true, true]);
  // The plain form's numbers: the belt's vertices carry its pink
  // baseColorFactor, and every textured vertex the corner of the image the
  // fixture gave it.
  const { json, view } = chunks(plain);
  const typed = (Type, a) => { const b = view(json.accessors[a].bufferView); return new Type(b.buffer.slice(b.byteOffset, b.byteOffset + b.length)); };
  const floats = (a) => typed(Float32Array, a);
  const ints = (a) => typed(Uint32Array, a);
  const prims = json.meshes[0].primitives;
  const colour = floats(prims[0].attributes.COLOR_0);
  const uv = floats(prims[0].attributes.TEXCOORD_0);
  for (const p of prims) {
    const t = json.materials[p.material].pbrMetallicRoughness.baseColorTexture;
    if (!t) continue;
    for (const v of ints(p.indices)) {
      assert.ok([0, 1].includes(uv[2 * v]) && [0, 1].includes(uv[2 * v + 1]), `uv ${uv[2 * v]}, ${uv[2 * v + 1]}`);
      const want = TEXTURED[json.textures[t.index].source].factor;
      for (let c = 0; c < 3; c++) assert.ok(Math.abs(colour[3 * v + c] - want[c]) < 1e-6, `colour ${colour.subarray(3 * v, 3 * v + 3)}`);
    }
  }
});

test('textures that cannot be kept are refused with the field named', async () => {
  const before = await ids();
  const good = makeVrm0({ texture: true });
  const cases = [
    [(j) => { j.images[0].mimeType = 'image/webp'; }, 400, 'images[0].mimeType'],
    [(j) => { j.images[1].uri = 'belt.png'; }, 400, 'images[1].uri'],
    [(j) => { j.images[1].uri = `data:image/png;base64,${Buffer.from('GIF89a, not a PNG').toString('base64')}`; }, 400, 'images[1].uri'],
    [(j) => { j.images[1].uri = `data:image/png;base64,${encodePng(5000, 1, () => [0, 0, 0]).toString('base64')}`; }, 413, 'images[1].uri'],
    [(j) => { delete j.textures[0].source; }, 400, 'textures[0].source'],
    [(j) => { j.materials[1].pbrMetallicRoughness.baseColorTexture.texCoord = 1; }, 400, 'materials[1].pbrMetallicRoughness.baseColorTexture.texCoord'],
    [(j) => { delete j.meshes[1].primitives[0].attributes.TEXCOORD_0; }, 400, 'meshes[1].primitives[0].attributes.TEXCOORD_0'],
    // PNGs whose header is right but whose rest is not there or does not add up: cut in half, cut
    // before IEND (the image in the GLB and the data URI), a 4x8 header before a 4x4 picture's data
    // (each chunk with its right CRC), and a data byte changed under its CRC.
    ...[
      (png) => png.subarray(0, png.length >> 1),
      (png) => png.subarray(0, png.length - 12),
      (png) => Buffer.concat([encodePng(4, 8, () => [1, 2, 3]).subarray(0, 33), png.subarray(33)]),
      (png) => Buffer.from(png).fill(png[41] ^ 1, 41, 42),
    ].map((cut) => [(j) => { j.images[1].uri = `data:image/png;base64,${cut(encodePng(4, 4, () => [1, 2, 3])).toString('base64')}`; },
      400, 'images[1].uri', /not a whole PNG/]),
    [(j) => { j.bufferViews[j.images[0].bufferView].byteLength -= 12; }, 400, 'images[0]', /not a whole PNG.*IEND/],
  ];
  for (const [edit, status, field, message = /.{10}/] of cases) {
    const r = await post(editGlb(good, edit), 'Bad texture');
    assert.equal(r.status, status, `${field}: ${r.body}`);
    assert.equal(r.json().error.field, field, r.body.toString());
    assert.match(r.json().error.message, message);
  }
  assert.deepEqual(await ids(), before);
});

// JPEGs are read through as PNGs are (libjpeg, to the EOI): a whole one is
// kept byte for byte; one cut anywhere after its frame header, or whose
// frame says more rows than its scan has, is refused with the field.
test('a JPEG texture must be whole', async () => {
  const good = makeVrm0({ texture: true });
  const jpeg = encodeGreyJpeg(16, 8);
  const withJpeg = (b) => editGlb(good, (j) => { j.images[1].uri = `data:image/jpeg;base64,${b.toString('base64')}`; });
  const r = await post(withJpeg(jpeg), 'Grey belt');
  assert.equal(r.status, 201, r.body.toString());
  const { json, view } = chunks((await request(`${srv.url}/api/v1/avatars/${r.json().id}/model.glb?compress=none`)).body);
  const kept = json.images.filter((img) => img.mimeType === 'image/jpeg');
  assert.equal(kept.length, 1);
  assert.ok(view(kept[0].bufferView).equals(jpeg));
  const before = await ids();
  const taller = Buffer.from(jpeg);
  taller.writeUInt16BE(16, jpeg.sof + 5);
  for (const bad of [jpeg.subarray(0, jpeg.length - 1), jpeg.subarray(0, jpeg.length - 2),
    jpeg.subarray(0, jpeg.length - 4), jpeg.subarray(0, jpeg.sof + 30), taller]) {
    const res = await post(withJpeg(bad), 'Cut belt');
    assert.equal(res.status, 400, res.body.toString());
    assert.equal(res.json().error.field, 'images[1].uri');
    assert.match(res.json().error.message, /not a whole JPEG/);
  }
  assert.deepEqual(await ids(), before);
});

// VRM makes a finger's last joints optional: a figure without them is
// taken, the joints placed down the finger, and signs are made on it.
test('fingers without their last joints are completed, not refused, and sign', async () => {
  const r = await post(makeVrm0({ drop: ['leftIndexDistal', 'leftLittleIntermediate', 'leftLittleDistal'] }), 'Short fingers');
  assert.equal(r.status, 201, r.body.toString());
  const av = await getJson(`/api/v1/avatars/${r.json().id}`);
  const got = restStarts(av.skeleton.bones);
  const want = naturalBones();
  assert.equal(av.skeleton.bones.length, 53);
  // The straightened index continues at the fixture's proportions, where its Distal was.
  assert.ok(near(got.leftIndexDistal, want.leftIndexDistal, 3e-3), `${got.leftIndexDistal} vs ${want.leftIndexDistal}`);
  const list = await getJson('/api/v1/signs?q=' + encodeURIComponent('дідусь'));
  const motion = await getJson(`/api/v1/signs/${list.signs[0].id}/motion?avatar=${r.json().id}`);
  assert.deepEqual(motion.bones, av.skeleton.bones.map((b) => b.name));
  assert.ok(motion.frames.length > 5);
});

test('bad files are refused with the field named, and nothing is written', async () => {
  const before = await ids();
  const good = makeVrm0();
  const cases = [
    [Buffer.from('hello, not a GLB'), 400, 'body'],
    [makeVrm0({ drop: ['leftIndexProximal'] }), 400, 'extensions.VRM.humanoid.humanBones.leftIndexProximal'],
    [editGlb(good, (j) => { delete j.extensions; }), 400, 'extensions.VRMC_vrm'],
    [editGlb(good, (j) => { j.bufferViews[0].byteOffset = 1e9; }), 400, 'accessors[0]'],
    [editGlb(good, (j) => { j.bufferViews[0].byteLength = 0x7fffffff; }), 400, 'accessors[0]'],
    [editGlb(good, (j) => { j.accessors[0].count = 1e12; }), 413, 'accessors[0].count'],
    [editGlb(good, (j) => { j.nodes[1].children.push(0); }), 400, 'nodes'],
    [editGlb(good, (j) => { j.extensionsRequired = ['KHR_texture_transform', 'KHR_draco_mesh_compression']; }), 400, 'extensionsRequired[1]'],
    [editGlb(good, (j) => { j.extensions.VRM.humanoid.humanBones[3].node = 99999; }), 400, 'extensions.VRM.humanoid.humanBones[3].node'],
    [good.subarray(0, 200), 400, 'body'],
  ];
  for (const [body, status, field] of cases) {
    const r = await post(body, 'Bad');
    assert.equal(r.status, status, `${field}: ${r.body}`);
    assert.equal(r.json().error.field, field, r.body.toString());
    assert.ok(r.json().error.message.length > 10);
  }
  // A body declared larger than an avatar may be is refused before it is read.
  const big = await rawRequest(srv.port, `POST /api/v1/avatars HTTP/1.1\r\nHost: 127.0.0.1\r\nAuthorization: Bearer ${token}\r\n` +
    'Content-Type: model/gltf-binary\r\nContent-Length: 70000000\r\n\r\n');
  assert.equal(big.status, 413);
  assert.deepEqual(await ids(), before);
});

test('zhestd avatar import FILE stores an avatar the daemon then serves; a bad file writes nothing', async () => {
  const dir = srv.tmp;
  const db = path.join(dir, 'cli.db');
  const good = path.join(dir, 'box.vrm');
  const bad = path.join(dir, 'bad.vrm');
  await writeFile(good, makeVrm0({ texture: true }));
  await writeFile(bad, makeVrm0({ drop: ['rightHand'] }));
  const no = spawnSync(zhestd, ['avatar', 'import', bad, '--db', db, '--schema', schema], { encoding: 'utf8' });
  assert.notEqual(no.status, 0);
  assert.match(no.stderr, /humanBones\.rightHand/);
  const id = execFileSync(zhestd, ['avatar', 'import', good, '--db', db, '--schema', schema], { encoding: 'utf8' }).trim();
  assert.equal(id, 'box');
  const other = await startServer({ args: ['--db', db] });
  try {
    const list = (await (await fetch(`${other.url}/api/v1/avatars`)).json()).avatars.map((a) => a.id);
    assert.deepEqual(list.sort(), ['box', 'compact', 'default']);
    const m = await fetch(`${other.url}/api/v1/signs/1/motion?avatar=box`);
    assert.equal(m.status, 200);
    // Its textures were stored with it and are served from the database.
    const { json, view } = chunks(Buffer.from(await (await fetch(`${other.url}/api/v1/avatars/box/model.glb`)).arrayBuffer()));
    assert.deepEqual(json.images.map((img) => view(img.bufferView).equals(TEXTURED[json.images.indexOf(img)].png())), [true, true]);
  } finally {
    await other.stop();
  }
});
