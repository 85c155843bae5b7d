// SPDX-License-Identifier: MIT
// Shading (docs/DATAPATH.md "Shading"): the Shade switch, the light (typed
// as AZ,EL, or Shift+drag on the picture, shown on a dial over it), the
// material, two-sided, gradient opacity and the mode (composite, MIP,
// MinIP); the request fields they make, and which engines and cores shade.

import { $, state, showError } from '/state.js';
import { cancelJob } from '/api.js';
import { render, setBadge } from '/render.js';
import { upVector, upBasis, anglesOfFrame, dot3, wrapAzimuth, clampElevation,
         DEGREES_PER_PIXEL, MAX_ELEVATION } from '/view.js';

const MATERIAL = ['ka', 'kd', 'ks', 'p'];

// The lists and defaults from /api/info ("shading"): the page names none.
export function fillShading(info) {
  const s = info.shading || { modes: ['composite'], gradient_opacity_presets: ['none'] };
  const mode = $('mode');
  mode.textContent = '';
  for (const m of s.modes) mode.add(new Option(m, m));
  const go = $('gradient-opacity');
  go.textContent = '';
  for (const p of s.gradient_opacity_presets) go.add(new Option(p, p));
  if (s.material) {
    for (const k of MATERIAL) $('material-' + k).value = String(s.material[k]);
  }
  showShadeControls();
}

// What shades: the engines and cores whose entry in /api/info's
// engine_table says `shading`, and whether the chosen one does.
function shadingSupport() {
  const table = (state.info && state.info.engine_table) || [];
  const where = [];
  for (const e of table) {
    if (!e.cores || !e.cores.length) {
      if (e.shading) where.push(e.name);
      continue;
    }
    const cores = e.cores.filter((c) => c.shading).map((c) => c.name);
    if (cores.length === e.cores.length) where.push(e.name);
    else if (cores.length) where.push(`${e.name} core ${cores.join(', ')}`);
  }
  const q = $('quality').value;
  const e = table.find((x) => x.name === (q === 'maximum' ? 'software' : $('engine').value));
  let here = !!(e && e.shading);
  if (e && e.cores && e.cores.length) {
    const c = e.cores.find((x) => x.name === $('core').value) || e.cores[0];
    here = !!c.shading;
  }
  return { where, here };
}

// Enables the fields that apply (MIP and MinIP do not shade; the light and
// material only matter when shading) and says which engines shade.
function showShadeControls() {
  const composite = $('mode').value === 'composite';
  const shade = $('shade').checked && composite;
  $('shade').disabled = !composite;
  $('gradient-opacity').disabled = !composite;
  for (const id of ['two-sided', 'headlight', ...MATERIAL.map((k) => 'material-' + k)]) {
    $(id).disabled = !shade;
  }
  const head = $('headlight').checked;
  $('light-az').disabled = !shade || head;
  $('light-el').disabled = !shade || head;
  const { where, here } = shadingSupport();
  const line = $('shade-support');
  line.textContent = `shading stage: ${where.length ? where.join('; ') : 'none'}` +
      (shade && !here ? ' \u2014 not on the engine and core chosen' : '');
  line.classList.toggle('error', shade && !here);
  line.dataset.here = here ? '1' : '0';
  // With Shade on, a core without the stage says so in the core list.
  const table = (state.info && state.info.engine_table) || [];
  const engine = table.find((x) => x.name === $('engine').value);
  for (const o of $('core').options) {
    const c = engine && engine.cores.find((x) => x.name === o.value);
    o.textContent = o.textContent.replace(/ \(no shading\)$/, '') +
                    (shade && c && !c.shading ? ' (no shading)' : '');
  }
  drawLightDial();
}

// A number typed in field `id` (named `name` in the message), in [lo, hi].
function typedNumber(id, name, lo, hi) {
  const t = $(id).value.trim();
  const x = Number(t);
  if (t === '' || !Number.isFinite(x)) throw new Error(`${name} '${t}': expected a number`);
  if (x < lo || x > hi) throw new Error(`${name} '${t}': expected ${lo} .. ${hi}`);
  return x;
}

// The light typed: null for the headlight, else {az, el} in degrees (el
// -90 .. 90, az taken into -180 .. 180, as the view's).
function typedLight() {
  if ($('headlight').checked) return null;
  const az = typedNumber('light-az', 'light az', -Infinity, Infinity);
  const el = typedNumber('light-el', 'light el', -MAX_ELEVATION, MAX_ELEVATION);
  return { az: wrapAzimuth(az), el };
}

// The shading fields of a request (docs/SERVE.md): only what is asked for,
// so that an unshaded request is the request of before.
export function addShading(req) {
  const mode = $('mode').value;
  if (mode && mode !== 'composite') req.mode = mode;
  if (mode !== 'composite') return req;
  const go = $('gradient-opacity').value;
  if (go && go !== 'none') req.gradient_opacity = go;
  if (!$('shade').checked) return req;
  req.shade = true;
  const light = typedLight();
  if (light) req.light = light;
  const material = {
    ka: typedNumber('material-ka', 'ka', 0, 1),
    kd: typedNumber('material-kd', 'kd', 0, 1),
    ks: typedNumber('material-ks', 'ks', 0, 1),
    p: typedNumber('material-p', 'p', 1, 128),
  };
  // The default material is said by no field (and no --material).
  const d = state.info && state.info.shading && state.info.shading.material;
  if (!d || MATERIAL.some((k) => material[k] !== d[k])) req.material = material;
  if ($('two-sided').checked) req.two_sided = true;
  return req;
}

// The world frame of a view at az, el about `up` (image right, image down,
// the rays), as the server's FrameFromAngles makes it; a light at those
// angles lies along minus its rays (DATAPATH.md "The reflectance map").
function frameFromAngles(az, el, up) {
  const { w, f0, r0 } = upBasis(up);
  const a = az * Math.PI / 180, e = el * Math.PI / 180;
  const ca = Math.cos(a), sa = Math.sin(a), ce = Math.cos(e), se = Math.sin(e);
  const f = [0, 1, 2].map((i) => ca * f0[i] + sa * r0[i]);
  return {
    u: [0, 1, 2].map((i) => ca * r0[i] - sa * f0[i]),
    v: [0, 1, 2].map((i) => se * f[i] - ce * w[i]),
    d: [0, 1, 2].map((i) => ce * f[i] + se * w[i]),
  };
}

// The frame the light's angles are in, and the picture's frame in it: the
// view's up and the world frame shown, or for a named view the anatomical
// frame (superior up) and the named view's own frame there.
function lightFrame(last) {
  if (state.view.name && last.view && last.view.name) {
    const up = [0, 0, 1];
    return { up, picture: frameFromAngles(last.view.az, last.view.el, up) };
  }
  return { up: upVector(), picture: last.frame };
}

// The light's direction in the picture shown: right, down and towards the
// viewer. From the angles typed (while they are dragged, at once); when the
// render shown has them, the direction the server reports it rendered with.
function lightInPicture() {
  const last = state.lastRender && state.lastRender.result;
  if (!last || !last.frame || !$('shade').checked || $('mode').value !== 'composite') return null;
  const { up, picture } = lightFrame(last);
  let f = picture;
  let dir = null;
  if ($('headlight').checked) {
    dir = f.d.map((x) => -x);
  } else if (!state.rotate && last.light && last.light.direction &&
             last.light.az === Number($('light-az').value) && last.light.el === Number($('light-el').value)) {
    dir = last.light.direction;
    f = last.frame;
  } else {
    try {
      const l = typedLight();
      dir = frameFromAngles(l.az, l.el, up).d.map((x) => -x);
    } catch (e) { return null; }
  }
  const n = (v) => Math.hypot(v[0], v[1], v[2]) || 1;
  return { x: dot3(dir, f.u) / n(f.u), y: dot3(dir, f.v) / n(f.v), z: -dot3(dir, f.d) / n(f.d) };
}

// The dial over the picture: the disc is the half of the sphere facing the
// viewer, the dot where the light is (filled in front, a ring behind).
export function drawLightDial() {
  const c = $('light-dial');
  const g = c.getContext('2d');
  g.clearRect(0, 0, c.width, c.height);
  const p = lightInPicture();
  c.classList.toggle('hidden', !p);
  if (!p) { c.dataset.light = ''; return; }
  const r = c.width / 2 - 6, cx = c.width / 2, cy = c.height / 2;
  g.strokeStyle = '#bbb';
  g.lineWidth = 1;
  g.beginPath(); g.arc(cx, cy, r, 0, 2 * Math.PI); g.stroke();
  g.beginPath(); g.moveTo(cx - r, cy); g.lineTo(cx + r, cy); g.moveTo(cx, cy - r); g.lineTo(cx, cy + r); g.stroke();
  const x = cx + p.x * r, y = cy + p.y * r;
  g.beginPath(); g.arc(x, y, 5, 0, 2 * Math.PI);
  g.strokeStyle = '#ffd040';
  g.lineWidth = 2;
  if (p.z >= 0) { g.fillStyle = '#ffd040'; g.fill(); }
  g.stroke();
  c.dataset.light = JSON.stringify([+p.x.toFixed(4), +p.y.toFixed(4), +p.z.toFixed(4)]);
  c.title = `the light: ${p.z >= 0 ? 'in front' : 'behind'}, ` +
            ($('headlight').checked ? 'a headlight' : `az ${$('light-az').value}, el ${$('light-el').value}`);
}

// Shift+drag on the picture: the light follows the pointer (right moves it
// to the picture's right, down to its bottom), from where it is, the
// headlight at the view's own angles.
export function startLightDrag(ev) {
  if (!$('shade').checked || $('mode').value !== 'composite') {
    showError(new Error('Shift+drag moves the light: turn Shade on first'));
    return null;
  }
  let az0, el0;
  if ($('headlight').checked) {
    // The light at the viewer: the view's angles in the light's frame (a
    // named view's are anatomical, as its light's).
    const last = state.lastRender && state.lastRender.result;
    [az0, el0] = [state.view.az, state.view.el];
    if (last && state.view.name && last.view && last.view.name) [az0, el0] = [last.view.az, last.view.el];
    else if (last && last.frame && state.view.axis) [az0, el0] = anglesOfFrame(last.frame, upVector());
  } else {
    try {
      ({ az: az0, el: el0 } = typedLight());
    } catch (e) { showError(e); return null; }
  }
  cancelJob(state.compareJob);
  state.compareJob = null;
  setBadge('busy', 'RTL vs software: compared when the drag ends');
  return { light: true, x: ev.clientX, y: ev.clientY, az: az0, el: el0 };
}

export function moveLight(r, ev) {
  const dx = ev.clientX - r.x, dy = ev.clientY - r.y;
  if (dx === 0 && dy === 0) return;
  const az = wrapAzimuth(r.az - dx * DEGREES_PER_PIXEL);
  const el = clampElevation(r.el + dy * DEGREES_PER_PIXEL);
  if (!$('headlight').checked && String(az) === $('light-az').value && String(el) === $('light-el').value) return;
  $('headlight').checked = false;
  $('light-az').value = String(az);
  $('light-el').value = String(el);
  showShadeControls();
  render();
}

export function setupShading() {
  const rerender = () => {
    showShadeControls();
    if (state.volume) render();
  };
  for (const id of ['mode', 'shade', 'two-sided', 'headlight', 'gradient-opacity']) {
    $(id).addEventListener('change', rerender);
  }
  for (const id of ['light-az', 'light-el', ...MATERIAL.map((k) => 'material-' + k)]) {
    $(id).addEventListener('keydown', (ev) => { if (ev.key === 'Enter') rerender(); });
    $(id).addEventListener('change', () => drawLightDial());
  }
  for (const id of ['engine', 'core', 'quality']) $(id).addEventListener('change', showShadeControls);
}
