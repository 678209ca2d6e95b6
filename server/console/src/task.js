// SPDX-License-Identifier: MIT
// /ui/tasks/{id}: the live task view. The tree is drawn once; statuses change attributes in
// place, at most ~30 redraws a second however fast the task ticks. The SSE stream says that
// something happened (tick, current node, root status); the statuses of the other nodes come
// from the store (the events since the last poll only), so memory stays flat over any run.
import './common.css';
import { api, fmtTime, h, header, KGS, select, showError, statusName, throttle } from './common.js';
import { cameraPanel, ROBOT_NODES } from './camera.js';
import { drawGraph, legend } from './graph.js';
import { eventGraph, lastTick, loadTree, nodeName, statusesAt, statusesSince, statusesSinceSparql, treeGraph } from './tree.js';

header('/ui/tasks');
const id = decodeURIComponent(location.pathname.split('/').pop());
const main = document.getElementById('main');
const FINISHED = ['Succeeded', 'Failed', 'Cancelled'];
const REDRAW_MS = 33; // ~30 redraws a second at most
const POLL_MS = 200; // store reads while running at most 5 a second
// ?reads=sparql: the live reads as SPARQL queries (the way before /ui/api/statuses), to compare.
const SPARQL_READS = new URLSearchParams(location.search).get('reads') === 'sparql';

/// Counters for tests and for measuring (window.rkgStats in the browser's console).
/// tick: the latest tick the stream told of; polledUpTo: the latest whose events the store read
/// gave; pollMs: the last 64 store reads' round trips (a ring).
const stats = { sseEvents: 0, ticks: 0, tick: 0, redraws: 0, polls: 0, lastPollMs: 0, polledUpTo: -1, pollMs: [] };
window.rkgStats = stats;

const info = h('div', { class: 'panel', id: 'summary' });
const liveLine = h('p', { class: 'muted', id: 'live' }, 'connecting…');
const treeBox = h('div', { id: 'tree' });
const slider = h('input', { type: 'range', min: 0, max: 0, value: 0, id: 'scrub', disabled: true });
const sliderLabel = h('span', { id: 'scrub-label' }, 'live');
const liveButton = h('button', { id: 'go-live', disabled: true }, 'Live');
const fromInput = h('input', { type: 'number', id: 'from', min: 0, value: 0, style: 'width:6em' });
const toInput = h('input', { type: 'number', id: 'to', min: 0, value: 0, style: 'width:6em' });
const figBox = h('div', { id: 'events' });
main.append(
  h('h1', {}, `Task ${id}`),
  info,
  h('div', { class: 'panel' }, h('h2', {}, 'Behaviour tree'), legend(), liveLine, treeBox),
  h('div', { class: 'panel' }, h('h2', {}, 'Replay from the store'),
    h('div', { class: 'scrubber' }, h('span', {}, 'tick'), slider, sliderLabel, liveButton)),
  h('div', { class: 'panel' }, h('h2', {}, 'Event graph (hasSubEvent, nextEvent, hasConcurrentEvent, statuses)'),
    h('p', {}, 'ticks ', fromInput, ' to ', toInput, ' ', h('button', { id: 'draw-events', onclick: () => drawEvents() }, 'Draw'),
      h('span', { class: 'muted' }, ' (at most 10 ticks)')),
    figBox),
);

let summary = null;
let camera = null; // the camera panel, for tasks that move the robot
let tree = null;
let drawing = null;
// node IRI -> {status, tick}: one entry per node, whatever the run's length. A status replaces
// another only if it is as new (the SSE stream runs ahead of the store's commits).
const statuses = new Map();
function setStatus(iri, status, at) {
  const old = statuses.get(iri);
  if (!old || at >= old.tick) statuses.set(iri, { status, tick: at });
}
let polledUpTo = -1; // the latest tick index whose events were read
let current = ''; // the Running leaf of the last tick (SSE)
let rootStatus = '';
let tick = 0;
let replaying = false;
let dirty = false;
let lastDraw = 0;
let drawTimer = null;

function renderSummary() {
  const s = summary;
  const cancel = FINISHED.includes(s.state) ? null : h('button', { id: 'cancel', onclick: () => cancelTask() }, 'Cancel');
  info.replaceChildren(
    h('table', { class: 'grid' },
      h('tr', {}, ['state', 'context', 'ticks', 'events', 'begin', 'end', 'graphs'].map((c) => h('th', {}, c))),
      h('tr', {},
        h('td', { class: `state state-${s.state}`, id: 'state' }, s.state),
        h('td', {}, s.context ?? ''),
        h('td', { id: 'ticks' }, String(s.ticks)),
        h('td', {}, String(s.events)),
        h('td', {}, fmtTime(s.begin)),
        h('td', {}, fmtTime(s.end)),
        h('td', { class: 'muted' }, [s.taskGraph, s.historyGraph, s.knowledgeGraph].filter(Boolean).join('\n')))),
    ...[s.message ? h('p', { class: 'error' }, s.message) : null, cancel].filter(Boolean),
  );
}

async function cancelTask() {
  try {
    summary = await api(`/tasks/${encodeURIComponent(id)}/cancel`, { method: 'POST' });
    renderSummary();
  } catch (e) {
    info.append(h('p', { class: 'error' }, e.message));
  }
}

/// Applies what changed since the last frame; called at most every REDRAW_MS.
function redraw() {
  drawTimer = null;
  if (!dirty || !drawing) return;
  dirty = false;
  lastDraw = performance.now();
  stats.redraws++;
  for (const [iri, s] of statuses) drawing.setStatus(iri, s.status);
  for (const [iri, el] of drawing.nodes) el.classList.toggle('current', !replaying && tree.nodes.get(iri).name === current);
  if (!replaying) {
    liveLine.textContent = FINISHED.includes(summary.state)
      ? `${summary.state} after ${tick} ticks`
      : `tick ${tick} · root ${rootStatus || '…'} · running ${current || '…'}`;
    const ticksCell = document.getElementById('ticks');
    if (ticksCell) ticksCell.textContent = String(Math.max(tick, summary.ticks));
  }
}

function scheduleRedraw() {
  dirty = true;
  if (drawTimer) return;
  drawTimer = setTimeout(redraw, Math.max(0, lastDraw + REDRAW_MS - performance.now()));
}

/// Reads the statuses of the ticks since the last poll (live mode). One read at a time: a
/// poll asked for while one runs follows it (so the last one after the end sees every tick).
let pollChain = Promise.resolve();
async function readSince() {
  if (!summary || !resynced) return; // the first read (resync) says where to go on from
  // Further behind than a resync reads (a store slower than the task): skip ahead to the last
  // RESYNC_TICKS ticks instead of reading every event in between, which would never catch up.
  if (tick - polledUpTo > RESYNC_TICKS) return resync();
  const t0 = performance.now();
  try {
    const since = await (SPARQL_READS ? statusesSinceSparql : statusesSince)(summary.historyGraph, polledUpTo);
    stats.polls++;
    for (const [iri, { status, tick: i }] of since.statuses) if (!replaying) setStatus(iri, status, i);
    polledUpTo = Math.max(polledUpTo, since.upTo);
    stats.polledUpTo = polledUpTo;
    if (!replaying) scheduleRedraw();
  } catch (e) {
    liveLine.textContent = `store read failed: ${e.message}`;
  } finally {
    stats.lastPollMs = Math.round(performance.now() - t0);
    stats.pollMs[stats.polls % 64] = stats.lastPollMs;
  }
}
/// Every node's latest status from the store (at start and back from a replay), without
/// reading the whole history: the last RESYNC_TICKS ticks through /ui/api/statuses, then
/// (SPARQL, after the first redraw) older ones only for the nodes not ticked in them.
const RESYNC_TICKS = 2000;
let resynced = false;
async function resync() {
  if (!tree?.root) return;
  resynced = true;
  const upTo = Math.max(tick, polledUpTo, summary.ticks);
  const from = Math.max(-1, upTo - RESYNC_TICKS);
  const recent = await statusesSince(summary.historyGraph, from);
  statuses.clear();
  for (const [iri, s] of recent.statuses) statuses.set(iri, s);
  polledUpTo = Math.max(polledUpTo, recent.upTo);
  const missing = [...tree.nodes.keys()].filter((iri) => !statuses.has(iri));
  for (const iri of missing) statuses.set(iri, { status: 'Idle', tick: -1 });
  scheduleRedraw();
  if (missing.length && from >= 0) {
    const older = await statusesAt(summary.historyGraph, from, missing, 0);
    for (const [iri, s] of older) setStatus(iri, s.status, s.tick);
    scheduleRedraw();
  }
}

function poll() {
  pollChain = pollChain.then(readSince);
  return pollChain;
}
let pollQueued = false;
const pollSoon = throttle(() => {
  if (pollQueued) return; // one waiting behind the running one is enough
  pollQueued = true;
  pollChain = pollChain.then(() => {
    pollQueued = false;
    return readSince();
  });
}, POLL_MS);

function connect() {
  const source = new EventSource(`/tasks/${encodeURIComponent(id)}/events`);
  source.addEventListener('tick', (ev) => {
    stats.sseEvents++;
    stats.ticks++;
    const t = JSON.parse(ev.data);
    tick = t.tick;
    stats.tick = tick;
    current = t.currentNode ?? '';
    rootStatus = t.status ?? '';
    if (!replaying && tree?.root) {
      setStatus(tree.root, statusName(rootStatus), tick);
      // The tick's Running leaf, as the stream names it: Running at this tick by definition.
      const leaf = [...tree.nodes.values()].find((n) => n.name === current);
      if (leaf && statusName(rootStatus) === 'Running') setStatus(leaf.iri, 'Running', tick);
    }
    scheduleRedraw();
    pollSoon();
  });
  source.addEventListener('state', async (ev) => {
    stats.sseEvents++;
    const s = JSON.parse(ev.data);
    if (s.ticks === undefined) {
      // An event of the executor ({"task", "kind", "state"}): the summary is read again.
      summary = await api(`/tasks/${encodeURIComponent(id)}`);
    } else {
      summary = s;
    }
    renderSummary();
    if (!tree?.root && summary.state !== 'Queued') await loadAndDrawTree();
    if (summary.state === 'Executing') camera?.start();
    if (FINISHED.includes(summary.state)) {
      source.close();
      camera?.stop();
      current = '';
      await poll();
      setTimeout(poll, 500); // a last tick committed after the state event
      await finishReplay();
    }
    scheduleRedraw();
  });
  source.onerror = () => {
    if (summary && FINISHED.includes(summary.state)) source.close();
    else liveLine.textContent = 'event stream interrupted; reconnecting…';
  };
}

async function finishReplay() {
  const last = await lastTick(summary.historyGraph);
  tick = Math.max(tick, last);
  slider.max = String(Math.max(0, last));
  slider.value = slider.max;
  slider.disabled = last < 0;
  // The first tick where one node's run handed over to the next (a kgs:nextEvent), as in the
  // paper's Fig. 3; else the last ticks.
  const first = await select(`SELECT (MIN(?i) AS ?m) WHERE { GRAPH <${summary.historyGraph}> { ?a kgs:nextEvent ?b ; kgs:tickIndex ?i } }`);
  const m = first[0]?.m !== undefined ? Number(first[0].m) : null;
  fromInput.value = String(m !== null ? Math.max(0, m - 1) : Math.max(0, last - 2));
  toInput.value = String(m !== null ? Math.min(last, m + 1) : Math.max(0, last));
  if (!figBox.firstChild && last >= 0) drawEvents();
}

const replay = throttle(async () => {
  const k = Number(slider.value);
  try {
    const at = await statusesAt(summary.historyGraph, k, [...tree.nodes.keys()]);
    statuses.clear();
    for (const iri of tree.nodes.keys()) statuses.set(iri, at.get(iri) ?? { status: 'Idle', tick: -1 });
    sliderLabel.textContent = `tick ${k}`;
    liveLine.textContent = `replaying tick ${k} from the store`;
    scheduleRedraw();
  } catch (e) {
    sliderLabel.textContent = e.message;
  }
}, 100);

slider.addEventListener('input', () => {
  replaying = true;
  liveButton.disabled = FINISHED.includes(summary.state);
  replay();
});
liveButton.addEventListener('click', () => {
  replaying = false;
  liveButton.disabled = true;
  sliderLabel.textContent = 'live';
  resync();
});
// While running, the scrubber's range follows the ticks.
setInterval(() => {
  if (summary && !FINISHED.includes(summary.state) && tick > 0) {
    slider.max = String(tick);
    slider.disabled = false;
    if (!replaying) slider.value = String(tick);
  }
}, 1000);

async function drawEvents() {
  const a = Math.max(0, Number(fromInput.value));
  const b = Math.min(a + 9, Math.max(a, Number(toInput.value)));
  toInput.value = String(b);
  try {
    const { instances, links } = await eventGraph(summary.historyGraph, a, b);
    const nodes = [];
    const edges = [];
    const abstract = new Set();
    for (const r of instances) {
      if (!abstract.has(r.node)) {
        abstract.add(r.node);
        const n = tree?.nodes.get(r.node);
        nodes.push({ id: r.node, name: nodeName(r.node, id), label: nodeName(r.node, id), sub: n ? n.cls || n.type : '', kind: 'abstract', status: 'Idle' });
      }
      const inst = r.e.slice(r.e.lastIndexOf('_'));
      nodes.push({ id: r.e, name: nodeName(r.node, id), label: `${nodeName(r.node, id)}${inst}`, sub: statusName(r.s), status: statusName(r.s), kind: 'instance', title: r.e });
      edges.push({ from: r.node, to: r.e, kind: 'sub', label: 'sem:hasSubEvent' });
    }
    const kinds = { nextEvent: 'next', hasConcurrentEvent: 'concurrent', haltedBy: 'halted' };
    for (const l of links) {
      const kind = kinds[l.p.slice(l.p.indexOf('#') + 1)];
      edges.push({ from: l.x, to: l.y, kind, label: `kgs:${l.p.slice(l.p.indexOf('#') + 1)}`, free: true });
    }
    if (!nodes.length) {
      figBox.replaceChildren(h('p', { class: 'muted' }, `no events in ticks ${a}..${b}`));
      return;
    }
    const g = drawGraph(nodes, edges, { rankdir: 'TB', nodesep: 14, ranksep: 40, className: 'events' });
    figBox.replaceChildren(
      h('p', { class: 'muted' }, `${instances.length} tick instances, ${links.length} links · grey: hasSubEvent, blue dashed: nextEvent, purple dotted: hasConcurrentEvent`),
      g.svg,
    );
  } catch (e) {
    showError(figBox, e);
  }
}

/// Reads and draws the tree once (the start and the stream's first state event may both ask;
/// a task without a tree yet is read again at the next ask).
let treeLoading = null;
function loadAndDrawTree() {
  treeLoading ??= readAndDrawTree().finally(() => {
    if (!tree?.root) treeLoading = null;
  });
  return treeLoading;
}

async function readAndDrawTree() {
  const read = await loadTree(summary.taskGraph, id);
  if (tree?.root) return; // drawn meanwhile
  tree = read;
  if (!tree.root) {
    treeBox.replaceChildren(h('p', { class: 'muted' }, 'no tree yet (the task is specified when it starts)'));
    return;
  }
  const { nodes, edges } = treeGraph(tree);
  drawing = drawGraph(nodes, edges, { rankdir: 'TB' });
  treeBox.replaceChildren(drawing.svg);
  if (!camera && [...tree.nodes.values()].some((n) => ROBOT_NODES.includes(n.type))) {
    const rate = tree.triples
      ? tree.triples.filter((t) => t[1] === `${KGS}tickRate`).map(([, , r]) => ({ r }))
      : await select(`SELECT ?r WHERE { GRAPH <${summary.taskGraph}> { ?t kgs:tickRate ?r } } LIMIT 1`);
    camera = cameraPanel(Number(rate[0]?.r ?? 1));
    treeBox.closest('.panel').after(camera.el);
    if (summary.state === 'Executing') camera.start();
    else camera.once();
  }
}

async function start() {
  try {
    summary = await api(`/tasks/${encodeURIComponent(id)}`);
    renderSummary();
    tick = summary.ticks;
    // The stream first: it keeps the view moving whatever the store reads wait for.
    if (!FINISHED.includes(summary.state)) connect();
    await loadAndDrawTree();
    await resync();
    if (FINISHED.includes(summary.state)) {
      liveLine.textContent = `${summary.state} after ${summary.ticks} ticks`;
      await finishReplay();
    }
    scheduleRedraw();
  } catch (e) {
    showError(treeBox, e);
  }
}
start();
