// Design, modify and mesh optimisation jobs: start one on the server, follow its events
// (Server-Sent Events from /api/job/events), draw the best level over time, cancel.

import { $, api } from '/assets/js/api.js';

/// Posts JSON with the headers the server's gate wants.
export function post(path, body) {
  return api(path, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body ?? {}) });
}

export function createJobs({ onDone, onError }) {
  const state = { id: null, events: [], source: null, history: [], seconds: 0, running: false };
  const plot = $('plot');

  function drawPlot() {
    const g = plot.getContext('2d');
    const { width: w, height: h } = plot;
    g.clearRect(0, 0, w, h);
    const pts = state.history;
    const tMax = Math.max(1, state.seconds, ...pts.map((p) => p[0]));
    const lMax = Math.max(1, ...pts.map((p) => p[1]));
    g.strokeStyle = '#ccc';
    g.strokeRect(28.5, 4.5, w - 34, h - 22);
    g.fillStyle = '#666';
    g.font = '11px system-ui';
    g.fillText(`${lMax}`, 4, 14);
    g.fillText('0', 14, h - 16);
    g.fillText(`${tMax.toFixed(0)} s`, w - 34, h - 4);
    g.fillText('best level', 34, h - 4);
    if (!pts.length) return;
    const X = (t) => 29 + (t / tMax) * (w - 36), Y = (l) => h - 18 - (l / lMax) * (h - 24);
    g.strokeStyle = '#2a6ee8';
    g.lineWidth = 2;
    g.beginPath();
    g.moveTo(X(0), Y(0));
    let last = 0;
    for (const [t, l] of pts) { g.lineTo(X(t), Y(last)); g.lineTo(X(t), Y(l)); last = l; }
    g.lineTo(X(tMax), Y(last));
    g.stroke();
  }

  function setRunning(running) {
    state.running = running;
    $('cancel').disabled = !running;
    $('run-design').disabled = running;
    $('optimize').disabled = running;
  }

  function follow(id, what) {
    state.source?.close();
    Object.assign(state, { id, events: [], history: [], seconds: 0 });
    setRunning(true);
    drawPlot();
    $('progress').textContent = `${what}: started…`;
    const source = new EventSource(`/api/job/events?id=${id}`);
    state.source = source;
    const on = (kind, f) => source.addEventListener(kind, (e) => { const d = JSON.parse(e.data); state.events.push([kind, d]); f(d); });
    on('progress', (d) => {
      $('progress').textContent = `${what}: ${d.seconds.toFixed(1)} s · ${d.trials} trials · ${d.evaluations} evaluations`
        + ` (${Math.round(d.per_second)}/s) · best level ${d.best_level || '–'}`;
      if (d.best_level && (!state.history.length || state.history.at(-1)[1] < d.best_level)) state.history.push([d.seconds, d.best_level]);
      state.seconds = d.seconds;
      drawPlot();
    });
    on('improved', (d) => { $('progress').dataset.best = d.level; });
    on('stage', (d) => { $('progress').textContent = `${what}: ${d.stage}…`; });
    on('done', (d) => {
      source.close();
      setRunning(false);
      if (d.history) { state.history = d.history; state.seconds = d.seconds ?? state.seconds; drawPlot(); }
      const how = d.level === undefined ? 'done' : `level ${d.level}${d.reached ? ' (target reached)' : d.cancelled ? ' (cancelled; best so far)' : ' (best found in time)'}`;
      $('progress').textContent = `${what}: ${how}${d.seconds ? ` in ${d.seconds.toFixed(1)} s, ${d.evaluations} evaluations` : ''}.`;
      onDone(d);
    });
    on('failed', (d) => { source.close(); setRunning(false); $('progress').textContent = `${what}: stopped.`; onError(d.error); });
  }

  async function start(path, body, what) {
    const r = await post(path, body);
    if (r.status !== 202) { onError(r.body.error); return; }
    follow(r.body.job, what);
  }

  $('cancel').onclick = () => post('/api/job/cancel');
  // Leaving the page closes the stream; the server then cancels the job.
  window.addEventListener('pagehide', () => state.source?.close());
  drawPlot();
  return { state, start };
}
