// A small glTF 2.0 binary reader for the meaning check: the first mesh
// primitive's positions, joints, weights and morph targets, and the skin's
// joint names and inverse bind matrices. Written from the glTF spec, shares
// nothing with web/js or the server's writer.

const COMPONENTS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT4: 16 };
const TYPED = {
  5121: [Uint8Array, 1, 255], 5123: [Uint16Array, 2, 65535],
  5125: [Uint32Array, 4, 0], 5126: [Float32Array, 4, 0],
};

// Reads accessor `index` into a Float32Array (normalized integers scaled
// to 0..1, others converted), `count * components` long.
function readAccessor(json, bin, index) {
  const acc = json.accessors[index];
  const view = json.bufferViews[acc.bufferView];
  const n = COMPONENTS[acc.type];
  const [Typed, size, max] = TYPED[acc.componentType];
  const stride = view.byteStride || n * size;
  const base = (view.byteOffset || 0) + (acc.byteOffset || 0);
  const out = new Float32Array(acc.count * n);
  const dv = new DataView(bin.buffer, bin.byteOffset, bin.byteLength);
  for (let i = 0; i < acc.count; i++) {
    for (let c = 0; c < n; c++) {
      const at = base + i * stride + c * size;
      let v;
      if (Typed === Float32Array) v = dv.getFloat32(at, true);
      else if (Typed === Uint8Array) v = dv.getUint8(at);
      else if (Typed === Uint16Array) v = dv.getUint16(at, true);
      else v = dv.getUint32(at, true);
      if (acc.normalized && max) v /= max;
      out[i * n + c] = v;
    }
  }
  return out;
}

// Parses a GLB buffer. Returns { positions, joints, weights, count,
// morphs: {name: Float32Array deltas}, jointNames, inverseBind: [16-array
// column-major per joint] }.
export function parseGlb(buf) {
  const dv = new DataView(buf.buffer, buf.byteOffset, buf.byteLength);
  if (dv.getUint32(0, true) !== 0x46546c67) throw new Error('not a GLB file');
  let off = 12;
  let json = null;
  let bin = null;
  while (off < buf.byteLength) {
    const len = dv.getUint32(off, true);
    const type = dv.getUint32(off + 4, true);
    const chunk = buf.subarray(off + 8, off + 8 + len);
    if (type === 0x4e4f534a) json = JSON.parse(Buffer.from(chunk).toString('utf8'));
    else if (type === 0x004e4942) bin = chunk;
    off += 8 + len;
  }
  const prim = json.meshes[0].primitives[0];
  const names = json.meshes[0].extras?.targetNames ?? [];
  const morphs = {};
  (prim.targets ?? []).forEach((t, i) => { morphs[names[i] ?? `t${i}`] = readAccessor(json, bin, t.POSITION); });
  const skin = json.skins[0];
  const ibm = readAccessor(json, bin, skin.inverseBindMatrices);
  const positions = readAccessor(json, bin, prim.attributes.POSITION);
  return {
    positions,
    count: positions.length / 3,
    joints: readAccessor(json, bin, prim.attributes.JOINTS_0),
    weights: readAccessor(json, bin, prim.attributes.WEIGHTS_0),
    morphs,
    jointNames: skin.joints.map((j) => json.nodes[j].name),
    inverseBind: skin.joints.map((_, i) => Array.from(ibm.subarray(i * 16, i * 16 + 16))),
  };
}
