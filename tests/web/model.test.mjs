// The page's model reader on what glTF files from other tools carry
// (tests/web/glb-fixture.mjs makeSceneGlb): several meshes and primitives,
// a mesh node placed by its nodes' rotations and scales, quantised
// attributes, a sparse morph, a joint and nodes that are no bones of the
// skeleton, a base-colour image, and a line primitive it cannot draw.
// Expected numbers are worked out by hand from the fixture's layout.
import { test } from 'node:test';
import assert from 'node:assert/strict';

import { loadGlb, parseGlb, readAccessor } from '../../web/js/glb.js';
import { readSkinnedMesh } from '../../web/js/model.js';
import { createSkeleton, poseFromDegrees } from '../../web/js/skeleton.js';
import { createSkin } from '../../web/js/skin.js';
import { encodePng } from '../browser/png.mjs';
import { SKELETON, makeSceneGlb } from './glb-fixture.mjs';

const PNG = encodePng(2, 2, (x) => (x ? [255, 0, 0] : [0, 0, 255]));
const close = (actual, expected, what) =>
  expected.forEach((e, k) => assert.ok(Math.abs(actual[k] - e) < 1e-4, `${what}[${k}]: ${actual[k]} != ${e}`));

async function load() {
  const skeleton = createSkeleton(SKELETON);
  const mesh = readSkinnedMesh(await loadGlb(makeSceneGlb(PNG)), skeleton);
  return { skeleton, mesh, skin: createSkin(mesh, skeleton) };
}

test('a sparse accessor is its base with the listed elements replaced', () => {
  const gltf = parseGlb(makeSceneGlb(PNG));
  assert.deepEqual([...readAccessor(gltf, 6)], [0, 0, 0, 0, 0.5, 0, 0, 0, 0]);
});

test('every triangle primitive of every mesh is drawn, each a group; lines are skipped with a message', async () => {
  const { mesh } = await load();
  assert.equal(mesh.count, 6);
  assert.deepEqual(mesh.groups, [{ start: 0, count: 3, image: -1 }, { start: 3, count: 3, image: 0 }]);
  assert.deepEqual([...mesh.indices], [0, 1, 2, 3, 4, 5]);
  assert.equal(mesh.skipped.length, 1);
  assert.equal(mesh.skipped[0].code, 'model_mode');
  assert.equal(mesh.skipped[0].params.where, 'meshes[1].primitives[1]');
});

test('the mesh node is placed by its nodes\' translations, rotation and scale, and rides on the bone above it', async () => {
  const { skeleton, mesh, skin } = await load();
  // SHORT (0,0,0), (2,0,0), (0,2,0) scaled by 0.5, turned 90° about Z,
  // moved up 1 and along the arm's 1: (1,1,0), (1,2,0), (0,1,0).
  close(mesh.positions.subarray(9, 18), [1, 1, 0, 1, 2, 0, 0, 1, 0], 'hat at rest');
  close(mesh.normals.subarray(9, 18), [0, 0, 1, 0, 0, 1, 0, 0, 1], 'hat normals');
  close(mesh.uvs.subarray(6, 12), [0, 0, 1, 0, 0, 1], 'hat uvs');
  assert.deepEqual([...mesh.joints.subarray(12, 24)].filter((_, i) => i % 4 === 0), [1, 1, 1]);
  // The material's baseColorFactor is the hat's colour (times the image).
  close(mesh.colors.subarray(9, 12), [1, 0.5, 0.25], 'hat colour');
  // The arm turned 90° about Z at (1, 0, 0) takes the hat with it.
  skin.update(poseFromDegrees(skeleton, { arm: [0, 0, 90] }), null);
  close(skin.positions.subarray(9, 18), [0, 0, 0, -1, 0, 0, 0, -1, 0], 'hat on the turned arm');
});

test('a joint that is no bone (the twist under the arm) moves with the arm; the sparse morph applies', async () => {
  const { skeleton, skin } = await load();
  skin.update(poseFromDegrees(skeleton, { arm: [0, 0, 90] }), [1]);
  close(skin.positions.subarray(3, 6), [0.5, 1, 0], 'twist vertex, morphed, on the turned arm');
});

test('the base-colour image is handed over as the file\'s PNG bytes', async () => {
  const { mesh } = await load();
  assert.equal(mesh.images.length, 1);
  assert.equal(mesh.images[0].mimeType, 'image/png');
  assert.deepEqual(Buffer.from(mesh.images[0].bytes), PNG);
});

test('what cannot be shown is a coded error the page words', async () => {
  const skeleton = createSkeleton(SKELETON);
  const draco = makeSceneGlb(PNG, (j) => { j.extensionsRequired = ['KHR_draco_mesh_compression']; });
  await assert.rejects(loadGlb(draco), (e) => e.code === 'model_extension' && e.params.name === 'KHR_draco_mesh_compression');
  const lines = makeSceneGlb(PNG, (j) => { for (const m of j.meshes) for (const p of m.primitives) p.mode = 1; });
  assert.throws(() => readSkinnedMesh(parseGlb(lines), skeleton), (e) => e.code === 'model_no_mesh');
  // An image the page cannot draw leaves its triangles in their colours, and says so.
  const webp = readSkinnedMesh(parseGlb(makeSceneGlb(PNG, (j) => { j.images[0].mimeType = 'image/webp'; })), skeleton);
  assert.deepEqual(webp.groups.map((g) => g.image), [-1, -1]);
  assert.deepEqual(webp.skipped.map((e) => [e.code, e.params.where]), [['model_image', 'meshes[1].primitives[0]'], ['model_mode', 'meshes[1].primitives[1]']]);
});

test('morphs are read from every primitive: one only on a later primitive, names by target index', async () => {
  const skeleton = createSkeleton(SKELETON);
  const glb = makeSceneGlb(PNG, (j) => {
    // The arm twice, as two primitives of its mesh: the first without targets (as some exporters
    // write one that no target moves), the second with the sparse jawOpen.
    const [arm] = j.meshes[0].primitives;
    j.meshes[0].primitives = [{ ...arm, targets: undefined }, arm];
    // The hat's triangle: target 0 moves only normals, target 1 moves positions by the hat's
    // normals (0, 0, 1) in its own frame.
    j.accessors.push({ ...j.accessors[8] });
    j.meshes[1].primitives[0].targets = [{ NORMAL: 8 }, { POSITION: j.accessors.length - 1 }];
    j.meshes[1].extras = { targetNames: ['mouthSmileLeft', 'eyeBlinkLeft'] };
  });
  const mesh = readSkinnedMesh(parseGlb(glb), skeleton);
  assert.equal(mesh.count, 9);
  assert.deepEqual(mesh.morphs.map((m) => m.name).sort(), ['eyeBlinkLeft', 'jawOpen']);
  const morph = (name) => [...mesh.morphs.find((m) => m.name === name).offsets];
  // jawOpen: the second arm's middle vertex (4) up 0.5, nothing on the first arm (0-2) or the hat.
  close(morph('jawOpen'), [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0], 'jawOpen');
  // eyeBlinkLeft: the hat's vertices (6-8) along its +Z, which its 90° turn about Z keeps and
  // its scale of 0.5 halves: (0, 0, 0.5) each; the arms' vertices still.
  close(morph('eyeBlinkLeft'), [...Array(18).fill(0), 0, 0, 0.5, 0, 0, 0.5, 0, 0, 0.5], 'eyeBlinkLeft');
});
