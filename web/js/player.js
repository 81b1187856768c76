/**
 * Plays frames 0..count-1 at a fixed rate against the wall clock with
 * requestAnimationFrame, dropping frames rather than slowing down when a
 * frame takes long to draw. `rate` scales the clock (0.25..2 on the pages),
 * `loop` starts over after the last frame. It only keeps time:
 * onFrame(frame) does the drawing and onPlaying(playing) follows play and
 * pause. The clock and the scheduler are injectable so that it runs in node.
 */
export class Player {
  /**
   * @param {{onFrame: (frame: number) => void, onPlaying?: (playing: boolean) => void,
   *          now?: () => number, schedule?: (cb: () => void) => void}} hooks
   */
  constructor({
    onFrame,
    onPlaying = () => {},
    now = () => performance.now(),
    schedule = (cb) => requestAnimationFrame(cb),
  }) {
    Object.assign(this, { onFrame, onPlaying, now, schedule });
    this.count = 0;
    this.fps = 30;
    this.frame = 0;
    this.playing = false;
    this.loop = false;
    this.startedAt = 0;
    this.speed = 1;
  }

  /** Playback rate; changing it mid-play keeps the current frame. */
  get rate() {
    return this.speed;
  }

  set rate(r) {
    this.speed = r > 0 ? r : 1;
    this.rebase();
  }

  /**
   * A new clip: stopped at frame 0, shown at once; or, with `play`, playing
   * from it, the first tick showing frame 1: a still of frame 0 drawn on its
   * own first would hold the first moving frame back by a whole draw (on
   * software GL, a few hundred milliseconds). A clip of one frame is shown,
   * stopped.
   */
  load(count, fps, play = false) {
    this.pause();
    this.count = count;
    this.fps = fps;
    if (!play || count < 2) {
      this.seek(0); // one frame: nothing to play
      return;
    }
    this.frame = 0;
    this.playing = true;
    this.rebase();
    this.startedAt -= 1000 / (this.fps * this.speed); // frame 1 is due now
    this.onPlaying(true);
    this.schedule(() => this.tick());
  }

  /** Plays from the current frame, or from the start when at the end. */
  play() {
    if (this.playing || this.count === 0) return;
    if (this.frame >= this.count - 1) this.seek(0);
    this.playing = true;
    this.rebase();
    this.onPlaying(true);
    this.schedule(() => this.tick());
  }

  pause() {
    if (!this.playing) return;
    this.playing = false;
    this.onPlaying(false);
  }

  seek(frame) {
    this.frame = Math.min(Math.max(Math.round(frame), 0), Math.max(this.count - 1, 0));
    this.rebase();
    this.onFrame(this.frame);
  }

  /** Moves the clock's origin so that now is the current frame. */
  rebase() {
    this.startedAt = this.now() - (this.frame * 1000) / (this.fps * this.speed);
  }

  tick() {
    if (!this.playing) return;
    let f = Math.floor(((this.now() - this.startedAt) * this.fps * this.speed) / 1000);
    const last = this.count - 1;
    if (f > last && this.loop) {
      f %= this.count;
      this.frame = f;
      this.rebase();
      this.onFrame(f);
    } else if (f !== this.frame) {
      this.frame = Math.min(f, last);
      this.onFrame(this.frame);
    }
    if (f >= last && !this.loop) this.pause();
    else this.schedule(() => this.tick());
  }
}
