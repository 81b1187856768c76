/**
 * A glTF file's node tree at rest: each node's parent and world matrix
 * (its matrix, or translation · rotation · scale, times its parents'), as
 * glTF 2.0 defines them. Column-major Float32Arrays, as mat4.js.
 */
import { create, multiply } from './mat4.js';

/** A node's local matrix. */
function local(node) {
  const m = create();
  if (node.matrix) {
    m.set(node.matrix);
    return m;
  }
  const [x, y, z, w] = node.rotation || [0, 0, 0, 1];
  const [sx, sy, sz] = node.scale || [1, 1, 1];
  const [tx, ty, tz] = node.translation || [0, 0, 0];
  m.set([
    (1 - 2 * (y * y + z * z)) * sx, 2 * (x * y + z * w) * sx, 2 * (x * z - y * w) * sx, 0,
    2 * (x * y - z * w) * sy, (1 - 2 * (x * x + z * z)) * sy, 2 * (y * z + x * w) * sy, 0,
    2 * (x * z + y * w) * sz, 2 * (y * z - x * w) * sz, (1 - 2 * (x * x + y * y)) * sz, 0,
    tx, ty, tz, 1,
  ]);
  return m;
}

/**
 * Every node's parent (-1 for a root) and world matrix at rest. A node
 * listed as the child of two, or a circle, is an error.
 * @returns {{parent: Int32Array, world: Float32Array[]}}
 */
export function nodeTree(json) {
  const nodes = json.nodes || [];
  const parent = new Int32Array(nodes.length).fill(-1);
  nodes.forEach((n, i) => {
    for (const c of n.children || []) {
      if (c === i || parent[c] !== -1 || c >= nodes.length) throw new Error(`node ${i}: child ${c} is not a tree's`);
      parent[c] = i;
    }
  });
  const world = new Array(nodes.length);
  const place = (i, depth) => {
    if (world[i]) return world[i];
    if (depth > nodes.length) throw new Error('the nodes make a circle');
    const m = local(nodes[i]);
    world[i] = parent[i] < 0 ? m : multiply(m, place(parent[i], depth + 1), m);
    return world[i];
  };
  nodes.forEach((_, i) => place(i, 0));
  return { parent, world };
}

/** The inverse of a rigid matrix (rotation and translation), as a new array. */
export function invertRigid(m) {
  const out = create();
  for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) out[4 * c + r] = m[4 * r + c];
  for (let r = 0; r < 3; r++) out[12 + r] = -(out[r] * m[12] + out[4 + r] * m[13] + out[8 + r] * m[14]);
  return out;
}
