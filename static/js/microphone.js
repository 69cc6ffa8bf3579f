// Push-to-talk: MediaRecorder (webm/opus) while the button is held; the whole utterance goes to the host.
export class Microphone {
  constructor(onUtterance) {
    this.onUtterance = onUtterance;
    this.recorder = null;
    this.chunks = [];
    this.recording = false;
  }
  async start() {
    const stream = await navigator.mediaDevices.getUserMedia({ audio: { channelCount: 1 } });
    const mime = MediaRecorder.isTypeSupported("audio/webm;codecs=opus") ? "audio/webm;codecs=opus" : "";
    this.recorder = new MediaRecorder(stream, mime ? { mimeType: mime } : {});
    this.chunks = [];
    this.recorder.ondataavailable = (e) => e.data.size && this.chunks.push(e.data);
    this.recorder.onstop = () => {
      for (const t of stream.getTracks()) t.stop();
      const blob = new Blob(this.chunks, { type: this.recorder.mimeType });
      const duration = (performance.now() - this.started) / 1000;
      if (blob.size) this.onUtterance(blob, blob.type.includes("ogg") ? "ogg" : "webm", duration);
    };
    this.started = performance.now();
    this.recorder.start();
    this.recording = true;
  }
  stop() {
    if (this.recorder && this.recording) this.recorder.stop();
    this.recording = false;
  }
}
