// SPDX-License-Identifier: MIT
// GET /: YASGUI on /sparql with the README's history queries as ready tabs, results as a
// table or a chart, and the union-default-graph switch.
import '@zazuko/yasgui/build/yasgui.min.css';
import Yasgui from '@zazuko/yasgui';
import './common.css';
import ChartPlugin from './chart.js';
import { authHeaders, header, PREFIXES } from './common.js';

header('/');

const HISTORY = 'https://w3id.org/rkg/graph/history/';
const TABS = [
  {
    name: 'Event classes',
    query: `SELECT ?c WHERE { GRAPH <https://w3id.org/rkg/graph/ontology> {
  ?c <http://www.w3.org/2000/01/rdf-schema#subClassOf>+ <http://semanticweb.cs.vu.nl/2009/11/sem/Event> } }`,
  },
  {
    name: 'Statuses',
    query: `${PREFIXES}# every tick event and its status (needs the union default graph)
SELECT ?e ?s WHERE { ?e kgs:hasStatus ?s } LIMIT 1000`,
  },
  {
    name: 'Latest node statuses',
    query: `${PREFIXES}# the latest status of every node of task_1, while it runs
SELECT ?node ?status WHERE { GRAPH <${HISTORY}task_1> {
  ?node sem:hasSubEvent ?e . ?e sem:hasTimeStamp ?t ; kgs:tickIndex ?i ; kgs:hasStatus ?status .
  FILTER NOT EXISTS { ?node sem:hasSubEvent ?e2 . ?e2 sem:hasTimeStamp ?t2 ; kgs:tickIndex ?i2 .
    FILTER(?t2 > ?t || (?t2 = ?t && ?i2 > ?i)) } } }`,
  },
  {
    name: 'Events per task',
    query: `${PREFIXES}# tick events per history graph (a chart: numeric column)
SELECT ?g (COUNT(?e) AS ?events) WHERE { GRAPH ?g { ?e kgs:tickIndex ?i } }
GROUP BY ?g ORDER BY ?g`,
  },
  {
    name: 'Status counts',
    query: `${PREFIXES}# how often each node of task_1 was Running, Success, Failure
SELECT ?node (SUM(IF(?s = <https://w3id.org/rkg/revt#Running>, 1, 0)) AS ?running)
       (SUM(IF(?s = <https://w3id.org/rkg/revt#Success>, 1, 0)) AS ?success)
       (SUM(IF(?s = <https://w3id.org/rkg/revt#Failure>, 1, 0)) AS ?failure)
WHERE { GRAPH <${HISTORY}task_1> { ?node sem:hasSubEvent ?e . ?e kgs:hasStatus ?s } }
GROUP BY ?node ORDER BY ?node`,
  },
];

const union = document.getElementById('union');
union.checked = localStorage.getItem('rkg-union') !== 'false';
union.addEventListener('change', () => localStorage.setItem('rkg-union', String(union.checked)));

Yasgui.Yasr.registerPlugin('chart', ChartPlugin);
// YASGUI parses the endpoint with new URL(): it has to be absolute. A tab's own args and
// headers are plain (empty): YASGUI appends what the functions below give to them.
const endpoint = new URL('/sparql', location.href).href;
const yasgui = new Yasgui(document.getElementById('yasgui'), {
  persistenceId: null,
  autoAddOnInit: false,
  copyEndpointOnNewTab: true,
  populateFromUrl: false,
  requestConfig: {
    endpoint,
    method: 'POST',
    // Evaluated for every request: the switch and the token as they are now.
    args: () => (union.checked ? [{ name: 'union-default-graph', value: 'true' }] : []),
    headers: () => authHeaders(),
  },
  endpointCatalogueOptions: { getData: () => [{ endpoint }] },
  yasqe: { autocompleters: ['variables'] },
  yasr: { pluginOrder: ['table', 'chart', 'response'], defaultPlugin: 'table' },
});
TABS.forEach((t, i) => yasgui.addTab(i === 0, { name: t.name, yasqe: { value: t.query }, requestConfig: { endpoint, args: [], headers: {} } }));
window.rkgYasgui = yasgui; // for the integration test and for scripting from the console
