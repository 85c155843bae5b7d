// SPDX-License-Identifier: MIT
// Rendering: the request of the page's settings, one render in flight at a
// time, the figures and the reproduce line, and the RTL badge.

import { $, state, showError, setImage } from '/state.js';
import { api, jobImage, waitJob, cancelJob } from '/api.js';
import { mapSpec, snapshot, drawMap } from '/mapedit.js';
import { upVector, showBasis } from '/view.js';
import { addShading, drawLightDial } from '/shade.js';

export function viewRequest() {
  if (!state.volume) throw new Error('open a volume first');
  const q = $('quality').value;
  const req = {
    volume: state.volume,
    map: mapSpec(),
    engine: q === 'maximum' ? 'software' : $('engine').value,
    quality: q,
    rounding: $('rounding').value,
    skip: $('skip').checked,
    scale: Number($('scale').value),
    filter: $('filter').value,
    finish: $('finish').value,
  };
  if (q === 'custom') req.bits = Number($('bits').value);
  if (req.engine === $('engine').value && $('core').value) req.core = $('core').value;
  // An axis picture is turned to the up (docs/DATAPATH.md "World-space
  // views"), so that a drag from it starts at its own angles.
  if (state.view.axis) {
    req.dir = state.view.axis;
    req.up = upVector();
  } else if (state.view.name) {
    req.view = { name: state.view.name };
  } else {
    req.view = { az: state.view.az, el: state.view.el };
    if ($('up').value !== 'auto') req.view.up = upVector();
  }
  // A finer step at an angle (an axis picture samples every voxel).
  const step = Number($('step').value);
  if (!state.view.axis && step !== 1) {
    if (!(step >= 0.0625 && step <= 1)) throw new Error(`step '${$('step').value}': must be 1/16 .. 1`);
    req.step = step;
  }
  const bbox = $('bbox').value.trim();
  if (bbox) req.bbox = bbox;
  const bg = $('background').value;
  req.background = [1, 3, 5].map((i) => parseInt(bg.slice(i, i + 2), 16));
  const center = $('center').value.trim();
  if (center) {
    const parts = center.split(',').map(Number);
    if (parts.length !== 2 || parts.some((x) => !Number.isFinite(x))) {
      throw new Error(`centre '${center}': expected cx,cy`);
    }
    req.center = parts;
  }
  return addShading(req);
}

export function setBadge(kind, text) {
  const b = $('badge');
  b.className = 'badge badge-' + kind;
  b.textContent = text;
  state.badge = kind;
  b.dataset.state = kind;
}

let renderSeq = 0;

// One render at a time: a request made while one is in flight waits for it,
// and only the latest view is sent next (a drag asks for many). render()
// resolves when a render of the settings at the time of the call (or later
// ones) is shown; errors are shown on the page.
export const pump = { busy: null, again: false };

export function render() {
  pump.again = true;
  // A button or Apply makes the picture in flight stale: stop it. A drag's
  // frames are let finish, so that the picture keeps turning.
  if (!state.rotate && state.renderJob) cancelJob(state.renderJob);
  if (!pump.busy) pump.busy = runPump();
  return pump.busy;
}

async function runPump() {
  try {
    while (pump.again) {
      pump.again = false;
      try {
        await renderOnce();
      } catch (e) {
        showError(e);
        if (!state.rotate) setBadge('none', 'RTL vs software: ' + e.message);
      }
    }
  } finally {
    // In the same turn as the last check of `again`: no request is lost.
    pump.busy = null;
  }
}

async function renderOnce() {
  showError(null);
  const req = viewRequest();
  const seq = ++renderSeq;
  await cancelJob(state.compareJob);
  state.compareJob = null;
  const { job } = await api('POST', '/api/render', req);
  if (!state.rotate) setBadge('busy', 'RTL vs software: waiting for the render');
  state.renderJob = job;
  $('cancel').disabled = false;
  const j = await waitJob(job, (p) => {
    $('bar-fill').style.width = (100 * p.progress).toFixed(1) + '%';
    $('stage').textContent = p.state === 'running' ? `${p.stage} ${(100 * p.progress).toFixed(0)}%` : p.state;
  });
  $('cancel').disabled = true;
  state.renderJob = null;
  if (j.state !== 'done') {
    if (j.state === 'error') showError(new Error(j.message));
    setBadge('none', 'RTL vs software: ' + j.state);
    return;
  }
  const r = j.result;
  state.applied = snapshot();
  // The editor is drawn when its page is shown (a drag's frames skip it).
  if (!$('map-page').classList.contains('hidden')) drawMap();
  const img = $('image');
  const url = await jobImage(job);
  await new Promise((resolve) => {
    img.onload = resolve;
    img.onerror = resolve;
    setImage(img, url);
  });
  img.dataset.job = String(job);
  img.classList.add('shown');
  $('image-placeholder').classList.add('hidden');
  state.lastRender = { job, result: r, req, seq };
  ++state.renders;
  showBasis(r.basis);
  drawLightDial();
  const view = r.view ? (r.view.name ? `view ${r.view.name}` : `view ${r.view.az},${r.view.el}`) : r.dir;
  const rate = r.samples_per_second ? (r.samples_per_second / 1e6).toFixed(1) + ' M samples/s' : '';
  let s = `${r.engine}${r.core ? ' core ' + r.core : ''}, ${r.quality}${r.bits ? ' ' + r.bits + ' bits ' + r.rounding : ''}, ${view}, ` +
          `${r.width} x ${r.height} (shown ${r.image_width} x ${r.image_height})\n` +
          `${r.samples_visited} of ${r.samples_total} samples in ${(r.seconds * 1000).toFixed(1)} ms ${rate}`;
  if (r.mode && r.mode !== 'composite') s += `, ${r.mode}`;
  if (r.shade) {
    const l = r.light && !r.light.headlight ? `light ${r.light.az},${r.light.el}` : 'headlight';
    s += `, shaded (${l})`;
  }
  if (r.gradient_opacity && r.gradient_opacity !== 'none') s += `, gradient opacity ${r.gradient_opacity}`;
  if (r.engine === 'rtl') s += `\nbus: ${r.bus_writes} writes, ${r.bus_reads} reads, ${r.cycles} cycles`;
  s += '\n' + reproduceLine(r, req);
  $('stats').textContent = s;
  $('notice').textContent = r.notice || '';
  document.body.dataset.renderJob = String(job);
  // While the picture is dragged, or another frame is wanted, the badge waits.
  if (!state.rotate && !pump.again) compareLast();
}

// The `vrc render` command (run in the root) that gives the picture shown,
// naming the map it used: the file; for a preset, the `vrc map preset`
// command that writes it (or no --map at all for the auto map, gray over the
// volume's own window); for curves edited here, the file they were saved to,
// or a note that they must be saved first.
function reproduceLine(r, req) {
  const m = r.map_cli || { args: ['--map', 'MAP.vmt'] };
  let args = m.args;
  let before = m.prepare ? m.prepare + ' &&\n' : '';
  let note = '';
  const fit = state.volumeInfo && state.volumeInfo.fit ? state.volumeInfo.fit.auto_window : null;
  if (m.edited) {
    if (state.saved && state.saved.spec === JSON.stringify(req.map)) {
      args = ['--map', state.saved.name];
    } else {
      note = `\n(the map was edited here and not saved: Save map, then name its file for MAP.vmt)`;
    }
  } else if (req.map.preset === 'gray' && fit && m.window === `${fit.lo}:${fit.hi}`) {
    // vrc render without --map fits the same map itself.
    args = [];
    before = '';
    note = `\n(no --map: the auto map, gray over the volume's window ${m.window})`;
  }
  return `${before}vrc render ${[r.volume, ...args, ...r.cli].join(' ')}${note}`;
}

// The badge for the picture shown: the same view on both engines.
export function compareLast() {
  const last = state.lastRender;
  if (!last || last.seq !== renderSeq) return;
  compare(last.req, last.seq).catch((e) => setBadge('none', 'RTL vs software: ' + e.message));
}

async function compare(req, seq) {
  if (req.quality === 'maximum') {
    setBadge('none', 'RTL vs software: n/a at maximum quality');
    return;
  }
  setBadge('busy', 'RTL vs software: comparing...');
  const { job } = await api('POST', '/api/compare', req);
  state.compareJob = job;
  const j = await waitJob(job, (p) => {
    if (p.state === 'running' && !state.rotate) setBadge('busy', `RTL vs software: comparing ${(100 * p.progress).toFixed(0)}%`);
  });
  if (seq !== renderSeq || state.rotate) return;
  state.compareJob = null;
  if (j.state !== 'done') {
    setBadge('none', 'RTL vs software: ' + (j.message || j.state));
    return;
  }
  const r = j.result;
  if (!r.available) setBadge('none', 'RTL vs software: ' + r.message);
  else if (r.equal) setBadge('ok', `RTL = software: all ${r.pixels} pixels identical`);
  else setBadge('bad', `RTL \u2260 software: ${r.differing} of ${r.pixels} pixels differ`);
  $('badge').dataset.job = String(job);
}
