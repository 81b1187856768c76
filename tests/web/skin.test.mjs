// GLB accessors, the mesh's re-indexing by bone name, and CPU skinning with
// morphs, on a two-bone arm small enough to check by hand.
import { test } from 'node:test';
import assert from 'node:assert/strict';

import { parseGlb, readAccessor } from '../../web/js/glb.js';
import { readSkinnedMesh } from '../../web/js/model.js';
import { createSkeleton, poseFromDegrees } from '../../web/js/skeleton.js';
import { createSkin } from '../../web/js/skin.js';
import { POSITIONS, SKELETON, makeGlb } from './glb-fixture.mjs';

const close = (actual, expected, what) =>
  expected.forEach((e, k) => assert.ok(Math.abs(actual[k] - e) < 1e-5, `${what}[${k}]: ${actual[k]} != ${e}`));

function load() {
  const skeleton = createSkeleton(SKELETON);
  const mesh = readSkinnedMesh(parseGlb(makeGlb()), skeleton);
  return { skeleton, mesh, skin: createSkin(mesh, skeleton) };
}

test('accessors honour byteStride, byteOffset and normalized', () => {
  const gltf = parseGlb(makeGlb());
  close(readAccessor(gltf, 0), POSITIONS, 'positions');
  assert.deepEqual([...readAccessor(gltf, 1)], [0, 1, 0, 0, 1, 0, 0, 0, 1]);
  const w = readAccessor(gltf, 3);
  assert.ok(w instanceof Float32Array);
  close(w, [1, 0, 0, 0, 1, 0, 0, 0, 128 / 255, 127 / 255, 0, 0], 'weights');
  assert.deepEqual([...readAccessor(gltf, 4)], [0, 1, 2]);
});

test('a file that is not a GLB is refused', () => {
  assert.throws(() => parseGlb(new ArrayBuffer(32)), /not a GLB/);
});

test('skin joints are mapped to skeleton bones by name', () => {
  const { mesh } = load();
  // GLB joint 1 is "root" (bone 0), joint 0 is "arm" (bone 1).
  assert.equal(mesh.joints[0], 0);
  assert.equal(mesh.joints[4], 1);
  close(mesh.inverseBind[1], [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -1, 0, 0, 1], 'arm IBM');
  assert.deepEqual(mesh.morphs.map((m) => m.name), ['jawOpen']);
});

test('a joint the skeleton lacks hands its vertices to the bone above it; one with no bone above is named', () => {
  const skeleton = createSkeleton({ bones: [SKELETON.bones[0]] });
  const mesh = readSkinnedMesh(parseGlb(makeGlb()), skeleton);
  assert.deepEqual([...mesh.joints], [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]);
  const other = createSkeleton({ bones: [{ ...SKELETON.bones[0], name: 'pelvis' }] });
  assert.throws(() => readSkinnedMesh(parseGlb(makeGlb()), other), (e) => e.code === 'model_joint' && e.params.name === 'arm');
});

test('the rest pose gives back the bind-pose mesh', () => {
  const { skin } = load();
  skin.update(null, null);
  close(skin.positions, POSITIONS, 'positions');
  close(skin.normals, [0, 1, 0, 0, 1, 0, 0, 0, 1], 'normals');
});

test('turning the arm 90° about Z swings its vertices and normals round the elbow', () => {
  const { skeleton, skin } = load();
  skin.update(poseFromDegrees(skeleton, { arm: [0, 0, 90] }), null);
  close(skin.positions.subarray(0, 3), [0.5, 0, 0], 'root vertex stays');
  close(skin.positions.subarray(3, 6), [1, 1, 0], 'arm vertex');
  close(skin.normals.subarray(3, 6), [-1, 0, 0], 'arm normal');
  // About half on each bone: a blend of (0.9, 0, 0), (1, 0.1, 0) turned about
  // the elbow, and (1, 0.1, 0) where the root leaves it.
  const [arm, root] = [128 / 255, 127 / 255];
  close(skin.positions.subarray(6, 9), [arm * 0.9 + root * 1, root * 0.1, 0], 'blend');
});

test('morphs apply before skinning, so the offset turns with the bone', () => {
  const { skeleton, skin } = load();
  skin.update(poseFromDegrees(skeleton, { arm: [0, 0, 90] }), [1]);
  // The morph lifts vertex 1 by 0.5 in the bind pose; the arm then turns it to -X.
  close(skin.positions.subarray(3, 6), [0.5, 1, 0], 'morphed arm vertex');
  skin.update(null, [0.5]);
  close(skin.positions.subarray(3, 6), [2, 0.25, 0], 'half-weight morph at rest');
});

test('a frame of skinning (walk, morphs, joint matrices) constructs no typed array', () => {
  const { skeleton, skin } = load();
  const pose = poseFromDegrees(skeleton, { arm: [10, 20, 90] });
  const weights = new Float32Array([0.25]);
  skin.update(pose, weights);
  // Count every typed array made while frames play, through the globals the
  // modules name (new Float32Array, Float32Array.from, ...).
  const made = [];
  const real = { Float32Array: globalThis.Float32Array, Uint32Array: globalThis.Uint32Array };
  for (const [name, Base] of Object.entries(real)) {
    globalThis[name] = class extends Base {
      constructor(...args) {
        super(...args);
        made.push(name);
      }
    };
  }
  try {
    for (let f = 0; f < 3; f++) {
      pose[3] += 0.1;
      weights[0] = f / 4;
      skin.update(pose, weights);
      skin.joints(pose);
    }
  } finally {
    Object.assign(globalThis, real);
  }
  assert.deepEqual(made, []);
  close(skin.positions.subarray(0, 3), POSITIONS.slice(0, 3), 'the root vertex is where the root bone holds it');
});
