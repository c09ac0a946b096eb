// The morph's time line: t in [0, 1] spread over K morph targets played in sequence. Target 0 is
// the base shape (A); with K targets, segment k of [0, 1] (k = 1..K, each 1/K long) blends shape
// k-1 into shape k, so t = 1 is the last target (B). With one target the weight is t itself, the
// paper's linear interpolation; several targets are the in-between shapes of a non-linear one.

/**
 * The K morph-target weights (three.js morphTargetInfluences, relative targets) at time t.
 * @param {number} t clamped to [0, 1]
 * @param {number} count K, the number of morph targets (0: no weights)
 * @param {number[]} [out] filled in place when given
 * @returns {number[]}
 */
export function influencesAt(t, count, out = new Array(count)) {
  out.length = count;
  out.fill(0);
  if (count === 0) return out;
  const u = Math.min(Math.max(t, 0), 1) * count;
  const segment = Math.min(Math.floor(u), count - 1);  // 0-based: blends shape segment -> +1
  const s = u - segment;
  // Relative targets: shape j (j >= 1) is base + delta_(j-1); shape 0 is the base itself.
  out[segment] = s;
  if (segment > 0) out[segment - 1] = 1 - s;
  return out;
}

/**
 * The morph targets' indices in the order of their times: a .glb of ours holds B first (t = 1,
 * so that a tool that knows one target shows A -> B) and the in-betweens after it, and says so
 * in mesh.extras.targetTimes. Without valid times (count distinct numbers in (0, 1]) the file's
 * own order is the order.
 * @param {unknown} times mesh.userData.targetTimes as three.js's GLTFLoader gives it
 * @param {number} count the number of morph targets
 * @returns {number[]}
 */
export function timeOrder(times, count) {
  const identity = Array.from({ length: count }, (_, k) => k);
  if (!Array.isArray(times) || times.length !== count) return identity;
  if (!times.every((t) => typeof t === 'number' && t > 0 && t <= 1)) return identity;
  const order = [...identity].sort((i, j) => times[i] - times[j]);
  for (let k = 1; k < count; ++k) if (!(times[order[k - 1]] < times[order[k]])) return identity;
  return order;
}

/**
 * A ping-pong clock: t goes 0 -> 1 -> 0 in `period` seconds at speed 1, as the .glb's own
 * animation does, so that looping playback has no jump.
 */
export class Player {
  constructor(period = 4) {
    this.period = period;
    this.speed = 1;
    this.playing = false;
    this.phase = 0;  // in [0, 2): [0, 1] forward, [1, 2) backward
  }
  get t() { return this.phase <= 1 ? this.phase : 2 - this.phase; }
  set t(value) {
    const t = Math.min(Math.max(value, 0), 1);
    // Keep the direction of travel when the slider moves the time.
    this.phase = this.phase > 1 && t < 1 ? 2 - t : t;
  }
  /** Advances by dt seconds of wall time; returns whether t changed. */
  advance(dt) {
    if (!this.playing || dt <= 0) return false;
    this.phase = (this.phase + (2 * dt * this.speed) / this.period) % 2;
    return true;
  }
}
