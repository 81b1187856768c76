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
before(async () => {
  server = await startServer();
  base = `${server.url}/api/v1`;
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

test('the checks on hand-built poses of the real avatar say what the pose is', async () => {
  const { ctx } = await avatarContext(base);
  const still = (p, n = 3) => Array.from({ length: n }, () => p);
  const chestRight = { level: 'chest', side: 'right', contact: false };

  // The T-pose: palm down, fingers to the signer's right, the hand 70 cm
  // out at the shoulder's height: palm and fingers pass, the place fails
  // (far too high and too far out for the chest).
  const tpose = evaluate(ctx, 't-pose', one({ palm: 'down', fingers: 'right', location: chestRight }), motionOf(ctx, still({})));
  assert.deepEqual(checksOf(tpose), ['height', 'side'], JSON.stringify(tpose, null, 1));
  const wrongPalm = evaluate(ctx, 't-pose', one({ palm: 'up', fingers: 'right', location: chestRight }), motionOf(ctx, still({})));
  assert.match(wrongPalm.find((f) => f.check === 'palm').measured, /180° off/);

  // The right forearm turned -90° about its axis: the palm faces away
  // (Rx(-90) · (0, -1, 0) = (0, 0, 1)); "down" is then 90° off.
  const turned = motionOf(ctx, still({ rightLowerArm: [-90, 0, 0] }));
  assert.ok(!evaluate(ctx, 'turned', one({ palm: 'away', fingers: 'right', location: chestRight }), turned).some((f) => f.check === 'palm'));
  assert.match(evaluate(ctx, 'turned', one({ palm: 'down', fingers: 'right', location: chestRight }), turned)
    .find((f) => f.check === 'palm').measured, /\b90° off/);

  // The upper arm raised 30° with the forearm hanging straight down: the
  // elbow 0.28 · sin 30° = 14 cm over the shoulder, the wrist 11 cm under it.
  const raised = evaluate(ctx, 'raised', one({ palm: 'down', fingers: 'down', location: chestRight }),
    motionOf(ctx, still({ rightUpperArm: [0, 0, -30], rightLowerArm: [0, 0, 120] })));
  assert.match(raised.find((f) => f.check === 'elbow_high')?.measured ?? 'none', /elbow 14\.0 cm above/);

  // A 30° step of a channel in one frame; the idle left arm drifting 5°.
  const steps = [0, 5, 10, 40, 45].map((z) => ({ rightUpperArm: [0, 0, z], leftUpperArm: [0, 0, z / 9] }));
  const stepped = evaluate(ctx, 'stepped', one({ palm: 'down', fingers: 'right', location: chestRight }), motionOf(ctx, steps));
  const step = stepped.find((f) => f.check === 'channel_step');
  assert.equal(step?.frame, 3);
  assert.match(step.measured, /rightUpperArm\.z 30°/);
  assert.match(stepped.find((f) => f.check === 'rotation_step').measured, /rightUpperArm turns 30°/);
  assert.match(stepped.find((f) => f.check === 'idle_arm').measured, /leftUpperArm\.z moves 5\.0°/);

  // The wrist flexed 70° of its 80°: beyond 80% of the range; 50° is inside.
  const flexed = (z) => evaluate(ctx, 'flexed', one({ palm: 'down', fingers: 'right', location: chestRight }), motionOf(ctx, still({ rightHand: [0, 0, z] })));
  assert.match(flexed(70).find((f) => f.check === 'wrist_range')?.measured ?? 'none', /flexion 70° \(88% of 80°\)/);
  assert.ok(!flexed(50).some((f) => f.check === 'wrist_range'));

  // A description of two phases with one key frame is a test error.
  const twoPhases = { hands: 1, phases: [one({ palm: 'down', fingers: 'right', location: chestRight }).phases[0], one({ palm: 'down', fingers: 'right', location: chestRight }).phases[0]] };
  assert.ok(evaluate(ctx, 'keys', twoPhases, motionOf(ctx, still({}))).some((f) => f.check === 'keys'));

  // The sites lie where a face and a trunk have them, top to bottom.
  const L = ctx.sites.levels;
  const order = ['forehead', 'brows', 'eyes_ears', 'cheeks', 'mouth', 'chin', 'under_chin', 'neck_shoulders', 'chest', 'waist'];
  order.slice(1).forEach((id, i) => assert.ok(L[id].y < L[order[i]].y, `${id} ${L[id].y} is not below ${order[i]} ${L[order[i]].y}`));
});

test('every synthesised sign shows what its description says (known failures aside)', { timeout: 180000 }, async () => {
  const run = await runMeaning(base);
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
