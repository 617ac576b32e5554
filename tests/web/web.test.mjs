// Browser tests of the lv5150 web viewer (run by scripts/test-web, which builds and serves
// web-dist/ and sets LV5150_WEB_URL and CHROMIUM).
//
// Debian's Chromium, headless, driven by playwright-core (which never downloads a browser
// here). For each backend — WebGPU on SwiftShader, and WebGL2 forced by ?backend=webgl — the
// page must load without console errors, report its backend, take joints and targets through
// window.lv5150, and show the arm where the kinematics put it: the FK tool point, projected
// with the page's own camera, lands on gripper pixels (dark grey, far from the background);
// a corner of the 3D view is background; changing the joints moves the gripper.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { tmpdir } from 'node:os';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { inflateSync } from 'node:zlib';
import { chromium } from 'playwright-core';

const here = dirname(fileURLToPath(import.meta.url));
const BASE = process.env.LV5150_WEB_URL || 'http://127.0.0.1:8080/';
const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
// A hang guard, not the speed target: issue 6's 3 s first frame is measured and printed by each
// backend's first test (timings on these shared software-rendered machines vary by 2x, so a
// timed assert at the target fails on load, not on code). LV5150_WEB_FIRST_FRAME_MS sets it.
const FIRST_FRAME_BUDGET_MS = Number(process.env.LV5150_WEB_FIRST_FRAME_MS || 15000);
const VIEWPORT = { width: 1280, height: 720 };

const BASE_FLAGS = [
  '--headless', '--no-sandbox', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
];
const GPU_FLAGS = [
  '--enable-unsafe-webgpu', '--enable-features=Vulkan', '--use-vulkan=swiftshader',
  '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
];

// Table 2 of the paper, case 1 (deg), and its mirror image across the base's x axis.
const CASE1 = [45, 24, -128, 104, 0];
const CASE2 = [-45, 24, -128, 104, 0];

const profiles = [];
async function launch(extraFlags) {
  const profile = mkdtempSync(join(tmpdir(), 'lv5150-chromium-'));
  profiles.push(profile);
  return chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    viewport: VIEWPORT,
    deviceScaleFactor: 1,
    args: [...BASE_FLAGS, ...extraFlags],
  });
}

after(() => {
  for (const p of profiles) rmSync(p, { recursive: true, force: true });
});

/** Opens the page; returns it with the console errors it logs. */
async function open(context, query) {
  const page = await context.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(`page error: ${e.message}`));
  await page.goto(new URL(`index.html${query}`, BASE).href);
  await page.waitForFunction(() => window.lv5150 && (window.lv5150.firstFrame || window.lv5150.error),
    null, { timeout: 90_000 });
  return { page, errors };
}

// A minimal PNG decoder (8-bit RGB/RGBA, not interlaced: what Chromium's screenshots are).
function decodePng(buf) {
  let pos = 8;
  let width = 0, height = 0, colorType = 0;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos);
    const type = buf.toString('ascii', pos + 4, pos + 8);
    const data = buf.subarray(pos + 8, pos + 8 + len);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0); height = data.readUInt32BE(4);
      assert.equal(data[8], 8, 'PNG bit depth'); colorType = data[9];
      assert.equal(data[12], 0, 'PNG interlace');
    } else if (type === 'IDAT') idat.push(data);
    else if (type === 'IEND') break;
    pos += 12 + len;
  }
  const bpp = colorType === 6 ? 4 : colorType === 2 ? 3 : assert.fail(`PNG colour type ${colorType}`);
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * bpp;
  const out = Buffer.alloc(width * height * 4);
  let prev = Buffer.alloc(stride);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const line = Buffer.from(raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1)));
    for (let i = 0; i < stride; i++) {
      const a = i >= bpp ? line[i - bpp] : 0, b = prev[i], c = i >= bpp ? prev[i - bpp] : 0;
      let p;
      switch (filter) {
        case 0: p = 0; break;
        case 1: p = a; break;
        case 2: p = b; break;
        case 3: p = (a + b) >> 1; break;
        case 4: { const q = a + b - c, pa = Math.abs(q - a), pb = Math.abs(q - b), pc = Math.abs(q - c);
          p = pa <= pb && pa <= pc ? a : pb <= pc ? b : c; break; }
        default: assert.fail(`PNG filter ${filter}`);
      }
      line[i] = (line[i] + p) & 255;
    }
    for (let x = 0; x < width; x++) {
      for (let k = 0; k < 3; k++) out[(y * width + x) * 4 + k] = line[x * bpp + k];
      out[(y * width + x) * 4 + 3] = bpp === 4 ? line[x * bpp + 3] : 255;
    }
    prev = line;
  }
  return { width, height, pixel: (x, y) => [...out.subarray((y * width + x) * 4, (y * width + x) * 4 + 3)] };
}

const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

/** Pixels of the 5×5 patch around (x, y) that look like the gripper: dark grey, not background. */
function gripperPixels(img, [x, y], background) {
  const hits = [];
  for (let dy = -2; dy <= 2; dy++) {
    for (let dx = -2; dx <= 2; dx++) {
      const px = Math.round(x) + dx, py = Math.round(y) + dy;
      if (px < 0 || py < 0 || px >= img.width || py >= img.height) continue;
      const c = img.pixel(px, py);
      if (Math.max(...c) < 110 && dist(c, background) > 100) hits.push(c);
    }
  }
  return hits;
}

/** Fraction of a 24×24 patch at the 3D view's top-right corner that is background. */
function backgroundFraction(img, view, background) {
  let n = 0, bg = 0;
  const x0 = Math.round(view.x + view.width) - 40, y0 = Math.round(view.y) + 40;
  for (let y = y0; y < y0 + 24; y++) {
    for (let x = x0; x < x0 + 24; x++) {
      n++;
      if (dist(img.pixel(x, y), background) <= 6) bg++;
    }
  }
  return bg / n;
}

async function shot(page) {
  return decodePng(await page.screenshot({ type: 'png' }));
}

async function setAndDraw(page, fn, ...args) {
  return page.evaluate(async ([fn, args]) => {
    window.lv5150[fn](...args);
    return window.lv5150.nextFrame();
  }, [fn, args]);
}

const BACKENDS = [
  { name: 'webgpu', query: '', expect: 'webgpu' },
  { name: 'webgl2', query: '?backend=webgl', expect: 'webgl2' },
];

let context;
before(async () => { context = await launch(GPU_FLAGS); });
after(async () => { if (context) await context.close(); });

for (const backend of BACKENDS) {
  test(`${backend.name}: loads, reports its backend, draws the arm where FK puts it`, async (t) => {
    const { page, errors } = await open(context, backend.query);
    const error = await page.evaluate(() => window.lv5150.error);
    assert.equal(error, null, `the viewer did not start: ${error}`);
    const state0 = await page.evaluate(() => window.lv5150.state());
    assert.equal(state0.backend, backend.expect, `backend (adapter ${state0.adapter})`);
    const firstMs = await page.evaluate(() => window.lv5150.firstFrameMs);
    t.diagnostic(`${backend.name}: first frame ${Math.round(firstMs)} ms after navigation; adapter ${state0.adapter}`);
    assert.ok(firstMs <= FIRST_FRAME_BUDGET_MS, `first frame after ${Math.round(firstMs)} ms (budget ${FIRST_FRAME_BUDGET_MS} ms)`);

    await page.evaluate(() => window.lv5150.setGripper(0));
    const s1 = await setAndDraw(page, 'setJoints', CASE1);
    assert.deepEqual(s1.joints_deg, CASE1);
    assert.equal(s1.mode, 'fk');
    // FK of Table 2 case 1 (the paper's pose), in mm.
    assert.ok(Math.abs(s1.tool_mm[0] - s1.tool_mm[1]) < 1e-6, 'q1 = 45° puts the tool on x = y');
    const img1 = await shot(page);
    const bg = s1.background_srgb8;
    assert.ok(s1.tool_tip_css, 'the tool point is in front of the camera');
    const hits1 = gripperPixels(img1, s1.tool_tip_css, bg);
    assert.ok(hits1.length >= 3, `gripper pixels at the projected tool point ${s1.tool_tip_css}: ${hits1.length}`);
    const bgFrac = backgroundFraction(img1, s1.view_css, bg);
    assert.ok(bgFrac > 0.9, `the view's top-right corner is background (${bgFrac})`);

    const s2 = await setAndDraw(page, 'setJoints', CASE2);
    const img2 = await shot(page);
    const moved = Math.hypot(s2.tool_tip_css[0] - s1.tool_tip_css[0], s2.tool_tip_css[1] - s1.tool_tip_css[1]);
    assert.ok(moved > 30, `the tool point moved on screen (${moved} px)`);
    assert.ok(gripperPixels(img2, s2.tool_tip_css, bg).length >= 3, 'gripper at the new tool point');
    assert.ok(gripperPixels(img2, s1.tool_tip_css, bg).length < hits1.length,
      'the gripper left the old tool point');

    // IK through the API: the tool pose of case 1 as a target gives eight candidates and a choice.
    const target = [s1.tool_mm[0], s1.tool_mm[1], s1.tool_mm[2], s1.tool_pitch_deg, s1.tool_roll_deg];
    const s3 = await setAndDraw(page, 'setTarget', ...target);
    assert.equal(s3.mode, 'ik');
    assert.equal(s3.candidates.length, 8);
    assert.notEqual(s3.chosen, null, `a chosen candidate (${s3.failure})`);
    const chosen = s3.candidates[s3.chosen].q_deg;
    const back = s3.shown_joints_deg;
    assert.deepEqual(chosen.map((v) => v.toFixed(6)), back.map((v) => v.toFixed(6)), 'the solid arm shows the choice');

    // Bad input through the API is an exception with a sentence, and changes nothing.
    const bad = await page.evaluate(() => {
      const out = [];
      for (const f of [() => window.lv5150.setJoints([1, 2]), () => window.lv5150.setJoints(['a', 0, 0, 0, 0]),
        () => window.lv5150.setJoints(null), () => window.lv5150.setTarget(1, 2, NaN, 0, 0),
        () => window.lv5150.setGripper(-5), () => window.lv5150.table2(9), () => window.lv5150.setMode('xyz')]) {
        try { f(); out.push('accepted'); } catch (e) { out.push(String(e.message)); }
      }
      return { out, state: window.lv5150.state() };
    });
    for (const m of bad.out) assert.notEqual(m, 'accepted');
    assert.equal(bad.state.mode, 'ik');
    await page.evaluate(() => window.lv5150.nextFrame());
    assert.deepEqual(errors, [], 'no console errors');
    await page.close();
  });

  test(`${backend.name}: a link carries a pose`, async () => {
    const sep = backend.query ? '&' : '?';
    const { page, errors } = await open(context, `${backend.query}${sep}joints_deg=${CASE2.join(',')}&gripper_mm=0`);
    const s = await page.evaluate(() => window.lv5150.state());
    assert.equal(s.backend, backend.expect);
    assert.deepEqual(s.joints_deg, CASE2);
    const img = await shot(page);
    assert.ok(gripperPixels(img, s.tool_tip_css, s.background_srgb8).length >= 3, 'gripper at the tool point');
    const { page: p2, errors: e2 } = await open(context, `${backend.query}${sep}target=250,40,100,-60,15`);
    const s2 = await p2.evaluate(() => window.lv5150.state());
    assert.equal(s2.mode, 'ik');
    assert.deepEqual(s2.target.xyz_mm, [250, 40, 100]);
    assert.equal(s2.candidates.length, 8);
    assert.deepEqual([...errors, ...e2], [], 'no console errors');
    await page.close();
    await p2.close();
  });
}

test('webgl2: Table 2 presets, the move animation, a URDF from the file picker', async () => {
  const { page, errors } = await open(context, '?backend=webgl');
  const s = await page.evaluate(async () => {
    window.lv5150.setMode('ik');
    window.lv5150.table2(3);
    return window.lv5150.nextFrame();
  });
  assert.equal(s.mode, 'ik');
  assert.notEqual(s.chosen, null);
  const started = await page.evaluate(() => window.lv5150.move());
  assert.ok(started, 'the move starts');
  await page.waitForFunction(() => !window.lv5150.state().animating, null, { timeout: 60_000 });
  const end = await page.evaluate(() => window.lv5150.state());
  const goal = s.candidates[s.chosen].q_deg;
  for (let i = 0; i < 5; i++) assert.ok(Math.abs(end.joints_deg[i] - goal[i]) < 1e-6, `joint ${i + 1} at the goal`);

  await page.setInputFiles('#urdf-file', join(here, '../../assets/lv5150/lv5150.urdf'));
  await page.waitForFunction(() => window.lv5150.state().model.includes('lv5150.urdf'), null, { timeout: 30_000 });
  const loaded = await page.evaluate(() => window.lv5150.nextFrame());
  assert.match(loaded.model, /primitives/);
  // A file that is not a URDF: an explanation, the arm stays.
  await page.setInputFiles('#urdf-file', { name: 'bad.urdf', mimeType: 'text/xml', buffer: Buffer.from('<robot name="x"><link') });
  await page.waitForFunction(() => /cannot/i.test(window.lv5150.state().status), null, { timeout: 30_000 });
  assert.match((await page.evaluate(() => window.lv5150.state())).model, /lv5150\.urdf/);
  assert.deepEqual(errors, [], 'no console errors');
  await page.close();
});

test('webgl2: a lost device is a visible message, not a blank page', async () => {
  const { page } = await open(context, '?backend=webgl');
  await page.evaluate(() => {
    const gl = document.getElementById('view').getContext('webgl2');
    gl.getExtension('WEBGL_lose_context').loseContext();
  });
  await page.waitForFunction(() => window.lv5150.error, null, { timeout: 30_000 });
  const text = await page.locator('#message').innerText();
  assert.match(text, /graphics device was lost/);
  assert.ok(await page.locator('#message').isVisible());
  await page.close();
});

test('without WebGPU and WebGL2 the page says so (no blank page)', async () => {
  const bare = await launch(['--disable-3d-apis', '--disable-gpu']);
  try {
    const page = await bare.newPage();
    await page.goto(new URL('index.html', BASE).href);
    await page.waitForFunction(() => window.lv5150 && window.lv5150.error, null, { timeout: 90_000 });
    const text = await page.locator('#message').innerText();
    assert.match(text, /neither WebGPU nor WebGL2/);
    assert.ok(await page.locator('#message').isVisible());
  } finally {
    await bare.close();
  }
});

// Real robots with their meshes: the SO-101 folder of ../shared/robots (served under
// robots/ by scripts/test-web, never copied into the project), through ?urdf= and as a .zip
// from the file picker. Its printed parts are yellow (1.0, 0.82, 0.12), its servos near-black.
const SO101 = join(here, '../../../shared/robots/so101');

/** Pixels of the 3D view that show the SO-101's yellow print. */
function yellowPixels(img, view) {
  let n = 0;
  for (let y = Math.round(view.y); y < Math.round(view.y + view.height); y += 2) {
    for (let x = Math.round(view.x); x < Math.round(view.x + view.width); x += 2) {
      const [r, g, b] = img.pixel(x, y);
      if (r > 150 && g > 100 && b < 90 && r - b > 100) n++;
    }
  }
  return n;
}

let so101Zip = null;
function so101AsZip() {
  if (!so101Zip) {
    const dir = mkdtempSync(join(tmpdir(), 'lv5150-zip-'));
    profiles.push(dir);
    so101Zip = join(dir, 'so101.zip');
    // Python's zipfile: deflated, the folder as its top entry.
    execFileSync('python3', ['-c', `
import os, sys, zipfile
src, out = sys.argv[1], sys.argv[2]
with zipfile.ZipFile(out, 'w', zipfile.ZIP_DEFLATED) as z:
    for root, _, files in os.walk(src):
        for f in files:
            p = os.path.join(root, f)
            z.write(p, os.path.relpath(p, os.path.dirname(src)))
`, SO101, so101Zip]);
  }
  return so101Zip;
}

function checkSo101(state, img, how) {
  assert.match(state.robot, /^so101/, `${how}: the robot's name (${state.model})`);
  assert.equal(state.is_lab_volt, false);
  assert.match(state.model, /17 meshes/, `${how}: ${state.model}`);
  assert.doesNotMatch(state.model, /not drawn/, `${how}: ${state.model}`);
  const yellow = yellowPixels(img, state.view_css);
  assert.ok(yellow > 500, `${how}: ${yellow} yellow mesh pixels (sampled every 2nd)`);
}

for (const backend of BACKENDS) {
  test(`${backend.name}: the SO-101 with its meshes, through ?urdf= and as a zip`, { skip: !existsSync(SO101) && 'no ../shared/robots/so101' }, async (t) => {
    const sep = backend.query ? '&' : '?';
    const { page, errors } = await open(context, `${backend.query}${sep}urdf=robots/so101/so101.urdf`);
    const t0 = Date.now();
    const summary = await page.evaluate(() => window.lv5150.robotReady);
    t.diagnostic(`${backend.name}: ?urdf= loaded in ${Date.now() - t0} ms: ${JSON.stringify(summary)}`);
    assert.equal(typeof summary, 'string', `loaded: ${JSON.stringify(summary)}`);
    const s1 = await page.evaluate(() => window.lv5150.nextFrame());
    assert.equal(s1.backend, backend.expect);
    assert.match(await page.title(), /so101/);
    checkSo101(s1, await shot(page), '?urdf=');

    // The same robot as a zip from the file picker, after the Lab-Volt's URDF.
    await page.setInputFiles('#urdf-file', join(here, '../../assets/lv5150/lv5150.urdf'));
    await page.waitForFunction(() => window.lv5150.state().model.includes('lv5150.urdf'), null, { timeout: 30_000 });
    await page.setInputFiles('#urdf-file', so101AsZip());
    await page.waitForFunction(() => window.lv5150.state().robot.startsWith('so101'), null, { timeout: 120_000 });
    const s2 = await page.evaluate(() => window.lv5150.nextFrame());
    checkSo101(s2, await shot(page), 'zip');

    // A zip that is not one: a sentence, the robot stays.
    await page.setInputFiles('#urdf-file', { name: 'broken.zip', mimeType: 'application/zip', buffer: Buffer.from('PK not really') });
    await page.waitForFunction(() => /cannot open broken\.zip/.test(window.lv5150.state().status), null, { timeout: 30_000 });
    assert.match((await page.evaluate(() => window.lv5150.state())).robot, /^so101/);
    assert.deepEqual(errors, [], 'no console errors');
    await page.close();
  });
}

// Issue 14, the page: what a new user tried. Each test can fail on what it names.

/** Dispatches DOM key events on the canvas, all in this task (one frame's input). */
async function keysInOneFrame(page, keys) {
  await page.evaluate((keys) => {
    const canvas = document.getElementById('view');
    for (const key of keys) {
      for (const type of ['keydown', 'keyup']) {
        canvas.dispatchEvent(new KeyboardEvent(type, { key, bubbles: true, cancelable: true }));
      }
    }
  }, keys);
}

/** The same keys with a frame drawn after each. */
async function keysOneAFrame(page, keys) {
  for (const key of keys) {
    await keysInOneFrame(page, [key]);
    await page.evaluate(() => window.lv5150.nextFrame());
  }
}

test('webgl2: typing does not depend on the frame rate ("260", Tab, "30" in one frame)', async (t) => {
  const typed = [];
  for (const burst of [false, true]) {
    const { page, errors } = await open(context, '?backend=webgl&target=250,26,100,-60,15');
    await page.evaluate(() => window.lv5150.nextFrame());
    // Into the target's x field by keyboard: Tab from nothing focused walks the panel
    // (FK, IK, Teleop, the four Table 2 cases, home, then x).
    await keysOneAFrame(page, Array(9).fill('Tab'));
    const keys = ['2', '6', '0', 'Tab', '3', '0', 'Tab'];
    if (burst) await keysInOneFrame(page, keys);
    else await keysOneAFrame(page, keys);
    const s = await page.evaluate(() => window.lv5150.nextFrame());
    typed.push(s.target.xyz_mm);
    assert.deepEqual(errors, [], 'no console errors');
    await page.close();
  }
  t.diagnostic(`one key a frame: ${typed[0]}; in one frame: ${typed[1]}`);
  assert.equal(typed[0][0], 260, `x typed one key a frame: ${typed[0]}`);
  assert.deepEqual(typed[1], typed[0], 'the same keys in one frame give the same target');
});

test('webgl2: Ctrl +, Ctrl − and Ctrl 0 are left to the browser', async () => {
  const { page, errors } = await open(context, '?backend=webgl');
  const before = await page.evaluate(() => window.lv5150.nextFrame());
  const prevented = await page.evaluate(() => {
    const out = [];
    window.addEventListener('keydown', (e) => out.push(e.defaultPrevented));
    const canvas = document.getElementById('view');
    for (const key of ['+', '=', '-', '0']) {
      canvas.dispatchEvent(new KeyboardEvent('keydown', { key, ctrlKey: true, bubbles: true, cancelable: true }));
      canvas.dispatchEvent(new KeyboardEvent('keyup', { key, ctrlKey: true, bubbles: true, cancelable: true }));
    }
    return out;
  });
  assert.deepEqual(prevented, [false, false, false, false], 'the page does not take the zoom keys');
  const after = await page.evaluate(() => window.lv5150.nextFrame());
  assert.equal(after.egui_zoom, 1, 'egui does not zoom itself');
  assert.deepEqual(after.view_css, before.view_css);
  assert.deepEqual(errors, []);
  await page.close();
});

test('webgl2: out-of-range and missing values are named, never clamped or NaN', async () => {
  const { page, errors } = await open(context, '?backend=webgl');
  const out = await page.evaluate(() => {
    const msg = (f) => { try { f(); return 'accepted'; } catch (e) { return String(e.message); } };
    return {
      joints: msg(() => window.lv5150.setJoints([400, 0, 0, 0, 0])),
      target: msg(() => window.lv5150.setTarget(250, 40, 100)),
      targetNaN: msg(() => window.lv5150.setTarget(250, 40, 100, 'x', 0)),
      table2: msg(() => window.lv5150.table2(-1)),
      table2half: msg(() => window.lv5150.table2(2.5)),
      view: msg(() => window.lv5150.setView('sideways')),
      state: window.lv5150.state(),
    };
  });
  assert.match(out.joints, /q1 = 400° is outside its limits/);
  assert.match(out.target, /five values: x, y, z \(mm\), pitch, roll \(deg\); got 3/);
  assert.doesNotMatch(out.target, /NaN/);
  assert.match(out.targetNaN, /pitch \(deg\) is NaN/);
  assert.match(out.table2, /-1 is not a case/);
  assert.doesNotMatch(out.table2, /4294967295/);
  assert.match(out.table2half, /2\.5 is not a case/);
  assert.doesNotMatch(out.view, /--view/);
  assert.notEqual(out.state.joints_deg[0], 400);
  await page.close();

  const { page: p2 } = await open(context, '?backend=webgl&joints_deg=400,0,0,0,0&view=sideways');
  const s = await p2.evaluate(() => window.lv5150.state());
  assert.match(s.status, /joints_deg: q1 = 400° is outside its limits/);
  assert.match(s.status, /view `sideways`/);
  assert.doesNotMatch(s.status, /--view/);
  assert.notEqual(s.joints_deg[0], 400, 'not applied');
  assert.deepEqual(errors, []);
  await p2.close();
});

test('webgl2: Teleop: the arm follows the target within its joint speeds, the recording is CSV', async () => {
  const { page, errors } = await open(context, '?backend=webgl');
  const start = await page.evaluate(() => window.lv5150.state());
  const [x, y, z] = start.tool_mm;
  const out = await page.evaluate(async ([x, y, z]) => {
    const api = window.lv5150;
    const msg = (f) => { try { f(); return 'accepted'; } catch (e) { return String(e.message); } };
    const bad = { short: msg(() => api.teleop(1, 2)), nan: msg(() => api.teleop(1, 'y', 3)) };
    api.teleop(x + 60, y + 40, z - 40);
    api.teleopRecord(true);
    const seen = [];
    for (let i = 0; i < 1500; i++) {
      const s = await api.nextFrame();
      seen.push({ q: s.joints_deg, t: s.teleop.time_s, teleop: s.teleop, tool: s.tool_mm });
      if (i > 5 && s.teleop.state && !s.teleop.rate_limited) break;
    }
    api.teleopRecord(false);
    return { bad, seen, csv: api.teleopCsv(), end: api.state() };
  }, [x, y, z]);
  assert.match(out.bad.short, /three values: x, y, z \(mm\); got 2/);
  assert.match(out.bad.nan, /y \(mm\) is NaN/);
  assert.equal(out.end.mode, 'teleop');
  assert.ok(out.seen.length > 5, 'the arm moved over several frames');
  assert.ok(out.seen.some((s) => s.teleop.rate_limited), 'rate limited on the way');
  // Each frame, no joint faster than the Lab-Volt's 0.5 rad/s.
  const limitDegS = 0.5 * 180 / Math.PI;
  for (let i = 1; i < out.seen.length; i++) {
    const dt = out.seen[i].t - out.seen[i - 1].t;
    for (let j = 0; j < 5; j++) {
      const step = Math.abs(out.seen[i].q[j] - out.seen[i - 1].q[j]);
      assert.ok(step <= limitDegS * dt + 1e-6, `q${j + 1} stepped ${step}° in ${dt} s`);
    }
  }
  const last = out.seen[out.seen.length - 1];
  assert.ok(['exact', 'projected'].includes(last.teleop.state), last.teleop.status);
  assert.match(last.teleop.status, /^Teleop: (exact|projected)/);
  const target = out.end.teleop.target_mm;
  for (let j = 0; j < 3; j++) assert.ok(Math.abs(out.end.tool_mm[j] - target[j]) < 1e-3, `tool at the target: ${out.end.tool_mm} vs ${target}`);
  assert.ok(out.end.teleop.trail_points > 5);
  const lines = out.csv.trim().split('\n');
  assert.match(lines[0], /^t_s,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,state,/);
  assert.equal(lines.length - 1, out.end.teleop.recorded_rows);
  assert.ok(lines.length - 1 >= out.seen.length - 1, `${lines.length - 1} rows for ${out.seen.length} frames`);
  const row = lines[lines.length - 1].split(',');
  for (let j = 0; j < 5; j++) assert.ok(Math.abs(Number(row[1 + j]) - out.end.joints_deg[j]) < 1e-5, `q${j + 1} of the last row`);
  assert.deepEqual(errors, [], 'no console errors');
  await page.close();
});

test('a phone held upright: the panel below, the 3D view keeps the width', async () => {
  const page = await context.newPage();
  await page.setViewportSize({ width: 390, height: 844 });
  await page.goto(new URL('index.html?backend=webgl&gripper_mm=0', BASE).href);
  await page.waitForFunction(() => window.lv5150 && (window.lv5150.firstFrame || window.lv5150.error), null, { timeout: 90_000 });
  const s = await page.evaluate(() => window.lv5150.nextFrame());
  assert.ok(s.view_css.width > 380, `the view is ${s.view_css.width} px wide`);
  assert.ok(s.view_css.height > 300 && s.view_css.height < 844 - 100, `the view is ${s.view_css.height} px high`);
  const [x, y] = s.tool_tip_css;
  assert.ok(x > 0 && x < 390 && y > 0 && y < s.view_css.height, `the tool point ${s.tool_tip_css} is in the view`);
  const img = await shot(page);
  assert.ok(gripperPixels(img, s.tool_tip_css, s.background_srgb8).length >= 3, 'the arm is drawn there');
  const viewport = await page.locator('meta[name=viewport]').getAttribute('content');
  assert.doesNotMatch(viewport, /user-scalable\s*=\s*no/, 'pinch-zoom of the page is allowed');
  await page.close();
});

test('loading progress, the file picker by keyboard, live text, the adapter named', async () => {
  const page = await context.newPage();
  await page.addInitScript(() => {
    window.__messages = [];
    new MutationObserver(() => {
      const t = document.getElementById('message-text');
      if (t && window.__messages.at(-1) !== t.textContent) window.__messages.push(t.textContent);
    }).observe(document, { subtree: true, childList: true, characterData: true });
  });
  await page.goto(new URL('index.html', BASE).href);
  await page.waitForFunction(() => window.lv5150 && (window.lv5150.firstFrame || window.lv5150.error), null, { timeout: 90_000 });
  const messages = await page.evaluate(() => window.__messages);
  assert.ok(messages.some((m) => /Loading the viewer… [\d.]+ of [\d.]+ MB/.test(m)), `progress shown: ${messages.slice(0, 5)}`);

  const s = await page.evaluate(() => window.lv5150.state());
  assert.equal(s.backend, 'webgpu');
  assert.match(s.adapter, /^\S/, `the WebGPU adapter has a name: "${s.adapter}"`);
  assert.match(s.status, /drawn by \S/);

  for (const how of ['Control+O', 'button']) {
    const chooser = page.waitForEvent('filechooser', { timeout: 10_000 });
    if (how === 'button') {
      await page.focus('#open-urdf');
      await page.keyboard.press('Enter');
    } else {
      await page.focus('#view');
      await page.keyboard.press('Control+O');
    }
    assert.ok(await chooser, `the file picker opens by ${how}`);
  }

  const tool = (await page.evaluate(() => window.lv5150.setJoints([45, 24, -128, 104, 0]))).tool_mm;
  const expected = `Tool at x ${tool[0].toFixed(1)}, y ${tool[1].toFixed(1)}`;
  // The live region follows within its throttle (1.5 s), not a sentence a frame.
  await page.waitForFunction((t) => document.getElementById('live').textContent.includes(t), expected, { timeout: 10_000 })
    .catch(() => {});
  const live = await page.locator('#live').textContent();
  assert.ok(live.includes(expected), `live text follows the pose (${expected}): ${live}`);
  assert.equal(await page.locator('#live').getAttribute('aria-live'), 'polite');
  await page.close();
});

// The reachability overlay (issue 16): the map computed in the page a block a frame (it has
// one thread), its slice drawn in the ramp's colours. The squares are unlit, so their
// colours are exact on screen; no ramp colour is on screen before the map.
const RAMP = [[252, 205, 185], [239, 90, 70], [140, 10, 35]];
const RAMP_COLOURS = Array.from({ length: 100 }, (_, i) => {
  const f = (i + 1) / 100;
  const [a, b, t] = f < 0.5 ? [RAMP[0], RAMP[1], f * 2] : [RAMP[1], RAMP[2], f * 2 - 1];
  return a.map((v, c) => v + (b[c] - v) * t);
});

function rampPixels(img, view) {
  let n = 0;
  for (let y = Math.round(view.y); y < Math.round(view.y + view.height); y += 2) {
    for (let x = Math.round(view.x); x < Math.round(view.x + view.width); x += 2) {
      const p = img.pixel(x, y);
      if (RAMP_COLOURS.some((c) => Math.max(...c.map((v, k) => Math.abs(v - p[k]))) <= 3)) n++;
    }
  }
  return n;
}

for (const backend of BACKENDS) {
  test(`${backend.name}: the reachability map is computed a block a frame and its slice drawn`, async (t) => {
    const { page, errors } = await open(context, backend.query);
    await page.evaluate(() => window.lv5150.setView('side'));
    const s0 = await page.evaluate(() => window.lv5150.nextFrame());
    const before = rampPixels(await shot(page), s0.view_css);
    const bad = await page.evaluate(() => {
      try { window.lv5150.reach(0, 6); return 'accepted'; } catch (e) { return String(e.message); }
    });
    assert.match(bad, /voxel edge 0 mm/);
    const started = Date.now();
    await page.evaluate(() => window.lv5150.reach(50, 6));
    const frames0 = s0.frames;
    const progress = [];
    for (;;) {
      const [done, total, shown] = await page.evaluate(async () => {
        await window.lv5150.nextFrame();
        return window.lv5150.reachProgress();
      });
      if (shown > 0) break;
      progress.push(done / total);
      assert.ok(Date.now() - started < 60_000, `no map after a minute: ${done} of ${total} voxels`);
    }
    const s1 = await page.evaluate(() => window.lv5150.nextFrame());
    t.diagnostic(`${backend.name}: the map in ${Date.now() - started} ms, ${s1.frames - frames0} frames`);
    assert.ok(progress.length >= 2, `computed over several frames (${progress.length})`);
    assert.ok(progress.every((p, i) => i === 0 || p >= progress[i - 1]), 'the progress only grows');
    const after = rampPixels(await shot(page), s1.view_css);
    assert.ok(before < 10 && after > 1000, `ramp pixels before ${before}, after ${after}`);
    assert.deepEqual(errors, [], 'no console errors');
    await page.close();
  });
}

// Issue 26 on the page: xacro and MuJoCo models from a dropped zip and by URL, made here from
// our own fixtures (crates/lv5150-kin/tests) and generated meshes, never shared files.
const KIN_TESTS = join(here, '../../crates/lv5150-kin/tests');
const PKG = 'interbotix_xsarm_descriptions';
const WX250_PARTS = ['1_base', '2_shoulder', '3_upper_arm', '4_forearm', '5_wrist', '6_gripper',
  '7_gripper_prop', '8_gripper_bar', '9_gripper_finger'];

/** A binary STL of an axis-aligned box with half-sizes `h`. */
function stlBox(h) {
  const buf = Buffer.alloc(84 + 12 * 50);
  buf.writeUInt32LE(12, 80);
  const corner = (i) => [0, 1, 2].map((k) => ((i >> k) & 1 ? h[k] : -h[k]));
  const faces = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
  let at = 84;
  for (const f of faces) {
    for (const tri of [[f[0], f[1], f[2]], [f[0], f[2], f[3]]]) {
      at += 12;
      for (const v of tri) for (const c of corner(v)) { buf.writeFloatLE(c, at); at += 4; }
      at += 2;
    }
  }
  return buf;
}

/** A description package: a top xacro including our WidowX-250 xacro through $(find), meshes on. */
function xacroPackage(root = `desc/${PKG}`) {
  const files = {
    [`${root}/package.xml`]: Buffer.from(`<package><name>${PKG}</name></package>`),
    [`${root}/urdf/robot.urdf.xacro`]: Buffer.from(`<robot name="wx250" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="meshes" default="true"/>
  <xacro:include filename="$(find ${PKG})/urdf/wx250.urdf.xacro"/>
</robot>`),
    [`${root}/urdf/wx250.urdf.xacro`]: readFileSync(join(KIN_TESTS, 'xacro/arms/wx250.urdf.xacro')),
  };
  for (const p of WX250_PARTS) files[`${root}/meshes/wx250_meshes/wx250_${p}.stl`] = stlBox([20, 15, 10]);
  return files;
}

/** Our MuJoCo WidowX-250 with its base drawn by an STL mesh, and its included classes. */
function mjcfModel(root = 'mj') {
  const model = readFileSync(join(KIN_TESTS, 'mjcf/wx250.xml'), 'utf8')
    .replace('autolimits="true"/>', 'autolimits="true" meshdir="assets"/><asset><mesh name="base" file="base.stl"/></asset>')
    .replace('<geom type="cylinder" size="0.05 0.02" pos="0 0 0.02"/>', '<geom type="mesh" mesh="base"/>');
  return {
    [`${root}/wx250.xml`]: Buffer.from(model),
    [`${root}/wx250_defaults.xml`]: readFileSync(join(KIN_TESTS, 'mjcf/wx250_defaults.xml')),
    [`${root}/assets/base.stl`]: stlBox([0.05, 0.05, 0.02]),
  };
}

/** A zip of `files` (path → bytes), made by Python's zipfile (deflated). */
function zipOf(files, name) {
  const dir = mkdtempSync(join(tmpdir(), 'lv5150-gen-'));
  profiles.push(dir);
  for (const [p, bytes] of Object.entries(files)) {
    mkdirSync(dirname(join(dir, 'src', p)), { recursive: true });
    writeFileSync(join(dir, 'src', p), bytes);
  }
  const out = join(dir, name);
  execFileSync('python3', ['-c', `
import os, sys, zipfile
src, out = sys.argv[1], sys.argv[2]
with zipfile.ZipFile(out, 'w', zipfile.ZIP_DEFLATED) as z:
    for root, _, files in os.walk(src):
        for f in files:
            p = os.path.join(root, f)
            z.write(p, os.path.relpath(p, src))
`, join(dir, 'src'), out]);
  return out;
}

/** Drops a file on the page as a browser does (a DataTransfer with the file). */
async function dropFile(page, path) {
  const bytes = [...readFileSync(path)];
  await page.evaluate(([name, bytes]) => {
    const dt = new DataTransfer();
    dt.items.add(new File([new Uint8Array(bytes)], name, { type: 'application/zip' }));
    document.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, [path.split('/').pop(), bytes]);
}

/** Serves `files` (path → bytes) under BASE, logging every request the page makes. */
async function serveFiles(page, files) {
  const requested = [];
  page.on('request', (r) => requested.push(new URL(r.url()).pathname));
  await page.route((url) => Object.hasOwn(files, decodeURIComponent(url.pathname).replace(/^\//, '')), (route) => {
    const path = decodeURIComponent(new URL(route.request().url()).pathname).replace(/^\//, '');
    route.fulfill({ status: 200, body: files[path], contentType: 'application/octet-stream' });
  });
  return requested;
}

test('webgl2: a dropped zip with a xacro (an include, meshes) and an MJCF model open with their meshes', async () => {
  const { page, errors } = await open(context, '?backend=webgl');
  await dropFile(page, zipOf(xacroPackage(), 'wx250_description.zip'));
  await page.waitForFunction(() => window.lv5150.state().robot === 'wx250', null, { timeout: 60_000 });
  const s1 = await page.evaluate(() => window.lv5150.nextFrame());
  assert.match(s1.model, /robot\.urdf\.xacro/, s1.model);
  assert.match(s1.model, /10 meshes/, s1.model);
  assert.doesNotMatch(s1.model, /not drawn/, s1.model);
  assert.equal(s1.is_lab_volt, false);

  await page.setInputFiles('#urdf-file', zipOf(mjcfModel(), 'wx250_mjcf.zip'));
  await page.waitForFunction(() => /wx250\.xml/.test(window.lv5150.state().model), null, { timeout: 60_000 });
  const s2 = await page.evaluate(() => window.lv5150.nextFrame());
  assert.match(s2.model, /1 mesh/, s2.model);
  assert.doesNotMatch(s2.model, /not drawn/, s2.model);
  // MuJoCo's world is the base: the MJCF's arm has the xacro's FK (our two descriptions of
  // the same WidowX-250, 1e-6 mm in the page's JSON).
  const q = [30, 20, -40, 10, 50];
  const a = await page.evaluate((q) => window.lv5150.setJoints(q).tool_mm, q);
  await dropFile(page, zipOf(xacroPackage(), 'again.zip'));
  await page.waitForFunction(() => /robot\.urdf\.xacro/.test(window.lv5150.state().model), null, { timeout: 60_000 });
  const b = await page.evaluate((q) => window.lv5150.setJoints(q).tool_mm, q);
  for (let k = 0; k < 3; k++) assert.ok(Math.abs(a[k] - b[k]) < 1e-6, `tool ${a} vs ${b}`);
  assert.deepEqual(errors, [], 'no console errors');
  await page.close();
});

test('webgl2: ?urdf= to a xacro fetches its include and meshes, then applies the link\'s target', async () => {
  const page = await context.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  const files = xacroPackage(`gen/${PKG}`);
  const requested = await serveFiles(page, files);
  const target = [300, 50, 250, -20, 10];
  await page.goto(new URL(`index.html?backend=webgl&urdf=gen/${PKG}/urdf/robot.urdf.xacro&target=${target}`, BASE).href);
  await page.waitForFunction(() => window.lv5150 && window.lv5150.robotReady, null, { timeout: 90_000 });
  const summary = await page.evaluate(() => window.lv5150.robotReady);
  assert.equal(typeof summary, 'string', JSON.stringify(summary));
  const s = await page.evaluate(() => window.lv5150.nextFrame());
  assert.equal(s.robot, 'wx250');
  assert.match(s.model, /10 meshes/, s.model);
  // The link's target kept on the robot it names (issue 27, item 6).
  assert.equal(s.mode, 'ik');
  assert.deepEqual([...s.target.xyz_mm, s.target.pitch_deg, s.target.roll_deg], target);
  const gen = requested.filter((p) => p.startsWith('/gen/'));
  assert.equal(gen.length, 2 + WX250_PARTS.length, `fetched: ${gen}`);
  assert.deepEqual(errors, [], 'no console errors');
  await page.close();
});

// Issue 25, item 9: the page fetches only what the native loader reads, and bounds a robot
// file before and while it downloads.
test('webgl2: ?urdf= never fetches absolute or .. mesh paths, and stops a file at 8 MB', async () => {
  const page = await context.newPage();
  const lv5150Urdf = readFileSync(join(here, '../../assets/lv5150/lv5150.urdf'), 'utf8');
  const mesh = (f) => `<visual><geometry><mesh filename="${f}"/></geometry></visual>`;
  const refs = ['/secret/a.stl', '../up.stl', 'meshes/../../../up2.stl', 'package://arm/../../up3.stl',
    'file:///etc/x.stl', 'meshes\\back.stl', 'meshes/ok.stl'];
  const urdf = lv5150Urdf.replace(/(<link name="[^"]+">)/, `$1${refs.map(mesh).join('')}`);
  assert.notEqual(urdf, lv5150Urdf);
  const requested = await serveFiles(page, {
    'gen/arm/urdf/r.urdf': Buffer.from(urdf),
    'gen/arm/urdf/meshes/ok.stl': stlBox([0.01, 0.01, 0.01]),
    'gen/big/r.urdf': Buffer.alloc(9 * 1024 * 1024, 32),
  });
  await page.goto(new URL('index.html?backend=webgl&urdf=gen/arm/urdf/r.urdf', BASE).href);
  await page.waitForFunction(() => window.lv5150 && window.lv5150.robotReady, null, { timeout: 90_000 });
  const summary = await page.evaluate(() => window.lv5150.robotReady);
  assert.equal(typeof summary, 'string', JSON.stringify(summary));
  const fetched = requested.filter((p) => !/\/(index\.html|main\.js|files\.js|lv5150_viz.*|assets\/.*)$/.test(p));
  assert.deepEqual(fetched, ['/gen/arm/urdf/r.urdf', '/gen/arm/urdf/meshes/ok.stl']);

  // Over the bound by its Content-Length: refused before its body is read.
  const big = await page.evaluate(() => window.lv5150.loadUrl('gen/big/r.urdf').then(() => 'loaded', (e) => e.message));
  assert.match(big, /larger than 8 MB \(9437184 bytes\)/);
  // Without a Content-Length (a stream): cancelled as soon as 8 MB are passed.
  const streamed = await page.evaluate(async () => {
    const { fetchBounded } = await import('./files.js');
    const realFetch = window.fetch;
    let sent = 0;
    let cancelled = false;
    window.fetch = async () => new Response(new ReadableStream({
      pull(c) { sent += 1 << 20; c.enqueue(new Uint8Array(1 << 20)); },
      cancel() { cancelled = true; },
    }));
    try {
      await fetchBounded(new URL('/endless.urdf', location.href), 8 * 1024 * 1024);
      return { error: null, sent, cancelled };
    } catch (e) {
      return { error: e.message, sent, cancelled };
    } finally {
      window.fetch = realFetch;
    }
  });
  assert.match(streamed.error, /larger than 8 MB/);
  assert.ok(streamed.cancelled, 'the stream was cancelled');
  assert.ok(streamed.sent <= 11 * (1 << 20), `${streamed.sent} bytes pulled`);
  await page.close();
});

// Issue 27, item 3: taps on a phone whose frames take a second. egui times a click by its
// frames' times, so a 100 ms tap whose press and release are handled a frame apart was a
// long press, lost. Frames here are made 1 s apart (the frame loop's clock advanced 1 s a
// frame: deterministic, no waiting); the release comes during the press's frame, as a finger
// lifted 100 ms later does, with its event time. The FK and IK buttons are found by Tab
// (their rectangles from the focus), then tapped by touch pointer events.
test('phone: a 100 ms tap clicks when frames take a second (FK and IK by touch)', async () => {
  const page = await context.newPage();
  await page.setViewportSize({ width: 390, height: 844 });
  await page.goto(new URL('index.html?backend=webgl', BASE).href);
  await page.waitForFunction(() => window.lv5150 && (window.lv5150.firstFrame || window.lv5150.error), null, { timeout: 90_000 });
  await keysOneAFrame(page, ['Tab']);
  const fk = (await page.evaluate(() => window.lv5150.nextFrame())).focused_css;
  await keysOneAFrame(page, ['Tab']);
  const ik = (await page.evaluate(() => window.lv5150.nextFrame())).focused_css;
  assert.ok(fk && ik && ik[0] > fk[0], `FK ${fk}, IK ${ik}`);
  await keysOneAFrame(page, ['Escape']);
  await page.evaluate(() => {
    const raf = window.requestAnimationFrame.bind(window);
    let sim = performance.now() + 1000;
    window.simNow = () => sim;
    window.requestAnimationFrame = (cb) => raf(() => { sim += 1000; cb(sim); });
  });
  // A frame asked for before the clock was changed must not come between a press and its
  // release: two frames drawn on the new clock first.
  for (let i = 0; i < 2; i++) await page.evaluate(() => window.lv5150.nextFrame());
  const tap = (rect) => page.evaluate(([x, y, w, h]) => new Promise((done) => {
    const canvas = document.getElementById('view');
    const r = canvas.getBoundingClientRect();
    const at = { clientX: r.left + x + w / 2, clientY: r.top + y + h / 2, pointerId: 7, pointerType: 'touch', isPrimary: true, bubbles: true, cancelable: true };
    const send = (type, time) => {
      const e = new PointerEvent(type, { ...at, button: type === 'pointerdown' ? 0 : -1 });
      Object.defineProperty(e, 'timeStamp', { value: time });
      canvas.dispatchEvent(e);
    };
    const t0 = window.simNow() + 50;
    send('pointerdown', t0);
    // Right after the frame that handled the press (before the next), 100 ms after it.
    window.lv5150.nextFrame().then(() => {
      send('pointerup', t0 + 100);
      send('pointerleave', t0 + 100);
      done();
    });
  }), rect);
  const modes = [];
  for (const [rect, want] of [[ik, 'ik'], [fk, 'fk'], [ik, 'ik']]) {
    await tap(rect);
    await page.evaluate(() => window.lv5150.nextFrame());
    const s = await page.evaluate(() => window.lv5150.nextFrame());
    modes.push(s.mode);
    assert.equal(s.mode, want, `after the taps: ${modes}`);
  }
  await page.close();
});

// Issue 27, item 8: the map is computed in steps until the frame's 8 ms are spent. A test
// clock (lv5150Clock, read by the viewer instead of performance.now) that advances 3 ms a
// reading makes that three steps of at most 1000 solves a frame, whatever the machine.
test('webgl2: the reachability map is paced by a time budget a frame, counted in solves', async (t) => {
  const { page, errors } = await open(context, '?backend=webgl');
  await page.evaluate(() => { let ms = 0; window.lv5150Clock = () => (ms += 3); });
  await page.evaluate(() => window.lv5150.reach(50, 6));
  const perFrame = [];
  for (;;) {
    const [, total, shown, solves] = await page.evaluate(async () => {
      await window.lv5150.nextFrame();
      return window.lv5150.reachProgress();
    });
    if (shown > 0) break;
    perFrame.push(solves);
    assert.ok(perFrame.length < 500, `no map after 500 frames (${total} voxels)`);
  }
  t.diagnostic(`solves a frame: ${perFrame.slice(0, 8)}… over ${perFrame.length} frames`);
  assert.ok(perFrame.length >= 3, `several frames (${perFrame.length})`);
  // Three steps a frame, each whole rows of at most 1000 solves (1000 / 6 pitches = 166
  // voxels a step).
  assert.ok(perFrame.every((n) => n > 1000 / 6 && n <= 3 * 166 * 6), `${perFrame}`);
  // Without the test clock, on performance.now(): a map still comes.
  await page.evaluate(() => { delete window.lv5150Clock; window.lv5150.reach(50, 6); });
  await page.waitForFunction(() => window.lv5150.reachProgress()[1] === 0, null, { timeout: 60_000 });
  assert.ok((await page.evaluate(() => window.lv5150.reachProgress()))[2] > 0, 'a map');
  assert.deepEqual(errors, [], 'no console errors');
  await page.close();
});

// Issue 27, item 12: the first frame on a throttled connection (10 Mbit/s down, 20 ms
// latency, no cache, through CDP), reported, not asserted (it depends on the build and the
// machine). The test server sends the .wasm uncompressed; the figure for a server that
// gzips it is the transfer time of the gzipped bytes added to the same start-up.
test('webgpu: first frame over a 10 Mbit/s connection (reported)', async (t) => {
  // Unthrottled first, then at 10 Mbit/s, each without cache, in one run: the difference is
  // what the connection costs on this machine at its load.
  const runs = [];
  for (const mbit of [null, 10]) {
    const page = await context.newPage();
    const cdp = await context.newCDPSession(page);
    await cdp.send('Network.enable');
    await cdp.send('Network.setCacheDisabled', { cacheDisabled: true });
    if (mbit) {
      await cdp.send('Network.emulateNetworkConditions', {
        offline: false, latency: 20, downloadThroughput: (mbit * 1e6) / 8, uploadThroughput: (mbit * 1e6) / 8,
      });
    }
    await page.goto(new URL('index.html', BASE).href);
    await page.waitForFunction(() => window.lv5150 && (window.lv5150.firstFrame || window.lv5150.error), null, { timeout: 180_000 });
    const m = await page.evaluate(() => {
      const entries = performance.getEntriesByType('resource').map((e) => ({ name: e.name.split('/').pop(), bytes: e.transferSize || e.encodedBodySize, end: e.responseEnd }));
      return { first: window.lv5150.firstFrameMs, error: window.lv5150.error, entries };
    });
    assert.equal(m.error, null);
    const wasm = m.entries.find((e) => e.name.endsWith('.wasm'));
    const total = m.entries.reduce((sum, e) => sum + e.bytes, 0);
    runs.push(`${mbit ? `${mbit} Mbit/s` : 'unthrottled'}: first frame ${Math.round(m.first)} ms, ${(total / 1e6).toFixed(2)} MB transferred (the .wasm ${(wasm.bytes / 1e6).toFixed(2)} MB, in at ${Math.round(wasm.end)} ms)`);
    await page.close();
  }
  t.diagnostic(runs.join('; '));
});
