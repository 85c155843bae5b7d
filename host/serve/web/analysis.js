// SPDX-License-Identifier: MIT
// The analysis page: the paper's render analysis for the current view and map.

import { $, state, setImage } from '/state.js';
import { api, jobImage, waitJob } from '/api.js';
import { viewRequest } from '/render.js';

export async function analyse() {
  $('an-error').textContent = '';
  const req = viewRequest();
  if (req.quality !== 'maximum') delete req.bits;
  req.quality = 'standard';
  req.engine = 'software';
  delete req.core;
  req.bits_from = Number($('an-from').value);
  req.bits_to = Number($('an-to').value);
  const { job } = await api('POST', '/api/analysis', req);
  state.analysisJob = job;
  $('an-cancel').disabled = false;
  const j = await waitJob(job, (p) => {
    $('an-bar-fill').style.width = (100 * p.progress).toFixed(1) + '%';
    $('an-stage').textContent = p.state === 'running' ? `${p.stage} ${(100 * p.progress).toFixed(0)}%` : p.state;
  });
  $('an-cancel').disabled = true;
  state.analysisJob = null;
  if (j.state !== 'done') {
    if (j.state === 'error') $('an-error').textContent = j.message;
    return;
  }
  const plot = $('plot');
  setImage(plot, await jobImage(job));
  plot.classList.remove('hidden');
  const tbody = $('an-table').querySelector('tbody');
  tbody.innerHTML = '';
  for (const row of j.result.rows) {
    const tr = document.createElement('tr');
    for (const x of [row.bits, row.rounding, row.er_percent.toPrecision(3), row.max_error.toFixed(1),
                     row.psnr_db === null ? '\u221e' : row.psnr_db.toFixed(1)]) {
      const td = document.createElement('td');
      td.textContent = x;
      tr.appendChild(td);
    }
    tbody.appendChild(tr);
  }
  $('an-table').classList.remove('hidden');
}
