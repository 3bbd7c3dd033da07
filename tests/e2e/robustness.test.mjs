// Hostile input against a running `volcast serve`: malformed, binary, oversized and flooding
// WebSocket messages from a real browser, raw HTTP junk from a socket, other sites' pages; each
// is refused and the viewer beside it keeps working.
import assert from 'node:assert/strict';
import net from 'node:net';
import { after, before, describe, test } from 'node:test';
import { canvasPixels, launchBrowser, meanAbsDiff, waitForFrames } from './lib/browser.mjs';
import { startServer } from './lib/server.mjs';

let server, browser, viewer;

before(async () => {
  server = await startServer(['--demo-size', '32']);
  browser = await launchBrowser();
  viewer = await browser.newPage();
  await viewer.goto(`${server.url}?size=96x96`);
  await waitForFrames(viewer, { final: true });
  await viewer.waitForFunction(() => {
    const v = window.volcastViewer, c = v.connection;
    return c.pending === null && v.lastFrame.final && v.lastFrame.inputSeq === c.seq;
  }, null, { timeout: 20000, polling: 20 });
});
after(async () => {
  await browser?.close();
  assert.equal(await server?.stop(), 0, server?.output());
});

// The viewer still turns: a camera change arrives as a new, different final frame.
async function viewerStillWorks(azimuth) {
  const before = await canvasPixels(viewer);
  await viewer.evaluate((az) => window.volcastViewer.update({ camera: { azimuth: az } }), azimuth);
  await viewer.waitForFunction(() => {
    const v = window.volcastViewer, c = v.connection;
    return c.pending === null && v.lastFrame.final && v.lastFrame.inputSeq === c.seq;
  }, null, { timeout: 20000, polling: 20 });
  assert.ok(meanAbsDiff(before, await canvasPixels(viewer)) > 1, 'the viewer stopped updating');
  assert.equal(server.child.exitCode, null, 'the server died');
}

// Opens a bare WebSocket from a page of the server's origin, sends messages, and reports what
// came back and how it closed.
async function probe(page, messages, { waitMs = 600 } = {}) {
  return page.evaluate(async ({ messages, waitMs }) => {
    const ws = new WebSocket(`ws://${location.host}/ws`);
    ws.binaryType = 'arraybuffer';
    const texts = [];
    let frames = 0;
    const closed = new Promise((resolve) => { ws.onclose = (e) => resolve({ code: e.code, reason: e.reason }); });
    ws.onmessage = (e) => { if (typeof e.data === 'string') texts.push(JSON.parse(e.data)); else frames++; };
    await new Promise((resolve, reject) => { ws.onopen = resolve; ws.onerror = reject; });
    for (const m of messages) {
      if (typeof m === 'string') ws.send(m);
      else if (m.binary) ws.send(new Uint8Array(m.binary));
      else ws.send(m.text.repeat(m.times));
    }
    const close = await Promise.race([closed, new Promise((r) => setTimeout(() => r(null), waitMs))]);
    if (!close) ws.close();
    return { texts, frames, close };
  }, { messages, waitMs });
}

function rawHttp(bytes) {
  return new Promise((resolve) => {
    const socket = net.connect(server.port, server.host);
    let data = '';
    socket.on('data', (d) => {
      data += d;
      if (data.includes('\r\n\r\n')) socket.destroy();  // the status line and headers are enough
    });
    socket.on('error', () => resolve(data));
    socket.on('close', () => resolve(data));
    socket.setTimeout(5000, () => socket.destroy());
    socket.write(bytes);
  });
}
const statusOf = (reply) => (/^HTTP\/1\.1 (\d{3})/.exec(reply) || [])[1];

describe('hostile input', () => {
  test('malformed messages get an error each and the session goes on', async () => {
    const page = await browser.newPage();
    await page.goto(server.url);  // a page of the server's own origin
    const bad = ['{', 'null', '[1,2,3]', '{"type":"delete"}', '{"type":"update","camera":{"azimuth":"x"}}',
                 '{"type":"update","size":[1,1]}', '{"type":"update","size":[99999,99999]}',
                 '{"type":"update","render":{"step":0}}', '{"type":"update","clip":{"min":[0.9,0,0],"max":[0.1,1,1]}}',
                 '{"type":"update","tf":{"points":[[2,0,0,0,0]]}}', `{"type":"update","x":${'['.repeat(50)}${']'.repeat(50)}}`,
                 { binary: [0, 1, 2, 255] }, '{"type":"update","seq":1,"camera":{"azimuth":100}}'];
    const r = await probe(page, bad, { waitMs: 3000 });
    const errors = r.texts.filter((t) => t.type === 'error');
    assert.equal(r.texts[0].type, 'hello');
    assert.equal(errors.length, bad.length - 1, JSON.stringify(errors, null, 1));
    assert.ok(errors.some((e) => /camera\.azimuth/.test(e.message)));
    assert.ok(errors.some((e) => /binary/.test(e.message)));
    assert.ok(errors.some((e) => /clip/.test(e.message)));
    assert.ok(r.frames >= 1, 'the valid message after the junk got no frame');
    assert.equal(r.close, null, `the session was closed: ${JSON.stringify(r.close)}`);
    await page.close();
    await viewerStillWorks(60);
  });

  test('an oversized message closes only that connection', async () => {
    const page = await browser.newPage();
    await page.goto(server.url);
    const r = await probe(page, [{ text: ' ', times: 200 * 1024 }], { waitMs: 5000 });
    // The server fails the connection with 1009 (too big) without reading the rest; with the
    // rest still in flight the browser may see the reset first (1006). Either way: closed.
    assert.ok([1009, 1006].includes(r.close?.code), JSON.stringify(r));
    await page.close();
    await viewerStillWorks(90);
  });

  test('a flood is rate limited, then closed (1008)', async () => {
    const page = await browser.newPage();
    await page.goto(server.url);
    const flood = Array.from({ length: 4000 }, (_, i) => `{"type":"update","seq":${i}}`);
    const r = await probe(page, flood, { waitMs: 10000 });
    assert.ok(r.texts.some((t) => t.type === 'error' && /rate limit/.test(t.message)), JSON.stringify(r.texts.slice(0, 3)));
    assert.equal(r.close?.code, 1008, JSON.stringify(r.close));
    await page.close();
    await viewerStillWorks(120);
  });

  test("another site's page cannot connect", async () => {
    const page = await browser.newPage();
    await page.goto('about:blank');
    const result = await page.evaluate((url) => new Promise((resolve) => {
      const ws = new WebSocket(url);
      ws.onopen = () => resolve('open');
      ws.onerror = () => resolve('refused');
    }), `ws://${server.host}:${server.port}/ws`);
    assert.equal(result, 'refused');
    // And no page of the server can be framed or fetched cross-origin without CORS.
    await page.close();
    const reply = await rawHttp(`GET /ws HTTP/1.1\r\nHost: ${server.host}:${server.port}\r\nUpgrade: websocket\r\n` +
      'Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n' +
      'Origin: http://evil.example\r\n\r\n');
    assert.equal(statusOf(reply), '403');
  });

  test('viewers that close mid-frame and mid-drag harm nothing', async () => {
    for (let i = 0; i < 6; ++i) {
      const page = await browser.newPage();
      await page.goto(`${server.url}?size=512x512`);
      await page.waitForFunction(() => window.volcastViewer?.hello);
      const box = await page.locator('#view').boundingBox();
      await page.mouse.move(box.x + 100, box.y + 100);
      await page.mouse.down();
      for (let k = 0; k < 4; ++k) await page.mouse.move(box.x + 100 + 30 * k, box.y + 100);
      await page.close();  // no mouse up, frames in flight
    }
    await viewerStillWorks(210);
  });

  test('raw HTTP junk is refused and only the page is served', async () => {
    const host = `Host: ${server.host}:${server.port}\r\n`;
    const cases = [
      [`GET /../../../../etc/passwd HTTP/1.1\r\n${host}\r\n`, '404'],
      [`GET /%2e%2e/%2e%2e/etc/passwd HTTP/1.1\r\n${host}\r\n`, '404'],
      [`GET /js/../../CMakeLists.txt HTTP/1.1\r\n${host}\r\n`, '404'],
      [`GET /volume.raw HTTP/1.1\r\n${host}\r\n`, '404'],
      [`GET /ws HTTP/1.1\r\n${host}\r\n`, '404'],
      [`POST / HTTP/1.1\r\n${host}Content-Length: 3\r\n\r\nabc`, '405'],
      [`GET / HTTP/1.1\r\nHost: attacker.example\r\n\r\n`, '403'],
      [`GET / HTTP/1.1\r\n${host}X-Big: ${'a'.repeat(30000)}\r\n\r\n`, '431'],
      ['\x00\x01\x02 garbage\r\n\r\n', '400'],
      [`GET / HTTP/1.1\r\n${host}\r\n`, '200'],
    ];
    for (const [bytes, status] of cases) {
      const reply = await rawHttp(bytes);
      assert.equal(statusOf(reply), status, `${JSON.stringify(bytes.slice(0, 40))} -> ${reply.slice(0, 60)}`);
    }
    // Half a request, then silence: the server is not blocked by it.
    const idle = net.connect(server.port, server.host);
    idle.write('GET / HTTP/1.1\r\nHo');
    assert.equal(statusOf(await rawHttp(`GET /style.css HTTP/1.1\r\n${host}\r\n`)), '200');
    idle.destroy();
    await viewerStillWorks(150);
  });
});
