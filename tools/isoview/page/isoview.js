// SPDX-License-Identifier: BSD-3-Clause
// isoview's page: the state of the controls becomes isorender's options (tools/isoview_session.h);
// the server renders the newest request of this tab and sends the PNG isorender would write.
// While the user moves, frames come from the fast pipeline (--paper at a reduced --scale, or for
// layers, cut-aways and the perspective camera, which --paper does not draw, the state's own
// pipeline at a reduced --scale or --size); when the input stops, the image of the state itself
// follows (its scene controls: isoview_scene.js). A frame older than the one shown is
// never drawn (sequence numbers).
'use strict';

const token = new URLSearchParams(location.search).get('token') || '';
const clientId = Array.from(crypto.getRandomValues(new Uint8Array(8)), b => b.toString(16).padStart(2, '0')).join('');
const MAX_IN_FLIGHT = 2;
const DEFAULTS = { r: '8', method: 'edge-crossings', quant: 'cell', composite: 'coverage', normals: 'central' };
const $ = id => document.getElementById(id);

const state = Object.assign({ iso: '', az: 30, el: 20, scale: 1, r: '8', method: 'edge-crossings', quant: 'cell',
                composite: 'coverage', normals: 'central', color: '', background: '', lights: '', headlight: false },
                SCENE_DEFAULTS);
let initialView = { az: 30, el: 20, scale: 1 };
let info = null, histogram = null;
let seq = 0, shownSeq = -1, inFlight = 0, dirty = false, lastSentKey = '', errorSeq = -1;
let moving = false, wheelTimer = 0, movingFactor = 1, lastMovingShown = 0, movingInterval = 0;
const pointers = new Map();
let pinchDistance = 0;

// Read by the browser test and the benchmark (tests/tools/isoview_browser_test.py, bench/isoview_bench.py).
window.isoview = { log: [], ready: false, error: '', shownSeq: -1, resting: null, lastInput: 0, state,
                   restingKey: () => JSON.stringify(pageQuery(false)) };

function setStatus(text, error) {
  $('status').textContent = text;
  $('status').className = error ? 'error' : '';
  window.isoview.error = error ? text : '';
}

function trimNumber(x, digits) {
  return String(Number(x.toFixed(digits)));
}

// --view's value: azimuth wrapped into [0, 360), elevation within +-90, a tenth of a degree.
function viewText() {
  let az = ((state.az % 360) + 360) % 360;
  if (Number(az.toFixed(1)) >= 360) az = 0;
  return trimNumber(az, 1) + ',' + trimNumber(Math.max(-90, Math.min(90, state.el)), 1);
}

// The page keys of the state (and, while moving, of the fast pipeline): isorender's options.
// Sets fastFactor: the image's side over that of the image at rest.
let fastFactor = 1;
function pageQuery(fast) {
  const q = [];
  surfaceQuery(q);
  fastFactor = viewQuery(q, fast);
  if (!info.table_given) {
    if (state.r !== DEFAULTS.r) q.push(['r', state.r]);
    if (state.method !== DEFAULTS.method) q.push(['method', state.method]);
  }
  if (state.quant !== DEFAULTS.quant) q.push(['quant', state.quant]);
  if ((fast && !sceneActive()) || (state.composite === 'add' && state.normals === 'table')) {
    q.push(['paper', '1']);
  } else {
    if (state.composite !== DEFAULTS.composite) q.push(['composite', state.composite]);
    if (state.normals !== DEFAULTS.normals) q.push(['normals', state.normals]);
  }
  if (state.color) q.push(['color', state.color]);
  if (state.background) q.push(['background', state.background]);
  for (const l of state.lights.split(';').map(s => s.trim()).filter(s => s)) q.push(['light', l]);
  if (state.headlight) q.push(['headlight', '1']);
  cutQuery(q);
  return q;
}

function url(path, query) {
  const p = new URLSearchParams([['token', token], ...query]);
  return path + '?' + p.toString();
}

function changed() {
  dirty = true;
  window.isoview.lastInput = performance.now();
  syncControls();
  pump();
}

function setMoving(on) {
  if (moving === on) return;
  moving = on;
  if (!on) changed();
}

function pump() {
  const fast = moving && $('fast-moving').checked;
  movingLevels();
  // The image at rest does not wait for the fast frames in flight: the server drops the one
  // that waits, so the rest image starts right after the frame being rendered.
  const limit = fast ? MAX_IN_FLIGHT : MAX_IN_FLIGHT + 1;
  if (!window.isoview.ready || !dirty || inFlight >= limit) return;
  const query = pageQuery(fast);
  const key = JSON.stringify(query) + fast;
  dirty = false;
  if (key === lastSentKey) return;
  lastSentKey = key;
  requestFrame(query, fast, fastFactor);
}

async function requestFrame(query, fast, factor) {
  const mySeq = ++seq;
  const sent = performance.now();
  inFlight++;
  try {
    const full = [['client', clientId], ['seq', String(mySeq)], ['moving', fast ? '1' : '0'], ...query];
    const res = await fetch(url('frame', full), { cache: 'no-store' });
    const received = performance.now();
    if (res.status === 204) return;  // superseded by a newer request
    if (res.status === 503) { setTimeout(() => { lastSentKey = ''; dirty = true; pump(); }, 300); return; }
    if (!res.ok) { errorSeq = mySeq; setStatus((await res.text()).trim(), true); return; }
    const blob = await res.blob();
    if (mySeq <= shownSeq) return;
    const bitmap = await createImageBitmap(blob, { colorSpaceConversion: 'none' });
    if (mySeq <= shownSeq) { bitmap.close(); return; }
    const stats = JSON.parse(res.headers.get('X-Isoview-Stats') || '{}');
    const command = decodeURIComponent(res.headers.get('X-Isoview-Command') || '');
    show(bitmap, fast, { seq: mySeq, fast, factor, sent, received, stats, command, blob, key: JSON.stringify(query) });
  } catch (e) {
    setStatus('request failed: ' + e, true);
  } finally {
    inFlight--;
    pump();
  }
}

function show(bitmap, fast, frame) {
  const canvas = $('frame');
  const factor = frame.factor;
  const bw = bitmap.width, bh = bitmap.height;
  const w = Math.round(bw / factor), h = Math.round(bh / factor);
  if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
  const ctx = canvas.getContext('2d');
  ctx.clearRect(0, 0, w, h);
  ctx.imageSmoothingEnabled = fast;
  ctx.drawImage(bitmap, 0, 0, w, h);
  bitmap.close();
  const shown = performance.now();
  shownSeq = frame.seq;
  window.isoview.shownSeq = frame.seq;
  if (frame.seq > errorSeq) setStatus(fast ? 'moving' : 'at rest');  // a newer state than the refused one
  const entry = { seq: frame.seq, fast, sent: frame.sent, received: frame.received, shown,
                  render_ms: 1000 * (frame.stats.render_s || 0), traverse_cpu_ms: 1000 * (frame.stats.traverse_cpu_s || 0),
                  encode_ms: 1000 * (frame.stats.encode_s || 0),
                  bytes: frame.stats.png_bytes || 0, width: bw, height: bh,
                  surface_cells: frame.stats.surface_cells || 0, kept: frame.stats.surface_cells_kept || '',
                  factor: frame.factor, composite: frame.stats.composite || '', coarse: !!frame.stats.coarse };
  window.isoview.log.push(entry);
  if (window.isoview.log.length > 5000) window.isoview.log.splice(0, 1000);
  if (fast) adaptMovingFactor(shown);
  else {
    window.isoview.resting = { seq: frame.seq, command: frame.command, blob: frame.blob, key: frame.key };
    $('command').value = frame.command;
    $('save').disabled = false;
    $('copy').disabled = false;
  }
  showStats(frame, entry);
}


// Keeps fast frames at about 20 to 30 per second: fewer pixels when they come slower. A few
// levels only, since a new --scale starts a new renderer on the server. The state's own pipeline
// (layers, cut-aways, perspective) costs about twice --paper's: its levels start lower.
const PAPER_LEVELS = [1, 0.7, 0.5, 0.35], SCENE_LEVELS = [0.7, 0.5, 0.35, 0.25];
let MOVING_LEVELS = PAPER_LEVELS;
let movingLevel = 0, framesAtLevel = 0;
function movingLevels() {
  const levels = sceneActive() ? SCENE_LEVELS : PAPER_LEVELS;
  if (levels !== MOVING_LEVELS) { MOVING_LEVELS = levels; movingLevel = 0; framesAtLevel = 0; }
  movingFactor = MOVING_LEVELS[movingLevel];
}
function adaptMovingFactor(shown) {
  if (lastMovingShown > 0 && shown - lastMovingShown < 500) {
    const dt = shown - lastMovingShown;
    movingInterval = movingInterval ? 0.7 * movingInterval + 0.3 * dt : dt;
    if (++framesAtLevel >= 4) {
      if (movingInterval > 45 && movingLevel < MOVING_LEVELS.length - 1) { movingLevel++; framesAtLevel = 0; }
      else if (movingInterval < 22 && movingLevel > 0) { movingLevel--; framesAtLevel = 0; }
    }
    movingFactor = MOVING_LEVELS[movingLevel];
  }
  lastMovingShown = shown;
}

function showStats(frame, entry) {
  const s = frame.stats;
  const fps = window.isoview.log.filter(e => e.shown > entry.shown - 1000).length;
  const rows = [
    ['frame', `${entry.width} x ${entry.height}, ${frame.fast ? 'moving (fast pipeline)' : 'at rest'}`],
    ['render', `${entry.render_ms.toFixed(1)} ms (${s.threads} threads)`],
    ['PNG', `${entry.encode_ms.toFixed(1)} ms, ${(entry.bytes / 1024).toFixed(0)} KiB`],
    ['transport + decode', `${(entry.shown - entry.sent - entry.render_ms - entry.encode_ms).toFixed(1)} ms`],
    ['request to screen', `${(entry.shown - entry.sent).toFixed(1)} ms`],
    ['frames shown', `${fps} in the last second`],
    ['surface cells', String(s.surface_cells)],
    ['cells composited', String(s.cells_composited)],
    ['cells occluded', String(s.cells_occluded)],
    ['blocks visited', `${s.blocks_visited} of ${s.blocks_total}`],
    ['kept surface cells', String(s.surface_cells_kept)],
  ];
  fillTable('stats', rows);
}

function fillTable(id, rows) {
  const body = $(id).tBodies[0];
  body.textContent = '';
  for (const [k, v] of rows) {
    const tr = body.insertRow();
    tr.insertCell().textContent = k;
    tr.insertCell().textContent = v;
  }
}

function syncControls() {
  const active = document.activeElement;
  const set = (id, v) => { if ($(id) !== active) $(id).value = v; };
  set('iso', state.iso);
  set('iso-slider', state.iso);
  set('az', trimNumber(state.az, 1));
  set('el', trimNumber(state.el, 1));
  set('scale', trimNumber(state.scale, 3));
  for (const k of ['r', 'method', 'quant', 'composite', 'normals']) set(k, state[k]);
  $('pipeline').value = state.composite === 'add' && state.normals === 'table' ? 'paper'
    : state.composite === 'coverage' && state.normals === 'central' ? 'default' : 'custom';
  syncScene();
  drawHistogram();
}

function drawHistogram() {
  if (!histogram) return;
  const c = $('histogram'), ctx = c.getContext('2d');
  ctx.clearRect(0, 0, c.width, c.height);
  const logs = histogram.counts.map(n => Math.log1p(n));
  const top = Math.max(...logs) || 1;
  const bw = c.width / logs.length;
  ctx.fillStyle = '#7a8db0';
  logs.forEach((v, i) => { const h = (v / top) * c.height; ctx.fillRect(i * bw, c.height - h, Math.max(1, bw), h); });
  const span = histogram.hi - histogram.lo || 1;
  const marks = [[state.iso, '#ffcf5a'], ...state.layers.map(l => [l.iso, l.hex || '#ffcf5a'])];
  for (const [iso, colour] of marks) {
    const x = ((Number(iso) - histogram.lo) / span) * c.width;
    ctx.fillStyle = colour;
    ctx.fillRect(Math.round(x) - 1, 0, 2, c.height);
  }
}

function hexToUnit(hex) {
  return [1, 3, 5].map(i => trimNumber(parseInt(hex.substr(i, 2), 16) / 255, 4)).join(',');
}

function fillSelect(id, values) {
  $(id).textContent = '';
  for (const v of values) $(id).add(new Option(v, v));
}

function applyInitial() {
  for (const [k, v] of info.initial) {
    if (k === 'view') { const [a, e] = v.split(',').map(Number); state.az = a; state.el = e; }
    else if (k === 'scale') state.scale = Number(v);
    else if (k === 'paper') { state.composite = 'add'; state.normals = 'table'; }
    else if (k === 'light') state.lights = state.lights ? state.lights + '; ' + v : v;
    else if (k === 'headlight') state.headlight = v === '1';
    else if (!applySceneInitial(k, v)) state[k] = v;
  }
  if (!state.iso) state.iso = info.default_iso;
  finishSceneInitial();
  initialView = { az: state.az, el: state.el, scale: state.scale };
  $('color').value = state.color;
  $('bg-on').checked = state.background !== '';
  $('lights').value = state.lights;
  $('headlight').checked = state.headlight;
}

function setUpSlider() {
  const lo = info.range[0], hi = info.range[1];
  const slider = $('iso-slider');
  slider.min = lo;
  slider.max = hi;
  const integer = /int/.test(info.type);
  slider.step = integer && hi - lo >= 50 ? 1 : (hi - lo) / 1000 || 'any';
}

function showVolume() {
  const fmt = a => a.join(' x ');
  fillTable('volume', [
    ['input', info.input], ['dims', fmt(info.dims)], ['spacing', fmt(info.spacing)], ['type', info.type],
    ['range', `${info.range[0]} .. ${info.range[1]}`], ['bytes', `${(info.bytes / 1048576).toFixed(1)} MiB${info.mapped ? ' (mapped)' : ''}`],
    ['loaded in', `${info.load_s} s`], ['server options', info.fixed_args.join(' ') || '(none)'],
  ]);
}

async function start() {
  $('input-name').textContent = '';
  for (;;) {
    const res = await fetch(url('info', []), { cache: 'no-store' });
    if (!res.ok) { errorSeq = mySeq; setStatus((await res.text()).trim(), true); return; }
    info = await res.json();
    $('input-name').textContent = info.input;
    if (info.ready) break;
    if (info.status.startsWith('failed')) { setStatus(info.status, true); $('load-progress').hidden = true; return; }
    $('load-progress').hidden = false;
    if (info.progress !== undefined) $('load-progress').value = info.progress;
    else $('load-progress').removeAttribute('value');
    const size = info.file_bytes ? ` of ${(info.file_bytes / 1048576).toFixed(0)} MiB` : '';
    const share = info.progress !== undefined ? ` ${Math.round(100 * info.progress)}%` : '';
    setStatus(`${info.status}${share}${size}: ${info.elapsed_s.toFixed(1)} s`);
    await new Promise(r => setTimeout(r, 250));
  }
  $('load-progress').hidden = true;
  histogram = await (await fetch(url('histogram', []), { cache: 'no-store' })).json();
  fillSelect('r', info.choices.r);
  fillSelect('method', info.choices.method);
  fillSelect('quant', info.choices.quant);
  fillSelect('composite', info.choices.composite);
  fillSelect('normals', info.choices.normals);
  $('r').disabled = $('method').disabled = info.table_given;
  applyInitial();
  setUpSlider();
  setUpScene();
  showVolume();
  window.isoview.ready = true;
  setStatus('rendering');
  changed();
}

function bindControls() {
  const slider = $('iso-slider');
  slider.addEventListener('input', () => { state.iso = String(Number(slider.value)); moving = true; changed(); });
  slider.addEventListener('change', () => { state.iso = String(Number(slider.value)); setMoving(false); changed(); });
  $('iso').addEventListener('change', () => { state.iso = $('iso').value.trim(); changed(); });
  $('az').addEventListener('change', () => { state.az = Number($('az').value) || 0; changed(); });
  $('el').addEventListener('change', () => { state.el = Number($('el').value) || 0; changed(); });
  $('scale').addEventListener('change', () => { state.scale = Math.max(0.05, Number($('scale').value) || 1); changed(); });
  $('reset').addEventListener('click', resetView);
  for (const k of ['r', 'method', 'quant', 'composite', 'normals'])
    $(k).addEventListener('change', () => { state[k] = $(k).value; changed(); });
  $('pipeline').addEventListener('change', () => {
    const p = $('pipeline').value;
    if (p === 'paper') { state.composite = 'add'; state.normals = 'table'; }
    if (p === 'default') { state.composite = 'coverage'; state.normals = 'central'; }
    changed();
  });
  $('color-pick').addEventListener('input', () => { state.color = hexToUnit($('color-pick').value); $('color').value = state.color; state.color0 = ''; changed(); });
  $('color').addEventListener('change', () => { state.color = $('color').value.trim(); state.color0 = ''; changed(); });
  const background = () => { state.background = $('bg-on').checked ? hexToUnit($('bg-pick').value) : ''; changed(); };
  $('bg-on').addEventListener('change', background);
  $('bg-pick').addEventListener('input', () => { $('bg-on').checked = true; background(); });
  $('lights').addEventListener('change', () => { state.lights = $('lights').value.trim(); changed(); });
  $('headlight').addEventListener('change', () => { state.headlight = $('headlight').checked; changed(); });
  $('save').addEventListener('click', savePng);
  $('copy').addEventListener('click', copyCommand);
  bindScene();
}

function resetView() {
  state.az = initialView.az; state.el = initialView.el; state.scale = initialView.scale;
  resetSceneCamera();
  changed();
}

function bindStage() {
  const stage = $('stage');
  stage.addEventListener('pointerdown', e => {
    stage.setPointerCapture(e.pointerId);
    pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
    stage.classList.add('dragging');
    stage.focus();
    moving = true;
    pinchDistance = pinchSpan();
  });
  stage.addEventListener('pointermove', e => {
    const p = pointers.get(e.pointerId);
    if (!p) return;
    const dx = e.clientX - p.x, dy = e.clientY - p.y;
    p.x = e.clientX; p.y = e.clientY;
    if (pointers.size >= 2) {
      const d = pinchSpan();
      if (pinchDistance > 0 && d > 0) zoomBy(d / pinchDistance);
      pinchDistance = d;
      return;
    }
    state.az -= dx * 0.4;
    state.el = Math.max(-90, Math.min(90, state.el + dy * 0.4));
    changed();
  });
  const end = e => {
    pointers.delete(e.pointerId);
    if (pointers.size === 0) { stage.classList.remove('dragging'); setMoving(false); }
    pinchDistance = pinchSpan();
  };
  stage.addEventListener('pointerup', end);
  stage.addEventListener('pointercancel', end);
  stage.addEventListener('wheel', e => {
    e.preventDefault();
    moving = true;
    if (perspective()) dolly(Math.exp(e.deltaY * 0.0015));
    else zoomBy(Math.exp(-e.deltaY * 0.0015));
    clearTimeout(wheelTimer);
    wheelTimer = setTimeout(() => setMoving(false), 120);
  }, { passive: false });
  stage.addEventListener('dblclick', resetView);
  stage.addEventListener('keydown', keyDown);
  stage.addEventListener('keyup', () => setMoving(false));
}

function pinchSpan() {
  if (pointers.size < 2) return 0;
  const [a, b] = [...pointers.values()];
  return Math.hypot(a.x - b.x, a.y - b.y);
}

function zoomBy(f) {
  if (perspective()) return dolly(1 / f);
  if (state.size) { state.size = ''; state.scale = 1; }  // the page zooms with --scale
  state.scale = Math.max(0.05, Math.min(16, state.scale * f));
  changed();
}

function keyDown(e) {
  if (sceneKey(e)) return;
  const steps = { ArrowLeft: [5, 0], ArrowRight: [-5, 0], ArrowUp: [0, 5], ArrowDown: [0, -5] };
  if (steps[e.key]) {
    e.preventDefault();
    moving = true;
    state.az += steps[e.key][0];
    state.el = Math.max(-90, Math.min(90, state.el + steps[e.key][1]));
    changed();
  } else if (e.key === '+' || e.key === '=' || e.key === '-') {
    moving = true;
    zoomBy(e.key === '-' ? 1 / 1.1 : 1.1);
  }
}

function savePng() {
  const r = window.isoview.resting;
  if (!r) return;
  const a = document.createElement('a');
  a.href = URL.createObjectURL(r.blob);
  a.download = 'isoview.png';
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10000);
}

async function copyCommand() {
  const text = $('command').value;
  try {
    await navigator.clipboard.writeText(text);
    setStatus('command copied');
  } catch (e) {
    $('command').select();
    document.execCommand('copy');
    setStatus('command selected and copied');
  }
}

bindControls();
bindStage();
start().catch(e => setStatus('cannot start: ' + e, true));
