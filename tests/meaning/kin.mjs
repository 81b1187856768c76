// Forward kinematics and skinning of the meaning check, written from
// DESIGN.md §2 alone: rest pose = T-pose with world-aligned local axes,
// local = T(offset) · R, R = R_A · R_B · R_C for order "ABC" (column
// vectors), angles (x, y, z) in degrees. Matrices are 3x3 row-major arrays.

const DEG = Math.PI / 180;

export function axisRot(axis, deg) {
  const c = Math.cos(deg * DEG);
  const s = Math.sin(deg * DEG);
  if (axis === 'X') return [1, 0, 0, 0, c, -s, 0, s, c];
  if (axis === 'Y') return [c, 0, s, 0, 1, 0, -s, 0, c];
  return [c, -s, 0, s, c, 0, 0, 0, 1];
}

export function mul(a, b) {
  const r = new Array(9);
  for (let i = 0; i < 3; i++) {
    for (let j = 0; j < 3; j++) {
      r[i * 3 + j] = a[i * 3] * b[j] + a[i * 3 + 1] * b[3 + j] + a[i * 3 + 2] * b[6 + j];
    }
  }
  return r;
}

export function apply(m, v) {
  return [m[0] * v[0] + m[1] * v[1] + m[2] * v[2],
    m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
    m[6] * v[0] + m[7] * v[1] + m[8] * v[2]];
}

export function transpose(m) {
  return [m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]];
}

export const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
export const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
export const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
export const len = (a) => Math.hypot(a[0], a[1], a[2]);
export const norm = (a) => { const l = len(a) || 1; return [a[0] / l, a[1] / l, a[2] / l]; };

// Angle in degrees between two vectors.
export function angleDeg(a, b) {
  const c = dot(a, b) / ((len(a) * len(b)) || 1);
  return Math.acos(Math.max(-1, Math.min(1, c))) / DEG;
}

// Angle in degrees of the rotation taking frame a to frame b.
export function rotationDeg(a, b) {
  const r = mul(transpose(a), b);
  const c = (r[0] + r[4] + r[8] - 1) / 2;
  return Math.acos(Math.max(-1, Math.min(1, c))) / DEG;
}

// The local rotation of a bone for angles [x, y, z] (degrees) and order.
export function eulerMatrix(angles, order) {
  const byAxis = { X: angles[0], Y: angles[1], Z: angles[2] };
  let m = axisRot(order[0], byAxis[order[0]]);
  m = mul(m, axisRot(order[1], byAxis[order[1]]));
  return mul(m, axisRot(order[2], byAxis[order[2]]));
}

// World transforms of every bone: skeleton = [{name, parent, offset,
// order}], angles[i] = [x, y, z] degrees (missing = rest). Returns
// [{R, t}] with t the bone's start point in world space.
export function forward(skeleton, angles) {
  const out = [];
  skeleton.forEach((b, i) => {
    const local = eulerMatrix(angles[i] ?? [0, 0, 0], b.order);
    if (b.parent < 0) {
      out.push({ R: local, t: [...b.offset] });
    } else {
      const p = out[b.parent];
      out.push({ R: mul(p.R, local), t: add(p.t, apply(p.R, b.offset)) });
    }
  });
  return out;
}

// Point p of the rest pose, carried by bone i (rest = the rest pose's
// transforms) into `pose`.
export function carryPoint(pose, rest, i, p) {
  return add(apply(pose[i].R, sub(p, rest[i].t)), pose[i].t);
}

// A frame of a motion as per-bone angles in skeleton order: motion.bones
// names the channel triples of each frame.
export function frameAngles(skeleton, motion, f) {
  const at = new Map(motion.bones.map((n, i) => [n, i]));
  const row = motion.frames[f];
  return skeleton.map((b) => {
    const i = at.get(b.name);
    return i === undefined ? [0, 0, 0] : [row[i * 3], row[i * 3 + 1], row[i * 3 + 2]];
  });
}

// A skinning context for a mesh and skeleton: joint j of the skin is bone
// jointBone[j]. skin(pose, idx) returns the posed positions of the vertex
// indices idx (Float64Array, 3 per vertex): sum of w_j · G_j · IBM_j · v.
// The poses of one frame are skinned once per vertex set (cached by pose).
export function makeSkinner(mesh, skeleton) {
  const byName = new Map(skeleton.map((b, i) => [b.name, i]));
  const jointBone = mesh.jointNames.map((n) => byName.get(n));
  const cache = new WeakMap();
  return function skin(pose, idx) {
    let perPose = cache.get(pose);
    if (!perPose) { perPose = new Map(); cache.set(pose, perPose); }
    if (perPose.has(idx)) return perPose.get(idx);
    // M_j = G_j · IBM_j, 12 numbers each: rotation rows and translation.
    const M = new Float64Array(mesh.inverseBind.length * 12);
    mesh.inverseBind.forEach((ibm, j) => {
      const g = pose[jointBone[j]];
      const R = mul(g.R, [ibm[0], ibm[4], ibm[8], ibm[1], ibm[5], ibm[9], ibm[2], ibm[6], ibm[10]]);
      const t = add(apply(g.R, [ibm[12], ibm[13], ibm[14]]), g.t);
      for (let r = 0; r < 3; r++) {
        M[j * 12 + r * 4] = R[r * 3]; M[j * 12 + r * 4 + 1] = R[r * 3 + 1];
        M[j * 12 + r * 4 + 2] = R[r * 3 + 2]; M[j * 12 + r * 4 + 3] = t[r];
      }
    });
    const out = new Float64Array(idx.length * 3);
    const P = mesh.positions;
    const W = mesh.weights;
    const J = mesh.joints;
    for (let k = 0; k < idx.length; k++) {
      const v = idx[k];
      const px = P[v * 3]; const py = P[v * 3 + 1]; const pz = P[v * 3 + 2];
      let x = 0; let y = 0; let z = 0;
      for (let c = 0; c < 4; c++) {
        const w = W[v * 4 + c];
        if (w <= 0) continue;
        const m = J[v * 4 + c] * 12;
        x += w * (M[m] * px + M[m + 1] * py + M[m + 2] * pz + M[m + 3]);
        y += w * (M[m + 4] * px + M[m + 5] * py + M[m + 6] * pz + M[m + 7]);
        z += w * (M[m + 8] * px + M[m + 9] * py + M[m + 10] * pz + M[m + 11]);
      }
      out[k * 3] = x; out[k * 3 + 1] = y; out[k * 3 + 2] = z;
    }
    perPose.set(idx, out);
    return out;
  };
}

// The bone each vertex follows most (its largest weight), by bone index.
export function mainBone(mesh, skeleton) {
  const byName = new Map(skeleton.map((b, i) => [b.name, i]));
  const out = new Int32Array(mesh.count);
  for (let v = 0; v < mesh.count; v++) {
    let best = 0;
    for (let c = 1; c < 4; c++) if (mesh.weights[v * 4 + c] > mesh.weights[v * 4 + best]) best = c;
    out[v] = byName.get(mesh.jointNames[mesh.joints[v * 4 + best]]);
  }
  return out;
}
