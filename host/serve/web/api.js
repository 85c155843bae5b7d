// SPDX-License-Identifier: MIT
// The JSON API of host/serve/server.cc: requests with the page's client
// token, job images, waiting for and cancelling jobs.

import { state } from '/state.js';

export async function api(method, path, body) {
  const opts = { method, headers: {} };
  if (state.client) opts.headers['X-Vrc-Client'] = state.client;
  if (body !== undefined) {
    opts.headers['Content-Type'] = 'application/json';
    opts.body = JSON.stringify(body);
  }
  const res = await fetch(path, opts);
  const type = res.headers.get('Content-Type') || '';
  const data = type.startsWith('application/json') ? await res.json() : null;
  if (!res.ok) {
    const err = new Error((data && data.error) || `${method} ${path}: HTTP ${res.status}`);
    err.status = res.status;
    throw err;
  }
  return data;
}

// A job's image as a blob: URL (an <img> cannot send the client header).
export async function jobImage(job) {
  const res = await fetch('/api/job/image?id=' + job, { headers: { 'X-Vrc-Client': state.client } });
  if (!res.ok) throw new Error(`job ${job}'s image: HTTP ${res.status}`);
  return URL.createObjectURL(await res.blob());
}

// Polls a job until it ends; onProgress(job) on every answer. The server
// answers as soon as the job ends, or after `waitMs` with its progress.
export async function waitJob(id, onProgress, waitMs = 150) {
  for (;;) {
    const j = await api('GET', `/api/job?id=${id}&wait=${waitMs}`);
    onProgress(j);
    if (j.state !== 'running') return j;
  }
}

export async function cancelJob(id) {
  if (id) await api('POST', '/api/job/cancel?id=' + id, {}).catch(() => {});
}
