// The campaigns page: every campaign with its progress, core time and ETA, polled.
'use strict';

// What a spec sweeps, in a line: "/contact/mu_p (3) x /contact/mu_r (2), repeats 3; base
// scenes/quick.json". The whole spec is the cell's tooltip.
function specSummary(spec) {
  if (!spec || typeof spec !== 'object') return '';
  const axes = [];
  for (const key of ['grid', 'zip']) {
    const lists = spec[key];
    if (!lists || typeof lists !== 'object') continue;
    const part = Object.entries(lists).map(
      ([pointer, values]) => pointer + ' (' + (Array.isArray(values) ? values.length : '?') + ')');
    if (part.length) axes.push(key === 'zip' ? 'zip ' + part.join(' + ') : part.join(' x '));
  }
  let text = axes.join(' x ') || 'one scene';
  if (spec.repeats) text += ', repeats ' + spec.repeats;
  if (spec.precision && typeof spec.precision === 'object') {
    text += ', precision ' + spec.precision.statistic + ' ci95 ' + spec.precision.ci95;
  }
  text += '; base ' + (typeof spec.base === 'string' ? spec.base : 'inline scene');
  return text;
}

async function loadCampaigns() {
  const campaigns = await gs.getJson('/api/campaigns');
  const body = gs.clear(document.querySelector('#campaigns tbody'));
  for (const c of campaigns) {
    const link = gs.el('a', { href: '/campaign?id=' + encodeURIComponent(c.id) }, c.name);
    const row = gs.el('tr', { 'data-id': c.id },
      gs.el('td', { class: 'num' }, String(c.id)),
      gs.el('td', { class: 'name' }, link),
      gs.el('td', {}, c.created),
      gs.el('td', { class: 'spec', 'data-field': 'spec',
                    title: c.spec === null ? '' : JSON.stringify(c.spec, null, 1) },
            specSummary(c.spec)),
      gs.el('td', { class: 'num', 'data-field': 'jobs' }, String(c.jobs)),
      gs.el('td', {}, gs.progressBar(c.states, c.jobs)));
    for (const s of ['done', 'running', 'pending', 'failed']) {
      row.appendChild(gs.el('td', { class: 'num', 'data-field': s }, String(c.states[s])));
    }
    row.appendChild(gs.el('td', { class: 'num', 'data-field': 'core_seconds',
                                  title: gs.num(c.core_seconds) + ' core-s' }, gs.duration(c.core_seconds)));
    row.appendChild(gs.el('td', { class: 'num', 'data-field': 'eta' },
                          c.eta_seconds === null ? '' : gs.duration(c.eta_seconds)));
    body.appendChild(row);
  }
  if (campaigns.length === 0) gs.message('no campaigns yet (dem-sweep submit adds one)');
  document.body.setAttribute('data-loaded', 'true');
}

gs.poll(loadCampaigns, 5000);
