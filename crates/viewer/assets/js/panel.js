// The header (the puzzle's numbers) and the piece list: show, hide and isolate pieces.

import { $ } from './api.js';

/// Fills the header and the piece list of `puzzle` for the pieces of `view`; returns the
/// list's body, whose rows carry `data-piece` (0-based).
export function createPanel(puzzle, view) {
  const K = puzzle.pieces.length;
  const stats = [
    ['level', puzzle.level ?? 'none (not interlocking or no removal)'],
    ['pieces', `${K} (${puzzle.pieces.map((p) => p.size).join(', ')} voxels)`],
    ['grid', `${puzzle.dims.join(' × ')}`],
    ['kernel graph', `${puzzle.kernel.nodes} nodes, ${puzzle.kernel.edges} edges, ${puzzle.kernel.targets} targets`],
    ['complete graph', puzzle.complete ? `${puzzle.complete.nodes} nodes, ${puzzle.complete.edges} edges` : '—'],
  ];
  $('name').textContent = puzzle.name;
  // As text, never markup (the name and numbers come from the server, but a page that builds
  // markup from data is one bad name away from running it).
  $('stats').replaceChildren(...stats.flatMap(([k, v]) => {
    const dt = document.createElement('dt');
    dt.textContent = k;
    const dd = document.createElement('dd');
    dd.textContent = String(v);
    return [dt, dd];
  }));

  const pieces = view.pieces;
  const tbody = $('pieces').querySelector('tbody');
  let isolated = null;
  const isolate = (which) => {
    isolated = which;
    pieces.forEach((p, i) => {
      p.visible = which === null || which === i;
      tbody.children[i].querySelector('input').checked = p.visible;
    });
    $('show-all').checked = which === null;
  };
  for (const p of puzzle.pieces) {
    const tr = document.createElement('tr');
    tr.dataset.piece = p.index;
    tr.innerHTML = `<td><input type="checkbox" checked aria-label="show piece ${p.index + 1}"></td>
      <td><span class="swatch"></span> piece ${p.index + 1}</td>
      <td>${Number(p.size)} voxels</td><td><button class="small">isolate</button></td>`;
    // Set through the style object: the Content-Security-Policy refuses inline style attributes.
    tr.querySelector('.swatch').style.background = p.colour;
    tr.querySelector('input').addEventListener('change', (e) => { pieces[p.index].visible = e.target.checked; });
    tr.querySelector('button').addEventListener('click', () => isolate(isolated === p.index ? null : p.index));
    tbody.append(tr);
  }
  $('show-all').addEventListener('change', (e) => {
    pieces.forEach((p, i) => { p.visible = e.target.checked; tbody.children[i].querySelector('input').checked = e.target.checked; });
    isolated = null;
  });
  $('explode').addEventListener('input', (e) => view.setExplode(Number(e.target.value)));
  return tbody;
}
