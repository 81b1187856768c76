/**
 * One avatar on one canvas, shared by the dictionary, the editor and the
 * embedded player: loads the avatar (skeleton JSON + GLB), plays Motion JSON
 * through a Player, skins (CPU by default, or GPU) and draws frame by frame.
 * The canvas follows its box and devicePixelRatio, and nothing is skinned or
 * drawn while it is off screen or the document is hidden; the frame shown
 * last is drawn when it comes back. Without a clip the avatar stands in the
 * dictionary's neutral posture (the sign of kind "posture"), never in its
 * bind pose. Space and Enter on the canvas call onToggle (play / pause).
 */
import { OrbitCamera, attachOrbitControls } from './camera.js';
import { handTrack } from './follow.js';
import { loadGlb } from './glb.js';
import { readSkinnedMesh } from './model.js';
import { bindMotion } from './motion.js';
import { Player } from './player.js';
import { Renderer } from './renderer.js';
import { createSkeleton } from './skeleton.js';
import { createSkin } from './skin.js';

/**
 * Avatar `id` as `api` lists it, {id, model} (the first one listed when no
 * id is given; {id, model: null} for one the list lacks, which the API
 * then refuses by name).
 */
export async function listedAvatar(api, id) {
  const list = await api.listAvatars();
  return (id ? list.find((a) => a.id === id) : list[0]) || { id: id || 'default', model: null };
}

/**
 * A listed avatar (listedAvatar) through `api`: its description, skeleton,
 * decoded mesh (and texture) and neutral posture, all fetched at once. Needs
 * no stage, so that a page may start it before its WebGL is set up.
 */
export async function fetchAvatar(api, listed) {
  const described = api.getAvatar(listed.id);
  const glb = listed.model ? api.getModel(listed.model) : described.then((info) => api.getModel(info.model));
  // An empty search lists the posture first.
  const posture = api.searchSigns({ limit: 1 }).then(({ signs: [first] }) =>
    first?.kind === 'posture' ? api.getMotion(first.id, listed.id) : null);
  glb.catch(() => {}); // each awaited below
  posture.catch(() => {});
  const info = await described;
  const skeleton = createSkeleton(info.skeleton);
  const mesh = readSkinnedMesh(await loadGlb(await glb), skeleton);
  // An image the browser cannot decode leaves its triangles in their vertex colours (null).
  const images = await Promise.all(
    mesh.images.map((im) => createImageBitmap(new Blob([im.bytes], { type: im.mimeType })).catch(() => null)),
  );
  return { info, skeleton, mesh, images, rest: await posture };
}

export class Stage {
  /**
   * @param {HTMLCanvasElement} canvas
   * @param {{background: number[], skinning?: 'cpu'|'gpu', view?: string,
   *          onFrame?: (frame: number) => void, onPlaying?: (playing: boolean) => void,
   *          onToggle?: () => void}} opts
   */
  constructor(canvas, { background, skinning = 'cpu', view = 'front', onFrame = () => {}, onPlaying = () => {}, onToggle }) {
    this.canvas = canvas;
    this.renderer = new Renderer(canvas, background, skinning);
    this.camera = new OrbitCamera(view);
    this.avatar = null; // {id, skeleton, mesh, skin, pose, weights}
    this.clip = null; // the bound motion
    this.rest = null; // the neutral posture, bound: shown while there is no clip
    this.track = null; // {clip, frames}: the hands' track of the clip shown, made when a view follows them
    this.frame = 0;
    this.onScreen = true;
    this.player = new Player({
      onFrame: (f) => {
        this.show(f);
        onFrame(f);
      },
      onPlaying,
    });
    this.drawQueued = false;
    attachOrbitControls(canvas, this.camera, () => this.requestDraw());
    canvas.addEventListener('keydown', (e) => {
      if (!onToggle || (e.key !== ' ' && e.key !== 'Enter') || e.repeat) return;
      e.preventDefault(); // Space would scroll the page
      onToggle();
    });
    new ResizeObserver(() => this.requestDraw()).observe(canvas);
    new IntersectionObserver(([e]) => this.setOnScreen(e.isIntersecting)).observe(canvas);
    document.addEventListener('visibilitychange', () => this.requestDraw());
    this.watchPixelRatio();
  }

  /** Redraws when devicePixelRatio changes (browser zoom, another screen), which resizes nothing. */
  watchPixelRatio() {
    matchMedia(`(resolution: ${devicePixelRatio}dppx)`).addEventListener(
      'change',
      () => {
        this.requestDraw();
        this.watchPixelRatio();
      },
      { once: true },
    );
  }

  get visible() {
    return this.onScreen && document.visibilityState !== 'hidden';
  }

  setOnScreen(on) {
    this.onScreen = on;
    this.requestDraw();
  }

  /**
   * Loads avatar `id` (the first one listed when not given) and its neutral
   * posture through `api` (createApi); nothing is drawn until both are there.
   */
  async loadAvatar(api, id) {
    this.setAvatar(await fetchAvatar(api, await listedAvatar(api, id)));
  }

  /**
   * Shows an avatar from fetchAvatar, in its neutral posture, on the next
   * animation frame: a clip loaded before then is drawn instead, once.
   */
  setAvatar({ info, skeleton, mesh, images, rest }) {
    this.rest = rest && bindMotion(rest, skeleton, mesh.morphs.map((m) => m.name));
    this.renderer.setMesh(mesh, images);
    this.avatar = {
      id: info.id,
      skeleton,
      mesh,
      skin: createSkin(mesh, skeleton),
      pose: new Float32Array(3 * skeleton.bones.length),
      weights: new Float32Array(mesh.morphs.length),
    };
    this.frame = 0;
    this.requestDraw();
  }

  /**
   * Binds Motion JSON to the avatar and loads it into the player, stopped at
   * frame 0, or with `play` playing (Player.load): then the next draw is the
   * first tick's, and a draw already queued is dropped.
   */
  load(motion, play = false) {
    const { skeleton, mesh } = this.avatar;
    this.clip = bindMotion(motion, skeleton, mesh.morphs.map((m) => m.name));
    if (play) this.drawQueued = false;
    this.player.load(this.clip.frameCount, this.clip.fps, play);
    return this.clip;
  }

  /** Drops the clip: the avatar goes back to the neutral posture. */
  unload() {
    this.clip = null;
    this.player.load(0, 30);
  }

  /** Shows frame f of the clip (the neutral posture without one): drawn now when visible. */
  show(f) {
    this.frame = f;
    if (this.visible) this.draw();
  }

  /** Poses the avatar at the current frame and draws it. */
  draw() {
    this.drawQueued = false;
    if (this.avatar) this.pose(this.frame);
    if (this.avatar && this.camera.follows) this.camera.aim(this.handsAt(this.frame));
    this.renderer.render(this.camera);
  }

  /** Skins the mesh into frame f on the CPU, or hands the GPU its joints. */
  pose(f) {
    const { skin, pose, weights } = this.avatar;
    const clip = this.clip || this.rest;
    const at = this.clip ? f : 0;
    const angles = clip ? clip.pose(at, pose) : null;
    const morphs = clip ? clip.morphs(at, weights) : null;
    if (this.renderer.gpu) {
      if (skin.morph(morphs)) this.renderer.updateMorph(skin.morphed);
      this.renderer.updateJoints(skin.joints(angles));
    } else {
      skin.update(angles, morphs);
      this.renderer.updateSkin(skin.positions, skin.normals);
    }
  }

  /** The hands' sphere at frame f of the clip (null without one: the view stays as it is). */
  handsAt(f) {
    const { clip } = this;
    if (!clip) return null;
    if (this.track?.clip !== clip) this.track = { clip, frames: handTrack(clip, this.avatar.skeleton, this.camera.ownSubject()) };
    return this.track.frames[f] || null;
  }

  /**
   * Redraws on the next animation frame, once however many times it is
   * asked, and not at all when a draw came first; never off screen.
   */
  requestDraw() {
    if (this.drawQueued || !this.visible) return;
    this.drawQueued = true;
    requestAnimationFrame(() => this.drawQueued && this.draw());
  }

  setView(name) {
    this.camera.setView(name);
    this.requestDraw();
  }

  setMirror(on) {
    this.camera.mirror = on;
    this.requestDraw();
  }
}
