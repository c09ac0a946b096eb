// From a loaded glTF mesh to what the viewer draws: the morph's arrays read once (morphData),
// then a three.js geometry for each display mode (displayGeometry): the shape with its morph
// targets, or the merged mesh on the unit sphere (_SPHERE), with or without vertex colours.
// Colours of the K+1 shapes are morph targets too, so the GPU blends them with the positions.
import * as THREE from 'three';
import { directionColours, regionColours } from './colours.js';

/** A BufferAttribute's values as a dense Float32Array (interleaved or normalised ones copied). */
function floats(attribute) {
  if (!attribute) return null;
  if (!attribute.isInterleavedBufferAttribute && !attribute.normalized &&
      attribute.array instanceof Float32Array) {
    return attribute.array;
  }
  const out = new Float32Array(attribute.count * attribute.itemSize);
  for (let i = 0; i < attribute.count; ++i) {
    for (let k = 0; k < attribute.itemSize; ++k) {
      out[i * attribute.itemSize + k] = attribute.getComponent(i, k);
    }
  }
  return out;
}

/** The bounding box of base + delta (delta null: the base). */
function boxOf(position, delta, box) {
  const p = new THREE.Vector3();
  for (let i = 0; i < position.length; i += 3) {
    p.set(position[i], position[i + 1], position[i + 2]);
    if (delta) p.add(new THREE.Vector3(delta[i], delta[i + 1], delta[i + 2]));
    box.expandByPoint(p);
  }
  return box;
}

/**
 * Everything the viewer needs of a glTF mesh with morph targets (relative, as glTF stores them).
 * The box holds the base and every target shape, so that the framing fits the whole morph.
 * `order` lists the targets in the order of their times (timeOrder), identity when absent.
 */
export function morphData(source, order = null) {
  let geometry = source;
  if (!geometry.attributes.normal) {
    geometry = source.clone();
    geometry.computeVertexNormals();
  }
  const position = floats(geometry.attributes.position);
  const inOrder = (list) => (order && order.length === list.length ? order.map((k) => list[k]) : list);
  const deltas = inOrder((geometry.morphAttributes.position || []).map(floats));
  const normalDeltas = inOrder((geometry.morphAttributes.normal || []).map(floats));
  const box = boxOf(position, null, new THREE.Box3());
  for (const d of deltas) boxOf(position, d, box);
  const attr = (name) => floats(geometry.attributes[name]);
  return {
    position,
    normal: floats(geometry.attributes.normal),
    index: geometry.index,
    deltas,
    normalDeltas: normalDeltas.length === deltas.length ? normalDeltas : deltas.map(() => null),
    sphere: attr('_sphere'),
    regionA: attr('_region_a'),
    regionB: attr('_region_b'),
    count: deltas.length,  // K, the number of morph targets
    vertices: geometry.attributes.position.count,
    faces: geometry.index ? geometry.index.count / 3 : geometry.attributes.position.count / 3,
    box,
  };
}

/** The colours of shapes 0..K for a colour mode, or null for plain. */
function colourSets(data, colour) {
  const K = data.count;
  if (colour === 'direction') {
    return [directionColours(data.normal),
      ...data.normalDeltas.map((d) => directionColours(data.normal, d))];
  }
  if (colour === 'regions' && data.regionA && data.regionB) {
    const a = regionColours(data.regionA), b = regionColours(data.regionB);
    // In-between shapes (K > 1) fade from A's regions to B's.
    return Array.from({ length: K + 1 }, (_, j) => {
      if (j === 0) return a;
      if (j === K) return b;
      const s = j / K, c = new Float32Array(a.length);
      for (let i = 0; i < c.length; ++i) c[i] = (1 - s) * a[i] + s * b[i];
      return c;
    });
  }
  return null;
}

function differences(target, base) {
  const out = new Float32Array(base.length);
  for (let i = 0; i < base.length; ++i) out[i] = target[i] - base[i];
  return out;
}

/**
 * A geometry for one display mode. `sphere`: the merged mesh on the unit sphere (needs
 * data.sphere); the shapes' colours still follow t there. `colour`: plain, direction, regions.
 */
export function displayGeometry(data, { sphere = false, colour = 'plain' } = {}) {
  const g = new THREE.BufferGeometry();
  if (data.index) g.setIndex(data.index);
  const vec3 = (array) => new THREE.BufferAttribute(array, 3);
  g.morphTargetsRelative = true;
  if (sphere && data.sphere) {
    // On the unit sphere the outward normal is the point itself.
    g.setAttribute('position', vec3(data.sphere));
    g.setAttribute('normal', vec3(data.sphere));
    // three.js declares the morph weights in its shaders only with position morphs, so the
    // sphere gets targets that do not move it (one shared zero array), and the colours blend.
    if (data.count > 0) {
      const still = vec3(new Float32Array(data.sphere.length));
      g.morphAttributes.position = data.deltas.map(() => still);
    }
  } else {
    g.setAttribute('position', vec3(data.position));
    g.setAttribute('normal', vec3(data.normal));
    if (data.count > 0) {
      g.morphAttributes.position = data.deltas.map(vec3);
      if (data.normalDeltas.every((d) => d)) g.morphAttributes.normal = data.normalDeltas.map(vec3);
    }
  }
  const colours = colourSets(data, colour);
  if (colours) {
    g.setAttribute('color', vec3(colours[0]));
    if (data.count > 0) {
      g.morphAttributes.color = colours.slice(1).map((c) => vec3(differences(c, colours[0])));
    }
  }
  g.boundingBox = sphere ? new THREE.Box3(new THREE.Vector3(-1, -1, -1),
    new THREE.Vector3(1, 1, 1)) : data.box.clone();
  g.boundingSphere = g.boundingBox.getBoundingSphere(new THREE.Sphere());
  return g;
}
