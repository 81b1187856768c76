/**
 * The skinned, morphable avatar mesh out of a parsed GLB, re-indexed to the
 * skeleton from the API by bone NAME: the GLB's joint list, the skeleton
 * JSON and a Motion's channels may each order bones differently, and names
 * are the one thing they share.
 */
import { create } from './mat4.js';
import { readAccessor } from './glb.js';

/** The first node that carries both a mesh and a skin. */
function skinnedNode(json) {
  const node = (json.nodes || []).find((n) => n.mesh !== undefined && n.skin !== undefined);
  if (!node) throw new Error('GLB has no skinned mesh node');
  return node;
}

/**
 * The bytes and MIME type of the primitive's base-colour texture image, when
 * it has one stored in the GLB, else null.
 */
function baseColorImage(gltf, prim) {
  const { json, bin } = gltf;
  const ref = json.materials?.[prim.material]?.pbrMetallicRoughness?.baseColorTexture;
  const image = ref && json.images?.[json.textures[ref.index].source];
  if (!image || image.bufferView === undefined) return null;
  const bv = json.bufferViews[image.bufferView];
  return { bytes: new Uint8Array(bin.buffer, bin.byteOffset + (bv.byteOffset || 0), bv.byteLength), mimeType: image.mimeType };
}

/** COLOR_0 may be VEC3 or VEC4; the renderer wants RGB. */
function rgb(gltf, index, count) {
  const src = readAccessor(gltf, index);
  const width = src.length / count;
  if (width === 3) return src;
  const out = new Float32Array(3 * count);
  for (let v = 0; v < count; v++) out.set(src.subarray(v * width, v * width + 3), 3 * v);
  return out;
}

/**
 * @param {{json: object, bin: DataView}} gltf from parseGlb or loadGlb
 * @param {ReturnType<import('./skeleton.js').createSkeleton>} skeleton
 * @returns the mesh in the bind pose: positions, normals, uvs, colors
 *   (Float32Array), indices (Uint32Array), joints (skeleton bone indices,
 *   4 per vertex), weights (4 per vertex), morphs [{name, offsets}] and
 *   inverseBind (one matrix per skeleton bone, identity for bones the skin
 *   does not list) and image (see baseColorImage).
 */
export function readSkinnedMesh(gltf, skeleton) {
  const { json } = gltf;
  const node = skinnedNode(json);
  const mesh = json.meshes[node.mesh];
  const skin = json.skins[node.skin];
  const prim = mesh.primitives[0];
  const at = prim.attributes;
  for (const name of ['POSITION', 'NORMAL', 'JOINTS_0', 'WEIGHTS_0']) {
    if (at[name] === undefined) throw new Error(`GLB mesh has no ${name}`);
  }
  if (prim.indices === undefined) throw new Error('GLB mesh has no indices');

  const positions = readAccessor(gltf, at.POSITION);
  const count = positions.length / 3;

  // Skin joint j is GLB node skin.joints[j]; find that node's bone by name.
  const boneOfJoint = skin.joints.map((nodeIndex) => {
    const name = json.nodes[nodeIndex].name;
    const bone = skeleton.index.get(name);
    if (bone === undefined) throw new Error(`GLB joint ${name} is not a bone of the skeleton`);
    return bone;
  });
  const glbJoints = readAccessor(gltf, at.JOINTS_0);
  const joints = new Uint8Array(glbJoints.length);
  for (let i = 0; i < joints.length; i++) joints[i] = boneOfJoint[glbJoints[i]];

  const inverseBind = skeleton.bones.map(() => create());
  if (skin.inverseBindMatrices !== undefined) {
    const ibm = readAccessor(gltf, skin.inverseBindMatrices);
    boneOfJoint.forEach((bone, j) => inverseBind[bone].set(ibm.subarray(16 * j, 16 * j + 16)));
  }

  const names = mesh.extras?.targetNames || [];
  const morphs = (prim.targets || []).map((t, m) => ({
    name: names[m] ?? `target${m}`,
    offsets: readAccessor(gltf, t.POSITION),
  }));

  return {
    count,
    positions,
    normals: readAccessor(gltf, at.NORMAL),
    uvs: at.TEXCOORD_0 !== undefined ? readAccessor(gltf, at.TEXCOORD_0) : new Float32Array(2 * count),
    colors: at.COLOR_0 !== undefined ? rgb(gltf, at.COLOR_0, count) : new Float32Array(3 * count).fill(0.8),
    indices: Uint32Array.from(readAccessor(gltf, prim.indices)),
    joints,
    weights: readAccessor(gltf, at.WEIGHTS_0),
    morphs,
    inverseBind,
    image: baseColorImage(gltf, prim),
  };
}
