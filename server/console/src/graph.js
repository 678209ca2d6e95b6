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
  // Edges with `free` take no part in the layout (dagre 3.1 fails on minlen 0): drawn after it
  // as curves below their two nodes (nextEvent between instances of one rank).
  edges.forEach((e, i) => {
    if (!e.free && g.hasNode(e.from) && g.hasNode(e.to)) g.setEdge(e.from, e.to, { weight: e.weight ?? 1 }, `e${i}`);
  });
  // Children (and an event's tick instances) left to right in the order given: consecutive
  // siblings as dagre's order constraints.
  const constraints = [];
  const lastChild = new Map();
  for (const e of edges.filter((x) => ['child', 'sub'].includes(x.kind ?? 'child'))) {
    if (lastChild.has(e.from)) constraints.push({ left: lastChild.get(e.from), right: e.to });
    lastChild.set(e.from, e.to);
  }
  try {
    dagre.layout(g, { constraints });
  } catch {
    dagre.layout(g); // dagre 3.1 can fail on order constraints across ranks: order then is its own
  }
  const { width = 100, height = 60 } = g.graph();
  const svg = h('svg', { class: `graph ${className}`, viewBox: `0 0 ${Math.ceil(width)} ${Math.ceil(height)}`, height: Math.ceil(height) });
  svg.append(
    h('defs', {},
      ['sub', 'next', 'concurrent', 'child', 'halted'].map((k) =>
        h('marker', { id: `arrow-${k}`, viewBox: '0 0 10 10', refX: 9, refY: 5, markerWidth: 7, markerHeight: 7, orient: 'auto-start-reverse' },
          h('path', { d: 'M0,0 L10,5 L0,10 z', class: `arrowhead ${k}` })))),
  );
  let bottom = height;
  edges.forEach((e, i) => {
    let d;
    if (e.free) {
      const a = g.node(e.from), b = g.node(e.to);
      if (!a || !b) return;
      const ya = a.y + a.height / 2, yb = b.y + b.height / 2;
      const dip = Math.max(ya, yb) + 18 + Math.min(60, Math.abs(a.x - b.x) / 6);
      bottom = Math.max(bottom, dip + 4);
      d = `M${a.x.toFixed(1)},${ya.toFixed(1)} Q${((a.x + b.x) / 2).toFixed(1)},${dip.toFixed(1)} ${b.x.toFixed(1)},${yb.toFixed(1)}`;
    } else {
      const edge = g.edge({ v: e.from, w: e.to, name: `e${i}` });
      if (!edge?.points) return;
      d = edge.points.map((p, k) => `${k ? 'L' : 'M'}${p.x.toFixed(1)},${p.y.toFixed(1)}`).join(' ');
    }
    svg.append(h('path', { class: `edge ${e.kind ?? ''}`, d, 'marker-end': `url(#arrow-${e.kind ?? 'child'})`, 'data-edge': e.kind ?? 'child' },
      e.label ? h('title', {}, e.label) : null));
  });
  if (bottom > height) {
    svg.setAttribute('viewBox', `0 0 ${Math.ceil(width)} ${Math.ceil(bottom)}`);
    svg.setAttribute('height', Math.ceil(bottom));
  }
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
