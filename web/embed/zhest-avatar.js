/**
 * <zhest-avatar>: the embeddable signing avatar, for pages on any origin.
 *
 *   <script src="http://HOST/embed/zhest-avatar.js"></script>
 *   <zhest-avatar signs="12,34" text="Дякую" autoplay controls speed="1" loop></zhest-avatar>
 *
 * Attributes: signs (ids or words, comma-separated) or text (Ukrainian,
 * unknown words fingerspelled), autoplay, controls, speed (0.25..4), loop,
 * view (front, side, threequarter, upper, hands, face), mirror, hand
 * (left|right), avatar, lang (uk|en), render (cpu|gpu). The API is the
 * daemon this script came from. Everything lives in a shadow root with its
 * own canvas and styles, so nothing leaks either way; the element is 320x400
 * unless the page's CSS sizes it.
 * JS: play(signsOrText?), pause(), speed; events 'signstart' / 'signend'
 * (detail: the segment), 'frame' (detail: {frame, frames}) and 'error'
 * (detail: {code, field, message}; the message also shows on the element).
 *
 * It is a classic script (it also works as a module): loaded with a plain
 * <script src>, the element is defined before the page's next script runs,
 * so that script may call play() at once; calls wait for the avatar. The
 * rest (the stage, the API client) comes in as ES modules from the same
 * place. A `speed` set on the element before the definition (the page's
 * script ran first) is kept and applied on upgrade.
 */
(() => {
  if (customElements.get('zhest-avatar')) return;

  // import.meta would be a syntax error in a classic script: the script finds its URL from its element.
  const script =
    document.currentScript || [...document.scripts].find((s) => /\/embed\/zhest-avatar\.js(?:[?#]|$)/.test(s.src));
  const here = new URL(script ? script.src : '/embed/zhest-avatar.js', location.href);
  const from = (path) => import(new URL(path, here).href);
  let modules = null;
  /** The page's modules, fetched once for every element. */
  const load = () =>
    (modules ||= Promise.all(
      ['../js/api.js', '../js/camera.js', '../js/errors.js', '../js/i18n.js', '../js/segments.js', '../js/stage.js'].map(from),
    ).then(([api, camera, errors, i18n, segments, stage]) => ({
      api: api.createApi(new URL('../api/v1', here)), ...camera, ...errors, ...i18n, ...segments, ...stage,
    })));
  const BACKGROUND = [0.91, 0.898, 0.875]; // sRGB of the :host background below

  const TEMPLATE = `<style>
:host { display: inline-block; vertical-align: top; position: relative; width: 320px; height: 400px; min-height: 200px;
  overflow: hidden; border-radius: 8px; background: #e8e5df; color: #1d232b; font: 14px/1.3 system-ui, sans-serif; contain: content; }
:host([hidden]) { display: none; }
canvas { display: block; width: 100%; height: 100%; touch-action: none; }
.bar { position: absolute; left: 0; right: 0; bottom: 0; display: flex; gap: 0.5rem; align-items: center;
  padding: 0.4rem 0.5rem; background: rgba(255, 255, 255, 0.82); }
.bar[hidden] { display: none; }
button { font: inherit; padding: 0.3rem 0.8rem; border: 1px solid #1f5fbf; border-radius: 6px; background: #1f5fbf;
  color: #fff; cursor: pointer; font-weight: 600; }
:focus-visible { outline: 3px solid #1f5fbf; outline-offset: -3px; }
.caption { flex: 1; font-weight: 700; min-height: 1.3em; }
.msg { position: absolute; left: 0.5rem; right: 0.5rem; top: 0.5rem; margin: 0; padding: 0.4rem 0.6rem; border-radius: 6px;
  background: rgba(255, 255, 255, 0.94); border-left: 4px solid #a3221b; color: #8a1c16; font-weight: 600; }
.msg:empty { display: none; }
</style>
<canvas part="canvas" tabindex="0"></canvas>
<p class="msg" part="message" role="status"></p>
<div class="bar" part="controls" hidden>
  <button class="play" type="button"></button>
  <span class="caption" aria-live="polite"></span>
</div>`;

  class ZhestAvatar extends HTMLElement {
    static observedAttributes = ['signs', 'text', 'speed', 'loop', 'controls', 'view', 'mirror'];

    constructor() {
      super();
      this.root = this.attachShadow({ mode: 'open' });
      this.root.innerHTML = TEMPLATE;
      this.stage = null;
      this.m = null; // the modules, once loaded
      /** Resolves once the avatar and the first clip are loaded (rejects, with an 'error' event, if they cannot be). */
      this.ready = new Promise((resolve, reject) => (this.started = { resolve, reject }));
      this.ready.catch(() => {}); // reported by the 'error' event and the message
      this.calls = this.ready.catch(() => {}); // play() and pause() run in the order they were called
    }

    /** Runs `call` after the calls made before it; its promise, which may reject. */
    queue(call) {
      const run = this.calls.then(call);
      this.calls = run.catch(() => {});
      return run;
    }

    connectedCallback() {
      if (this.connected) return;
      this.connected = true;
      if (Object.hasOwn(this, 'speed')) {
        const speed = this.speed; // set before the upgrade: an own property hiding the setter
        delete this.speed;
        this.speed = speed;
      }
      load()
        .then((m) => this.start(m))
        .then(this.started.resolve, (e) => {
          this.fail(e);
          this.started.reject(e);
        });
    }

    /** Makes the stage, loads the avatar and the attributes' clip, and plays it when autoplay is set. */
    async start(m) {
      this.m = m;
      m.setLang(this.getAttribute('lang') || 'uk');
      this.setAttribute('role', 'figure');
      this.setAttribute('aria-label', m.t('embed.label'));
      // The network first: once the list names the avatar, its description,
      // mesh and posture and the attributes' clip are all asked for before
      // WebGL is set up (which holds the thread for a while).
      const listed = await m.listedAvatar(m.api, this.getAttribute('avatar'));
      const avatar = m.fetchAvatar(m.api, listed);
      const motion = this.attributesMotion(listed.id);
      avatar.catch(() => {}); // both awaited below
      motion?.catch(() => {});
      const canvas = this.root.querySelector('canvas');
      canvas.setAttribute('aria-label', m.t('stage.canvas'));
      this.tracker = new m.SegmentTracker({
        start: (segment) => this.dispatchEvent(new CustomEvent('signstart', { detail: segment })),
        end: (segment) => this.dispatchEvent(new CustomEvent('signend', { detail: segment })),
      });
      this.stage = new m.Stage(canvas, {
        background: BACKGROUND,
        skinning: this.getAttribute('render') === 'gpu' ? 'gpu' : 'cpu',
        view: m.VIEWS[this.getAttribute('view')] ? this.getAttribute('view') : 'upper',
        onFrame: (frame) => this.onFrame(frame),
        onPlaying: () => this.syncButton(),
        onToggle: () => this.toggle(),
      });
      this.root.querySelector('.play').addEventListener('click', () => this.toggle());
      this.applyOptions();
      this.stage.setAvatar(await avatar);
      const clip = await motion;
      const autoplay = this.hasAttribute('autoplay');
      if (clip) this.loadMotion(clip, autoplay);
      else if (autoplay) this.stage.player.play();
    }

    attributeChangedCallback(name) {
      if (!this.stage) return;
      if (name === 'signs' || name === 'text') this.play(null, false).catch(() => {});
      else this.applyOptions();
    }

    /** Speed, loop, view, mirror and the controls bar from the attributes. */
    applyOptions() {
      const { stage } = this;
      stage.player.rate = Math.min(Math.max(Number(this.getAttribute('speed')) || 1, 0.25), 4);
      stage.player.loop = this.hasAttribute('loop');
      const view = this.getAttribute('view');
      if (this.m.VIEWS[view] && view !== stage.camera.name) stage.setView(view);
      stage.setMirror(this.hasAttribute('mirror'));
      this.root.querySelector('.bar').hidden = !this.hasAttribute('controls');
      this.syncButton();
    }

    /** The motion of the attributes' signs or text on avatar `id`, being fetched (null without either). */
    attributesMotion(id) {
      const signs = this.getAttribute('signs');
      const text = this.getAttribute('text');
      if (signs) return this.fetchMotion({ signs: signs.split(',').map((s) => s.trim()).filter(Boolean) }, id);
      if (text) return this.fetchMotion({ text }, id);
      return null;
    }

    async loadFromAttributes() {
      const motion = this.attributesMotion(this.stage.avatar.id);
      if (motion) this.loadMotion(await motion);
    }

    /** The sentence's motion ({signs} or {text}) on avatar `id`. */
    fetchMotion(what, id) {
      const hand = this.getAttribute('hand') || undefined;
      return this.m.api.getSequence({ ...what, avatar: id, hand });
    }

    /** Fetches the sentence's motion and loads it, stopped at its first frame. */
    async load(what) {
      this.loadMotion(await this.fetchMotion(what, this.stage.avatar.id));
    }

    /** Loads a fetched motion into the stage, stopped at its first frame (or playing, with `play`). */
    loadMotion(motion, play = false) {
      const clip = this.stage.load(motion, play);
      this.tracker.reset(clip.segments);
      this.caption('');
      this.message('');
    }

    /**
     * Plays `what` (an array of sign ids or words, or a string of text), or
     * resumes the loaded clip when called without one (`null` with go false:
     * reloads the attributes' clip). Rejects, with an 'error' event and a
     * message on the element, when it cannot.
     */
    play(what, go = true) {
      return this.queue(() => this.run(what, go));
    }

    async run(what, go) {
      try {
        await this.ready;
        if (Array.isArray(what)) await this.load({ signs: what.map(String) });
        else if (typeof what === 'string') await this.load({ text: what });
        else if (!go) await this.loadFromAttributes();
        if (go) this.stage.player.play();
      } catch (e) {
        this.fail(e);
        throw e;
      }
    }

    pause() {
      this.queue(() => this.stage?.player.pause());
    }

    toggle() {
      if (this.stage?.player.playing) this.stage.player.pause();
      else this.play().catch(() => {});
    }

    get speed() {
      return this.stage ? this.stage.player.rate : Number(this.getAttribute('speed')) || 1;
    }

    set speed(rate) {
      this.setAttribute('speed', String(rate));
    }

    onFrame(frame) {
      this.tracker.update(frame);
      const near = this.m.segmentNear(this.stage.clip?.segments || [], frame);
      this.caption(near ? near.gloss : '');
      this.dispatchEvent(new CustomEvent('frame', { detail: { frame, frames: this.stage.player.count } }));
    }

    /** Shows why it failed (in the element's language), goes back to the neutral posture and fires 'error'. */
    fail(e) {
      const m = this.m;
      const message = m ? m.t('embed.failed', { message: m.errorLine(e) }) : String(e.message || e);
      if (this.stage?.avatar) this.stage.unload();
      this.message(message);
      this.dispatchEvent(new CustomEvent('error', { detail: { code: e.code || null, field: e.field || null, message } }));
    }

    caption(text) {
      this.root.querySelector('.caption').textContent = text;
    }

    message(text) {
      this.root.querySelector('.msg').textContent = text;
    }

    syncButton() {
      const button = this.root.querySelector('.play');
      button.textContent = this.m ? this.m.t(this.stage?.player.playing ? 'embed.pause' : 'embed.play') : '';
    }
  }

  customElements.define('zhest-avatar', ZhestAvatar);
})();
