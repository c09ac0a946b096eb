// Vertex colours of the colour modes: feature regions (the same palette as `spheremorph
// features`: region 0 light grey, the others hues spaced by the golden angle) and surface
// direction (the unit normal as RGB, which shows on the sphere where each point lies on A or B).

/** RGB in [0, 1] of region id r. */
export function regionColour(r) {
  if (r === 0) return [200 / 255, 200 / 255, 200 / 255];
  const h = ((r * 137.508) % 360) / 60;  // hue sector, saturation 0.75, value 1
  const x = 1 - Math.abs((h % 2) - 1);
  const rgb = [0, 0, 0];
  const sector = Math.floor(h);
  const big = [0, 1, 1, 2, 2, 0], small = [1, 0, 2, 1, 0, 2];
  rgb[big[sector]] = 1;
  rgb[small[sector]] = x;
  return rgb.map((c) => 0.25 + 0.75 * c);
}

/** Float32Array of #V RGB triples for an array of region ids. */
export function regionColours(ids) {
  const out = new Float32Array(ids.length * 3);
  const cache = new Map();
  for (let v = 0; v < ids.length; ++v) {
    const id = Math.round(ids[v]);
    if (!cache.has(id)) cache.set(id, regionColour(id));
    out.set(cache.get(id), v * 3);
  }
  return out;
}

/**
 * Float32Array of #V RGB triples: the normals (base + delta when `delta` is given), each
 * normalised, mapped from [-1, 1] to [0.1, 0.9] so that no colour is black or white.
 */
export function directionColours(normal, delta = null) {
  const n = normal.length / 3;
  const out = new Float32Array(normal.length);
  for (let v = 0; v < n; ++v) {
    let x = normal[3 * v], y = normal[3 * v + 1], z = normal[3 * v + 2];
    if (delta) x += delta[3 * v], y += delta[3 * v + 1], z += delta[3 * v + 2];
    const len = Math.hypot(x, y, z) || 1;
    out[3 * v] = 0.5 + 0.4 * (x / len);
    out[3 * v + 1] = 0.5 + 0.4 * (y / len);
    out[3 * v + 2] = 0.5 + 0.4 * (z / len);
  }
  return out;
}
