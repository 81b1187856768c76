// Face and head of a phase, read off the motion: the morph weights of its
// face segments and the head bone's turn.
import { apply } from './kin.mjs';

// Face and head: each face segment the phase names shows on the morphs
// that carry it (ARKit names, DESIGN.md §2) at a weight of 0.3 or more
// somewhere in the phase; a head movement turns the head 5° or more the
// named way (nod: pitch, shake: yaw, tilt: roll to that side).
const FACE_MORPHS = {
  brows: { raised: ['browInnerUp', 'browOuterUpLeft', 'browOuterUpRight'], frown: ['browDownLeft', 'browDownRight'] },
  eyes: { wide: ['eyeWideLeft', 'eyeWideRight'], squint: ['eyeSquintLeft', 'eyeSquintRight'], closed: ['eyeBlinkLeft', 'eyeBlinkRight'] },
  mouth: {
    smile: ['mouthSmileLeft', 'mouthSmileRight'], frown: ['mouthFrownLeft', 'mouthFrownRight'], open: ['jawOpen'],
    round: ['mouthFunnel'], pucker: ['mouthPucker'], puff: ['cheekPuff'],
  },
};
const FACE_MIN = 0.3;
const HEAD_MIN = 5;
export function checkFaceHead(ctx, motion, poses, ph, from, to, where, push) {
  for (const [segment, id] of Object.entries(ph.face ?? {})) {
    const names = FACE_MORPHS[segment]?.[id];
    if (!names) continue;
    const cols = names.map((n) => motion.morphs?.names?.indexOf(n) ?? -1).filter((c) => c >= 0);
    let peak = 0;
    for (let f = from; f <= to; f++) for (const c of cols) peak = Math.max(peak, motion.morphs.frames[f]?.[c] ?? 0);
    if (peak < FACE_MIN) push({ ...where, hand: '-', check: 'face', measured: `${segment} ${id}: ${names.join('/')} peak ${peak.toFixed(2)}`, wanted: `≥ ${FACE_MIN}` });
  }
  if (!ph.head || ph.head === 'none') return;
  const head = ctx.at.get('head');
  const DEG = 180 / Math.PI;
  const angle = (f) => {
    const fw = apply(poses[f][head].R, [0, 0, 1]);
    const up = apply(poses[f][head].R, [0, 1, 0]);
    return { pitch: Math.asin(fw[1]) * DEG, yaw: Math.atan2(fw[0], fw[2]) * DEG, roll: Math.atan2(up[0], up[1]) * DEG };
  };
  const a0 = angle(from);
  let got = 0;
  for (let f = from; f <= to; f++) {
    const a = angle(f);
    const v = ph.head === 'nod' ? Math.abs(a.pitch - a0.pitch) : ph.head === 'shake' ? Math.abs(a.yaw - a0.yaw)
      : ph.head === 'tilt_left' ? a.roll - a0.roll : -(a.roll - a0.roll);
    got = Math.max(got, v);
  }
  if (got < HEAD_MIN) push({ ...where, hand: '-', check: 'head', measured: `head ${ph.head}: ${got.toFixed(1)}°`, wanted: `≥ ${HEAD_MIN}° ${ph.head}` });
}
