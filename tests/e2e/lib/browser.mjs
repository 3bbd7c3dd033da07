// Debian's chromium, headless, driven by playwright-core (no browser download).
import { existsSync } from 'node:fs';
import { chromium } from 'playwright-core';

export function chromiumPath() {
  const p = process.env.CHROMIUM_PATH || '/usr/bin/chromium';
  if (!existsSync(p)) throw new Error(`no chromium at ${p} (Debian package chromium; or set CHROMIUM_PATH)`);
  return p;
}

// One browser; each newPage() is a separate context (its own window, never a background tab),
// like separate people each with their own viewer.
export async function launchBrowser() {
  const browser = await chromium.launch({
    executablePath: chromiumPath(),
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync',
           '--disable-dev-shm-usage'],
  });
  return {
    browser,
    async newPage(options = {}) {
      const context = await browser.newContext({ viewport: { width: 900, height: 600 },
                                                 acceptDownloads: true, ...options });
      const page = await context.newPage();
      page.on('close', () => context.close().catch(() => {}));
      return page;
    },
    async close() { await browser.close(); },
  };
}
// Waits until the page has drawn at least `count` frames (optionally a final one).
export async function waitForFrames(page, { count = 1, final = false, after = 0, timeout = 20000 } = {}) {
  await page.waitForFunction(
    ({ count, final, after }) => {
      const v = window.volcastViewer;
      return v && v.framesDrawn >= after + count && (!final || (v.lastFrame && v.lastFrame.final));
    },
    { count, final, after }, { timeout, polling: 20 });
  return page.evaluate(() => ({ drawn: window.volcastViewer.framesDrawn, last: window.volcastViewer.lastFrame }));
}

// The view canvas's pixels, reduced in the page to numbers a test can compare.
export async function canvasStats(page) {
  return page.evaluate(() => {
    const c = document.getElementById('view');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let sum = 0, lit = 0;
    for (let i = 0; i < d.length; i += 4) {
      const y = 0.299 * d[i] + 0.587 * d[i + 1] + 0.114 * d[i + 2];
      sum += y;
      if (y > 8) lit++;
    }
    const n = d.length / 4;
    return { width: c.width, height: c.height, mean: sum / n, litFraction: lit / n };
  });
}

export async function canvasPixels(page) {
  const data = await page.evaluate(() => {
    const c = document.getElementById('view');
    return Array.from(c.getContext('2d').getImageData(0, 0, c.width, c.height).data);
  });
  return Uint8Array.from(data);
}

// Mean absolute difference per channel (0..255) between two same-sized RGBA arrays.
export function meanAbsDiff(a, b) {
  if (a.length !== b.length) throw new Error(`sizes differ: ${a.length} vs ${b.length}`);
  let s = 0, n = 0;
  for (let i = 0; i < a.length; i += 4) {
    s += Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]);
    n += 3;
  }
  return s / n;
}
