// The latency measurement itself, short, on the CPU backend with a small image: it must see
// coarse frames during a drag and a final one after it, and it reports the numbers (also to
// results/latency.json).
import assert from 'node:assert/strict';
import { mkdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';
import { measureLatency, print } from './latency.mjs';
import { repoRoot, startServer } from './lib/server.mjs';

test('input-to-display latency in Chromium, CPU backend', { timeout: 300000 }, async () => {
  const server = await startServer(['--demo-size', '64', '--quiet']);
  try {
    const r = await measureLatency({ url: server.url, size: '256x256', moves: 60 });
    print(r);
    const dir = path.join(repoRoot, 'tests/e2e/results');
    mkdirSync(dir, { recursive: true });
    writeFileSync(path.join(dir, 'latency.json'), `${JSON.stringify(r, null, 2)}\n`);
    assert.ok(r.inputToCoarseFrameMs.count >= 5, `only ${r.inputToCoarseFrameMs.count} coarse frames in a 60-step drag`);
    assert.equal(r.coarseFrame.format, 'jpeg');
    assert.ok(r.releaseToFinalFrameMs.count >= 1);
    assert.ok(r.presetToFinalFrameMs.count >= 5);
    assert.deepEqual([r.finalFrame.width, r.finalFrame.height, r.finalFrame.format], [256, 256, 'png']);
    // Every interval is a real, positive time.
    for (const s of [r.inputToCoarseFrameMs, r.releaseToFinalFrameMs, r.presetToFinalFrameMs]) {
      assert.ok(s.median > 0 && s.median < 30000, JSON.stringify(s));
    }
  } finally {
    assert.equal(await server.stop(), 0);
  }
});
