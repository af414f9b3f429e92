// The Interlock viewer page: the puzzle in 3D (three.js), the disassembly plan as a timeline,
// the kernel graph (SVG), and a play mode whose every move the server checks with the solver.
// Data comes from the JSON API described in crates/viewer/src/server.rs. Units are grid cells;
// z is up. `window.interlock` exposes the state for the browser tests.

import * as THREE from './vendor/three-bundle.min.js';

const $ = (id) => document.getElementById(id);
const api = async (path, init) => {
  const r = await fetch(path, init);
  return { status: r.status, body: await r.json() };
};

const [puzzle, plan, graph] = await Promise.all(
  ['/api/puzzle', '/api/plan', '/api/graph'].map(async (p) => (await api(p)).body));
const K = puzzle.pieces.length;
const dims = puzzle.dims;
const centre = new THREE.Vector3(dims[0] / 2, dims[1] / 2, dims[2] / 2);
const size = Math.max(...dims);

// ---------------------------------------------------------------- scene
const canvas = $('view');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xfafaf7);
const camera = new THREE.PerspectiveCamera(35, 1, 0.1, 1000);
camera.up.set(0, 0, 1);
camera.position.copy(centre).add(new THREE.Vector3(1.6, -2.2, 1.4).multiplyScalar(size));
const controls = new THREE.OrbitControls(camera, canvas);
controls.target.copy(centre);
controls.enableDamping = true;
scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8a80, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(0.6, -1, 1.4).multiplyScalar(size * 3);
scene.add(sun);

/// Exposed faces of a piece's cells as one geometry, and the outlines of those faces.
function voxelGeometry(cells) {
  const key = (c) => c.join(',');
  const own = new Set(cells.map(key));
  const pos = [], nor = [], lines = [];
  const faces = [
    [[1, 0, 0], [[1, 0, 0], [1, 1, 0], [1, 1, 1], [1, 0, 1]]],
    [[-1, 0, 0], [[0, 0, 0], [0, 0, 1], [0, 1, 1], [0, 1, 0]]],
    [[0, 1, 0], [[0, 1, 0], [0, 1, 1], [1, 1, 1], [1, 1, 0]]],
    [[0, -1, 0], [[0, 0, 0], [1, 0, 0], [1, 0, 1], [0, 0, 1]]],
    [[0, 0, 1], [[0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]]],
    [[0, 0, -1], [[0, 0, 0], [0, 1, 0], [1, 1, 0], [1, 0, 0]]],
  ];
  for (const c of cells) {
    for (const [n, quad] of faces) {
      if (own.has(key([c[0] + n[0], c[1] + n[1], c[2] + n[2]]))) continue;
      const v = quad.map((q) => [c[0] + q[0], c[1] + q[1], c[2] + q[2]]);
      for (const i of [0, 1, 2, 0, 2, 3]) { pos.push(...v[i]); nor.push(...n); }
      for (let i = 0; i < 4; i++) lines.push(...v[i], ...v[(i + 1) % 4]);
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
  g.setAttribute('normal', new THREE.Float32BufferAttribute(nor, 3));
  const l = new THREE.BufferGeometry();
  l.setAttribute('position', new THREE.Float32BufferAttribute(lines, 3));
  return [g, l];
}

const pieces = puzzle.pieces.map((p) => {
  const group = new THREE.Group();
  const [g, l] = voxelGeometry(p.cells);
  const material = new THREE.MeshStandardMaterial({
    color: p.colour, roughness: 0.65, metalness: 0.0, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
  });
  const voxels = new THREE.Mesh(g, material);
  voxels.userData.piece = p.index;
  const outline = new THREE.LineSegments(l, new THREE.LineBasicMaterial({ color: 0x222222, transparent: true, opacity: 0.35 }));
  const voxelPart = new THREE.Group();
  voxelPart.add(voxels, outline);
  group.add(voxelPart);
  scene.add(group);
  const n = p.cells.length;
  const c = p.cells.reduce((a, v) => [a[0] + v[0] + 0.5, a[1] + v[1] + 0.5, a[2] + v[2] + 0.5], [0, 0, 0]).map((x) => x / n);
  const away = new THREE.Vector3(...c).sub(centre);
  if (away.length() < 1e-6) away.set(...[[1, 0, 0], [0, 1, 0], [0, 0, 1]][p.index % 3]);
  away.normalize();
  return {
    index: p.index, group, voxelPart, voxels, material, smoothPart: null, away,
    shown: [0, 0, 0], from: [0, 0, 0], to: [0, 0, 0], present: true, visible: true,
  };
});

// ---------------------------------------------------------------- positions and animation
let explode = 0;
let animStart = 0;
const ANIM_MS = 380;
/// Moves every piece to `offsets` (null = taken away), animated.
function showOffsets(offsets, { instant = false } = {}) {
  for (const p of pieces) {
    const o = offsets[p.index];
    p.from = p.shown.slice();
    p.present = o !== null && o !== undefined;
    if (p.present) p.to = o.slice();
  }
  animStart = instant ? -Infinity : performance.now();
}
function place(now) {
  const t = Math.min(1, (now - animStart) / ANIM_MS);
  const e = t < 0.5 ? 2 * t * t : 1 - (-2 * t + 2) ** 2 / 2;
  for (const p of pieces) {
    p.shown = p.from.map((f, a) => f + (p.to[a] - f) * e);
    const push = p.away.clone().multiplyScalar(explode * size * 0.9);
    p.group.position.set(p.shown[0] + push.x, p.shown[1] + push.y, p.shown[2] + push.z);
    p.group.visible = p.visible && (p.present || t < 1);
  }
}
function highlight(list) {
  for (const p of pieces) p.material.emissive.setHex(list.includes(p.index) ? 0x333300 : 0x000000);
}

function resize() {
  const w = canvas.clientWidth, h = canvas.clientHeight;
  if (canvas.width !== Math.floor(w * renderer.getPixelRatio()) || canvas.height !== Math.floor(h * renderer.getPixelRatio())) {
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
  }
}
function frame(now) {
  resize();
  place(now);
  controls.update();
  renderer.render(scene, camera);
  tickPlayClock();
  requestAnimationFrame(frame);
}

// ---------------------------------------------------------------- header and piece list
const stats = [
  ['level', puzzle.level ?? 'none (not interlocking or no removal)'],
  ['pieces', `${K} (${puzzle.pieces.map((p) => p.size).join(', ')} voxels)`],
  ['grid', `${dims.join(' × ')}`],
  ['kernel graph', `${puzzle.kernel.nodes} nodes, ${puzzle.kernel.edges} edges, ${puzzle.kernel.targets} targets`],
  ['complete graph', puzzle.complete ? `${puzzle.complete.nodes} nodes, ${puzzle.complete.edges} edges` : '—'],
];
$('name').textContent = puzzle.name;
$('stats').innerHTML = stats.map(([k, v]) => `<dt>${k}</dt><dd>${v}</dd>`).join('');

let isolated = null;
const tbody = $('pieces').querySelector('tbody');
for (const p of puzzle.pieces) {
  const tr = document.createElement('tr');
  tr.dataset.piece = p.index;
  tr.innerHTML = `<td><input type="checkbox" checked aria-label="show piece ${p.index + 1}"></td>
    <td><span class="swatch" style="background:${p.colour}"></span> piece ${p.index + 1}</td>
    <td>${p.size} voxels</td><td><button class="small">isolate</button></td>`;
  tr.querySelector('input').addEventListener('change', (e) => { pieces[p.index].visible = e.target.checked; });
  tr.querySelector('button').addEventListener('click', () => isolate(isolated === p.index ? null : p.index));
  tbody.append(tr);
}
function isolate(which) {
  isolated = which;
  pieces.forEach((p, i) => {
    p.visible = which === null || which === i;
    tbody.children[i].querySelector('input').checked = p.visible;
  });
  $('show-all').checked = which === null;
}
$('show-all').addEventListener('change', (e) => {
  pieces.forEach((p, i) => { p.visible = e.target.checked; tbody.children[i].querySelector('input').checked = e.target.checked; });
  isolated = null;
});
$('explode').addEventListener('input', (e) => { explode = Number(e.target.value); });

if (puzzle.smooth) {
  const smooth = (await api('/api/smooth')).body;
  smooth.pieces.forEach((m, i) => {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(m.positions, 3));
    g.setIndex(m.triangles);
    g.computeVertexNormals();
    const mesh = new THREE.Mesh(g, pieces[i].material);
    mesh.userData.piece = i;
    mesh.visible = false;
    pieces[i].smoothPart = mesh;
    pieces[i].group.add(mesh);
  });
  $('smooth').disabled = false;
  $('smooth').addEventListener('change', (e) => {
    for (const p of pieces) { p.smoothPart.visible = e.target.checked; p.voxelPart.visible = !e.target.checked; }
  });
}

// ---------------------------------------------------------------- timeline
const steps = plan.steps;
const home = puzzle.pieces.map(() => [0, 0, 0]);
let step = 0;
let playing = null;
$('scrub').max = steps.length;
function describe(i) {
  if (i === 0) return `assembled · ${steps.length} steps in the plan`;
  const s = steps[i - 1];
  const who = s.pieces.map((p) => p + 1).join(', ');
  const how = s.removed ? `${s.direction}, removed` : `${s.direction} by ${s.distance}`;
  return `step ${i} / ${steps.length}: piece${s.pieces.length > 1 ? 's' : ''} ${who} ${how}`;
}
function stepTo(i, opts) {
  step = Math.max(0, Math.min(steps.length, i));
  showOffsets(step === 0 ? home : steps[step - 1].offsets, opts);
  highlight(step === 0 ? [] : steps[step - 1].pieces);
  $('scrub').value = step;
  $('step-label').textContent = describe(step);
}
function togglePlayback() {
  if (playing) { clearInterval(playing); playing = null; $('playpause').textContent = 'play'; return; }
  if (step >= steps.length) stepTo(0);
  $('playpause').textContent = 'pause';
  playing = setInterval(() => {
    if (step >= steps.length) { togglePlayback(); return; }
    stepTo(step + 1);
  }, 900);
}
$('first').onclick = () => stepTo(0);
$('prev').onclick = () => stepTo(step - 1);
$('next').onclick = () => stepTo(step + 1);
$('last').onclick = () => stepTo(steps.length);
$('playpause').onclick = togglePlayback;
$('scrub').addEventListener('input', (e) => stepTo(Number(e.target.value)));
for (const id of ['first', 'prev', 'playpause', 'next', 'last', 'scrub']) $(id).disabled = steps.length === 0;

// ---------------------------------------------------------------- kernel graph
const SVG = 'http://www.w3.org/2000/svg';
let chosenNode = null;
function drawGraph() {
  const box = $('graph');
  if (graph.too_large) {
    box.textContent = `${graph.nodes} nodes: too many to draw (the page draws up to ${graph.max_nodes})`;
    return;
  }
  const W = 352, H = Math.max(160, Math.min(520, 40 * (1 + Math.max(...graph.nodes.map((n) => n.depth ?? 0)))));
  const r = Math.max(2.5, Math.min(9, W / Math.sqrt(graph.nodes.length) / 4));
  const svg = document.createElementNS(SVG, 'svg');
  svg.setAttribute('viewBox', `0 0 ${W} ${H}`);
  const at = (n) => [n.x * W, n.y * H];
  for (const [a, b, onPath] of graph.edges) {
    const [x1, y1] = at(graph.nodes[a]), [x2, y2] = at(graph.nodes[b]);
    const line = document.createElementNS(SVG, 'line');
    Object.entries({ x1, y1, x2, y2 }).forEach(([k, v]) => line.setAttribute(k, v.toFixed(1)));
    line.dataset.a = a; line.dataset.b = b;
    line.dataset.stroke = onPath ? '#1e96ff' : '#9a9a9a';
    line.dataset.width = onPath ? 2.5 : 1;
    line.setAttribute('stroke', line.dataset.stroke);
    line.setAttribute('stroke-width', line.dataset.width);
    svg.append(line);
  }
  const fill = { root: '#5fc85f', target: '#e05a5a', removed: '#e05a5a', node: '#b8b8b8' };
  for (const n of graph.nodes) {
    const c = document.createElementNS(SVG, 'circle');
    const [x, y] = at(n);
    c.setAttribute('cx', x.toFixed(1)); c.setAttribute('cy', y.toFixed(1)); c.setAttribute('r', r.toFixed(1));
    c.setAttribute('fill', fill[n.kind]); c.setAttribute('stroke', '#333'); c.setAttribute('stroke-width', 0.8);
    c.dataset.id = n.id;
    const title = document.createElementNS(SVG, 'title');
    title.textContent = n.kind === 'removed' ? 'a group removed' : `configuration ${n.id}, depth ${n.depth}`;
    c.append(title);
    c.addEventListener('click', () => chooseNode(n.id));
    svg.append(c);
  }
  box.replaceChildren(svg);
}
/// Shows configuration `id` and marks the path to it from the assembled state.
function chooseNode(id) {
  if (graph.too_large) return;
  let node = graph.nodes[id];
  const removedNode = node.kind === 'removed';
  if (removedNode) node = graph.nodes[node.parent];
  const path = [];
  for (let v = node.id; v !== null && v !== undefined; v = graph.nodes[v].parent) path.push(v);
  path.reverse();
  if (removedNode) path.push(id);
  const onPath = new Set(path.map((v, i) => (i ? `${path[i - 1]}-${v}` : '')));
  for (const line of $('graph').querySelectorAll('line')) {
    const hit = onPath.has(`${line.dataset.a}-${line.dataset.b}`) || onPath.has(`${line.dataset.b}-${line.dataset.a}`);
    line.setAttribute('stroke', hit ? '#f28e2b' : line.dataset.stroke);
    line.setAttribute('stroke-width', hit ? 3 : line.dataset.width);
  }
  markNode(id);
  chosenNode = id;
  showOffsets(node.offsets);
  highlight([]);
  const far = node.to_removal === null ? 'no removal reachable' : `${node.to_removal} move(s) from the first removal`;
  $('graph-label').textContent = `configuration ${node.id}: ${path.length - 1 - (removedNode ? 1 : 0)} move(s) from the assembled state, ${far}`;
  if (play.active) resetPlay(node.offsets, node.id);
}
/// Rings node `id` in the graph (none for null).
function markNode(id) {
  for (const c of $('graph').querySelectorAll('circle')) c.classList.toggle('chosen', Number(c.dataset.id) === id);
}
drawGraph();

// ---------------------------------------------------------------- play mode
const play = { active: false, offsets: home.map((o) => o.slice()), selected: new Set(), record: null, solved: false };
function status() {
  const r = play.record;
  const secs = r ? ((performance.now() - r.t0) / 1000).toFixed(1) : '0.0';
  const dist = play.solved ? 0 : play.toRemoval;
  const far = dist === null || dist === undefined ? 'off the kernel graph' : `${dist} move(s) from the nearest removal`;
  $('play-status').textContent = `${r ? r.moves.filter((m) => m.legal).length : 0} moves · ${secs} s · ${far} · level ${puzzle.level ?? '—'}`;
}
function tickPlayClock() { if (play.active && !play.solved) status(); }
function resetPlay(offsets, node = 0) {
  play.offsets = offsets.map((o) => o.slice());
  play.node = node;
  play.toRemoval = graph.too_large ? puzzle.level : graph.nodes[node]?.to_removal ?? null;
  play.solved = false;
  markNode(node);
  play.record = { puzzle: puzzle.name, level: puzzle.level, started: new Date().toISOString(), t0: performance.now(), moves: [], solved: false };
  $('download').disabled = false;
  $('banner').hidden = true;
  message('', '');
  status();
}
function message(text, kind) {
  $('play-message').textContent = text;
  $('play-message').className = kind;
}
function select(list) {
  play.selected = new Set(list);
  for (const tr of tbody.children) tr.classList.toggle('selected', play.selected.has(Number(tr.dataset.piece)));
  highlight([...play.selected]);
}
/// Asks the server to move the selected pieces; resolves to the server's reply.
async function move(direction, distance = Number($('distance').value) || 1) {
  if (!play.active) return null;
  if (play.solved) { message('solved: start again to play once more', 'good'); return null; }
  const pieces = [...play.selected].sort((a, b) => a - b);
  const request = { offsets: play.offsets, pieces, direction, distance };
  const reply = await api('/api/move', { method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify(request) });
  const t = (performance.now() - play.record.t0) / 1000;
  const entry = { t: Number(t.toFixed(3)), pieces: pieces.map((p) => p + 1), direction, distance, legal: reply.status === 200 };
  if (reply.status === 200) {
    const b = reply.body;
    if (b.outcome === 'removed') {
      play.solved = true;
      play.record.solved = true;
      play.record.seconds = entry.t;
      const off = play.offsets.map((o) => o.slice());
      const u = { '+x': [1, 0, 0], '-x': [-1, 0, 0], '+y': [0, 1, 0], '-y': [0, -1, 0], '+z': [0, 0, 1], '-z': [0, 0, -1] }[b.directions[0]];
      // The group that left may be the complement of the one asked for.
      for (const p of b.removed) off[p] = off[p].map((v, a) => v + u[a] * size * 1.2);
      showOffsets(off);
      entry.removed = b.removed.map((p) => p + 1);
      play.record.moves.push(entry);
      const n = play.record.moves.filter((m) => m.legal).length;
      $('banner').textContent = `Solved: piece${b.removed.length > 1 ? 's' : ''} ${entry.removed.join(', ')} out in ${n} moves (level ${puzzle.level}), ${entry.t.toFixed(1)} s`;
      $('banner').hidden = false;
      message('solved!', 'good');
    } else {
      play.offsets = b.offsets;
      play.node = b.node;
      play.toRemoval = b.to_removal;
      markNode(b.node);
      entry.to_removal = b.to_removal;
      play.record.moves.push(entry);
      showOffsets(b.offsets);
      message(`moved ${direction} by ${distance}`, 'good');
    }
  } else {
    entry.reason = reply.body.error;
    play.record.moves.push(entry);
    message(reply.body.error, 'bad');
  }
  status();
  return reply;
}
$('play-toggle').addEventListener('click', () => {
  play.active = !play.active;
  document.body.classList.toggle('playing', play.active);
  $('play-panel').hidden = !play.active;
  $('play-toggle').textContent = play.active ? 'Stop playing' : 'Start playing';
  $('timeline').querySelectorAll('button, input').forEach((b) => { b.disabled = play.active || steps.length === 0; });
  if (play.active) {
    if (playing) togglePlayback();
    stepTo(0, { instant: false });
    resetPlay(home);
    select([]);
  } else {
    select([]);
    stepTo(step);
  }
});
for (const b of $('moves').querySelectorAll('button')) b.addEventListener('click', () => move(b.dataset.dir));
$('download').addEventListener('click', () => {
  // t0 is the page's clock, meaningless in the file.
  const record = Object.fromEntries(Object.entries(play.record).filter(([k]) => k !== 't0'));
  const blob = new Blob([JSON.stringify(record, null, 2)], { type: 'application/json' });
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = `${puzzle.name}-attempt.json`;
  a.click();
  URL.revokeObjectURL(a.href);
});
tbody.addEventListener('click', (e) => {
  if (!play.active || e.target.closest('input, button')) return;
  const tr = e.target.closest('tr');
  if (tr) toggleSelected(Number(tr.dataset.piece));
});
function toggleSelected(p) {
  const s = new Set(play.selected);
  if (s.has(p)) s.delete(p); else s.add(p);
  select([...s]);
}
// In play mode a click on a piece selects it; a drag that starts on a selected piece moves the
// selection along the axis whose screen direction best matches the drag, by as many cells as the
// drag covers (orbiting is paused meanwhile).
const ray = new THREE.Raycaster();
let down = null;
let drag = null;
/// The pieces under the pointer, nearest first.
function piecesAt(e) {
  const rect = canvas.getBoundingClientRect();
  ray.setFromCamera(new THREE.Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1, -((e.clientY - rect.top) / rect.height) * 2 + 1), camera);
  const targets = pieces.filter((p) => p.group.visible).flatMap((p) => [p.voxels, p.smoothPart].filter((m) => m && m.visible));
  return ray.intersectObjects(targets, false).map((h) => h.object.userData.piece);
}
/// Where piece `p`'s centre is on the page, and the page vector of one cell along x, y and z.
function screenAxes(p) {
  const rect = canvas.getBoundingClientRect();
  const cells = puzzle.pieces[p].cells;
  const c = cells.reduce((a, v) => a.add(new THREE.Vector3(v[0] + 0.5, v[1] + 0.5, v[2] + 0.5)), new THREE.Vector3())
    .multiplyScalar(1 / cells.length).add(pieces[p].group.position);
  const page = (v) => {
    const q = v.clone().project(camera);
    return [rect.left + ((q.x + 1) / 2) * rect.width, rect.top + ((1 - q.y) / 2) * rect.height];
  };
  const o = page(c);
  const axes = [0, 1, 2].map((a) => {
    const e = c.clone();
    e.setComponent(a, e.getComponent(a) + 1);
    const s = page(e);
    return [s[0] - o[0], s[1] - o[1]];
  });
  return { centre: o, axes };
}
canvas.addEventListener('pointerdown', (e) => {
  down = [e.clientX, e.clientY];
  if (!play.active || play.solved) return;
  const grabbed = piecesAt(e).find((p) => play.selected.has(p));
  if (grabbed !== undefined) {
    drag = { start: down, axes: screenAxes(grabbed).axes };
    controls.enabled = false;
  }
}, { capture: true });
canvas.addEventListener('pointerup', (e) => {
  controls.enabled = true;
  const moved = down ? Math.hypot(e.clientX - down[0], e.clientY - down[1]) : 0;
  if (drag && moved > 4) {
    const d = [e.clientX - drag.start[0], e.clientY - drag.start[1]];
    let best = { a: 0, k: 0, score: -1 };
    drag.axes.forEach((s, a) => {
      const len2 = s[0] * s[0] + s[1] * s[1];
      if (len2 < 1e-6) return;
      const along = d[0] * s[0] + d[1] * s[1];
      const score = Math.abs(along) / Math.sqrt(len2);
      if (score > best.score) best = { a, k: Math.round(along / len2), score };
    });
    drag = null;
    if (best.k !== 0) move(`${best.k > 0 ? '+' : '-'}${'xyz'[best.a]}`, Math.abs(best.k));
    return;
  }
  drag = null;
  if (!play.active || !down || moved > 4) return;
  const hit = piecesAt(e)[0];
  if (hit !== undefined) toggleSelected(hit);
});
window.addEventListener('keydown', (e) => {
  if (e.target.tagName === 'INPUT' && e.target.type === 'number') return;
  if (play.active) {
    const dir = { ArrowRight: '+x', ArrowLeft: '-x', ArrowUp: '+y', ArrowDown: '-y', PageUp: '+z', PageDown: '-z' }[e.key];
    if (dir) { e.preventDefault(); move(dir); }
    return;
  }
  const act = { ArrowRight: () => stepTo(step + 1), ArrowLeft: () => stepTo(step - 1), Home: () => stepTo(0), End: () => stepTo(steps.length), ' ': togglePlayback }[e.key];
  if (act && steps.length) { e.preventDefault(); act(); }
});

stepTo(0, { instant: true });
requestAnimationFrame(frame);
window.interlock = {
  get step() { return step; }, steps: steps.length, stepTo, chooseNode, select, move, screenAxes,
  get chosenNode() { return chosenNode; }, get play() { return play; }, ready: true,
};
document.body.dataset.ready = 'true';
