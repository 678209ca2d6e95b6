// SPDX-License-Identifier: MIT
// A behaviour tree and its tick history read from the store with SPARQL.
import { KGS, localName, request, select, statusName } from './common.js';

/// The node's name as the task graph codec gives it: the local name without "<task id>_".
export function nodeName(iri, taskId) {
  const local = localName(iri);
  return taskId && local.startsWith(`${taskId}_`) ? local.slice(taskId.length + 1) : local;
}

/// Every triple of a small graph ([s, p, o] values) through rkgd's /ui/api/graph (one scan of
/// the store, never waiting for a query thread); null when the graph is too large for it.
export async function graphTriples(graph) {
  const res = await request(`/ui/api/graph?graph=${encodeURIComponent(graph)}`, { cache: 'no-store' });
  const reply = await res.json().catch(() => null);
  if (res.status === 413) return null;
  if (!res.ok) throw new Error(reply?.error ?? `graph: HTTP ${res.status}`);
  return reply.triples;
}

const RDF_TYPE = 'http://www.w3.org/1999/02/22-rdf-syntax-ns#type';

/// The tree's rows (n, type, cls, parent, index) from a graph's triples, as the SPARQL below.
function treeRows(triples) {
  const by = (p) => triples.filter((t) => t[1] === p);
  const types = new Map(by(`${KGS}nodeType`).map(([n, , o]) => [n, o]));
  const parent = new Map(by(`${KGS}hasChild`).map(([p, , c]) => [c, p]));
  const index = new Map(by(`${KGS}childIndex`).map(([n, , i]) => [n, i]));
  const classes = by(RDF_TYPE).filter(([n]) => types.has(n));
  const rows = [];
  for (const [n, type] of types) {
    const base = { n, type, parent: parent.get(n), index: index.get(n) };
    const cls = classes.filter(([m]) => m === n).map(([, , c]) => c);
    if (!cls.length) rows.push(base);
    for (const c of cls) rows.push({ ...base, cls: c });
  }
  return rows;
}

/// The tree in `graph`: {root, nodes: Map iri -> {iri, name, type, cls, children: [iri]}, triples}.
export async function loadTree(graph, taskId) {
  const triples = await graphTriples(graph);
  const rows = triples ? treeRows(triples) : await select(`SELECT ?n ?type ?cls ?parent ?index WHERE { GRAPH <${graph}> {
  ?n kgs:nodeType ?type .
  OPTIONAL { ?n a ?cls }
  OPTIONAL { ?parent kgs:hasChild ?n }
  OPTIONAL { ?n kgs:childIndex ?index } } }`);
  const nodes = new Map();
  const parents = new Map();
  for (const r of rows) {
    if (!nodes.has(r.n)) nodes.set(r.n, { iri: r.n, name: nodeName(r.n, taskId), type: r.type, cls: '', index: Number(r.index ?? 0), children: [] });
    const n = nodes.get(r.n);
    if (r.cls && (!n.cls || n.cls.endsWith('BtreeNodeEvent'))) n.cls = localName(r.cls);
    if (r.parent) parents.set(r.n, r.parent);
  }
  for (const [child, parent] of parents) nodes.get(parent)?.children.push(child);
  for (const n of nodes.values()) n.children.sort((a, b) => nodes.get(a).index - nodes.get(b).index);
  const root = [...nodes.keys()].find((iri) => !parents.has(iri)) ?? null;
  return { root, nodes, triples };
}

/// The tree as graph.js nodes and edges, in depth-first order (children by childIndex).
export function treeGraph(tree, statuses = new Map()) {
  const nodes = [];
  const edges = [];
  const visit = (iri) => {
    const n = tree.nodes.get(iri);
    nodes.push({ id: iri, name: n.name, label: n.name, sub: n.type, status: statuses.get(iri) ?? 'Idle', title: `${iri}\n${n.cls}` });
    for (const c of n.children) {
      edges.push({ from: iri, to: c, kind: 'child' });
      visit(c);
    }
  };
  if (tree.root) visit(tree.root);
  return { nodes, edges };
}

/// For every node ticked in (after, upTo], its latest tick index: Map iri -> index.
async function latestIndex(history, after, upTo, only = null) {
  const range = [after !== null ? `?j > ${after}` : null, upTo !== null ? `?j <= ${upTo}` : null].filter(Boolean).join(' && ');
  const values = only ? `VALUES ?node { ${only.map((n) => `<${n}>`).join(' ')} }` : '';
  const rows = await select(`SELECT ?node (MAX(?j) AS ?i) WHERE { GRAPH <${history}> { ${values}
  ?node sem:hasSubEvent ?e . ?e kgs:tickIndex ?j . ${range ? `FILTER(${range})` : ''} } } GROUP BY ?node`);
  return new Map(rows.map((r) => [r.node, Number(r.i)]));
}

/// The statuses of the instances node_t<i> / node_h<i> (a halt wins over a tick of the same
/// index: it came after it).
async function statusesOf(history, latest) {
  if (latest.size === 0) return new Map();
  const iris = [...latest].flatMap(([n, i]) => [`<${n}_t${i}>`, `<${n}_h${i}>`]);
  const rows = await select(`SELECT ?e ?s WHERE { GRAPH <${history}> { VALUES ?e { ${iris.join(' ')} } ?e kgs:hasStatus ?s } }`);
  const byIri = new Map(rows.map((r) => [r.e, statusName(r.s)]));
  const out = new Map();
  for (const [n, i] of latest) {
    const s = byIri.get(`${n}_h${i}`) ?? byIri.get(`${n}_t${i}`);
    if (s) out.set(n, { status: s, tick: i });
  }
  return out;
}

/// statusesSince through SPARQL, as the view read before /ui/api/statuses (its text changes
/// with every poll, so rkgd's cheap-query fast path never knows it): the page takes it with
/// `?reads=sparql`, to compare the two (tests/bench/console/live_latency.py).
export async function statusesSinceSparql(history, after) {
  const statuses = await statusesOf(history, await latestIndex(history, after, null));
  let upTo = after;
  for (const s of statuses.values()) upTo = Math.max(upTo, s.tick);
  return { statuses, upTo };
}

/// The statuses of the nodes ticked after tick `after` (live updates): {statuses: Map iri ->
/// {status, tick}, upTo: the last tick read}. Read through rkgd's /ui/api/statuses, which scans
/// the store's indexes for the events since `after` (no SPARQL: a request of constant shape
/// that never waits for the query threads); a reply cut at its event limit is followed by
/// the next one.
export async function statusesSince(history, after, to = null) {
  const out = new Map();
  let upTo = after;
  const through = to !== null ? `&to=${to}` : '';
  for (;;) {
    const res = await request(`/ui/api/statuses?graph=${encodeURIComponent(history)}&after=${upTo}${through}`, { cache: 'no-store' });
    const reply = await res.json().catch(() => null);
    if (!res.ok) throw new Error(reply?.error ?? `statuses: HTTP ${res.status}`);
    for (const { node, status, tick } of reply.statuses) {
      const old = out.get(node);
      if (!old || tick >= old.tick) out.set(node, { status: statusName(status), tick });
    }
    upTo = reply.upTo;
    if (!reply.more) return { statuses: out, upTo };
  }
}

/// Every node's latest status at tick `k` (the replay): the last `window` ticks first, then
/// older ticks only for the nodes not ticked in them.
export async function statusesAt(history, k, nodeIris, window = 500) {
  const recent = window > 0 ? (await statusesSince(history, Math.max(-1, k - window), k)).statuses : new Map();
  const missing = nodeIris.filter((n) => !recent.has(n));
  if (missing.length && k - window >= 0) {
    const older = await statusesOf(history, await latestIndex(history, null, k - window, missing));
    for (const [n, s] of older) recent.set(n, s);
  }
  return recent;
}

/// The event graph of ticks a..b (paper Fig. 3): the tick instances with their node and
/// status, and the kgs:nextEvent, kgs:hasConcurrentEvent, kgs:haltedBy links among them.
export async function eventGraph(history, a, b) {
  const range = `FILTER(?i >= ${a} && ?i <= ${b})`;
  const [instances, links] = await Promise.all([
    select(`SELECT ?e ?node ?i ?s WHERE { GRAPH <${history}> { ?e kgs:tickIndex ?i . ${range}
  ?e kgs:hasStatus ?s . ?node sem:hasSubEvent ?e } } ORDER BY ?i ?e LIMIT 600`),
    select(`SELECT ?x ?p ?y WHERE { GRAPH <${history}> { ?x kgs:tickIndex ?i . ${range} ?x ?p ?y .
  FILTER(?p IN (<${KGS}nextEvent>, <${KGS}hasConcurrentEvent>, <${KGS}haltedBy>)) } } LIMIT 2000`),
  ]);
  return { instances, links };
}

/// The latest tick index in the history graph (-1 when empty).
export async function lastTick(history) {
  const rows = await select(`SELECT (MAX(?i) AS ?m) WHERE { GRAPH <${history}> { ?e kgs:tickIndex ?i } }`);
  return rows.length && rows[0].m !== undefined ? Number(rows[0].m) : -1;
}
