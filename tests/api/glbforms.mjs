// The avatar's two GLB forms side by side: the compressed one (the default,
// EXT_meshopt_compression + KHR_mesh_quantization) decoded as the page
// decodes it (web/js/glb.js with the meshoptimizer package's decoder), and
// the plain one (?compress=none), the full-precision reference. Used by
// tests/api/gltf.test.mjs and tests/bench/browser.mjs.
import { loadGlb, parseGlb, readAccessor } from '../../web/js/glb.js';
import { writeGlb } from '../web/glb-fixture.mjs';

const MESHOPT = 'EXT_meshopt_compression';

const pad4 = (n) => (n + 3) & ~3;

/** The largest distance between vectors of `width` in a and b. */
function worstDistance(a, b, width) {
  let worst = 0;
  for (let i = 0; i < a.length; i += width) {
    let d2 = 0;
    for (let k = 0; k < width; k++) d2 += (a[i + k] - b[i + k]) ** 2;
    worst = Math.max(worst, d2);
  }
  return Math.sqrt(worst);
}

/** The largest angle in degrees between unit vectors (3 floats each) of a and b. */
function worstAngle(a, b) {
  let worst = 1;
  for (let i = 0; i < a.length; i += 3) {
    const n = Math.hypot(a[i], a[i + 1], a[i + 2]) * Math.hypot(b[i], b[i + 1], b[i + 2]);
    worst = Math.min(worst, (a[i] * b[i] + a[i + 1] * b[i + 1] + a[i + 2] * b[i + 2]) / n);
  }
  return (Math.acos(Math.min(1, worst)) * 180) / Math.PI;
}

/** Whether triangle t of a and of b name the same corners in the same cyclic order. */
function sameTriangles(a, b) {
  if (a.length !== b.length) return false;
  for (let t = 0; t < a.length; t += 3) {
    const r = [0, 1, 2].find((k) => b[t + k] === a[t]);
    if (r === undefined || b[t + ((r + 1) % 3)] !== a[t + 1] || b[t + ((r + 2) % 3)] !== a[t + 2]) return false;
  }
  return true;
}

function worstDifference(a, b) {
  let worst = 0;
  for (let i = 0; i < a.length; i++) worst = Math.max(worst, Math.abs(a[i] - b[i]));
  return worst;
}

/**
 * How far the compressed form's decoded mesh lies from the plain one's:
 * positions and morph offsets in metres (largest distance over vertices and
 * targets; `morphed` is base + offset), normals in degrees, the others as
 * the largest component difference; `same` says which data are identical:
 * the triangles (in order; the index codec may rotate a triangle's
 * corners, which keeps its winding), the joints where the weight is not
 * zero, the inverse bind matrices.
 */
export async function compareForms(plainBytes, packedBytes) {
  const plain = parseGlb(plainBytes.buffer.slice(plainBytes.byteOffset, plainBytes.byteOffset + plainBytes.byteLength));
  const packed = await loadGlb(packedBytes.buffer.slice(packedBytes.byteOffset, packedBytes.byteOffset + packedBytes.byteLength));
  const attr = (g, name) => readAccessor(g, g.json.meshes[0].primitives[0].attributes[name]);
  const p0 = attr(plain, 'POSITION');
  const p1 = attr(packed, 'POSITION');
  const targets = (g) => g.json.meshes[0].primitives[0].targets.map((t) => readAccessor(g, t.POSITION));
  const m0 = targets(plain);
  const m1 = targets(packed);
  const morph = Math.max(...m0.map((m, i) => worstDistance(m, m1[i], 3)));
  const morphed = Math.max(...m0.map((m, i) => worstDistance(m.map((d, k) => p0[k] + d), m1[i].map((d, k) => p1[k] + d), 3)));
  const w0 = attr(plain, 'WEIGHTS_0');
  const j0 = attr(plain, 'JOINTS_0');
  const j1 = attr(packed, 'JOINTS_0');
  const w1 = attr(packed, 'WEIGHTS_0');
  const indices = (g) => readAccessor(g, g.json.meshes[0].primitives[0].indices);
  const ibm = (g) => readAccessor(g, g.json.skins[0].inverseBindMatrices);
  return {
    vertices: p0.length / 3,
    targets: m0.length,
    position: worstDistance(p0, p1, 3),
    morph,
    morphed,
    normalDegrees: worstAngle(attr(plain, 'NORMAL'), attr(packed, 'NORMAL')),
    uv: worstDifference(attr(plain, 'TEXCOORD_0'), attr(packed, 'TEXCOORD_0')),
    color: worstDifference(attr(plain, 'COLOR_0'), attr(packed, 'COLOR_0')),
    weight: worstDifference(w0, w1),
    same: {
      triangles: sameTriangles(indices(plain), indices(packed)),
      joints: j0.every((j, i) => w1[i] === 0 || j1[i] === j),
      inverseBind: ibm(plain).join() === ibm(packed).join(),
    },
  };
}

/**
 * The compressed GLB with its views decoded into one plain binary chunk and
 * EXT_meshopt_compression dropped (KHR_mesh_quantization stays), so that
 * the glTF validator, which cannot decode meshopt, checks the decoded data.
 */
export async function decodedGlb(packedBytes) {
  const gltf = await loadGlb(packedBytes.buffer.slice(packedBytes.byteOffset, packedBytes.byteOffset + packedBytes.byteLength));
  const json = structuredClone(gltf.json);
  const parts = [];
  let length = 0;
  json.bufferViews.forEach((bv, i) => {
    const bytes = gltf.views[i]
      ? new Uint8Array(gltf.views[i].buffer)
      : new Uint8Array(gltf.bin.buffer, gltf.bin.byteOffset + (bv.byteOffset || 0), bv.byteLength);
    parts.push([length, bytes]);
    Object.assign(bv, { buffer: 0, byteOffset: length, byteLength: bytes.length });
    delete bv.extensions;
    length = pad4(length + bytes.length);
  });
  json.buffers = [{ byteLength: length }];
  json.extensionsUsed = json.extensionsUsed.filter((e) => e !== MESHOPT);
  json.extensionsRequired = json.extensionsRequired.filter((e) => e !== MESHOPT);
  const bin = new Uint8Array(length);
  for (const [at, bytes] of parts) bin.set(bytes, at);
  return writeGlb(json, bin);
}
