/**
 * The dictionary page: search, the alphabet, one sign or a sentence played
 * on the avatar with a caption, and the playback controls. The query string
 * carries the state (?sign=ID or ?text=..., &view, &speed, &loop, &mirror,
 * &lang, and &render=gpu, &avatar=id: the picker's choice), kept up to date
 * with replaceState.
 * A sign plays from the neutral posture and back to it (a one-sign
 * sequence). Messages and errors show on the stage, in the page's language;
 * when the server cannot be reached the page waits for it and tries again.
 * window.zhest is a small hook for the browser tests.
 */
import { createApi } from './api.js';
import { renderAvatars } from './avatarpicker.js';
import { renderCaption, renderProvenance } from './caption.js';
import { VIEWS } from './camera.js';
import { errorLine } from './errors.js';
import { getLang, setLang, t, translate } from './i18n.js';
import { segmentAt, segmentNear } from './segments.js';
import { markCurrent, renderAlphabet, renderSigns } from './signlist.js';
import { Stage } from './stage.js';
import { parseState, stateQuery } from './urlstate.js';

const PAGE_SIZE = 50;
const SPEEDS = [0.25, 0.5, 0.75, 1, 1.5, 2];
const RECONNECT_MS = 2000;
const RETRYABLE = new Set(['offline', 'unavailable', 'no_motion', 'internal']);
const SCHEMA = {
  sign: null, text: null, view: 'upper', speed: 1, loop: false, mirror: false, lang: 'uk', render: 'cpu', avatar: null,
};
const $ = (selector) => document.querySelector(selector);
const ui = {
  stage: $('#stage'), canvas: $('#view'), caption: $('#caption'), play: $('#play'), back: $('#back'), forward: $('#forward'),
  frame: $('#frame'), frameOut: $('#frame-out'), speed: $('#speed'), loop: $('#loop'), mirror: $('#mirror'),
  avatar: $('#avatar'), lang: $('#lang'), sentence: $('#sentence'), text: $('#text'), status: $('#status'), retry: $('#retry'), search: $('#q'),
  provenance: $('#provenance'), list: $('#sign-list'), total: $('#signs-total'), more: $('#more'), alphabet: $('#alphabet'),
};
const state = parseState(location.search, SCHEMA);
if (!VIEWS[state.view]) state.view = 'upper';
state.speed = Math.min(Math.max(state.speed, 0.25), 2);
setLang(state.lang);
translate(document);

const api = createApi(new URL('/api/v1', location.href));
let signs = []; // the signs listed so far (the posture left out)
const known = new Map(); // id -> sign, as the search or GET /signs/:id gave it
const nothing = () => ({ sign: null, words: [], segment: null, segments: [] });
let playing = nothing(); // what the clip is: one sign, or a sentence's words

/** The stage's CSS background as sRGB 0..1, so the floor fades into the page. */
function stageBackground() {
  const rgb = getComputedStyle(ui.stage).backgroundColor.match(/[\d.]+/g) || [255, 255, 255];
  return rgb.slice(0, 3).map((c) => Number(c) / 255);
}

const stage = new Stage(ui.canvas, {
  background: stageBackground(),
  skinning: state.render === 'gpu' ? 'gpu' : 'cpu',
  view: state.view,
  onFrame: showFrame,
  onPlaying: syncControls,
  onToggle: () => ui.play.click(),
});
stage.player.rate = state.speed;
stage.player.loop = state.loop;
stage.setMirror(state.mirror);

function saveState() {
  history.replaceState(null, '', `${location.pathname}${stateQuery(state, SCHEMA)}${location.hash}`);
}

/** The caption for `playing`; a sentence's segment carries what the dictionary knows of its sign. */
function showCaption() {
  const { segment } = playing;
  renderCaption(ui.caption, { ...playing, segment: segment && { ...known.get(segment.sign), ...segment } });
  renderProvenance(ui.provenance, playing.sign);
}

function showFrame(f) {
  const clip = stage.clip;
  ui.frame.value = f;
  ui.frameOut.value = clip ? `${f + 1} / ${clip.frameCount}` : '';
  ui.canvas.dataset.frame = f;
  if (clip && !playing.sign) {
    const segment = segmentNear(playing.segments, f);
    if (segment !== playing.segment) {
      playing.segment = segment;
      showCaption();
    }
  }
  syncControls();
}

function syncControls() {
  const { player } = stage;
  const label = t(player.playing ? 'controls.pause' : 'controls.play');
  ui.play.textContent = label;
  const what = playing.sign?.gloss || (playing.words.length ? state.text : '');
  ui.play.setAttribute('aria-label', what ? `${label}: ${what}` : label);
  ui.play.disabled = !stage.avatar || (signs.length === 0 && !stage.clip);
  for (const el of [ui.frame, ui.back, ui.forward]) el.disabled = !stage.clip;
  ui.loop.setAttribute('aria-pressed', String(state.loop));
  ui.mirror.setAttribute('aria-pressed', String(state.mirror));
  for (const b of document.querySelectorAll('[data-view]')) b.setAttribute('aria-pressed', String(b.dataset.view === state.view));
}

let message = () => ''; // the stage's message, in the current language
let again = null; // what the retry button does

/** Shows `text()` on the stage (nothing for ''), as an error when asked, with a retry button for `retry`. */
function say(text, { error = false, retry = null } = {}) {
  message = typeof text === 'function' ? text : () => text;
  again = retry;
  const shown = message();
  ui.status.querySelector('.text').textContent = shown;
  ui.status.classList.toggle('on', shown !== '');
  ui.status.classList.toggle('error', error);
  ui.retry.hidden = !retry;
}

/** On a phone the stage is below the list: whatever plays, and any error, is brought into view. */
function bringStageIntoView() {
  const box = ui.canvas.getBoundingClientRect();
  if (box.top < -1 || box.bottom > innerHeight + 1) ui.stage.scrollIntoView({ block: 'start' });
}

/** Loads a clip into the stage and plays it from the start. */
function start(motion, what) {
  const clip = stage.load(motion);
  playing = { ...nothing(), ...what, segments: clip.segments };
  ui.frame.max = clip.frameCount - 1;
  markCurrent(ui.list, what.sign?.id);
  markCurrent(ui.alphabet, what.sign?.id);
  showCaption();
  saveState();
  say('');
  bringStageIntoView();
  stage.player.play();
}

/** The sign as GET /signs/:id gives it (with its provenance), remembered. */
async function signInfo(id) {
  const sign = known.get(id);
  if (sign?.provenance !== undefined) return sign;
  const full = await api.getSign(id);
  known.set(full.id, full);
  return full;
}

/** Fetches the sign and its motion from the neutral posture and back for this avatar, and plays it. */
async function playSign({ id, gloss }) {
  say(t('status.loading', { what: gloss || id }));
  const [sign, motion] = await Promise.all([signInfo(id), api.getSequence({ signs: [id], avatar: stage.avatar.id })]);
  Object.assign(state, { sign: String(sign.id), text: null });
  start(motion, { sign, words: [] });
}

/** Plays typed Ukrainian text as a sentence (unknown words fingerspelled). */
async function playText(text) {
  say(t('status.loading', { what: text }));
  const motion = await api.getSequence({ text, avatar: stage.avatar.id });
  Object.assign(state, { sign: null, text });
  ui.text.value = text;
  start(motion, { sign: null, words: motion.words || [] });
  // The caption's badges need each sign's verified flag; the list has most of them.
  const missing = [...new Set(motion.segments.filter((s) => s.sign && !known.has(s.sign)).map((s) => s.sign))];
  await Promise.all(missing.map((id) => signInfo(id).catch(() => null)));
  if (missing.length) showCaption();
}

function remember(list) {
  for (const s of list) if (!known.get(s.id)?.provenance) known.set(s.id, s);
}

async function loadSigns(append = false) {
  const page = await api.searchSigns({ q: ui.search.value.trim(), limit: PAGE_SIZE, offset: append ? signs.length : 0 });
  remember(page.signs);
  const shown = page.signs.filter((s) => s.kind !== 'posture'); // the rest between signs, not a sign to look up
  signs = append ? signs.concat(shown) : shown;
  renderSigns(ui.list, shown, guarded(playSign), append);
  if (playing.sign) markCurrent(ui.list, playing.sign.id);
  const total = page.total - (page.signs.length - shown.length);
  ui.total.textContent = total ? t('signs.found', { n: total }) : t('signs.none');
  ui.more.hidden = (append ? signs.length : shown.length) >= total;
  syncControls();
}

/** The picker's avatars; the link's avatar chosen (the first listed when it names none). */
async function loadAvatarList() {
  const avatars = await api.listAvatars();
  renderAvatars(ui.avatar, avatars, state.avatar || avatars[0]?.id);
}

/** Shows the avatar the picker chose, and plays what was playing again with that avatar's motion. */
async function switchAvatar() {
  state.avatar = ui.avatar.value;
  saveState();
  stage.unload(); // the clip was made for the avatar before
  playing = nothing();
  showCaption();
  say(() => t('status.loadingAvatar'));
  await stage.loadAvatar(api, state.avatar);
  say('');
  syncControls();
  if (state.text) await playText(state.text);
  else if (state.sign) await playSign({ id: state.sign });
}

async function loadAlphabet() {
  const all = await api.searchSigns({ limit: 200 });
  remember(all.signs);
  renderAlphabet(ui.alphabet, all.signs.filter((s) => s.kind === 'letter'), guarded(playSign));
}

let watching = false;

/** Asks the server for its health until it answers, then says so and runs `then`. */
function waitForServer(then) {
  if (watching) return;
  watching = true;
  const poll = () =>
    api.health().then(
      () => {
        watching = false;
        say(() => t('status.back'));
        then();
      },
      () => setTimeout(poll, RECONNECT_MS),
    );
  setTimeout(poll, RECONNECT_MS);
}

/**
 * Runs an async action from the UI. On a failure the avatar goes back to
 * the neutral posture and the error shows on the stage; a server that
 * cannot be reached is waited for, and the action run again when it is back.
 */
function guarded(action) {
  const run = (...args) =>
    action(...args).catch((e) => {
      const retry = RETRYABLE.has(e.code) ? () => run(...args) : null;
      if (stage.avatar) stage.unload();
      playing = nothing();
      markCurrent(ui.list, null);
      markCurrent(ui.alphabet, null);
      showCaption();
      syncControls();
      say(() => errorLine(e), { error: true, retry });
      bringStageIntoView();
      if (e.code === 'offline') waitForServer(retry);
    });
  return run;
}

const step = (d) => {
  stage.player.pause();
  stage.player.seek(stage.player.frame + d);
};

ui.play.addEventListener(
  'click',
  guarded(async () => {
    const { player } = stage;
    if (!stage.clip) return signs.length ? playSign(signs[0]) : undefined;
    if (player.playing) player.pause();
    else player.play();
  }),
);
ui.retry.addEventListener('click', () => again?.());
ui.back.addEventListener('click', () => step(-1));
ui.forward.addEventListener('click', () => step(1));
ui.frame.addEventListener('input', () => {
  stage.player.pause();
  stage.player.seek(Number(ui.frame.value));
});
ui.speed.addEventListener('change', () => {
  state.speed = Number(ui.speed.value);
  stage.player.rate = state.speed;
  saveState();
});
ui.loop.addEventListener('click', () => {
  state.loop = !state.loop;
  stage.player.loop = state.loop;
  saveState();
  syncControls();
});
ui.mirror.addEventListener('click', () => {
  state.mirror = !state.mirror;
  stage.setMirror(state.mirror);
  saveState();
  syncControls();
});
for (const button of document.querySelectorAll('[data-view]')) {
  button.addEventListener('click', () => {
    state.view = button.dataset.view;
    stage.setView(state.view);
    saveState();
    syncControls();
  });
}
ui.avatar.addEventListener('change', guarded(switchAvatar));
ui.lang.addEventListener('click', () => {
  state.lang = getLang() === 'uk' ? 'en' : 'uk';
  setLang(state.lang);
  translate(document);
  ui.lang.lang = state.lang === 'uk' ? 'en' : 'uk';
  saveState();
  showCaption();
  say(message, { error: ui.status.classList.contains('error'), retry: again });
  guarded(() => Promise.all([loadSigns(), loadAlphabet()]))();
  syncControls();
});
ui.sentence.addEventListener('submit', (e) => {
  e.preventDefault();
  const text = ui.text.value.trim();
  if (text) guarded(playText)(text);
});
let searchTimer = 0;
ui.search.addEventListener('input', () => {
  clearTimeout(searchTimer);
  searchTimer = setTimeout(guarded(() => loadSigns()), 200);
});
ui.more.addEventListener('click', guarded(() => loadSigns(true)));

ui.speed.value = String(SPEEDS.includes(state.speed) ? state.speed : 1);
ui.lang.lang = state.lang === 'uk' ? 'en' : 'uk';
ui.text.value = state.text || '';
syncControls();
say(() => t('status.loadingAvatar'));

/** The avatar, the list and the alphabet, then what the link names. */
async function boot() {
  // The picker is filled even when the link's avatar is refused, so that another may be chosen.
  await Promise.all([loadAvatarList(), stage.avatar || stage.loadAvatar(api, state.avatar), loadSigns(), loadAlphabet()]);
  ui.canvas.dataset.ready = '1';
  // What of the avatar's model could not be shown (points, lines, images of other kinds).
  const [skipped] = stage.avatar.mesh.skipped || [];
  say(skipped ? () => errorLine(skipped) : '');
  syncControls();
  if (state.text) await playText(state.text);
  else if (state.sign) await playSign({ id: state.sign });
}

/** Resolves once the page has loaded and played its link, or shown why it could not. */
const ready = guarded(boot)();

window.zhest = {
  ready,
  stage,
  state: () => {
    const { player, clip } = stage;
    return {
      frame: player.frame,
      frames: player.count,
      playing: player.playing,
      sign: playing.sign ? playing.sign.id : null,
      segment: clip ? segmentAt(clip.segments, player.frame) : null,
      loaded: stage.avatar !== null,
      message: ui.status.classList.contains('on') ? ui.status.querySelector('.text').textContent : '',
    };
  },
  /** Plays the sign with this id. */
  play: (id) => guarded(playSign)({ id }),
  playText: (text) => guarded(playText)(text),
  pause: () => stage.player.pause(),
  seek: (f) => {
    stage.player.pause();
    stage.player.seek(f);
  },
  view: (name) => {
    stage.camera.setView(name);
    stage.draw();
  },
};
