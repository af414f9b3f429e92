// Browser tests of `interlock view`: Playwright (playwright-core) driving Debian's Chromium.
//
//   node test.mjs [path/to/interlock] [puzzle-or-folder]
//
// Defaults: ../../../target/release/interlock and the reference Moai puzzle (it has smooth
// pieces). Set SCREENSHOT_DIR to keep screenshots (never in the repository). Exit 0 when every
// check passes, 1 otherwise.

import { mkdirSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchBrowser, startServer } from './harness.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '../../..');
const binary = process.argv[2] ?? path.join(root, 'target/release/interlock');
const target = process.argv[3] ?? path.resolve(root, 'data/reference/puzzles/fig_13_results_smooth/Moai_8x6x9_K3_L7');
const shots = process.env.SCREENSHOT_DIR;
if (shots) mkdirSync(shots, { recursive: true });

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures += 1;
}

const { server, url } = await startServer(binary, ['view', target, '--no-open']);
console.log(`serving at ${url}`);
const browser = await launchBrowser();
const problems = [];
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 }, acceptDownloads: true });
  // Rejected moves are 422 answers by design, which Chromium logs as failed resources; every
  // other console error counts.
  page.on('console', (m) => {
    const rejectedMove = m.location().url.endsWith('/api/move') && m.text().includes('422');
    if (m.type() === 'error' && !rejectedMove) problems.push(`console: ${m.text()} (${m.location().url})`);
  });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()}`));
  await page.goto(url);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
  await page.waitForTimeout(500);

  // The canvas as pixels, and how much of it is not background.
  const pixels = () => page.evaluate(() => {
    const c = document.getElementById('view');
    const off = document.createElement('canvas');
    off.width = 200; off.height = Math.round(200 * c.height / c.width);
    const g = off.getContext('2d');
    g.drawImage(c, 0, 0, off.width, off.height);
    const d = g.getImageData(0, 0, off.width, off.height).data;
    let painted = 0; const colours = new Set();
    for (let i = 0; i < d.length; i += 4) {
      if (Math.abs(d[i] - 250) + Math.abs(d[i + 1] - 250) + Math.abs(d[i + 2] - 247) > 30) painted += 1;
      colours.add((d[i] >> 4) << 8 | (d[i + 1] >> 4) << 4 | d[i + 2] >> 4);
    }
    return { painted: painted / (d.length / 4), colours: colours.size, data: c.toDataURL() };
  });
  const shot = async (name) => { if (shots) await page.screenshot({ path: path.join(shots, `${name}.png`) }); };

  const first = await pixels();
  check(first.painted > 0.03 && first.colours > 8, `the canvas shows the puzzle (${(first.painted * 100).toFixed(1)}% painted, ${first.colours} colours)`);
  await shot('assembled');

  const steps = await page.evaluate(() => window.interlock.steps);
  check(steps > 0, `the plan has steps (${steps})`);
  await page.click('#next');
  await page.waitForTimeout(700);
  const second = await pixels();
  check(second.data !== first.data, 'stepping forward changes the picture');
  check((await page.textContent('#step-label')).startsWith('step 1 /'), 'the step label follows');
  // Plan steps number pieces from 1, as `analyze --json` does, and the label shows them as they come.
  const plan = await (await page.request.get(`${url}api/plan`)).json();
  const firstPieces = plan.steps[0].pieces;
  check(firstPieces.every((p) => p >= 1) && (await page.textContent('#step-label')).includes(` ${firstPieces.join(', ')} `),
    `the label names the plan's pieces (${firstPieces})`);
  await page.click('#next');
  await page.waitForTimeout(700);
  await shot('step2');
  await page.click('#prev');
  await page.click('#prev');
  await page.waitForTimeout(700);
  check((await pixels()).data === first.data, 'stepping back twice shows the assembled puzzle again');

  // The graph: click the deepest configuration on the shortest path.
  const graph = await (await page.request.get(`${url}api/graph`)).json();
  const pathIds = graph.shortest_path;
  const deep = pathIds[pathIds.length - 1];
  await page.click(`#graph circle[data-id="${deep}"]`);
  await page.waitForTimeout(700);
  check((await page.textContent('#graph-label')).includes(`configuration ${deep}:`), 'clicking a graph node names it');
  check((await page.$$('#graph line[stroke="#f28e2b"]')).length === pathIds.length - 1, 'the path to it is marked');
  check((await pixels()).data !== first.data, 'and the 3D view shows that configuration');
  await shot('graph-node');

  // Smooth pieces, when the folder has them.
  if (!(await page.isDisabled('#smooth'))) {
    const before = await pixels();
    await page.check('#smooth');
    await page.waitForTimeout(300);
    check((await pixels()).data !== before.data, 'the smooth pieces replace the voxels');
    await shot('smooth');
    await page.uncheck('#smooth');
  }

  // Play mode: one illegal and one legal move through the buttons, then the rest of the way.
  await page.click('#play-toggle');
  await page.waitForTimeout(700);
  const nodes = graph.nodes;
  const diff = (a, b) => {
    const moved = a.map((o, i) => i).filter((i) => a[i].some((v, k) => v !== b[i][k]));
    const axis = [0, 1, 2].find((k) => b[moved[0]][k] !== a[moved[0]][k]);
    const delta = b[moved[0]][axis] - a[moved[0]][axis];
    return { pieces: moved, direction: `${delta > 0 ? '+' : '-'}${'xyz'[axis]}`, distance: Math.abs(delta) };
  };
  const rootMoves = graph.edges.filter(([a, b]) => a === 0 || b === 0).map(([a, b]) => diff(nodes[0].offsets, nodes[a === 0 ? b : a].offsets));
  const K = nodes[0].offsets.length;
  let illegal = null;
  for (let p = 0; p < K - 1 && !illegal; p++) {
    for (const d of ['+x', '-x', '+y', '-y', '+z', '-z']) {
      if (!rootMoves.some((m) => m.pieces.length === 1 && m.pieces[0] === p && m.direction === d)) { illegal = { p, d }; break; }
    }
  }
  const selectRows = async (list) => {
    for (const p of list) await page.click(`#pieces tr[data-piece="${p}"] td:nth-child(3)`);
  };
  await selectRows([illegal.p]);
  await page.click(`#moves button[data-dir="${illegal.d}"]`);
  await page.waitForFunction(() => document.getElementById('play-message').className === 'bad');
  check(true, `an illegal move is rejected: ${await page.textContent('#play-message')}`);
  check((await page.textContent('#play-status')).startsWith('0 moves'), 'and not counted');
  await selectRows([illegal.p]); // deselect

  const target = pathIds[1];
  const legal = diff(nodes[0].offsets, nodes[target].offsets);
  await selectRows(legal.pieces);
  await page.fill('#distance', String(legal.distance));
  await page.click(`#moves button[data-dir="${legal.direction}"]`);
  await page.waitForFunction(() => document.getElementById('play-message').className === 'good');
  const status = await page.textContent('#play-status');
  check(status.startsWith('1 moves'), `a legal move is accepted and counted (${status})`);
  check(status.includes(`${nodes[target].to_removal} move(s) from the nearest removal`), 'the distance to the nearest removal is shown');
  await page.waitForTimeout(600);
  await shot('play-move');

  // Follow the shortest path to its end and take the group out.
  for (let i = 2; i < pathIds.length; i++) {
    const m = diff(nodes[pathIds[i - 1]].offsets, nodes[pathIds[i]].offsets);
    await page.evaluate(async (m) => { window.interlock.select(m.pieces); await window.interlock.move(m.direction, m.distance); }, m);
  }
  const removal = await page.evaluate(async () => {
    const play = window.interlock.play;
    const K = play.offsets.length;
    // Every group of pieces (the removed one may be several, or contain the last piece).
    for (let mask = 1; mask < (1 << K) - 1; mask++) {
      const group = [...Array(K).keys()].filter((i) => mask & (1 << i));
      for (const d of ['+x', '-x', '+y', '-y', '+z', '-z']) {
        const r = await fetch('/api/move', { method: 'POST', headers: { 'content-type': 'application/json' }, body: JSON.stringify({ offsets: play.offsets, pieces: group, direction: d, distance: 1 }) });
        if (r.status === 200 && (await r.json()).outcome === 'removed') return { group, d };
      }
    }
    return null;
  });
  check(removal !== null, 'a piece can be taken out at the end of the shortest path');
  if (removal) {
    await page.evaluate(async (m) => { window.interlock.select(m.group); await window.interlock.move(m.d, 1); }, removal);
    await page.waitForSelector('#banner:not([hidden])');
    const banner = await page.textContent('#banner');
    check(banner.includes(`in ${graph.level} moves`), `solving in the fewest moves is announced: ${banner}`);
    await page.waitForTimeout(600);
    await shot('solved');
  }
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#download')]);
  const chunks = [];
  for await (const c of await download.createReadStream()) chunks.push(c);
  const record = JSON.parse(Buffer.concat(chunks).toString());
  check(record.solved === true && record.moves.length === graph.level + 1, `the attempt downloads as JSON (${record.moves.length} moves recorded, solved: ${record.solved})`);
  check(record.moves[0].legal === false && typeof record.moves[0].reason === 'string' && record.moves[1].legal === true, 'with the rejected move and its reason');

  // Dragging: play again, select the first move's pieces and drag one along the move's axis.
  await page.click('#play-toggle');
  await page.click('#play-toggle');
  await page.waitForTimeout(700);
  await selectRows(legal.pieces);
  const geo = await page.evaluate((p) => window.interlock.screenAxes(p), legal.pieces[0]);
  const axis = 'xyz'.indexOf(legal.direction[1]);
  const sign = legal.direction[0] === '+' ? 1 : -1;
  const [cx, cy] = geo.centre;
  const to = [cx + sign * legal.distance * geo.axes[axis][0], cy + sign * legal.distance * geo.axes[axis][1]];
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  for (let i = 1; i <= 10; i++) await page.mouse.move(cx + ((to[0] - cx) * i) / 10, cy + ((to[1] - cy) * i) / 10);
  await page.mouse.up();
  await page.waitForFunction(() => document.getElementById('play-message').textContent.startsWith('moved'), null, { timeout: 5000 });
  check((await page.textContent('#play-message')) === `moved ${legal.direction} by ${legal.distance}`, `dragging a piece moves it along the axis (${await page.textContent('#play-message')})`);
  check((await page.textContent('#play-status')).startsWith('1 moves'), 'and counts the move');
  await shot('drag');

  check(problems.length === 0, `no console errors${problems.length ? `: ${problems.join('; ')}` : ''}`);
} catch (e) {
  check(false, `unexpected: ${e.stack ?? e}`);
} finally {
  await browser.close();
  server.kill('SIGINT');
}
// `view --rotations`: the Shelf's plan with turns, the turn animated about its line.
const shelf = path.resolve(root, 'data/reference/puzzles/fig_13_results_voxelized/Shelf_9x9x4_K3_L15');
const turning = await startServer(binary, ['view', shelf, '--rotations', '--no-open']);
const browser2 = await launchBrowser();
try {
  const page = await browser2.newPage({ viewport: { width: 1024, height: 700 } });
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(turning.url);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
  const info = await page.evaluate(() => ({ withTurns: window.interlock.withTurns, steps: window.interlock.steps }));
  check(info.withTurns && info.steps === 11, `the timeline steps through the plan with turns (${info.steps} steps, the level with turns)`);
  await page.evaluate(() => window.interlock.stepTo(9, { instant: true }));
  await page.waitForTimeout(500);
  await page.evaluate(() => window.interlock.stepTo(10));
  check((await page.textContent('#step-label')).includes('turns -90° about x'), `the step says the turn: ${await page.textContent('#step-label')}`);
  // During the animation the piece is turned part of the way, at the end a quarter turn.
  const angle = (q) => 2 * Math.acos(Math.min(1, Math.abs(q[3]))) * 180 / Math.PI;
  const seen = [];
  for (let i = 0; i < 40; i++) {
    seen.push(angle(await page.evaluate(() => window.interlock.pieceQuaternion(0))));
    await page.waitForTimeout(30);
  }
  check(seen.some((a) => a > 10 && a < 80), `mid-animation the piece is turned part of the way (${seen.map((a) => a.toFixed(0)).join(' ')})`);
  await page.waitForTimeout(500);
  const end = await page.evaluate(() => window.interlock.pieceQuaternion(0));
  check(Math.abs(angle(end) - 90) < 0.5 && Math.abs(Math.abs(end[0]) - Math.SQRT1_2) < 1e-3, `then a quarter turn about x (${end.map((x) => x.toFixed(3))})`);
  check(errors.length === 0, `no page errors with turns${errors.length ? `: ${errors.join('; ')}` : ''}`);
} catch (e) {
  check(false, `unexpected with turns: ${e.stack ?? e}`);
} finally {
  await browser2.close();
  turning.server.kill('SIGINT');
}
console.log(failures ? `${failures} browser check(s) failed` : 'all browser checks passed');
process.exit(failures ? 1 : 0);
