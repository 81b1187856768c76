/**
 * CPU skinning and morphing, the paper's way (§3, §7). Each frame:
 *   1. morph:  V' = V + Σ w_m · TM_m              (before skinning, in the bind pose)
 *   2. skin:   v'' = Σ_i w_i · JM_i · BM_i^-1 · v'  over the bones that hold v
 * computed by the recursive Skin(node, matrix) walk of skeleton.js: at each
 * bone, its joint matrix JM_i moves the vertices of its own influence list
 * Skin_i = {(vertex, weight)}. Normals go through the same matrices' rotation
 * part and are renormalised (the bind pose is rigid, so the upper 3x3 is a
 * rotation and needs no inverse-transpose). For the GPU path, joints(pose)
 * gives the same JM_i · BM_i^-1 from the same walk, and morph(weights) the
 * morphed bind-pose positions, for the vertex shader to skin.
 */
import { create, multiply } from './mat4.js';
import { walk } from './skeleton.js';

/**
 * Each morph's nonzero offsets as (component index, value) pairs: a face
 * morph moves a few hundred of the mesh's vertices, so a frame adds only
 * those.
 */
function sparseMorphs(mesh) {
  return mesh.morphs.map(({ offsets }) => {
    let n = 0;
    for (let k = 0; k < offsets.length; k++) if (offsets[k] !== 0) n++;
    const at = new Uint32Array(n);
    const values = new Float32Array(n);
    for (let k = 0, e = 0; k < offsets.length; k++) {
      if (offsets[k] !== 0) {
        at[e] = k;
        values[e++] = offsets[k];
      }
    }
    return { at, values };
  });
}

/** Skin_i of the paper: per bone, the vertices it moves and their weights (counted, then filled). */
function influenceLists(mesh, boneCount) {
  const counts = new Uint32Array(boneCount);
  for (let i = 0; i < 4 * mesh.count; i++) if (mesh.weights[i] > 0) counts[mesh.joints[i]]++;
  const lists = Array.from(counts, (n) => ({ vertices: new Uint32Array(n), weights: new Float32Array(n), n: 0 }));
  for (let v = 0; v < mesh.count; v++) {
    for (let k = 0; k < 4; k++) {
      const w = mesh.weights[4 * v + k];
      if (w > 0) {
        const list = lists[mesh.joints[4 * v + k]];
        list.vertices[list.n] = v;
        list.weights[list.n++] = w;
      }
    }
  }
  return lists.map(({ vertices, weights }) => ({ vertices, weights }));
}

/**
 * A skinner for `mesh` (from readSkinnedMesh) on `skeleton`. Its positions
 * and normals arrays are rewritten in place by update(), ready to upload.
 */
export function createSkin(mesh, skeleton) {
  const lists = influenceLists(mesh, skeleton.bones.length);
  const sparse = sparseMorphs(mesh);
  const morphed = Float32Array.from(mesh.positions);
  const positions = new Float32Array(mesh.positions.length);
  const normals = new Float32Array(mesh.normals.length);
  const jm = create();

  const jointMatrices = new Float32Array(16 * skeleton.bones.length);
  // The weights "morphed" holds; none as created. Kept in place: a frame
  // allocates nothing.
  const lastWeights = new Float32Array(mesh.morphs.length);
  let hasWeights = false;

  /** Whether `weights` (null: none) are those "morphed" holds. */
  function holds(weights) {
    if (!weights) return !hasWeights;
    if (!hasWeights || weights.length !== lastWeights.length) return false;
    for (let i = 0; i < weights.length; i++) if (lastWeights[i] !== Math.fround(weights[i])) return false;
    return true;
  }

  /**
   * V' = V + Σ w_m · TM_m; weights are indexed like mesh.morphs (null: none).
   * Returns false, doing nothing, when the weights are those of the last call.
   */
  function morph(weights) {
    if (holds(weights)) return false;
    hasWeights = weights !== null && weights !== undefined;
    if (hasWeights) lastWeights.set(weights);
    morphed.set(mesh.positions);
    for (let i = 0; hasWeights && i < sparse.length; i++) {
      const w = weights[i];
      const { at, values } = sparse[i];
      if (w === 0) continue;
      for (let e = 0; e < at.length; e++) morphed[at[e]] += w * values[e];
    }
    return true;
  }

  const jointOf = (i, g) => jointMatrices.set(multiply(jm, g, mesh.inverseBind[i]), 16 * i);

  /** JM_i · BM_i^-1 of every bone for `pose`, 16 floats each (column-major), in skeleton order. */
  function joints(pose) {
    walk(skeleton, pose, jointOf);
    return jointMatrices;
  }

  /** Adds w · S · (v, 1) and w · S3x3 · n of each vertex in `list` to the outputs. */
  function accumulate(list, s) {
    const { vertices, weights } = list;
    for (let e = 0; e < vertices.length; e++) {
      const o = 3 * vertices[e];
      const w = weights[e];
      const x = morphed[o], y = morphed[o + 1], z = morphed[o + 2];
      const nx = mesh.normals[o], ny = mesh.normals[o + 1], nz = mesh.normals[o + 2];
      positions[o] += w * (s[0] * x + s[4] * y + s[8] * z + s[12]);
      positions[o + 1] += w * (s[1] * x + s[5] * y + s[9] * z + s[13]);
      positions[o + 2] += w * (s[2] * x + s[6] * y + s[10] * z + s[14]);
      normals[o] += w * (s[0] * nx + s[4] * ny + s[8] * nz);
      normals[o + 1] += w * (s[1] * nx + s[5] * ny + s[9] * nz);
      normals[o + 2] += w * (s[2] * nx + s[6] * ny + s[10] * nz);
    }
  }

  function renormalise() {
    for (let o = 0; o < normals.length; o += 3) {
      // Math.sqrt, not Math.hypot: hypot is several times slower per call.
      const len = Math.sqrt(normals[o] * normals[o] + normals[o + 1] * normals[o + 1] + normals[o + 2] * normals[o + 2]) || 1;
      normals[o] /= len;
      normals[o + 1] /= len;
      normals[o + 2] /= len;
    }
  }

  const skinBone = (i, g) => {
    if (lists[i].vertices.length) accumulate(lists[i], multiply(jm, g, mesh.inverseBind[i]));
  };

  /**
   * Poses the mesh. `pose` as in skeleton.js (null: rest); `morphWeights`
   * one weight per mesh morph, or null for none.
   */
  function update(pose, morphWeights) {
    morph(morphWeights);
    positions.fill(0);
    normals.fill(0);
    walk(skeleton, pose, skinBone);
    renormalise();
  }

  return { positions, normals, morphed, update, morph, joints };
}
