/**
 * The sign editor: compose a description from the inventory, see it on the
 * avatar as the fields change (debounced POST /api/v1/synthesize), and save
 * it with a token (POST, or PUT for ?id=N). The server's validation errors
 * appear beside the field they name, worded in the page's language, and stay
 * until that field changes (a preview's own errors also go when a later
 * preview succeeds). After saving, a link opens the sign in the dictionary.
 * The token lives in sessionStorage only.
 */
import { ApiError, createApi } from './api.js';
import { clearErrors, clearFieldError, errorMarks, fillForm, readForm, renderPhases, showError, syncGroups } from './editor-form.js';
import { errorLine } from './errors.js';
import { getLang, setLang, t, translate } from './i18n.js';
import { Stage } from './stage.js';
import { parseState, stateQuery } from './urlstate.js';

const PREVIEW_DELAY_MS = 400;
const TOKEN_KEY = 'zhest.token';
const SCHEMA = { id: null, lang: 'uk', render: 'cpu' };
const NEW_ENTRY = {
  gloss: '', words: [], kind: 'sign', provenance: '', verified: false,
  description: {
    hands: 1,
    phases: [{ dominant: { handshape: 'flat', palm: 'self', fingers: 'left', location: { level: 'chest', side: 'centre', contact: false } } }],
  },
};

const $ = (selector) => document.querySelector(selector);
const form = $('#sign-form');
const phases = $('#phases');
const token = $('#token');
const state = parseState(location.search, SCHEMA);
setLang(state.lang);

const api = createApi(new URL('/api/v1', location.href));
const stage = new Stage($('#view'), {
  background: [0.91, 0.898, 0.875],
  skinning: state.render === 'gpu' ? 'gpu' : 'cpu',
  view: 'upper',
  onPlaying: (on) => ($('#play').textContent = t(on ? 'controls.pause' : 'controls.play')),
  onToggle: () => $('#play').click(),
});
stage.player.loop = true;
let inventory = null;

let previewSaid = { text: () => '', error: false }; // what the preview's message says, in the current language

/** Says text() (a thunk, so that a change of language can say it again) on the preview. */
function sayOnPreview(text, error = false) {
  previewSaid = { text, error };
  say($('#status'), text(), error);
}

/** Writes `message` into the status `el` (#saved, or #status on the preview: its p.text), as an error when asked. */
function say(el, message, isError = false, ...nodes) {
  (el.querySelector('.text') || el).replaceChildren(message, ...nodes);
  el.classList.toggle('on', message !== '');
  el.classList.toggle('error', isError);
}

function saveState() {
  history.replaceState(null, '', `${location.pathname}${stateQuery(state, SCHEMA)}`);
  $('#dictionary-link').href = `./${stateQuery({ sign: state.id, lang: state.lang }, { sign: null, lang: 'uk' })}`;
}

/** The symmetry options in the current language. */
function renderSymmetries() {
  const symmetry = $('#symmetry');
  const none = symmetry.options[0];
  none.textContent = t('editor.none');
  symmetry.replaceChildren(none, ...inventory.sets.symmetries.map((m) => new Option(getLang() === 'en' ? m.en : m.uk, m.id)));
}

/** Renders the whole form for `entry` (the phases it has). */
function show(entry) {
  renderSymmetries();
  renderPhases(phases, entry.description?.phases?.length || 1, inventory, removePhase);
  fillForm(form, entry);
}

function addPhase() {
  const entry = readForm(form);
  const list = entry.description.phases;
  list.push(structuredClone(list[list.length - 1]));
  show(entry);
  schedulePreview();
  phases.lastElementChild.querySelector('select').focus();
}

function removePhase(i) {
  const entry = readForm(form);
  entry.description.phases.splice(i, 1);
  show(entry);
  schedulePreview();
}

/**
 * Marks an API error at its field (the token's for 401 and 403), made by
 * `source` ('preview' or 'save'), and says it on the preview too; errors
 * that are not the request's (the server down, a 5xx) are said there only.
 */
function showApiError(e, source) {
  if (!(e instanceof ApiError) || !e.status || e.status >= 500) {
    sayOnPreview(() => errorLine(e), true);
    return;
  }
  showError(form, e.status === 401 || e.status === 403 ? 'token' : e.field, e, source);
  sayOnPreview(() => t('editor.invalid', { message: errorLine(e) }), true);
}

let previewTimer = 0;
let previewSeq = 0;
let previewing = Promise.resolve(); // the preview last started
function schedulePreview() {
  clearTimeout(previewTimer);
  previewTimer = setTimeout(() => (previewing = preview()), PREVIEW_DELAY_MS);
}

/** Resolves once no preview is waiting or on its way (for tests). */
async function settled() {
  while (previewTimer) await new Promise((r) => setTimeout(r, 50));
  await previewing;
}

/** Synthesises the description as it stands and plays it, looping. */
async function preview() {
  previewTimer = 0;
  const seq = ++previewSeq;
  sayOnPreview(() => t('editor.previewing'));
  const { description } = readForm(form);
  try {
    const motion = await api.synthesize({ description, avatar: stage.avatar?.id });
    if (seq !== previewSeq) return; // a newer edit is on its way
    clearErrors(form, 'preview');
    stage.load(motion);
    stage.player.play();
    sayOnPreview(() => '');
  } catch (e) {
    if (seq !== previewSeq) return;
    clearErrors(form, 'preview');
    if (stage.avatar) stage.unload();
    showApiError(e, 'preview');
  }
}

async function save() {
  clearErrors(form, 'save');
  say($('#saved'), '');
  sessionStorage.setItem(TOKEN_KEY, token.value.trim());
  const { token: _, ...entry } = readForm(form); // the token field has a path only for its errors
  entry.words ||= [];
  try {
    const sign = await api.saveSign(entry, token.value.trim(), state.id);
    const created = !state.id;
    state.id = String(sign.id);
    saveState();
    const open = document.createElement('a');
    open.href = `./?sign=${sign.id}${state.lang === 'uk' ? '' : `&lang=${state.lang}`}`;
    open.id = 'saved-link';
    open.textContent = t('editor.openSign', { gloss: sign.gloss });
    say($('#saved'), `${t(created ? 'editor.created' : 'editor.saved', sign)} `, false, open);
  } catch (e) {
    showApiError(e, 'save');
  }
}

/** A field changed: its error goes, and the preview follows. */
function edited(e) {
  clearFieldError(form, e.target);
  syncGroups(form);
  schedulePreview();
}
form.addEventListener('input', edited);
form.addEventListener('change', edited);
form.addEventListener('submit', (e) => {
  e.preventDefault();
  save().catch((err) => say($('#saved'), errorLine(err), true));
});
$('#add-phase').addEventListener('click', addPhase);
$('#play').addEventListener('click', () => (stage.player.playing ? stage.player.pause() : stage.player.play()));
for (const b of document.querySelectorAll('[data-view]')) b.addEventListener('click', () => stage.setView(b.dataset.view));
$('#lang').addEventListener('click', () => {
  const entry = readForm(form);
  const marks = errorMarks(form);
  state.lang = getLang() === 'uk' ? 'en' : 'uk';
  setLang(state.lang);
  translate(document);
  show(entry);
  for (const m of marks) showError(form, m.path, m.e, m.source);
  sayOnPreview(previewSaid.text, previewSaid.error);
  saveState();
});

async function init() {
  translate(document);
  token.value = sessionStorage.getItem(TOKEN_KEY) || '';
  const [inv, sign] = await Promise.all([
    api.getInventory(),
    state.id ? api.getSign(state.id) : NEW_ENTRY,
    stage.loadAvatar(api, null),
  ]);
  inventory = inv;
  show(sign);
  saveState();
  await preview();
}

const ready = init();
ready.catch((e) => sayOnPreview(() => errorLine(e), true));
window.zhest = { ready, stage, form, settled, readForm: () => readForm(form) };
