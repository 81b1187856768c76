// The naturalness rules of issue 9 over every frame of a sign: no step of
// an angle channel or a bone's world rotation over 20° a frame at 30 fps
// (Euler angles unwrapped), no elbow above the shoulder while the hand is
// below the chin, no forearm or hand across the face unless a site is at
// the face, wrists inside 80% of their range (reference/anatomy.md) unless
// a wrist nod or wag asks for it, the idle arm still in one-handed signs.
import { apply, carryPoint, rotationDeg, sub, transpose } from './kin.mjs';
import { cm, tailPoint, wristBend, FINGERS } from './hand.mjs';

const STEP_LIMIT = 20;          // degrees per frame at 30 fps
const IDLE_LIMIT = 2;           // degrees an idle arm's channel may drift
// Wrist ranges of reference/anatomy.md, the generous end where it gives two.
const WRIST = { flexion: 80, extension: 70, radial: 20, ulnar: 35 };
const WRIST_SHARE = 0.8;

const unwrap = (d) => ((d + 540) % 360) - 180;

// Checks over every frame: steps, elbow height, face crossing, wrist range,
// the idle arm. Pushes failures (one per check and entry, the worst frame).
export function checkFrames(ctx, motion, poses, exp, two, push) {
  const sk = ctx.skeleton;
  const fpsScale = (motion.fps ?? 30) / 30;
  const L = ctx.sites.levels;
  const lm = ctx.sites.landmarks;
  const worst = {};
  const note = (check, value, frame, measured, wanted) => {
    if (!worst[check] || value > worst[check].value) worst[check] = { value, frame, measured, wanted };
  };
  const atFace = exp.some((ph) => ph.hands.some((h) => h.location && L[h.location.level]?.face));
  const extremeWrist = exp.some((ph) => ph.wristMove === 'nod' || ph.wristMove === 'wag');
  const arms = two ? ['right', 'left'] : ['right'];
  const nb = motion.bones.length;
  for (let f = 0; f < poses.length; f++) {
    const pose = poses[f];
    if (f > 0) {
      const a = motion.frames[f - 1];
      const b = motion.frames[f];
      for (let c = 0; c < nb * 3; c++) {
        const d = Math.abs(unwrap(b[c] - a[c])) * fpsScale;
        if (d > STEP_LIMIT) note('channel_step', d, f, `${motion.bones[Math.floor(c / 3)]}.${'xyz'[c % 3]} ${d.toFixed(0)}° in one frame`, `≤ ${STEP_LIMIT}° per frame at 30 fps`);
      }
      for (let i = 0; i < sk.length; i++) {
        const d = rotationDeg(poses[f - 1][i].R, pose[i].R) * fpsScale;
        if (d > STEP_LIMIT) note('rotation_step', d, f, `${sk[i].name} turns ${d.toFixed(0)}° in one frame`, `≤ ${STEP_LIMIT}° per frame at 30 fps`);
      }
    }
    const chinY = carryPoint(pose, ctx.rest, ctx.at.get('head'), lm.chin)[1];
    for (const side of arms) {
      const sh = pose[ctx.at.get(side + 'UpperArm')].t;
      const el = pose[ctx.at.get(side + 'LowerArm')].t;
      const wr = pose[ctx.at.get(side + 'Hand')].t;
      if (wr[1] < chinY && el[1] > sh[1] + 0.01) {
        note('elbow_high', el[1] - sh[1], f, `${side} elbow ${cm(el[1] - sh[1])} cm above the shoulder, wrist ${cm(chinY - wr[1])} cm below the chin`, 'elbow not above the shoulder while the hand is below the chin');
      }
      if (!atFace) {
        const pts = [];
        for (let k = 0; k <= 4; k++) pts.push(el.map((x, j) => x + (wr[j] - x) * k / 4));
        for (const fn of FINGERS) pts.push(tailPoint(sk, pose, ctx.at.get(side + fn[0].toUpperCase() + fn.slice(1) + 'Distal')));
        const head = pose[ctx.at.get('head')];
        for (const p of pts) {
          // The face's front: between the ears' x less a fifth, from the chin
          // to the brows, in front of the chin's depth (head-carried).
          const q = apply(transpose(head.R), sub(p, head.t));
          const rest = q.map((x, k) => x + ctx.rest[ctx.at.get('head')].t[k]);
          if (Math.abs(rest[0]) < lm.earX * 0.8 && rest[1] > lm.chin[1] && rest[1] < lm.brows[1] + 0.02 && rest[2] > lm.chin[2]) {
            note('face_cross', rest[2] - lm.chin[2], f, `${side} forearm/hand in front of the face at y ${cm(p[1])} cm, x ${cm(p[0])} cm`, 'no forearm or hand across the face (the site is not at the face)');
            break;
          }
        }
      }
      if (!extremeWrist) {
        const w = wristBend(sk, pose, side);
        const shares = [
          ['flexion', w.flexion > 0 ? w.flexion / WRIST.flexion : -w.flexion / WRIST.extension, w.flexion > 0 ? 'flexion' : 'extension', Math.abs(w.flexion)],
          ['deviation', w.radial > 0 ? w.radial / WRIST.radial : -w.radial / WRIST.ulnar, w.radial > 0 ? 'radial' : 'ulnar', Math.abs(w.radial)],
        ];
        for (const [, share, kind, deg] of shares) {
          if (share > WRIST_SHARE) note('wrist_range', share, f, `${side} wrist ${kind} ${deg.toFixed(0)}° (${(share * 100).toFixed(0)}% of ${WRIST[kind]}°)`, `inside ${WRIST_SHARE * 100}% of the range`);
        }
      }
    }
  }
  if (!two) {
    let drift = 0;
    let what = '';
    motion.bones.forEach((n, i) => {
      if (!/^left(Shoulder|UpperArm|LowerArm|Hand)$/.test(n)) return;
      for (let c = 0; c < 3; c++) {
        const v = motion.frames.map((row) => row[i * 3 + c]);
        const d = Math.max(...v) - Math.min(...v);
        if (d > drift) { drift = d; what = `${n}.${'xyz'[c]}`; }
      }
    });
    if (drift > IDLE_LIMIT) note('idle_arm', drift, 0, `${what} moves ${drift.toFixed(1)}°`, `the idle left arm still (≤ ${IDLE_LIMIT}°)`);
  }
  for (const [check, w] of Object.entries(worst)) push({ phase: 'all', frame: w.frame, hand: '-', check, measured: w.measured, wanted: w.wanted });
}
