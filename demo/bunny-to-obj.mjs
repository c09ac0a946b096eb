// Writes the npm package `bunny` (the Stanford bunny, public domain) as an OBJ file.
// Usage: node demo/bunny-to-obj.mjs OUT.obj [--drop-faces N]  (N > 0 removes the first N faces: a hole)
import { createRequire } from "node:module";
import { writeFileSync } from "node:fs";

const require = createRequire(import.meta.url);
const bunny = require("bunny");
const [out, flag, count] = process.argv.slice(2);
if (!out) {
  console.error("usage: node demo/bunny-to-obj.mjs OUT.obj [--drop-faces N]");
  process.exit(4);
}
const drop = flag === "--drop-faces" ? Number(count) : 0;
const lines = ["# Stanford bunny, from the npm package bunny 1.0.1 (public domain)"];
for (const [x, y, z] of bunny.positions) lines.push(`v ${x} ${y} ${z}`);
for (const [a, b, c] of bunny.cells.slice(drop)) lines.push(`f ${a + 1} ${b + 1} ${c + 1}`);
writeFileSync(out, lines.join("\n") + "\n");
