// The WebSocket to `volcast serve`: merges updates into few messages (the server keeps only the
// newest state anyway), numbers them, and unpacks binary frames
// (4-byte little-endian header length, JSON header, JPEG/PNG bytes).

const SECTIONS = ['camera', 'render', 'clip'];
const MIN_GAP_MS = 8;  // at most ~120 messages/s, within the server's rate limit

export class Connection {
  constructor(url, { onHello, onFrame, onError, onStatus }) {
    this.url = url;
    this.handlers = { onHello, onFrame, onError, onStatus };
    this.seq = 0;
    this.pending = null;       // merged update not sent yet
    this.pendingSince = 0;     // time of the first input merged into it
    this.pendingInteractive = false;
    this.inputTimes = new Map();  // seq -> time of its first input event
    this.retryMs = 500;
    this.socket = null;
    this.flushScheduled = false;
    this.lastSent = -Infinity;
    this.connect();
  }

  connect() {
    const ws = new WebSocket(this.url);
    ws.binaryType = 'arraybuffer';
    this.socket = ws;
    this.handlers.onStatus?.('connecting…');
    ws.onopen = () => {
      this.retryMs = 500;
      this.handlers.onStatus?.('connected');
    };
    ws.onmessage = (event) => this.receive(event.data);
    ws.onclose = (event) => {
      if (this.socket !== ws) return;
      const why = event.reason ? ` (${event.code} ${event.reason})` : ` (${event.code})`;
      this.handlers.onStatus?.(`disconnected${why}; reconnecting…`, true);
      setTimeout(() => this.connect(), this.retryMs);
      this.retryMs = Math.min(this.retryMs * 2, 8000);
    };
  }

  receive(data) {
    if (typeof data === 'string') {
      let message;
      try {
        message = JSON.parse(data);
      } catch {
        return;
      }
      if (message.type === 'hello') this.handlers.onHello?.(message);
      else if (message.type === 'error') this.handlers.onError?.(message.message);
      return;
    }
    const view = new DataView(data);
    if (data.byteLength < 4) return;
    const n = view.getUint32(0, true);
    if (n > data.byteLength - 4) return;
    const header = JSON.parse(new TextDecoder().decode(new Uint8Array(data, 4, n)));
    const bytes = new Uint8Array(data, 4 + n);
    // Latency is timed to the first frame that shows an input and to its full-quality frame.
    let inputTime;
    const entry = this.inputTimes.get(header.inputSeq);
    if (entry && (!entry.shown || header.final)) inputTime = entry.time;
    if (entry) entry.shown = true;
    for (const seq of this.inputTimes.keys()) {
      if (seq < header.inputSeq || (seq === header.inputSeq && header.final)) this.inputTimes.delete(seq);
    }
    this.handlers.onFrame?.(header, bytes, inputTime);
  }

  // Merges a partial update ({camera: {...}, size: [...], render: {...}, clip: {...}, tf})
  // into the next message. eventTime: when the input that caused it happened.
  update(partial, { interactive = false, eventTime = performance.now() } = {}) {
    if (!this.pending) {
      this.pending = {};
      this.pendingSince = eventTime;
    }
    for (const [key, value] of Object.entries(partial)) {
      if (SECTIONS.includes(key)) this.pending[key] = { ...(this.pending[key] || {}), ...value };
      else this.pending[key] = value;
    }
    this.pendingInteractive = interactive;
    if (this.flushScheduled) return;
    this.flushScheduled = true;
    // Updates from one event are merged (microtask); messages are at least MIN_GAP_MS apart.
    const wait = this.lastSent + MIN_GAP_MS - performance.now();
    if (wait > 0) setTimeout(() => this.flush(), wait);
    else queueMicrotask(() => this.flush());
  }

  flush() {
    this.flushScheduled = false;
    if (!this.pending || !this.socket || this.socket.readyState !== WebSocket.OPEN) return;
    const message = { type: 'update', seq: ++this.seq, interactive: this.pendingInteractive,
                      ...this.pending };
    this.inputTimes.set(this.seq, { time: this.pendingSince, shown: false });
    if (this.inputTimes.size > 256) this.inputTimes.delete(this.inputTimes.keys().next().value);
    this.pending = null;
    this.lastSent = performance.now();
    this.socket.send(JSON.stringify(message));
  }

  // Sends something as-is (tests use it for malformed input).
  sendRaw(data) {
    this.socket?.send(data);
  }
}
