// SPDX-License-Identifier: MIT
// The page of `vrc serve`: the 1998 application's main window (the render),
// its options window (render page, map editor with histogram, analysis), over
// the JSON API of host/serve/server.cc. No libraries, no requests to anywhere else.
// This module starts the page; each part of it is a module of its own (state,
// api, files, mapedit, view, render, shade, analysis), embedded in the binary alike.

import { $, state, showError } from '/state.js';
import { api, cancelJob } from '/api.js';
import { listFiles, openVolume } from '/files.js';
import { setupMapEditor, buildPresetButtons, drawMap, drawHistogram, mapSpec, plotBox, valueToX, levelToY } from '/mapedit.js';
import { setupTypedView, setupRotate, showView, setAxis, setNamed } from '/view.js';
import { render, pump } from '/render.js';
import { analyse } from '/analysis.js';
import { setupShading, fillShading } from '/shade.js';

// The engine and core lists, from the server's engine table (/api/info
// engine_table, the registry's): the page names no engine itself.
function fillEngines(table) {
  const sel = $('engine');
  sel.textContent = '';
  for (const e of table) {
    const o = document.createElement('option');
    o.value = e.name;
    o.textContent = e.name;
    o.title = e.summary;
    sel.appendChild(o);
  }
  showCores();
}

function showCores() {
  const table = (state.info && state.info.engine_table) || [];
  const e = table.find((x) => x.name === $('engine').value);
  const sel = $('core');
  const keep = sel.value;
  sel.textContent = '';
  for (const c of (e && e.cores) || []) {
    const o = document.createElement('option');
    o.value = c.name;
    o.textContent = c.widths.length ? c.name : `${c.name} (not built)`;
    o.title = c.summary;
    sel.appendChild(o);
  }
  if ([...sel.options].some((o) => o.value === keep)) sel.value = keep;
  sel.disabled = !sel.options.length || $('quality').value === 'maximum';
}

function setupRenderPage() {
  setupTypedView();
  $('engine').addEventListener('change', showCores);
  for (const b of document.querySelectorAll('.dir')) {
    b.addEventListener('click', () => {
      setAxis(b.dataset.dir);
      if (state.volume) render();
    });
  }
  for (const b of document.querySelectorAll('.named')) {
    b.addEventListener('click', () => {
      setNamed(b.dataset.name);
      if (state.volume) render();
    });
  }
  $('up').addEventListener('change', () => { if (state.volume) render(); });
  $('step').addEventListener('change', () => { if (state.volume && !state.view.axis) render(); });
  $('quality').addEventListener('change', () => {
    const q = $('quality').value;
    $('bits').disabled = q !== 'custom';
    $('engine').disabled = q === 'maximum';
    showCores();
    $('rounding').disabled = q === 'maximum';
    if (q === 'standard') $('bits').value = 12;
  });
  $('render').addEventListener('click', () => render());
  for (const t of document.querySelectorAll('.tab')) {
    t.addEventListener('click', () => {
      for (const o of document.querySelectorAll('.tab')) o.classList.toggle('active', o === t);
      for (const p of document.querySelectorAll('.page')) p.classList.toggle('hidden', p.id !== t.dataset.tab);
      if (t.dataset.tab === 'map-page') { drawMap(); drawHistogram(); }
    });
  }
}

async function start() {
  setupRenderPage();
  setupShading();
  setupMapEditor();
  setupRotate();
  showView();
  $('open').addEventListener('click', () => openVolume().catch(showError));
  $('refresh').addEventListener('click', () => listFiles().catch(showError));
  $('cancel').addEventListener('click', () => cancelJob(state.renderJob));
  $('analyse').addEventListener('click', () => analyse().catch((e) => { $('an-error').textContent = e.message; }));
  $('an-cancel').addEventListener('click', () => cancelJob(state.analysisJob));
  try {
    state.client = (await api('POST', '/api/session', {})).client;
    state.info = await api('GET', '/api/info');
    fillEngines(state.info.engine_table);
    fillShading(state.info);
    $('server-status').textContent = `root ${state.info.root} \u00b7 RTL models: ` +
        (state.info.rtl_widths.length ? state.info.rtl_widths.join(', ') + ' bits' : 'none');
    await listFiles();
  } catch (e) { showError(e); }
  buildPresetButtons();
  document.body.dataset.ready = '1';
}

// For the browser test: where a control point is on the screen.
window.vrcTest = {
  pointClient(c, i) {
    const canvas = $('map-canvas');
    const box = plotBox(canvas), r = canvas.getBoundingClientRect();
    const [v, l] = state.points[c][i];
    return { x: r.left + valueToX(v, box) * (r.width / canvas.width),
             y: r.top + levelToY(l, c, box) * (r.height / canvas.height) };
  },
  state: () => ({ points: state.points, edited: [...state.edited], base: state.base,
                  bits: state.bits, volume: state.volume, mapSpec: mapSpec() }),
  // The view asked for, the renders shown so far, and whether one is in flight.
  client: () => state.client,
  view: () => ({ ...state.view, renders: state.renders, busy: !!pump.busy,
                 lastJob: state.lastRender ? state.lastRender.job : null }),
};

start();
