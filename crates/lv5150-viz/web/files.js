// Opening another robot on the lv5150 page: a URDF, a xacro or a MuJoCo model, a zip of its
// folder, a folder's files (picked or dropped), or a robot file by URL with what it needs
// fetched next to it. The viewer (Rust) reads and checks everything and says what to fetch
// (`wanted_files`); this only gathers the bytes, within the bounds below.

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


/** Opens what was picked or dropped: a lone URDF, a zip, or a folder's files (a xacro or
 * MuJoCo model goes with the files next to it, or alone). */
export async function openFiles(items) {
  const viewer = current();
  if (!viewer) return;
  const urdfs = items.filter((i) => /\.(urdf|xacro|xml|mjcf)$/i.test(i.path));
  const zips = items.filter((i) => /\.zip$/i.test(i.path));
  const name = (urdfs[0] || zips[0] || items[0]).path;
  try {
    if (zips.length && !urdfs.length) {
      const zip = zips[0].file;
      if (zip.size > 8 * MAX_FILE_BYTES) throw new Error(`${zip.name} is larger than 512 MB`);
      say(`unpacking ${zip.name}…`);
      viewer.load_zip(zip.name, new Uint8Array(await zip.arrayBuffer()));
    } else if (items.length === 1 && /\.urdf$/i.test(items[0].path)) {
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
 * `url`'s body, refused without reading it when its Content-Length is over `max` bytes, and
 * stopped (the download cancelled) as soon as more than `max` bytes arrive.
 */
export async function fetchBounded(url, max) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url.pathname}: HTTP ${response.status}`);
  const mb = (max / (1024 * 1024)).toFixed(0);
  const declared = Number(response.headers.get('Content-Length'));
  if (declared > max) {
    response.body?.cancel().catch(() => {});
    throw new Error(`${url.pathname} is larger than ${mb} MB (${declared} bytes)`);
  }
  if (!response.body) return new Uint8Array(await response.arrayBuffer());
  const reader = response.body.getReader();
  const chunks = [];
  let size = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    size += value.byteLength;
    if (size > max) {
      reader.cancel().catch(() => {});
      throw new Error(`${url.pathname} is larger than ${mb} MB`);
    }
    chunks.push(value);
  }
  const out = new Uint8Array(size);
  let at = 0;
  for (const c of chunks) { out.set(c, at); at += c.byteLength; }
  return out;
}

/** Rounds of fetches for a robot by URL: includes one a round, then the meshes. */
const MAX_ROUNDS = 64;

/**
 * A robot file by URL (same origin only: a URDF, a xacro or a MuJoCo model) and what it
 * needs, fetched from this site as the viewer asks (`wanted_files`: includes inside the
 * robot's folders, meshes by the native loader's rules, `package://NAME/REST` also as
 * `/packages/NAME/REST`); the set's paths are the site's.
 */
export async function loadUrdfUrl(url) {
  const v = current();
  if (!v) throw new Error(stoppedReason());
  const urdfUrl = new URL(url, location.href);
  if (urdfUrl.origin !== location.origin) throw new Error(`${url}: only robot files from this site are loaded`);
  say(`loading ${urdfUrl.pathname}…`);
  const entry = decodeURIComponent(urdfUrl.pathname).replace(/^\/+/, '');
  const text = await fetchBounded(urdfUrl, MAX_URDF_BYTES);
  if (!current()) throw new Error(stoppedReason());
  v.begin_files();
  v.set_files_entry(entry);
  v.add_file(entry, text);
  const tried = new Set([entry]);
  let fetchedFiles = 0;
  for (let round = 0; round < MAX_ROUNDS; round++) {
    const wanted = JSON.parse(v.wanted_files()).filter((alts) => !alts.some((a) => tried.has(a)));
    if (!wanted.length) break;
    for (const alternatives of wanted) {
      for (const path of alternatives) {
        tried.add(path);
        const bound = /\.(xacro|xml|urdf)$/i.test(path) ? MAX_URDF_BYTES : MAX_FILE_BYTES;
        try {
          const bytes = await fetchBounded(new URL(`/${path}`, location.origin), bound);
          fetchedFiles += 1;
          say(`loading the robot's files: ${fetchedFiles}…`);
          v.add_file(path, bytes);
          break;
        } catch (e) {
          // The next alternative; what stays unresolved is listed by the viewer.
          if (!/HTTP 404/.test(String(e && e.message))) console.warn(`lv5150: ${(e && e.message) || e}`);
        }
      }
    }
  }
  if (!current()) throw new Error(stoppedReason());
  const summary = v.finish_files();
  kick();
  return summary;
}
