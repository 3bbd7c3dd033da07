// The viewer page: wires the camera controls, the TF editor and the panel to the connection.
import { CameraControls } from './camera_controls.js';
import { linearToHex, hexToLinear } from './colour.js';
import { Connection } from './connection.js';
import { FrameView } from './frame_view.js';
import { TfEditor } from './tf_editor.js';

const $ = (id) => document.getElementById(id);
const fmt = (v) => (Math.abs(v) >= 1000 || Number.isInteger(v) ? String(Math.round(v * 100) / 100)
                                                                   : Number(v.toPrecision(4)).toString());

// Everything the tests and the curious can inspect from the console.
const debug = { framesDrawn: 0, lastFrame: null, latencies: [], errors: [], hello: null };
window.volcastViewer = debug;

const params = new URLSearchParams(location.search);
const fixedSize = /^(\d+)x(\d+)$/.exec(params.get('size') || '');

const state = {
  camera: null,
  render: { mode: 'dvr', step: 0.5, shading: true },
  clip: { min: [0, 0, 0], max: [1, 1, 1] },
  size: [512, 512],
  time: 0,
};
let limits = { minSide: 16, maxSide: 1024 };
let helloSeen = false;

const view = $('view');
const frames = new FrameView(view, {
  hudFps: $('hud-fps'), hudFrame: $('hud-frame'), hudLatency: $('hud-latency'),
  frame: $('st-frame'), render: $('st-render'), encode: $('st-encode'),
  latency: $('st-latency'), fps: $('st-fps'), bytes: $('st-bytes'),
}, debug);

let statusTimer = null;
function status(text, isError = false) {
  const el = $('status');
  el.textContent = text;
  el.classList.toggle('error', isError);
  clearTimeout(statusTimer);
  if (isError) statusTimer = setTimeout(() => { el.textContent = ''; el.classList.remove('error'); }, 6000);
}

const url = `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`;
const connection = new Connection(url, {
  onHello: hello,
  onFrame: (header, bytes, inputTime) => frames.show(header, bytes, inputTime),
  onError: (message) => {
    debug.errors.push(message);
    if (debug.errors.length > 100) debug.errors.shift();
    status(message, true);
  },
  onStatus: (text, isError) => status(text, isError),
});
debug.connection = connection;

function send(partial, options) {
  for (const [k, v] of Object.entries(partial)) {
    state[k] = typeof v === 'object' && !Array.isArray(v) && k !== 'tf' ? { ...state[k], ...v } : v;
  }
  connection.update(partial, options);
}
debug.update = send;

// Camera.
const controls = new CameraControls(view, (camera, options) => send({ camera }, options));
$('reset-view').addEventListener('click', (e) => controls.reset(e.timeStamp));
$('projection').addEventListener('change', (e) => {
  controls.set({ projection: e.target.value });
  send({ camera: { projection: e.target.value } }, { eventTime: e.timeStamp });
});

// Image size: the canvas's pixels (capped by the server), or a fixed square.
function wantedSize() {
  if (fixedSize) return [Number(fixedSize[1]), Number(fixedSize[2])];
  const choice = $('size').value;
  const box = $('viewport');
  if (choice !== 'fit') {
    const n = Number(choice);
    return [n, n];
  }
  const dpr = Math.min(window.devicePixelRatio || 1, 2);
  let w = Math.max(1, Math.floor(box.clientWidth * dpr)), h = Math.max(1, Math.floor(box.clientHeight * dpr));
  const over = Math.max(w / limits.maxSide, h / limits.maxSide, 1);
  return [Math.floor(w / over), Math.floor(h / over)];
}

function layoutCanvas() {
  const clamp = (v) => Math.min(limits.maxSide, Math.max(limits.minSide, v));
  const [w, h] = wantedSize().map(clamp);
  const box = $('viewport');
  // CSS size: fit the viewport, keeping the image's aspect.
  const k = Math.min(box.clientWidth / w, box.clientHeight / h);
  view.style.width = `${Math.floor(w * k)}px`;
  view.style.height = `${Math.floor(h * k)}px`;
  if (view.width !== w || view.height !== h) {
    view.width = w;
    view.height = h;
  }
  if (state.size[0] !== w || state.size[1] !== h || !helloSeen) {
    state.size = [w, h];
    if (helloSeen) send({ size: [w, h] });
  }
}
let resizeTimer = null;
new ResizeObserver(() => {
  clearTimeout(resizeTimer);
  resizeTimer = setTimeout(layoutCanvas, 80);
}).observe($('viewport'));
$('size').addEventListener('change', layoutCanvas);

// Render settings.
function showIsoRow() {
  $('iso-row').hidden = state.render.mode !== 'iso';
}
$('mode').addEventListener('change', (e) => {
  const render = { mode: e.target.value };
  if (render.mode === 'iso' && state.render.iso === undefined) render.iso = Number($('iso').value);
  send({ render }, { eventTime: e.timeStamp });
  showIsoRow();
});
for (const [id, key] of [['step', 'step'], ['iso', 'iso']]) {
  const input = $(id);
  const out = $(`${id}-value`);
  const apply = (e, interactive) => {
    const v = Number(input.value);
    out.textContent = key === 'step' ? v.toFixed(2) : fmt(v);
    send({ render: { [key]: v } }, { interactive, eventTime: e.timeStamp });
  };
  input.addEventListener('input', (e) => apply(e, true));
  input.addEventListener('change', (e) => apply(e, false));
}
$('shading').addEventListener('change', (e) =>
  send({ render: { shading: e.target.checked } }, { eventTime: e.timeStamp }));

// Clip box: min and max per axis.
const clipInputs = [];
for (let axis = 0; axis < 3; ++axis) {
  for (const end of ['min', 'max']) {
    const row = document.createElement('div');
    row.className = 'row';
    const label = document.createElement('label');
    label.textContent = `${'xyz'[axis]} ${end}`;
    const input = document.createElement('input');
    Object.assign(input, { type: 'range', min: 0, max: 1, step: 0.01, value: end === 'min' ? 0 : 1,
                           id: `clip-${'xyz'[axis]}-${end}` });
    label.htmlFor = input.id;
    const out = document.createElement('output');
    out.textContent = input.value;
    row.append(label, input, out);
    $('clip').append(row);
    clipInputs.push({ axis, end, input, out });
    const apply = (e, interactive) => {
      const clip = { min: [...state.clip.min], max: [...state.clip.max] };
      let v = Number(input.value);
      // Keep min < max: push the other end along.
      if (end === 'min') {
        v = Math.min(v, 0.99);
        clip.min[axis] = v;
        if (clip.max[axis] <= v) clip.max[axis] = Math.min(1, v + 0.01);
      } else {
        v = Math.max(v, 0.01);
        clip.max[axis] = v;
        if (clip.min[axis] >= v) clip.min[axis] = Math.max(0, v - 0.01);
      }
      send({ clip }, { interactive, eventTime: e.timeStamp });
      showClip();
    };
    input.addEventListener('input', (e) => apply(e, true));
    input.addEventListener('change', (e) => apply(e, false));
  }
}
function showClip() {
  for (const { axis, end, input, out } of clipInputs) {
    const v = state.clip[end][axis];
    input.value = v;
    out.textContent = v.toFixed(2);
  }
}
$('clip-reset').addEventListener('click', (e) => {
  send({ clip: { min: [0, 0, 0], max: [1, 1, 1] } }, { eventTime: e.timeStamp });
  showClip();
});

// Transfer function.
const editor = new TfEditor($('tf-editor'), {
  onChange: (tf, options) => {
    send({ tf }, options);
    showTfControls();
  },
  onSelect: (p) => {
    $('tf-colour').disabled = !p;
    $('tf-delete').disabled = !p;
    $('tf-point').textContent = p ? `x ${p.x.toFixed(3)} · α ${p.a.toFixed(3)}` : '–';
    if (p) $('tf-colour').value = linearToHex(p.r, p.g, p.b);
  },
});
debug.tfEditor = editor;
$('tf-colour').addEventListener('input', (e) =>
  editor.setSelectedColour(hexToLinear(e.target.value), true, e.timeStamp));
$('tf-colour').addEventListener('change', (e) =>
  editor.setSelectedColour(hexToLinear(e.target.value), false, e.timeStamp));
$('tf-delete').addEventListener('click', (e) => editor.deleteSelected(e.timeStamp));
$('preset').addEventListener('change', (e) => {
  const preset = debug.hello?.presets.find((p) => p.name === e.target.value);
  if (!preset) return;
  editor.setTf(preset);
  send({ tf: editor.toJson() }, { eventTime: e.timeStamp });
  showTfControls();
});

function showTfControls() {
  const select = $('preset');
  let custom = [...select.options].find((o) => o.value === 'custom');
  if (editor.name === 'custom' && !custom) {
    custom = new Option('custom', 'custom');
    select.add(custom);
  }
  select.value = [...select.options].some((o) => o.value === editor.name) ? editor.name : 'custom';
  const [lo, hi] = editor.effectiveWindow();
  $('window-lo').value = fmt(lo);
  $('window-hi').value = fmt(hi);
  const iso = $('iso');
  iso.min = lo;
  iso.max = hi;
  iso.step = (hi - lo) / 1000;
  if (state.render.iso !== undefined) iso.value = state.render.iso;
  $('iso-value').textContent = fmt(Number(iso.value));
}

function applyWindow(e) {
  const lo = Number($('window-lo').value), hi = Number($('window-hi').value);
  if (!(Number.isFinite(lo) && Number.isFinite(hi) && hi > lo)) {
    status(`window: expected lo < hi, found ${$('window-lo').value}, ${$('window-hi').value}`, true);
    return;
  }
  editor.setWindow([lo, hi], e.timeStamp);
}
$('window-lo').addEventListener('change', applyWindow);
$('window-hi').addEventListener('change', applyWindow);
$('window-reset').addEventListener('click', (e) => editor.setWindow(null, e.timeStamp));

$('tf-save').addEventListener('click', () => {
  const tf = editor.toJson();
  const blob = new Blob([`${JSON.stringify(tf, null, 2)}\n`], { type: 'application/json' });
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = `${tf.name || 'transfer-function'}.json`;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
});
$('tf-load').addEventListener('click', () => $('tf-file').click());
$('tf-file').addEventListener('change', async (e) => {
  const file = e.target.files[0];
  e.target.value = '';
  if (!file) return;
  try {
    if (file.size > 64 * 1024) throw new Error(`larger than 64 KiB (${file.size} bytes)`);
    editor.setTf(JSON.parse(await file.text()));
    send({ tf: editor.toJson() });
    showTfControls();
    status(`loaded ${file.name}`);
  } catch (error) {
    status(`${file.name}: ${error.message}`, true);
  }
});

// Time: a slider over a series' steps; Play advances it at 10 steps/s x speed, each step once its
// frame has arrived (so a slow server is never asked to skip ahead of what it shows).
const player = { playing: false, timer: null };
debug.player = player;
function showTime() {
  $('time').value = state.time;
  $('time-value').textContent = `${state.time} / ${limits.timeSteps - 1}`;
}
function setTime(t, interactive, eventTime) {
  send({ time: t }, { interactive, eventTime });
  showTime();
}
$('time').addEventListener('input', (e) => setTime(Number(e.target.value), true, e.timeStamp));
$('time').addEventListener('change', (e) => setTime(Number(e.target.value), false, e.timeStamp));
function tick() {
  if (!player.playing) return;
  const shown = debug.lastFrame && debug.lastFrame.time === state.time;
  if (shown) setTime((state.time + 1) % limits.timeSteps, true);
  player.timer = setTimeout(tick, 100 / Number($('speed').value));
}
function play(on) {
  player.playing = on;
  $('play').textContent = on ? 'Pause' : 'Play';
  clearTimeout(player.timer);
  if (on) tick();
  else send({}, { interactive: false });  // at rest: the full-quality frame of this step
}
$('play').addEventListener('click', () => play(!player.playing));

// The server's hello: the volume, its histogram, the presets and the starting state.
function hello(h) {
  debug.hello = h;
  limits = h.limits || limits;
  const v = h.volume;
  $('volume-info').textContent =
    `${v.name} · ${v.dims.join('×')} ${v.type} · range ${fmt(v.range[0])} … ${fmt(v.range[1])}`;
  $('st-backend').textContent = `${h.backend} (${h.device})`;
  const select = $('preset');
  select.replaceChildren(...h.presets.map((p) => new Option(p.name, p.name)));
  editor.setHistogram(h.histogram);
  editor.setVolumeRange(v.range);
  if (!helloSeen) {
    // First contact: start from the server's state.
    const s = h.state;
    state.camera = s.camera;
    state.render = { ...s.render };
    state.clip = { min: [...s.clip.min], max: [...s.clip.max] };
    controls.set(s.camera);
    $('projection').value = s.camera.projection;
    $('mode').value = s.render.mode;
    $('step').value = s.render.step;
    $('step-value').textContent = Number(s.render.step).toFixed(2);
    $('shading').checked = s.render.shading;
    state.time = s.time || 0;
    if (s.tf) editor.setTf(s.tf);
    helloSeen = true;
    layoutCanvas();
    send({ size: state.size });
  } else {
    // A reconnect: the server starts afresh, so tell it everything.
    send({ camera: controls.camera, size: state.size, render: state.render, clip: state.clip,
           tf: editor.toJson(), time: state.time });
  }
  const steps = limits.timeSteps || 1;
  $('time-panel').hidden = steps < 2;
  $('time').max = String(steps - 1);
  showTime();
  showIsoRow();
  showClip();
  showTfControls();
  status('connected');
}
