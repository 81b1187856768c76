/**
 * Euler angles to rotation matrices, exactly as the daemon defines them
 * (DESIGN.md §2, server/skeleton.c): order "ABC" means R = R_A(a) · R_B(b) ·
 * R_C(c) acting on column vectors, with the angles always given as (x, y, z)
 * whatever the order. tests/web/vectors.test.mjs holds this to the shared
 * vectors the C side is tested with.
 */
import { identity, multiply } from './mat4.js';

/** The paper's orders 1..6, in its numbering. */
export const ORDERS = Object.freeze(['XYZ', 'XZY', 'YXZ', 'YZX', 'ZXY', 'ZYX']);

export const DEG = Math.PI / 180;

export function isOrder(order) {
  return ORDERS.includes(order);
}

/** Writes into `out` the rotation by `rad` radians about axis 0 (X), 1 (Y) or 2 (Z). */
function axisRotation(out, axis, rad) {
  const c = Math.cos(rad);
  const s = Math.sin(rad);
  const i = (axis + 1) % 3; // the two axes the rotation turns into each other,
  const j = (axis + 2) % 3; // in right-handed cyclic order
  identity(out);
  out[4 * i + i] = c;
  out[4 * j + j] = c;
  out[4 * i + j] = s; // column i, row j
  out[4 * j + i] = -s;
  return out;
}

/** eulerMatrix's scratch: per-frame code allocates nothing. */
const AXIS = new Float32Array(16);

/**
 * The rotation matrix of the angles (x, y, z) in radians applied in `order`.
 * @param {Float32Array} out a 4x4 matrix
 * @param {string} order one of ORDERS
 * @param {ArrayLike<number>} angles [x, y, z] in radians, from index `at` on
 */
export function eulerMatrix(out, order, angles, at = 0) {
  identity(out);
  for (let k = 0; k < order.length; k++) {
    const a = order.charCodeAt(k) - 88; // 'X' -> 0, 'Y' -> 1, 'Z' -> 2
    multiply(out, out, axisRotation(AXIS, a, angles[at + a]));
  }
  return out;
}
