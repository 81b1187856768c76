// A tiny skinned GLB built in memory for the web module tests: a two-bone
// arm ("root" at the origin, "arm" starting at x = 1) and three vertices,
// written with the awkward-but-legal layouts a GLB may use (interleaved
// attributes with a byteStride, normalized unsigned-byte weights, 16-bit
// indices, joints listed in a different order from the skeleton); and the
// GLB container writer that tests/api/glbforms.mjs uses too.
export const SKELETON = {
  bones: [
    { name: 'root', parent: -1, offset: [0, 0, 0], tail: [1, 0, 0], order: 'ZXY' },
    { name: 'arm', parent: 0, offset: [1, 0, 0], tail: [1, 0, 0], order: 'XYZ' },
  ],
};

/** Vertex 0 on the root, vertex 1 on the arm, vertex 2 half and half. */
export const POSITIONS = [0.5, 0, 0, 2, 0, 0, 1, 0.1, 0];
const NORMALS = [0, 1, 0, 0, 1, 0, 0, 0, 1];
/** Skin joint 0 is node 1 ("arm"), joint 1 is node 0 ("root"). */
const JOINTS = [1, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0];
const WEIGHTS = [255, 0, 0, 0, 255, 0, 0, 0, 128, 127, 0, 0];
export const MORPH = [0, 0, 0, 0, 0.5, 0, 0, 0, 0];

/** The inverse bind matrices of SKELETON's rest pose, in skin joint order (arm, root). */
const IBM = [
  [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -1, 0, 0, 1],
  [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1],
];

export function makeGlb() {
  const bin = new ArrayBuffer(512);
  const view = new DataView(bin);
  // Interleaved position + normal, 24 bytes a vertex, at offset 16 (after padding).
  for (let v = 0; v < 3; v++) {
    for (let k = 0; k < 3; k++) {
      view.setFloat32(16 + 24 * v + 4 * k, POSITIONS[3 * v + k], true);
      view.setFloat32(16 + 24 * v + 12 + 4 * k, NORMALS[3 * v + k], true);
    }
  }
  new Uint8Array(bin, 96, 12).set(JOINTS);
  new Uint8Array(bin, 108, 12).set(WEIGHTS);
  new Uint16Array(bin, 120, 3).set([0, 1, 2]);
  new Float32Array(bin, 128, 32).set(IBM.flat());
  new Float32Array(bin, 256, 9).set(MORPH);
  const json = {
    asset: { version: '2.0' },
    buffers: [{ byteLength: 512 }],
    bufferViews: [
      { buffer: 0, byteOffset: 16, byteLength: 72, byteStride: 24 },
      { buffer: 0, byteOffset: 96, byteLength: 12 },
      { buffer: 0, byteOffset: 108, byteLength: 12 },
      { buffer: 0, byteOffset: 120, byteLength: 6 },
      { buffer: 0, byteOffset: 128, byteLength: 128 },
      { buffer: 0, byteOffset: 256, byteLength: 36 },
    ],
    accessors: [
      { bufferView: 0, byteOffset: 0, componentType: 5126, count: 3, type: 'VEC3' },
      { bufferView: 0, byteOffset: 12, componentType: 5126, count: 3, type: 'VEC3' },
      { bufferView: 1, componentType: 5121, count: 3, type: 'VEC4' },
      { bufferView: 2, componentType: 5121, normalized: true, count: 3, type: 'VEC4' },
      { bufferView: 3, componentType: 5123, count: 3, type: 'SCALAR' },
      { bufferView: 4, componentType: 5126, count: 2, type: 'MAT4' },
      { bufferView: 5, componentType: 5126, count: 3, type: 'VEC3' },
    ],
    nodes: [
      { name: 'root', children: [1] },
      { name: 'arm', translation: [1, 0, 0] },
      { name: 'avatar', mesh: 0, skin: 0 },
    ],
    skins: [{ joints: [1, 0], inverseBindMatrices: 5 }],
    meshes: [{
      primitives: [{ attributes: { POSITION: 0, NORMAL: 1, JOINTS_0: 2, WEIGHTS_0: 3 }, indices: 4, targets: [{ POSITION: 6 }] }],
      extras: { targetNames: ['jawOpen'] },
    }],
  };
  return writeGlb(json, new Uint8Array(bin)).buffer;
}

/**
 * A GLB file (Uint8Array): the header, `json` (an object) as the JSON chunk
 * padded with spaces to 4 bytes, and the bytes `bin` as the BIN chunk.
 */
export function writeGlb(json, bin) {
  const text = new TextEncoder().encode(JSON.stringify(json));
  const jsonLength = (text.length + 3) & ~3;
  const out = new Uint8Array(12 + 8 + jsonLength + 8 + bin.byteLength);
  const dv = new DataView(out.buffer);
  dv.setUint32(0, 0x46546c67, true);
  dv.setUint32(4, 2, true);
  dv.setUint32(8, out.length, true);
  dv.setUint32(12, jsonLength, true);
  dv.setUint32(16, 0x4e4f534a, true);
  out.fill(0x20, 20, 20 + jsonLength);
  out.set(text, 20);
  dv.setUint32(20 + jsonLength, bin.byteLength, true);
  dv.setUint32(24 + jsonLength, 0x004e4942, true);
  out.set(bin, 28 + jsonLength);
  return out;
}

/**
 * The arm of makeGlb as a file from another tool would carry it: its
 * skinned mesh, a vertex bound to a twist joint the skeleton does not
 * have (node "armTwist" under "arm"), the morph a sparse accessor, a
 * camera rig of nodes that are no bones; and a second mesh, not skinned,
 * on node "hat" under "arm" (translation (0, 1, 0), turned 90° about Z,
 * scaled by 0.5), whose triangle is quantised (KHR_mesh_quantization:
 * SHORT positions, normalised BYTE normals, normalised UNSIGNED_BYTE
 * texture coordinates) and drawn with a PNG image (`png`), plus a line
 * primitive, which the page cannot draw. `edit(json)` may change the
 * document before it is packed.
 */
export function makeSceneGlb(png, edit = () => {}) {
  const chunks = [];
  let length = 0;
  const views = [];
  const view = (typed, byteStride) => {
    const bytes = new Uint8Array(typed.buffer, typed.byteOffset, typed.byteLength);
    length = (length + 3) & ~3;
    views.push({ buffer: 0, byteOffset: length, byteLength: bytes.length, ...(byteStride ? { byteStride } : {}) });
    chunks.push([length, bytes]);
    length += bytes.length;
    return views.length - 1;
  };
  const accessors = [];
  const accessor = (a) => accessors.push(a) - 1;
  const pos = accessor({ bufferView: view(new Float32Array(POSITIONS)), componentType: 5126, count: 3, type: 'VEC3', min: [0.5, 0, 0], max: [2, 0.1, 0] });
  const nrm = accessor({ bufferView: view(new Float32Array(NORMALS)), componentType: 5126, count: 3, type: 'VEC3' });
  // Joint 2 is the twist joint; vertex 1 is bound to it.
  const jnt = accessor({ bufferView: view(new Uint8Array([1, 0, 0, 0, 2, 0, 0, 0, 0, 1, 0, 0])), componentType: 5121, count: 3, type: 'VEC4' });
  const wgt = accessor({ bufferView: view(new Uint8Array(WEIGHTS)), componentType: 5121, normalized: true, count: 3, type: 'VEC4' });
  const idx = accessor({ bufferView: view(new Uint16Array([0, 1, 2])), componentType: 5123, count: 3, type: 'SCALAR' });
  const ibm = accessor({ bufferView: view(new Float32Array([...IBM.flat(), ...IBM[0]])), componentType: 5126, count: 3, type: 'MAT4' });
  const morph = accessor({
    componentType: 5126, count: 3, type: 'VEC3', min: [0, 0, 0], max: [0, 0.5, 0],
    sparse: { count: 1, indices: { bufferView: view(new Uint8Array([1, 0, 0, 0])), componentType: 5121 }, values: { bufferView: view(new Float32Array([0, 0.5, 0])) } },
  });
  // Each quantised element padded to 4 bytes, as the extension asks.
  const hatPos = accessor({ bufferView: view(new Int16Array([0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0]), 8), componentType: 5122, count: 3, type: 'VEC3', min: [0, 0, 0], max: [2, 2, 0] });
  const hatNrm = accessor({ bufferView: view(new Int8Array([0, 0, 127, 0, 0, 0, 127, 0, 0, 0, 127, 0]), 4), componentType: 5120, normalized: true, count: 3, type: 'VEC3' });
  const hatUv = accessor({ bufferView: view(new Uint8Array([0, 0, 255, 0, 0, 255, 0, 0])), componentType: 5121, normalized: true, count: 3, type: 'VEC2' });
  const image = view(png);
  const s = Math.SQRT1_2;
  const json = {
    asset: { version: '2.0' },
    extensionsUsed: ['KHR_mesh_quantization'],
    extensionsRequired: ['KHR_mesh_quantization'],
    buffers: [{ byteLength: length }],
    bufferViews: views,
    accessors,
    nodes: [
      { name: 'root', children: [1] },
      { name: 'arm', translation: [1, 0, 0], children: [3, 4] },
      { name: 'avatar', mesh: 0, skin: 0 },
      { name: 'armTwist', translation: [0.5, 0, 0] },
      { name: 'hat', translation: [0, 1, 0], rotation: [0, 0, s, s], scale: [0.5, 0.5, 0.5], mesh: 1 },
      { name: 'cameraRig', children: [6], translation: [0, 5, 5] },
      { name: 'camera' },
    ],
    scenes: [{ nodes: [0, 2, 5] }],
    skins: [{ joints: [1, 0, 3], inverseBindMatrices: ibm }],
    materials: [{ pbrMetallicRoughness: { baseColorFactor: [1, 0.5, 0.25, 1], baseColorTexture: { index: 0 } } }],
    textures: [{ source: 0 }],
    images: [{ bufferView: image, mimeType: 'image/png' }],
    meshes: [
      { primitives: [{ attributes: { POSITION: pos, NORMAL: nrm, JOINTS_0: jnt, WEIGHTS_0: wgt }, indices: idx, targets: [{ POSITION: morph }] }],
        extras: { targetNames: ['jawOpen'] } },
      { primitives: [
        { attributes: { POSITION: hatPos, NORMAL: hatNrm, TEXCOORD_0: hatUv }, material: 0 },
        { attributes: { POSITION: hatPos }, mode: 1 },
      ] },
    ],
  };
  const bin = new Uint8Array((length + 3) & ~3);
  for (const [at, bytes] of chunks) bin.set(bytes, at);
  edit(json);
  return writeGlb(json, bin).buffer;
}
