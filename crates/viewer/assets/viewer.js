// The Interlock viewer page: the puzzle in 3D (js/scene.js), the disassembly plan as a timeline
// (js/timeline.js), the kernel graph (js/graph.js), and a play mode whose every move the server
// checks with the solver (js/play.js). Data comes from the JSON API described in
// crates/viewer/src/server.rs. `window.interlock` exposes the state for the browser tests.

import { $, api } from './js/api.js';
import { createGraph } from './js/graph.js';
import { createPanel } from './js/panel.js';
import { createPlay } from './js/play.js';
import { createView } from './js/scene.js';
import { createTimeline } from './js/timeline.js';

const [puzzle, plan, graph] = await Promise.all(
  ['/api/puzzle', '/api/plan', '/api/graph'].map(async (p) => (await api(p)).body));
const canvas = $('view');
const view = createView(puzzle, canvas);
const tbody = createPanel(puzzle, view);

if (puzzle.smooth) {
  view.addSmooth((await api('/api/smooth')).body.pieces);
  $('smooth').disabled = false;
  $('smooth').addEventListener('change', (e) => view.showSmooth(e.target.checked));
}

// With `view --rotations`, the timeline steps through the plan with turns instead.
const turns = puzzle.rotation_plan ? (await api('/api/rotation-plan')).body : null;
const steps = turns ? turns.steps : plan.steps;
const home = puzzle.pieces.map(() => [0, 0, 0]);
const timeline = createTimeline(steps, home, view);
// The graph's pick restarts a game from that configuration; `play` exists by the first pick.
let play = null;
const graphView = createGraph(graph, view, (node) => { if (play?.state.active) play.reset(node.offsets, node.id); });
play = createPlay({ puzzle, graph, view, tbody, timeline, graphView, home, canvas });

window.addEventListener('keydown', (e) => {
  if (e.target.tagName === 'INPUT' && e.target.type === 'number') return;
  if (play.key(e)) return;
  const act = {
    ArrowRight: () => timeline.stepTo(timeline.step + 1), ArrowLeft: () => timeline.stepTo(timeline.step - 1),
    Home: () => timeline.stepTo(0), End: () => timeline.stepTo(steps.length), ' ': timeline.togglePlayback,
  }[e.key];
  if (act && steps.length) { e.preventDefault(); act(); }
});

timeline.stepTo(0, { instant: true });
view.run(play.tick);
window.interlock = {
  get step() { return timeline.step; }, steps: steps.length, withTurns: turns !== null, stepTo: timeline.stepTo,
  chooseNode: graphView.choose, pieceQuaternion: (p) => view.pieces[p].group.quaternion.toArray(),
  select: play.select, move: play.move, screenAxes: view.screenAxes,
  get chosenNode() { return graphView.chosen; }, get play() { return play.state; }, ready: true,
};
document.body.dataset.ready = 'true';
