// SPDX-License-Identifier: MIT
// Layered drawings (dagre layout, hand-made SVG): behaviour trees and event graphs. Every
// node is an SVG <g> carrying data-node and data-status, so tests and scripts read the DOM.
import dagre from '@dagrejs/dagre';
import { h } from './common.js';

const CHAR = 7.2; // px per character at 12px

/// nodes: [{id, name, label, sub, status, kind}], edges: [{from, to, kind, label}].
/// Returns {svg, nodes: Map id -> <g>, setStatus(id, status)}.
export function drawGraph(nodes, edges, { rankdir = 'TB', nodesep = 24, ranksep = 46, className = '' } = {}) {
  const g = new dagre.graphlib.Graph({ multigraph: true });
  g.setGraph({ rankdir, nodesep, ranksep, marginx: 10, marginy: 10 });
  g.setDefaultEdgeLabel(() => ({}));
  for (const n of nodes) {
    const chars = Math.max(n.label.length, (n.sub ?? '').length, 4);
    g.setNode(n.id, { width: Math.min(240, chars * CHAR + 18), height: n.sub ? 38 : 26 });
  }
  edges.forEach((e, i) => {
    if (g.hasNode(e.from) && g.hasNode(e.to)) g.setEdge(e.from, e.to, { minlen: e.minlen ?? 1, weight: e.weight ?? 1 }, `e${i}`);
  });
  // Children (and an event's tick instances) left to right in the order given: consecutive
  // siblings as dagre's order constraints.
  const constraints = [];
  const lastChild = new Map();
  for (const e of edges.filter((x) => ['child', 'sub'].includes(x.kind ?? 'child'))) {
    if (lastChild.has(e.from)) constraints.push({ left: lastChild.get(e.from), right: e.to });
    lastChild.set(e.from, e.to);
  }
  dagre.layout(g, { constraints });
  const { width = 100, height = 60 } = g.graph();
  const svg = h('svg', { class: `graph ${className}`, viewBox: `0 0 ${Math.ceil(width)} ${Math.ceil(height)}`, height: Math.ceil(height) });
  svg.append(
    h('defs', {},
      ['sub', 'next', 'concurrent', 'child', 'halted'].map((k) =>
        h('marker', { id: `arrow-${k}`, viewBox: '0 0 10 10', refX: 9, refY: 5, markerWidth: 7, markerHeight: 7, orient: 'auto-start-reverse' },
          h('path', { d: 'M0,0 L10,5 L0,10 z', class: `arrowhead ${k}` })))),
  );
  edges.forEach((e, i) => {
    const edge = g.edge({ v: e.from, w: e.to, name: `e${i}` });
    if (!edge?.points) return;
    const d = edge.points.map((p, k) => `${k ? 'L' : 'M'}${p.x.toFixed(1)},${p.y.toFixed(1)}`).join(' ');
    svg.append(h('path', { class: `edge ${e.kind ?? ''}`, d, 'marker-end': `url(#arrow-${e.kind ?? 'child'})`, 'data-edge': e.kind ?? 'child' },
      e.label ? h('title', {}, e.label) : null));
  });
  const elements = new Map();
  for (const n of nodes) {
    const p = g.node(n.id);
    const status = n.status ?? 'Idle';
    const el = h('g', { class: `node ${n.kind ?? ''}`, 'data-node': n.name ?? n.id, 'data-status': status, transform: `translate(${(p.x - p.width / 2).toFixed(1)},${(p.y - p.height / 2).toFixed(1)})` },
      h('title', {}, n.title ?? n.id),
      h('rect', { class: `node s-${status}`, width: p.width, height: p.height }),
      h('text', { x: p.width / 2, y: n.sub ? 15 : 17, 'text-anchor': 'middle', class: status === 'Idle' || status === 'Running' ? 'dark' : null }, n.label),
      n.sub ? h('text', { x: p.width / 2, y: 30, 'text-anchor': 'middle', class: `sub ${status === 'Idle' || status === 'Running' ? 'dark' : ''}` }, n.sub) : null);
    elements.set(n.id, el);
    svg.append(el);
  }
  /// Recolours one node; touches the DOM only when the status changed.
  function setStatus(id, status) {
    const el = elements.get(id);
    if (!el || el.getAttribute('data-status') === status) return false;
    el.setAttribute('data-status', status);
    el.querySelector('rect').setAttribute('class', `node s-${status}`);
    const dark = status === 'Idle' || status === 'Running';
    for (const t of el.querySelectorAll('text')) t.classList.toggle('dark', dark);
    return true;
  }
  return { svg, nodes: elements, setStatus };
}

/// The legend of the five statuses.
export function legend() {
  return h('div', { class: 'legend' }, ['Idle', 'Running', 'Success', 'Failure', 'Halted'].map((s) => h('span', {}, h('i', { class: `s-${s}` }), s)));
}
