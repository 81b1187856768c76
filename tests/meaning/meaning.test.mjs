// The meaning check (issue 9): every seed sign and an inventory sweep,
// synthesised by a real zhestd and measured from outside. Failures listed
// in known-failures.json are tolerated while synthesis is being fixed; any
// other failure fails, and so does a listed one that passes now (the list
// only shrinks). Regenerate it: node tests/meaning/report.mjs --write-known
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { formatReport, readKnown, runMeaning, writeReport, REPORT_PATH } from './report.mjs';

test('every synthesised sign shows what its description says (known failures aside)', { timeout: 180000 }, async () => {
  const run = await runMeaning();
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
