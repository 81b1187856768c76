/**
 * The segments of a Motion JSON (DESIGN.md §5) against the playing frame:
 * which sign or letter is being made, and a tracker that reports when one
 * starts and ends, for captions and the embedded player's events.
 */

/** Segments that are signs or letters (not postures or transitions). */
export const isSign = (s) => s.kind === 'sign' || s.kind === 'letter';

/** The sign or letter segment holding frame f, or null (in a transition or posture). */
export function segmentAt(segments, f) {
  return segments.find((s) => isSign(s) && s.start <= f && f <= s.end) || null;
}

/**
 * The sign or letter a caption names at frame f: the one being made, in a
 * transition the next one, after the last one that last one.
 */
export function segmentNear(segments, f) {
  const signs = segments.filter(isSign);
  return signs.find((s) => f <= s.end) || signs[signs.length - 1] || null;
}

/**
 * Follows the frames shown and calls start(segment) and end(segment) as
 * signs begin and finish, in order, including those a dropped frame skipped
 * over. A jump to another sign ends the current one first; a jump back to
 * the first frame of the current one (a loop) starts it again.
 */
export class SegmentTracker {
  constructor({ start = () => {}, end = () => {} }) {
    Object.assign(this, { start, end });
    this.reset([]);
  }

  /** A new clip's segments; nothing is current. */
  reset(segments) {
    this.segments = segments.filter(isSign);
    this.current = null;
    this.last = -1;
  }

  /** The frame now shown. */
  update(f) {
    const crossed = f >= this.last ? this.segments.filter((s) => s.start > this.last && s.start < f && s.end < f) : [];
    const now = this.segments.find((s) => s.start <= f && f <= s.end) || null;
    const again = now !== null && f < this.last && f === now.start; // looped back to its start
    this.last = f;
    if (now === this.current && crossed.length === 0 && !again) return;
    if (this.current) this.end(this.current);
    for (const s of crossed) {
      this.start(s);
      this.end(s);
    }
    this.current = now;
    if (now) this.start(now);
  }
}
