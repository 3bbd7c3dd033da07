// Input-to-display latency of the viewer, measured in a real browser: a drag moves the mouse
// in steps; for each frame the page times the interval from the input event (its timeStamp)
// to the frame being drawn and composited. Also the time from a discrete change (a preset) and
// from the end of a drag to the full-quality frame on screen.
//
//   node tests/e2e/latency.mjs [--size 512x512] [--demo-size 128] [--moves 120] [--url URL]
//                              [--backend cpu|cuda|auto] [--file VOLUME] [--json out.json]
// Without --url it starts `volcast serve` itself (VOLCAST_BIN or the CI/CPU build). Where no
// browser is at hand (the GPU machine), build/.../bin/volcast_ws_client times the same
// exchange over the WebSocket without one.
import { writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { launchBrowser, waitForFrames } from './lib/browser.mjs';
import { startServer } from './lib/server.mjs';

const quantile = (v, q) => {
  if (v.length === 0) return NaN;
  const s = [...v].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.floor(q * (s.length - 1) + 0.5))];
};
const summary = (v) => ({ count: v.length, median: quantile(v, 0.5), p90: quantile(v, 0.9),
                          max: v.length ? Math.max(...v) : NaN });

export async function measureLatency({ url, size = '256x256', moves = 60, stepMs = 16 } = {}) {
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage();
    await page.goto(`${url}?size=${size}`);
    await waitForFrames(page, { final: true });
    const settled = () => page.waitForFunction(() => {
      const v = window.volcastViewer, c = v.connection;
      return c.pending === null && v.lastFrame.final && v.lastFrame.inputSeq === c.seq;
    }, null, { timeout: 60000, polling: 5 });
    await settled();  // the page's own first message is shown
    const mark = () => page.evaluate(() => window.volcastViewer.latencies.length);
    const since = (n) => page.evaluate((k) => window.volcastViewer.latencies.slice(k), n);
    const server = () => page.evaluate(() => window.volcastViewer.lastFrame);

    // A continuous drag: one mouse move every stepMs.
    const box = await page.locator('#view').boundingBox();
    const x0 = box.x + box.width / 2, y0 = box.y + box.height / 2;
    const n0 = await mark();
    await page.mouse.move(x0, y0);
    await page.mouse.down();
    const renderMs = [];
    for (let i = 1; i <= moves; ++i) {
      await page.mouse.move(x0 + 150 * Math.sin(i / 10), y0 + 40 * Math.sin(i / 7));
      await page.waitForTimeout(stepMs);
    }
    await page.mouse.up();
    await settled();
    const drag = await since(n0);
    const coarse = drag.filter((f) => !f.final).map((f) => f.ms);
    const release = drag.filter((f) => f.final).map((f) => f.ms);

    // Discrete changes: presets, one at a time, each to its full-quality frame.
    const presets = await page.evaluate(() => window.volcastViewer.hello.presets.map((p) => p.name));
    const discrete = [];
    const start = presets.indexOf(await page.inputValue('#preset'));
    for (let i = 1; i <= 6; ++i) {
      const n = await mark();
      await page.selectOption('#preset', presets[(start + i) % presets.length]);
      await settled();
      const f = (await since(n)).filter((e) => e.final);
      if (f.length) discrete.push(f[f.length - 1].ms);
      renderMs.push((await server()).renderMs);
    }
    const last = await server();
    return {
      size, moves, stepMs,
      inputToCoarseFrameMs: summary(coarse),
      releaseToFinalFrameMs: summary(release),
      presetToFinalFrameMs: summary(discrete),
      finalRenderMs: summary(renderMs),
      coarseFrame: drag.find((f) => !f.final) || null,
      finalFrame: { width: last.width, height: last.height, format: last.format },
      backend: await page.textContent('#st-backend'),
    };
  } finally {
    await browser.close();
  }
}

function print(r) {
  const f = (v) => (Number.isFinite(v) ? v.toFixed(1).padStart(8) : '       –');
  console.log(`latency in Chromium, ${r.size}, ${r.backend}`);
  console.log(`${'ms'.padEnd(34)}${'count'.padStart(6)}${'median'.padStart(8)}${'p90'.padStart(8)}${'max'.padStart(8)}`);
  for (const [name, s] of [['drag input -> coarse frame shown', r.inputToCoarseFrameMs],
                           ['drag release -> final frame shown', r.releaseToFinalFrameMs],
                           ['preset click -> final frame shown', r.presetToFinalFrameMs],
                           ['server render of a final frame', r.finalRenderMs]]) {
    console.log(`${name.padEnd(34)}${String(s.count).padStart(6)}${f(s.median)}${f(s.p90)}${f(s.max)}`);
  }
  if (r.coarseFrame) console.log(`coarse frames: ${r.coarseFrame.width}x${r.coarseFrame.height} ${r.coarseFrame.format}`);
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const arg = (name, fallback) => {
    const i = process.argv.indexOf(`--${name}`);
    return i > 0 ? process.argv[i + 1] : fallback;
  };
  let server = null;
  let url = arg('url');
  if (!url) {
    const args = ['--demo-size', arg('demo-size', '128'), '--quiet'];
    const file = arg('file');
    if (file) args.unshift(file);
    server = await startServer(args, { backend: arg('backend', 'cpu'), timeoutMs: 120000 });
    url = server.url;
  }
  try {
    const r = await measureLatency({ url, size: arg('size', '512x512'), moves: Number(arg('moves', '120')) });
    print(r);
    const out = arg('json');
    if (out) writeFileSync(out, `${JSON.stringify(r, null, 2)}\n`);
  } finally {
    await server?.stop();
  }
}

export { print };
