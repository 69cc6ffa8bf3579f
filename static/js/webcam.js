// The operator's camera: JPEG frames at a few per second, to the host for posture recognition.
export class Webcam {
  constructor(video, onFrame, fps = 8) {
    this.video = video;
    this.onFrame = onFrame;
    this.fps = fps;
    this.stream = null;
    this.timer = null;
    this.canvas = document.createElement("canvas");
  }
  async toggle() {
    if (this.stream) { this.stop(); return false; }
    this.stream = await navigator.mediaDevices.getUserMedia({ video: { width: 640, height: 480 }, audio: false });
    this.video.srcObject = this.stream;
    this.timer = setInterval(() => this.grab(), 1000 / this.fps);
    return true;
  }
  stop() {
    clearInterval(this.timer);
    for (const t of this.stream.getTracks()) t.stop();
    this.stream = null;
    this.video.srcObject = null;
  }
  grab() {
    const v = this.video;
    if (!v.videoWidth) return;
    this.canvas.width = v.videoWidth;
    this.canvas.height = v.videoHeight;
    this.canvas.getContext("2d").drawImage(v, 0, 0);
    this.canvas.toBlob((b) => b && this.onFrame(b, performance.now() / 1000), "image/jpeg", 0.8);
  }
}
