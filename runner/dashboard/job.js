// A job's page: its facts, summary, series against strain, files, log tail and scene.
'use strict';

const hash = gs.param('hash');
const FRICTION = ['mu_s', 'mu_e', 'mu_d', 'mu_stored'];

function factsTable(selector, entries) {
  const body = gs.clear(document.querySelector(selector + ' tbody'));
  for (const [k, v] of entries) {
    body.appendChild(gs.el('tr', { 'data-key': k }, gs.el('td', {}, k),
      gs.el('td', { class: typeof v === 'number' ? 'num' : '' },
            typeof v === 'number' ? gs.num(v, 6) : (v === null || v === undefined ? '' : String(v)))));
  }
}

// The scalars of an object, by dotted path (arrays and long lists left out).
function scalars(obj, prefix, out) {
  for (const [k, v] of Object.entries(obj || {})) {
    const path = prefix ? prefix + '.' + k : k;
    if (v !== null && typeof v === 'object') {
      if (!Array.isArray(v)) scalars(v, path, out);
    } else {
      out.push([path, v]);
    }
  }
  return out;
}

function renderSeries(series, scene) {
  const box = gs.clear(document.getElementById('series-plots'));
  const col = new Map(series.columns.map(c => [c.name, c.values]));
  const strain = col.get('strain');
  if (!strain) {
    box.appendChild(gs.el('p', { class: 'muted' }, 'no strain column in the series'));
    return;
  }
  const line = name => ({ label: name, points: col.get(name).map((y, i) => ({ x: strain[i], y })) });
  const present = names => names.filter(n => col.has(n));
  box.appendChild(gs.plot({ title: 'friction', xlabel: 'strain', ylabel: 'mu', lines: true,
                            series: present(FRICTION).map(line) }));
  if (col.has('sigma_n')) {
    const kpa = { label: 'sigma_n', points: col.get('sigma_n').map((y, i) => ({ x: strain[i], y: y / 1000 })) };
    const target = scene && scene.loading ? scene.loading.normal_stress_kpa : undefined;
    box.appendChild(gs.plot({ title: 'sigma_n against its target', xlabel: 'strain', ylabel: 'kPa',
                              lines: true, series: [kpa],
                              hlines: typeof target === 'number' ? [{ y: target, label: 'target ' + target + ' kPa' }] : [] }));
  }
  const ledger = present(['work_in', 'kinetic', 'residual']).concat(
    series.columns.map(c => c.name).filter(n => /^(stored|dissipated|damped)_/.test(n)));
  if (ledger.length) {
    box.appendChild(gs.plot({ title: 'energy ledger by mode', xlabel: 'strain', ylabel: 'J',
                              lines: true, width: 560, height: 340, series: ledger.map(line) }));
  }
}

async function loadJob() {
  if (!hash || !/^[0-9a-f]{64}$/.test(hash)) throw new Error('no job hash in the address');
  const job = await gs.getJson('/api/jobs/' + hash);
  document.getElementById('title').textContent = 'job ' + hash.slice(0, 12);
  const links = gs.clear(document.getElementById('campaign-links'));
  for (const c of job.campaigns) {
    links.appendChild(gs.el('a', { href: '/campaign?id=' + encodeURIComponent(c.id) }, 'campaign ' + c.id));
    links.appendChild(document.createTextNode(' / '));
  }
  factsTable('#job-facts', [['hash', job.hash], ['state', job.state], ['role', job.role],
    ['attempts', job.attempts], ['host', job.host], ['started', job.started], ['finished', job.finished],
    ['exit code', job.exit_code], ['error', job.error], ['code version', job.code_version],
    ['wall s', job.provenance ? job.provenance.wall_seconds : null],
    ['run dir', job.run_dir]].concat(job.campaigns.map(c => ['params of campaign ' + c.id, JSON.stringify(c.params)])));
  factsTable('#summary', job.summary && typeof job.summary === 'object' ? scalars(job.summary, '', []) : []);
  const files = gs.clear(document.getElementById('files'));
  for (const f of job.files) {
    files.appendChild(gs.el('li', {}, gs.el('a', { href: '/api/jobs/' + hash + '/files/' + encodeURIComponent(f.name) }, f.name),
                            ' (' + f.bytes + ' bytes)'));
  }
  document.getElementById('log').textContent = job.log_tail || '';
  document.getElementById('scene').textContent = JSON.stringify(job.scene, null, 1);
  if (job.files.some(f => f.name === 'series.h5')) {
    renderSeries(await gs.getJson('/api/jobs/' + hash + '/series'), job.scene);
  } else {
    gs.clear(document.getElementById('series-plots')).appendChild(gs.el('p', { class: 'muted' }, 'no series.h5 (yet)'));
  }
  document.body.setAttribute('data-loaded', 'true');
  return job.state;
}

// Read again while the job may still change.
(async function refresh() {
  let state = 'pending';
  try {
    gs.message('');
    state = await loadJob();
  } catch (e) {
    gs.message('cannot read: ' + e.message);
  }
  if (state === 'pending' || state === 'running') window.setTimeout(refresh, 5000);
})();
