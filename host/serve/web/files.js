// SPDX-License-Identifier: MIT
// The volumes and maps under the root, and opening a volume.

import { $, state, showError, fileValue } from '/state.js';
import { api } from '/api.js';
import { loadBase, snapshot, loadHistogram } from '/mapedit.js';
import { render } from '/render.js';
import { setAxis } from '/view.js';

export async function listFiles() {
  const files = await api('GET', '/api/files');
  const vsel = $('volume'), msel = $('map-file');
  const keepV = vsel.value, keepM = msel.value;
  vsel.innerHTML = '';
  for (const v of files.volumes) vsel.add(new Option(v.path, v.path));
  if (!files.volumes.length) vsel.add(new Option('(no volume under the root)', ''));
  msel.innerHTML = '';
  // The map fitted to the volume (gray over its histogram's window).
  msel.add(new Option('auto: gray fitted to the volume', 'auto'));
  for (const p of (state.info ? state.info.presets : ['gray', 'spectral'])) {
    msel.add(new Option('preset ' + p, 'preset:' + p));
  }
  for (const m of files.maps) msel.add(new Option(m.path, 'file:' + m.path));
  if (keepV) vsel.value = keepV;
  if (keepM) msel.value = keepM;
  if (!vsel.value && vsel.options.length) vsel.selectedIndex = 0;
}

function baseFromSelect() {
  const v = $('map-file').value || 'auto';
  if (v === 'auto') {
    const w = state.volumeInfo && state.volumeInfo.fit ? state.volumeInfo.fit.auto_window : null;
    return w ? { preset: 'gray', window: [w.lo, w.hi] } : { preset: 'gray' };
  }
  return v.startsWith('file:') ? { path: v.slice(5) } : { preset: v.slice(7) };
}

export async function openVolume() {
  showError(null);
  const rel = $('volume').value;
  if (!rel) throw new Error('no volume to open: put volumes (.vdt, .nrrd, .nii, ...) under the root');
  const info = await api('GET', '/api/volume?path=' + encodeURIComponent(rel));
  state.volume = rel;
  state.volumeInfo = info;
  state.bits = info.bits;
  const fit = info.fit || {};
  const w = fit.auto_window;
  $('volume-info').textContent =
      `${rel}: ${info.dims.join(' x ')} voxels, ${info.bits} bits, ` +
      `spacing ${info.spacing.map((s) => +s.toPrecision(4)).join(' x ')}, ` +
      `orientation ${fit.orientation ? fit.orientation.summary : 'unknown'}, ` +
      `values ${fileValue(info.min)} .. ${fileValue(info.max)}` +
      (info.value_scale !== undefined && (info.value_scale !== 1 || info.value_offset !== 0)
        ? ` (stored ${info.min} .. ${info.max})` : '') +
      `, mean ${(info.value_mean !== undefined ? info.value_mean : info.mean).toFixed(1)}` +
      (w ? `; auto map window ${fileValue(w.lo)}:${fileValue(w.hi)}` : '');
  // Named views need an orientation (docs/DATAPATH.md "World-space views" 5).
  const oriented = !!(fit.orientation && fit.orientation.known);
  for (const b of document.querySelectorAll('.named')) b.disabled = !oriented;
  if (!oriented && state.view.name) setAxis('+z');
  await loadBase(baseFromSelect());
  state.applied = snapshot();
  await loadHistogram();
  await render();
}
