// The server's errors in the page's language: every code zhestd can send
// (read from its sources) has a sentence of its own in Ukrainian and
// English, every "invalid" message the notation and the routes write is
// worded rather than shown in English, and the field's label goes in front
// when the message is shown away from its field.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync } from 'node:fs';

import { errorLine, errorText, fieldLabel } from '../../web/js/errors.js';
import { setLang } from '../../web/js/i18n.js';

const SERVER = new URL('../../server/', import.meta.url);
const sources = () =>
  readdirSync(SERVER, { recursive: true })
    .filter((f) => f.endsWith('.c'))
    .map((f) => readFileSync(new URL(f, SERVER), 'utf8'))
    .join('\n');

/** The codes of every http_reply_error in the daemon. */
function serverCodes() {
  const codes = new Set();
  for (const m of sources().matchAll(/http_reply_error\([^,]+,[^,]+,\s*"([a-z_]+)"/g)) codes.add(m[1]);
  return codes;
}

/** The literal messages of the notation's and the routes' "invalid" answers. */
function invalidMessages() {
  const src = sources();
  const out = new Set();
  for (const m of src.matchAll(/(?:fail_at\(c, "[^"]*"|bad_input\(r, [^,]+|desc_fail\([^,]+, [^,]+), "((?:[^"\\]|\\.)+)"\)/g)) {
    if (m[1] !== '%s') out.add(m[1].replace(/\\"/g, '"'));
  }
  return out;
}

test('every code zhestd sends is worded in both languages, not by the server message', () => {
  const codes = serverCodes();
  assert.ok(codes.size >= 12, `only ${[...codes]} found in the sources`);
  for (const lang of ['uk', 'en']) {
    setLang(lang);
    for (const code of [...codes].filter((c) => c !== 'invalid')) { // "invalid": by its message, below
      const text = errorText({ code, message: 'SERVER MESSAGE' });
      assert.doesNotMatch(text, /SERVER MESSAGE|^err\./, `${lang} ${code}: ${text}`);
    }
  }
});

test('every invalid message of the notation and the routes is worded, in both languages', () => {
  const messages = invalidMessages();
  assert.ok(messages.size >= 25, `only ${messages.size} messages found`);
  const printf = (m) => m.replace('%g', '0.02').replace('%g', '0.5').replace('%d', '16');
  for (const lang of ['uk', 'en']) {
    setLang(lang);
    for (const message of messages) {
      const text = errorText({ code: 'invalid', message: printf(message) });
      assert.doesNotMatch(text, /^(Помилка|Error): /, `${lang}: «${message}» falls back to the server's words`);
    }
  }
});

test('the words a person reads: ranges with the decimal comma, the field named away from its field', () => {
  setLang('uk');
  const size = { code: 'invalid', message: 'must be a number from 0.02 to 0.5', field: 'description.phases[0].movement.size' };
  assert.equal(errorText(size), 'Має бути число від 0,02 до 0,5.');
  assert.equal(errorLine(size), 'Розмір, м: має бути число від 0,02 до 0,5.');
  assert.equal(errorLine({ code: 'unknown_sign', message: 'no sign has this id', field: 'id' }), 'Такого жесту в словнику немає.');
  assert.equal(
    errorLine({ code: 'unknown_word', message: 'word 2 ("2024") has no sign, and "2" no letter to spell it', field: 'text' }),
    'Слово «2024» не вдається показати: немає ні жесту, ні літери «2».',
  );
  assert.equal(errorLine({ code: 'offline', message: 'Failed to fetch' }), 'Сервер не відповідає. Перевіряю зв’язок…');
  assert.equal(fieldLabel('description.phases[1].dominant.location.level'), 'Рівень');
  assert.equal(fieldLabel('description.phases[0].dominant.handshape.fingers.index'), 'Палець: index');
  assert.equal(fieldLabel('nothing.we.know'), '');
  setLang('en');
  assert.equal(errorText(size), 'Must be a number from 0.02 to 0.5.');
  assert.equal(errorLine({ code: 'invalid', message: 'cannot point the way the palm faces', field: 'description.phases[0].dominant.fingers' }),
    'Finger direction: the fingers cannot point the way the palm faces.');
  // A message of a shape not known here is shown as the server wrote it, marked as an error.
  assert.equal(errorText({ code: 'invalid', message: 'something new' }), 'Error: something new');
  setLang('uk');
});

test('what the model reader cannot show is worded in both languages, naming what it is', async () => {
  const { ModelError } = await import('../../web/js/model-error.js');
  const WEB = new URL('../../web/js/', import.meta.url);
  const codes = new Set();
  for (const f of readdirSync(WEB)) {
    for (const m of readFileSync(new URL(f, WEB), 'utf8').matchAll(/new ModelError\('([a-z_]+)'/g)) codes.add(m[1]);
  }
  assert.ok(codes.size >= 5, `only ${[...codes]}`);
  for (const lang of ['uk', 'en']) {
    setLang(lang);
    for (const code of codes) {
      const text = errorText(new ModelError(code, { name: 'KHR_x', where: 'meshes[1].primitives[0]', message: 'why' }, 'English'));
      assert.doesNotMatch(text, /English|err\.|\{/, `${lang} ${code}: ${text}`);
    }
  }
  setLang('en');
  assert.match(errorText(new ModelError('model_extension', { name: 'KHR_draco_mesh_compression' }, 'x')), /KHR_draco_mesh_compression/);
  setLang('uk');
  assert.match(errorText(new ModelError('model_mode', { where: 'meshes[1].primitives[1]' }, 'x')), /meshes\[1\]\.primitives\[1\].*лінії/);
});
