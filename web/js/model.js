/**
 * The skinned, morphable avatar mesh out of a parsed GLB, re-indexed to the
 * skeleton from the API by bone NAME: the GLB's joint list, the skeleton
 * JSON and a Motion's channels may each order bones differently, and names
 * are the one thing they share.
 *
 * Every triangle primitive of every mesh node is read into one mesh, drawn
 * in groups (one per primitive, with its base-colour image). A skinned
 * node's vertices are in its bind pose; another mesh node's are placed by
 * its nodes' rest transforms (rotations and scales included) and ride on
 * the bone at or above it. A joint or node that is not a bone of the
 * skeleton hands its vertices to the bone above it. What cannot be shown
 * is a ModelError: thrown when nothing can be drawn, else listed in
 * `skipped` (points and lines, images in outside files or of other kinds).
 */
import { readAccessor, readImage } from './glb.js';
import { ModelError } from './model-error.js';
import { invertRigid, nodeTree } from './nodes.js';
import { forwardKinematics } from './skeleton.js';

const TRIANGLES = 4;
const DRAWN_IMAGES = new Set(['image/png', 'image/jpeg']);

/** The skeleton bone of each node: its own name's, or the nearest above it's (-1 for none). */
function bonesOfNodes(json, parent, skeleton) {
  const nodes = json.nodes || [];
  const own = nodes.map((n) => skeleton.index.get(n.name) ?? -1);
  return own.map((b, i) => {
    for (let at = i, steps = 0; at >= 0 && steps <= nodes.length; at = parent[at], steps++) if (own[at] >= 0) return own[at];
    return -1;
  });
}

/** Float32Array of an accessor whatever its component type (KHR_mesh_quantization's integers). */
const floats = (gltf, index) => {
  const a = readAccessor(gltf, index);
  return a instanceof Float32Array ? a : Float32Array.from(a);
};

/** The vertex colours glTF draws: the material's baseColorFactor times COLOR_0 (VEC3 or VEC4; 1 when missing). */
function rgb(gltf, prim, count) {
  const factor = gltf.json.materials?.[prim.material]?.pbrMetallicRoughness?.baseColorFactor || [1, 1, 1, 1];
  const index = prim.attributes.COLOR_0;
  const src = index === undefined ? null : floats(gltf, index);
  const width = src ? src.length / count : 0;
  const out = new Float32Array(3 * count);
  for (let v = 0; v < count; v++) {
    for (let k = 0; k < 3; k++) out[3 * v + k] = factor[k] * (src ? src[v * width + k] : 1);
  }
  return out;
}

/** Applies m (and for `dir`, only its 3x3) to count vectors of 3 in place. */
function transform(m, v, dir) {
  for (let o = 0; o < v.length; o += 3) {
    const x = v[o], y = v[o + 1], z = v[o + 2];
    v[o] = m[0] * x + m[4] * y + m[8] * z + (dir ? 0 : m[12]);
    v[o + 1] = m[1] * x + m[5] * y + m[9] * z + (dir ? 0 : m[13]);
    v[o + 2] = m[2] * x + m[6] * y + m[10] * z + (dir ? 0 : m[14]);
  }
}

/** Unit vectors in place (scaled nodes stretch normals). */
function normalise(v) {
  for (let o = 0; o < v.length; o += 3) {
    const len = Math.sqrt(v[o] * v[o] + v[o + 1] * v[o + 1] + v[o + 2] * v[o + 2]) || 1;
    v[o] /= len;
    v[o + 1] /= len;
    v[o + 2] /= len;
  }
}

/** Area-weighted vertex normals of a primitive that has none. */
function faceNormals(positions, indices) {
  const n = new Float32Array(positions.length);
  for (let t = 0; t < indices.length; t += 3) {
    const [a, b, c] = [3 * indices[t], 3 * indices[t + 1], 3 * indices[t + 2]];
    const e1 = [0, 1, 2].map((k) => positions[b + k] - positions[a + k]);
    const e2 = [0, 1, 2].map((k) => positions[c + k] - positions[a + k]);
    const f = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
    for (const v of [a, b, c]) for (let k = 0; k < 3; k++) n[v + k] += f[k];
  }
  normalise(n);
  return n;
}

/** The image index a primitive's material draws with, or -1; an image the page cannot draw is skipped. */
function primImage(gltf, prim, where, skipped) {
  const { json } = gltf;
  const ref = json.materials?.[prim.material]?.pbrMetallicRoughness?.baseColorTexture;
  if (!ref) return -1;
  const source = json.textures?.[ref.index]?.source;
  const image = source === undefined ? null : readImage(gltf, source);
  if (!image || !DRAWN_IMAGES.has(image.mimeType) || (ref.texCoord || 0) !== 0) {
    skipped.push(new ModelError('model_image', { where }, `${where}: its base-colour image is not a PNG or JPEG in the file`));
    return -1;
  }
  return source;
}

/**
 * Joints of one primitive as skeleton bones (4 a vertex): the skin's joints
 * by node, or every vertex on `bone` for a node without a skin.
 */
function primJoints(gltf, at, skin, boneOfNode, bone, count, where) {
  const joints = new Uint8Array(4 * count);
  if (!skin) {
    for (let v = 0; v < count; v++) joints[4 * v] = bone;
    return { joints, weights: new Float32Array(4 * count).map((_, i) => (i % 4 === 0 ? 1 : 0)) };
  }
  if (at.JOINTS_0 === undefined || at.WEIGHTS_0 === undefined) {
    throw new ModelError('model_broken', { message: `${where}: a skinned primitive without JOINTS_0 and WEIGHTS_0` }, `${where}: no JOINTS_0 or WEIGHTS_0`);
  }
  const boneOfJoint = skin.joints.map((node) => {
    const b = boneOfNode[node];
    if (b < 0) {
      const name = gltf.json.nodes[node]?.name ?? `node ${node}`;
      throw new ModelError('model_joint', { name }, `GLB joint ${name} is not a bone of the skeleton, nor under one`);
    }
    return b;
  });
  const src = readAccessor(gltf, at.JOINTS_0);
  for (let i = 0; i < joints.length; i++) joints[i] = boneOfJoint[src[i]] ?? 0;
  return { joints, weights: floats(gltf, at.WEIGHTS_0) };
}

/** One primitive read: its arrays in the bind pose (or at rest), its image and morph offsets by name. */
function readPrimitive(gltf, ctx, nodeIndex, prim, where) {
  const { json } = gltf;
  const node = json.nodes[nodeIndex];
  const mesh = json.meshes[node.mesh];
  const at = prim.attributes || {};
  if (at.POSITION === undefined) throw new ModelError('model_broken', { message: `${where}: no POSITION` }, `${where}: no POSITION`);
  const positions = floats(gltf, at.POSITION);
  const count = positions.length / 3;
  const indices = prim.indices !== undefined ? Uint32Array.from(readAccessor(gltf, prim.indices)) : Uint32Array.from({ length: count }, (_, i) => i);
  if (indices.some((i) => i >= count)) throw new ModelError('model_broken', { message: `${where}: an index past its vertices` }, `${where}: index out of range`);
  const skin = node.skin !== undefined ? json.skins[node.skin] : null;
  const bone = Math.max(ctx.boneOfNode[nodeIndex], 0);
  const normals = at.NORMAL !== undefined ? floats(gltf, at.NORMAL) : null;
  // Target m is named by the mesh's targetNames[m], whichever of the targets move positions.
  const names = mesh.extras?.targetNames || [];
  const morphs = (prim.targets || []).flatMap((t, m) =>
    (t.POSITION === undefined ? [] : [{ name: names[m] ?? `target${m}`, offsets: floats(gltf, t.POSITION) }]));
  if (!skin) {
    // glTF ignores a skinned node's transform; any other mesh is placed by its nodes'.
    const world = ctx.world[nodeIndex];
    transform(world, positions, false);
    if (normals) transform(world, normals, true);
    for (const m of morphs) transform(world, m.offsets, true);
  }
  if (normals) normalise(normals);
  return {
    count,
    positions,
    normals: normals || faceNormals(positions, indices),
    uvs: at.TEXCOORD_0 !== undefined ? floats(gltf, at.TEXCOORD_0) : new Float32Array(2 * count),
    colors: rgb(gltf, prim, count),
    indices,
    ...primJoints(gltf, at, skin, ctx.boneOfNode, bone, count, where),
    morphs,
    image: primImage(gltf, prim, where, ctx.skipped),
  };
}

/** Each bone's inverse bind matrix: a skin's that lists it, else the inverse of its rest matrix. */
function inverseBinds(gltf, boneOfNode, skeleton) {
  const rest = forwardKinematics(skeleton, null);
  const out = rest.map((g) => invertRigid(g));
  const set = new Set();
  for (const skin of gltf.json.skins || []) {
    if (skin.inverseBindMatrices === undefined) continue;
    const ibm = floats(gltf, skin.inverseBindMatrices);
    skin.joints.forEach((node, j) => {
      const b = boneOfNode[node];
      // A joint that is its bone's own node (not one below it) binds it.
      if (b < 0 || set.has(b) || gltf.json.nodes[node].name !== skeleton.bones[b].name) return;
      out[b].set(ibm.subarray(16 * j, 16 * j + 16));
      set.add(b);
    });
  }
  return out;
}

/** Joins the primitives into one mesh: vertices one after another, each primitive a draw group. */
function join(prims, boneCount) {
  const count = prims.reduce((n, p) => n + p.count, 0);
  const nidx = prims.reduce((n, p) => n + p.indices.length, 0);
  const out = {
    count,
    positions: new Float32Array(3 * count),
    normals: new Float32Array(3 * count),
    uvs: new Float32Array(2 * count),
    colors: new Float32Array(3 * count),
    indices: new Uint32Array(nidx),
    joints: new Uint8Array(4 * count),
    weights: new Float32Array(4 * count),
    groups: [],
  };
  const morphs = new Map();
  let v0 = 0;
  let i0 = 0;
  for (const p of prims) {
    for (const [key, width] of [['positions', 3], ['normals', 3], ['uvs', 2], ['colors', 3], ['joints', 4], ['weights', 4]]) {
      out[key].set(p[key].subarray(0, width * p.count), width * v0);
    }
    for (let i = 0; i < p.indices.length; i++) out.indices[i0 + i] = p.indices[i] + v0;
    out.groups.push({ start: i0, count: p.indices.length, image: p.image });
    for (const m of p.morphs) {
      if (!morphs.has(m.name)) morphs.set(m.name, new Float32Array(3 * count));
      morphs.get(m.name).set(m.offsets.subarray(0, 3 * p.count), 3 * v0);
    }
    v0 += p.count;
    i0 += p.indices.length;
  }
  out.morphs = [...morphs].map(([name, offsets]) => ({ name, offsets }));
  if (out.joints.some((j) => j >= boneCount)) throw new Error('a joint past the skeleton');
  return out;
}

/**
 * @param {{json: object, bin: DataView}} gltf from parseGlb or loadGlb
 * @param {ReturnType<import('./skeleton.js').createSkeleton>} skeleton
 * @returns the mesh in the bind pose: positions, normals, uvs, colors
 *   (Float32Array), indices (Uint32Array), joints (skeleton bone indices,
 *   4 per vertex), weights (4 per vertex), morphs [{name, offsets}],
 *   inverseBind (one matrix per skeleton bone), groups [{start, count,
 *   image}] (a run of indices and the index of its image in `images`, -1
 *   for none), images [{bytes, mimeType}] and skipped (ModelErrors).
 */
export function readSkinnedMesh(gltf, skeleton) {
  const { json } = gltf;
  const { parent, world } = nodeTree(json);
  const ctx = { world, boneOfNode: bonesOfNodes(json, parent, skeleton), skipped: [] };
  const prims = [];
  (json.nodes || []).forEach((node, i) => {
    const mesh = node.mesh !== undefined ? json.meshes?.[node.mesh] : null;
    (mesh?.primitives || []).forEach((prim, k) => {
      const where = `meshes[${node.mesh}].primitives[${k}]`;
      if ((prim.mode ?? TRIANGLES) !== TRIANGLES) {
        ctx.skipped.push(new ModelError('model_mode', { where }, `${where}: points or lines, not triangles`));
        return;
      }
      prims.push(readPrimitive(gltf, ctx, i, prim, where));
    });
  });
  if (!prims.length) throw new ModelError('model_no_mesh', {}, 'GLB has no triangle mesh');
  const mesh = join(prims, skeleton.bones.length);
  // The file's images in the order the groups first draw them.
  const images = [];
  const ours = new Map();
  for (const g of mesh.groups) {
    if (g.image < 0) continue;
    if (!ours.has(g.image)) {
      ours.set(g.image, images.length);
      images.push(readImage(gltf, g.image));
    }
    g.image = ours.get(g.image);
  }
  const inverseBind = inverseBinds(gltf, ctx.boneOfNode, skeleton);
  return { ...mesh, inverseBind, images, skipped: ctx.skipped };
}
