// SPDX-License-Identifier: MIT
// What every part of the page shares: the page's state, the element
// lookup, the error line, and the volume's stored values shown as the file's.

export const COMPONENTS = ['r', 'g', 'b', 'a'];
export const COLORS = { r: '#c00000', g: '#008000', b: '#0000c0', a: '#000000' };
export const $ = (id) => document.getElementById(id);

export const state = {
  info: null,
  volume: null,      // relative path of the open volume
  volumeInfo: null,
  bits: 0,
  // The map being edited: a base (file or preset) and whole-curve edits.
  base: null,        // {path: 'x.vmt'} or {preset: 'gray'}
  points: null,      // {r: [[v, l], ...], ...} control points shown
  curves: null,      // {values: [...], r: [...], ...} sampled base curves
  exact: null,       // {r: bool, ...}: the points give the base curve exactly
  edited: new Set(), // components whose points replace the base curve
  applied: null,     // snapshot of the last Apply (for Restore)
  comp: 'a',
  // The view: one of the six axis directions (the buttons), or any angle
  // (dragging the picture); az, el in degrees either way.
  view: { axis: '+z', az: 0, el: 0 },
  rotate: null,      // the drag on the picture that turns the view
  renders: 0,        // renders shown (the browser test counts frames with it)
  drag: null,
  histogram: null,
  renderJob: null, compareJob: null, analysisJob: null,
  lastRender: null,  // {job, result}
  badge: 'none',
  client: null,      // this page's token (POST /api/session): its jobs answer to it only
  saved: null,       // {name, spec}: the map last saved from the page, as JSON
};

// Shows a blob: URL in `img`, releasing the one it showed before.
export function setImage(img, url) {
  if (img.src.startsWith('blob:')) URL.revokeObjectURL(img.src);
  img.src = url;
}

export function showError(e) {
  $('error').textContent = e ? (e.message || String(e)) : '';
}

export function clone(x) { return JSON.parse(JSON.stringify(x)); }

// A stored value (the map's index) as the file's own value: int16 signed,
// NIfTI scaling applied, floats as floats (/api/volume's value_scale and
// value_offset; identity before a volume is open).
export function fileValue(stored) {
  const info = state.volumeInfo;
  if (!info || info.value_scale === undefined) return String(stored);
  const v = stored * info.value_scale + info.value_offset;
  return info.value_whole ? String(Math.round(v)) : String(+v.toPrecision(6));
}
