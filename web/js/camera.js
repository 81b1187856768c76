/**
 * An orbit camera: drag to orbit, wheel or pinch to zoom, arrow keys and
 * +/- on the focused canvas for keyboard users. Each named view sets the
 * orbit's target, distance and angles. Angles in radians; yaw 0 looks at
 * the avatar's face (from +Z), yaw > 0 moves the camera round to the
 * avatar's left (+X). The side views look from the avatar's right, the
 * dominant hand's side. `mirror` flips the picture left to right, as a
 * mirror does, for learners copying the signer. A view that follows
 * (hands) is aimed at a moving subject each frame (aim): its target is the
 * subject's centre, its distance frames the subject's sphere, times the
 * user's zoom since.
 */
import { lookAt, multiply, perspective } from './mat4.js';

/** Named viewpoints for the page's buttons, ?view= and tests. */
export const VIEWS = Object.freeze({
  front: { yaw: 0, pitch: 0.08, target: [0, 1.2, 0], distance: 4 },
  side: { yaw: -Math.PI / 2, pitch: 0.08, target: [0, 1.2, 0], distance: 4 },
  threequarter: { yaw: -Math.PI / 5, pitch: 0.2, target: [0, 1.2, 0], distance: 4 },
  upper: { yaw: 0, pitch: 0.05, target: [0, 1.3, 0], distance: 2.2 },
  hands: { yaw: -0.3, pitch: 0.1, target: [-0.14, 1.36, 0.22], distance: 0.8, follow: true },
  face: { yaw: 0, pitch: 0.02, target: [0, 1.6, 0.05], distance: 0.85 },
});

const FOVY = (35 * Math.PI) / 180;
const MIN_DISTANCE = 0.4;
const MAX_DISTANCE = 8;
const PITCH_LIMIT = 1.4; // stay short of the poles, where "up" flips

export class OrbitCamera {
  constructor(view = 'front') {
    this.mirror = false;
    this.setView(view);
    this.proj = new Float32Array(16);
    this.view = new Float32Array(16);
    this.viewProj = new Float32Array(16);
  }

  setView(name) {
    const v = VIEWS[name];
    if (!v) throw new Error(`unknown view ${name}`);
    this.name = name;
    this.yaw = v.yaw;
    this.pitch = v.pitch;
    this.target = [...v.target];
    this.distance = v.distance;
    this.follows = Boolean(v.follow);
    this.subject = null; // {centre, radius} once aimed
    this.scale = 1; // the user's zoom of a following view
  }

  /** The sphere the view frames by itself, {centre, radius}. */
  ownSubject() {
    const v = VIEWS[this.name];
    return { centre: [...v.target], radius: v.distance * Math.tan(FOVY / 2) };
  }

  /** Points a following view at a sphere {centre, radius} (null: its own); other views ignore it. */
  aim(subject) {
    if (this.follows) this.subject = subject || this.ownSubject();
  }

  orbit(dyaw, dpitch) {
    this.yaw += this.mirror ? -dyaw : dyaw;
    this.pitch = Math.min(Math.max(this.pitch + dpitch, -0.3), PITCH_LIMIT);
  }

  /** Multiplies the distance by `factor` (> 1 moves away). */
  zoom(factor) {
    this.distance = Math.min(Math.max(this.distance * factor, MIN_DISTANCE), MAX_DISTANCE);
    if (this.follows) this.scale = Math.min(Math.max(this.scale * factor, 0.3), 4);
  }

  eye() {
    const c = Math.cos(this.pitch);
    const t = this.target;
    return [
      t[0] + this.distance * c * Math.sin(this.yaw),
      t[1] + this.distance * Math.sin(this.pitch),
      t[2] + this.distance * c * Math.cos(this.yaw),
    ];
  }

  /** Projection · view for a viewport of `aspect` (width / height); mirrored when asked. */
  matrix(aspect) {
    if (this.subject) {
      // The sphere fits the narrower of the two fields of view.
      const half = Math.tan(FOVY / 2) * Math.min(aspect, 1);
      this.target = [...this.subject.centre];
      this.distance = (this.subject.radius / half) * this.scale;
    }
    perspective(this.proj, FOVY, aspect, 0.05, 50);
    if (this.mirror) this.proj[0] = -this.proj[0];
    lookAt(this.view, this.eye(), this.target, [0, 1, 0]);
    return multiply(this.viewProj, this.proj, this.view);
  }
}

/**
 * Wires pointer, wheel and key events on `canvas` to `camera`; calls
 * changed() after every move so the page can redraw on demand.
 */
export function attachOrbitControls(canvas, camera, changed) {
  const pointers = new Map();
  const spread = () => {
    const [a, b] = [...pointers.values()];
    return Math.hypot(a.x - b.x, a.y - b.y);
  };
  let pinch = 0;

  canvas.addEventListener('pointerdown', (e) => {
    canvas.setPointerCapture(e.pointerId);
    pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
    if (pointers.size === 2) pinch = spread();
  });
  canvas.addEventListener('pointermove', (e) => {
    const p = pointers.get(e.pointerId);
    if (!p) return;
    if (pointers.size === 1) {
      camera.orbit(-(e.clientX - p.x) * 0.008, (e.clientY - p.y) * 0.008);
    }
    p.x = e.clientX;
    p.y = e.clientY;
    if (pointers.size === 2) {
      const d = spread();
      if (pinch > 0 && d > 0) camera.zoom(pinch / d);
      pinch = d;
    }
    changed();
  });
  const release = (e) => pointers.delete(e.pointerId);
  canvas.addEventListener('pointerup', release);
  canvas.addEventListener('pointercancel', release);

  canvas.addEventListener(
    'wheel',
    (e) => {
      e.preventDefault();
      camera.zoom(Math.exp(e.deltaY * 0.001));
      changed();
    },
    { passive: false },
  );

  const keys = {
    ArrowLeft: () => camera.orbit(-0.1, 0),
    ArrowRight: () => camera.orbit(0.1, 0),
    ArrowUp: () => camera.orbit(0, 0.1),
    ArrowDown: () => camera.orbit(0, -0.1),
    '+': () => camera.zoom(0.9),
    '=': () => camera.zoom(0.9),
    '-': () => camera.zoom(1 / 0.9),
  };
  canvas.addEventListener('keydown', (e) => {
    const act = keys[e.key];
    if (!act) return;
    e.preventDefault();
    act();
    changed();
  });
}
