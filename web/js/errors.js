/**
 * The server's errors ({code, message, field}, DESIGN.md §5) and network
 * failures in the page's language. Every code has its own sentence; the
 * notation's "invalid" answers, which share one code, are told apart by the
 * shape of their message (a range, a missing field, an unknown id...). The
 * server's English message is shown only when its shape is not known here.
 */
import { t } from './i18n.js';

/** The "invalid" messages the server writes (notation/desc.c, api.c), as string keys and their values. */
const INVALID = [
  [/^must be a number from (\S+) to (\S+)$/, 'err.range'],
  [/^must be a whole number from (\S+) to (\S+)$/, 'err.wholeRange'],
  [/^is required$|^the sign in the notation is required$/, 'err.required'],
  [/^unknown id |^unknown handshape id|^must be a string id$|not a known \w+ id$|^not a finger/, 'err.unknownId'],
  [/true or false$/, 'err.boolean'],
  [/^must be an object$|^a handshape id or |must be a JSON object$/, 'err.shape'],
  [/^must be 1 or 2$/, 'err.hands'],
  [/^only for two-handed signs$/, 'err.twoHandedOnly'],
  [/^must be an array of 1 to (\d+) phases$/, 'err.phases'],
  [/^a one-handed sign has no other hand/, 'err.noOther'],
  [/^a two-handed relation in a one-handed sign$/, 'err.twoHandedRelation'],
  [/^a two-handed movement in a one-handed sign$/, 'err.twoHandedMovement'],
  [/^cannot point the way the palm faces$|^the palm would face the way the fingers point$/, 'err.palmFingers'],
  [/^only without contact$/, 'err.distanceContact'],
  [/^give exactly one of direction, path and wrist$/, 'err.oneMovement'],
  [/^unknown field$/, 'err.unknownField'],
  [/^a gloss of 1 to 64 characters$/, 'err.gloss'],
  [/^an array of 1 to 32 words$|^the words the sign stands for, comma-separated$|^at most 32 words$/, 'err.words'],
  [/^a word of 1 to 64 characters$/, 'err.word'],
  [/^"sign" or "letter"$/, 'err.kind'],
  [/^who made this entry/, 'err.provenance'],
  [/^the provenance in Ukrainian/, 'err.provenanceUk'],
  [/^the text has no words$/, 'err.noWords'],
  [/^the text is not UTF-8 or has a word longer than/, 'err.longWord'],
  [/^the dominant hand: right or left$/, 'err.hand'],
  [/^a speed from (\S+) to (\S+)$/, 'err.range'],
  [/^frames per second, (\S+) to (\S+)$/, 'err.wholeRange'],
  [/^no avatar has this id$|^has no upper arm or forearm$/, 'err.unknown_avatar'],
  [/^linear \(formula 4\) or smooth/, 'err.transition'],
  [/^give either signs|^give one of signs, text and sigml$/, 'err.signsOrText'],
  [/^a SiGML document of <hns_sign>s, as a string$/, 'err.sigmlString'],
  [/list of sign ids|array of sign ids/, 'err.signList'],
  [/^not UTF-8$|^a string of Ukrainian text$/, 'err.textString'],
  [/^out of memory$/, 'err.unavailable'],
  [/^this avatar has no body surface there$/, 'err.noSurface'],
  [/^has no face to place signs at$/, 'err.noFace'],
  [/^give one of description, hamnosys and sigml$/, 'err.oneNotation'],
  [/^one <hns_sign> here$/, 'err.oneSigml'],
  [/^1 to 64 letters, digits or - _ \. :$/, 'err.idempotencyKey'],
];

/** Codes worded whatever the message says. */
const CODES = new Set([
  'offline', 'unknown_sign', 'unknown_avatar', 'no_motion', 'unavailable', 'internal', 'unauthorized',
  'forbidden', 'conflict', 'too_large', 'invalid_json', 'not_found', 'method_not_allowed', 'no_notation', 'unknown_answer',
  'idempotency_conflict', 'busy', 'token_expired', 'body_too_large',
]);

/** The model reader's codes (model.js, glb.js). */
const MODEL_CODES = new Set(['model_extension', 'model_no_mesh', 'model_joint', 'model_broken', 'model_mode', 'model_image']);

const number = (s) => Number(s).toLocaleString(t('err.locale'));

/** The editor's label of each field an API path ends in. */
const LABELS = {
  gloss: 'editor.gloss', words: 'editor.words', kind: 'editor.kind', provenance: 'editor.provenance',
  provenance_uk: 'editor.provenanceUk', verified: 'editor.verified', hands: 'editor.hands', symmetry: 'editor.symmetry', handshape: 'editor.handshape',
  mutual: 'editor.mutual', thumb: 'editor.thumb', palm: 'editor.palm', fingers: 'editor.fingers',
  level: 'editor.level', side: 'editor.side', contact: 'editor.contact', distance: 'editor.distance',
  relation: 'editor.relation', finger_relation: 'editor.fingerRelation', direction: 'editor.direction',
  path: 'editor.path', wrist: 'editor.wrist', size: 'editor.size', repeat: 'editor.repeat', speed: 'editor.speed',
  brows: 'editor.brows', eyes: 'editor.eyes', mouth: 'editor.mouth', head: 'editor.head', hold: 'editor.hold',
  Authorization: 'editor.token', text: 'sentence.label',
};

/** The label of the field an API path names ('description.phases[0].movement.size' -> «Розмір, м»), or ''. */
export function fieldLabel(field) {
  const keys = (field || '').replace(/\[\d+\]/g, '').split('.');
  const last = keys[keys.length - 1];
  if (keys.at(-2) === 'fingers' && keys.at(-3) === 'handshape') return t('editor.finger', { name: last });
  return LABELS[last] ? t(LABELS[last]) : '';
}

/** The sentence for `e` as the strings have it (the notation's start in lower case, to follow a label). */
function sentence(e) {
  const code = e?.code;
  if (code === 'unknown_word') {
    const [, word = '', letter = ''] = /\("(.*)"\) has no sign, and "(.*)" no letter/.exec(e.message) || [];
    return t('err.unknown_word', { word, letter });
  }
  if (code === 'invalid') {
    for (const [shape, key] of INVALID) {
      const m = shape.exec(e.message || '');
      if (m) return t(key, { min: number(m[1]), max: number(m[2]), n: m[1] });
    }
  }
  if (CODES.has(code)) return t(`err.${code}`);
  // What the page's model reader cannot show (model-error.js), with what it names.
  if (MODEL_CODES.has(code)) return t(`err.${code}`, e.params);
  return t('err.other', { message: e?.message || String(e) });
}

const capital = (s) => s.charAt(0).toUpperCase() + s.slice(1);

/**
 * The sentence for error `e` (an ApiError, or anything thrown), to show
 * beside its field: by its code, for "invalid" by its message's shape, else
 * the server's own message.
 */
export const errorText = (e) => capital(sentence(e));

/** errorText with the field's label in front, for a message shown away from its field. */
export function errorLine(e) {
  const label = e?.code === 'invalid' ? fieldLabel(e.field) : '';
  return label ? `${label}: ${sentence(e)}` : errorText(e);
}
