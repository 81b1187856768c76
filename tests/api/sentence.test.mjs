// Ukrainian text as people write it, against a real zhestd: inflected forms
// find the sign of their dictionary form (in text and in search), numbers
// are signed, common phrases are one sign, and the answer says per word
// what it became and why. The expected signs come from the language (маму
// is the accusative of мама, бачив the past of бачити), not from the code.
// Run against the ASan build to look for memory errors too:
//   make build/zhestd-san && ZHESTD=build/zhestd-san node --test tests/api/sentence.test.mjs
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { startServer } from './lib.mjs';

let srv;
const post = async (body) => {
  const res = await fetch(srv.url + '/api/v1/sequence', {
    method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify(body),
  });
  return { status: res.status, body: await res.json() };
};
const json = async (p) => (await fetch(srv.url + p)).json();
// The glosses signed for each word of the text, in order.
const signedWords = (m) => m.words.map((w, i) => m.segments.filter((s) => s.word === i).map((s) => s.gloss));

before(async () => { srv = await startServer(); });
after(async () => { await srv.stop(); });

test('inflected forms are signed with the sign of their lemma', async () => {
  const cases = [
    ['маму', 'МАМА', 'мама'], ['мамі', 'МАМА', 'мама'], ['мамою', 'МАМА', 'мама'],
    ['бачив', 'БАЧИТИ', 'бачити'], ['бачила', 'БАЧИТИ', 'бачити'], ['бачимо', 'БАЧИТИ', 'бачити'],
    ['школі', 'ШКОЛА', 'школа'], ['лікарем', 'ЛІКАР', 'лікар'], ['працював', 'ПРАЦЮВАТИ', 'працювати'],
  ];
  const { status, body } = await post({ text: cases.map((c) => c[0]).join(' ') });
  assert.equal(status, 200, JSON.stringify(body));
  cases.forEach(([form, gloss, lemma], i) => {
    const w = body.words[i];
    assert.equal(w.text, form);
    assert.equal(w.how, 'lemma', form);
    assert.equal(w.lemma, lemma, form);
    assert.equal(w.gloss, gloss, form);
    assert.equal(w.fingerspelled, false);
    assert.deepEqual(signedWords(body)[i], [gloss], form);
  });
  const mama = body.words[0].sign;
  assert.equal((await json(`/api/v1/signs/${mama}`)).gloss, 'МАМА');
});

test('forms the entry lists are words; capitals and apostrophes do not matter', async () => {
  const { body } = await post({ text: 'Бачу МАМУ, сім’я' });
  assert.deepEqual(body.words.map((w) => [w.text, w.how, w.gloss]),
    [['Бачу', 'word', 'БАЧИТИ'], ['МАМУ', 'lemma', 'МАМА'], ['сім’я', 'word', "СІМ'Я"]]);
});

test('a name the dictionary has no sign for is fingerspelled letter by letter', async () => {
  const { status, body } = await post({ text: 'Жорж' });
  assert.equal(status, 200);
  assert.deepEqual(body.words, [{ text: 'Жорж', how: 'fingerspelled', fingerspelled: true }]);
  assert.deepEqual(body.segments.filter((s) => s.kind === 'letter').map((s) => s.gloss), ['Ж', 'О', 'Р', 'Ж']);
});

test('common phrases are one sign each', async () => {
  const { status, body } = await post({ text: 'Як справи? Добрий вечір! На добраніч.' });
  assert.equal(status, 200, JSON.stringify(body));
  assert.deepEqual(body.words.map((w) => [w.text, w.how, w.gloss]), [
    ['Як справи', 'phrase', 'ЯК СПРАВИ'], ['Добрий вечір', 'phrase', 'ДОБРИЙ ВЕЧІР'],
    ['На добраніч', 'phrase', 'НА ДОБРАНІЧ'],
  ]);
  assert.deepEqual(signedWords(body), [['ЯК СПРАВИ'], ['ДОБРИЙ ВЕЧІР'], ['НА ДОБРАНІЧ']]);
  // The words of a phrase alone are still words.
  const alone = await post({ text: 'як' });
  assert.deepEqual(alone.body.words.map((w) => [w.how, w.gloss]), [['word', 'ЯК']]);
});

test('numbers: their own sign, else digit by digit; never a 400', async () => {
  const { status, body } = await post({ text: 'У 2024 році мені 10, а братові 7; 123' });
  assert.equal(status, 200, JSON.stringify(body));
  const numbers = body.words.filter((w) => w.how === 'number');
  assert.deepEqual(numbers.map((w) => w.text), ['2024', '10', '7', '123']);
  const byText = Object.fromEntries(body.words.map((w, i) => [w.text, signedWords(body)[i]]));
  assert.deepEqual(byText['2024'], ['ДВА', 'НУЛЬ', 'ДВА', 'ЧОТИРИ']);
  assert.deepEqual(byText['10'], ['ДЕСЯТЬ']);
  assert.deepEqual(byText['7'], ['СІМ']);
  assert.deepEqual(byText['123'], ['ОДИН', 'ДВА', 'ТРИ']);
  assert.equal(numbers[1].gloss, 'ДЕСЯТЬ');
  // A number written into a word: the digits and the ending apart.
  const ordinal = await post({ text: '5-го' });
  assert.equal(ordinal.status, 200);
  assert.deepEqual(ordinal.body.words.map((w) => [w.text, w.how]), [['5', 'number'], ['го', 'fingerspelled']]);
});

test('100 words (ASan found a write past a 100-word array) and the limits past it', async () => {
  const { status, body } = await post({ text: Array(100).fill('мама').join(' ') });
  assert.equal(status, 200, JSON.stringify(body).slice(0, 300));
  assert.equal(body.words.length, 100);
  assert.ok(body.words.every((w) => w.gloss === 'МАМА' && w.how === 'word'));
  assert.equal(body.segments.filter((s) => s.kind === 'sign').length, 100);
  const get = await fetch(`${srv.url}/api/v1/sequence?text=${encodeURIComponent(Array(101).fill('мама').join(' '))}`);
  assert.equal(get.status, 200);
  // 201 signs are more than a sentence holds (200): 413 naming text.
  const over = await post({ text: Array(201).fill('мама').join(' ') });
  assert.equal(over.status, 413);
  assert.equal(over.body.error.field, 'text');
  // A word of 41 letters is refused by name; 40 are fingerspelled.
  const long = await post({ text: `мама ${'а'.repeat(41)}` });
  assert.equal(long.status, 400);
  assert.equal(long.body.error.field, 'text');
  assert.match(long.body.error.message, /word 2 .*40 letters/);
  const forty = await post({ text: 'б'.repeat(40) });
  assert.equal(forty.status, 200);
});

test('search finds a sign by an inflected form of its words', async () => {
  for (const [q, gloss] of [['маму', 'МАМА'], ['мамою', 'МАМА'], ['бачив', 'БАЧИТИ'], ['школі', 'ШКОЛА']]) {
    const body = await json('/api/v1/signs?q=' + encodeURIComponent(q));
    assert.ok(body.signs.some((s) => s.gloss === gloss), `${q}: ${body.signs.map((s) => s.gloss)}`);
    assert.equal(body.total, body.signs.length);
  }
  const none = await json('/api/v1/signs?q=' + encodeURIComponent('щось'));
  assert.equal(none.total, 0);
});

test('«привіт» is one sign, in search and in text', async () => {
  const found = await json('/api/v1/signs?q=' + encodeURIComponent('привіт'));
  assert.deepEqual(found.signs.map((s) => s.gloss), ['ВІТАННЯ']);
  const { body } = await post({ text: 'Привіт' });
  assert.deepEqual(body.words.map((w) => w.gloss), ['ВІТАННЯ']);
});

test('a sign answers its provenance in English and in Ukrainian', async () => {
  const list = await json('/api/v1/signs?q=' + encodeURIComponent('мама'));
  const s = await json(`/api/v1/signs/${list.signs.find((x) => x.gloss === 'МАМА').id}`);
  assert.match(s.provenance, /not verified by a Deaf UkrSL signer/);
  assert.match(s.provenance_uk, /не перевірено глухим носієм УЖМ/);
});

test('without the dictionary: words as written only, and /health and the log say so', async () => {
  const bare = await startServer({ args: ['--dict', '/nonexistent/uk_UA'] });
  try {
    const health = await (await fetch(bare.url + '/api/v1/health')).json();
    assert.equal(health.stemming, false);
    assert.match(bare.stderr(), /uk_UA\.aff.*not looked up by their lemma/);
    const res = await fetch(bare.url + '/api/v1/sequence', {
      method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify({ text: 'маму мама' }),
    });
    const body = await res.json();
    assert.deepEqual(body.words.map((w) => w.how), ['fingerspelled', 'word']);
  } finally {
    await bare.stop();
  }
  assert.equal((await json('/api/v1/health')).stemming, true);
});
