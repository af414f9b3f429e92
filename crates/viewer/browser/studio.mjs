// Browser tests of `interlock studio` (they share this Node package with the viewer's tests,
// whose page the studio shows in a frame): draw a shape, design K3 at a low level and watch
// its progress, edit by hand and see the verdict change (and a split refused), play moves in
// the viewer frame, download the .puz and the 3MF and check them with the CLI.
//
//   node studio.mjs [path/to/interlock]
//
// SCREENSHOT_DIR keeps a screenshot of each step. Exit 0 when every check passes, 1 otherwise.

import { execFileSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchBrowser, startServer } from './harness.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '../../..');
const binary = process.argv[2] ?? path.join(root, 'target/release/interlock');
const shots = process.env.SCREENSHOT_DIR;
if (shots) mkdirSync(shots, { recursive: true });
const work = mkdtempSync(path.join(os.tmpdir(), 'studio-test-'));

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures += 1;
}

const { server, url } = await startServer(binary, ['studio', '--no-open']);
console.log(`studio at ${url}`);
const browser = await launchBrowser();
const problems = [];
try {
  const page = await browser.newPage({ viewport: { width: 1440, height: 900 }, acceptDownloads: true });
  // Refused edits and rejected moves are 422 answers by design, the refused gap a 400 (logged by
  // Chromium as failed resources); every other console error counts.
  page.on('console', (m) => {
    const url = m.location().url;
    const expected = (/\/api\/(verdict|move|open)(\?|$)/.test(url) && m.text().includes('422'))
      || (/\/api\/export\/smooth3mf\?gap=0\.7/.test(url) && m.text().includes('400'));
    if (m.type() === 'error' && !expected) problems.push(`console: ${m.text()} (${m.location().url})`);
  });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  const shot = async (name) => { if (shots) await page.screenshot({ path: path.join(shots, `studio-${name}.png`), fullPage: true }); };
  const verdicts = () => page.evaluate(() => Number(document.body.dataset.verdicts ?? 0));

  await page.goto(url);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
  check((await page.textContent('#verdict')).includes('draw some voxels'), 'a fresh page asks for voxels');
  await shot('1-empty');

  // 1. Draw a 4×4×4 cube with the box tool: a corner on the bottom layer, the opposite on top.
  await page.check('input[name=tool][value=box]');
  await page.click('#grid rect[data-x="0"][data-y="0"]');
  await page.fill('#layer', '3');
  await page.dispatchEvent('#layer', 'input');
  const before = await verdicts();
  await page.click('#grid rect[data-x="3"][data-y="3"]');
  await page.waitForFunction((n) => Number(document.body.dataset.verdicts) > n, before);
  const shape = await page.evaluate(() => window.studio.verdict);
  check(shape.pieces === 1 && shape.sizes[0] === 64, `the drawn box is one shape of 64 voxels (${shape.sizes})`);
  await page.check('input[name=tool][value=remove]');
  await page.click('#grid rect[data-x="0"][data-y="0"]');
  await page.waitForFunction(() => window.studio.verdict.sizes[0] === 63);
  await page.click('#undo');
  await page.waitForFunction(() => window.studio.verdict.sizes[0] === 64);
  check(true, 'remove and undo reach the server (63, then 64 voxels)');
  await shot('2-shape');

  // 2. Design K = 3, L = 3.
  await page.fill('#k', '3');
  await page.fill('#target', '3');
  await page.check('#rotation-safe');
  await page.click('#run-design');
  await page.waitForFunction(() => window.studio.jobs.state.events.some(([k]) => k === 'done' || k === 'failed'), null, { timeout: 120000 });
  const events = await page.evaluate(() => window.studio.jobs.state.events.map(([k]) => k));
  check(events.includes('progress'), `progress events arrive (${events.join(', ')})`);
  check(events.at(-1) === 'done', 'the job ends with its result');
  await page.waitForFunction(() => window.studio.verdict.pieces === 3);
  const designed = await page.evaluate(() => window.studio.verdict);
  check(designed.level >= 3 && designed.interlocking, `the designed puzzle has level ${designed.level} ≥ 3 and interlocks`);
  check((await page.textContent('dd[data-key=level]')).trim() === String(designed.level), 'the verdict shows the level');
  check(designed.rotations_decided && designed.level_with_rotations >= 3, `rotation-safe: level ${designed.level_with_rotations} with turns`);
  check((await page.textContent('dd[data-key=printed]')).includes('gap 0.02'), 'the verdict says what turns do to the printed puzzle');
  check((await page.textContent('#progress')).includes('level'), `progress says how it ended: ${await page.textContent('#progress')}`);
  await shot('3-designed');

  // 3. Hand edits: one that keeps every piece whole changes the verdict; one that splits a
  // piece is refused with the reason and leaves the puzzle as it was.
  const edits = await page.evaluate(() => {
    const v = window.studio.verdict;
    const [w, h, d] = v.dims;
    const at = (x, y, z) => (x < 0 || y < 0 || z < 0 || x >= w || y >= h || z >= d ? 0 : v.labels[x + w * (y + h * z)]);
    const whole = (labels, piece) => {
      const cells = labels.map((l, i) => (l === piece ? i : -1)).filter((i) => i >= 0);
      if (!cells.length) return false;
      const seen = new Set([cells[0]]);
      const todo = [cells[0]];
      while (todo.length) {
        const i = todo.pop();
        const x = i % w, y = Math.floor(i / w) % h, z = Math.floor(i / (w * h));
        for (const [dx, dy, dz] of [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]]) {
          const [a, b, c] = [x + dx, y + dy, z + dz];
          if (a < 0 || b < 0 || c < 0 || a >= w || b >= h || c >= d) continue;
          const j = a + w * (b + h * c);
          if (labels[j] === piece && !seen.has(j)) { seen.add(j); todo.push(j); }
        }
      }
      return seen.size === cells.length;
    };
    let good = null, bad = null;
    for (let z = 0; z < d; z++) for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) {
      const from = at(x, y, z);
      if (!from) continue;
      for (const [dx, dy, dz] of [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]]) {
        const to = at(x + dx, y + dy, z + dz);
        if (!to || to === from) continue;
        const labels = [...v.labels];
        labels[x + w * (y + h * z)] = to;
        const ok = whole(labels, from);
        if (ok && !good) good = { x, y, z, to };
        if (!ok && !bad) bad = { x, y, z, to };
      }
    }
    return { good, bad };
  });
  await page.check('input[name=tool][value=paint]');
  if (edits.bad) {
    const n = await verdicts();
    await page.selectOption('#paint-piece', String(edits.bad.to));
    await page.evaluate((e) => window.studio.editor.clickCell(e.x, e.y, e.z), edits.bad);
    await page.waitForSelector('#message:not([hidden])');
    const message = await page.textContent('#message');
    check(message.includes('Edit refused') && message.includes('separate parts'), `a splitting edit is refused: ${message}`);
    const labels = await page.evaluate(() => Array.from(window.studio.editor.grid().labels));
    check(JSON.stringify(labels) === JSON.stringify(designed.labels) && (await verdicts()) === n, 'and the puzzle stays as it was');
    await shot('4-refused');
  } else {
    check(false, 'the designed puzzle has a voxel whose edit would split its piece');
  }
  check(edits.good !== null, 'the designed puzzle has an edit that keeps its pieces whole');
  if (edits.good) {
    const n = await verdicts();
    await page.selectOption('#paint-piece', String(edits.good.to));
    await page.evaluate((e) => window.studio.editor.clickCell(e.x, e.y, e.z), edits.good);
    await page.waitForFunction((k) => Number(document.body.dataset.verdicts) > k, n);
    const edited = await page.evaluate(() => window.studio.verdict);
    check(JSON.stringify(edited.sizes) !== JSON.stringify(designed.sizes), `the verdict follows the edit (sizes ${designed.sizes} → ${edited.sizes}, level ${edited.level})`);
    check(await page.isHidden('#message'), 'and no error is shown');
    await shot('5-edited');
  }
  const current = await page.evaluate(() => window.studio.verdict);

  // 4. Play in the viewer frame: follow the plan's first moves.
  const frame = page.frameLocator('#viewer');
  const viewer = page.frames().find((f) => f.url().includes('/view'));
  await viewer.waitForSelector('body[data-ready="true"]', { timeout: 30000 });
  const plan = await viewer.evaluate(async () => (await (await fetch('/api/plan')).json()).steps);
  await frame.locator('#play-toggle').click();
  const moves = Math.min(2, plan.length);
  for (const s of plan.slice(0, moves)) {
    await viewer.evaluate(async (s) => { window.interlock.select(s.pieces.map((p) => p - 1)); await window.interlock.move(s.direction, s.distance ?? 1); }, s);
  }
  const played = await viewer.evaluate(() => window.interlock.play.moves?.length ?? window.interlock.play.count ?? null);
  const status = await frame.locator('#play-status').textContent();
  check(status.startsWith(`${moves} moves`), `${moves} moves are played in the viewer frame (${status}; ${played})`);
  await shot('6-play');

  // 5. Downloads, checked with the CLI: the .puz analyses to the level the page shows, the
  // 3MF holds one closed mesh per piece.
  const save = async (kind) => {
    const [download] = await Promise.all([page.waitForEvent('download'), page.click(`#downloads a[data-kind="${kind}"]`)]);
    const file = path.join(work, download.suggestedFilename());
    await download.saveAs(file);
    return file;
  };
  const puz = await save('puz');
  const analysed = JSON.parse(execFileSync(binary, ['analyze', '--json', puz]).toString().trim().split('\n')[0]);
  check(analysed.level === current.level, `the downloaded .puz analyses to level ${analysed.level} (the page showed ${current.level})`);
  const threemf = await save('3mf');
  const converted = path.join(work, 'from3mf');
  execFileSync(binary, ['voxelize', threemf, '--dims', current.dims.join('x'), '--out', converted]);
  check(true, `the 3MF (${path.basename(threemf)}) reads back with the CLI`);
  const xm = await save('xmpuzzle');
  const back = path.join(work, 'back.puz');
  execFileSync(binary, ['convert', xm, back]);
  const again = JSON.parse(execFileSync(binary, ['analyze', '--json', back]).toString().trim().split('\n')[0]);
  check(again.level === current.level, `the .xmpuzzle converts back to the same level (${again.level})`);
  writeFileSync(path.join(work, 'done'), '');

  // Cancel: a hunt for the highest level stops at once when asked. (Modify is off: the hand
  // edit left a puzzle that does not come fully apart, which the page says.)
  check(await page.isDisabled('#run-modify') === !current.disassemblable, 'Modify is offered only for a puzzle that comes apart');
  await page.check('#hunt');
  await page.fill('#seconds', '120');
  const lastJob = await page.evaluate(() => window.studio.jobs.state.id);
  await page.click('#run-design');
  await page.waitForFunction((id) => { const s = window.studio.jobs.state; return s.id !== id && s.events.length > 0; }, lastJob, { timeout: 30000 });
  const early = await page.evaluate(() => window.studio.jobs.state.events.map(([k, d]) => `${k} ${JSON.stringify(d).slice(0, 120)}`));
  check(await page.isEnabled('#cancel'), `the hunt runs and can be cancelled (${early.slice(-1)})`);
  const t0 = Date.now();
  await page.click('#cancel');
  await page.waitForFunction(() => window.studio.jobs.state.events.some(([k]) => k === 'done' || k === 'failed'), null, { timeout: 30000 });
  check(Date.now() - t0 < 10000, `Cancel stops a 120 s hunt within ${((Date.now() - t0) / 1000).toFixed(1)} s`);
  await shot('7-cancelled');

  // A bad file gets the CLI's message in the page.
  await page.setInputFiles('#file', { name: 'broken.puz', mimeType: 'text/plain', buffer: Buffer.from('2 2 x\n1 1 1 1') });
  await page.waitForSelector('#message:not([hidden]):not(.info)');
  const bad = await page.textContent('#message');
  check(bad.includes('broken.puz') && !bad.includes('upload-'), `a malformed file is refused with a message naming it: ${bad}`);
  await shot('8-bad-file');

  // A file whose name is markup: the page shows the name as text and runs nothing of it (it
  // once went into innerHTML); a name that is not ASCII downloads under that very name.
  const cubeVol = '2 2 2\n1 1 1\n1 1 1 1 1 1 1 1\n';
  const markup = '<img src=x onerror="document.body.dataset.pwned=1">.vol';
  let shown = await page.evaluate(() => window.studio.page.verdicts);
  await page.setInputFiles('#file', { name: markup, mimeType: 'text/plain', buffer: Buffer.from(cubeVol) });
  await page.waitForFunction((n) => window.studio.page.verdicts > n, shown, { timeout: 30000 });
  await page.waitForTimeout(300);
  const puzzleRow = await page.textContent('dd[data-key=puzzle]');
  check(puzzleRow.includes('<img src=x onerror='), `a name of markup shows as text: ${puzzleRow}`);
  check(await page.evaluate(() => document.body.dataset.pwned === undefined && !document.querySelector('#verdict img')), 'and none of it runs or renders');
  const headers = (await page.request.get(url)).headers();
  check(/frame-ancestors 'self'/.test(headers['content-security-policy'] ?? '') && headers['x-frame-options'] === 'SAMEORIGIN',
    `the page refuses framing by other sites (${headers['content-security-policy']})`);
  shown = await page.evaluate(() => window.studio.page.verdicts);
  await page.setInputFiles('#file', { name: 'Kuh-é 日本.vol', mimeType: 'text/plain', buffer: Buffer.from(cubeVol) });
  await page.waitForFunction((n) => window.studio.page.verdicts > n, shown, { timeout: 30000 });
  const unicode = await save('puz');
  check(path.basename(unicode) === 'Kuh-é 日本.puz', `a non-ASCII name downloads as itself (${path.basename(unicode)})`);
  await shot('8b-names');

  // A mesh: voxelised at once, and its smooth pieces download with their mechanical check.
  await page.evaluate(() => { document.getElementById('resolution').value = '5'; });
  const verdictsBefore = await page.evaluate(() => window.studio.page.verdicts);
  await page.setInputFiles('#file', path.join(root, 'data/reference/meshes/Moai.obj.gz'));
  await page.waitForFunction((n) => window.studio.page.verdicts > n, verdictsBefore, { timeout: 60000 });
  check(await page.isVisible('#smooth-link'), 'a shape from a mesh offers its smooth pieces');
  const smooth = await save('smooth3mf');
  await page.waitForFunction(() => !document.getElementById('download-note').textContent.includes('cutting'));
  const note = await page.textContent('#download-note');
  check(/smooth/.test(path.basename(smooth)) && /solid|may not move/.test(note), `the smooth pieces download (${path.basename(smooth)}) and the page gives their check: ${note}`);
  execFileSync(binary, ['voxelize', smooth, '--dims', '3x3x3', '--out', path.join(work, 'fromsmooth')]);
  check(true, 'the smooth 3MF reads back with the CLI');
  await page.fill('#gap', '0.7');
  await page.click('#downloads a[data-kind="smooth3mf"]');
  await page.waitForFunction(() => document.getElementById('download-note').className === 'error');
  const refused = await page.textContent('#download-note');
  check(refused.includes('gap'), `a gap out of range is refused beside the links: ${refused}`);
  await shot('9-smooth');
} catch (e) {
  check(false, `the studio test ran to the end (${e.message})`);
} finally {
  await browser.close();
  server.kill();
}
for (const p of problems) check(false, p);
console.log(failures ? `${failures} studio check(s) failed` : 'all studio checks passed');
process.exit(failures ? 1 : 0);
