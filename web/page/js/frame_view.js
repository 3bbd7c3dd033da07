// Decodes frames in arrival order, draws them (coarse ones scaled up to the canvas), and keeps
// the numbers shown on screen: frame time, fps, input-to-display latency.

const median = (values) => {
  if (values.length === 0) return NaN;
  const s = [...values].sort((a, b) => a - b);
  return s[Math.floor(s.length / 2)];
};
const ms = (v) => (Number.isFinite(v) ? `${v.toFixed(1)} ms` : '–');

export class FrameView {
  constructor(canvas, elements, debug) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.el = elements;
    this.debug = debug;
    this.chain = Promise.resolve();
    this.drawTimes = [];      // display times in the last second (fps)
    this.recentLatency = [];  // input -> display, last 30 frames that carried an input time
  }

  show(header, bytes, inputTime) {
    this.chain = this.chain
      .then(() => createImageBitmap(new Blob([bytes], { type: `image/${header.format}` })))
      .then((bitmap) => new Promise((resolve) => {
        this.ctx.imageSmoothingEnabled = true;
        this.ctx.imageSmoothingQuality = 'high';
        this.ctx.drawImage(bitmap, 0, 0, this.canvas.width, this.canvas.height);
        bitmap.close();
        // Displayed with the next composited frame.
        requestAnimationFrame(() => {
          this.displayed(header, bytes.length, inputTime, performance.now());
          resolve();
        });
      }))
      .catch((error) => this.debug.errors.push(`frame ${header.frame}: ${error}`));
  }

  displayed(header, size, inputTime, now) {
    this.drawTimes.push(now);
    while (this.drawTimes.length && now - this.drawTimes[0] > 1000) this.drawTimes.shift();
    const latency = inputTime !== undefined ? now - inputTime : NaN;
    if (Number.isFinite(latency)) {
      this.recentLatency.push(latency);
      if (this.recentLatency.length > 30) this.recentLatency.shift();
      this.debug.latencies.push({ ms: latency, final: header.final, format: header.format,
                                  width: header.width, height: header.height });
      if (this.debug.latencies.length > 5000) this.debug.latencies.shift();
    }
    this.debug.framesDrawn += 1;
    this.debug.lastFrame = header;
    const fps = this.drawTimes.length;
    const quality = header.final ? 'final' : `coarse 1/${header.scale}`;
    const what = `${header.width}×${header.height} ${header.format} ${quality}`;
    this.el.hudFps.textContent = `${fps} fps`;
    this.el.hudFrame.textContent = `${ms(header.renderMs)} · ${what}`;
    this.el.hudLatency.textContent = `latency ${ms(median(this.recentLatency))}`;
    this.el.frame.textContent = what;
    this.el.render.textContent = `${ms(header.renderMs)} (step ${header.step.toFixed(2)})`;
    this.el.encode.textContent = ms(header.encodeMs);
    this.el.latency.textContent =
      `${ms(latency)} (median ${ms(median(this.recentLatency))})`;
    this.el.fps.textContent = String(fps);
    this.el.bytes.textContent = `${(size / 1024).toFixed(1)} KiB`;
  }
}
