/**
 * The binary Motion form, application/vnd.zhest.motion (README "Binary
 * motions"), decoded once into the shape of Motion JSON: {fps, avatar,
 * bones, frames, morphs: {names, frames}, segments, words}. Each frame is
 * a view into one Float32Array of degrees (and each morph row one into a
 * Float32Array of weights), so a motion is two allocations, not one array
 * per frame.
 */
export const MOTION_BINARY = 'application/vnd.zhest.motion';

const HEADER = 20;

/**
 * @param {ArrayBuffer} buffer the answer's bytes
 * @returns {object} the motion, as Motion JSON would give it
 * @throws {Error} when the bytes are not this format, version 1
 */
export function decodeMotion(buffer) {
  const view = new DataView(buffer);
  if (buffer.byteLength < HEADER || String.fromCharCode(...new Uint8Array(buffer, 0, 4)) !== 'ZHM1') {
    throw new Error('not a zhest binary motion');
  }
  if (view.getUint16(4, true) !== 1) throw new Error(`binary motion version ${view.getUint16(4, true)}`);
  const fps = view.getUint16(6, true);
  const nchan = view.getUint16(8, true) * 3;
  const nmorphs = view.getUint16(10, true);
  const nframes = view.getUint32(12, true);
  const metaLen = view.getUint32(16, true);
  const at = HEADER + metaLen + ((HEADER + metaLen) & 1);
  const weightsAt = at + 2 * nframes * nchan;
  if (buffer.byteLength !== weightsAt + 2 * nframes * nmorphs) throw new Error('binary motion: wrong length');
  const meta = JSON.parse(new TextDecoder().decode(new Uint8Array(buffer, HEADER, metaLen)));

  const angles = new Float32Array(nframes * nchan);
  for (let i = 0; i < angles.length; i++) angles[i] = view.getInt16(at + 2 * i, true) / 100;
  const weights = new Float32Array(nframes * nmorphs);
  for (let i = 0; i < weights.length; i++) weights[i] = view.getUint16(weightsAt + 2 * i, true) / 1000;
  const rows = (values, width) => Array.from({ length: nframes }, (_, f) => values.subarray(f * width, (f + 1) * width));

  const motion = {
    fps,
    avatar: meta.avatar,
    bones: meta.bones,
    frames: rows(angles, nchan),
    morphs: { names: meta.morphs, frames: rows(weights, nmorphs) },
    segments: meta.segments,
  };
  if (meta.words) motion.words = meta.words;
  return motion;
}
