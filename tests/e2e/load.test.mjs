// A bounded load test: 20 scripted clients x 200 interactive inputs each (small images, every
// 25th input at rest for a full-quality frame), twice in a row against one server, sampling its
// resident memory. Every client must finish without an error and the second round must not
// leave the server bigger than the first did (memory flat, nothing per client or frame kept).
import assert from 'node:assert/strict';
import { execFile } from 'node:child_process';
import { mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { promisify } from 'node:util';
import { test } from 'node:test';
import { repoRoot, startServer, volcastBinary } from './lib/server.mjs';

const run = promisify(execFile);
const CLIENTS = Number(process.env.VOLCAST_LOAD_CLIENTS || 20);
const FRAMES = Number(process.env.VOLCAST_LOAD_FRAMES || 200);

async function round(server, label, outDir) {
  const samples = [];
  const timer = setInterval(() => samples.push(server.rssKiB()), 100);
  const json = path.join(outDir, `load-${label}.json`);
  try {
    const { stdout } = await run(volcastBinary('volcast_ws_client'), [
      '--port', String(server.port), '--clients', String(CLIENTS), '--frames', String(FRAMES),
      '--final-every', '25', '--size', '64x64', '--timeout-s', '60', '--json', json,
    ], { timeout: 240000 });
    process.stdout.write(`# ${label}:\n${stdout.replace(/^/gm, '#   ')}\n`);
  } finally {
    clearInterval(timer);
  }
  return { result: JSON.parse(readFileSync(json, 'utf8')), samples, rssAfter: server.rssKiB() };
}

test(`${CLIENTS} clients x ${FRAMES} frames, twice: no errors, memory flat`, { timeout: 600000 }, async () => {
  const outDir = path.join(repoRoot, 'tests/e2e/results');
  mkdirSync(outDir, { recursive: true });
  const server = await startServer(['--demo-size', '32', '--quiet']);
  try {
    const rssStart = server.rssKiB();
    const first = await round(server, 'round1', outDir);
    const second = await round(server, 'round2', outDir);
    for (const r of [first, second]) {
      assert.equal(r.result.failedClients, 0, JSON.stringify(r.result.errors));
      assert.equal(r.result.inputToCoarseFrameMs.count + r.result.inputToFinalFrameMs.count, CLIENTS * FRAMES);
      assert.ok(r.result.inputToFinalFrameMs.count >= CLIENTS * Math.floor(FRAMES / 25));
    }
    const peak1 = Math.max(...first.samples), peak2 = Math.max(...second.samples);
    const report = {
      clients: CLIENTS, framesPerClient: FRAMES,
      rssKiB: { start: rssStart, afterRound1: first.rssAfter, afterRound2: second.rssAfter, peakRound1: peak1, peakRound2: peak2 },
      round1: first.result, round2: second.result,
    };
    writeFileSync(path.join(outDir, 'load.json'), `${JSON.stringify(report, null, 2)}\n`);
    console.log(`# RSS KiB: start ${rssStart}, after round 1 ${first.rssAfter} (peak ${peak1}), after round 2 ${second.rssAfter} (peak ${peak2})`);
    // Round 2 does as much work again: a leak per frame or per client would show as growth
    // here. 8 MiB of slack for allocator noise.
    assert.ok(second.rssAfter - first.rssAfter < 8 * 1024, `RSS grew by ${second.rssAfter - first.rssAfter} KiB in round 2`);
    assert.ok(peak2 - peak1 < 8 * 1024, `peak RSS grew by ${peak2 - peak1} KiB in round 2`);
    assert.equal(server.child.exitCode, null);
  } finally {
    assert.equal(await server.stop(), 0, server.output());
  }
});
