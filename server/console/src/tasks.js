// SPDX-License-Identifier: MIT
// /ui/tasks: the tasks with state, ticks, begin and end; submit one (JSON, or only a context:
// the reply's specification is shown) and cancel. Writes send the token from the header.
import './common.css';
import { api, fmtTime, h, header, iriLink, iriText, labelsOf, showError } from './common.js';

header('/ui/tasks');
const main = document.getElementById('main');
const FINISHED = ['Succeeded', 'Failed', 'Cancelled'];
const EXAMPLE = JSON.stringify(
  {
    tickRate: 10,
    tree: {
      type: 'Sequence', name: 'root', children: [
        { type: 'Sleep', name: 'wait_a', params: { sleepMs: 500 } },
        { type: 'Sleep', name: 'wait_b', params: { sleepMs: 500 } },
        { type: 'AlwaysSuccess', name: 'done' },
      ],
    },
  },
  null, 2);

const list = h('div', { id: 'task-list' }, h('p', { class: 'muted' }, 'loading…'));
const jsonBox = h('textarea', { id: 'task-json', rows: 14, spellcheck: 'false' });
jsonBox.value = EXAMPLE;
const contextBox = h('input', { id: 'task-context', type: 'text', placeholder: 'e.g. move the lemon to the bowl', size: 40 });
const reply = h('div', { id: 'submit-reply' });

main.append(
  h('h1', {}, 'Tasks'),
  h('div', { class: 'row' },
    h('div', { class: 'panel grow' }, h('h2', {}, 'Submit a task as JSON'), jsonBox,
      h('p', {}, h('button', { id: 'submit-json', onclick: () => submit(jsonBox.value) }, 'Submit JSON'))),
    h('div', { class: 'panel grow' }, h('h2', {}, 'Submit only a context'),
      h('p', { class: 'muted' }, 'The tree comes from the knowledge base; the reply says which experience, concepts and taxonomy path were used.'),
      h('p', {}, contextBox, ' ', h('button', { id: 'submit-context', onclick: () => submit(JSON.stringify({ context: contextBox.value.trim() })) }, 'Submit context')),
      reply)),
  h('div', { class: 'panel' }, h('h2', {}, 'All tasks'), list),
);

/// A taxonomy path ([subject, predicate, object] steps) as labels, each a link with its IRI
/// on hover: "lemon —broader→ citrus —broader→ edible fruit ←broader— apple" (a step whose
/// object is where the path stands is walked down, against its arrow).
function taxonomyPath(path, labels) {
  const out = [];
  let at = null;
  path.forEach(([s, p, o]) => {
    const step = (text) => h('span', { class: 'step', title: p }, text);
    if (s === at) {
      out.push(step(` —${iriText(p, labels)}→ `), iriLink(o, labels));
      at = o;
    } else if (o === at) {
      out.push(step(` ←${iriText(p, labels)}— `), iriLink(s, labels));
      at = s;
    } else {
      out.push(at === null ? '' : ' · ', iriLink(s, labels), step(` —${iriText(p, labels)}→ `), iriLink(o, labels));
      at = o;
    }
  });
  return out;
}

/// The specification's explanation: the experience, the concepts and their taxonomy paths
/// (labels instead of IRIs; the IRIs on hover).
function explanation(spec, labels) {
  const ex = spec.explanation ?? {};
  const concepts = (ex.concepts ?? []).map((c) =>
    h('li', {}, h('b', {}, c.mention ?? ''), ' → ', c.matched ? iriLink(c.matched, labels) : '—', ` (via ${c.via ?? ''})`,
      c.path?.length ? h('div', { class: 'muted taxonomy-path' }, 'taxonomy path: ', taxonomyPath(c.path, labels)) : null));
  const ranking = (ex.experiences ?? []).slice(0, 5).map((e) =>
    h('tr', {}, h('td', {}, e.experience ? iriLink(e.experience, labels) : ''), h('td', {}, String(e.context ?? '')),
      h('td', {}, String(e.score?.toFixed?.(3) ?? e.score ?? '')),
      h('td', {}, (e.matched ?? []).flatMap((m, k) => [k ? ', ' : null, iriLink(m, labels)]))));
  return h('div', { class: 'spec', id: 'specification' },
    h('p', {}, 'Experience: ', h('b', { id: 'spec-experience', title: spec.experience || null }, spec.experience ? iriText(spec.experience, labels) : '—'), ` (method ${spec.method}, decided by ${spec.decidedBy || '—'})`),
    h('p', {}, `Action: ${spec.action ?? ''} · constraints: ${(spec.constraints ?? []).map((c) => `${c.type} ${c.node}`).join(', ')}`),
    h('h3', {}, 'Concepts'), h('ul', { id: 'spec-concepts' }, concepts),
    ranking.length ? h('table', { class: 'grid' }, h('tr', {}, ['experience', 'context', 'score', 'matched'].map((c) => h('th', {}, c))), ranking) : null,
    spec.tree ? h('pre', { class: 'json' }, spec.tree) : null);
}

/// The labels of every IRI a specification's concepts name (none when the read fails: the
/// local names are shown then).
async function specLabels(spec) {
  const iris = [...(spec.explanation?.concepts ?? []).flatMap((c) => [c.matched, ...(c.path ?? []).flat()]),
    ...(spec.explanation?.experiences ?? []).flatMap((e) => e.matched ?? [])];
  return labelsOf(iris).catch(() => new Map());
}

async function submit(body) {
  reply.replaceChildren(h('p', { class: 'muted' }, 'submitting…'));
  try {
    const s = await api('/tasks', { method: 'POST', body });
    reply.replaceChildren(
      h('p', {}, 'Submitted ', h('a', { href: `/ui/tasks/${encodeURIComponent(s.id)}`, id: 'submitted-link' }, s.id), ` (${s.state})`),
      ...(s.specification ? [explanation(s.specification, await specLabels(s.specification))] : []));
    await refresh();
  } catch (e) {
    showError(reply, e);
  }
}

async function cancel(id) {
  try {
    await api(`/tasks/${encodeURIComponent(id)}/cancel`, { method: 'POST' });
  } catch (e) {
    showError(reply, e);
  }
  refresh();
}

let shown = '';
async function refresh() {
  try {
    const tasks = await api('/tasks');
    // Redrawn only when something changed: a button under the pointer stays the same element.
    const text = JSON.stringify(tasks);
    if (text === shown) return;
    shown = text;
    const rows = tasks.slice().reverse().map((t) =>
      h('tr', { 'data-task': t.id },
        h('td', {}, h('a', { href: `/ui/tasks/${encodeURIComponent(t.id)}` }, t.id)),
        h('td', { class: `state state-${t.state}` }, t.state),
        h('td', {}, t.context ?? ''),
        h('td', {}, String(t.ticks)),
        h('td', {}, fmtTime(t.begin)),
        h('td', {}, fmtTime(t.end)),
        h('td', {}, FINISHED.includes(t.state) ? '' : h('button', { onclick: () => cancel(t.id) }, 'Cancel'))));
    list.replaceChildren(
      tasks.length
        ? h('table', { class: 'grid', id: 'tasks' }, h('tr', {}, ['task', 'state', 'context', 'ticks', 'begin', 'end', ''].map((c) => h('th', {}, c))), rows)
        : h('p', { class: 'muted' }, 'no tasks yet'));
  } catch (e) {
    showError(list, e);
  }
}
refresh();
setInterval(refresh, 2000);
