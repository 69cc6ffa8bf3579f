// Top-down view: the floor's occupancy grid (when the world is known), the planned path and the robot.
export class MapView {
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = canvas.getContext("2d");
    this.trail = [];
    this.pose = null;
    this.path = null;
    this.world = null;
    this.background = null;
    this.view = null; // {x0, y0, scale}
  }
  setWorld(world) { this.world = world; this.background = null; this.draw(); }
  setPath(waypoints) { this.path = waypoints; this.draw(); }
  setPose(p) {
    if (typeof p.x !== "number") return;
    this.pose = p;
    const last = this.trail[this.trail.length - 1];
    if (!last || Math.hypot(last.x - p.x, last.y - p.y) > 0.02) this.trail.push({ x: p.x, y: p.y });
    if (this.trail.length > 2000) this.trail.shift();
    this.draw();
  }
  fit() {
    const pts = [...this.trail];
    if (this.path) for (const w of this.path) pts.push({ x: w[0], y: w[1] });
    if (!pts.length) pts.push({ x: 0, y: 0 });
    let [x0, x1, y0, y1] = [Infinity, -Infinity, Infinity, -Infinity];
    for (const p of pts) { x0 = Math.min(x0, p.x); x1 = Math.max(x1, p.x); y0 = Math.min(y0, p.y); y1 = Math.max(y1, p.y); }
    const span = Math.max(x1 - x0, y1 - y0, 3);
    const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
    const scale = Math.min(this.canvas.width, this.canvas.height) / (span * 1.3);
    this.view = { cx, cy, scale };
  }
  toPx(x, y) {
    const v = this.view;
    return [this.canvas.width / 2 + (x - v.cx) * v.scale, this.canvas.height / 2 - (y - v.cy) * v.scale];
  }
  draw() {
    this.fit();
    const { ctx, canvas } = this;
    ctx.fillStyle = "#0b1015";
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    // a 1 m grid
    ctx.strokeStyle = "#1c2630";
    ctx.lineWidth = 1;
    const v = this.view;
    const half = canvas.width / v.scale;
    for (let g = Math.floor(v.cx - half); g <= v.cx + half; g++) {
      const [px] = this.toPx(g, 0); ctx.beginPath(); ctx.moveTo(px, 0); ctx.lineTo(px, canvas.height); ctx.stroke();
    }
    for (let g = Math.floor(v.cy - half); g <= v.cy + half; g++) {
      const [, py] = this.toPx(0, g); ctx.beginPath(); ctx.moveTo(0, py); ctx.lineTo(canvas.width, py); ctx.stroke();
    }
    this.drawWalls();
    if (this.path && this.path.length) {
      ctx.strokeStyle = "#d29922"; ctx.lineWidth = 2; ctx.setLineDash([6, 4]); ctx.beginPath();
      this.path.forEach((w, i) => { const [px, py] = this.toPx(w[0], w[1]); i ? ctx.lineTo(px, py) : ctx.moveTo(px, py); });
      ctx.stroke(); ctx.setLineDash([]);
    }
    if (this.trail.length > 1) {
      ctx.strokeStyle = "#3fb950"; ctx.lineWidth = 2; ctx.beginPath();
      this.trail.forEach((p, i) => { const [px, py] = this.toPx(p.x, p.y); i ? ctx.lineTo(px, py) : ctx.moveTo(px, py); });
      ctx.stroke();
    }
    if (this.pose) {
      const [px, py] = this.toPx(this.pose.x, this.pose.y);
      const yaw = ((this.pose.yaw || 0) * Math.PI) / 180;
      const r = Math.max(0.25 * v.scale, 6);
      ctx.fillStyle = "#58a6ff";
      ctx.beginPath();
      ctx.moveTo(px + Math.cos(yaw) * r * 1.4, py - Math.sin(yaw) * r * 1.4);
      ctx.lineTo(px + Math.cos(yaw + 2.5) * r, py - Math.sin(yaw + 2.5) * r);
      ctx.lineTo(px + Math.cos(yaw - 2.5) * r, py - Math.sin(yaw - 2.5) * r);
      ctx.closePath(); ctx.fill();
    }
  }
  drawWalls() {
    const w = this.world;
    if (!w || !w.floors) return;
    const floor = (this.pose && this.pose.floor) || Object.keys(w.floors)[0];
    const f = w.floors[floor];
    if (!f || !f.walls) return;
    this.ctx.fillStyle = "#3a4653";
    for (const [x0, y0, x1, y1] of f.walls) {
      const [ax, ay] = this.toPx(x0, y1); const [bx, by] = this.toPx(x1, y0);
      this.ctx.fillRect(ax, ay, Math.max(bx - ax, 1), Math.max(by - ay, 1));
    }
  }
}
