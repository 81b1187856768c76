/**
 * glTF 2.0 binary (GLB) container and accessors. Reads any accessor into a
 * tightly packed typed array, honouring byteOffset, byteStride, componentType
 * and normalized, so the page does not depend on how the writer lays out its
 * buffer. Only the GLB's own binary chunk is read: the page fetches nothing
 * else at runtime. Views compressed with EXT_meshopt_compression (the
 * server's default form, with KHR_mesh_quantization's integer attributes)
 * are decoded once by the meshoptimizer package's decoder, which the build
 * copies into web/vendor/.
 */
import { MeshoptDecoder } from '../vendor/meshopt_decoder.mjs';
import { ModelError } from './model-error.js';

const MESHOPT = 'EXT_meshopt_compression';
/** The extensions this reader understands when a file requires them. */
const UNDERSTOOD = new Set([MESHOPT, 'KHR_mesh_quantization']);

const MAGIC = 0x46546c67; // "glTF"
const CHUNK_JSON = 0x4e4f534a;
const CHUNK_BIN = 0x004e4942;

/** Component types: typed array, byte size, DataView getter, normalisation divisor. */
const COMPONENTS = {
  5120: { Array: Int8Array, size: 1, get: 'getInt8', max: 127 },
  5121: { Array: Uint8Array, size: 1, get: 'getUint8', max: 255 },
  5122: { Array: Int16Array, size: 2, get: 'getInt16', max: 32767 },
  5123: { Array: Uint16Array, size: 2, get: 'getUint16', max: 65535 },
  5125: { Array: Uint32Array, size: 4, get: 'getUint32', max: 0 },
  5126: { Array: Float32Array, size: 4, get: 'getFloat32', max: 0 },
};

const WIDTHS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };

/**
 * Splits a GLB into its JSON and binary chunk.
 * @param {ArrayBuffer} buffer
 * @returns {{json: object, bin: DataView}}
 */
export function parseGlb(buffer) {
  const view = new DataView(buffer);
  if (buffer.byteLength < 20 || view.getUint32(0, true) !== MAGIC) throw new Error('not a GLB file');
  if (view.getUint32(4, true) !== 2) throw new Error('GLB version is not 2');
  let json = null;
  let bin = null;
  for (let at = 12; at + 8 <= Math.min(buffer.byteLength, view.getUint32(8, true)); ) {
    const length = view.getUint32(at, true);
    const type = view.getUint32(at + 4, true);
    if (type === CHUNK_JSON) json = JSON.parse(new TextDecoder().decode(new Uint8Array(buffer, at + 8, length)));
    else if (type === CHUNK_BIN && !bin) bin = new DataView(buffer, at + 8, length);
    at += 8 + length;
  }
  if (!json) throw new Error('GLB has no JSON chunk');
  return { json, bin };
}

/**
 * parseGlb, then each EXT_meshopt_compression view decoded into a buffer of
 * its own (gltf.views[i], a DataView of the view's bytes).
 * @param {ArrayBuffer} buffer
 * @returns {Promise<{json: object, bin: DataView, views: (DataView|undefined)[]}>}
 */
export async function loadGlb(buffer) {
  const gltf = parseGlb(buffer);
  const unknown = (gltf.json.extensionsRequired || []).filter((e) => !UNDERSTOOD.has(e));
  if (unknown.length) throw new ModelError('model_extension', { name: unknown.join(', ') }, `GLB requires ${unknown.join(', ')}`);
  const views = [];
  const packed = (gltf.json.bufferViews || []).map((bv) => bv.extensions?.[MESHOPT]);
  if (packed.some(Boolean)) await MeshoptDecoder.ready;
  packed.forEach((ext, i) => {
    if (!ext) return;
    if (!gltf.bin || ext.buffer !== 0) throw new Error(`bufferView ${i}: compressed data outside the GLB binary chunk`);
    const source = new Uint8Array(gltf.bin.buffer, gltf.bin.byteOffset + (ext.byteOffset || 0), ext.byteLength);
    const target = new Uint8Array(ext.count * ext.byteStride);
    MeshoptDecoder.decodeGltfBuffer(target, ext.count, ext.byteStride, source, ext.mode, ext.filter);
    views[i] = new DataView(target.buffer);
  });
  return { ...gltf, views };
}

/** The bytes of bufferView `i`: decoded, or a window on the binary chunk. */
function viewData(gltf, i, what) {
  const bv = gltf.json.bufferViews?.[i];
  if (gltf.views?.[i]) return gltf.views[i];
  if (!bv) throw new Error(`${what}: bufferView ${i} is not in the file`);
  if (bv.buffer !== 0 || !gltf.bin) throw new Error(`${what}: data outside the GLB binary chunk`);
  if ((bv.byteOffset || 0) + bv.byteLength > gltf.bin.byteLength) throw new Error(`${what}: runs past its buffer view`);
  return new DataView(gltf.bin.buffer, gltf.bin.byteOffset + (bv.byteOffset || 0), bv.byteLength);
}

/** Whether typed arrays read the file's little-endian numbers as they lie. */
const LITTLE_ENDIAN = new Uint8Array(new Uint16Array([1]).buffer)[0] === 1;

/**
 * Accessor `index` as a packed typed array of count × width elements: its
 * own component type, or Float32Array when it is normalized. A sparse
 * accessor's substitutions are applied over its base (zeros without one).
 */
export function readAccessor(gltf, index) {
  const acc = gltf.json.accessors?.[index];
  if (!acc) throw new Error(`accessor ${index} is not in the file`);
  const out = readElements(gltf, acc, index);
  if (!acc.sparse) return out;
  const { count, indices, values } = acc.sparse;
  const width = WIDTHS[acc.type];
  const at = readElements(gltf, { ...indices, count, type: 'SCALAR' }, index);
  const subst = readElements(gltf, { ...values, count, type: acc.type, componentType: acc.componentType, normalized: acc.normalized }, index);
  for (let e = 0; e < count; e++) {
    if (at[e] >= acc.count) throw new Error(`accessor ${index}: a sparse index ${at[e]} is past its ${acc.count} elements`);
    out.set(subst.subarray(e * width, e * width + width), at[e] * width);
  }
  return out;
}

/** The elements accessor-like `acc` (of accessor `index`, for errors) describes. */
function readElements(gltf, acc, index) {
  const comp = COMPONENTS[acc.componentType];
  const width = WIDTHS[acc.type];
  if (!comp || !width) throw new Error(`accessor ${index}: unknown type ${acc.componentType} ${acc.type}`);
  const out = new (acc.normalized ? Float32Array : comp.Array)(acc.count * width);
  if (acc.bufferView === undefined) return out; // all zeros, as glTF specifies
  const bv = gltf.json.bufferViews?.[acc.bufferView];
  if (!bv) throw new Error(`accessor ${index}: bufferView ${acc.bufferView} is not in the file`);
  const data = viewData(gltf, acc.bufferView, `accessor ${index}`);
  const stride = bv.byteStride || comp.size * width;
  const start = acc.byteOffset || 0;
  const end = start + stride * (acc.count - 1) + comp.size * width;
  if (acc.count > 0 && end > data.byteLength) throw new Error(`accessor ${index}: runs past its buffer view`);
  const at = data.byteOffset + start;
  // Aligned data (all the server writes) is read through a typed array of
  // its own type, a copy when packed, at memory speed.
  if (LITTLE_ENDIAN && at % comp.size === 0 && stride % comp.size === 0) {
    const step = stride / comp.size;
    const src = new comp.Array(data.buffer, at, acc.count > 0 ? step * (acc.count - 1) + width : 0);
    if (!acc.normalized && step === width) return src.slice();
    const scale = acc.normalized ? 1 / comp.max : 1;
    for (let e = 0; e < acc.count; e++) {
      for (let k = 0; k < width; k++) {
        const v = src[e * step + k] * scale;
        out[e * width + k] = v < -1 && acc.normalized ? -1 : v;
      }
    }
    return out;
  }
  const get = data[comp.get].bind(data);
  for (let e = 0; e < acc.count; e++) {
    for (let k = 0; k < width; k++) {
      const v = get(start + e * stride + k * comp.size, true);
      out[e * width + k] = acc.normalized ? Math.max(v / comp.max, -1) : v;
    }
  }
  return out;
}

/**
 * The bytes and MIME type of image `index`: a bufferView of the GLB, or a
 * base64 data URI; null for an image in an outside file, which the page
 * does not fetch.
 */
export function readImage(gltf, index) {
  const image = gltf.json.images?.[index];
  if (!image) return null;
  if (image.bufferView !== undefined) {
    const data = viewData(gltf, image.bufferView, `image ${index}`);
    return { bytes: new Uint8Array(data.buffer, data.byteOffset, data.byteLength), mimeType: image.mimeType };
  }
  const m = /^data:([^;,]*)(;base64)?,(.*)$/s.exec(image.uri || '');
  if (!m || !m[2]) return null;
  return { bytes: Uint8Array.from(atob(m[3]), (c) => c.charCodeAt(0)), mimeType: image.mimeType || m[1] };
}
