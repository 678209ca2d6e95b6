// SPDX-License-Identifier: MIT
// A YASR plugin that charts the numeric columns of a SELECT result (the registry has no
// chart plugin for @zazuko/yasr): bars over a label column, or lines over a numeric first
// column, drawn as SVG.
import { h } from './common.js';

const NUMERIC = /#(integer|decimal|double|float|long|int|short|byte|nonNegativeInteger|positiveInteger|unsignedInt|unsignedLong)$/;
const COLOURS = ['#1f6feb', '#d2352c', '#2e9d4f', '#f0b400', '#7a5fc0', '#00a3a3', '#e46f00'];

function isNumeric(binding) {
  return binding?.type?.includes('literal') && NUMERIC.test(binding.datatype ?? '') && Number.isFinite(Number(binding.value));
}

/// The result's columns split into labels and numbers (a column is numeric when every bound
/// value of it is a numeric literal).
export function columns(vars, bindings) {
  const numeric = vars.filter((v) => bindings.some((b) => b[v]) && bindings.every((b) => !b[v] || isNumeric(b[v])));
  return { numeric, labels: vars.filter((v) => !numeric.includes(v)) };
}

function short(value) {
  const s = value ?? '';
  const cut = Math.max(s.lastIndexOf('#'), s.lastIndexOf('/'));
  const local = cut >= 0 && cut < s.length - 1 ? s.slice(cut + 1) : s;
  return local.length > 24 ? `${local.slice(0, 23)}…` : local;
}

function niceMax(v) {
  if (v <= 0) return 1;
  const p = 10 ** Math.floor(Math.log10(v));
  return [1, 2, 5, 10].map((m) => m * p).find((m) => m >= v);
}

/// Draws the chart of `vars`/`bindings` into an SVG element (also used outside YASR).
export function chart(vars, bindings, { width = 900, height = 320 } = {}) {
  const { numeric, labels } = columns(vars, bindings);
  const svg = h('svg', { viewBox: `0 0 ${width} ${height}`, role: 'img', 'data-chart': numeric.join(' ') });
  if (numeric.length === 0 || bindings.length === 0) return svg;
  const left = 56, right = 12, top = 12, bottom = 64;
  const w = width - left - right, ht = height - top - bottom;
  const rows = bindings.slice(0, 2000);
  const lineMode = labels.length === 0 && numeric.length >= 2;
  const ys = lineMode ? numeric.slice(1) : numeric;
  const values = rows.flatMap((b) => ys.map((v) => Number(b[v]?.value ?? 0)));
  const min = Math.min(0, ...values);
  const max = niceMax(Math.max(...values) - min) + min;
  const y = (v) => top + ht - ((v - min) / (max - min || 1)) * ht;
  svg.append(h('line', { class: 'axis', x1: left, y1: top, x2: left, y2: top + ht }));
  svg.append(h('line', { class: 'axis', x1: left, y1: y(0), x2: left + w, y2: y(0) }));
  for (let i = 0; i <= 4; i++) {
    const v = min + ((max - min) * i) / 4;
    svg.append(h('text', { x: left - 6, y: y(v) + 4, 'text-anchor': 'end' }, String(+v.toPrecision(4))));
  }
  if (lineMode) {
    const xs = rows.map((b) => Number(b[numeric[0]].value));
    const x0 = Math.min(...xs), x1 = Math.max(...xs);
    const x = (v) => left + ((v - x0) / (x1 - x0 || 1)) * w;
    ys.forEach((v, k) => {
      const pts = rows.filter((b) => b[v]).map((b) => `${x(Number(b[numeric[0]].value)).toFixed(1)},${y(Number(b[v].value)).toFixed(1)}`);
      svg.append(h('polyline', { class: 'series', points: pts.join(' '), stroke: COLOURS[k % COLOURS.length] }));
    });
    svg.append(h('text', { x: left + w / 2, y: height - 20, 'text-anchor': 'middle' }, numeric[0]));
  } else {
    const slot = w / rows.length;
    const bar = Math.max(1, (slot * 0.8) / ys.length);
    rows.forEach((b, i) => {
      ys.forEach((v, k) => {
        const val = Number(b[v]?.value ?? 0);
        const x = left + i * slot + slot * 0.1 + k * bar;
        svg.append(
          h('rect', { class: 'bar', x, y: Math.min(y(val), y(0)), width: bar, height: Math.abs(y(0) - y(val)), fill: COLOURS[k % COLOURS.length] },
            h('title', {}, `${labels.map((l) => b[l]?.value ?? '').join(' ')} ${v} = ${b[v]?.value ?? ''}`)),
        );
      });
      if (rows.length <= 40) {
        const label = labels.length ? short(b[labels[0]]?.value) : String(i + 1);
        const cx = left + i * slot + slot / 2;
        svg.append(h('text', { x: cx, y: top + ht + 12, 'text-anchor': 'end', transform: `rotate(-35 ${cx} ${top + ht + 12})` }, label));
      }
    });
  }
  const legend = h('g', {});
  ys.forEach((v, k) => legend.append(h('text', { x: width - right - (ys.length - k) * 140, y: top + 10, fill: COLOURS[k % COLOURS.length] }, `■ ${v}`)));
  svg.append(legend);
  return svg;
}

/// The YASR plugin: offered when the result has a numeric column.
export default class ChartPlugin {
  constructor(yasr) {
    this.yasr = yasr;
    this.priority = 5;
    this.label = 'Chart';
  }
  canHandleResults() {
    const r = this.yasr.results;
    if (!r || r.getType?.() !== 'json' || typeof r.getVariables !== 'function' || !r.getVariables()) return false;
    const bindings = r.getBindings() ?? [];
    return bindings.length > 0 && columns(r.getVariables(), bindings).numeric.length > 0;
  }
  draw() {
    const r = this.yasr.results;
    const el = h('div', { class: 'chart' }, chart(r.getVariables(), r.getBindings()));
    this.yasr.resultsEl.replaceChildren(el);
  }
  getIcon() {
    return h('span', { class: 'fas', text: '▮' });
  }
}
