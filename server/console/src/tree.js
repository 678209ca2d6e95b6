// SPDX-License-Identifier: MIT
// A behaviour tree and its tick history read from the store with SPARQL.
import { KGS, localName, select, statusName } from './common.js';

/// The node's name as the task graph codec gives it: the local name without "<task id>_".
export function nodeName(iri, taskId) {
  const local = localName(iri);
  return taskId && local.startsWith(`${taskId}_`) ? local.slice(taskId.length + 1) : local;
}

/// The tree in `graph`: {root, nodes: Map iri -> {iri, name, type, cls, children: [iri]}}.
export async function loadTree(graph, taskId) {
  const rows = await select(`SELECT ?n ?type ?cls ?parent ?index WHERE { GRAPH <${graph}> {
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
  return { root, nodes };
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

/// The statuses of the nodes ticked after tick `after` (live updates): Map iri -> {status,
/// tick}. Cost: the events of the ticks since `after`, not the whole history.
export async function statusesSince(history, after) {
  return statusesOf(history, await latestIndex(history, after, null));
}

/// Every node's latest status at tick `k` (the replay): the last `window` ticks first, then
/// older ticks only for the nodes not ticked in them.
export async function statusesAt(history, k, nodeIris, window = 500) {
  const latest = await latestIndex(history, Math.max(-1, k - window), k);
  const missing = nodeIris.filter((n) => !latest.has(n));
  if (missing.length && k - window >= 0) for (const [n, i] of await latestIndex(history, null, k - window, missing)) latest.set(n, i);
  return statusesOf(history, latest);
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
