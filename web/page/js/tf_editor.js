// The transfer-function editor: the volume's histogram (log scale) behind a piecewise-linear
// opacity curve whose control points can be added, dragged, recoloured and removed; a colour
// strip shows the colour ramp. The TF is the CLI's JSON: {name, window?, points: [[x,r,g,b,a]]}
// with x in [0, 1] across the window (the volume's range when there is none).
import { cssColour } from './colour.js';

const PAD = { left: 6, right: 6, top: 8, bottom: 22 };
const HIT_PX = 9;
const MIN_GAP = 1e-4;  // points stay strictly increasing in x

export class TfEditor {
  constructor(canvas, { onChange, onSelect }) {
    this.canvas = canvas;
    this.onChange = onChange;  // (tfJson, {interactive, eventTime})
    this.onSelect = onSelect;  // (point or null)
    this.points = [];
    this.name = 'custom';
    this.window = null;  // [lo, hi] stored units, or null = volume range
    this.volumeRange = [0, 1];
    this.histogram = null;
    this.selected = -1;
    this.dragging = false;
    canvas.addEventListener('pointerdown', (e) => this.down(e));
    canvas.addEventListener('pointermove', (e) => this.move(e));
    canvas.addEventListener('pointerup', (e) => this.up(e));
    canvas.addEventListener('pointercancel', (e) => this.up(e));
    canvas.addEventListener('dblclick', (e) => this.dblclick(e));
    canvas.addEventListener('contextmenu', (e) => e.preventDefault());
    canvas.tabIndex = 0;
    canvas.addEventListener('keydown', (e) => {
      if (e.key === 'Delete' || e.key === 'Backspace') this.deleteSelected(e.timeStamp);
    });
    this.resize();
  }

  resize() {
    const dpr = Math.min(window.devicePixelRatio || 1, 2);
    const w = this.canvas.clientWidth || 300, h = this.canvas.clientHeight || 170;
    this.canvas.width = Math.round(w * dpr);
    this.canvas.height = Math.round(h * dpr);
    this.dpr = dpr;
    this.draw();
  }

  setHistogram(h) { this.histogram = h; this.draw(); }
  setVolumeRange(r) { this.volumeRange = r; this.draw(); }

  effectiveWindow() { return this.window || this.volumeRange; }

  setTf(tf) {
    if (!tf || !Array.isArray(tf.points) || tf.points.length === 0) {
      throw new Error('a transfer function needs "points": [[x, r, g, b, a], ...]');
    }
    this.points = tf.points.map(([x, r, g, b, a]) => ({ x, r, g, b, a }));
    this.name = tf.name || 'custom';
    this.window = Array.isArray(tf.window) ? [tf.window[0], tf.window[1]] : null;
    this.select(-1);
    this.draw();
  }

  toJson() {
    const tf = { name: this.name, points: this.points.map((p) => [p.x, p.r, p.g, p.b, p.a]) };
    if (this.window) tf.window = [...this.window];
    return tf;
  }

  setWindow(w, eventTime) {
    this.window = w;
    this.changed(false, eventTime);
  }

  changed(interactive, eventTime = performance.now()) {
    this.draw();
    this.onChange(this.toJson(), { interactive, eventTime });
  }

  select(i) {
    this.selected = i;
    this.onSelect?.(i >= 0 ? { ...this.points[i] } : null);
    this.draw();
  }

  setSelectedColour([r, g, b], interactive, eventTime) {
    const p = this.points[this.selected];
    if (!p) return;
    Object.assign(p, { r, g, b });
    this.name = 'custom';
    this.changed(interactive, eventTime);
  }

  deleteSelected(eventTime) {
    if (this.selected < 0 || this.points.length <= 2) return;
    this.points.splice(this.selected, 1);
    this.name = 'custom';
    this.select(-1);
    this.changed(false, eventTime);
  }

  // Geometry, in canvas pixels.
  plot() {
    const d = this.dpr;
    const x0 = PAD.left * d, x1 = this.canvas.width - PAD.right * d;
    const y0 = PAD.top * d, y1 = this.canvas.height - PAD.bottom * d;
    return { x0, x1, y0, y1, w: x1 - x0, h: y1 - y0 };
  }

  toCanvas(p) {
    const g = this.plot();
    return { cx: g.x0 + p.x * g.w, cy: g.y1 - p.a * g.h };
  }

  fromEvent(e) {
    const rect = this.canvas.getBoundingClientRect();
    const px = (e.clientX - rect.left) * (this.canvas.width / rect.width);
    const py = (e.clientY - rect.top) * (this.canvas.height / rect.height);
    const g = this.plot();
    return { px, py, x: clamp((px - g.x0) / g.w, 0, 1), a: clamp((g.y1 - py) / g.h, 0, 1) };
  }

  hit(px, py) {
    let best = -1, bestD = HIT_PX * this.dpr;
    this.points.forEach((p, i) => {
      const { cx, cy } = this.toCanvas(p);
      const d = Math.hypot(cx - px, cy - py);
      if (d <= bestD) { best = i; bestD = d; }
    });
    return best;
  }

  down(e) {
    if (e.button !== 0) return;
    capture(this.canvas, e.pointerId);
    const { px, py, x, a } = this.fromEvent(e);
    let i = this.hit(px, py);
    if (i < 0) {
      // A new point on the curve's colour at that x, at the clicked opacity.
      const c = this.evaluate(x);
      const p = { x, r: c.r, g: c.g, b: c.b, a };
      i = this.points.findIndex((q) => q.x > x);
      if (i < 0) i = this.points.length;
      if ((i > 0 && x - this.points[i - 1].x < MIN_GAP) ||
          (i < this.points.length && this.points[i].x - x < MIN_GAP)) return;
      this.points.splice(i, 0, p);
      this.name = 'custom';
      this.select(i);
      this.changed(true, e.timeStamp);
    } else {
      this.select(i);
    }
    this.dragging = true;
    e.preventDefault();
  }

  move(e) {
    if (!this.dragging || this.selected < 0) return;
    const { x, a } = this.fromEvent(e);
    const i = this.selected, p = this.points[i];
    const lo = i > 0 ? this.points[i - 1].x + MIN_GAP : 0;
    const hi = i < this.points.length - 1 ? this.points[i + 1].x - MIN_GAP : 1;
    p.x = clamp(x, lo, hi);
    p.a = a;
    this.name = 'custom';
    this.onSelect?.({ ...p });
    this.changed(true, e.timeStamp);
  }

  up(e) {
    if (!this.dragging) return;
    this.dragging = false;
    this.changed(false, e.timeStamp);
  }

  dblclick(e) {
    const { px, py } = this.fromEvent(e);
    const i = this.hit(px, py);
    if (i >= 0) {
      this.selected = i;
      this.deleteSelected(e.timeStamp);
    }
  }

  evaluate(x) {
    const pts = this.points;
    if (pts.length === 0) return { r: 1, g: 1, b: 1, a: 0 };
    if (x <= pts[0].x) return pts[0];
    if (x >= pts[pts.length - 1].x) return pts[pts.length - 1];
    let i = 1;
    while (pts[i].x < x) i++;
    const p = pts[i - 1], q = pts[i], f = (x - p.x) / (q.x - p.x);
    const mix = (u, v) => u + (v - u) * f;
    return { r: mix(p.r, q.r), g: mix(p.g, q.g), b: mix(p.b, q.b), a: mix(p.a, q.a) };
  }

  draw() {
    const ctx = this.canvas.getContext('2d');
    const g = this.plot();
    const d = this.dpr || 1;
    ctx.clearRect(0, 0, this.canvas.width, this.canvas.height);
    this.drawHistogram(ctx, g);
    // Grid: opacity quarters.
    ctx.strokeStyle = 'rgba(255,255,255,0.08)';
    ctx.lineWidth = 1;
    for (let k = 0; k <= 4; ++k) {
      const y = Math.round(g.y1 - (k / 4) * g.h) + 0.5;
      ctx.beginPath(); ctx.moveTo(g.x0, y); ctx.lineTo(g.x1, y); ctx.stroke();
    }
    if (this.points.length === 0) return;
    // Area under the opacity curve, coloured by the ramp.
    const grad = ctx.createLinearGradient(g.x0, 0, g.x1, 0);
    for (const p of this.points) grad.addColorStop(p.x, cssColour(p.r, p.g, p.b, 0.35));
    const first = this.points[0], last = this.points[this.points.length - 1];
    ctx.beginPath();
    ctx.moveTo(g.x0, g.y1);
    ctx.lineTo(g.x0, this.toCanvas({ x: 0, a: first.a }).cy);
    for (const p of this.points) { const c = this.toCanvas(p); ctx.lineTo(c.cx, c.cy); }
    ctx.lineTo(g.x1, this.toCanvas({ x: 1, a: last.a }).cy);
    ctx.lineTo(g.x1, g.y1);
    ctx.closePath();
    ctx.fillStyle = grad;
    ctx.fill();
    ctx.strokeStyle = '#e8e8e8';
    ctx.lineWidth = 1.5 * d;
    ctx.beginPath();
    ctx.moveTo(g.x0, this.toCanvas({ x: 0, a: first.a }).cy);
    for (const p of this.points) { const c = this.toCanvas(p); ctx.lineTo(c.cx, c.cy); }
    ctx.lineTo(g.x1, this.toCanvas({ x: 1, a: last.a }).cy);
    ctx.stroke();
    // Colour strip.
    const strip = ctx.createLinearGradient(g.x0, 0, g.x1, 0);
    for (const p of this.points) strip.addColorStop(p.x, cssColour(p.r, p.g, p.b));
    ctx.fillStyle = strip;
    ctx.fillRect(g.x0, g.y1 + 6 * d, g.w, 12 * d);
    // Points.
    this.points.forEach((p, i) => {
      const c = this.toCanvas(p);
      ctx.beginPath();
      ctx.arc(c.cx, c.cy, (i === this.selected ? 6 : 4.5) * d, 0, 2 * Math.PI);
      ctx.fillStyle = cssColour(p.r, p.g, p.b);
      ctx.fill();
      ctx.lineWidth = (i === this.selected ? 2.5 : 1.5) * d;
      ctx.strokeStyle = i === this.selected ? '#5fa8ff' : '#000';
      ctx.stroke();
    });
  }

  drawHistogram(ctx, g) {
    const h = this.histogram;
    if (!h || !h.counts || h.counts.length === 0) return;
    const [wlo, whi] = this.effectiveWindow();
    const [hlo, hhi] = h.range;
    const n = h.counts.length, bw = (hhi - hlo) / n;
    const peak = Math.log1p(Math.max(...h.counts));
    if (!(peak > 0) || !(whi > wlo)) return;
    ctx.fillStyle = 'rgba(140, 150, 170, 0.45)';
    for (let i = 0; i < n; ++i) {
      const a = (hlo + i * bw - wlo) / (whi - wlo), b = (hlo + (i + 1) * bw - wlo) / (whi - wlo);
      if (b < 0 || a > 1) continue;
      const x0 = g.x0 + clamp(a, 0, 1) * g.w, x1 = g.x0 + clamp(b, 0, 1) * g.w;
      const y = (Math.log1p(h.counts[i]) / peak) * g.h;
      ctx.fillRect(x0, g.y1 - y, Math.max(x1 - x0, 1), y);
    }
  }
}

function clamp(v, lo, hi) { return Math.min(hi, Math.max(lo, v)); }

// Keeps a drag going outside the element; a pointer the browser does not know (synthetic
// events) just goes uncaptured.
function capture(element, pointerId) {
  try {
    element.setPointerCapture(pointerId);
  } catch {
    // not an active pointer
  }
}
