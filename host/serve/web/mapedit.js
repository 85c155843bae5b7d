// SPDX-License-Identifier: MIT
// The map page: the curve editor of the four components, the presets, and
// the volume's histogram under them on the same value axis.

import { $, state, COMPONENTS, COLORS, clone, showError, fileValue } from '/state.js';
import { api } from '/api.js';
import { listFiles } from '/files.js';
import { render } from '/render.js';

export async function loadBase(base) {
  const m = await api('POST', '/api/map', { bits: state.bits, map: base });
  state.base = base;
  state.points = m.points;
  state.curves = Object.assign({ values: m.values }, m.curves);
  state.exact = m.exact;
  state.max = m.max;
  state.size = m.size;
  state.edited = new Set();
  drawMap();
}

export function mapSpec() {
  const spec = clone(state.base);
  if (state.edited.size) {
    spec.edits = {};
    for (const c of COMPONENTS) if (state.edited.has(c)) spec.edits[c] = state.points[c];
  }
  return spec;
}

export function snapshot() {
  return { base: clone(state.base), points: clone(state.points), curves: state.curves,
           exact: clone(state.exact), edited: [...state.edited] };
}

function restore() {
  const s = state.applied;
  if (!s) return;
  state.base = clone(s.base);
  state.points = clone(s.points);
  state.curves = s.curves;
  state.exact = clone(s.exact);
  state.edited = new Set(s.edited);
  drawMap();
}

const MARGIN = { left: 34, right: 10, top: 10, bottom: 40 };

export function plotBox(canvas) {
  return { x0: MARGIN.left, x1: canvas.width - MARGIN.right,
           y0: MARGIN.top, y1: canvas.height - MARGIN.bottom };
}

export function valueToX(v, box) {
  return box.x0 + (v / Math.max(state.size - 1, 1)) * (box.x1 - box.x0);
}
function xToValue(x, box) {
  return Math.round(((x - box.x0) / (box.x1 - box.x0)) * (state.size - 1));
}
export function levelToY(l, c, box) {
  return box.y1 - (l / state.max[c]) * (box.y1 - box.y0);
}
function yToLevel(y, c, box) {
  return Math.round(((box.y1 - y) / (box.y1 - box.y0)) * state.max[c]);
}

// The level of component c at value v, as the server will compute it.
function levelAt(c, v) {
  if (state.edited.has(c) || state.exact[c]) {
    const p = state.points[c];
    if (v <= p[0][0]) return p[0][1];
    for (let i = 1; i < p.length; ++i) {
      if (v <= p[i][0]) {
        const [v0, l0] = p[i - 1], [v1, l1] = p[i];
        return Math.floor((2 * (l0 * (v1 - v) + l1 * (v - v0)) + (v1 - v0)) / (2 * (v1 - v0)));
      }
    }
    return p[p.length - 1][1];
  }
  // The sampled base curve, nearest sample.
  const vals = state.curves.values;
  let lo = 0, hi = vals.length - 1;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (vals[mid] < v) lo = mid + 1; else hi = mid;
  }
  return state.curves[c][lo];
}

export function drawMap() {
  const canvas = $('map-canvas');
  const g = canvas.getContext('2d');
  g.clearRect(0, 0, canvas.width, canvas.height);
  if (!state.points) return;
  const box = plotBox(canvas);
  g.strokeStyle = '#ddd';
  g.lineWidth = 1;
  for (let i = 0; i <= 4; ++i) {
    const y = box.y0 + (i / 4) * (box.y1 - box.y0);
    g.beginPath(); g.moveTo(box.x0, y); g.lineTo(box.x1, y); g.stroke();
    const x = box.x0 + (i / 4) * (box.x1 - box.x0);
    g.beginPath(); g.moveTo(x, box.y0); g.lineTo(x, box.y1); g.stroke();
  }
  g.fillStyle = '#555';
  g.font = '10px sans-serif';
  g.fillText(fileValue(0), box.x0 - 4, box.y1 + 12);
  const top = fileValue(state.size - 1);
  g.fillText(top, box.x1 - 6 * top.length, box.y1 + 12);
  g.fillText('max', 4, box.y0 + 8);
  const cols = box.x1 - box.x0;
  // The other components first, thin; the selected one on top with handles.
  const order = COMPONENTS.filter((c) => c !== state.comp).concat([state.comp]);
  for (const c of order) {
    g.strokeStyle = COLORS[c];
    g.globalAlpha = c === state.comp ? 1 : 0.45;
    g.lineWidth = c === state.comp ? 2 : 1;
    g.beginPath();
    for (let i = 0; i <= cols; ++i) {
      const v = Math.round((i / cols) * (state.size - 1));
      const y = levelToY(levelAt(c, v), c, box);
      if (i === 0) g.moveTo(box.x0 + i, y); else g.lineTo(box.x0 + i, y);
    }
    g.stroke();
  }
  g.globalAlpha = 1;
  const c = state.comp;
  for (const [v, l] of state.points[c]) {
    const x = valueToX(v, box), y = levelToY(l, c, box);
    g.fillStyle = '#fff';
    g.strokeStyle = COLORS[c];
    g.lineWidth = 2;
    g.beginPath(); g.arc(x, y, 5, 0, 2 * Math.PI); g.fill(); g.stroke();
  }
  // The colour and opacity strips, as the paper's options page drew them.
  const sy = box.y1 + 18;
  for (let i = 0; i < cols; ++i) {
    const v = Math.round((i / cols) * (state.size - 1));
    g.fillStyle = `rgb(${levelAt('r', v)},${levelAt('g', v)},${levelAt('b', v)})`;
    g.fillRect(box.x0 + i, sy, 1, 9);
    const o = Math.round((levelAt('a', v) / 128) * 255);
    g.fillStyle = `rgb(${o},${o},${o})`;
    g.fillRect(box.x0 + i, sy + 10, 1, 9);
  }
  const dirty = JSON.stringify(snapshot().points) !== JSON.stringify(state.applied && state.applied.points) ||
                JSON.stringify(state.base) !== JSON.stringify(state.applied && state.applied.base);
  const name = state.base.path ? state.base.path : 'preset ' + state.base.preset;
  $('map-state').textContent = `${name}${state.edited.size ? ', edited ' + [...state.edited].join('') : ''}` +
                               (dirty ? ' (not applied)' : '');
}

function canvasPoint(ev, canvas) {
  const r = canvas.getBoundingClientRect();
  return { x: (ev.clientX - r.left) * (canvas.width / r.width),
           y: (ev.clientY - r.top) * (canvas.height / r.height) };
}

function nearestPoint(p, box) {
  const pts = state.points[state.comp];
  let best = -1, bestD = 9 * 9;
  pts.forEach(([v, l], i) => {
    const dx = valueToX(v, box) - p.x, dy = levelToY(l, state.comp, box) - p.y;
    const d = dx * dx + dy * dy;
    if (d <= bestD) { best = i; bestD = d; }
  });
  return best;
}

function clampPoint(i, v, l) {
  const c = state.comp, pts = state.points[c];
  const lo = i > 0 ? pts[i - 1][0] + 1 : 0;
  const hi = i < pts.length - 1 ? pts[i + 1][0] - 1 : state.size - 1;
  return [Math.min(Math.max(v, lo), hi), Math.min(Math.max(l, 0), state.max[c])];
}

// Moving a point makes the component's points the truth for its curve.
function markEdited(c) {
  if (!state.edited.has(c) && !state.exact[c]) {
    // The points were only an approximation: keep the base's sampled curve
    // out of it from now on.
    state.exact[c] = true;
  }
  state.edited.add(c);
}

export function setupMapEditor() {
  const canvas = $('map-canvas');
  canvas.addEventListener('pointerdown', (ev) => {
    if (!state.points) return;
    const box = plotBox(canvas), p = canvasPoint(ev, canvas);
    const i = nearestPoint(p, box);
    if (i < 0) return;
    state.drag = { index: i };
    canvas.setPointerCapture(ev.pointerId);
    ev.preventDefault();
  });
  canvas.addEventListener('pointermove', (ev) => {
    if (!state.drag) return;
    const box = plotBox(canvas), p = canvasPoint(ev, canvas);
    const i = state.drag.index;
    state.points[state.comp][i] = clampPoint(i, xToValue(p.x, box), yToLevel(p.y, state.comp, box));
    markEdited(state.comp);
    drawMap();
  });
  const end = () => { state.drag = null; };
  canvas.addEventListener('pointerup', end);
  canvas.addEventListener('pointercancel', end);
  canvas.addEventListener('dblclick', (ev) => {
    if (!state.points) return;
    const box = plotBox(canvas), p = canvasPoint(ev, canvas);
    const c = state.comp, pts = state.points[c];
    const i = nearestPoint(p, box);
    if (i >= 0) {
      if (pts.length > 1) pts.splice(i, 1);
    } else {
      const v = Math.min(Math.max(xToValue(p.x, box), 0), state.size - 1);
      const l = Math.min(Math.max(yToLevel(p.y, c, box), 0), state.max[c]);
      if (pts.some(([pv]) => pv === v)) return;
      pts.push([v, l]);
      pts.sort((a, b) => a[0] - b[0]);
    }
    markEdited(c);
    drawMap();
  });
  for (const r of document.querySelectorAll('input[name=comp]')) {
    r.addEventListener('change', () => { state.comp = r.value; drawMap(); });
  }
  $('reset').addEventListener('click', async () => {
    try {
      const m = await api('POST', '/api/map', { bits: state.bits, map: { preset: 'gray' } });
      state.points[state.comp] = m.points[state.comp];
      markEdited(state.comp);
      drawMap();
    } catch (e) { showError(e); }
  });
  $('apply').addEventListener('click', () => render());
  $('restore').addEventListener('click', restore);
  $('save').addEventListener('click', async () => {
    try {
      const name = $('save-name').value.trim();
      const spec = mapSpec();
      await api('POST', '/api/map/save', { path: name, bits: state.bits, map: spec });
      state.saved = { name, spec: JSON.stringify(spec) };
      $('save-state').textContent = 'saved ' + name;
      await listFiles();
    } catch (e) { $('save-state').textContent = e.message; }
  });
  $('hist-log').addEventListener('change', drawHistogram);
}

// A button a preset the server has (/api/info), each loading it over the
// whole value range.
export function buildPresetButtons() {
  const box = $('presets');
  box.innerHTML = '';
  for (const p of (state.info ? state.info.presets : ['gray', 'spectral'])) {
    const b = document.createElement('button');
    b.type = 'button';
    b.id = 'preset-' + p;
    b.textContent = p.charAt(0).toUpperCase() + p.slice(1);
    b.addEventListener('click', () => loadBase({ preset: p }).catch(showError));
    box.appendChild(b);
  }
}

export async function loadHistogram() {
  state.histogram = await api('GET', '/api/histogram?bins=256&path=' + encodeURIComponent(state.volume));
  drawHistogram();
}

export function drawHistogram() {
  const canvas = $('hist-canvas');
  const g = canvas.getContext('2d');
  g.clearRect(0, 0, canvas.width, canvas.height);
  const h = state.histogram;
  if (!h) return;
  const box = { x0: MARGIN.left, x1: canvas.width - MARGIN.right, y0: 6, y1: canvas.height - 14 };
  const log = $('hist-log').checked;
  const f = (n) => (log ? Math.log10(1 + n) : n);
  let top = 0;
  for (const [, , n] of h.bins) top = Math.max(top, f(n));
  const range = 2 ** h.bits;
  g.fillStyle = '#3060a0';
  for (const [lo, hi, n] of h.bins) {
    if (!n) continue;
    const x0 = box.x0 + (lo / range) * (box.x1 - box.x0);
    const x1 = box.x0 + ((hi + 1) / range) * (box.x1 - box.x0);
    const y = box.y1 - (f(n) / top) * (box.y1 - box.y0);
    g.fillRect(x0, y, Math.max(x1 - x0, 1), box.y1 - y);
  }
  g.strokeStyle = '#888';
  g.beginPath(); g.moveTo(box.x0, box.y1); g.lineTo(box.x1, box.y1); g.stroke();
  g.fillStyle = '#555';
  g.font = '10px sans-serif';
  g.fillText('histogram' + (log ? ' (log)' : ''), box.x0 + 4, box.y0 + 10);
  $('hist-info').textContent = `${h.total} voxels, values ${fileValue(h.min)} .. ${fileValue(h.max)}`;
}
