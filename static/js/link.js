// The console's WebSocket: JSON events by type, binary frames with a small header, reconnect with backoff.
const SETTINGS = new Set(["mode", "robot", "follow"]);

export class Link {
  constructor(url) {
    this.url = url;
    this.handlers = new Map();
    this.ws = null;
    this.backoff = 500;
    this.outbox = [];
  }
  on(type, fn) { this.handlers.set(type, fn); }
  emit(type, msg) { const fn = this.handlers.get(type); if (fn) fn(msg); }
  connect() {
    const ws = new WebSocket(this.url);
    ws.binaryType = "arraybuffer";
    ws.onopen = () => {
      this.backoff = 500;
      this.emit("open", {});
      for (const m of this.outbox.splice(0)) ws.send(m.data);
    };
    ws.onmessage = (e) => {
      let msg;
      try { msg = JSON.parse(e.data); } catch { return; }
      this.emit(msg.type || msg.kind, msg);
    };
    ws.onclose = (e) => {
      this.emit("close", { code: e.code, reason: e.reason });
      if (e.code === 4401) { location.href = "/login/?next=/"; return; }
      setTimeout(() => this.connect(), this.backoff);
      this.backoff = Math.min(this.backoff * 2, 8000);
    };
    this.ws = ws;
  }
  send(msg) {
    const data = JSON.stringify(msg);
    if (this.ws && this.ws.readyState === WebSocket.OPEN) this.ws.send(data);
    else if (msg.type === "command" || msg.type === "stop") this.outbox.push({ type: msg.type, data }); // never drop a command
    else if (SETTINGS.has(msg.type)) {
      // a mode, robot or follow choice made before the link is up is sent when it opens: the latest one of each
      this.outbox = this.outbox.filter((m) => m.type !== msg.type);
      this.outbox.push({ type: msg.type, data });
    }
  }
  // Binary: 1-byte tag, 4-byte big-endian header length, JSON header, payload.
  async sendBinary(tag, header, blob) {
    if (!this.ws || this.ws.readyState !== WebSocket.OPEN) return;
    if (tag === 1 && this.ws.bufferedAmount > 256 * 1024) return; // latest frame wins: skip when backed up
    const head = new TextEncoder().encode(JSON.stringify(header));
    const payload = new Uint8Array(await blob.arrayBuffer());
    const buf = new Uint8Array(5 + head.length + payload.length);
    buf[0] = tag;
    new DataView(buf.buffer).setUint32(1, head.length);
    buf.set(head, 5);
    buf.set(payload, 5 + head.length);
    this.ws.send(buf);
  }
}
