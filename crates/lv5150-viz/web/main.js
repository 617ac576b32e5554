// The lv5150 web viewer's page: loads the wasm module, opens the viewer on the canvas
// (WebGPU, else WebGL2), forwards DOM input, runs the frame loop, and publishes
// `window.lv5150` for scripts and tests. All the logic is in Rust (src/web/entry.rs).
import init, { WebViewer } from './lv5150_viz.js';
import { connect, loadUrdfUrl, openFiles, wireFiles } from './files.js';

const messageBox = document.getElementById('message');
const messageText = document.getElementById('message-text');
const progressBar = document.getElementById('progress');
const liveBox = document.getElementById('live');
const filesBox = document.getElementById('files');
const fileInput = document.getElementById('urdf-file');

let viewer = null;
let readyResolve;
const frameWaiters = [];

/** Shows a message over the page instead of the canvas (never a blank page). */
function fatal(text) {
  messageText.textContent = text;
  progressBar.hidden = true;
  messageBox.classList.add('error');
  messageBox.hidden = false;
  filesBox.hidden = true;
  api.error = text;
  readyResolve({ error: text });
  for (const w of frameWaiters.splice(0)) w.reject(new Error(text));
}

function need() {
  if (!viewer) throw new Error(api.error || 'lv5150: the viewer is not running yet (await lv5150.ready)');
  return viewer;
}

/** Runs `f` on the viewer, then draws a frame; returns the new state. */
function act(f) {
  const v = need();
  f(v);
  kick();
  return api.state();
}

const api = {
  /** True once a frame showed the 3D view. */
  firstFrame: false,
  /** Milliseconds from navigation to that frame. */
  firstFrameMs: null,
  /** `webgpu` or `webgl2` once running. */
  backend: null,
  /** The message shown when the viewer could not start or stopped. */
  error: null,
  /** Resolves with the state after the first frame, or with `{ error }`. */
  ready: new Promise((resolve) => { readyResolve = resolve; }),
  state: () => JSON.parse(need().state_json()),
  setJoints(deg) {
    if (!Array.isArray(deg) && !ArrayBuffer.isView(deg)) {
      throw new TypeError('setJoints: expected an array of 5 angles (deg)');
    }
    return act((v) => v.set_joints(Float64Array.from(deg, Number)));
  },
  setTarget(...values) {
    if (values.length !== 5) {
      throw new TypeError(`setTarget: expected five values: x, y, z (mm), pitch, roll (deg); got ${values.length}`);
    }
    const [x, y, z, pitch, roll] = values.map(Number);
    return act((v) => v.set_target(x, y, z, pitch, roll));
  },
  /** Teleop mode (started from the arm's pose when not on) with the target at x, y, z (mm). */
  teleop(...values) {
    if (values.length !== 3) {
      throw new TypeError(`teleop: expected three values: x, y, z (mm); got ${values.length}`);
    }
    const [x, y, z] = values.map(Number);
    return act((v) => v.teleop(x, y, z));
  },
  /** Starts (true) or stops recording Teleop's commands. */
  teleopRecord: (on) => act((v) => v.teleop_record(Boolean(on))),
  /** Teleop's recording as CSV text. */
  teleopCsv: () => need().teleop_csv(),
  setGripper: (mm) => act((v) => v.set_gripper(Number(mm))),
  setMode: (mode) => act((v) => v.set_mode(String(mode))),
  setView: (view) => act((v) => v.set_view(String(view))),
  table2: (n) => act((v) => v.table2(Number(n))),
  move: () => { const started = need().start_move(); kick(); return started; },
  loadUrdf(text, name = 'model.urdf') {
    const summary = need().load_urdf(String(name), String(text));
    kick();
    return summary;
  },
  /** A robot from a `.zip` (its URDF and meshes); returns a summary. */
  loadZip(bytes, name = 'robot.zip') {
    const summary = need().load_zip(String(name), new Uint8Array(bytes));
    kick();
    return summary;
  },
  /** A robot from files `[{ path, bytes }]` (a folder's contents); returns a summary. */
  loadFiles(files) {
    const v = need();
    v.begin_files();
    for (const f of files) v.add_file(String(f.path), new Uint8Array(f.bytes));
    const summary = v.finish_files();
    kick();
    return summary;
  },
  /** A robot from a same-origin URDF URL and the meshes next to it; resolves to a summary. */
  loadUrl: (url) => loadUrdfUrl(String(url)),
  setCollision: (on) => act((v) => v.set_collision(Boolean(on))),
  fit: () => act((v) => v.fit()),
  /** Computes the arm's reachability map (voxel edge in mm, approach angles), a block a frame. */
  reach: (mm, pitches) => act((v) => v.reach(Number(mm), Number(pitches))),
  /** `[voxels done, voxels in all, voxels of the map shown]`. */
  reachProgress: () => Array.from(need().reach_progress()),
  /** Resolves when the robot of `?urdf=` is loaded (to its summary, or `{ error }`). */
  robotReady: null,
  /** Resolves after the next frame that drew the 3D view. */
  nextFrame: () => new Promise((resolve, reject) => {
    if (api.error) { reject(new Error(api.error)); return; }
    frameWaiters.push({ resolve, reject });
    kick();
  }),
};
window.lv5150 = api;
// Called by the viewer when WebGPU loses its device: the next frame shows the message.
window.lv5150DeviceLost = () => kick();

// Frame loop: a frame when something changed, as many as an animation needs, none when idle.
let scheduled = false;
let timer = null;
function kick() {
  if (!scheduled && viewer) {
    scheduled = true;
    requestAnimationFrame(tick);
  }
}

let lastCursor = '';
function tick(timeMs) {
  scheduled = false;
  if (!viewer) return;
  let delayMs;
  try {
    delayMs = viewer.frame(timeMs / 1000);
  } catch (e) {
    const v = viewer;
    viewer = null;
    fatal(String((e && e.message) || e));
    try { v.free(); } catch { /* already gone */ }
    return;
  }
  const title = `lv5150 — ${viewer.robot_name()}`;
  if (document.title !== title) document.title = title;
  const cursor = viewer.cursor();
  if (cursor !== lastCursor) { canvas.style.cursor = cursor; lastCursor = cursor; }
  const copied = viewer.take_copied_text();
  if (copied !== undefined && navigator.clipboard) navigator.clipboard.writeText(copied).catch(() => {});
  if (viewer.take_screenshot_request()) saveScreenshot();
  const recording = viewer.take_recording_request();
  if (recording !== undefined) saveRecording(recording);
  const urdfAsked = viewer.take_urdf_request();
  if (urdfAsked !== undefined) openUrdfUrl(urdfAsked);
  updateLive();
  const first = viewer.first_frame_s();
  if (first !== undefined) {
    if (!api.firstFrame) {
      api.firstFrame = true;
      api.firstFrameMs = first * 1000;
      messageBox.hidden = true;
      filesBox.hidden = false;
      readyResolve(api.state());
    }
    for (const w of frameWaiters.splice(0)) w.resolve(api.state());
  }
  clearTimeout(timer);
  if (delayMs === 0) kick();
  else if (delayMs < 1e7) timer = setTimeout(kick, delayMs);
}

// The live region a screen reader follows: the viewer's live text, when it changed, at
// most every LIVE_MS while the arm moves (not a sentence a frame).
const LIVE_MS = 1500;
let liveText = '';
let liveAt = 0;
let liveTimer = null;
function updateLive() {
  if (!viewer) return;
  const text = viewer.live_text();
  if (text === liveText) return;
  const now = performance.now();
  clearTimeout(liveTimer);
  if (now - liveAt < LIVE_MS) {
    liveTimer = setTimeout(updateLive, LIVE_MS - (now - liveAt));
    return;
  }
  liveText = text;
  liveAt = now;
  liveBox.textContent = text;
}

/** A URDF on this site by the path typed into the panel (relative to the page). */
function openUrdfUrl(path) {
  loadUrdfUrl(path).catch((e) => {
    const text = String((e && e.message) || e);
    console.warn(`lv5150: ${text}`);
    say(`cannot open ${path}: ${text}`);
  });
}

function saveScreenshot() {
  // Right after the frame, in the same task: the canvas still holds it.
  canvas.toBlob((blob) => {
    if (!blob) return;
    const a = document.createElement('a');
    a.href = URL.createObjectURL(blob);
    a.download = `lv5150-${new Date().toISOString().replace(/[:.]/g, '-')}.png`;
    a.click();
    setTimeout(() => URL.revokeObjectURL(a.href), 1000);
  }, 'image/png');
}

/** Teleop's recording as a download, named as the desktop names its file. */
function saveRecording(csv) {
  const stamp = new Date().toISOString().replace(/[-:]/g, '').replace('T', '-').slice(0, 15);
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([csv], { type: 'text/csv' }));
  a.download = `lv5150-teleop-${stamp}.csv`;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

// Input.
let canvas = document.getElementById('view');

function sizeCanvas() {
  const dpr = window.devicePixelRatio || 1;
  const w = Math.max(1, Math.round(canvas.clientWidth * dpr));
  const h = Math.max(1, Math.round(canvas.clientHeight * dpr));
  if (canvas.width !== w) canvas.width = w;
  if (canvas.height !== h) canvas.height = h;
  if (viewer) { viewer.resize(w, h, dpr); kick(); }
}

function local(e) {
  const r = canvas.getBoundingClientRect();
  return [e.clientX - r.left, e.clientY - r.top];
}

function modifiers(e) {
  viewer.modifiers((e.shiftKey ? 1 : 0) | (e.ctrlKey ? 2 : 0) | (e.altKey ? 4 : 0) | (e.metaKey ? 8 : 0));
}

function wireInput() {
  const touchPhase = { pointerdown: 0, pointermove: 1, pointerup: 2, pointercancel: 3 };
  const onPointer = (e) => {
    if (!viewer) return;
    const [x, y] = local(e);
    modifiers(e);
    if (e.type === 'pointerdown') {
      canvas.focus();
      try { canvas.setPointerCapture(e.pointerId); } catch { /* not capturable */ }
    }
    if (e.pointerType === 'touch') viewer.touch(e.pointerId >>> 0, touchPhase[e.type], x, y);
    if (e.pointerType !== 'touch' || e.isPrimary) {
      viewer.pointer_move(x, y);
      // With the event's own time: a tap's press and release a slow frame apart still click.
      const at = e.timeStamp / 1000;
      if (e.type === 'pointerdown') viewer.pointer_button(x, y, e.button, true, at);
      if (e.type === 'pointerup' || e.type === 'pointercancel') {
        viewer.pointer_button(x, y, Math.max(0, e.button), false, at);
        if (e.pointerType === 'touch') viewer.pointer_leave();
      }
    }
    e.preventDefault();
    kick();
  };
  for (const t of ['pointerdown', 'pointermove', 'pointerup', 'pointercancel']) {
    canvas.addEventListener(t, onPointer);
  }
  canvas.addEventListener('pointerleave', (e) => {
    if (viewer && e.pointerType !== 'touch') { viewer.pointer_leave(); kick(); }
  });
  canvas.addEventListener('wheel', (e) => {
    if (!viewer) return;
    modifiers(e);
    viewer.wheel(e.deltaX, e.deltaY, e.deltaMode);
    e.preventDefault();
    kick();
  }, { passive: false });
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  // WebGL reports a lost context on the canvas (WebGPU's device loss reaches Rust's callback).
  canvas.addEventListener('webglcontextlost', (e) => {
    e.preventDefault();
    const v = viewer;
    viewer = null;
    fatal('The graphics device was lost (the WebGL2 context was lost). Reload the page to start again.');
    if (v) setTimeout(() => { try { v.free(); } catch { /* already gone */ } }, 0);
  });
  const onKey = (e) => {
    // Keys for the viewer while it (or nothing) has the focus; the page's buttons keep theirs.
    if (!viewer || (e.target !== canvas && e.target !== document.body)) return;
    const command = e.ctrlKey || e.metaKey;
    if (command && e.type === 'keydown' && e.key.toLowerCase() === 'o') {
      e.preventDefault();
      fileInput.click();
      return;
    }
    modifiers(e);
    const used = viewer.key(e.key, e.type === 'keydown', e.repeat);
    // Copy, cut, paste and the browser's zoom (Ctrl +, Ctrl −, Ctrl 0) stay the browser's.
    const browsers = command && ['c', 'v', 'x', '+', '=', '-', '_', '0'].includes(e.key.toLowerCase());
    if ((used || e.key.length === 1) && !browsers) e.preventDefault();
    kick();
  };
  window.addEventListener('keydown', onKey);
  window.addEventListener('keyup', onKey);
  window.addEventListener('paste', (e) => {
    if (!viewer) return;
    const text = e.clipboardData && e.clipboardData.getData('text/plain');
    if (text) { viewer.paste(text); e.preventDefault(); kick(); }
  });
  window.addEventListener('focus', () => { if (viewer) { viewer.focus(true); kick(); } });
  window.addEventListener('blur', () => { if (viewer) { viewer.focus(false); kick(); } });
  new ResizeObserver(sizeCanvas).observe(canvas);
  window.addEventListener('resize', sizeCanvas);
  wireFiles();
}

function say(text) {
  if (viewer) { viewer.set_status(text); kick(); }
}

connect({
  current: () => viewer,
  kick: () => kick(),
  say: (text) => say(text),
  stopped: () => api.error || 'the viewer stopped',
});

/** The module as a streaming response, the loading message counting its bytes. */
async function fetchWithProgress(url) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url.pathname}: HTTP ${response.status}`);
  const total = Number(response.headers.get('Content-Length')) || 0;
  if (!response.body || !total) return response;
  let loaded = 0;
  const mb = (n) => (n / 1e6).toFixed(1);
  const counted = response.body.pipeThrough(new TransformStream({
    transform(chunk, controller) {
      loaded += chunk.byteLength;
      progressBar.value = Math.min(1, loaded / total);
      messageText.textContent = `Loading the viewer… ${mb(loaded)} of ${mb(total)} MB`;
      controller.enqueue(chunk);
    },
  }));
  return new Response(counted, { headers: { 'Content-Type': 'application/wasm' } });
}

/** The WebGPU adapter's name as the browser gives it to the page (wgpu leaves it blank). */
async function webgpuAdapterName() {
  try {
    const adapter = navigator.gpu && await navigator.gpu.requestAdapter();
    const info = adapter && (adapter.info || (adapter.requestAdapterInfo && await adapter.requestAdapterInfo()));
    if (!info) return '';
    return [info.vendor, info.architecture, info.device, info.description].filter(Boolean).join(' ');
  } catch {
    return '';
  }
}

async function start() {
  const params = new URLSearchParams(location.search);
  const forceWebgl = ['webgl', 'webgl2', 'gl'].includes((params.get('backend') || '').toLowerCase());
  let font;
  try {
    await init({ module_or_path: await fetchWithProgress(new URL('lv5150_viz_bg.wasm', import.meta.url)) });
    messageText.textContent = 'Starting the viewer…';
    progressBar.removeAttribute('value');
    const response = await fetch(new URL('assets/DejaVuSans.ttf', import.meta.url));
    if (!response.ok) throw new Error(`the UI font: HTTP ${response.status}`);
    font = new Uint8Array(await response.arrayBuffer());
  } catch (e) {
    fatal(`The viewer could not be loaded: ${(e && e.message) || e}`);
    return;
  }
  sizeCanvas();
  const reasons = [];
  try {
    viewer = await WebViewer.create(canvas, font, location.search, forceWebgl);
  } catch (e) {
    reasons.push(String((e && e.message) || e));
  }
  if (!viewer && !forceWebgl && navigator.gpu) {
    // WebGPU was offered but failed: WebGL2 on a fresh canvas (a canvas keeps its first
    // context type).
    const fresh = canvas.cloneNode(false);
    canvas.replaceWith(fresh);
    canvas = fresh;
    sizeCanvas();
    try {
      viewer = await WebViewer.create(canvas, font, location.search, true);
    } catch (e) {
      reasons.push(String((e && e.message) || e));
    }
  }
  if (!viewer) {
    fatal('This browser gives the viewer neither WebGPU nor WebGL2, so it cannot draw the arm.\n'
      + 'Try a current Chrome, Edge, Firefox or Safari with hardware acceleration on.\n\n'
      + `(${reasons.join('; ')})`);
    return;
  }
  api.backend = viewer.backend();
  if (api.backend === 'webgpu') viewer.set_adapter_name(await webgpuAdapterName());
  document.documentElement.dataset.backend = api.backend;
  wireInput();
  sizeCanvas();
  canvas.focus();
  kick();
  const urdfParam = params.get('urdf');
  // The pose a link gives is for the robot it names: applied once that robot is open.
  api.robotReady = urdfParam
    ? loadUrdfUrl(urdfParam).then((summary) => {
      if (viewer) { viewer.apply_link(); kick(); }
      return summary;
    }, (e) => {
      const text = String((e && e.message) || e);
      console.warn(`lv5150: ${text}`);
      if (viewer) { viewer.apply_link(); kick(); }
      say(`cannot open ${urdfParam}: ${text}`);
      return { error: text };
    })
    : Promise.resolve(null);
}

start();
