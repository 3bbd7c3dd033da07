// The viewer's time slider in real headless Chromium against `volcast serve` of a 4-D NRRD (a
// blob moving along x, 4 steps): the panel appears only for a series, moving the slider changes
// the image to that step's, Play steps through the series and Pause rests on a full frame.
import assert from 'node:assert/strict';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';
import { canvasPixels, launchBrowser, meanAbsDiff, waitForFrames } from './lib/browser.mjs';
import { startServer } from './lib/server.mjs';

const N = 32, STEPS = 4;
let dir, server, browser;
const pageErrors = [];

// Step t: a Gaussian blob at x = 6 + 6t (the one the C++ tests use, coarser).
function writeSeries(file) {
  const header = `NRRD0004\ntype: uint8\ndimension: 4\nsizes: ${N} ${N} ${N} ${STEPS}\n` +
    'kinds: domain domain domain time\nencoding: raw\n\n';
  const data = Buffer.alloc(N * N * N * STEPS);
  for (let t = 0; t < STEPS; ++t)
    for (let z = 0; z < N; ++z)
      for (let y = 0; y < N; ++y)
        for (let x = 0; x < N; ++x) {
          const r2 = (x - 6 - 6 * t) ** 2 + (y - N / 2) ** 2 + (z - N / 2) ** 2;
          data[((t * N + z) * N + y) * N + x] = Math.round(220 * Math.exp(-r2 / 32));
        }
  writeFileSync(file, Buffer.concat([Buffer.from(header), data]));
}

before(async () => {
  dir = mkdtempSync(path.join(os.tmpdir(), 'volcast-series-'));
  const file = path.join(dir, 'blob4d.nrrd');
  writeSeries(file);
  server = await startServer([file, '--tf', 'cool-warm']);
  browser = await launchBrowser();
});
after(async () => {
  await browser?.close();
  const code = await server?.stop();
  rmSync(dir, { recursive: true, force: true });
  assert.equal(code, 0, `volcast serve did not exit cleanly:\n${server?.output()}`);
  assert.deepEqual(pageErrors, []);
});

async function openViewer() {
  const page = await browser.newPage();
  page.on('pageerror', (e) => pageErrors.push(e.message));
  await page.goto(`${server.url}?size=96x96`);
  await waitForFrames(page, { final: true });
  return page;
}

// Waits for the full-quality frame of step t, the newest input shown.
async function restAt(page, t) {
  await page.waitForFunction((t) => {
    const v = window.volcastViewer, c = v.connection;
    return c.pending === null && v.lastFrame && v.lastFrame.final && v.lastFrame.time === t &&
      v.lastFrame.inputSeq === c.seq;
  }, t, { timeout: 20000, polling: 20 });
}

async function slideTo(page, t) {
  await page.evaluate((t) => {
    const s = document.getElementById('time');
    s.value = String(t);
    s.dispatchEvent(new Event('input'));
    s.dispatchEvent(new Event('change'));
  }, t);
  await restAt(page, t);
}

describe('the time slider of a series in Chromium', () => {
  test('the panel shows the steps and the slider changes the image', async () => {
    const page = await openViewer();
    assert.equal(await page.isVisible('#time-panel'), true);
    assert.equal(await page.getAttribute('#time', 'max'), String(STEPS - 1));
    assert.match(await page.textContent('#volume-info'), /4 steps/);
    await restAt(page, 0);
    const first = await canvasPixels(page);
    await slideTo(page, 3);
    const last = await canvasPixels(page);
    assert.ok(meanAbsDiff(first, last) > 1, 'step 3 looks like step 0');
    assert.equal(await page.textContent('#time-value'), '3 / 3');
    await slideTo(page, 0);
    assert.ok(meanAbsDiff(first, await canvasPixels(page)) < 0.5, 'back at step 0: its image again');
    await page.close();
  });

  test('Play steps through the series and Pause rests on a full frame', async () => {
    const page = await openViewer();
    await page.selectOption('#speed', '4');
    await page.click('#play');
    assert.equal(await page.textContent('#play'), 'Pause');
    // Every step shown, wrapping around past the last one.
    await page.waitForFunction(() => {
      const v = window.volcastViewer;
      v.seenTimes = v.seenTimes || new Set();
      if (v.lastFrame) v.seenTimes.add(v.lastFrame.time);
      return v.seenTimes.size === 4 && v.lastFrame.time === 1;
    }, null, { timeout: 20000, polling: 10 });
    await page.click('#play');
    assert.equal(await page.textContent('#play'), 'Play');
    const t = await page.evaluate(() => Number(document.getElementById('time').value));
    await restAt(page, t);
    await page.close();
  });
});
