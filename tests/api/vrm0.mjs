// A VRM 0.x humanoid written from the format's published layout (glTF 2.0
// binary with extensions.VRM: meta, humanoid.humanBones as {bone, node},
// blendShapeMaster.blendShapeGroups with presetName and binds {mesh,
// index, weight 0..100}), shaped as such files come: the figure faces -Z
// (its left hand on -X), bones are nodes named like a VRoid rig under a
// root node that scales centimetres to metres, the thumb's three joints
// are VRM 0.x's thumbProximal, thumbIntermediate and thumbDistal, weights
// are normalised bytes, joints 16-bit, and one morph target is a sparse
// accessor. The body is boxes, one per bone, each skinned to its bone.
// With opts.texture it has three meshes, two of them with base-colour
// images (TEXTURED). With opts.split the head's box is a second primitive
// of the body's mesh, and the morph targets move its vertices: 'both'
// gives the first primitive the same targets, all zero (as glTF asks),
// 'later' gives it none (as some exporters write). Its proportions are its own (a figure 1.60 m tall), written below in the
// frame a person measures in (facing +Z, left on +X, metres): `natural`.

import { encodePng } from '../browser/png.mjs';

// [VRM 0.x bone name, parent, start (x, y, z), box half-sizes (x, y, z) or
// null, where the box ends (the child's start unless `to` is given)].
const LEFT = [
  ['Shoulder', 'upperChestOrChest', [0.02, 1.30, 0], [0, 0.035, 0.04]],
  ['UpperArm', 'Shoulder', [0.16, 1.31, 0], [0, 0.04, 0.04]],
  ['LowerArm', 'UpperArm', [0.41, 1.31, 0], [0, 0.035, 0.035]],
  ['Hand', 'LowerArm', [0.64, 1.31, 0], [0, 0.013, 0.042], [0.715, 1.31, 0]],
  ['ThumbProximal', 'Hand', [0.655, 1.30, 0.02], [0.008, 0.008, 0.008]],
  ['ThumbIntermediate', 'ThumbProximal', [0.685, 1.295, 0.045], [0.008, 0.008, 0.008]],
  ['ThumbDistal', 'ThumbIntermediate', [0.705, 1.29, 0.062], [0.007, 0.007, 0.007], [0.72, 1.287, 0.075]],
  ...['Index', 'Middle', 'Ring', 'Little'].flatMap((f) => {
    const [x0, x1, x2, tip, z] = {
      Index: [0.72, 0.76, 0.783, 0.80, 0.027], Middle: [0.725, 0.768, 0.794, 0.815, 0.009],
      Ring: [0.72, 0.76, 0.785, 0.805, -0.009], Little: [0.712, 0.742, 0.761, 0.778, -0.026],
    }[f];
    const r = [0, 0.007, 0.007];
    return [
      [`${f}Proximal`, 'Hand', [x0, 1.31, z], r],
      [`${f}Intermediate`, `${f}Proximal`, [x1, 1.31, z], r],
      [`${f}Distal`, `${f}Intermediate`, [x2, 1.31, z], r, [tip, 1.31, z]],
    ];
  }),
  ['UpperLeg', 'hips', [0.085, 0.84, 0], [0.06, 0, 0.06]],
  ['LowerLeg', 'UpperLeg', [0.085, 0.46, 0], [0.05, 0, 0.05]],
  ['Foot', 'LowerLeg', [0.085, 0.07, 0], [0.035, 0.02, 0.03], [0.085, 0.02, 0.08]],
  ['Toes', 'Foot', [0.085, 0.02, 0.11], [0.035, 0.02, 0.02], [0.085, 0.02, 0.15]],
  ['Eye', 'head', [0.03, 1.49, 0.07], null],
];
const CENTRE = [
  ['hips', null, [0, 0.88, 0], [0.14, 0.08, 0.10]],
  ['spine', 'hips', [0, 0.98, 0], [0.13, 0, 0.09]],
  ['chest', 'spine', [0, 1.10, 0], [0.15, 0, 0.10], [0, 1.33, 0]],
  ['neck', 'chest', [0, 1.33, 0], [0.05, 0, 0.05]],
  ['head', 'neck', [0, 1.41, 0], [0.085, 0, 0.10], [0, 1.60, 0]],
];

// The figure's bones by our (VRM 1.0) names: start in the natural frame.
export function naturalBones() {
  const out = {};
  for (const [name, , start] of CENTRE) out[name] = start;
  for (const side of ['left', 'right']) {
    const sx = side === 'left' ? 1 : -1;
    for (const [name, , start] of LEFT) {
      const ours = { ThumbProximal: 'ThumbMetacarpal', ThumbIntermediate: 'ThumbProximal' }[name] ?? name;
      out[`${side}${ours}`] = [sx * start[0], start[1], start[2]];
    }
  }
  return out;
}

// The textured figure's (makeVrm0({texture: true})) two more meshes: the
// chest and spine boxes in a shirt whose image is in the GLB (left half
// blue, right half yellow), the hips' box in a belt whose image is a data
// URI (grey), times a pink baseColorFactor.
export const SHIRT_BLUE = [30, 90, 230];
export const SHIRT_YELLOW = [240, 200, 30];
export const TEXTURED = [
  { name: 'Shirt', bones: ['chest', 'spine'], factor: [1, 1, 1, 1],
    png: () => encodePng(8, 8, (x) => (x < 4 ? SHIRT_BLUE : SHIRT_YELLOW)) },
  { name: 'Belt', bones: ['hips'], factor: [1, 0.5, 0.5, 1], uri: true,
    png: () => encodePng(4, 4, () => [200, 200, 200]) },
];

// Every bone: { name (VRM 0.x), node name, parent bone name, natural start,
// box, box end }.
function bones() {
  const list = CENTRE.map(([name, parent, start, box, to]) => ({ name, node: `J_Bip_C_${name}`, parent, start, box, to }));
  for (const side of ['left', 'right']) {
    const sx = side === 'left' ? 1 : -1;
    const flip = (p) => p && [sx * p[0], p[1], p[2]];
    for (const [name, parent, start, box, to] of LEFT) {
      const p = parent === 'upperChestOrChest' ? 'chest' : /^[A-Z]/.test(parent) ? `${side}${parent}` : parent;
      list.push({ name: `${side}${name}`, node: `J_Bip_${side[0].toUpperCase()}_${name}`, parent: p,
        start: flip(start), box, to: flip(to) });
    }
  }
  return list;
}

// The file's frame: facing -Z, so x and z change sign.
const toFile = (p) => [-p[0], p[1], -p[2]];

// An axis-aligned box around the segment a..b grown by half-sizes h, each
// face its own normal: 4 vertices and 2 triangles per face, or with `step`
// (metres) a grid of quads no larger than that. A face's vertices run row
// by row, each row the other way (so one quad gives today's 4 corners).
function box(a, b, h, step) {
  const lo = [0, 1, 2].map((k) => Math.min(a[k], b[k]) - h[k]);
  const hi = [0, 1, 2].map((k) => Math.max(a[k], b[k]) + h[k]);
  const pos = [];
  const nrm = [];
  const idx = [];
  for (let axis = 0; axis < 3; axis++) {
    for (const sgn of [-1, 1]) {
      const u = (axis + 1) % 3;
      const v = (axis + 2) % 3;
      const base = pos.length / 3;
      const nu = step ? Math.max(1, Math.ceil((hi[u] - lo[u]) / step)) : 1;
      const nv = step ? Math.max(1, Math.ceil((hi[v] - lo[v]) / step)) : 1;
      const at = (i, j) => base + j * (nu + 1) + (j % 2 ? nu - i : i);
      for (let j = 0; j <= nv; j++) {
        for (let k = 0; k <= nu; k++) {
          const i = j % 2 ? nu - k : k;
          const p = [0, 0, 0];
          p[axis] = sgn > 0 ? hi[axis] : lo[axis];
          p[u] = lo[u] + ((hi[u] - lo[u]) * i) / nu;
          p[v] = lo[v] + ((hi[v] - lo[v]) * j) / nv;
          pos.push(...p);
          const n = [0, 0, 0];
          n[axis] = sgn;
          nrm.push(...n);
        }
      }
      // Counter-clockwise seen from outside.
      for (let j = 0; j < nv; j++) {
        for (let i = 0; i < nu; i++) {
          const [p0, p1, p2, p3] = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
          if (sgn > 0) idx.push(p0, p1, p2, p0, p2, p3);
          else idx.push(p0, p2, p1, p0, p3, p2);
        }
      }
    }
  }
  return { pos, nrm, idx };
}

// The GLB container of a glTF JSON document and its binary chunk.
export function pack(json, bin) {
  const text = Buffer.from(JSON.stringify(json));
  const jpad = Buffer.concat([text, Buffer.alloc((4 - (text.length % 4)) % 4, 0x20)]);
  const bpad = Buffer.concat([bin, Buffer.alloc((4 - (bin.length % 4)) % 4)]);
  const head = Buffer.alloc(12);
  head.writeUInt32LE(0x46546c67, 0);
  head.writeUInt32LE(2, 4);
  head.writeUInt32LE(12 + 8 + jpad.length + 8 + bpad.length, 8);
  const ch = (len, type) => { const b = Buffer.alloc(8); b.writeUInt32LE(len, 0); b.writeUInt32LE(type, 4); return b; };
  return Buffer.concat([head, ch(jpad.length, 0x4e4f534a), jpad, ch(bpad.length, 0x004e4942), bpad]);
}

// 4x4 column-major helpers for the inverse bind matrices.
const scaleTranslate = (s, t) => [s, 0, 0, 0, 0, s, 0, 0, 0, 0, s, 0, t[0], t[1], t[2], 1];

// Mixamo's name of a VRM 0.x bone (a glTF humanoid without VRM, as
// Mixamo's FBX converted to glTF names its nodes).
function mixamoName(name) {
  const side = /^left/.test(name) ? 'Left' : /^right/.test(name) ? 'Right' : '';
  const rest = side ? name.slice(side.length) : name;
  const finger = /^(Thumb|Index|Middle|Ring|Little)(Proximal|Intermediate|Distal)$/.exec(rest);
  const map = { hips: 'Hips', spine: 'Spine', chest: 'Spine1', neck: 'Neck', head: 'Head', Shoulder: 'Shoulder',
    UpperArm: 'Arm', LowerArm: 'ForeArm', Hand: 'Hand', UpperLeg: 'UpLeg', LowerLeg: 'Leg', Foot: 'Foot', Toes: 'ToeBase', Eye: 'Eye' };
  const base = finger
    ? `Hand${finger[1] === 'Little' ? 'Pinky' : finger[1]}${{ Proximal: 1, Intermediate: 2, Distal: 3 }[finger[2]]}`
    : map[rest];
  return `mixamorig:${side}${base}`;
}

// Builds the VRM 0.x file. opts.drop: VRM 0.x bone names left out of
// humanBones; opts.mixamo: no VRM extension, the nodes named as Mixamo's;
// opts.rename: {VRM 0.x bone name: node name} for some nodes; opts.step:
// the boxes' faces as grids of quads at most that many metres wide (skin
// to measure contacts on, not only corners; no texture with it).
// Returns a Buffer.
export function makeVrm0(opts = {}) {
  const list = bones();
  const CM = 100;
  const chunks = [];
  let binLen = 0;
  const views = [];
  const accessors = [];
  const add = (typed, target) => {
    const buf = Buffer.from(typed.buffer, typed.byteOffset, typed.byteLength);
    const pad = (4 - (binLen % 4)) % 4;
    if (pad) { chunks.push(Buffer.alloc(pad)); binLen += pad; }
    views.push({ buffer: 0, byteOffset: binLen, byteLength: buf.length, ...(target ? { target } : {}) });
    chunks.push(buf);
    binLen += buf.length;
    return views.length - 1;
  };
  const accessor = (a) => { accessors.push(a); return accessors.length - 1; };

  // Nodes: the root in centimetres, then one node per bone (translation
  // from its parent, in centimetres), then the mesh node.
  const nodes = [{ name: 'Armature', scale: [1 / CM, 1 / CM, 1 / CM], children: [] }];
  const index = new Map();
  for (const b of list) {
    index.set(b.name, nodes.length);
    const parentStart = b.parent ? list.find((x) => x.name === b.parent).start : [0, 0, 0];
    const t = toFile(b.start).map((x, k) => (x - toFile(parentStart)[k]) * CM);
    const named = opts.rename?.[b.name] ?? (opts.mixamo ? mixamoName(b.name) : b.node);
    nodes.push({ name: named, translation: t, children: [] });
    (b.parent ? nodes[index.get(b.parent)] : nodes[0]).children.push(nodes.length - 1);
  }
  for (const n of nodes) if (!n.children.length) delete n.children;

  // The mesh: a box per bone with a box, skinned to it with weight 1. With
  // opts.texture the torso's boxes are two meshes of their own (see
  // TEXTURED), each face mapped onto the whole of its image.
  const groups = [0, 1, 2, 3].map(() => ({ pos: [], nrm: [], idx: [], uv: [], joints: [], weights: [] }));
  const HEAD = 3; // the head's group, with opts.split
  const jointNodes = list.map((b) => index.get(b.name));
  list.forEach((b, j) => {
    if (!b.box) return;
    // The box runs to the next joint of the bone's own chain.
    const child = list.find((x) => x.parent === b.name && !/UpperLeg|Shoulder|Eye/.test(x.name));
    const end = b.to ?? (child ? child.start : b.start);
    const bx = box(toFile(b.start), toFile(end), b.box, opts.step);
    const g = groups[opts.split && b.name === 'head' ? HEAD : opts.texture ? TEXTURED.findIndex((t) => t.bones.includes(b.name)) + 1 : 0];
    const base = g.pos.length / 3;
    g.pos.push(...bx.pos);
    g.nrm.push(...bx.nrm);
    g.idx.push(...bx.idx.map((i) => i + base));
    for (let v = 0; v < bx.pos.length / 3; v++) {
      g.joints.push(j, 0, 0, 0);
      g.weights.push(255, 0, 0, 0);
      g.uv.push(...[[0, 1], [1, 1], [1, 0], [0, 0]][v % 4]);
    }
  });
  const attributes = (g) => {
    const n = g.pos.length / 3;
    const lo = [0, 1, 2].map((k) => Math.min(...g.pos.filter((_, i) => i % 3 === k)));
    const hi = [0, 1, 2].map((k) => Math.max(...g.pos.filter((_, i) => i % 3 === k)));
    return {
      POSITION: accessor({ bufferView: add(new Float32Array(g.pos), 34962), componentType: 5126, count: n, type: 'VEC3', min: lo, max: hi }),
      NORMAL: accessor({ bufferView: add(new Float32Array(g.nrm), 34962), componentType: 5126, count: n, type: 'VEC3' }),
      JOINTS_0: accessor({ bufferView: add(new Uint16Array(g.joints), 34962), componentType: 5123, count: n, type: 'VEC4' }),
      WEIGHTS_0: accessor({ bufferView: add(new Uint8Array(g.weights), 34962), componentType: 5121, normalized: true, count: n, type: 'VEC4' }),
    };
  };
  const indices = (g) => accessor({ bufferView: add(new Uint16Array(g.idx), 34963), componentType: 5123, count: g.idx.length, type: 'SCALAR' });
  const body = attributes(groups[0]);
  const aIdx = indices(groups[0]);
  const { pos, joints } = groups[opts.split ? HEAD : 0];
  const count = pos.length / 3;

  // Morph targets on the head's box: 0 opens the mouth (the front face's
  // lower corners down), 1 closes the eyes (the front face's upper corners
  // down, both sides at once), 2 smiles (the lower corners out and up).
  // Target 1 is sparse: only its moved vertices are listed.
  const head = list.findIndex((b) => b.name === 'head');
  const headVerts = [];
  for (let v = 0; v < count; v++) if (joints[4 * v] === head && pos[3 * v + 2] < -0.09) headVerts.push(v);
  const minY = Math.min(...headVerts.map((v) => pos[3 * v + 1]));
  const targets = [new Float32Array(3 * count), new Float32Array(3 * count), new Float32Array(3 * count)];
  const blink = [];
  for (const v of headVerts) {
    const low = pos[3 * v + 1] < minY + 0.01;
    if (low) {
      targets[0][3 * v + 1] = -0.012;
      targets[2][3 * v] = 0.004 * Math.sign(pos[3 * v]);
      targets[2][3 * v + 1] = 0.006;
    } else {
      blink.push(v);
    }
  }
  const aT0 = accessor({ bufferView: add(targets[0]), componentType: 5126, count, type: 'VEC3', min: [0, -0.012, 0], max: [0, 0, 0] });
  const aT1 = accessor({
    componentType: 5126, count, type: 'VEC3', min: [0, -0.006, 0], max: [0, 0, 0],
    sparse: {
      count: blink.length,
      indices: { bufferView: add(new Uint16Array(blink)), componentType: 5123 },
      values: { bufferView: add(new Float32Array(blink.flatMap(() => [0, -0.006, 0]))) },
    },
  });
  const aT2 = accessor({ bufferView: add(targets[2]), componentType: 5126, count, type: 'VEC3', min: [-0.004, 0, 0], max: [0.004, 0.006, 0] });

  // Inverse bind matrices: the inverse of each joint's world matrix (the
  // root's scale times the translations), so the mesh is bound where it is.
  const ibm = [];
  for (const b of list) ibm.push(...scaleTranslate(CM, toFile(b.start).map((x) => -x * CM)));
  const aIbm = accessor({ bufferView: add(new Float32Array(ibm)), componentType: 5126, count: list.length, type: 'MAT4' });

  const morphed = [{ POSITION: aT0 }, { POSITION: aT1 }, { POSITION: aT2 }];
  const primitives = [{ attributes: body, indices: aIdx, material: 0, targets: morphed }];
  if (opts.split) {
    const zero = accessor({ bufferView: add(new Float32Array(groups[0].pos.length)), componentType: 5126,
      count: groups[0].pos.length / 3, type: 'VEC3', min: [0, 0, 0], max: [0, 0, 0] });
    primitives[0].targets = opts.split === 'both' ? morphed.map(() => ({ POSITION: zero })) : undefined;
    primitives.push({ attributes: attributes(groups[HEAD]), indices: indices(groups[HEAD]), material: 0, targets: morphed });
  }
  nodes.push({ name: 'Body', mesh: 0, skin: 0 });
  const drop = new Set(opts.drop ?? []);
  const json = {
    asset: { version: '2.0', generator: 'zhest tests/api/vrm0.mjs' },
    extensionsUsed: ['VRM'],
    scene: 0,
    scenes: [{ nodes: [0, nodes.length - 1] }],
    nodes,
    meshes: [{
      name: 'Body',
      primitives,
      extras: { targetNames: ['Fcl_MTH_A', 'Fcl_EYE_Close', 'Fcl_MTH_Joy'] },
    }],
    materials: [{ name: 'Skin', pbrMetallicRoughness: { baseColorFactor: [0.9, 0.7, 0.6, 1], metallicFactor: 0 } }],
    skins: [{ joints: jointNodes, inverseBindMatrices: aIbm, skeleton: index.get('hips') }],
    accessors,
    bufferViews: views,
    buffers: [{ byteLength: binLen }],
    extensions: {
      VRM: {
        specVersion: '0.0',
        meta: { title: 'Box figure', version: '1', author: 'zhest tests', licenseName: 'CC0' },
        humanoid: {
          humanBones: list.filter((b) => !drop.has(b.name)).map((b) => ({ bone: b.name, node: index.get(b.name), useDefaultValues: true })),
        },
        blendShapeMaster: {
          blendShapeGroups: [
            { name: 'A', presetName: 'a', binds: [{ mesh: 0, index: 0, weight: 100 }], materialValues: [] },
            { name: 'Blink', presetName: 'blink', binds: [{ mesh: 0, index: 1, weight: 100 }], materialValues: [] },
            { name: 'Joy', presetName: 'joy', binds: [{ mesh: 0, index: 2, weight: 100 }], materialValues: [] },
            { name: 'Neutral', presetName: 'neutral', binds: [], materialValues: [] },
          ],
        },
      },
    },
  };
  if (opts.texture) {
    TEXTURED.forEach((t, k) => {
      const g = groups[k + 1];
      const uv = accessor({ bufferView: add(new Float32Array(g.uv), 34962), componentType: 5126, count: g.uv.length / 2, type: 'VEC2' });
      json.meshes.push({ name: t.name, primitives: [{ attributes: { ...attributes(g), TEXCOORD_0: uv }, indices: indices(g), material: k + 1 }] });
      json.nodes.push({ name: t.name, mesh: k + 1, skin: 0 });
      json.scenes[0].nodes.push(json.nodes.length - 1);
      json.materials.push({ name: t.name, pbrMetallicRoughness: { baseColorFactor: t.factor, baseColorTexture: { index: k } } });
      json.textures = [...(json.textures ?? []), { source: k }];
      const png = t.png();
      json.images = [...(json.images ?? []), t.uri
        ? { uri: `data:image/png;base64,${png.toString('base64')}` }
        : { bufferView: add(new Uint8Array(png)), mimeType: 'image/png' }];
    });
    json.buffers[0].byteLength = binLen;
  }
  if (opts.mixamo) {
    delete json.extensions;
    delete json.extensionsUsed;
  }
  return pack(json, Buffer.concat(chunks));
}

// A GLB with its vertex and index views compressed by the meshoptimizer
// package's encoder (EXT_meshopt_compression, as gltfpack writes it): each
// view bound to a target becomes compressed bytes in buffer 0 and a view
// of the fallback buffer 1, which holds nothing; the rest is copied.
export async function compressGlb(buf) {
  const { MeshoptEncoder } = await import('meshoptimizer');
  await MeshoptEncoder.ready;
  const jlen = buf.readUInt32LE(12);
  const json = JSON.parse(buf.subarray(20, 20 + jlen).toString('utf8'));
  const bin = buf.subarray(28 + jlen, 28 + jlen + buf.readUInt32LE(20 + jlen));
  const SIZE = { 5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4 };
  const WIDTH = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT4: 16 };
  const parts = [];
  let length = 0;
  let fallback = 0;
  const append = (bytes) => {
    const at = length;
    parts.push(Buffer.from(bytes), Buffer.alloc((4 - (bytes.length % 4)) % 4));
    length += bytes.length + ((4 - (bytes.length % 4)) % 4);
    return at;
  };
  json.bufferViews = json.bufferViews.map((bv, i) => {
    const bytes = bin.subarray(bv.byteOffset ?? 0, (bv.byteOffset ?? 0) + bv.byteLength);
    const acc = json.accessors.find((a) => a.bufferView === i);
    if (!bv.target || !acc) return { ...bv, byteOffset: append(bytes) };
    const size = SIZE[acc.componentType] * WIDTH[acc.type];
    const mode = bv.target === 34963 ? 'TRIANGLES' : 'ATTRIBUTES';
    const packed = MeshoptEncoder.encodeGltfBuffer(new Uint8Array(bytes), acc.count, size, mode);
    const ext = { buffer: 0, byteOffset: append(packed), byteLength: packed.length, byteStride: size, count: acc.count, mode };
    const view = { buffer: 1, byteOffset: fallback, byteLength: bv.byteLength, ...(mode === 'ATTRIBUTES' ? { byteStride: size } : {}),
      target: bv.target, extensions: { EXT_meshopt_compression: ext } };
    fallback += bv.byteLength + ((4 - (bv.byteLength % 4)) % 4);
    return view;
  });
  json.buffers = [{ byteLength: length }, { byteLength: fallback, extensions: { EXT_meshopt_compression: { fallback: true } } }];
  json.extensionsUsed = [...(json.extensionsUsed ?? []), 'EXT_meshopt_compression'];
  json.extensionsRequired = [...(json.extensionsRequired ?? []), 'EXT_meshopt_compression'];
  return pack(json, Buffer.concat(parts));
}
