/**
 * A Motion JSON (DESIGN.md §5) bound to one skeleton and one mesh's morph
 * list. Channels are matched by bone and morph NAME; bones the motion does
 * not mention stay at rest, and channels the avatar lacks are skipped, so a
 * motion made for a richer skeleton still plays.
 */
import { DEG } from './euler.js';

/** The weights of a frame that has none (shared: frames allocate nothing). */
const NO_WEIGHTS = Object.freeze([]);

/**
 * @param {object} motion {fps, bones, frames, morphs:{names, frames}, segments}
 * @param {{index: Map<string, number>, bones: object[]}} skeleton
 * @param {string[]} morphNames the mesh's morph targets, in mesh order
 */
export function bindMotion(motion, skeleton, morphNames) {
  const boneSlots = motion.bones.map((name) => skeleton.index.get(name) ?? -1);
  const morphIndex = new Map(morphNames.map((n, i) => [n, i]));
  const morphSlots = (motion.morphs?.names || []).map((name) => morphIndex.get(name) ?? -1);
  const morphFrames = motion.morphs?.frames || [];
  const frameCount = motion.frames.length;
  const clamp = (f) => Math.min(Math.max(Math.floor(f), 0), frameCount - 1);

  /** Writes frame f's angles (radians, skeleton order) into `out`. */
  function pose(f, out) {
    const row = motion.frames[clamp(f)];
    out.fill(0);
    for (let c = 0; c < boneSlots.length; c++) {
      const bone = boneSlots[c];
      if (bone >= 0) for (let k = 0; k < 3; k++) out[3 * bone + k] = row[3 * c + k] * DEG;
    }
    return out;
  }

  /** Writes frame f's morph weights (mesh order) into `out`. */
  function morphs(f, out) {
    const row = morphFrames[clamp(f)] || NO_WEIGHTS;
    out.fill(0);
    for (let c = 0; c < morphSlots.length; c++) if (morphSlots[c] >= 0) out[morphSlots[c]] = row[c] ?? 0;
    return out;
  }

  return { fps: motion.fps || 30, frameCount, segments: motion.segments || [], pose, morphs };
}
