// A campaign's page: friction against a chosen swept parameter, grouped by another, with
// the 95 % intervals of results_by_point; the jobs table; the failures. Polled.
'use strict';

const STATISTICS = ['mu_s', 'mu_e', 'mu_d', 'mu_stored'];
const SEED = 'specimen.seed';
const MAX_ROWS = 500;  // table rows drawn: 10,000 take seconds to lay out
const view = { campaign: null, points: null, jobs: null, sortKey: 'hash', sortDir: 1 };
const id = gs.param('id');

function numeric(v) { return typeof v === 'number' && Number.isFinite(v); }

// The swept parameters a point has (results_by_point names them as results_by_params).
function pointParams() {
  return view.campaign.swept.map(s => s.column).filter(c => c && c !== SEED &&
                                                      view.points.columns.includes(c));
}

function fillSelect(select, options, keep) {
  const old = select.value;
  gs.clear(select);
  for (const o of options) select.appendChild(gs.el('option', { value: o.value }, o.label));
  if (keep && options.some(o => o.value === old)) select.value = old;
}

function renderProgress() {
  const c = view.campaign;
  document.getElementById('title').textContent = c.name;
  document.title = c.name + ' - gransweep';
  const box = gs.clear(document.getElementById('progress'));
  box.appendChild(gs.progressBar(c.states, c.jobs));
  const parts = gs.STATES.map(s => gs.el('span', { 'data-field': s }, c.states[s] + ' ' + s));
  const line = gs.el('p', { id: 'counts' }, String(c.jobs) + ' jobs: ');
  parts.forEach((p, i) => { if (i) line.appendChild(document.createTextNode(', ')); line.appendChild(p); });
  line.appendChild(document.createTextNode('; core time ' + gs.duration(c.core_seconds) +
                   (c.eta_seconds === null ? '' : '; ETA ' + gs.duration(c.eta_seconds))));
  box.appendChild(line);
  document.getElementById('spec').textContent = JSON.stringify(c.spec, null, 1);
}

function renderPlots() {
  const params = pointParams();
  const xSel = document.getElementById('x-param'), gSel = document.getElementById('group-param');
  fillSelect(xSel, params.map(p => ({ value: p, label: p })), true);
  const x = xSel.value;
  const others = params.filter(p => p !== x);
  const firstFill = gSel.options.length === 0;
  fillSelect(gSel, [{ value: '', label: '(none)' }].concat(
    others.map(p => ({ value: p, label: p }))), true);
  if (firstFill && others.length) gSel.value = others[0];  // grouped by default when it can be
  const group = gSel.value;
  const box = gs.clear(document.getElementById('plots'));
  const rows = view.points.rows.map(r => r);
  if (!x) {
    box.appendChild(gs.el('p', { class: 'muted' }, 'no swept parameter but the seed: nothing to plot against'));
  }
  let drawn = 0;
  for (const stat of STATISTICS) {
    if (!x || !rows.some(r => numeric(r[stat + '_mean']))) continue;  // e.g. free runs
    drawn++;
    const groups = new Map();
    for (const r of rows) {
      const key = group ? JSON.stringify(r[group]) : '';
      if (!groups.has(key)) groups.set(key, []);
      groups.get(key).push({ x: r[x], y: r[stat + '_mean'], ci: r[stat + '_ci95'] });
    }
    const series = [...groups.entries()].sort().map(([k, pts]) => ({
      label: group ? group + ' = ' + k : stat, points: pts.filter(p => numeric(p.x)) }));
    box.appendChild(gs.plot({ title: stat, xlabel: x, ylabel: stat + ' (mean, 95 % interval)', series }));
  }
  if (x && !drawn) box.appendChild(gs.el('p', { class: 'muted' }, 'no friction statistics in the done runs yet'));
}

function jobColumns() {
  const swept = view.campaign.swept.map(s => ({ key: 'param:' + s.pointer, label: s.column || s.pointer,
                                                value: j => j.params ? j.params[s.pointer] : null }));
  const plain = (key, label) => ({ key, label: label || key, value: j => j[key] });
  return [plain('hash'), plain('state'), plain('attempts'), plain('wall_seconds', 'wall s')]
    .concat(swept)
    .concat([plain('inertial_number', 'I'), plain('energy_balance_error', 'balance error'),
             plain('regime'), plain('mu_s_mean'), plain('error')]);
}

function compare(a, b) {
  if (a === b) return 0;
  if (a === null || a === undefined) return 1;
  if (b === null || b === undefined) return -1;
  if (typeof a === 'number' && typeof b === 'number') return a - b;
  return String(a) < String(b) ? -1 : 1;
}

function renderJobs() {
  const columns = jobColumns();
  const head = gs.clear(document.querySelector('#jobs thead'));
  const hr = gs.el('tr');
  for (const c of columns) {
    const sorted = view.sortKey === c.key ? (view.sortDir > 0 ? ' sorted-asc' : ' sorted-desc') : '';
    const th = gs.el('th', { class: 'sortable' + sorted, 'data-key': c.key }, c.label);
    th.addEventListener('click', () => {
      view.sortDir = view.sortKey === c.key ? -view.sortDir : 1;
      view.sortKey = c.key;
      renderJobs();
    });
    hr.appendChild(th);
  }
  head.appendChild(hr);
  const state = document.getElementById('state-filter').value;
  const text = document.getElementById('text-filter').value.toLowerCase();
  const sortCol = columns.find(c => c.key === view.sortKey) || columns[0];
  const cellText = (c, j) => {
    const v = c.value(j);
    if (c.key === 'error') return v ? String(v).split('\n')[0] : '';
    return v === null || v === undefined ? '' : (typeof v === 'number' ? gs.num(v) : String(v));
  };
  const shown = view.jobs.jobs
    .filter(j => !state || j.state === state)
    .filter(j => !text || columns.some(c => cellText(c, j).toLowerCase().includes(text)))
    .sort((a, b) => view.sortDir * compare(sortCol.value(a), sortCol.value(b)));
  const body = document.querySelector('#jobs tbody');
  const fresh = document.createElement('tbody');
  for (const j of shown.slice(0, MAX_ROWS)) {
    const tr = gs.el('tr', { 'data-hash': j.hash, 'data-state': j.state });
    for (const c of columns) {
      const v = c.value(j);
      const td = gs.el('td', { class: typeof v === 'number' ? 'num' : '', 'data-key': c.key });
      if (c.key === 'hash') {
        td.appendChild(gs.el('a', { href: '/job?hash=' + encodeURIComponent(j.hash) }, j.hash.slice(0, 12)));
      } else {
        td.textContent = cellText(c, j);
        if (c.key === 'state') td.className = 'state-' + j.state;
      }
      tr.appendChild(td);
    }
    fresh.appendChild(tr);
  }
  body.replaceWith(fresh);
  document.getElementById('jobs-shown').textContent = shown.length + ' of ' + view.jobs.jobs.length + ' jobs' +
    (shown.length > MAX_ROWS ? ' (the first ' + MAX_ROWS + ' drawn: filter or sort to see others)' : '');
}

function renderFailures() {
  const box = gs.clear(document.getElementById('failures'));
  const failed = view.campaign.failed_listed;
  if (failed.length === 0) box.appendChild(gs.el('p', { class: 'muted' }, 'none'));
  for (const f of failed) {
    box.appendChild(gs.el('div', { class: 'failure', 'data-hash': f.hash },
      gs.el('a', { href: '/job?hash=' + encodeURIComponent(f.hash) }, f.hash.slice(0, 12)),
      ' exit ' + (f.exit_code === null ? '(none)' : f.exit_code),
      gs.el('pre', { class: 'error' }, f.error || ''),
      f.log_tail ? gs.el('pre', { class: 'log-tail' }, f.log_tail) : null));
  }
}

async function loadCampaign() {
  if (!id || !/^[0-9]+$/.test(id)) throw new Error('no campaign id in the address');
  const base = '/api/campaigns/' + id;
  const [campaign, points, jobs] = await Promise.all(
    [gs.getJson(base), gs.getJson(base + '/points'), gs.getJson(base + '/jobs')]);
  Object.assign(view, { campaign, points, jobs });
  renderProgress();
  renderPlots();
  renderJobs();
  renderFailures();
  document.body.setAttribute('data-loaded', 'true');
}

document.getElementById('x-param').addEventListener('change', renderPlots);
document.getElementById('group-param').addEventListener('change', renderPlots);
document.getElementById('state-filter').addEventListener('change', renderJobs);
document.getElementById('text-filter').addEventListener('input', renderJobs);
gs.poll(loadCampaign, 5000);
