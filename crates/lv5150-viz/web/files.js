// Opening another robot on the lv5150 page: a URDF, a zip of its folder, a folder's files
// (picked or dropped), or a URDF by URL with the meshes next to it. The viewer (Rust) reads
// and checks everything; this only gathers the bytes, within the bounds below.
import { urdf_file_references as urdfFileReferences } from './lv5150_viz.js';

let current = () => null;
let kick = () => {};
let say = () => {};
let stoppedReason = () => 'the viewer stopped';

/**
 * Connects this module to the page: `hooks.current()` gives the running viewer (or null),
 * `kick()` asks for a frame, `say(text)` writes the status line, `stopped()` says why the
 * viewer is gone.
 */
export function connect(hooks) {
  ({ current, kick, say } = hooks);
  stoppedReason = hooks.stopped;
}

/**
 * Wires the page's ways to open another robot: the file picker (a URDF, a zip, or a URDF
 * and its meshes), the folder picker, and files or folders dropped on the page.
 */
export function wireFiles() {
  const fileInput = document.getElementById('urdf-file');
  const folderInput = document.getElementById('robot-folder');
  document.getElementById('open-urdf').addEventListener('click', () => fileInput.click());
  document.getElementById('open-folder').addEventListener('click', () => folderInput.click());
  // Another robot: the file picker (a URDF, a zip, or a URDF and its meshes), the folder
  // picker, or files and folders dropped on the page.
  fileInput.addEventListener('change', () => {
    const files = fileInput.files ? Array.from(fileInput.files) : [];
    if (files.length) openFiles(files.map((f) => ({ path: f.name, file: f })));
    fileInput.value = '';
  });
  folderInput.addEventListener('change', () => {
    const files = folderInput.files ? Array.from(folderInput.files) : [];
    if (files.length) openFiles(files.map((f) => ({ path: f.webkitRelativePath || f.name, file: f })));
    folderInput.value = '';
  });
  document.addEventListener('dragover', (e) => {
    e.preventDefault();
    document.body.classList.add('dragging');
  });
  document.addEventListener('dragleave', () => document.body.classList.remove('dragging'));
  document.addEventListener('drop', async (e) => {
    e.preventDefault();
    document.body.classList.remove('dragging');
    const entries = e.dataTransfer
      ? Array.from(e.dataTransfer.items || []).map((i) => i.webkitGetAsEntry && i.webkitGetAsEntry()).filter(Boolean)
      : [];
    let files;
    if (entries.length) {
      files = [];
      for (const entry of entries) await walkEntry(entry, files);
    } else {
      files = (e.dataTransfer ? Array.from(e.dataTransfer.files) : []).map((f) => ({ path: f.name, file: f }));
    }
    if (files.length) openFiles(files);
  });
}

/** Collects the files under a dropped entry as `{ path, file }`, paths from the drop's root. */
async function walkEntry(entry, out) {
  if (out.length > MAX_FILES) return;
  if (entry.isFile) {
    const file = await new Promise((resolve, reject) => entry.file(resolve, reject));
    out.push({ path: entry.fullPath.replace(/^\//, ''), file });
  } else if (entry.isDirectory) {
    const reader = entry.createReader();
    for (;;) {
      const batch = await new Promise((resolve, reject) => reader.readEntries(resolve, reject));
      if (!batch.length) break;
      for (const child of batch) await walkEntry(child, out);
    }
  }
}

export const MAX_URDF_BYTES = 8 * 1024 * 1024;
const MAX_FILES = 4096;
const MAX_FILE_BYTES = 64 * 1024 * 1024;


/** Opens what was picked or dropped: a lone URDF, a zip, or a folder's files. */
export async function openFiles(items) {
  const viewer = current();
  if (!viewer) return;
  const urdfs = items.filter((i) => /\.urdf$/i.test(i.path));
  const zips = items.filter((i) => /\.zip$/i.test(i.path));
  const name = (urdfs[0] || zips[0] || items[0]).path;
  try {
    if (zips.length && !urdfs.length) {
      const zip = zips[0].file;
      if (zip.size > 8 * MAX_FILE_BYTES) throw new Error(`${zip.name} is larger than 512 MB`);
      say(`unpacking ${zip.name}…`);
      viewer.load_zip(zip.name, new Uint8Array(await zip.arrayBuffer()));
    } else if (items.length === 1 && urdfs.length === 1) {
      const urdf = urdfs[0].file;
      if (urdf.size > MAX_URDF_BYTES) throw new Error(`${urdf.name} is larger than 8 MB`);
      viewer.load_urdf(urdf.name, await urdf.text());
    } else {
      if (items.length > MAX_FILES) throw new Error(`more than ${MAX_FILES} files`);
      viewer.begin_files();
      let done = 0;
      for (const item of items) {
        done += 1;
        if (item.file.size > MAX_FILE_BYTES) continue; // listed as unresolved if a mesh
        say(`reading files ${done}/${items.length}…`);
        viewer.add_file(item.path, new Uint8Array(await item.file.arrayBuffer()));
      }
      viewer.finish_files();
    }
  } catch (e) {
    // The viewer's status line already says why; keep the console informed too.
    console.warn(`lv5150: ${(e && e.message) || e}`);
    say(`cannot open ${name}: ${(e && e.message) || e}`);
  }
  kick();
}

/**
 * A URDF by URL (same origin only) and its meshes: relative references next to it,
 * `package://NAME/REST` as `NAME/REST` next to it, else as `/packages/NAME/REST`.
 */
export async function loadUrdfUrl(url) {
  const v = current();
  if (!v) throw new Error(stoppedReason());
  const urdfUrl = new URL(url, location.href);
  if (urdfUrl.origin !== location.origin) throw new Error(`${url}: only URDFs from this site are loaded`);
  say(`loading ${urdfUrl.pathname}…`);
  const response = await fetch(urdfUrl);
  if (!response.ok) throw new Error(`${urdfUrl.pathname}: HTTP ${response.status}`);
  const text = await response.text();
  if (text.length > MAX_URDF_BYTES) throw new Error(`${urdfUrl.pathname} is larger than 8 MB`);
  const base = urdfUrl.pathname.split('/').pop() || 'robot.urdf';
  const refs = JSON.parse(urdfFileReferences(text));
  const fetched = [];
  let done = 0;
  for (const ref of refs) {
    done += 1;
    say(`loading meshes ${done}/${refs.length}…`);
    let candidates = [];
    let key;
    const pkg = /^package:\/\/([^/]+)\/(.+)$/.exec(ref);
    if (pkg) {
      key = `${pkg[1]}/${pkg[2]}`;
      candidates = [new URL(key, urdfUrl), new URL(`/packages/${key}`, location.origin)];
    } else if (!ref.includes('://')) {
      key = ref;
      candidates = [new URL(ref, urdfUrl)];
    }
    for (const c of candidates) {
      if (c.origin !== location.origin) continue;
      try {
        const r = await fetch(c);
        if (r.ok) { fetched.push({ path: `robot/${key}`, bytes: new Uint8Array(await r.arrayBuffer()) }); break; }
      } catch { /* tried the next; unresolved ones are listed by the viewer */ }
    }
  }
  if (!current()) throw new Error(stoppedReason());
  v.begin_files();
  v.add_file(`robot/${base}`, new TextEncoder().encode(text));
  for (const f of fetched) {
    try { v.add_file(f.path, f.bytes); } catch (e) { console.warn(`lv5150: ${(e && e.message) || e}`); }
  }
  const summary = v.finish_files();
  kick();
  return summary;
}
