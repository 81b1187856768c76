/**
 * The skeleton of paper formula (1) built from the API's JSON
 * ({bones:[{name, parent, offset, tail, order}]}), and forward kinematics:
 * local_i = T(offset_i) · R(order_i, angles_i), G_i = G_parent · local_i.
 * A pose is a Float32Array of 3 angles (x, y, z) in radians per bone, in
 * skeleton order; null means the rest pose (the T-pose, all zeros).
 */
import { create, fromTranslation, multiply, transformPoint } from './mat4.js';
import { DEG, eulerMatrix, isOrder } from './euler.js';

/**
 * Checks and indexes the bones. Throws on a parent that does not precede its
 * child, a duplicate name or an unknown order, so a bad skeleton fails at
 * load time rather than as a twisted figure.
 */
export function createSkeleton(json) {
  const index = new Map();
  const bones = json.bones.map((b, i) => {
    if (!(b.parent >= -1 && b.parent < i)) throw new Error(`bone ${b.name}: parent ${b.parent} must precede it`);
    if (index.has(b.name)) throw new Error(`bone ${b.name}: duplicate name`);
    if (!isOrder(b.order)) throw new Error(`bone ${b.name}: unknown order ${b.order}`);
    index.set(b.name, i);
    return { name: b.name, parent: b.parent, offset: b.offset, tail: b.tail, order: b.order, children: [] };
  });
  const roots = [];
  bones.forEach((b, i) => (b.parent < 0 ? roots : bones[b.parent].children).push(i));
  return { bones, roots, index, scratch: bones.map(() => create()) };
}

/** A pose from {boneName: [x, y, z] degrees}; bones left out stay at rest. */
export function poseFromDegrees(skeleton, anglesByName) {
  const pose = new Float32Array(3 * skeleton.bones.length);
  for (const [name, angles] of Object.entries(anglesByName)) {
    const i = skeleton.index.get(name);
    if (i === undefined) throw new Error(`unknown bone ${name}`);
    pose.set(angles.map((a) => a * DEG), 3 * i);
  }
  return pose;
}

/**
 * The paper's recursive walk Skin(node, matrix) (§7): from each root down the
 * bone tree, computes every bone's global matrix from its parent's and hands
 * it to visit(boneIndex, globalMatrix) before going on to the children. The
 * matrices live in the skeleton's scratch space and are overwritten by the
 * next walk.
 */
export function walk(skeleton, pose, visit) {
  for (let r = 0; r < skeleton.roots.length; r++) step(skeleton, pose, visit, skeleton.roots[r], null);
}

/** walk's rotation scratch: a frame's walk allocates nothing. */
const ROTATION = create();

/** Skin(node, matrix) at bone i under the global matrix parentMatrix (null at a root). */
function step(skeleton, pose, visit, i, parentMatrix) {
  const bone = skeleton.bones[i];
  const g = fromTranslation(skeleton.scratch[i], bone.offset);
  if (pose) multiply(g, g, eulerMatrix(ROTATION, bone.order, pose, 3 * i));
  if (parentMatrix) multiply(g, parentMatrix, g);
  visit(i, g);
  for (let c = 0; c < bone.children.length; c++) step(skeleton, pose, visit, bone.children[c], g);
}

/** Every bone's global matrix G_i for `pose` (fresh copies, owned by the caller). */
export function forwardKinematics(skeleton, pose) {
  const globals = [];
  walk(skeleton, pose, (i, g) => (globals[i] = Float32Array.from(g)));
  return globals;
}

/** The world position of bone i's end (its tail) from forwardKinematics' matrices. */
export function boneEnd(skeleton, globals, i) {
  return transformPoint(globals[i], skeleton.bones[i].tail);
}
