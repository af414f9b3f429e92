// The puzzle in 3D (three.js): one group per piece, voxel faces with outlines (and smooth
// meshes when the folder has them), moved to the offsets of a configuration (or, in a plan with
// turns, to each piece's pose, a turn animated about its line) with a short animation. Units are
// grid cells; z is up.

import * as THREE from '../vendor/three-bundle.min.js';

const ANIM_MS = 380;
/// A quarter turn takes longer, so that the eye can follow it.
const TURN_MS = 900;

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

/// The 3D view of `puzzle` on `canvas`.
export function createView(puzzle, canvas) {
  const dims = puzzle.dims;
  const centre = new THREE.Vector3(dims[0] / 2, dims[1] / 2, dims[2] / 2);
  const size = Math.max(...dims);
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
      shownQ: new THREE.Quaternion(), fromQ: new THREE.Quaternion(), toQ: new THREE.Quaternion(), turning: null,
    };
  });

  const motion = { explode: 0, start: 0, length: ANIM_MS };
  /// Moves every piece to `offsets` (null = taken away), animated.
  function showOffsets(offsets, { instant = false } = {}) {
    showPoses(offsets.map((o) => (o == null ? null : { matrix: [1, 0, 0, 0, 1, 0, 0, 0, 1], translation: o })), null, { instant });
  }
  /// Moves every piece to its pose (`{matrix, translation}`: a point x goes to M x + t; null =
  /// taken away), animated: the pieces of `turn` (a plan step with its 1-based `pieces`, `axis`,
  /// `angle` and `through`) turn about its line, the others slide.
  function showPoses(poses, turn = null, { instant = false } = {}) {
    for (const p of pieces) {
      const o = poses[p.index];
      p.from = p.shown.slice();
      p.fromQ = p.shownQ.clone();
      p.present = o !== null && o !== undefined;
      p.turning = turn && turn.pieces.includes(p.index + 1) ? turn : null;
      if (p.present) {
        const m = o.matrix;
        p.to = o.translation.slice();
        p.toQ = new THREE.Quaternion().setFromRotationMatrix(
          new THREE.Matrix4().set(m[0], m[1], m[2], 0, m[3], m[4], m[5], 0, m[6], m[7], m[8], 0, 0, 0, 0, 1));
      }
    }
    motion.start = instant ? -Infinity : performance.now();
    motion.length = turn ? TURN_MS : ANIM_MS;
  }
  /// The quarter turn `turn` at fraction `e`: its rotation and the point of its line.
  function turnAt(turn, e) {
    const a = 'xyz'.indexOf(turn.axis);
    const axis = new THREE.Vector3().setComponent(a, 1);
    const across = [0, 1, 2].filter((k) => k !== a);
    const point = new THREE.Vector3().setComponent(across[0], turn.through[0]).setComponent(across[1], turn.through[1]);
    return [new THREE.Quaternion().setFromAxisAngle(axis, (turn.angle * Math.PI / 180) * e), point];
  }
  function place(now) {
    const t = Math.min(1, (now - motion.start) / motion.length);
    const e = t < 0.5 ? 2 * t * t : 1 - (-2 * t + 2) ** 2 / 2;
    for (const p of pieces) {
      if (p.turning && t < 1) {
        const [q, point] = turnAt(p.turning, e);
        p.shownQ = q.clone().multiply(p.fromQ);
        p.shown = new THREE.Vector3(...p.from).sub(point).applyQuaternion(q).add(point).toArray();
      } else {
        p.shown = p.from.map((f, a) => f + (p.to[a] - f) * e);
        p.shownQ = p.fromQ.clone().slerp(p.toQ, e);
      }
      const push = p.away.clone().multiplyScalar(motion.explode * size * 0.9);
      p.group.quaternion.copy(p.shownQ);
      p.group.position.set(p.shown[0] + push.x, p.shown[1] + push.y, p.shown[2] + push.z);
      p.group.visible = p.visible && (p.present || t < 1);
    }
  }
  /// Lights up the pieces of `list` (0-based).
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
  /// Starts drawing; `each` runs once per frame.
  function run(each) {
    const frame = (now) => {
      resize();
      place(now);
      controls.update();
      renderer.render(scene, camera);
      each();
      requestAnimationFrame(frame);
    };
    requestAnimationFrame(frame);
  }
  /// Adds the smooth meshes (grid units, one per piece), hidden until `showSmooth(true)`.
  function addSmooth(meshes) {
    meshes.forEach((m, i) => {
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
  }
  function showSmooth(on) {
    for (const p of pieces) { p.smoothPart.visible = on; p.voxelPart.visible = !on; }
  }

  const ray = new THREE.Raycaster();
  /// The pieces under the pointer event `e`, nearest first.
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

  return {
    pieces, size, controls, showOffsets, showPoses, highlight, run, addSmooth, showSmooth, piecesAt, screenAxes,
    setExplode(v) { motion.explode = v; },
  };
}
