/**
 * The caption under the avatar: what is being signed (the sign's gloss,
 * kind and badges, or in a sentence the sign being made or, in a
 * transition, the next one), the words of the sentence with the current one
 * marked (aria-current, highlighted) and how each became signs when the
 * answer says; and apart from it, a sign's provenance in both languages
 * when it has one.
 */
import { t } from './i18n.js';
import { signSummary } from './signlist.js';

function span(className, text, lang) {
  const el = document.createElement('span');
  el.className = className;
  el.textContent = text;
  if (lang) el.lang = lang;
  return el;
}

/**
 * What a word of the answer became, in words: why (`how`: word, phrase,
 * lemma, number, fingerspelled) and its sign's gloss, when the answer says.
 */
function wordNote(w) {
  const how = w.how || (w.fingerspelled ? 'fingerspelled' : '');
  const why = how ? t(`word.how.${how}`, { lemma: w.lemma || '' }) : '';
  return [why.startsWith('word.how.') ? how : why, w.gloss].filter(Boolean).join(': ');
}

/** The sign's provenance as nodes: in Ukrainian (provenance_uk) and in English (provenance) when both are given. */
function provenanceNodes({ provenance, provenance_uk: uk } = {}) {
  if (!provenance && !uk) return [];
  const texts = uk ? [span('text', uk, 'uk'), ...(provenance ? [span('text', provenance, 'en')] : [])] : [span('text', provenance)];
  return [span('label', `${t('sign.provenance')}: `), ...texts];
}

/**
 * @param {HTMLElement} el the caption, holding p.now and p.sentence
 * @param {{sign?: object, segment?: object, words?: {text: string, fingerspelled: boolean, how?: string}[]}} what
 */
export function renderCaption(el, { sign = null, segment = null, words = [] }) {
  const shown = segment || sign;
  el.querySelector('.now').replaceChildren(...(shown ? signSummary(shown) : []));
  const sentence = el.querySelector('.sentence');
  sentence.replaceChildren(
    ...(words.length ? [span('label', t('sentence.words'))] : []),
    ...words.map((w, i) => {
      const word = span(w.fingerspelled ? 'word spelled' : 'word', w.text);
      const note = wordNote(w);
      if (note) word.title = note;
      if (segment && segment.word === i) word.setAttribute('aria-current', 'true');
      return word;
    }),
  );
}

/** Shows the provenance of `sign` (nothing without one) in the element `el`. */
export function renderProvenance(el, sign) {
  el.replaceChildren(...provenanceNodes(sign || {}));
}
