// The viewer page: loads a morph .glb (the ?file= URL, a file input, or a file dropped on the
// page), plays it with GPU morph targets (three.js morphTargetInfluences: the vertex shader blends
// the base and the targets, as the paper's interpolation does) in one or three panels
// (A | morph | B) sharing one camera, and renders only when something changed.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { displayGeometry, morphData } from './morph_geometry.js';
import { influencesAt, Player, timeOrder } from './player.js';

const $ = (id) => document.getElementById(id);
const ui = {
  canvas: $('canvas'), file: $('file'), play: $('play'), t: $('t'), tValue: $('t-value'),
  speed: $('speed'), panels: $('panels'), wireframe: $('wireframe'), flat: $('flat'),
  sphere: $('sphere'), sphereToggle: $('sphere-toggle'), colour: $('colour'),
  colourRegions: $('colour-regions'), status: $('status'),
};
export const BACKGROUND = 0x1d2026;

// preserveDrawingBuffer keeps the last frame readable (the browser test reads its pixels).
const renderer = new THREE.WebGLRenderer({
  canvas: ui.canvas, antialias: true, preserveDrawingBuffer: true,
});
renderer.setPixelRatio(window.devicePixelRatio);
renderer.setClearColor(BACKGROUND);
renderer.setScissorTest(true);

const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(35, 1, 0.01, 100);
// A sky-and-ground fill plus a key light that follows the camera, so the lit side is always
// the one looked at.
scene.add(new THREE.HemisphereLight(0xf2f4ff, 0x4a4038, 1.6));
const key = new THREE.DirectionalLight(0xffffff, 2.2);
key.position.set(-0.6, 0.9, 1);
camera.add(key);
scene.add(camera);

const material = new THREE.MeshStandardMaterial({
  color: 0xd8c3a0, roughness: 0.6, metalness: 0.05,
});
const mesh = new THREE.Mesh(new THREE.BufferGeometry(), material);
mesh.visible = false;
scene.add(mesh);

const controls = new OrbitControls(camera, ui.canvas);
controls.enableDamping = false;
controls.addEventListener('change', () => requestRender());

const player = new Player(4);
let data = null;  // morphData of the loaded file
let frameOfRender = null;
const viewDirection = new THREE.Vector3(0.35, 0.25, 1).normalize();

function setState(state, message) {
  document.body.dataset.state = state;
  ui.status.textContent = message;
}

/** The panels to draw: [x, width, weights] in CSS pixels of the canvas. */
function panelsOf(width) {
  const K = data ? data.count : 0;
  const morph = influencesAt(player.t, K);
  if (!ui.panels.checked) return [[0, width, morph]];
  const w = Math.floor(width / 3);
  return [[0, w, influencesAt(0, K)], [w, w, morph], [2 * w, width - 2 * w, influencesAt(1, K)]];
}

function render() {
  frameOfRender = null;
  const width = ui.canvas.clientWidth, height = ui.canvas.clientHeight;
  renderer.setScissor(0, 0, width, height);
  renderer.clear();
  if (!data) return;
  for (const [x, w, weights] of panelsOf(width)) {
    renderer.setViewport(x, 0, w, height);
    renderer.setScissor(x, 0, w, height);
    camera.aspect = w / height;
    camera.updateProjectionMatrix();
    if (mesh.morphTargetInfluences) {
      for (let k = 0; k < weights.length; ++k) mesh.morphTargetInfluences[k] = weights[k];
    }
    renderer.render(scene, camera);
  }
  document.body.dataset.renders = String(Number(document.body.dataset.renders || 0) + 1);
}

function requestRender() {
  if (frameOfRender === null) frameOfRender = requestAnimationFrame(render);
}

/** Puts the camera where the whole morph (base and every target) fits the panel: the unit
 * sphere, in the unit frame rebuildGeometry draws in. */
function frame() {
  const width = ui.canvas.clientWidth / (ui.panels.checked ? 3 : 1);
  const aspect = width / Math.max(1, ui.canvas.clientHeight);
  const vertical = THREE.MathUtils.degToRad(camera.fov) / 2;
  const horizontal = Math.atan(Math.tan(vertical) * aspect);
  const distance = (1 / Math.sin(Math.min(vertical, horizontal))) * 1.05;
  controls.target.set(0, 0, 0);
  camera.position.copy(viewDirection).multiplyScalar(distance);
  camera.near = distance / 100;
  camera.far = distance * 100;
  camera.updateProjectionMatrix();
  controls.update();
}

/** Rebuilds the drawn geometry for the current toggles. */
function rebuildGeometry() {
  if (!data) return;
  const sphere = ui.sphere.checked && !!data.sphere;
  const colour = ui.colour.value;
  const old = mesh.geometry;
  mesh.geometry = displayGeometry(data, { sphere, colour });
  old.dispose();
  mesh.updateMorphTargets();
  // Drawn in a unit frame: the mesh's own transform centres the shape and scales it to radius 1
  // (the unit sphere needs neither), so that the GPU's float32 sees lengths near 1 in view space
  // whatever the file's units (a shape 1e30 across would lose its shading), and the framing is
  // the same for the shape and its sphere.
  const bound = data.box.getBoundingSphere(new THREE.Sphere());
  const radius = bound.radius > 0 ? bound.radius : 1;
  mesh.scale.setScalar(sphere ? 1 : 1 / radius);
  mesh.position.copy(sphere ? new THREE.Vector3() : bound.center.clone().multiplyScalar(-1 / radius));
  material.vertexColors = colour !== 'plain';
  material.color.set(colour === 'plain' ? 0xd8c3a0 : 0xffffff);
  material.needsUpdate = true;
  requestRender();
}

function describe(name) {
  const extras = [data.sphere && 'sphere map', data.regionA && data.regionB && 'feature regions']
    .filter(Boolean);
  return `${name}: ${data.vertices} vertices, ${data.faces} faces, ` +
    `${data.count} morph target${data.count === 1 ? '' : 's'}` +
    (extras.length ? `; with ${extras.join(' and ')}` : '');
}

/** Shows a parsed glTF: its first mesh with morph targets (else its first mesh). */
function show(gltf, name) {
  let found = null;
  gltf.scene.traverse((o) => {
    if (!o.isMesh) return;
    if (!found || (!found.geometry.morphAttributes.position && o.geometry.morphAttributes.position)) {
      found = o;
    }
  });
  if (!found) throw new Error('the file has no mesh');
  const targets = (found.geometry.morphAttributes.position || []).length;
  data = morphData(found.geometry, timeOrder(found.userData.targetTimes, targets));
  ui.sphereToggle.hidden = !data.sphere;
  if (!data.sphere) ui.sphere.checked = false;
  ui.colourRegions.hidden = !(data.regionA && data.regionB);
  if (ui.colourRegions.hidden && ui.colour.value === 'regions') ui.colour.value = 'plain';
  ui.t.disabled = ui.play.disabled = data.count === 0;
  mesh.visible = true;
  rebuildGeometry();
  frame();
  requestRender();
  setState('ready', describe(name));
}

const loader = new GLTFLoader();

function failed(name, error) {
  console.error(`spheremorph viewer: cannot show ${name}:`, error);
  setState('error', `Cannot show ${name}: ${error && error.message ? error.message : error}`);
}

/** Loads GLB bytes (a dropped or chosen file). Resolves when shown or failed. */
export function loadBuffer(buffer, name) {
  setState('loading', `Loading ${name}…`);
  return new Promise((resolve) => {
    loader.parse(buffer, '', (gltf) => {
      try { show(gltf, name); } catch (e) { failed(name, e); }
      resolve();
    }, (e) => { failed(name, e); resolve(); });
  });
}

function loadUrl(url) {
  const name = decodeURIComponent(url.split('/').pop());
  setState('loading', `Loading ${name}…`);
  loader.load(url, (gltf) => {
    try { show(gltf, name); } catch (e) { failed(name, e); }
  }, undefined, (e) => failed(name, e));
}

async function loadFile(file) {
  if (file) await loadBuffer(await file.arrayBuffer(), file.name);
}

// --- controls -------------------------------------------------------------------------------

function showT() {
  ui.t.value = String(player.t);
  ui.tValue.textContent = player.t.toFixed(3);
}
function setPlaying(playing) {
  player.playing = playing;
  ui.play.textContent = playing ? 'Pause' : 'Play';
  last = performance.now();
}
ui.t.addEventListener('input', () => {
  player.t = Number(ui.t.value);
  showT();
  requestRender();
});
ui.play.addEventListener('click', () => setPlaying(!player.playing));
ui.speed.addEventListener('change', () => { player.speed = Number(ui.speed.value); });
ui.panels.addEventListener('change', () => {
  document.body.classList.toggle('panels', ui.panels.checked);
  if (data) frame();
  requestRender();
});
ui.wireframe.addEventListener('change', () => {
  material.wireframe = ui.wireframe.checked;
  requestRender();
});
ui.flat.addEventListener('change', () => {
  material.flatShading = ui.flat.checked;
  material.needsUpdate = true;
  requestRender();
});
ui.sphere.addEventListener('change', rebuildGeometry);
ui.colour.addEventListener('change', rebuildGeometry);
ui.file.addEventListener('change', () => loadFile(ui.file.files[0]));
window.addEventListener('keydown', (e) => {
  if (e.code === 'Space' && e.target === document.body) {
    e.preventDefault();
    setPlaying(!player.playing);
  }
});

// Drag and drop anywhere on the page.
let dragDepth = 0;
window.addEventListener('dragenter', (e) => {
  e.preventDefault();
  dragDepth++;
  document.body.classList.add('dragging');
});
window.addEventListener('dragleave', () => {
  if (--dragDepth <= 0) dragDepth = 0, document.body.classList.remove('dragging');
});
window.addEventListener('dragover', (e) => e.preventDefault());
window.addEventListener('drop', (e) => {
  e.preventDefault();
  dragDepth = 0;
  document.body.classList.remove('dragging');
  loadFile(e.dataTransfer && e.dataTransfer.files[0]);
});

new ResizeObserver(() => {
  renderer.setSize(ui.canvas.clientWidth, ui.canvas.clientHeight, false);
  requestRender();
}).observe(ui.canvas);

let last = performance.now();
function tick(now) {
  const dt = (now - last) / 1000;
  last = now;
  if (player.advance(dt)) {
    showT();
    requestRender();
  }
  requestAnimationFrame(tick);
}
requestAnimationFrame(tick);

document.body.classList.toggle('panels', ui.panels.checked);
// For scripts and the browser test: the state, and t without synthesising slider drags.
window.spheremorphViewer = {
  get t() { return player.t; },
  setT(t) { player.t = t; showT(); requestRender(); },
  get data() { return data; },
  /** True while a change waits for its frame. */
  get pending() { return frameOfRender !== null; },
  loadBuffer,
};

const file = new URLSearchParams(location.search).get('file');
if (file) loadUrl(file);
