// The default avatar's GLB, as a real zhestd serves it, through the Khronos
// glTF validator: no errors allowed. Warnings and infos are printed so that a
// regression shows in the log even while it stays legal. Both forms: the
// compressed default (EXT_meshopt_compression + KHR_mesh_quantization),
// also decoded so that the validator sees its data, and ?compress=none.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createRequire } from 'node:module';
import { gunzipSync } from 'node:zlib';

import { compareForms, decodedGlb } from './glbforms.mjs';
import { fileServer, get } from './lib.mjs';

const require = createRequire(import.meta.url);
const validator = require('gltf-validator');

const srv = fileServer();

async function fetchModel(query = '') {
  const res = await fetch(`${srv.url}/api/v1/avatars/default/model.glb${query}`);
  assert.equal(res.status, 200);
  assert.match(res.headers.get('content-type') ?? '', /^model\/gltf-binary/);
  return new Uint8Array(await res.arrayBuffer());
}

async function validate(bytes, name) {
  const report = await validator.validateBytes(bytes, { uri: 'model.glb', maxIssues: 100 });
  const { numErrors, numWarnings, numInfos, messages } = report.issues;

  console.log(`${name}: ${bytes.length} bytes, ${numErrors} errors, ${numWarnings} warnings, ` +
              `${numInfos} infos`);
  for (const m of messages) console.log(`  [${m.severity}] ${m.code} ${m.pointer ?? ''}: ${m.message}`);
  assert.equal(numErrors, 0, JSON.stringify(messages.filter((m) => m.severity === 0), null, 1));
  assert.equal(report.info.animationCount, 0);
  assert.ok(report.info.totalVertexCount > 0);
  return report;
}

test('the default avatar GLB passes the glTF validator without errors, in both forms', async () => {
  const packed = await validate(await fetchModel(), 'model.glb');
  assert.deepEqual(packed.info.extensionsRequired, ['EXT_meshopt_compression', 'KHR_mesh_quantization']);
  const plain = await validate(await fetchModel('?compress=none'), 'model.glb?compress=none');
  assert.equal(plain.info.extensionsRequired, undefined);
  assert.equal(plain.info.totalVertexCount, packed.info.totalVertexCount);
});

test('the compressed GLB, decoded, passes the validator: bounds, unit normals, weights summing to 1', async () => {
  // The validator cannot decode meshopt, so it is shown the decoded views.
  const report = await validate(await decodedGlb(await fetchModel()), 'model.glb decoded');
  assert.deepEqual(report.info.extensionsRequired, ['KHR_mesh_quantization']);
});

test('the compressed GLB is the plain one within 0.5 mm, positions and morph targets', async () => {
  const d = await compareForms(await fetchModel('?compress=none'), await fetchModel());
  const mm = (m) => `${(m * 1000).toFixed(3)} mm`;
  console.log(`compressed vs plain, ${d.vertices} vertices, ${d.targets} targets: position ${mm(d.position)}, ` +
              `morph offset ${mm(d.morph)}, morphed position ${mm(d.morphed)}, normal ${d.normalDegrees.toFixed(2)} deg, ` +
              `uv ${d.uv.toExponential(1)}, colour ${d.color.toExponential(1)}, weight ${d.weight.toExponential(1)}`);
  assert.ok(d.targets > 0);
  for (const k of ['position', 'morph', 'morphed']) assert.ok(d[k] < 0.5e-3, `${k}: ${d[k]} m`);
  // 8-bit octahedral normals, 16-bit texture coordinates and weights, 8-bit colours.
  assert.ok(d.normalDegrees < 2, `normals ${d.normalDegrees} degrees`);
  assert.ok(d.uv <= 0.5 / 65535 + 1e-7 && d.weight <= 2 / 65535, `uv ${d.uv}, weight ${d.weight}`);
  assert.ok(d.color <= 0.5 / 255 + 1e-6, `colour ${d.color}`);
  assert.deepEqual(d.same, { triangles: true, joints: true, inverseBind: true });
});

test('the default avatar is at most 300 KB on the wire, the plain form still there', async () => {
  const url = `${srv.url}/api/v1/avatars/default/model.glb`;
  const packed = await get(url, { 'accept-encoding': 'gzip' });
  const plain = await get(`${url}?compress=none`, { 'accept-encoding': 'gzip' });
  for (const r of [packed, plain]) {
    assert.equal(r.status, 200);
    assert.equal(r.headers['content-encoding'], 'gzip');
  }
  console.log(`model.glb gzip ${packed.body.length} B (raw ${gunzipSync(packed.body).length} B); ` +
              `?compress=none gzip ${plain.body.length} B (raw ${gunzipSync(plain.body).length} B)`);
  assert.ok(packed.body.length <= 300_000, `${packed.body.length} bytes`);
  assert.ok(gunzipSync(packed.body).length < gunzipSync(plain.body).length);
});

test('an unknown compress value is a 400 that names the parameter', async () => {
  const r = await get(`${srv.url}/api/v1/avatars/default/model.glb?compress=draco`);
  assert.equal(r.status, 400);
  assert.equal(r.json().error.field, 'compress');
  const meshopt = await get(`${srv.url}/api/v1/avatars/default/model.glb?compress=meshopt`);
  assert.deepEqual(meshopt.body, (await get(`${srv.url}/api/v1/avatars/default/model.glb`)).body);
});

test('the GLB follows the layout the web client reads', async () => {
  const bytes = await fetchModel();
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const jsonLength = view.getUint32(12, true);
  const gltf = JSON.parse(new TextDecoder().decode(bytes.subarray(20, 20 + jsonLength)));
  const avatar = await (await fetch(`${srv.url}/api/v1/avatars/default`)).json();
  const bones = avatar.skeleton.bones;
  const n = bones.length;

  assert.equal(gltf.nodes.length, n + 1);
  bones.forEach((bone, i) => {
    assert.equal(gltf.nodes[i].name, bone.name);
    const children = bones.flatMap((b, j) => (b.parent === i ? [j] : []));
    assert.deepEqual(gltf.nodes[i].children ?? [], children);
  });
  assert.deepEqual(gltf.nodes[n], { name: 'avatar', mesh: 0, skin: 0 });
  assert.deepEqual(gltf.scenes[gltf.scene].nodes, [0, n]);
  assert.deepEqual(gltf.skins[0].joints, [...Array(n).keys()]);
  // The avatar JSON lists morphs as names or as {name, segment}.
  const morphs = avatar.morphs.map((m) => (typeof m === 'string' ? m : m.name));
  assert.deepEqual(gltf.meshes[0].extras.targetNames, morphs);
  assert.deepEqual(gltf.meshes[0].weights, morphs.map(() => 0));
});
