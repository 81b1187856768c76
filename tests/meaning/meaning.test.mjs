// The meaning check (issue 9): every seed sign and an inventory sweep,
// synthesised by a real zhestd and measured from outside. Failures listed
// in known-failures.json are tolerated while synthesis is being fixed; any
// other failure fails, and so does a listed one that passes now (the list
// only shrinks). Regenerate it: node tests/meaning/report.mjs --write-known
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { startServer } from '../api/lib.mjs';
import { evaluate } from './checks.mjs';
import { avatarContext, formatReport, readKnown, runMeaning, writeReport, REPORT_PATH } from './report.mjs';

let server;
let base;
let context;
let ctx;
before(async () => {
  server = await startServer();
  base = `${server.url}/api/v1`;
  context = await avatarContext(base);
  ({ ctx } = context);
});
after(async () => { await server.stop(); });

// A motion of the avatar's bones held in hand-built poses: poses[f] maps
// bone name -> [x, y, z] degrees.
function motionOf(ctx, poses) {
  const bones = ctx.skeleton.map((b) => b.name);
  return {
    fps: 30, bones,
    frames: poses.map((p) => bones.flatMap((n) => p[n] ?? [0, 0, 0])),
    segments: [{ kind: 'sign', start: 0, end: poses.length - 1, keys: [0] }],
  };
}
const one = (hand) => ({ hands: 1, phases: [{ dominant: { handshape: 'flat', ...hand } }] });
const checksOf = (list) => [...new Set(list.map((f) => f.check))].sort();

const still = (p, n = 3) => Array.from({ length: n }, () => p);
const chestRight = { level: 'chest', side: 'right', contact: false };
const flat = (hand) => one({ palm: 'down', fingers: 'right', location: chestRight, ...hand });

test('palm, fingers, flexion and thumb on hand-built poses of the real avatar', () => {
  const tpose = motionOf(ctx, still({}));
  // The T-pose: palm down, fingers to the signer's right, the hand 70 cm
  // out at the shoulder's height: palm, fingers, flexion and thumb pass,
  // the place fails (far too high and too far out for the chest).
  const ok = evaluate(ctx, 't-pose', flat({}), tpose);
  assert.deepEqual(checksOf(ok), ['height', 'side'], JSON.stringify(ok, null, 1));
  assert.match(evaluate(ctx, 't-pose', flat({ palm: 'up' }), tpose).find((f) => f.check === 'palm').measured, /180° off/);
  assert.match(evaluate(ctx, 't-pose', flat({ palm: 'self', fingers: 'up' }), tpose).find((f) => f.check === 'fingers').measured, /\b90° off/);
  // A fist asked of a flat hand: four fingers straight, the thumb not across.
  const fist = evaluate(ctx, 't-pose', flat({ handshape: 'fist' }), tpose);
  assert.equal(fist.filter((f) => f.check === 'finger_flexion' && f.phase === '0').length, 4);
  assert.match(fist.find((f) => f.check === 'finger_flexion').measured, /index straight \(0\/0\/0°\)/);
  assert.ok(fist.some((f) => f.check === 'thumb'));
  // Five spread fingers asked of fingers lying side by side (0° apart).
  assert.match(evaluate(ctx, 't-pose', flat({ handshape: 'five' }), tpose).find((f) => f.check === 'mutual')?.measured ?? 'none', /index-middle 0°/);

  // The right forearm turned -90° about its axis: the palm faces away
  // (Rx(-90) · (0, -1, 0) = (0, 0, 1)); "down" is then 90° off.
  const turned = motionOf(ctx, still({ rightLowerArm: [-90, 0, 0] }));
  assert.ok(!evaluate(ctx, 'turned', flat({ palm: 'away' }), turned).some((f) => f.check === 'palm'));
  assert.match(evaluate(ctx, 'turned', flat({}), turned).find((f) => f.check === 'palm').measured, /\b90° off/);

  // A description of two phases with one key frame is a test error.
  const twoPhases = { hands: 1, phases: [flat({}).phases[0], flat({}).phases[0]] };
  assert.ok(evaluate(ctx, 'keys', twoPhases, tpose).some((f) => f.check === 'keys'));
});

test('place, contact, the hands and movement on hand-built poses of the real avatar', () => {
  const tpose = motionOf(ctx, still({}));
  // Contact asked, the hand 50 cm from the body.
  const contact = evaluate(ctx, 't-pose', flat({ location: { ...chestRight, contact: true } }), tpose);
  assert.match(contact.find((f) => f.check === 'contact')?.measured ?? 'none', /no skin within/);
  // The right arm hanging (Rz(90) turns -X to -Y and the palm to +X): the
  // palm against the right thigh, fingers down. Contact below the waist on
  // the right passes every check; without contact the hand is not clear.
  const hanging = motionOf(ctx, still({ rightUpperArm: [0, 0, 90] }));
  const thigh = (contact) => one({ palm: 'left', fingers: 'down', location: { level: 'below_waist', side: 'right', contact } });
  assert.deepEqual(evaluate(ctx, 'hanging', thigh(true), hanging), []);
  assert.deepEqual(checksOf(evaluate(ctx, 'hanging', thigh(false), hanging)), ['clear']);
  // Two hands said to touch, 1.4 m apart; then said to be apart.
  const two = (relation) => ({ hands: 2, phases: [{ ...flat({}).phases[0], relation }] });
  assert.ok(evaluate(ctx, 't-pose', two('facing_touching'), tpose).some((f) => f.check === 'hands_touch'));
  assert.ok(!evaluate(ctx, 't-pose', two('facing_horizontal'), tpose).some((f) => f.check === 'hands_touch'));
  // A movement up that does not move.
  const moved = { hands: 1, phases: [{ ...flat({}).phases[0], movement: { direction: 'up', size: 0.1 } }] };
  assert.match(evaluate(ctx, 'still', moved, tpose).find((f) => f.check === 'movement')?.measured ?? 'none', /farthest point .* at 0\.0 cm/);
  // The same movement made: the right shoulder raises the arm 10° a frame
  // (the wrist rises 0.71 · sin 30° = 35 cm), which passes the movement
  // check and fails no step.
  const rising = motionOf(ctx, [0, -10, -20, -30].map((z) => ({ rightUpperArm: [0, 0, z] })));
  const up = evaluate(ctx, 'rising', moved, rising);
  assert.ok(!up.some((f) => ['movement', 'channel_step', 'rotation_step'].includes(f.check)), JSON.stringify(up, null, 1));

  // Raised brows and a nod asked of a still face and head; then made.
  const faced = { hands: 1, phases: [{ ...flat({}).phases[0], face: { brows: 'raised' }, head: 'nod' }] };
  assert.deepEqual(checksOf(evaluate(ctx, 'still', faced, tpose)).filter((c) => c === 'face' || c === 'head'), ['face', 'head']);
  const nodding = motionOf(ctx, [0, 10, 0].map((x) => ({ head: [x, 0, 0] })));
  nodding.morphs = { names: ['browInnerUp'], frames: [[0], [0.6], [0]] };
  assert.ok(!evaluate(ctx, 'nodding', faced, nodding).some((f) => f.check === 'face' || f.check === 'head'));

  // The sites lie where a face and a trunk have them, top to bottom.
  const L = ctx.sites.levels;
  const order = ['forehead', 'brows', 'eyes_ears', 'cheeks', 'mouth', 'chin', 'under_chin', 'neck_shoulders', 'chest', 'waist'];
  order.slice(1).forEach((id, i) => assert.ok(L[id].y < L[order[i]].y, `${id} ${L[id].y} is not below ${order[i]} ${L[order[i]].y}`));
});

test('naturalness checks on hand-built motions of the real avatar', () => {
  // The upper arm raised 30° with the forearm hanging straight down: the
  // elbow 0.28 · sin 30° = 14 cm over the shoulder, the wrist under the chin.
  const raised = evaluate(ctx, 'raised', flat({ fingers: 'down' }), motionOf(ctx, still({ rightUpperArm: [0, 0, -30], rightLowerArm: [0, 0, 120] })));
  assert.match(raised.find((f) => f.check === 'elbow_high')?.measured ?? 'none', /elbow 14\.0 cm above/);

  // The upper arm forward and 30° up (Rx(-30) · Ry(90) turns -X to
  // (0, 0.5, 0.87)), the forearm turned to +X: it crosses in front of the
  // face at the elbow's height, 1.42 + 0.14 m. Not a failure when the site
  // is the mouth.
  const across = motionOf(ctx, still({ rightUpperArm: [-30, 90, 0], rightLowerArm: [0, 90, 0] }));
  assert.match(evaluate(ctx, 'across', flat({}), across).find((f) => f.check === 'face_cross')?.measured ?? 'none', /at y 156\.0 cm/);
  assert.ok(!evaluate(ctx, 'across', flat({ location: { level: 'mouth', side: 'centre', contact: false } }), across).some((f) => f.check === 'face_cross'));

  // A 30° step of a channel in one frame; the idle left arm drifting 5°.
  const steps = [0, 5, 10, 40, 45].map((z) => ({ rightUpperArm: [0, 0, z], leftUpperArm: [0, 0, z / 9] }));
  const stepped = evaluate(ctx, 'stepped', flat({}), motionOf(ctx, steps));
  const step = stepped.find((f) => f.check === 'channel_step');
  assert.equal(step?.frame, 3);
  assert.match(step.measured, /rightUpperArm\.z 30°/);
  assert.match(stepped.find((f) => f.check === 'rotation_step').measured, /rightUpperArm turns 30°/);
  assert.match(stepped.find((f) => f.check === 'idle_arm').measured, /leftUpperArm\.z moves 5\.0°/);
  // 350° to -5° is a 5° step, not 355°.
  assert.ok(!evaluate(ctx, 'wrap', flat({}), motionOf(ctx, [{ rightHand: [350, 0, 0] }, { rightHand: [-5, 0, 0] }])).some((f) => f.check === 'channel_step'));

  // The wrist flexed 70° of its 80°: beyond 80% of the range; 50° is
  // inside; a wrist nod may go there.
  const flexed = (z, hand = {}) => evaluate(ctx, 'flexed', flat(hand), motionOf(ctx, still({ rightHand: [0, 0, z] })));
  assert.match(flexed(70).find((f) => f.check === 'wrist_range')?.measured ?? 'none', /flexion 70° \(88% of 80°\)/);
  assert.ok(!flexed(50).some((f) => f.check === 'wrist_range'));
  const nod = { hands: 1, phases: [{ ...flat({}).phases[0], movement: { wrist: 'nod' } }] };
  assert.ok(!evaluate(ctx, 'nod', nod, motionOf(ctx, still({ rightHand: [0, 0, 70] }))).some((f) => f.check === 'wrist_range'));
});

test('every synthesised sign shows what its description says (known failures aside)', { timeout: 600000 }, async () => {
  const run = await runMeaning(base, '', context);
  const known = await readKnown();
  const rep = formatReport(run, known);
  await writeReport(rep.text);
  console.log(`\n*** meaning check: ${known.length} KNOWN FAILURES tolerated (entry | check pairs in ` +
    `tests/meaning/known-failures.json); report: ${REPORT_PATH} ***\n` + rep.text.split('\nevery failure')[0]);
  assert.deepEqual(run.errors, [], 'the check itself failed on some entries');
  assert.ok(run.entries >= 100, `only ${run.entries} entries were measured`);
  const shown = (pairs) => pairs.map((p) => {
    const [entry, check] = p.split(' | ');
    const detail = run.failures.filter((f) => f.entry === entry && f.check === check)
      .map((f) => `    ${f.phase}${f.frame !== undefined ? ` @${f.frame}` : ''} ${f.hand}: ${f.measured}; wanted ${f.wanted}`);
    return [`  ${p}`, ...detail].join('\n');
  }).join('\n');
  assert.equal(rep.fresh.length, 0, `new meaning failures:\n${shown(rep.fresh)}`);
  assert.equal(rep.passing.length, 0, `listed in known-failures.json but passing now; remove them ` +
    `(node tests/meaning/report.mjs --write-known):\n${rep.passing.map((p) => `  ${p}`).join('\n')}`);
});
