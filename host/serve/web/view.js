// SPDX-License-Identifier: MIT
// The view: the six axis buttons, the named views, typed angles, and any
// angle by dragging the picture.

import { $, state, showError } from '/state.js';
import { cancelJob } from '/api.js';
import { render, compareLast, pump, setBadge } from '/render.js';
import { startLightDrag, moveLight } from '/shade.js';

// The angles whose rays run along each axis with the old up -y (docs/DATAPATH.md:
// d = (sin az cos el, -sin el, cos az cos el)), for the angles shown; a drag
// starts from the angles of the picture's own frame (anglesOfFrame).
const AXIS_ANGLES = { '+z': [0, 0], '-z': [180, 0], '+x': [90, 0], '-x': [-90, 0],
                      '+y': [180, -90], '-y': [0, 90] };

// The up of the views (docs/DATAPATH.md "World-space views" 1): the selector's axis, or
// the volume's default (superior when it is oriented, else -y).
export function upVector() {
  const u = $('up').value;
  if (u !== 'auto') {
    const v = [0, 0, 0];
    v['xyz'.indexOf(u[1])] = u[0] === '+' ? 1 : -1;
    return v;
  }
  const fit = state.volumeInfo && state.volumeInfo.fit;
  return fit && fit.default_up ? fit.default_up : [0, -1, 0];
}

export const dot3 = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross3 = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                          a[0] * b[1] - a[1] * b[0]];
function unit3(a) {
  const n = Math.hypot(a[0], a[1], a[2]);
  return [a[0] / n, a[1] / n, a[2] / n];
}

// The forward f0 and right r0 of azimuth 0 about up (DATAPATH.md "World-space views" §1).
export function upBasis(up) {
  const w = unit3(up);
  const g = Math.abs(w[2]) > Math.max(Math.abs(w[0]), Math.abs(w[1])) ? [0, -1, 0] : [0, 0, 1];
  const gw = dot3(g, w);
  const f0 = unit3([g[0] - gw * w[0], g[1] - gw * w[1], g[2] - gw * w[2]]);
  return { w, f0, r0: cross3(f0, w) };
}

// The angles about `up` of a world frame {u, v, d} (a picture's, as the
// server reports it): the frame FrameFromAngles gives back when the frame's
// u is level, so that a drag from an axis or a named view does not jump.
export function anglesOfFrame(frame, up) {
  const { w, f0, r0 } = upBasis(up);
  const d = unit3(frame.d);
  const s = Math.min(Math.max(dot3(d, w), -1), 1);
  if (Math.abs(s) > 1 - 1e-9) {
    // Along up: the picture's top is -f (el 90) or f (el -90).
    const f = s > 0 ? frame.v : frame.v.map((x) => -x);
    return [Math.atan2(dot3(f, r0), dot3(f, f0)) * 180 / Math.PI, s > 0 ? 90 : -90];
  }
  return [Math.atan2(dot3(d, r0), dot3(d, f0)) * 180 / Math.PI, Math.asin(s) * 180 / Math.PI];
}
export const DEGREES_PER_PIXEL = 0.5;
export const MAX_ELEVATION = 90;  // the server's range: el in [-90, 90]

// Azimuth into [-180, 180), to a tenth of a degree; elevation clamped.
export function wrapAzimuth(az) {
  const a = (((az + 180) % 360) + 360) % 360 - 180;
  return Math.round(a * 10) / 10;
}
export function clampElevation(el) {
  return Math.round(Math.min(Math.max(el, -MAX_ELEVATION), MAX_ELEVATION) * 10) / 10;
}

export function showView() {
  const v = state.view;
  const angles = `az ${v.az.toFixed(1)}\u00b0, el ${v.el.toFixed(1)}\u00b0`;
  $('view-angles').textContent = v.axis ? `${v.axis}: ${angles}` : angles;
  $('view-angles').dataset.az = String(v.az);
  $('view-angles').dataset.el = String(v.el);
  // The typed fields follow the view, except the one being typed in.
  for (const [id, x] of [['view-az', v.az], ['view-el', v.el]]) {
    if (document.activeElement !== $(id)) $(id).value = String(x);
  }
}

// The angles typed in the az and el fields: az any number (taken into
// -180 .. 180), el -90 .. 90; throws naming the field otherwise.
function typedAngles() {
  const read = (id, name) => {
    const t = $(id).value.trim();
    const x = Number(t);
    if (t === '' || !Number.isFinite(x)) throw new Error(`${name} '${t}': expected a number of degrees`);
    return x;
  };
  const az = read('view-az', 'az'), el = read('view-el', 'el');
  if (el < -MAX_ELEVATION || el > MAX_ELEVATION) {
    throw new Error(`el '${el}': expected -${MAX_ELEVATION} .. ${MAX_ELEVATION} degrees`);
  }
  return { az: wrapAzimuth(az), el: Math.round(el * 10) / 10 };
}

export function setupTypedView() {
  const go = () => {
    try {
      const { az, el } = typedAngles();
      state.view = { axis: null, az, el };
      for (const o of document.querySelectorAll('.dir, .named')) o.classList.remove('active');
      $('view-az').blur();
      $('view-el').blur();
      showView();
      if (state.volume) render();
    } catch (e) { showError(e); }
  };
  $('view-go').addEventListener('click', go);
  for (const id of ['view-az', 'view-el']) {
    $(id).addEventListener('keydown', (ev) => { if (ev.key === 'Enter') go(); });
  }
}

export function showBasis(b) {
  const el = $('view-basis');
  el.textContent = b ? `U ${b.u.join(',')}  V ${b.v.join(',')}  D ${b.d.join(',')}` : '';
  el.dataset.basis = b ? JSON.stringify(b) : '';
}

export function setAxis(axis) {
  const [az, el] = AXIS_ANGLES[axis];
  state.view = { axis, az, el };
  for (const o of document.querySelectorAll('.dir')) o.classList.toggle('active', o.dataset.dir === axis);
  for (const o of document.querySelectorAll('.named')) o.classList.remove('active');
  showView();
}

// A named view (an oriented volume): the server derives it (§5).
export function setNamed(name) {
  state.view = { axis: null, name, az: 0, el: 0 };
  for (const o of document.querySelectorAll('.dir')) o.classList.remove('active');
  for (const o of document.querySelectorAll('.named')) o.classList.toggle('active', o.dataset.name === name);
  $('view-angles').textContent = name;
}

export function setupRotate() {
  const img = $('image');
  img.addEventListener('dragstart', (ev) => ev.preventDefault());
  img.addEventListener('pointerdown', (ev) => {
    if (!state.volume || ev.button !== 0) return;
    if (ev.shiftKey) {
      // Shift+drag moves the light instead of the camera (shade.js).
      state.rotate = startLightDrag(ev);
      if (state.rotate) {
        img.setPointerCapture(ev.pointerId);
        img.classList.add('dragging');
      }
      ev.preventDefault();
      return;
    }
    // From the angles of the picture shown (its frame about the up), so
    // that a drag from an axis or a named view starts where it is.
    let [az0, el0] = [state.view.az, state.view.el];
    const shown = state.lastRender && state.lastRender.result.frame;
    if (shown && (state.view.axis || state.view.name)) [az0, el0] = anglesOfFrame(shown, upVector());
    state.rotate = { x: ev.clientX, y: ev.clientY, az: az0, el: el0 };
    img.setPointerCapture(ev.pointerId);
    img.classList.add('dragging');
    ev.preventDefault();
    // The badge's renders (the slow RTL board) wait for the drag to end.
    cancelJob(state.compareJob);
    state.compareJob = null;
    setBadge('busy', 'RTL vs software: compared when the drag ends');
  });
  img.addEventListener('pointermove', (ev) => {
    const r = state.rotate;
    if (!r) return;
    if (r.light) { moveLight(r, ev); return; }
    const dx = ev.clientX - r.x, dy = ev.clientY - r.y;
    const az = wrapAzimuth(r.az + dx * DEGREES_PER_PIXEL);
    // Like a trackball, the surface facing you follows the pointer: right
    // takes the camera round to -x (the picture's left), up to +y (the
    // rows' bottom side).
    const el = clampElevation(r.el - dy * DEGREES_PER_PIXEL);
    if (!state.view.axis && az === state.view.az && el === state.view.el) return;
    if ((state.view.axis || state.view.name) && dx === 0 && dy === 0) return;
    state.view = { axis: null, az, el };
    for (const o of document.querySelectorAll('.dir, .named')) o.classList.remove('active');
    showView();
    render();
  });
  const end = () => {
    if (!state.rotate) return;
    state.rotate = null;
    img.classList.remove('dragging');
    // The last frame's render compares when it is done; if it is done
    // already, compare it now.
    if (!pump.busy && state.lastRender) compareLast();
  };
  img.addEventListener('pointerup', end);
  img.addEventListener('pointercancel', end);
}
