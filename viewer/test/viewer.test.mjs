// The viewer in a real browser: Debian's chromium, headless, driven by playwright-core, WebGL
// through SwiftShader (software), against the page that `spheremorph view` serves on 127.0.0.1
// with morphs this test makes itself.
//
//   node viewer.test.mjs SPHEREMORPH WORK_DIR MESH_A MESH_B
//
// Asserts: the canvas draws the mesh in all three panels; the morph panel at t = 0 looks like A's
// panel and at t = 1 like B's while the two differ (the GPU blend follows the slider); the sphere
// and region views draw; a dropped .glb and one chosen with the file input are loaded; no console
// error; a second server on the same port exits 8; SIGINT and SIGTERM stop the server with exit 0;
// a file that is not a morph exits 2 before serving.
// Exit 0: passed; 1: failed; 77 (ctest SKIP_RETURN_CODE): chromium or node_modules missing.
import { spawn, spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const viewerDir = dirname(dirname(fileURLToPath(import.meta.url)));
const CHROMIUM = '/usr/bin/chromium';
const SKIP = 77;

const [cli, work, meshA, meshB] = process.argv.slice(2);
if (!cli || !work || !meshA || !meshB) {
  console.error('usage: node viewer.test.mjs SPHEREMORPH WORK_DIR MESH_A MESH_B');
  process.exit(1);
}
if (!existsSync(CHROMIUM)) {
  console.log(`SKIP: ${CHROMIUM} is not installed (apt-get install chromium, or scripts/install-deps.sh)`);
  process.exit(SKIP);
}
for (const p of ['playwright-core', 'three']) {
  if (!existsSync(join(viewerDir, 'node_modules', p, 'package.json'))) {
    console.log(`SKIP: ${p} is not installed in ${viewerDir}/node_modules (cd viewer && npm ci)`);
    process.exit(SKIP);
  }
}
const { chromium } = await import('playwright-core');

let failures = 0;
function check(ok, what, detail = '') {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}${detail ? ': ' + detail : ''}`);
  if (!ok) failures++;
}

function run(args) {
  const r = spawnSync(cli, args, { encoding: 'utf8' });
  return { code: r.status, out: r.stdout, err: r.stderr };
}

/** Starts `spheremorph view`; resolves with the process and the URL of its first stdout line. */
function startView(file, port) {
  const child = spawn(cli, ['view', file, '--port', String(port)], { stdio: ['ignore', 'pipe', 'pipe'] });
  let out = '', err = '';
  child.stderr.on('data', (d) => { err += d; });
  const exited = new Promise((resolve) => child.on('exit', (code, signal) => resolve({ code, signal })));
  const url = new Promise((resolve, reject) => {
    child.stdout.on('data', (d) => {
      out += d;
      const line = out.split('\n')[0];
      if (out.includes('\n')) resolve(line);
    });
    exited.then((e) => reject(new Error(`view exited (${e.code}) before printing a URL: ${err}`)));
    setTimeout(() => reject(new Error('no URL within 10 s')), 10000);
  });
  return { child, url, exited, stderr: () => err };
}

/** Exit status of `proc` after `signal`, or 'timeout' when it has not stopped within 5 s. */
async function stopWith(proc, signal) {
  proc.child.kill(signal);
  const timeout = new Promise((resolve) => setTimeout(() => resolve('timeout'), 5000));
  return Promise.race([proc.exited, timeout]);
}

rmSync(work, { recursive: true, force: true });
mkdirSync(work, { recursive: true });
const morphGlb = join(work, 'morph.glb'), dropGlb = join(work, 'dropped.glb');
// The features give the file its regions; the reversed, plain morph is the file dropped later.
let // --aligned brings B to A's place and size, so that both fill their panels.
r = run(['morph', meshA, meshB, '-o', morphGlb, '--features', 'paper', '--aligned', '-q']);
check(r.code === 0, 'spheremorph morph (features paper) writes the test morph', r.err.trim());
r = run(['morph', meshB, meshA, '-o', dropGlb, '--features', 'paper', '--aligned', '--plain', '-q']);
check(r.code === 0, 'spheremorph morph --plain writes the file to drop', r.err.trim());
if (failures) process.exit(1);

// A file that is not a morph is refused before anything is served.
const notMorph = join(work, 'not_a_morph.glb');
writeFileSync(notMorph, 'this is not a glb');
r = run(['view', notMorph, '--port', '0']);
check(r.code === 2 && r.out === '' && /error/.test(r.err), 'view of a non-morph exits 2 without a URL',
  `code ${r.code}, ${r.err.trim()}`);
r = run(['view', join(work, 'absent.glb'), '--port', '0']);
check(r.code === 2, 'view of a missing file exits 2', `code ${r.code}`);

const server = startView(morphGlb, 0);
const url = await server.url;
const port = Number(new URL(url).port);
check(/^http:\/\/127\.0\.0\.1:\d+\/\?file=/.test(url) && port > 0, 'view prints the URL of its free port', url);

// The port is taken now: a second server must say so and exit 8.
r = run(['view', morphGlb, '--port', String(port)]);
check(r.code === 8 && /in use/.test(r.err), 'a second view on the same port exits 8 saying it is in use',
  `code ${r.code}, ${r.err.trim()}`);

const browser = await chromium.launch({
  executablePath: CHROMIUM,
  headless: true,
  // --no-sandbox: CI runs as root. WebGL on SwiftShader, the software rasteriser in chromium.
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
const consoleErrors = [];
try {
  const page = await browser.newPage({ viewport: { width: 960, height: 480 } });
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(String(e)));
  page.on('response', (resp) => {
    if (resp.status() >= 400) consoleErrors.push(`HTTP ${resp.status()} ${resp.url()}`);
  });

  const ready = async (what) => {
    await page.waitForFunction(() => ['ready', 'error'].includes(document.body.dataset.state),
      null, { timeout: 20000 });
    const state = await page.evaluate(() => document.body.dataset.state);
    check(state === 'ready', what, await page.textContent('#status'));
  };
  /** Waits until the page has drawn every change made so far. */
  const rendered = async () => {
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    await page.waitForFunction(() => !window.spheremorphViewer.pending, null, { timeout: 10000 });
  };
  /** The canvas's pixels, per third: non-background counts and a coarse picture of each. */
  const panels = () => page.evaluate(() => {
    const c = document.getElementById('canvas');
    const w = c.width, h = c.height, ctx = Object.assign(document.createElement('canvas'),
      { width: w, height: h }).getContext('2d');
    ctx.drawImage(c, 0, 0);
    const px = ctx.getImageData(0, 0, w, h).data;
    const bg = [0x1d, 0x20, 0x26], third = Math.floor(w / 3);
    return [0, 1, 2].map((p) => {
      let lit = 0, saturated = 0;
      const mask = [];
      for (let y = 0; y < h; ++y) {
        for (let x = p * third; x < (p + 1) * third; ++x) {
          const i = 4 * (y * w + x);
          const d = Math.max(Math.abs(px[i] - bg[0]), Math.abs(px[i + 1] - bg[1]), Math.abs(px[i + 2] - bg[2]));
          const on = d > 24;
          lit += on;
          mask.push(on ? 1 : 0);
          const mx = Math.max(px[i], px[i + 1], px[i + 2]), mn = Math.min(px[i], px[i + 1], px[i + 2]);
          if (on && mx - mn > 60) saturated++;
        }
      }
      return { lit, saturated, area: third * h, mask: mask.join('') };
    });
  });
  const differing = (a, b) => {
    let n = 0;
    for (let i = 0; i < a.length; ++i) n += a[i] !== b[i];
    return n;
  };
  const setSlider = (t) => page.evaluate((value) => {
    const s = document.getElementById('t');
    s.value = String(value);
    s.dispatchEvent(new Event('input', { bubbles: true }));
  }, t);

  await page.goto(url);
  await ready('the served morph loads');
  await rendered();
  const atZero = await panels();
  console.log('     lit pixels at t = 0 (A | morph | B):', atZero.map((p) => p.lit).join(' | '),
    `of ${atZero[0].area} each`);
  for (const [i, name] of ['A', 'morph', 'B'].entries()) {
    check(atZero[i].lit > 0.03 * atZero[i].area && atZero[i].lit < 0.9 * atZero[i].area,
      `panel ${name} draws the mesh`, `${atZero[i].lit} of ${atZero[i].area} pixels`);
  }
  const aVsB = differing(atZero[0].mask, atZero[2].mask);
  check(aVsB > 0.02 * atZero[0].area, 'A and B have different silhouettes', `${aVsB} pixels`);
  let d = differing(atZero[1].mask, atZero[0].mask);
  check(d < 0.1 * aVsB, 'at t = 0 the morph panel shows A', `${d} pixels differ`);

  await setSlider(1);
  await rendered();
  const atOne = await panels();
  d = differing(atOne[1].mask, atZero[1].mask);
  check(d > 0.5 * aVsB, 'moving the slider to 1 changes the morph panel', `${d} pixels differ`);
  d = differing(atOne[1].mask, atOne[2].mask);
  check(d < 0.1 * aVsB, 'at t = 1 the morph panel shows B', `${d} pixels differ`);

  await setSlider(0.5);
  await rendered();
  const atHalf = await panels();
  const half0 = differing(atHalf[1].mask, atZero[0].mask), half1 = differing(atHalf[1].mask, atOne[2].mask);
  check(half0 > 0.1 * aVsB && half1 > 0.1 * aVsB, 'at t = 0.5 the morph panel is neither A nor B',
    `${half0} pixels from A, ${half1} from B`);

  // The GLB's extras: the sphere and the regions.
  const extras = await page.evaluate(() => ({
    sphere: !document.getElementById('sphere-toggle').hidden,
    regions: !document.getElementById('colour-regions').hidden,
  }));
  check(extras.sphere && extras.regions, 'the page offers the sphere and the regions of the file');
  await page.check('#sphere');
  await rendered();
  const sphere = await panels();
  d = differing(sphere[0].mask, sphere[2].mask);
  check(sphere[0].lit > 0.03 * sphere[0].area && d < 0.01 * sphere[0].area,
    'on the sphere, A and B panels draw the same sphere', `${sphere[0].lit} lit, ${d} differ`);
  await page.selectOption('#colour', 'regions');
  await rendered();
  const regions = await panels();
  check(regions[0].saturated > 0.005 * regions[0].area, 'the regions are coloured',
    `${regions[0].saturated} saturated pixels in panel A`);
  await page.uncheck('#sphere');
  await page.selectOption('#colour', 'plain');
  await page.check('#wireframe');
  await page.check('#flat');
  await page.click('#play');
  await page.waitForTimeout(400);
  await page.click('#play');
  const tPlayed = await page.evaluate(() => window.spheremorphViewer.t);
  check(tPlayed !== 0.5, 'play moves t', `t = ${tPlayed}`);
  await page.uncheck('#wireframe');
  await page.uncheck('#flat');
  await setSlider(0);
  await rendered();
  const beforeDrop = await panels();

  // Drop the other file: a synthetic drop event carrying its bytes.
  const bytes = readFileSync(dropGlb).toString('base64');
  await page.evaluate((b64) => {
    const raw = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
    const transfer = new DataTransfer();
    transfer.items.add(new File([raw], 'dropped.glb', { type: 'model/gltf-binary' }));
    document.body.dispatchEvent(new DragEvent('dragenter', { bubbles: true, dataTransfer: transfer }));
    document.body.dispatchEvent(new DragEvent('drop', { bubbles: true, cancelable: true, dataTransfer: transfer }));
  }, bytes);
  await page.waitForFunction(() => document.getElementById('status').textContent.includes('dropped.glb'),
    null, { timeout: 20000 }).catch(() => {});
  await ready('a dropped .glb loads');
  await rendered();
  const dropped = await panels();
  const status = await page.textContent('#status');
  check(status.includes('dropped.glb') && !status.includes('sphere'),
    'the status names the dropped file, which has no extras', status);
  d = differing(dropped[0].mask, beforeDrop[0].mask);
  check(dropped[0].lit > 0.03 * dropped[0].area && d > 0.02 * dropped[0].area,
    'panel A now shows the dropped morph (its A is the first file\'s B)', `${d} pixels differ`);
  const sphereHidden = await page.evaluate(() => document.getElementById('sphere-toggle').hidden);
  check(sphereHidden, 'the sphere toggle hides for a file without _SPHERE');

  // And the file input.
  await page.setInputFiles('#file', morphGlb);
  await page.waitForFunction(() => document.getElementById('status').textContent.includes('morph.glb'),
    null, { timeout: 20000 }).catch(() => {});
  await ready('a .glb chosen with the file input loads');
  await rendered();
  const chosen = await panels();
  d = differing(chosen[0].mask, beforeDrop[0].mask);
  check(d < 0.01 * chosen[0].area, 'the chosen file shows the first morph again', `${d} pixels differ`);

  check(consoleErrors.length === 0, 'no console error', consoleErrors.join(' / '));
} catch (e) {
  check(false, 'the browser session', e.stack || String(e));
} finally {
  await browser.close();
}

let stopped = await stopWith(server, 'SIGINT');
check(stopped !== 'timeout' && stopped.code === 0, 'SIGINT stops view with exit 0', JSON.stringify(stopped));
const second = startView(morphGlb, 0);
await second.url;
stopped = await stopWith(second, 'SIGTERM');
check(stopped !== 'timeout' && stopped.code === 0, 'SIGTERM stops view with exit 0', JSON.stringify(stopped));

console.log(failures ? `${failures} check(s) failed` : 'all checks passed');
process.exit(failures ? 1 : 0);
