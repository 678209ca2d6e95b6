// SPDX-License-Identifier: MIT
// /ui/kb: the knowledge base (the union of the .../graph/kb/ graphs): every experience with
// its context, objects and tree, browsable. Read with SPARQL, no token needed.
import './common.css';
import { GRAPH, h, header, iriLink, iriText, labelsOf, localName, select, showError, SKOS } from './common.js';
import { drawGraph } from './graph.js';
import { loadTree, treeGraph } from './tree.js';

header('/ui/kb');
const main = document.getElementById('main');
const KB = `${GRAPH}kb/`;
const listBox = h('ul', { class: 'kb-list', id: 'experiences' });
const filter = h('input', { type: 'search', placeholder: 'filter', id: 'kb-filter' });
const detail = h('div', { id: 'experience' }, h('p', { class: 'muted' }, 'choose an experience'));
main.append(
  h('h1', {}, 'Knowledge base'),
  h('div', { class: 'row' },
    h('div', { class: 'panel', style: 'width:320px' }, h('h2', {}, 'Experiences'), filter, listBox),
    h('div', { class: 'panel grow' }, detail)),
);

let experiences = [];

function renderList() {
  const f = filter.value.toLowerCase();
  listBox.replaceChildren(
    ...experiences
      .filter((e) => !f || `${e.id} ${e.label} ${e.category}`.toLowerCase().includes(f))
      .map((e) => h('li', { 'data-experience': e.id, class: location.hash === `#${e.id}` ? 'current' : null, onclick: () => (location.hash = e.id),
        tabindex: 0, role: 'button', onkeydown: (ev) => { if (ev.key === 'Enter' || ev.key === ' ') { ev.preventDefault(); location.hash = e.id; } } },
        h('b', {}, e.id), ' ', e.label, e.category ? h('div', { class: 'muted' }, e.category) : null)),
  );
}

const DCT_SUBJECT = 'http://purl.org/dc/terms/subject';

/// A value: an IRI as a link showing its label (the IRI on hover), a literal as it is.
function cell(v, labels) {
  return /^(https?|urn):\S+$/.test(v ?? '') ? iriLink(v, labels) : v ?? '';
}

/// The taxonomy paths of concepts (owl:sameAs targets): each concept's categories
/// (dct:subject) and their skos:broader chains up to a root. Map concept -> [[iri, ...]].
async function taxonomyPaths(concepts) {
  if (!concepts.length) return new Map();
  const values = concepts.map((c) => `<${c}>`).join(' ');
  const [subjects, broader] = await Promise.all([
    select(`SELECT ?x ?c WHERE { VALUES ?x { ${values} } ?x <${DCT_SUBJECT}> ?c }`, { union: true }),
    select(`SELECT DISTINCT ?a ?b WHERE { VALUES ?x { ${values} } ?x <${DCT_SUBJECT}>/<${SKOS}broader>* ?a . ?a <${SKOS}broader> ?b }`,
      { union: true }),
  ]);
  const up = new Map();
  for (const { a, b } of broader) if (!up.has(a)) up.set(a, b);
  const out = new Map();
  for (const { x, c } of subjects) {
    const chain = [x, c];
    for (let at = c; up.has(at) && chain.length < 20 && !chain.includes(up.get(at)); at = up.get(at)) chain.push(up.get(at));
    if (!out.has(x)) out.set(x, []);
    out.get(x).push(chain);
  }
  return out;
}

function pathCell(paths, labels) {
  return (paths ?? []).map((chain, k) =>
    h('div', { class: 'taxonomy-path', 'data-path': String(k) }, chain.flatMap((iri, i) => [i ? h('span', { class: 'muted' }, ' › ') : null, iriLink(iri, labels)])));
}

async function show(id) {
  const e = experiences.find((x) => x.id === id);
  renderList();
  if (!e) return;
  detail.replaceChildren(h('p', { class: 'muted' }, 'loading…'));
  try {
    const [props, objects, tree] = await Promise.all([
      select(`SELECT ?p ?o WHERE { GRAPH <${e.graph}> { <${e.task}> ?p ?o } } ORDER BY ?p`),
      select(`SELECT ?o ?label ?same WHERE { GRAPH <${e.graph}> { <${e.task}> kgs:usesObject ?o .
  OPTIONAL { ?o rdfs:label ?label } OPTIONAL { ?o <http://www.w3.org/2002/07/owl#sameAs> ?same } } }`),
      loadTree(e.graph, e.id),
    ]);
    const paths = await taxonomyPaths([...new Set(objects.map((o) => o.same).filter(Boolean))]).catch(() => new Map());
    const labels = await labelsOf([...props.flatMap((p) => [p.p, p.o]), ...objects.flatMap((o) => [o.o, o.same]),
      ...[...paths.values()].flat(2)]).catch(() => new Map());
    const { nodes, edges } = treeGraph(tree);
    const statusOf = await select(`SELECT ?n ?s WHERE { GRAPH <${e.graph}> { ?n kgs:nodeType ?t ; kgs:hasStatus ?s } }`);
    const drawn = drawGraph(nodes.map((n) => ({ ...n, status: localName(statusOf.find((s) => s.n === n.id)?.s ?? '') || 'Idle' })), edges);
    detail.replaceChildren(
      h('h2', {}, `${e.id}: ${e.label}`),
      h('p', { class: 'muted' }, e.graph),
      h('h3', {}, 'Objects'),
      h('table', { class: 'grid', id: 'kb-objects' }, h('tr', {}, ['object', 'label', 'same as', 'taxonomy path'].map((c) => h('th', {}, c))),
        objects.map((o) => h('tr', {}, h('td', {}, cell(o.o, labels)), h('td', {}, o.label ?? ''), h('td', {}, cell(o.same, labels)),
          h('td', { class: 'taxonomy' }, pathCell(paths.get(o.same), labels))))),
      h('h3', {}, 'Tree'),
      h('div', { id: 'kb-tree' }, drawn.svg),
      h('h3', {}, 'Task'),
      h('table', { class: 'grid' }, props.map((p) => h('tr', {}, h('td', { title: p.p }, iriText(p.p, labels)), h('td', {}, cell(p.o, labels))))),
      h('p', {}, h('a', { href: '/' }, 'Query it'), h('span', { class: 'muted' }, ` (GRAPH <${e.graph}>)`)),
    );
  } catch (err) {
    showError(detail, err);
  }
}

async function start() {
  try {
    const rows = await select(`SELECT ?g ?task ?label ?cat WHERE { GRAPH ?g { ?task a kgs:Task .
  OPTIONAL { ?task kgs:hasContext ?c . ?c rdfs:label ?label }
  OPTIONAL { ?task <https://w3id.org/rkg/kb#taskCategory> ?cat } }
  FILTER(STRSTARTS(STR(?g), "${KB}")) } ORDER BY ?g`);
    experiences = rows.map((r) => ({ graph: r.g, task: r.task, id: localName(r.task), label: r.label ?? '', category: r.cat ? iriText(r.cat) : '' }));
    if (!experiences.length) listBox.replaceChildren(h('li', { class: 'muted' }, 'the knowledge base is empty (rkgd --load-kb loads ontology/kb; it is also loaded on the first context-only task)'));
    else renderList();
    if (location.hash) show(location.hash.slice(1));
  } catch (err) {
    showError(detail, err);
  }
}
filter.addEventListener('input', renderList);
window.addEventListener('hashchange', () => show(location.hash.slice(1)));
start();
