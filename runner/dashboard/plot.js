// Plots drawn as SVG in the page (no library): points with 95 % interval bars, or lines.
// Labels are SVG text nodes (textContent).
'use strict';

const SVG_NS = 'http://www.w3.org/2000/svg';
const PALETTE = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2',
                 '#17becf', '#7f7f7f', '#bcbd22'];

function svgEl(tag, attrs, text) {
  const e = document.createElementNS(SVG_NS, tag);
  for (const [k, v] of Object.entries(attrs || {})) e.setAttribute(k, String(v));
  if (text !== undefined) e.textContent = String(text);
  return e;
}

// About five round tick values over [lo, hi].
function ticks(lo, hi) {
  const span = hi - lo;
  const step0 = Math.pow(10, Math.floor(Math.log10(span / 5)));
  const step = [1, 2, 5, 10].map(m => m * step0).find(s => span / s <= 6);
  const out = [];
  for (let t = Math.ceil(lo / step) * step; t <= hi + step * 1e-9; t += step) {
    out.push(Math.abs(t) < step * 1e-9 ? 0 : t);
  }
  return out;
}

function range(values) {
  const finite = values.filter(v => typeof v === 'number' && Number.isFinite(v));
  if (finite.length === 0) return [0, 1];
  let lo = Math.min(...finite), hi = Math.max(...finite);
  if (lo === hi) { const d = lo === 0 ? 1 : Math.abs(lo) * 0.1; lo -= d; hi += d; }
  const pad = 0.05 * (hi - lo);
  return [lo - pad, hi + pad];
}

// opts: {title, xlabel, ylabel, width, height, lines: bool,
//        series: [{label, points: [{x, y, ci}]}], hlines: [{y, label}]}
// Each point drawn is a circle.pt (markers) or a vertex of a polyline whose data-n says how
// many; every series has data-series (its label).
gs.plot = function (opts) {
  const W = opts.width || 440, H = opts.height || 290;
  const m = { l: 62, r: 12, t: 24, b: 40 };
  const svg = svgEl('svg', { class: 'plot', width: W, height: H, viewBox: `0 0 ${W} ${H}`,
                             'data-title': opts.title || '' });
  const xs = [], ys = [];
  for (const s of opts.series) {
    for (const p of s.points) {
      if (!Number.isFinite(p.x) || !Number.isFinite(p.y)) continue;
      xs.push(p.x);
      ys.push(p.y);
      if (Number.isFinite(p.ci)) { ys.push(p.y - p.ci); ys.push(p.y + p.ci); }
    }
  }
  for (const h of opts.hlines || []) if (Number.isFinite(h.y)) ys.push(h.y);
  const [x0, x1] = range(xs), [y0, y1] = range(ys);
  const X = x => m.l + (x - x0) / (x1 - x0) * (W - m.l - m.r);
  const Y = y => H - m.b - (y - y0) / (y1 - y0) * (H - m.t - m.b);

  svg.appendChild(svgEl('text', { x: m.l, y: 15, 'font-weight': 'bold' }, opts.title || ''));
  for (const t of ticks(x0, x1)) {
    svg.appendChild(svgEl('line', { class: 'grid', x1: X(t), x2: X(t), y1: m.t, y2: H - m.b }));
    svg.appendChild(svgEl('text', { x: X(t), y: H - m.b + 14, 'text-anchor': 'middle' }, gs.num(t, 3)));
  }
  for (const t of ticks(y0, y1)) {
    svg.appendChild(svgEl('line', { class: 'grid', x1: m.l, x2: W - m.r, y1: Y(t), y2: Y(t) }));
    svg.appendChild(svgEl('text', { x: m.l - 4, y: Y(t) + 4, 'text-anchor': 'end' }, gs.num(t, 3)));
  }
  svg.appendChild(svgEl('rect', { class: 'axis', x: m.l, y: m.t, width: W - m.l - m.r, height: H - m.t - m.b }));
  svg.appendChild(svgEl('text', { x: (m.l + W - m.r) / 2, y: H - 6, 'text-anchor': 'middle' }, opts.xlabel || ''));
  svg.appendChild(svgEl('text', { x: 12, y: (m.t + H - m.b) / 2, 'text-anchor': 'middle',
                                  transform: `rotate(-90 12 ${(m.t + H - m.b) / 2})` }, opts.ylabel || ''));

  for (const h of opts.hlines || []) {
    if (!Number.isFinite(h.y)) continue;
    svg.appendChild(svgEl('line', { class: 'target', x1: m.l, x2: W - m.r, y1: Y(h.y), y2: Y(h.y),
                                    stroke: '#000', 'stroke-dasharray': '4 3' }));
    svg.appendChild(svgEl('text', { x: W - m.r - 4, y: Y(h.y) - 4, 'text-anchor': 'end' }, h.label || ''));
  }
  opts.series.forEach((s, i) => {
    const color = PALETTE[i % PALETTE.length];
    const g = svgEl('g', { class: 'series', 'data-series': s.label });
    const pts = s.points.filter(p => Number.isFinite(p.x) && Number.isFinite(p.y));
    if (opts.lines) {
      g.appendChild(svgEl('polyline', { stroke: color, 'data-n': pts.length,
                                        points: pts.map(p => `${X(p.x)},${Y(p.y)}`).join(' ') }));
    } else {
      const sorted = pts.slice().sort((a, b) => a.x - b.x);
      if (sorted.length > 1) {
        g.appendChild(svgEl('polyline', { stroke: color, 'stroke-opacity': 0.4, 'data-n': 0,
                                          points: sorted.map(p => `${X(p.x)},${Y(p.y)}`).join(' ') }));
      }
      for (const p of pts) {
        if (Number.isFinite(p.ci)) {
          g.appendChild(svgEl('line', { class: 'ci', stroke: color, x1: X(p.x), x2: X(p.x),
                                        y1: Y(p.y - p.ci), y2: Y(p.y + p.ci) }));
        }
        const c = svgEl('circle', { class: 'pt', cx: X(p.x), cy: Y(p.y), r: 3.5, fill: color,
                                    'data-x': p.x, 'data-y': p.y, 'data-ci': Number.isFinite(p.ci) ? p.ci : '' });
        c.appendChild(svgEl('title', {}, `${s.label}: ${gs.num(p.x)} -> ${gs.num(p.y)}` +
                                         (Number.isFinite(p.ci) ? ` +- ${gs.num(p.ci)}` : '')));
        g.appendChild(c);
      }
    }
    svg.appendChild(g);
    if (s.label !== undefined && opts.series.length > 1) {
      const legend = svgEl('text', { class: 'legend', x: m.l + 6, y: m.t + 14 + 13 * i }, s.label);
      legend.style.fill = color;
      svg.appendChild(legend);
    }
  });
  return svg;
};
