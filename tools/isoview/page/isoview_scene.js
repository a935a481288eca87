// SPDX-License-Identifier: BSD-3-Clause
// isoview's scene controls: translucent layers (--surface), cut-aways (--clip, --crop, --cap) and
// the perspective camera (--eye, --look-at, --fov), as page keys (tools/isoview_session.h). What
// the renderer refuses to combine comes from the server (/info "refusals", the renderer's own rule
// asked for each pair, tools/isoview_scene.h): such a control is disabled and the reason
// shown, so the page never asks for an image the renderer refuses.
'use strict';

const DEFAULT_COLOR = '0.9,0.86,0.78';
const LAYER_COLORS = ['#f2bf99', '#8fc1e8', '#b8e08f', '#e89fd0', '#f0e68c', '#9fe0d8'];
const PERSPECTIVE_SIZE = '512x512';  // isorender's size of a perspective image
const CLIP_AXES = { '+x': [1, 0, 0], '+y': [0, 1, 0], '+z': [0, 0, 1], '-x': [-1, 0, 0], '-y': [0, -1, 0], '-z': [0, 0, -1] };

const SCENE_DEFAULTS = {
  // Layer 0 is iso and opacity, in color0 (a --surface's own R,G,B) or else the surface colour
  // (--color); more layers in layers, each {iso, opacity, hex} (hex '': the surface colour).
  opacity: 1, color0: '', layers: [],
  clipOn: false, clipAxis: '+x', clipNormal: '1,0,0', clipD: 0, extraClips: [],
  cropOn: false, crop: [[0, 1], [0, 1], [0, 1]], cap: false,
  camera: 'orthographic', fov: 40, near: '', lookAt: [0, 0, 0], dist: 1, size: '',
  eyeText: '', lookAtText: '',      // the command line's own --eye and --look-at, until the camera moves
};
let initialCamera = null;

// The world box of the volume (voxel (x, y, z) at (x Sx, y Sy, z Sz)), its centre and diagonal.
function worldBox() {
  const far = info.dims.map((n, a) => (n - 1) * info.spacing[a]);
  return { far, centre: far.map(x => x / 2), diagonal: Math.hypot(...far) || 1 };
}

function layered() { return state.layers.length > 0 || state.opacity < 1; }
function cutOn() { return state.clipOn || state.cropOn || state.extraClips.length > 0; }
function perspective() { return state.camera === 'perspective'; }
// A state whose features the paper's pipeline refuses: its moving frames use its own pipeline.
function sceneActive() { return layered() || cutOn() || perspective(); }

// The features of the state, named as the server's refusals name them.
function activeFeatures(except) {
  const on = new Set();
  if (layered()) on.add('layers');
  if (cutOn()) on.add('cut');
  if (perspective()) on.add('perspective');
  for (const k of ['composite', 'normals', 'quant']) if (state[k] !== DEFAULTS[k]) on.add(k + ':' + state[k]);
  if (except) on.delete(except);
  return on;
}

// The renderer's reason for refusing `feature` with the state's other features; '' when it draws them.
function refusal(feature, on) {
  on = on || activeFeatures(feature);
  for (const r of info.refusals || []) {
    if (r.feature === feature && (r.other === '' || on.has(r.other))) return r.reason;
    if (r.other === feature && on.has(r.feature)) return r.reason;
  }
  return '';
}

function pipelineRefusal(composite, normals) {
  const on = activeFeatures();
  for (const k of ['composite', 'normals']) for (const f of [...on]) if (f.startsWith(k + ':')) on.delete(f);
  const why = [];
  if (composite !== DEFAULTS.composite) why.push(refusal('composite:' + composite, on));
  if (normals !== DEFAULTS.normals) why.push(refusal('normals:' + normals, on));
  return why.filter(s => s)[0] || '';
}

function unitColor(text) { return text || DEFAULT_COLOR; }
function unitToHex(text) {
  return '#' + unitColor(text).split(',').map(c => Math.round(255 * Number(c)).toString(16).padStart(2, '0')).join('');
}

function surfaceText(iso, opacity, color) {
  return iso + ',' + trimNumber(opacity, 3) + ',' + unitColor(color);
}

// --iso for the one opaque surface, else a --surface per layer.
function surfaceQuery(q) {
  if (!layered()) { q.push(['iso', state.iso]); return; }
  q.push(['surface', surfaceText(state.iso, state.opacity, state.color0 || state.color)]);
  for (const l of state.layers) q.push(['surface', surfaceText(l.iso, l.opacity, l.hex ? hexToUnit(l.hex) : state.color)]);
}

function cameraMatchesInitial() {
  const c = initialCamera;
  return c && c.az === state.az && c.el === state.el && c.dist === state.dist && c.fov === state.fov &&
    c.lookAt.every((x, a) => x === state.lookAt[a]);
}

function eyePoint() {
  const a = state.az * Math.PI / 180, e = state.el * Math.PI / 180;
  const dir = [Math.cos(e) * Math.cos(a), Math.cos(e) * Math.sin(a), Math.sin(e)];
  return state.lookAt.map((x, k) => x + state.dist * dir[k]);
}

const pointText = p => p.map(x => trimNumber(x, 3)).join(',');

// WxH scaled by factor, each side at least 1.
function scaledSize(size, factor) {
  const [w, h] = size.split('x').map(Number);
  return [Math.max(1, Math.round(w * factor)), Math.max(1, Math.round(h * factor))];
}

// The view's keys and the factor of the image's side to that of the image at rest.
function viewQuery(q, fast) {
  if (perspective()) {
    const keep = state.eyeText && cameraMatchesInitial();
    q.push(['eye', keep ? state.eyeText : pointText(eyePoint())]);
    q.push(['look_at', keep ? state.lookAtText : pointText(state.lookAt)]);
    if (state.fov !== 40) q.push(['fov', trimNumber(state.fov, 2)]);
    if (state.near) q.push(['near', state.near]);
  } else {
    q.push(['view', viewText()]);
  }
  const size = perspective() ? state.size || PERSPECTIVE_SIZE : state.size;
  if (size) {
    const [w, h] = scaledSize(size, fast ? movingFactor : 1);
    if (fast || state.size) q.push(['size', w + 'x' + h]);
    return w / Number(size.split('x')[0]);
  }
  const scale = fast ? Math.max(0.02, state.scale * movingFactor) : state.scale;
  if (Number(scale.toFixed(3)) !== 1) q.push(['scale', trimNumber(scale, 3)]);
  return fast ? Number(trimNumber(scale, 3)) / state.scale : 1;
}

function clipNormal() {
  if (state.clipAxis !== 'custom') return CLIP_AXES[state.clipAxis];
  const n = state.clipNormal.split(',').map(Number);
  return n.length === 3 && n.every(Number.isFinite) && Math.hypot(...n) > 0 ? n : [1, 0, 0];
}

// The range of n.p over the volume box's corners: the clip offsets that cut something.
function clipRange() {
  const n = clipNormal(), far = worldBox().far;
  let lo = 0, hi = 0;
  for (let a = 0; a < 3; a++) { const v = n[a] * far[a]; lo += Math.min(0, v); hi += Math.max(0, v); }
  return [lo, hi];
}

function cutQuery(q) {
  if (state.clipOn) q.push(['clip', clipNormal().map(x => trimNumber(x, 4)).join(',') + ',' + trimNumber(state.clipD, 3)]);
  for (const c of state.extraClips) q.push(['clip', c]);
  if (state.cropOn) q.push(['crop', state.crop.map(([lo, hi]) => trimNumber(lo, 3) + ':' + trimNumber(hi, 3)).join(',')]);
  if (state.cap && cutOn()) q.push(['cap', '1']);
}

// The command line's scene keys into the state; false for a key that is not a scene key.
function applySceneInitial(k, v) {
  const nums = t => t.split(',').map(Number);
  if (k === 'surface') {
    const s = nums(v), rgb = s.length === 5 ? s.slice(2).join(',') : '';
    if (!state.surfaceSeen) {
      state.surfaceSeen = true;
      state.iso = String(s[0]); state.opacity = s.length > 1 ? s[1] : 1; state.color0 = rgb;
    } else {
      state.layers.push({ iso: String(s[0]), opacity: s.length > 1 ? s[1] : 1, hex: rgb ? unitToHex(rgb) : '' });
    }
  } else if (k === 'clip') {
    if (state.clipOn) { state.extraClips.push(v); return true; }
    const p = nums(v), axis = Object.keys(CLIP_AXES).find(a => CLIP_AXES[a].every((x, i) => x === p[i]));
    Object.assign(state, { clipOn: true, clipAxis: axis || 'custom', clipNormal: p.slice(0, 3).join(','), clipD: p[3] });
  } else if (k === 'crop') {
    state.cropOn = true;
    state.crop = v.split(',').map(r => r.split(':').map(Number));
  } else if (k === 'cap') state.cap = v === '1';
  else if (k === 'eye') { state.camera = 'perspective'; state.eyeText = v; }
  else if (k === 'look_at') state.lookAtText = v;
  else if (k === 'fov') state.fov = Number(v);
  else if (k === 'near') state.near = v;
  else if (k === 'size') state.size = v;
  else return false;
  return true;
}

// After the initial keys: the crop box, clip offset and camera that follow from the volume.
function finishSceneInitial() {
  const box = worldBox();
  if (!state.cropOn) state.crop = info.dims.map(n => [0, n - 1]);
  if (!state.clipOn) state.clipD = Number(trimNumber(box.centre[0], 3));
  state.lookAt = box.centre.slice();
  state.dist = Number(trimNumber(fitDistance(), 3));
  if (state.eyeText && state.lookAtText) {
    const eye = state.eyeText.split(',').map(Number), at = state.lookAtText.split(',').map(Number);
    const v = eye.map((x, a) => x - at[a]), d = Math.hypot(...v) || 1;
    state.lookAt = at; state.dist = d;
    state.az = Math.atan2(v[1], v[0]) * 180 / Math.PI;
    state.el = Math.asin(Math.max(-1, Math.min(1, v[2] / d))) * 180 / Math.PI;
  }
  delete state.surfaceSeen;
  initialCamera = { az: state.az, el: state.el, dist: state.dist, fov: state.fov, lookAt: state.lookAt.slice() };
}

// The distance at which the volume's bounding sphere fills the perspective image's height.
function fitDistance() {
  return 1.05 * (worldBox().diagonal / 2) / Math.sin(state.fov * Math.PI / 360);
}

function resetSceneCamera() {
  if (!initialCamera) return;
  Object.assign(state, { dist: initialCamera.dist, fov: initialCamera.fov, lookAt: initialCamera.lookAt.slice() });
}

// The perspective wheel: the eye moves towards the look-at point (into the volume, when near it).
function dolly(f) {
  const diag = worldBox().diagonal;
  state.dist = Math.max(1e-3 * diag, Math.min(50 * diag, state.dist * f));
  changed();
}

// W/S forward and back, A/D left and right: eye and look-at point move together.
function fly(forward, sideways) {
  const box = worldBox(), step = 0.025 * box.diagonal;
  const a = state.az * Math.PI / 180, e = state.el * Math.PI / 180;
  const toEye = [Math.cos(e) * Math.cos(a), Math.cos(e) * Math.sin(a), Math.sin(e)];
  const right = [-Math.sin(a), Math.cos(a), 0];  // the image's x axis (render/camera/perspective.h u)
  state.lookAt = state.lookAt.map((x, k) => {
    const moved = x - forward * step * toEye[k] + sideways * step * right[k];
    return Math.max(box.centre[k] - 10 * box.diagonal, Math.min(box.centre[k] + 10 * box.diagonal, moved));
  });
  changed();
}

function layerRow(i) {
  const l = state.layers[i];
  const row = document.createElement('div');
  row.className = 'layer';
  const slider = Object.assign(document.createElement('input'),
    { type: 'range', min: $('iso-slider').min, max: $('iso-slider').max, step: $('iso-slider').step, value: l.iso });
  slider.className = 'layer-slider';
  slider.setAttribute('aria-label', 'layer ' + (i + 2) + ' isovalue');
  const value = Object.assign(document.createElement('input'), { type: 'text', size: 8, value: l.iso });
  value.className = 'layer-iso';
  const opacity = Object.assign(document.createElement('input'), { type: 'number', min: 0.05, max: 1, step: 0.05, value: l.opacity });
  opacity.className = 'layer-opacity';
  const colour = Object.assign(document.createElement('input'), { type: 'color', value: l.hex || unitToHex(state.color) });
  const remove = Object.assign(document.createElement('button'), { type: 'button', textContent: 'remove', className: 'layer-remove' });
  slider.addEventListener('input', () => { l.iso = String(Number(slider.value)); value.value = l.iso; moving = true; changed(); });
  slider.addEventListener('change', () => { l.iso = String(Number(slider.value)); setMoving(false); changed(); });
  value.addEventListener('change', () => { l.iso = value.value.trim(); slider.value = l.iso; changed(); });
  opacity.addEventListener('change', () => { l.opacity = Math.max(0.05, Math.min(1, Number(opacity.value) || 1)); changed(); });
  colour.addEventListener('input', () => { l.hex = colour.value; changed(); });
  remove.addEventListener('click', () => { state.layers.splice(i, 1); buildLayers(); changed(); });
  row.append('layer ' + (i + 2) + ' ', slider, value, ' opacity ', opacity, ' ', colour, ' ', remove);
  return row;
}

function buildLayers() {
  const list = $('layers');
  list.textContent = '';
  state.layers.forEach((_, i) => list.appendChild(layerRow(i)));
}

function addLayer() {
  const lo = info.range[0], iso0 = Number(state.iso);
  const iso = Number.isFinite(iso0) ? lo + 0.5 * (iso0 - lo) : Number(info.default_iso);
  const integer = /int/.test(info.type);
  state.layers.push({ iso: String(integer ? Math.round(iso) : Number(iso.toPrecision(6))), opacity: 0.3,
                      hex: LAYER_COLORS[state.layers.length % LAYER_COLORS.length] });
  buildLayers();
  changed();
}

function setUpScene() {
  for (let a = 0; a < 3; a++) {
    for (const end of [0, 1]) {
      const s = $('crop-' + 'xyz'[a] + end);
      s.min = 0; s.max = info.dims[a] - 1; s.step = 1;
    }
  }
  $('add-layer').title = 'at most ' + (info.max_surfaces || 16) + ' layers';
  buildLayers();
  $('fov').value = state.fov;
}

// Disables what the renderer refuses with the state, with its reason beside it.
function syncRefusals() {
  const whyLayers = layered() ? '' : refusal('layers');
  const full = 1 + state.layers.length >= (info.max_surfaces || 16);
  $('add-layer').disabled = !!whyLayers || full;
  $('opacity').disabled = !!whyLayers;
  $('why-layers').textContent = whyLayers || (full ? 'the renderer draws at most ' + info.max_surfaces + ' layers' : '');
  const whyCut = cutOn() ? '' : refusal('cut');
  $('clip-on').disabled = $('crop-on').disabled = !!whyCut;
  $('cap').disabled = !cutOn();
  $('why-cut').textContent = whyCut;
  const whyPerspective = perspective() ? '' : refusal('perspective');
  $('camera').options[1].disabled = !!whyPerspective;
  $('why-camera').textContent = whyPerspective;
  const whyPaper = pipelineRefusal('add', 'table');
  $('pipeline').querySelector('option[value=paper]').disabled = !!whyPaper && $('pipeline').value !== 'paper';
  const refused = new Map();  // reason -> the choices it disables
  const note = (what, reason) => { if (reason) refused.set(reason, [...(refused.get(reason) || []), what]); };
  note('--paper', whyPaper);
  for (const k of ['composite', 'normals', 'quant']) {
    for (const o of $(k).options) {
      const r = o.value === state[k] || o.value === DEFAULTS[k] ? '' : refusal(k + ':' + o.value, activeFeatures(k + ':' + state[k]));
      o.disabled = !!r;
      note(k + ' ' + o.value, r);
    }
  }
  $('why-pipeline').textContent = [...refused].map(([reason, what]) => what.join(', ') + ': ' + reason).join(' ');
}

function syncScene() {
  const active = document.activeElement;
  const set = (id, v) => { if ($(id) !== active) $(id).value = v; };
  set('opacity', trimNumber(state.opacity, 3));
  $('clip-on').checked = state.clipOn;
  set('clip-axis', state.clipAxis);
  $('clip-normal').hidden = state.clipAxis !== 'custom';
  set('clip-normal', state.clipNormal);
  const [lo, hi] = clipRange();
  $('clip-offset').min = lo; $('clip-offset').max = hi; $('clip-offset').step = (hi - lo) / 500 || 'any';
  set('clip-offset', state.clipD);
  set('clip-d', trimNumber(state.clipD, 3));
  $('crop-on').checked = state.cropOn;
  for (let a = 0; a < 3; a++) {
    for (const end of [0, 1]) set('crop-' + 'xyz'[a] + end, state.crop[a][end]);
    $('crop-' + 'xyz'[a] + '-text').textContent = state.crop[a].map(x => trimNumber(x, 1)).join(':');
  }
  $('cap').checked = state.cap && cutOn();
  $('scale').disabled = perspective();
  set('camera', state.camera);
  set('fov', trimNumber(state.fov, 2));
  $('fov').disabled = !perspective();
  $('eye-text').textContent = perspective()
    ? 'eye ' + (state.eyeText && cameraMatchesInitial() ? state.eyeText : pointText(eyePoint())) + ' · look-at ' + pointText(state.lookAt)
    : '';
  $('stage').title = perspective()
    ? 'drag: orbit the look-at point · wheel: dolly the eye · W/S: forward/back · A/D: left/right · double-click: reset'
    : 'drag: turn · wheel or pinch: zoom · double-click: reset · arrows: turn · +/-: zoom';
  syncRefusals();
}

function bindCropSlider(a, end) {
  const s = $('crop-' + 'xyz'[a] + end);
  const take = () => {
    const v = Number(s.value), other = state.crop[a][1 - end];
    state.crop[a][end] = end === 0 ? Math.min(v, other - 1) : Math.max(v, other + 1);
    state.crop[a][end] = Math.max(0, Math.min(info.dims[a] - 1, state.crop[a][end]));
    if (state.crop[a][0] >= state.crop[a][1]) state.crop[a] = end === 0 ? [state.crop[a][1] - 1, state.crop[a][1]] : [state.crop[a][0], state.crop[a][0] + 1];
  };
  s.addEventListener('input', () => { take(); moving = true; changed(); });
  s.addEventListener('change', () => { take(); setMoving(false); changed(); });
}

function bindScene() {
  $('opacity').addEventListener('change', () => { state.opacity = Math.max(0.05, Math.min(1, Number($('opacity').value) || 1)); changed(); });
  $('add-layer').addEventListener('click', addLayer);
  $('clip-on').addEventListener('change', () => { state.clipOn = $('clip-on').checked; changed(); });
  $('clip-axis').addEventListener('change', () => {
    state.clipAxis = $('clip-axis').value;
    const [lo, hi] = clipRange();
    state.clipD = Number(trimNumber((lo + hi) / 2, 3));
    changed();
  });
  $('clip-normal').addEventListener('change', () => { state.clipNormal = $('clip-normal').value.trim(); changed(); });
  const offset = $('clip-offset');
  offset.addEventListener('input', () => { state.clipD = Number(trimNumber(Number(offset.value), 3)); moving = true; changed(); });
  offset.addEventListener('change', () => { state.clipD = Number(trimNumber(Number(offset.value), 3)); setMoving(false); changed(); });
  $('clip-d').addEventListener('change', () => { state.clipD = Number($('clip-d').value) || 0; changed(); });
  $('crop-on').addEventListener('change', () => { state.cropOn = $('crop-on').checked; changed(); });
  for (let a = 0; a < 3; a++) for (const end of [0, 1]) bindCropSlider(a, end);
  $('cap').addEventListener('change', () => { state.cap = $('cap').checked; changed(); });
  $('camera').addEventListener('change', () => { state.camera = $('camera').value; changed(); });
  $('fov').addEventListener('change', () => { state.fov = Math.max(1, Math.min(169, Number($('fov').value) || 40)); changed(); });
}

// Keys of the perspective camera; true when the key was one of them.
function sceneKey(e) {
  if (!perspective()) return false;
  const moves = { w: [1, 0], s: [-1, 0], a: [0, -1], d: [0, 1] };
  const m = moves[e.key.toLowerCase()];
  if (!m) return false;
  e.preventDefault();
  moving = true;
  fly(m[0], m[1]);
  return true;
}
