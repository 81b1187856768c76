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

/** What a word of the answer became, in words: its sign's gloss and why (when the answer says). */
function wordNote(w) {
  if (w.fingerspelled) return t('word.fingerspelled');
  const how = w.via && t(`word.via.${w.via}`, { lemma: w.lemma || '' });
  return [w.gloss, how && !how.startsWith('word.via.') ? how : w.via].filter(Boolean).join(' — ');
}

/** The provenance as nodes: {uk, en} in both languages, a plain string as it is. */
function provenanceNodes(provenance) {
  if (!provenance) return [];
  const label = span('label', `${t('sign.provenance')}: `);
  if (typeof provenance === 'string') return [label, span('text', provenance)];
  return [label, ...['uk', 'en'].filter((l) => provenance[l]).map((l) => span('text', provenance[l], l))];
}

/**
 * @param {HTMLElement} el the caption, holding p.now and p.sentence
 * @param {{sign?: object, segment?: object, words?: {text: string, fingerspelled: boolean}[]}} what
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
  el.replaceChildren(...provenanceNodes(sign?.provenance));
}
