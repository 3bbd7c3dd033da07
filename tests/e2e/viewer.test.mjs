// The viewer in real headless Chromium against a freshly started `volcast serve` (small demo
// phantom, small images): the page loads, frames arrive and are not blank, mouse, wheel and touch
// move the view, presets, modes and the clip box change the image, TFs save and load in the
// CLI's format, and two browsers keep their own cameras.
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { after, before, describe, test } from 'node:test';
import { canvasPixels, canvasStats, launchBrowser, meanAbsDiff, waitForFrames } from './lib/browser.mjs';
import { repoRoot, startServer, volcastBinary } from './lib/server.mjs';

const SIZE = '160x160';
let server, browser;
const pageErrors = [];

before(async () => {
  server = await startServer(['--demo-size', '48']);
  browser = await launchBrowser();
});
after(async () => {
  await browser?.close();
  const code = await server?.stop();
  assert.equal(code, 0, `volcast serve did not exit cleanly:\n${server?.output()}`);
  assert.deepEqual(pageErrors, []);
});

async function openViewer(query = `?size=${SIZE}`) {
  const page = await browser.newPage();
  page.on('pageerror', (e) => pageErrors.push(e.message));
  await page.goto(server.url + query);
  await waitForFrames(page, { final: true });
  await settle(page, async () => {}, { sends: false });  // the page's own first message shown
  return page;
}

const drawn = (page) => page.evaluate(() => window.volcastViewer.framesDrawn);

// Runs an action and waits for the full-quality frame of the newest input it caused (an
// action that sends nothing new: pass sends = false).
async function settle(page, action, { sends = true } = {}) {
  const before = await page.evaluate(() => window.volcastViewer.connection.seq);
  await action();
  await page.waitForFunction(({ before, sends }) => {
    const v = window.volcastViewer, c = v.connection;
    return (!sends || c.seq > before) && c.pending === null && v.lastFrame && v.lastFrame.final &&
      v.lastFrame.inputSeq === c.seq;
  }, { before, sends }, { timeout: 20000, polling: 20 });
}

async function drag(page, dx, dy, { steps = 12, button = 'left' } = {}) {
  const box = await page.locator('#view').boundingBox();
  const x = box.x + box.width / 2, y = box.y + box.height / 2;
  await page.mouse.move(x, y);
  await page.mouse.down({ button });
  for (let i = 1; i <= steps; ++i) {
    await page.mouse.move(x + (dx * i) / steps, y + (dy * i) / steps);
    await page.waitForTimeout(20);
  }
  await page.mouse.up({ button });
}

describe('volcast serve in Chromium', () => {
  test('the page loads and a frame that is not blank arrives', async () => {
    const page = await openViewer();
    const s = await canvasStats(page);
    assert.deepEqual([s.width, s.height], [160, 160]);
    assert.ok(s.litFraction > 0.05, `only ${(s.litFraction * 100).toFixed(1)}% of pixels lit`);
    assert.ok(s.litFraction < 0.95, 'the whole canvas is lit: no volume against the background');
    const last = await page.evaluate(() => window.volcastViewer.lastFrame);
    assert.equal(last.format, 'png');
    assert.equal(last.final, true);
    assert.match(await page.textContent('#hud-fps'), /\d+ fps/);
    assert.match(await page.textContent('#hud-frame'), /\d+\.\d ms/);
    assert.match(await page.textContent('#volume-info'), /48×48×48 u8/);
    assert.match(await page.textContent('#st-backend'), /^cpu/);
    await page.close();
  });

  test('a drag orbits the view, coarse JPEG while moving, lossless PNG at rest', async () => {
    const page = await openViewer();
    const before = await canvasPixels(page);
    const frames0 = await page.evaluate(() => window.volcastViewer.latencies.length);
    await settle(page, () => drag(page, 120, 40));
    const after = await canvasPixels(page);
    const diff = meanAbsDiff(before, after);
    assert.ok(diff > 2, `the view hardly changed (mean diff ${diff.toFixed(2)})`);
    const frames = await page.evaluate((n) => window.volcastViewer.latencies.slice(n), frames0);
    const coarse = frames.filter((f) => !f.final);
    assert.ok(coarse.length >= 1, 'no coarse frame while dragging');
    assert.ok(coarse.every((f) => f.format === 'jpeg'));
    const last = frames[frames.length - 1];
    assert.equal(last.final, true);
    assert.equal(last.format, 'png');
    assert.deepEqual([last.width, last.height], [160, 160]);
    for (const f of frames) assert.ok(f.ms > 0 && f.ms < 10000, `latency ${f.ms}`);
    await page.close();
  });

  test('wheel zooms, right-drag pans, double-click resets', async () => {
    const page = await openViewer();
    const start = await canvasPixels(page);
    const startStats = await canvasStats(page);
    const box = await page.locator('#view').boundingBox();
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await settle(page, () => page.mouse.wheel(0, -400));
    const zoomed = await canvasStats(page);
    assert.ok(zoomed.litFraction > startStats.litFraction, 'zooming in did not enlarge the volume');
    const zoomedPixels = await canvasPixels(page);
    assert.ok(meanAbsDiff(start, zoomedPixels) > 2, 'the wheel did not zoom');
    await settle(page, () => drag(page, 40, 0, { button: 'right' }));
    const panned = await canvasPixels(page);
    assert.ok(meanAbsDiff(zoomedPixels, panned) > 2, 'a right-drag did not pan');
    await settle(page, () => page.dblclick('#view'));
    const reset = await canvasPixels(page);
    assert.ok(meanAbsDiff(start, reset) < 0.5, 'double-click did not reset the view');
    await page.close();
  });

  test('two-finger touch pinches to zoom', async () => {
    const page = await openViewer();
    const before = await canvasStats(page);
    const beforePixels = await canvasPixels(page);
    // Real touch input through the DevTools protocol: two fingers moving apart.
    const box = await page.locator('#view').boundingBox();
    const cx = box.x + box.width / 2, cy = box.y + box.height / 2;
    const cdp = await page.context().newCDPSession(page);
    const touch = (type, spread) => cdp.send('Input.dispatchTouchEvent', {
      type,
      touchPoints: type === 'touchEnd' ? [] : [{ x: cx - spread, y: cy, id: 1 }, { x: cx + spread, y: cy, id: 2 }],
    });
    await settle(page, async () => {
      await touch('touchStart', 10);
      for (let i = 1; i <= 10; ++i) {
        await touch('touchMove', 10 + 4 * i);
        await page.waitForTimeout(20);
      }
      await touch('touchEnd', 0);
    });
    await cdp.detach();
    const after = await canvasStats(page);
    assert.ok(after.litFraction > before.litFraction * 1.3,
      `pinching out did not zoom in (lit ${before.litFraction.toFixed(3)} -> ${after.litFraction.toFixed(3)})`);
    assert.ok(meanAbsDiff(beforePixels, await canvasPixels(page)) > 2);
    await page.close();
  });

  test('a preset changes the image', async () => {
    const page = await openViewer();
    const before = await canvasPixels(page);
    await settle(page, () => page.selectOption('#preset', 'cool-warm'));
    const after = await canvasPixels(page);
    const diff = meanAbsDiff(before, after);
    assert.ok(diff > 3, `cool-warm looks like ct-soft-bone (mean diff ${diff.toFixed(2)})`);
    // Cool-warm is blue at the low end: blue now outweighs red somewhere it did not before.
    let blueish = 0;
    for (let i = 0; i < after.length; i += 4) if (after[i + 2] > after[i] + 20) blueish++;
    assert.ok(blueish > 20, `no blue pixels under cool-warm (${blueish})`);
    await page.close();
  });

  test('MIP, iso and the clip box change the image', async () => {
    const page = await openViewer();
    const dvr = await canvasPixels(page);
    await settle(page, () => page.selectOption('#mode', 'mip'));
    const mip = await canvasPixels(page);
    assert.ok(meanAbsDiff(dvr, mip) > 2, 'MIP looks like DVR');
    await settle(page, () => page.selectOption('#mode', 'iso'));
    const iso = await canvasPixels(page);
    assert.ok(meanAbsDiff(mip, iso) > 2, 'iso looks like MIP');
    await settle(page, () => page.selectOption('#mode', 'dvr'));
    const full = await canvasStats(page);
    // Clip x to its lower 30 %: much less of the phantom is left.
    await settle(page, () => page.evaluate(() => {
      const input = document.getElementById('clip-x-max');
      input.value = '0.3';
      input.dispatchEvent(new Event('input', { bubbles: true }));
      input.dispatchEvent(new Event('change', { bubbles: true }));
    }));
    const clipped = await canvasStats(page);
    assert.ok(clipped.litFraction < full.litFraction * 0.8,
      `clip box did not cut (lit ${full.litFraction.toFixed(3)} -> ${clipped.litFraction.toFixed(3)})`);
    await settle(page, () => page.click('#clip-reset'));
    const restored = await canvasStats(page);
    assert.ok(Math.abs(restored.litFraction - full.litFraction) < 0.01);
    await page.close();
  });

  test('dragging a TF point changes the image; save and load use the CLI format', async () => {
    const page = await openViewer();
    const before = await canvasPixels(page);
    // Drag the second-to-last control point of ct-soft-bone down to zero opacity.
    const target = await page.evaluate(() => {
      const ed = window.volcastViewer.tfEditor;
      const i = ed.points.length - 2;
      const { cx, cy } = ed.toCanvas(ed.points[i]);
      const r = ed.canvas.getBoundingClientRect();
      const k = r.width / ed.canvas.width;
      const g = ed.plot();
      return { x: r.left + cx * k, y: r.top + cy * k, bottom: r.top + g.y1 * k };
    });
    await settle(page, async () => {
      await page.mouse.move(target.x, target.y);
      await page.mouse.down();
      for (let i = 1; i <= 6; ++i) {
        await page.mouse.move(target.x, target.y + ((target.bottom - target.y) * i) / 6);
        await page.waitForTimeout(20);
      }
      await page.mouse.up();
    });
    const edited = await canvasPixels(page);
    assert.ok(meanAbsDiff(before, edited) > 1, 'dragging a TF point changed nothing');
    assert.equal(await page.inputValue('#preset'), 'custom');

    const dir = mkdtempSync(path.join(os.tmpdir(), 'volcast-tf-'));
    const [download] = await Promise.all([page.waitForEvent('download'), page.click('#tf-save')]);
    const saved = path.join(dir, 'saved.json');
    await download.saveAs(saved);
    const tf = JSON.parse(readFileSync(saved, 'utf8'));
    assert.ok(Array.isArray(tf.points) && tf.points.every((p) => p.length === 5));
    // The CLI renders with it: the same format.
    execFileSync(volcastBinary(), ['render', '--demo-size', '16', '--size', '16', '--tf', saved,
                                   '-o', path.join(dir, 'cli.png')]);

    // Load another TF from a file: the image changes to it.
    const grey = { name: 'loaded', points: [[0, 0, 0, 0, 0], [0.3, 0, 1, 0, 0.05], [1, 0, 1, 0, 0.6]] };
    const file = path.join(dir, 'green.json');
    writeFileSync(file, JSON.stringify(grey));
    await settle(page, () => page.setInputFiles('#tf-file', file));
    const green = await canvasPixels(page);
    let greenish = 0;
    for (let i = 0; i < green.length; i += 4) if (green[i + 1] > green[i] + 30 && green[i + 1] > green[i + 2] + 30) greenish++;
    assert.ok(greenish > 50, `the loaded green TF is not shown (${greenish} green pixels)`);
    assert.equal(await page.inputValue('#preset'), 'custom');
    // A broken file is refused on the page with a message, and the view stays.
    const broken = path.join(dir, 'broken.json');
    writeFileSync(broken, '{"points": 5}');
    await page.setInputFiles('#tf-file', broken);
    await page.waitForFunction(() => document.getElementById('status').classList.contains('error'));
    assert.match(await page.textContent('#status'), /broken\.json/);
    await page.close();
  });

  test('two browsers at once each keep their own camera', async () => {
    const a = await openViewer();
    const b = await openViewer();
    const bBefore = await canvasPixels(b);
    const aBefore = await canvasPixels(a);
    await settle(a, () => drag(a, -150, 0));
    assert.ok(meanAbsDiff(aBefore, await canvasPixels(a)) > 2, 'A did not turn');
    await b.waitForTimeout(300);
    assert.equal(meanAbsDiff(bBefore, await canvasPixels(b)), 0, "A's drag moved B's view");
    await a.close();
    await b.close();
  });
});

// A real dataset from ../shared/data, where the checkout has it.
const nucleon = path.join(repoRoot, '../shared/data/kan_inr/nucleon_41x41x41_uint8.raw');
test('a real volume from ../shared/data loads and renders', { skip: !existsSync(nucleon) && '../shared/data is absent' }, async () => {
  const real = await startServer([nucleon, '--dims', '41,41,41', '--type', 'u8', '--quiet']);
  const b = await launchBrowser();
  try {
    const page = await b.newPage();
    await page.goto(`${real.url}?size=128x128`);
    await waitForFrames(page, { final: true });
    assert.match(await page.textContent('#volume-info'), /nucleon_41x41x41_uint8\.raw · 41×41×41 u8/);
    const s = await canvasStats(page);
    assert.ok(s.litFraction > 0.02 && s.litFraction < 0.98, `lit ${s.litFraction}`);
  } finally {
    await b.close();
    await real.stop();
  }
});
