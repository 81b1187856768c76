/**
 * Small 4x4 matrix and 3-vector math. Matrices are column-major
 * Float32Arrays (element at row r, column c is m[4 * c + r]), the layout
 * WebGL's uniformMatrix4fv and glTF expect, so nothing is transposed on the
 * way to the GPU. Functions write into `out` and return it, so per-frame
 * code allocates nothing; `out` may alias an input.
 */

/** A new identity matrix. */
export function create() {
  return identity(new Float32Array(16));
}

export function identity(out) {
  out.fill(0);
  out[0] = out[5] = out[10] = out[15] = 1;
  return out;
}

/** Where multiply builds its product, so that `out` may alias an input. */
const PRODUCT = new Float32Array(16);

/** out = a · b (apply b first, then a, to column vectors). */
export function multiply(out, a, b) {
  const r = PRODUCT;
  for (let c = 0; c < 4; c++) {
    for (let row = 0; row < 4; row++) {
      r[4 * c + row] =
        a[row] * b[4 * c] + a[4 + row] * b[4 * c + 1] + a[8 + row] * b[4 * c + 2] + a[12 + row] * b[4 * c + 3];
    }
  }
  out.set(r);
  return out;
}

export function fromTranslation(out, v) {
  identity(out);
  out[12] = v[0];
  out[13] = v[1];
  out[14] = v[2];
  return out;
}

/** The point m · (v, 1), as a plain [x, y, z]. */
export function transformPoint(m, v) {
  const [x, y, z] = v;
  return [
    m[0] * x + m[4] * y + m[8] * z + m[12],
    m[1] * x + m[5] * y + m[9] * z + m[13],
    m[2] * x + m[6] * y + m[10] * z + m[14],
  ];
}

/** OpenGL perspective projection; fovy in radians. */
export function perspective(out, fovy, aspect, near, far) {
  const f = 1 / Math.tan(fovy / 2);
  out.fill(0);
  out[0] = f / aspect;
  out[5] = f;
  out[10] = (far + near) / (near - far);
  out[11] = -1;
  out[14] = (2 * far * near) / (near - far);
  return out;
}

/** A view matrix looking from `eye` at `target` with `up` roughly up. */
export function lookAt(out, eye, target, up) {
  const z = normalize(sub(eye, target));
  const x = normalize(cross(up, z));
  const y = cross(z, x);
  identity(out);
  for (let i = 0; i < 3; i++) {
    out[4 * i] = x[i];
    out[4 * i + 1] = y[i];
    out[4 * i + 2] = z[i];
  }
  out[12] = -dot(x, eye);
  out[13] = -dot(y, eye);
  out[14] = -dot(z, eye);
  return out;
}

export function sub(a, b) {
  return [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
}

export function dot(a, b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

export function cross(a, b) {
  return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
}

export function normalize(v) {
  const len = Math.hypot(v[0], v[1], v[2]) || 1;
  return [v[0] / len, v[1] / len, v[2] / len];
}
