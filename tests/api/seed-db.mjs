// Creates and seeds a database with this build, for the tests to copy
// (ZHEST_SEED_DB, tests/api/lib.mjs): node tests/api/seed-db.mjs OUT.db
// The daemon's first start is the one under test elsewhere ({ fresh: true }).
import { access, rename, rm } from 'node:fs/promises';
import { request, startServer } from './lib.mjs';

const out = process.argv[2];
if (!out) {
  console.error('usage: node tests/api/seed-db.mjs OUT.db');
  process.exit(2);
}
const partial = `${out}.partial`;
await rm(partial, { force: true });
const srv = await startServer({ fresh: true, args: ['--db', partial] });
const health = (await request(`${srv.url}/api/v1/health`)).json();
await srv.stop();
// A clean stop checkpoints the WAL into the file; a WAL left beside it
// would be lost by a copy of the file alone.
const walLeft = await access(`${partial}-wal`).then(() => true, () => false);
if (walLeft || !(health.signs > 0)) {
  console.error(`seed-db: ${walLeft ? 'a WAL was left beside the database' : 'no signs were seeded'}`);
  process.exit(1);
}
await rename(partial, out);
console.log(`seed-db: ${out} with ${health.signs} signs`);
