// The disassembly plan (or the plan with turns) as a timeline: step through, scrub, play. Plan steps number pieces from 1,
// as `interlock analyze --json` does.

import { $ } from './api.js';

/// The timeline of `steps` driving `view`; `home` is the assembled state's offsets.
export function createTimeline(steps, home, view) {
  const state = { step: 0, shown: 0, playing: null };
  $('scrub').max = steps.length;
  const describe = (i) => {
    if (i === 0) return `assembled · ${steps.length} steps in the plan`;
    const s = steps[i - 1];
    if (s.text) return `step ${i} / ${steps.length}: ${s.text}`;
    const how = s.removed ? `${s.direction}, removed` : `${s.direction} by ${s.distance}`;
    return `step ${i} / ${steps.length}: piece${s.pieces.length > 1 ? 's' : ''} ${s.pieces.join(', ')} ${how}`;
  };
  // A plan with turns (`view --rotations`) gives poses; a step forward onto a turn animates it.
  const withTurns = steps.length > 0 && steps[0].poses !== undefined;
  function show(i, opts) {
    if (!withTurns) { view.showOffsets(i === 0 ? home : steps[i - 1].offsets, opts); return; }
    const identity = { matrix: [1, 0, 0, 0, 1, 0, 0, 0, 1] };
    const poses = i === 0 ? home.map((o) => ({ ...identity, translation: o })) : steps[i - 1].poses;
    const turn = i === state.shown + 1 && steps[i - 1].kind === 'turn' ? steps[i - 1] : null;
    view.showPoses(poses, turn, opts);
  }
  function stepTo(i, opts) {
    state.step = Math.max(0, Math.min(steps.length, i));
    show(state.step, opts);
    state.shown = state.step;
    view.highlight(state.step === 0 ? [] : steps[state.step - 1].pieces.map((p) => p - 1));
    $('scrub').value = state.step;
    $('step-label').textContent = describe(state.step);
  }
  function togglePlayback() {
    if (state.playing) { clearInterval(state.playing); state.playing = null; $('playpause').textContent = 'play'; return; }
    if (state.step >= steps.length) stepTo(0);
    $('playpause').textContent = 'pause';
    state.playing = setInterval(() => {
      if (state.step >= steps.length) { togglePlayback(); return; }
      stepTo(state.step + 1);
    }, 900);
  }
  $('first').onclick = () => stepTo(0);
  $('prev').onclick = () => stepTo(state.step - 1);
  $('next').onclick = () => stepTo(state.step + 1);
  $('last').onclick = () => stepTo(steps.length);
  $('playpause').onclick = togglePlayback;
  $('scrub').addEventListener('input', (e) => stepTo(Number(e.target.value)));
  for (const id of ['first', 'prev', 'playpause', 'next', 'last', 'scrub']) $(id).disabled = steps.length === 0;
  return {
    get step() { return state.step; },
    get playing() { return state.playing !== null; },
    count: steps.length, stepTo, togglePlayback,
  };
}
