// SPDX-License-Identifier: MIT
// What every console page shares: the header (navigation, the write token), JSON and SPARQL
// requests to this rkgd, and small DOM helpers.

export const KGS = 'https://w3id.org/rkg/kgs#';
export const SEM = 'http://semanticweb.cs.vu.nl/2009/11/sem/';
export const GRAPH = 'https://w3id.org/rkg/graph/';
export const PREFIXES = `PREFIX kgs: <${KGS}>
PREFIX sem: <${SEM}>
PREFIX rdfs: <http://www.w3.org/2000/01/rdf-schema#>
`;

/// An element with attributes (`class`, `data-*`, event handlers as on*) and children.
export function h(tag, attrs = {}, ...children) {
  const svg = ['svg', 'g', 'rect', 'path', 'text', 'line', 'polyline', 'circle', 'title', 'defs', 'marker', 'polygon', 'tspan'].includes(tag);
  const el = svg ? document.createElementNS('http://www.w3.org/2000/svg', tag) : document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === undefined || v === null || v === false) continue;
    if (k.startsWith('on')) el.addEventListener(k.slice(2), v);
    else if (k === 'text') el.textContent = v;
    else el.setAttribute(k, v === true ? '' : v);
  }
  for (const c of children.flat()) if (c !== null && c !== undefined) el.append(c);
  return el;
}

/// The token for writes, kept for this browser tab only.
export function token() {
  return sessionStorage.getItem('rkg-token') ?? '';
}

export function authHeaders() {
  const t = token();
  return t ? { Authorization: `Bearer ${t}` } : {};
}

/// The page header: the title, the pages, and the token input.
export function header(current) {
  const pages = [
    ['/', 'Query'],
    ['/ui/tasks', 'Tasks'],
    ['/ui/kb', 'Knowledge base'],
  ];
  const input = h('input', {
    type: 'password',
    id: 'token',
    placeholder: 'token (for writes)',
    autocomplete: 'off',
    value: token(),
    oninput: (e) => sessionStorage.setItem('rkg-token', e.target.value.trim()),
  });
  const bar = h(
    'header',
    { class: 'bar' },
    h('a', { class: 'brand', href: '/' }, 'rkg'),
    h('nav', {}, pages.map(([href, label]) => h('a', { href, class: href === current ? 'current' : null }, label))),
    h('form', { class: 'token', onsubmit: (e) => e.preventDefault() },
      h('input', { type: 'text', name: 'username', value: 'rkg', autocomplete: 'username', hidden: true }),
      h('label', {}, 'Token ', input)),
  );
  document.body.prepend(bar);
}

/// rkgd's reachability, shown in a banner under the header: a request that gets no answer at
/// all (connection refused or reset: rkgd down or restarting) shows it and polls /health
/// every 2 s until rkgd answers again. Pages that care listen for 'rkg-online'.
let offline = false;
function showOffline(err) {
  if (offline) return;
  offline = true;
  const banner = h('div', { class: 'offline', id: 'offline', role: 'alert' },
    `rkgd is not answering (${err?.message ?? err}); what this page shows may be out of date. Retrying every 2 s…`);
  document.body.querySelector('header.bar')?.after(banner);
  const timer = setInterval(async () => {
    try {
      const res = await fetch('/health', { cache: 'no-store' });
      if (!res.ok) return;
    } catch {
      return;
    }
    clearInterval(timer);
    offline = false;
    banner.remove();
    window.dispatchEvent(new Event('rkg-online'));
  }, 2000);
}

/// fetch, reporting a request that got no answer to the offline banner.
export async function request(path, init) {
  try {
    return await fetch(path, init);
  } catch (err) {
    showOffline(err);
    throw new Error(`rkgd did not answer ${path.split('?')[0]} (${err.message})`);
  }
}

/// A JSON request to rkgd; throws an Error with the server's message on a non-2xx status.
export async function api(path, { method = 'GET', body, type = 'application/json' } = {}) {
  const headers = { Accept: 'application/json', ...authHeaders() };
  if (body !== undefined) headers['Content-Type'] = type;
  const res = await request(path, { method, headers, body });
  const text = await res.text();
  let json = null;
  try {
    json = text ? JSON.parse(text) : null;
  } catch {
    /* not JSON */
  }
  if (!res.ok) throw new Error(json?.error ?? `${res.status} ${text.slice(0, 200)}`);
  return json;
}

/// A SELECT over /sparql: the bindings as plain objects of strings ({var: value}).
export async function select(query, { union = false } = {}) {
  const form = new URLSearchParams({ query: PREFIXES + query });
  if (union) form.set('union-default-graph', 'true');
  const res = await request('/sparql', {
    method: 'POST',
    headers: { Accept: 'application/sparql-results+json', 'Content-Type': 'application/x-www-form-urlencoded' },
    body: form,
  });
  if (!res.ok) {
    const text = await res.text();
    let msg = text;
    try {
      msg = JSON.parse(text).error ?? text;
    } catch {
      /* plain text */
    }
    throw new Error(`SPARQL ${res.status}: ${msg}`);
  }
  const json = await res.json();
  return json.results.bindings.map((b) => Object.fromEntries(Object.entries(b).map(([k, v]) => [k, v.value])));
}

/// The local name of an IRI (after the last '#' or '/').
export function localName(iri) {
  return iri.slice(Math.max(iri.lastIndexOf('#'), iri.lastIndexOf('/')) + 1);
}

export const SKOS = 'http://www.w3.org/2004/02/skos/core#';
export const RDFS = 'http://www.w3.org/2000/01/rdf-schema#';

/// The label of each IRI, from any graph: skos:prefLabel, else rdfs:label (an English or
/// untagged one first). Map iri -> label; IRIs without a label are not in it.
export async function labelsOf(iris) {
  const wanted = [...new Set(iris.filter((i) => typeof i === 'string' && /^[a-z][a-z0-9+.-]*:[^\s<>"{}|^`\\]*$/i.test(i)))];
  const out = new Map();
  for (let k = 0; k < wanted.length; k += 200) {
    const values = wanted.slice(k, k + 200).map((i) => `<${i}>`).join(' ');
    const rows = await select(`SELECT ?x ?p ?l WHERE { VALUES ?x { ${values} } VALUES ?p { <${SKOS}prefLabel> <${RDFS}label> }
  ?x ?p ?l . FILTER(isLiteral(?l) && (LANG(?l) = "" || LANGMATCHES(LANG(?l), "en"))) }`, { union: true });
    const rank = (r) => (r.p === `${SKOS}prefLabel` ? 0 : 1);
    rows.sort((a, b) => rank(a) - rank(b));
    for (const r of rows) if (!out.has(r.x)) out.set(r.x, r.l);
  }
  return out;
}

/// What to show for an IRI: its label, else its local name made readable (percent escapes
/// decoded, '_' as a space).
export function iriText(iri, labels) {
  const l = labels?.get(iri);
  if (l) return l;
  let name = localName(iri) || iri;
  try {
    name = decodeURIComponent(name);
  } catch {
    /* not an escape: as it is */
  }
  return name.replace(/_/g, ' ');
}

/// An IRI as a link showing its label, the IRI itself on hover (title) and as the target.
export function iriLink(iri, labels, attrs = {}) {
  return h('a', { href: iri, title: iri, rel: 'noreferrer', class: 'iri', 'data-iri': iri, ...attrs }, iriText(iri, labels));
}

/// A status IRI or word as one of Idle, Running, Success, Failure, Halted.
export function statusName(s) {
  const n = s ? localName(s) : 'Idle';
  return ['Running', 'Success', 'Failure', 'Halted'].includes(n) ? n : 'Idle';
}

/// Calls `fn` at most once per `ms`, the last call's arguments winning (trailing edge).
export function throttle(fn, ms) {
  let timer = null;
  let last = 0;
  return () => {
    if (timer) return;
    const wait = Math.max(0, last + ms - performance.now());
    timer = setTimeout(() => {
      timer = null;
      last = performance.now();
      fn();
    }, wait);
  };
}

export function showError(where, err) {
  where.replaceChildren(h('p', { class: 'error' }, String(err?.message ?? err)));
}

export function fmtTime(iso) {
  if (!iso) return '';
  const d = new Date(iso);
  return Number.isNaN(d.getTime()) ? iso : d.toLocaleString();
}
