// The layer editor: one z layer of the grid as SVG cells, with the layer below shown faintly.
// Tools: add, remove, box (two clicks, corners may be on different layers), give to piece (a
// hand edit of a designed puzzle); a mirror switch repeats every edit across the middle of x.
// Every change goes on the undo stack; `onChange(grid)` hears it (the page asks the server
// for a verdict), and `restore` takes back an edit the server refused.

import { $ } from '/assets/js/api.js';

/// Cell size on screen: a small grid drawn large, a large one still fitting the panel.
const cellSize = (w, h) => Math.max(12, Math.min(44, Math.floor(380 / Math.max(w, h))));

export function createEditor({ onChange }) {
  const state = { dims: [4, 4, 4], labels: new Uint8Array(64), layer: 0, undo: [], redo: [], colours: [], corner: null };
  const svg = $('grid');
  const idx = (x, y, z) => x + state.dims[0] * (y + state.dims[1] * z);
  const tool = () => document.querySelector('input[name=tool]:checked').value;
  const pieces = () => state.labels.reduce((m, l) => Math.max(m, l), 0);
  const colour = (l) => (l === 0 ? '#ffffff' : state.colours[l - 1] ?? (pieces() <= 1 ? '#8fa7c9' : '#999'));

  function snapshot() { return { dims: [...state.dims], labels: state.labels.slice() }; }
  function apply(s) { state.dims = [...s.dims]; state.labels = Uint8Array.from(s.labels); state.layer = Math.min(state.layer, s.dims[2] - 1); }

  function draw() {
    const [w, h, d] = state.dims;
    const CELL = cellSize(w, h);
    svg.setAttribute('width', w * CELL + 1);
    svg.setAttribute('height', h * CELL + 1);
    const z = state.layer;
    let out = '';
    for (let y = 0; y < h; y++) {
      for (let x = 0; x < w; x++) {
        const l = state.labels[idx(x, y, z)];
        const below = z > 0 && l === 0 && state.labels[idx(x, y, z - 1)] > 0;
        const corner = state.corner && state.corner[0] === x && state.corner[1] === y && state.corner[2] === z;
        // y grows up the screen, as in the 3D view seen from above.
        out += `<rect x="${x * CELL + 0.5}" y="${(h - 1 - y) * CELL + 0.5}" width="${CELL}" height="${CELL}"`
          + ` data-x="${x}" data-y="${y}" fill="${below ? '#e7e6de' : colour(l)}"`
          + `${corner ? ' class="corner"' : ''}><title>x ${x + 1}, y ${y + 1}, z ${z + 1}: ${l ? `piece ${l}` : 'empty'}</title></rect>`;
      }
    }
    svg.innerHTML = out;
    $('layer').max = d - 1;
    $('layer').value = z;
    $('layer-label').textContent = `${z + 1} / ${d}`;
    $('undo').disabled = state.undo.length === 0;
    $('redo').disabled = state.redo.length === 0;
    const k = pieces();
    const sel = $('paint-piece');
    if (sel.options.length !== k) sel.innerHTML = Array.from({ length: k }, (_, i) => `<option value="${i + 1}">piece ${i + 1}</option>`).join('');
  }

  function commit(before) {
    state.undo.push(before);
    if (state.undo.length > 200) state.undo.shift();
    state.redo = [];
    draw();
    onChange(snapshot());
  }

  /// The label the current tool puts in a cell (null: leave it).
  function labelFor(current) {
    const t = tool();
    if (t === 'remove') return 0;
    if (t === 'paint') return current === 0 ? null : Number($('paint-piece').value || 1);
    // Adding to a designed puzzle gives the voxel to the chosen piece; to a shape, fills it.
    return current > 0 ? null : Math.max(1, pieces() > 1 ? Number($('paint-piece').value || 1) : 1);
  }

  function setCell(x, y, z) {
    const cells = [[x, y, z]];
    if ($('mirror').checked) cells.push([state.dims[0] - 1 - x, y, z]);
    let changed = false;
    for (const [cx, cy, cz] of cells) {
      const i = idx(cx, cy, cz);
      const l = labelFor(state.labels[i]);
      if (l !== null && state.labels[i] !== l) { state.labels[i] = l; changed = true; }
    }
    return changed;
  }

  let stroke = null;
  function cellOf(e) {
    const r = e.target.closest('rect');
    return r ? [Number(r.dataset.x), Number(r.dataset.y), state.layer] : null;
  }
  svg.addEventListener('pointerdown', (e) => {
    const c = cellOf(e);
    if (!c) return;
    e.preventDefault();
    if (tool() === 'box') {
      if (!state.corner) { state.corner = c; draw(); return; }
      const before = snapshot();
      const [a, b] = [state.corner, c];
      state.corner = null;
      const lo = [0, 1, 2].map((k) => Math.min(a[k], b[k])), hi = [0, 1, 2].map((k) => Math.max(a[k], b[k]));
      const remove = e.shiftKey;
      for (let z = lo[2]; z <= hi[2]; z++) for (let y = lo[1]; y <= hi[1]; y++) for (let x = lo[0]; x <= hi[0]; x++) {
        const i = idx(x, y, z);
        state.labels[i] = remove ? 0 : (state.labels[i] || 1);
        if ($('mirror').checked) state.labels[idx(state.dims[0] - 1 - x, y, z)] = state.labels[i];
      }
      commit(before);
      return;
    }
    stroke = { before: snapshot(), changed: setCell(...c) };
    draw();
  });
  svg.addEventListener('pointerover', (e) => {
    if (!stroke || !(e.buttons & 1)) return;
    const c = cellOf(e);
    if (c && setCell(...c)) { stroke.changed = true; draw(); }
  });
  window.addEventListener('pointerup', () => {
    if (stroke?.changed) commit(stroke.before);
    stroke = null;
  });

  function undo() { if (!state.undo.length) return; state.redo.push(snapshot()); apply(state.undo.pop()); draw(); onChange(snapshot()); }
  function redo() { if (!state.redo.length) return; state.undo.push(snapshot()); apply(state.redo.pop()); draw(); onChange(snapshot()); }
  $('undo').onclick = undo;
  $('redo').onclick = redo;
  window.addEventListener('keydown', (e) => {
    if (!(e.ctrlKey || e.metaKey) || e.target.tagName === 'INPUT') return;
    if (e.key === 'z') { e.preventDefault(); undo(); } else if (e.key === 'y') { e.preventDefault(); redo(); }
  });
  $('layer').addEventListener('input', (e) => { state.layer = Number(e.target.value); draw(); });
  const help = {
    add: 'Click or drag over cells to add voxels. The layer below shows faintly.',
    remove: 'Click or drag over cells to empty them.',
    box: 'Click one corner, then the opposite corner (on any layer) to fill the box between; hold Shift on the second click to empty it.',
    paint: 'Click voxels to give them to the chosen piece; the verdict updates after every edit, and an edit that would split a piece is refused.',
  };
  for (const r of document.querySelectorAll('input[name=tool]')) {
    r.addEventListener('change', () => { state.corner = null; $('tool-help').textContent = help[tool()]; draw(); });
  }

  return {
    state,
    draw,
    /// Replaces the grid (a new size, an opened file, a design result); `keepHistory` puts the
    /// old grid on the undo stack.
    load(grid, { keepHistory = true, colours } = {}) {
      if (keepHistory) { state.undo.push(snapshot()); state.redo = []; }
      if (colours) state.colours = colours;
      apply(grid);
      draw();
    },
    /// Takes back the last edit (the server refused it) without a redo entry.
    restore() { if (state.undo.length) { apply(state.undo.pop()); draw(); } },
    setColours(c) { state.colours = c; draw(); },
    grid: snapshot,
    pieces,
    clickCell(x, y, z) {
      state.layer = z;
      draw();
      const r = svg.querySelector(`rect[data-x="${x}"][data-y="${y}"]`);
      r.dispatchEvent(new PointerEvent('pointerdown', { bubbles: true, buttons: 1 }));
      window.dispatchEvent(new PointerEvent('pointerup', { bubbles: true }));
    },
  };
}
