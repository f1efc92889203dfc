// Shared by the dashboard's pages. Every string from the database (names, specs, scenes,
// errors, logs) goes into the page as text (textContent, text nodes): never as markup.
'use strict';

const gs = {};

// An element with attributes and children; a string child becomes a text node.
gs.el = function (tag, attrs, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v !== null && v !== undefined) e.setAttribute(k, String(v));
  }
  for (const c of children) {
    if (c === null || c === undefined) continue;
    e.appendChild(c instanceof Node ? c : document.createTextNode(String(c)));
  }
  return e;
};

gs.clear = function (node) {
  while (node.firstChild) node.removeChild(node.firstChild);
  return node;
};

gs.getJson = async function (url) {
  const r = await fetch(url, { cache: 'no-store', credentials: 'same-origin' });
  if (!r.ok) {
    let message = r.status + ' ' + r.statusText;
    try { message = (await r.json()).error || message; } catch (e) { /* not JSON */ }
    throw new Error(message);
  }
  return r.json();
};

// Numbers as people read them: four significant digits, integers whole.
gs.num = function (v, digits) {
  if (v === null || v === undefined || v === '') return '';
  if (typeof v !== 'number') return String(v);
  if (Number.isInteger(v)) return String(v);
  return Number(v.toPrecision(digits || 4)).toString();
};

gs.duration = function (seconds) {
  if (seconds === null || seconds === undefined) return '';
  const s = Math.round(seconds);
  if (s < 120) return s + ' s';
  if (s < 7200) return Math.round(s / 60) + ' min';
  if (s < 172800) return (s / 3600).toFixed(1) + ' h';
  return (s / 86400).toFixed(1) + ' d';
};

gs.param = function (name) {
  return new URLSearchParams(window.location.search).get(name);
};

gs.message = function (text) {
  const m = document.getElementById('message');
  if (m) m.textContent = text || '';
};

gs.stamp = function () {
  const u = document.getElementById('updated');
  if (u) u.textContent = 'updated ' + new Date().toLocaleTimeString();
};

// Calls load() now and again period ms after each load ends (never two at once), or
// three times as long as the last load took on a large campaign. The database is read
// afresh by each request.
gs.poll = function (load, period) {
  const run = async () => {
    const start = performance.now();
    try {
      gs.message('');
      await load();
      gs.stamp();
    } catch (e) {
      gs.message('cannot read: ' + e.message);
    }
    const took = performance.now() - start;
    window.setTimeout(run, Math.max(period || 5000, 3 * took));
  };
  run();
};

gs.STATES = ['done', 'running', 'pending', 'failed', 'cancelled'];

// A progress bar of the job counts by state.
gs.progressBar = function (states, jobs) {
  const bar = gs.el('div', { class: 'bar', title: gs.STATES.map(s => states[s] + ' ' + s).join(', ') });
  for (const s of gs.STATES) {
    if (!states[s] || !jobs) continue;
    const part = gs.el('span', { class: s, 'data-state': s });
    part.style.width = (100 * states[s] / jobs) + '%';  // CSSOM, allowed by the CSP
    bar.appendChild(part);
  }
  return bar;
};
