// SPDX-License-Identifier: MIT
// /ui/kb: the knowledge base (the union of the .../graph/kb/ graphs): every experience with
// its context, objects and tree, browsable. Read with SPARQL, no token needed.
import './common.css';
import { GRAPH, h, header, localName, select, showError } from './common.js';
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
      .map((e) => h('li', { 'data-experience': e.id, class: location.hash === `#${e.id}` ? 'current' : null, onclick: () => (location.hash = e.id) },
        h('b', {}, e.id), ' ', e.label, e.category ? h('div', { class: 'muted' }, e.category) : null)),
  );
}

function cell(v) {
  return v?.startsWith('http') ? h('a', { href: v, title: v, rel: 'noreferrer' }, localName(v)) : v ?? '';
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
    const { nodes, edges } = treeGraph(tree);
    const statusOf = await select(`SELECT ?n ?s WHERE { GRAPH <${e.graph}> { ?n kgs:nodeType ?t ; kgs:hasStatus ?s } }`);
    const drawn = drawGraph(nodes.map((n) => ({ ...n, status: localName(statusOf.find((s) => s.n === n.id)?.s ?? '') || 'Idle' })), edges);
    detail.replaceChildren(
      h('h2', {}, `${e.id}: ${e.label}`),
      h('p', { class: 'muted' }, e.graph),
      h('h3', {}, 'Objects'),
      h('table', { class: 'grid', id: 'kb-objects' }, h('tr', {}, ['object', 'label', 'same as'].map((c) => h('th', {}, c))),
        objects.map((o) => h('tr', {}, h('td', {}, cell(o.o)), h('td', {}, o.label ?? ''), h('td', {}, cell(o.same))))),
      h('h3', {}, 'Tree'),
      h('div', { id: 'kb-tree' }, drawn.svg),
      h('h3', {}, 'Task'),
      h('table', { class: 'grid' }, props.map((p) => h('tr', {}, h('td', {}, localName(p.p)), h('td', {}, cell(p.o))))),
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
    experiences = rows.map((r) => ({ graph: r.g, task: r.task, id: localName(r.task), label: r.label ?? '', category: r.cat ? localName(r.cat) : '' }));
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
