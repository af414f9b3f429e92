// The Interlock studio page: make a shape (js/editor.js), design it (js/jobs.js), see the
// solver's verdict after every edit, inspect and play in the viewer (the viewer's own page in a
// frame, over the studio's current puzzle), and download. The server's routes are listed in
// crates/studio/src/server.rs. `window.studio` exposes the state for the browser tests.

import { $, api } from '/assets/js/api.js';
import { createEditor } from './js/editor.js';
import { createJobs, post } from './js/jobs.js';

const page = { verdict: null, verdicts: 0, limits: {} };

function say(text, kind = 'error') {
  const m = $('message');
  m.hidden = !text;
  m.className = kind;
  m.textContent = text ?? '';
  if (text && kind === 'error') m.scrollIntoView({ block: 'nearest' });
}

/// The verdict's rows as a definition list. Every text goes in as text, never as markup: the
/// puzzle's name comes from a file name or a request, and a name like `<img onerror=…>` must
/// show as those characters, not run.
function showRows(rows) {
  $('verdict').replaceChildren(...rows.flatMap(([k, [text, cls]]) => {
    const dt = document.createElement('dt');
    dt.textContent = k;
    const dd = document.createElement('dd');
    dd.textContent = text;
    if (cls) dd.className = cls;
    dd.dataset.key = k;
    return [dt, dd];
  }));
}

function showVerdict(v) {
  page.verdict = v;
  page.verdicts += 1;
  const yes = (b, good, bad) => [b ? good : bad, b ? 'good' : 'bad'];
  const rows = [
    ['puzzle', [`${v.name}: ${v.pieces} piece${v.pieces === 1 ? '' : 's'} (${v.sizes.join(', ')} voxels), ${v.dims.join(' × ')}`]],
    ['level', v.level == null ? ['none (no piece can be taken out)', 'bad'] : [String(v.level), 'good']],
    ['interlocking', yes(v.interlocking, 'yes: only the key moves', v.lock ?? 'no')],
    ['disassembly', yes(v.disassemblable, 'comes fully apart', 'does not come fully apart')],
    ['assembly', v.unique === true ? ['unique', 'good'] : v.unique === false ? ['not unique: the pieces go together another way too', 'bad'] : ['not checked (one piece, or over the time)']],
    ['kernel graph', [`${v.kernel.nodes} configurations, ${v.kernel.edges} moves, ${v.kernel.targets} targets`]],
    ['printed', !v.rotations_decided ? ['gap 0.02: turns not checked (over the time)']
      : v.level_with_rotations === v.level ? ['gap 0.02: rotation-safe, no quarter turn of a printed piece shortens it', 'good']
      : v.level_with_rotations == null ? ['gap 0.02: nothing comes out with turns either']
      : v.level == null ? [`gap 0.02: a turned piece comes out in ${v.level_with_rotations} moves`, 'bad']
      : [`gap 0.02: turns take it to level ${v.level_with_rotations}, a printed piece can be turned out`, 'bad']],
  ];
  if (v.pieces < 2) {
    // One piece is a shape, not a puzzle: say what to do next rather than "dead lock".
    rows.splice(1, 4, ['next', ['one piece so far: design it (2) or give voxels to other pieces (3)']]);
  }
  showRows(rows);
  $('run-modify').disabled = v.pieces < 2 || !v.disassemblable;
  $('run-modify').title = v.disassemblable ? 'Raise the level of the current puzzle' : 'Modify needs a puzzle that comes fully apart';
  $('stl-piece').replaceChildren(...Array.from({ length: v.pieces }, (_, i) => new Option(`piece ${i + 1}`, String(i + 1))));
  for (const a of document.querySelectorAll('#downloads a')) a.classList.remove('off');
  $('mesh-row').hidden = !v.from_mesh;
  $('smooth-link').hidden = !v.from_mesh;
  $('viewer').src = `/view?v=${page.verdicts}`;
  document.body.dataset.verdicts = String(page.verdicts);
}

/// Makes `v` the editor's grid too (a file opened, a design finished), in the verdict's colours.
function adopt(v) {
  editor.load({ dims: v.dims, labels: v.labels }, { colours: v.colours });
  $('w').value = v.dims[0]; $('h').value = v.dims[1]; $('d').value = v.dims[2];
  showVerdict(v);
}

// After every edit: the server's verdict, or its refusal and the edit taken back.
let pending = Promise.resolve();
function edited(grid) {
  if (!grid.labels.some((l) => l > 0)) {
    showRows([['puzzle', ['draw some voxels: pick a layer, then click or drag over the cells']]]);
    return pending;
  }
  pending = pending.then(async () => {
    const r = await post('/api/verdict', { dims: grid.dims, labels: Array.from(grid.labels), name: page.verdict?.name });
    if (r.status === 200) {
      say(null);
      editor.setColours(r.body.colours);
      showVerdict(r.body);
    } else if (r.status === 422) {
      editor.restore();
      say(`Edit refused: ${r.body.error}`);
    } else {
      say(r.body.error);
    }
  });
  return pending;
}

const editor = createEditor({ onChange: edited });
const jobs = createJobs({
  onDone: (d) => { say(null); adopt(d.verdict); },
  onError: (e) => say(e),
});

function newGrid(fill) {
  const dims = ['w', 'h', 'd'].map((id) => Math.max(1, Math.min(64, Number($(id).value) || 1)));
  editor.load({ dims, labels: new Uint8Array(dims[0] * dims[1] * dims[2]).fill(fill ? 1 : 0) }, { colours: [] });
  edited(editor.grid());
}
$('new-grid').onclick = () => newGrid(false);
$('fill-all').onclick = () => newGrid(true);

$('run-design').onclick = () => {
  const g = editor.grid();
  const hunt = $('hunt').checked;
  jobs.start('/api/design', {
    shape: { dims: g.dims, labels: Array.from(g.labels), name: page.verdict?.name ?? 'puzzle' },
    pieces: Number($('k').value), level: hunt ? null : Number($('target').value),
    unique: $('unique').checked, rotation_safe: $('rotation-safe').checked,
    seed: Number($('seed').value) || 0, seconds: Number($('seconds').value),
    graph: hunt ? null : ($('graph').value || null),
  }, 'Design');
};
$('run-modify').onclick = () => jobs.start('/api/design', {
  modify: true, level: $('hunt').checked ? null : Number($('target').value),
  unique: $('unique').checked, rotation_safe: $('rotation-safe').checked,
  seed: Number($('seed').value) || 0, seconds: Number($('seconds').value),
  graph: $('hunt').checked ? null : ($('graph').value || null),
}, 'Modify');
$('hunt').addEventListener('change', (e) => {
  $('target').disabled = e.target.checked;
  // A graph goal keeps the level at the target: a hunt has none.
  $('graph').disabled = e.target.checked;
});

// Files: the picker or a drop; the server reads them with the CLI's readers.
async function upload(file) {
  if (file.size > page.limits.max_upload) { say(`${file.name} is ${file.size} bytes; the studio takes at most ${page.limits.max_upload}`); return; }
  say(`Opening ${file.name}…`, 'info');
  const query = `name=${encodeURIComponent(file.name)}&resolution=${Number($('resolution').value) || 8}`;
  const r = await api(`/api/open?${query}`, { method: 'POST', headers: { 'Content-Type': 'application/octet-stream' }, body: file });
  if (r.status !== 200) { say(r.body.error); return; }
  say(null);
  adopt(r.body);
}
$('file').addEventListener('change', (e) => { if (e.target.files[0]) upload(e.target.files[0]); e.target.value = ''; });
const drop = $('drop');
drop.addEventListener('dragover', (e) => { e.preventDefault(); drop.classList.add('over'); });
drop.addEventListener('dragleave', () => drop.classList.remove('over'));
drop.addEventListener('drop', (e) => { e.preventDefault(); drop.classList.remove('over'); if (e.dataTransfer.files[0]) upload(e.dataTransfer.files[0]); });
$('revoxelize').onclick = async () => {
  const r = await post('/api/voxelize', { resolution: Number($('resolution').value) });
  if (r.status !== 200) { say(r.body.error); return; }
  adopt(r.body);
};
$('optimize').onclick = () => jobs.start('/api/voxelize', { resolution: Number($('resolution').value), optimize: true }, 'Optimise');

// Downloads of the current puzzle, with the gap and voxel size of the page. Fetched rather than
// followed, so a refusal (a gap out of range) or a failed mechanical check shows here, beside the
// links, instead of arriving as a file.
/// The file name a `Content-Disposition` offers: its UTF-8 `filename*` (RFC 5987), else the
/// ASCII `filename`.
function savedName(disposition) {
  const extended = /filename\*=UTF-8''([^;\s]+)/i.exec(disposition)?.[1];
  if (extended) {
    try { return decodeURIComponent(extended); } catch { /* fall back to the ASCII name */ }
  }
  return /filename="([^"]+)"/.exec(disposition)?.[1];
}

async function download(a) {
  const note = $('download-note');
  const q = new URLSearchParams({ gap: $('gap').value, voxel_mm: $('voxel-mm').value });
  if (a.dataset.kind === 'stl') q.set('piece', $('stl-piece').value || '1');
  note.className = 'help';
  note.textContent = a.dataset.kind === 'smooth3mf' ? 'cutting the smooth pieces…' : 'preparing…';
  const r = await fetch(`/api/export/${a.dataset.kind}?${q}`);
  if (!r.ok) {
    const body = await r.json().catch(() => ({ error: r.statusText }));
    note.className = 'error';
    note.textContent = body.error;
    return;
  }
  const name = savedName(r.headers.get('content-disposition') ?? '') ?? a.textContent;
  const url = URL.createObjectURL(await r.blob());
  const save = document.createElement('a');
  save.href = url; save.download = name;
  document.body.append(save); save.click(); save.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10000);
  const check = r.headers.get('x-mechanical-check');
  if (check === 'ok') { note.className = 'good'; note.textContent = `${name}: every smooth piece is one solid, fills its voxels and stays inside its cells`; }
  else if (check) { note.className = 'error'; note.textContent = `${name} saved, but the printed pieces may not move as designed: ${check}`; }
  else { note.className = 'help'; note.textContent = `${name} saved`; }
}
for (const a of document.querySelectorAll('#downloads a')) {
  a.classList.add('off');
  a.href = '#';
  a.addEventListener('click', (e) => { e.preventDefault(); if (!a.classList.contains('off')) download(a); });
}

const start = (await api('/api/state')).body;
page.limits = start.limits;
if (start.verdict) adopt(start.verdict); else newGrid(false);
window.studio = {
  editor, jobs, page, edited, upload,
  get verdict() { return page.verdict; },
  ready: true,
};
document.body.dataset.ready = 'true';
