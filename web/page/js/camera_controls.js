// Orbit, zoom and pan with mouse, wheel and touch (pointer events). The state is the server's
// orbit camera: azimuth/elevation in degrees, distance (1 frames the volume), pan in units of
// the volume's bounding radius.

export const DEFAULT_CAMERA = { azimuth: 30, elevation: 20, distance: 1, pan: [0, 0] };

const ORBIT_DEG_PER_PX = 0.4;
const clamp = (v, lo, hi) => Math.min(hi, Math.max(lo, v));

export class CameraControls {
  constructor(element, onChange) {
    this.element = element;
    this.onChange = onChange;  // (camera, {interactive, eventTime})
    this.camera = { ...DEFAULT_CAMERA, pan: [...DEFAULT_CAMERA.pan] };
    this.pointers = new Map();  // pointerId -> {x, y}
    this.mode = null;  // 'orbit' | 'pan' | 'pinch'
    this.pinch = null;
    element.addEventListener('pointerdown', (e) => this.down(e));
    element.addEventListener('pointermove', (e) => this.move(e));
    element.addEventListener('pointerup', (e) => this.up(e));
    element.addEventListener('pointercancel', (e) => this.up(e));
    element.addEventListener('wheel', (e) => this.wheel(e), { passive: false });
    element.addEventListener('contextmenu', (e) => e.preventDefault());
    element.addEventListener('dblclick', (e) => this.reset(e.timeStamp));
  }

  set(camera) {
    this.camera = { ...this.camera, ...camera, pan: [...(camera.pan || this.camera.pan)] };
  }

  reset(eventTime = performance.now()) {
    this.camera = { ...DEFAULT_CAMERA, pan: [0, 0] };
    this.emit(false, eventTime);
  }

  emit(interactive, eventTime) {
    this.onChange({ ...this.camera, pan: [...this.camera.pan] }, { interactive, eventTime });
  }

  down(e) {
    capture(this.element, e.pointerId);
    this.pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
    this.element.classList.add('dragging');
    if (this.pointers.size === 2) {
      this.mode = 'pinch';
      this.pinch = this.pinchGeometry();
    } else if (this.pointers.size === 1) {
      this.mode = (e.button === 1 || e.button === 2 || e.shiftKey) ? 'pan' : 'orbit';
    }
    e.preventDefault();
  }

  move(e) {
    const p = this.pointers.get(e.pointerId);
    if (!p) return;
    const dx = e.clientX - p.x, dy = e.clientY - p.y;
    p.x = e.clientX;
    p.y = e.clientY;
    const c = this.camera;
    if (this.mode === 'orbit') {
      c.azimuth = ((c.azimuth - dx * ORBIT_DEG_PER_PX + 540) % 360) - 180;
      c.elevation = clamp(c.elevation + dy * ORBIT_DEG_PER_PX, -89, 89);
    } else if (this.mode === 'pan') {
      this.panBy(dx, dy);
    } else if (this.mode === 'pinch') {
      const g = this.pinchGeometry();
      if (g.span > 0 && this.pinch.span > 0) {
        c.distance = clamp(c.distance * this.pinch.span / g.span, 0.05, 50);
      }
      this.panBy(g.x - this.pinch.x, g.y - this.pinch.y);
      this.pinch = g;
    } else {
      return;
    }
    this.emit(true, e.timeStamp);
  }

  up(e) {
    if (!this.pointers.delete(e.pointerId)) return;
    if (this.pointers.size === 1) {
      this.mode = 'orbit';  // the finger left on the screen goes on orbiting
    } else if (this.pointers.size === 0) {
      this.mode = null;
      this.element.classList.remove('dragging');
      this.emit(false, e.timeStamp);  // at rest: the server sends the full-quality frame
    }
  }

  wheel(e) {
    e.preventDefault();
    const lines = e.deltaMode === 1 ? 33 : e.deltaMode === 2 ? 400 : 1;
    const c = this.camera;
    c.distance = clamp(c.distance * Math.exp(e.deltaY * lines * 0.0015), 0.05, 50);
    this.emit(true, e.timeStamp);
  }

  panBy(dx, dy) {
    // One view height spans about 2 radii x distance at the target.
    const h = Math.max(this.element.clientHeight, 1);
    const k = 2 * this.camera.distance / h;
    const c = this.camera;
    c.pan = [clamp(c.pan[0] - dx * k, -10, 10), clamp(c.pan[1] + dy * k, -10, 10)];
  }

  pinchGeometry() {
    const [a, b] = [...this.pointers.values()];
    return { x: (a.x + b.x) / 2, y: (a.y + b.y) / 2, span: Math.hypot(a.x - b.x, a.y - b.y) };
  }
}

// Keeps a drag going outside the element; a pointer the browser does not know (synthetic
// events) just goes uncaptured.
function capture(element, pointerId) {
  try {
    element.setPointerCapture(pointerId);
  } catch {
    // not an active pointer
  }
}
