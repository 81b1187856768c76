// Hardening (issue 13) of what is kept: the database file is the owner's
// only, tokens can be listed, revoked and made to expire and record their
// last use, and a POST /api/v1/signs retried with the same Idempotency-Key
// returns the first answer instead of making a duplicate.
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import { stat } from 'node:fs/promises';
import path from 'node:path';
import { after, before, test } from 'node:test';

import { repoRoot, startServer, zhestd } from './lib.mjs';

const schema = process.env.ZHEST_SCHEMA || path.join(repoRoot, 'schema');
let srv;
let db;

const cli = (...args) => spawnSync(zhestd, ['token', ...args, '--db', db, '--schema', schema], { encoding: 'utf8' });
const create = (name, ...more) => execFileSync(zhestd, ['token', 'create', name, ...more, '--db', db, '--schema', schema],
  { encoding: 'utf8' }).trim();
const list = () => cli('list').stdout.trim().split('\n').filter(Boolean).map((l) => l.split('\t'));

const entry = (gloss) => ({
  gloss, words: [gloss.toLowerCase()], kind: 'sign', provenance: 'written by the hardening test',
  description: { phases: [{ dominant: { handshape: 'flat', palm: 'self', fingers: 'left',
    location: { level: 'chest', side: 'centre', contact: false } } }] },
});

async function write(token, body, headers = {}) {
  const res = await fetch(`${srv.url}/api/v1/signs`, {
    method: 'POST',
    headers: { 'content-type': 'application/json', authorization: `Bearer ${token}`, ...headers },
    body: JSON.stringify(body),
  });
  return { status: res.status, location: res.headers.get('location'), body: await res.json() };
}

const signCount = async () => (await (await fetch(`${srv.url}/api/v1/health`)).json()).signs;

before(async () => {
  srv = await startServer({ fresh: true }); // the database's creation is under test
  db = path.join(srv.tmp, 'zhest.db');
});
after(async () => { await srv?.stop(); });

test('the database and its WAL are created readable by their owner only', async () => {
  assert.equal((await fetch(`${srv.url}/api/v1/health`)).status, 200); // a worker's connection is open
  for (const f of [db, `${db}-wal`, `${db}-shm`]) {
    const mode = (await stat(f)).mode & 0o777;
    assert.equal(mode.toString(8), '600', f);
  }
});

test('token list shows each token with its expiry and last use; revoke ends it', async () => {
  const alice = create('alice');
  const bob = create('bob', '--expires', '30');
  let rows = list();
  const a = rows.find((r) => r[1] === 'alice');
  const b = rows.find((r) => r[1] === 'bob');
  assert.equal(a[3], 'expires never');
  assert.match(b[3], /^expires \d{4}-\d\d-\d\dT/);
  assert.equal(a[4], 'last used never');
  assert.ok(!rows.flat().some((cell) => cell.includes(alice) || cell.includes(bob)), 'a token is shown again');

  assert.equal((await write(alice, entry('АЛІСА'))).status, 201);
  rows = list();
  assert.match(rows.find((r) => r[1] === 'alice')[4], /^last used \d{4}-\d\d-\d\dT/);
  assert.equal(rows.find((r) => r[1] === 'bob')[4], 'last used never');

  const revoked = cli('revoke', a[0]);
  assert.equal(revoked.status, 0, revoked.stderr);
  assert.equal((await write(alice, entry('АЛІСА ЗНОВУ'))).status, 403);
  assert.equal((await write(bob, entry('БОБ'))).status, 201);
  assert.ok(!list().some((r) => r[1] === 'alice'));

  const again = cli('revoke', a[0]);
  assert.equal(again.status, 2);
  assert.match(again.stderr, /no token has this id/);
  for (const bad of [['create', 'x', '--expires', '0'], ['create', 'x', '--expires', 'soon'], ['revoke', 'abc'], ['list', 'extra']]) {
    assert.equal(cli(...bad).status, 2, bad.join(' '));
  }
});

test('a token past its expiry is 401 token_expired in the JSON shape, and the refusal is not a use', async () => {
  const old = create('old', '--expires', '2020-01-01T00:00:00Z');
  const later = create('later', '--expires', '2099-12-31T23:59:59Z');
  let rows = list();
  assert.equal(rows.find((r) => r[1] === 'old')[3], 'expires 2020-01-01T00:00:00Z');
  assert.equal(rows.find((r) => r[1] === 'later')[3], 'expires 2099-12-31T23:59:59Z');

  const before = await signCount();
  const refused = await write(old, entry('ЗАСТАРІЛИЙ'));
  assert.equal(refused.status, 401);
  assert.equal(refused.body.error.code, 'token_expired');
  assert.equal(refused.body.error.field, 'Authorization');
  assert.match(refused.body.error.message, /expired/);
  assert.equal(await signCount(), before, 'nothing was written');
  assert.equal((await write(later, entry('ПІЗНІШЕ'))).status, 201);

  rows = list();
  assert.equal(rows.find((r) => r[1] === 'old')[4], 'last used never');
  assert.match(rows.find((r) => r[1] === 'later')[4], /^last used \d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ$/);
  for (const bad of ['2020-13-01T00:00:00Z', '2020-01-01', '2020-01-01T00:00:00', '2020-01-01T00:00:00Z junk']) {
    assert.equal(cli('create', 'x', '--expires', bad).status, 2, bad);
  }
});

test('a retried POST with the same Idempotency-Key returns the first answer, not a duplicate', async () => {
  const token = create('retry');
  const before = await signCount();
  const first = await write(token, entry('ПОВТОР'), { 'Idempotency-Key': 'k-123' });
  assert.equal(first.status, 201);
  const retry = await write(token, entry('ПОВТОР'), { 'Idempotency-Key': 'k-123' });
  assert.equal(retry.status, 201);
  assert.equal(retry.location, first.location);
  assert.equal(retry.body.id, first.body.id);
  assert.equal(await signCount(), before + 1);

  const other = await write(token, entry('ІНШИЙ'), { 'Idempotency-Key': 'k-123' });
  assert.equal(other.status, 422);
  assert.equal(other.body.error.field, 'Idempotency-Key');
  const bad = await write(token, entry('ПОГАНИЙ'), { 'Idempotency-Key': 'has space' });
  assert.equal(bad.status, 400);
  assert.equal(bad.body.error.field, 'Idempotency-Key');
  // without a key every POST is a new sign
  assert.equal((await write(token, entry('БЕЗ КЛЮЧА'))).status, 201);
  assert.equal((await write(token, entry('БЕЗ КЛЮЧА'))).status, 201);
  assert.equal(await signCount(), before + 3);
});
