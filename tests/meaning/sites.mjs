// Body sites of the notation's location levels, found on the avatar's own
// mesh (its rest pose) and not from server code: each landmark is read off
// the vertices that a morph target moves or off the skin's shape, so an error
// in how synthesis aims is caught by a measure made another way.
import { mainBone } from './kin.mjs';

const FACE_BONES = /^(head|jaw|leftEye|rightEye)$/;
const LIMB = /Arm|Hand|Thumb|Index|Middle|Ring|Little|Shoulder|Leg|Foot|Toes/;

// Centroid of the vertices that morphs `names` move by more than 30% of
// each one's largest displacement; `pick(x)` keeps one side. Morphs the
// avatar lacks are skipped (an imported figure may have only some of the
// ARKit set); null when it has none of them. Returns [x, y, z] or null.
function morphCentroid(mesh, names, pick = () => true) {
  const P = mesh.positions;
  let n = 0;
  const c = [0, 0, 0];
  for (const name of names) {
    const d = mesh.morphs[name];
    if (!d) continue;
    let max = 0;
    for (let v = 0; v < mesh.count; v++) max = Math.max(max, Math.hypot(d[v * 3], d[v * 3 + 1], d[v * 3 + 2]));
    for (let v = 0; v < mesh.count; v++) {
      if (Math.hypot(d[v * 3], d[v * 3 + 1], d[v * 3 + 2]) > 0.3 * max && pick(P[v * 3])) {
        n++;
        for (let k = 0; k < 3; k++) c[k] += P[v * 3 + k];
      }
    }
  }
  return n ? c.map((x) => x / n) : null;
}

// Landmarks and, from them, the sites. Returns { landmarks, levels } where
// levels[id] = { y, lo, hi, bone, face, sideX, centreHalf, sideMin, outer }:
// the wanted height y, the accepted height interval [lo, hi] (y ± 3 cm,
// one-sided for above_head and below_waist), the bone that carries the site
// when the body moves, whether the level is at the face, the x of its left
// site (the right one is -sideX), the half-width of the centre band and the
// outer |x| limit of the side bands. A face level whose landmarks the
// avatar's morphs do not give (all of them without both eye blinks) is left
// out, so a sign placed there fails as an unknown level.
export function findSites(mesh, skeleton) {
  const P = mesh.positions;
  const mb = mainBone(mesh, skeleton);
  const boneName = (v) => skeleton[mb[v]].name;
  const TOL = 0.03;

  const mouth = morphCentroid(mesh, ['mouthSmileLeft', 'mouthSmileRight', 'mouthFunnel', 'mouthPucker']);
  const eyeL = morphCentroid(mesh, ['eyeBlinkLeft'], (x) => x > 0);
  const eyeR = morphCentroid(mesh, ['eyeBlinkRight'], (x) => x < 0);
  const brows = morphCentroid(mesh, ['browInnerUp', 'browDownLeft', 'browDownRight', 'browOuterUpLeft', 'browOuterUpRight']);
  const cheekL = morphCentroid(mesh, ['cheekPuff'], (x) => x > 0.02);
  const eyeY = eyeL && eyeR ? (eyeL[1] + eyeR[1]) / 2 : NaN;

  // Chin: the lowest face vertex near the midline that is in front of the
  // mouth's depth less 3 cm (so the throat below and behind it does not count).
  let chin = null;
  let top = null;
  let earX = 0;
  for (let v = 0; v < mesh.count; v++) {
    if (!FACE_BONES.test(boneName(v))) continue;
    const x = P[v * 3]; const y = P[v * 3 + 1]; const z = P[v * 3 + 2];
    if (mouth && Math.abs(x) < 0.01 && z > mouth[2] - 0.03 && y < mouth[1] && (!chin || y < chin[1])) chin = [x, y, z];
    if (!top || y > top[1]) top = [x, y, z];
    // Ears: the head's lateral extremes at eye height.
    if (Math.abs(y - eyeY) < 0.01) earX = Math.max(earX, Math.abs(x));
  }

  // Shoulder top: the highest skin within 3 cm (in x and z) above the left
  // upper arm's joint (the avatar is symmetric; the right one is mirrored).
  const ua = skeleton.findIndex((b) => b.name === 'leftUpperArm');
  const chain = [];
  for (let i = ua; i >= 0; i = skeleton[i].parent) chain.push(i);
  const joint = chain.reduce((p, i) => [p[0] + skeleton[i].offset[0], p[1] + skeleton[i].offset[1], p[2] + skeleton[i].offset[2]], [0, 0, 0]);
  let shoulderTop = null;
  for (let v = 0; v < mesh.count; v++) {
    if (Math.abs(P[v * 3] - joint[0]) < 0.03 && Math.abs(P[v * 3 + 2] - joint[2]) < 0.03 &&
        (!shoulderTop || P[v * 3 + 1] > shoulderTop[1])) shoulderTop = [P[v * 3], P[v * 3 + 1], P[v * 3 + 2]];
  }

  // Torso slices (trunk vertices, no limbs, no head) every centimetre
  // between the hip joint and the shoulder top: half-width and front z.
  const upperLeg = skeleton.find((b) => b.name === 'leftUpperLeg');
  const hipY = skeleton[0].offset[1] + upperLeg.offset[1];
  const slices = [];
  for (let y = hipY; y < shoulderTop[1] - 0.05; y += 0.01) slices.push({ y, half: 0, front: -1 });
  for (let v = 0; v < mesh.count; v++) {
    const b = boneName(v);
    if (LIMB.test(b) || FACE_BONES.test(b)) continue;
    const k = Math.round((P[v * 3 + 1] - hipY) / 0.01);
    if (k < 0 || k >= slices.length) continue;
    slices[k].half = Math.max(slices[k].half, Math.abs(P[v * 3]));
    if (Math.abs(P[v * 3]) < 0.04) slices[k].front = Math.max(slices[k].front, P[v * 3 + 2]);
  }
  // Chest: the torso's most forward point in the upper half of the trunk;
  // where several slices are that far forward (a flat front, as on a box
  // figure's chest) the middle of them.
  const midY = (hipY + shoulderTop[1]) / 2;
  const upperSlices = slices.filter((s) => s.y > midY && s.front > -1);
  const front = Math.max(...upperSlices.map((s) => s.front));
  const flat = upperSlices.filter((s) => s.front > front - 1e-6);
  const chest = { y: (flat[0].y + flat[flat.length - 1].y) / 2, front };
  // Waist: the narrowest section between the hip joint and the chest.
  const waist = slices.filter((s) => s.y > hipY + 0.05 && s.y < chest.y - 0.05 && s.half > 0)
    .reduce((a, s) => (s.half < a.half ? s : a));
  // Thigh: the upper leg's skin halfway between the hip joint and the knee.
  const kneeY = hipY + skeleton.find((b) => b.name === 'leftLowerLeg').offset[1];

  const landmarks = { mouth, eyeL, eyeR, brows, cheekL, chin, top, earX, shoulderTop, chest: [0, chest.y, chest.front], waist: [waist.half, waist.y, 0], hipY, kneeY };
  // Side bands: at the face the centre is within half the eyes' spacing
  // plus 2 cm of the midline and a side starts at half the eyes' spacing;
  // on the trunk the centre is within half the shoulders' half-width plus
  // 2 cm and a side starts at half of it. A side ends 12 cm beyond the ears
  // (15 cm beyond the shoulders' tops): a hand further out is not there.
  // VRM makes the upper chest optional; without it the chest carries its sites.
  const upper = skeleton.some((b) => b.name === 'upperChest') ? 'upperChest' : 'chest';
  const eyes = Boolean(eyeL && eyeR);
  const eyeHalf = eyes ? Math.abs(eyeL[0]) / 2 : NaN;
  const face = (y, sideX, bone = 'head') => ({ y, lo: y - TOL, hi: y + TOL, bone, face: true, sideX, centreHalf: eyeHalf + 0.02, sideMin: eyeHalf, outer: earX + 0.12 });
  const torso = (y, sideX, bone) => ({ y, lo: y - TOL, hi: y + TOL, bone, face: false, sideX, centreHalf: shoulderTop[0] / 2 + 0.02, sideMin: shoulderTop[0] / 2, outer: shoulderTop[0] + 0.15 });
  const levels = {
    // Above the head: anywhere above the top of the head less 3 cm.
    above_head: eyes && { ...face(top[1] + 0.1, earX), lo: top[1] - TOL, hi: Infinity },
    // Forehead: a third of the way from the brow line to the top of the head.
    forehead: eyes && brows && face(brows[1] + (top[1] - brows[1]) / 3, eyeL[0]),
    brows: eyes && brows && face(brows[1], eyeL[0]),
    // Eye line; at the sides the ears (the head's extremes at eye height).
    eyes_ears: eyes && face(eyeY, earX),
    cheeks: eyes && cheekL && face(cheekL[1], cheekL[0]),
    mouth: eyes && mouth && face(mouth[1], Math.abs(mouth[0]) + 0.025),
    chin: eyes && chin && face(chin[1], 0.03),
    // Under the chin: 2 cm below the chin's lowest front point.
    under_chin: eyes && chin && face(chin[1] - 0.02, 0.03),
    // Neck and shoulders: the height of the shoulders' tops.
    neck_shoulders: torso(shoulderTop[1], shoulderTop[0], upper),
    chest: torso(chest.y, shoulderTop[0] * 0.6, upper),
    waist: torso(waist.y, waist.half * 0.7, 'spine'),
    // Below the waist: anywhere from the knee to 3 cm under the waist.
    below_waist: { ...torso((hipY + kneeY) / 2, Math.abs(upperLeg.offset[0]), 'hips'), lo: kneeY, hi: waist.y - TOL },
  };
  for (const id of Object.keys(levels)) if (!levels[id]) delete levels[id];
  return { landmarks, levels };
}
