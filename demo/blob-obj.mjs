// Writes a closed genus-0 "blob" as an OBJ file: an icosahedron subdivided 4 times (2562
// vertices), each vertex pushed out along its direction by smooth lobes around 6 uneven axes, so
// the result is star-shaped (hence a valid closed surface) and clearly not a sphere. It is sized
// and placed like the Stanford bunny of the npm package `bunny`, so the demo's morph goes from
// one to the other in place. No dependency beyond that package; no randomness.
// Usage: node demo/blob-obj.mjs OUT.obj
import { createRequire } from "node:module";
import { writeFileSync } from "node:fs";

const require = createRequire(import.meta.url);
const bunny = require("bunny");
const out = process.argv[2];
if (!out) {
  console.error("usage: node demo/blob-obj.mjs OUT.obj");
  process.exit(4);
}

const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const unit = (a) => scale(a, 1 / Math.sqrt(dot(a, a)));

// The icosahedron, counter-clockwise seen from outside.
const t = (1 + Math.sqrt(5)) / 2;
let P = [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t], [0, -1, -t],
         [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]].map(unit);
let T = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4],
         [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8],
         [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]];
for (let level = 0; level < 4; ++level) {
  const mid = new Map();
  const midpoint = (a, b) => {
    const key = a < b ? `${a},${b}` : `${b},${a}`;
    if (!mid.has(key)) {
      P.push(unit(add(P[a], P[b])));
      mid.set(key, P.length - 1);
    }
    return mid.get(key);
  };
  const next = [];
  for (const [a, b, c] of T) {
    const ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    next.push([a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]);
  }
  T = next;
}

// Lobes: radius 1 + sum of amplitude * exp(-sharpness * (1 - cos(angle to the lobe's axis))).
const lobes = [
  [[0, 1, 0], 0.7], [[0.9, -0.3, 0.2], 0.5], [[-0.8, -0.2, 0.5], 0.55],
  [[0.1, -0.4, -0.9], 0.45], [[0.2, -1, 0.1], 0.35], [[-0.3, 0.4, -0.8], 0.4],
].map(([axis, amplitude]) => [unit(axis), amplitude]);
const radius = (d) => 1 + lobes.reduce((r, [axis, a]) => r + a * Math.exp(-9 * (1 - dot(d, axis))), 0);

// Placed and sized like the bunny: same bounding-box centre, same largest half-extent.
const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
for (const p of bunny.positions) {
  for (let k = 0; k < 3; ++k) {
    lo[k] = Math.min(lo[k], p[k]);
    hi[k] = Math.max(hi[k], p[k]);
  }
}
const centre = scale(add(lo, hi), 0.5);
const half = Math.max(...[0, 1, 2].map((k) => (hi[k] - lo[k]) / 2));
const shape = P.map((d) => scale(d, radius(d)));
const extent = Math.max(...shape.map((p) => Math.max(...p.map(Math.abs))));
const lines = ["# A closed genus-0 blob (demo/blob-obj.mjs), sized and placed like the bunny"];
for (const p of shape) {
  const q = add(centre, scale(p, half / extent));
  lines.push(`v ${q[0]} ${q[1]} ${q[2]}`);
}
for (const [a, b, c] of T) lines.push(`f ${a + 1} ${b + 1} ${c + 1}`);
writeFileSync(out, lines.join("\n") + "\n");
