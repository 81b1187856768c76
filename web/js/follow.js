/**
 * Where the hands are through a clip, for the hands view to follow them:
 * per frame, a sphere around the hands that sign (those raised above the
 * hips), from the wrist to the middle finger's tip, or the view's own
 * sphere while both hands rest; smoothed over a short window so that the
 * camera glides instead of jittering, and never smaller than a close-up.
 */
import { boneEnd, walk } from './skeleton.js';

const WINDOW = 6; // frames either side (a fifth of a second at 30 fps)
const MARGIN = 0.06; // metres around the hands
const MIN_RADIUS = 0.16;
const RAISED = 0.1; // a wrist this far above the hips is signing
const HANDS = [
  ['rightHand', 'rightMiddleDistal'],
  ['leftHand', 'leftMiddleDistal'],
];

/** The centre [x, y, z] and radius of the raised hands' box in each frame (`rest` without one), before smoothing. */
function rawTrack(clip, skeleton, rest) {
  const at = (name) => skeleton.index.get(name) ?? -1;
  const hips = at('hips');
  const hands = HANDS.map(([wrist, tip]) => ({ wrist: at(wrist), tip: at(tip) })).filter((h) => h.wrist >= 0);
  const globals = [];
  const pose = new Float32Array(3 * skeleton.bones.length);
  const frames = [];
  for (let f = 0; f < clip.frameCount; f++) {
    walk(skeleton, clip.pose(f, pose), (i, g) => (globals[i] = g.slice()));
    const floor = hips >= 0 ? globals[hips][13] + RAISED : -Infinity;
    const points = [];
    for (const h of hands) {
      const wrist = [globals[h.wrist][12], globals[h.wrist][13], globals[h.wrist][14]];
      if (wrist[1] < floor) continue;
      points.push(wrist);
      if (h.tip >= 0) points.push(boneEnd(skeleton, globals, h.tip));
    }
    if (points.length === 0) {
      frames.push(rest);
      continue;
    }
    const lo = [0, 1, 2].map((k) => Math.min(...points.map((p) => p[k])));
    const hi = [0, 1, 2].map((k) => Math.max(...points.map((p) => p[k])));
    frames.push({ centre: lo.map((v, k) => (v + hi[k]) / 2), radius: Math.hypot(...hi.map((v, k) => v - lo[k])) / 2 + MARGIN });
  }
  return frames;
}

/**
 * The hands' track of `clip` (bound motion: frameCount, pose(f, out)) on
 * `skeleton`: an array of {centre: [x, y, z], radius} per frame, in
 * metres; `rest` ({centre, radius}) stands for frames where no hand signs.
 */
export function handTrack(clip, skeleton, rest) {
  const raw = rawTrack(clip, skeleton, rest);
  return raw.map((_, f) => {
    const near = raw.slice(Math.max(0, f - WINDOW), f + WINDOW + 1);
    const centre = [0, 1, 2].map((k) => near.reduce((sum, r) => sum + r.centre[k], 0) / near.length);
    // The window's widest box, about its mean centre, so that no hand of the window leaves the frame.
    const radius = Math.max(...near.map((r) => Math.hypot(...r.centre.map((v, k) => v - centre[k])) + r.radius));
    return { centre, radius: Math.max(radius, MIN_RADIUS) };
  });
}
