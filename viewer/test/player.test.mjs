// The player's time line without a browser: the weights of K morph targets played in sequence
// (player.js), and the ping-pong clock. Exit 0: passed; 1: failed.
import { influencesAt, Player, timeOrder } from '../src/player.js';

let failures = 0;
function near(a, b) { return Math.abs(a - b) < 1e-12; }
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures++;
}

// One target: the weight is t.
for (const t of [0, 0.25, 0.5, 1]) check(near(influencesAt(t, 1)[0], t), `K = 1, t = ${t}: weight t`);
check(near(influencesAt(-1, 1)[0], 0) && near(influencesAt(2, 1)[0], 1), 'K = 1: t is clamped');
check(influencesAt(0.5, 0).length === 0, 'K = 0: no weights');

// K targets: shape(t) = base + sum w_j delta_j must be the piecewise-linear path through the
// shapes 0 (base), 1, .., K at t = 0, 1/K, .., 1. Scalar shapes make that checkable exactly.
for (const K of [2, 3, 5]) {
  const delta = Array.from({ length: K }, (_, j) => (j + 1) ** 2);  // shape j+1 = base + delta_j
  const shape = (j) => (j === 0 ? 0 : delta[j - 1]);
  let ok = true, sumsOk = true;
  for (let i = 0; i <= 100; ++i) {
    const t = i / 100, w = influencesAt(t, K);
    const got = w.reduce((s, x, j) => s + x * delta[j], 0);
    const u = t * K, seg = Math.min(Math.floor(u), K - 1), s = u - seg;
    const want = (1 - s) * shape(seg) + s * shape(seg + 1);
    if (!near(got, want)) ok = false;
    // At most two weights are non-zero and, past the first segment, they sum to 1.
    const nonzero = w.filter((x) => x !== 0).length;
    if (nonzero > 2 || (seg > 0 && !near(w[seg - 1] + w[seg], 1))) sumsOk = false;
  }
  check(ok, `K = ${K}: the blend passes through every target in order`);
  check(sumsOk, `K = ${K}: at most two neighbouring weights, summing to 1`);
  check(near(influencesAt(1, K)[K - 1], 1), `K = ${K}: t = 1 is the last target`);
}

// The targets' order: ours hold B first (t = 1) and the in-betweens after it.
const same = (a, b) => a.length === b.length && a.every((x, i) => x === b[i]);
check(same(timeOrder([1, 0.25, 0.5, 0.75], 4), [1, 2, 3, 0]), 'targetTimes: B last in time order');
check(same(timeOrder([1], 1), [0]) && same(timeOrder(undefined, 2), [0, 1]), 'no times: file order');
check(same(timeOrder([1, 0.5], 3), [0, 1, 2]), 'times of another length: file order');
check(same(timeOrder([1, 'x'], 2), [0, 1]) && same(timeOrder([0.5, 0.5], 2), [0, 1]) &&
      same(timeOrder([0, 1], 2), [0, 1]), 'times not distinct numbers in (0, 1]: file order');

// The clock: 0 -> 1 in half a period, back to 0 in the other half; only when playing.
const p = new Player(4);
check(!p.advance(1) && p.t === 0, 'a paused player does not move');
p.playing = true;
p.advance(1);
check(near(p.t, 0.5), 'a quarter period in, t = 0.5');
p.advance(2);
check(near(p.t, 0.5), 'three quarters in, t is back at 0.5 (going down)');
p.t = 0.25;
p.advance(0.5);
check(near(p.t, 0), 'moving t keeps the direction of travel');
p.speed = 2;
p.advance(1);
check(near(p.t, 1), 'speed 2 doubles the rate');

console.log(failures ? `${failures} check(s) failed` : 'all checks passed');
process.exit(failures ? 1 : 0);
