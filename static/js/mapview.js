// Top-down view: the walls and the things of the floor the robot is on (when the world is known),
// the planned path and the robot. The things are where the robot left them (telemetry "moved"); the
// one in the clamp goes with the robot. What robots found in the way that the map does not show
// (blockages) is drawn in red until cleared. The canvas's data-floor, data-things and data-blockages
// say what it shows.
const NEAR_M = 0.3; // a moved thing is the world's one of its name within this of where it lay

export class MapView {
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = canvas.getContext("2d");
    this.trail = [];
    this.pose = null;
    this.floor = null;
    this.moved = [];
    this.holding = null;
    this.holdingFrom = null;
    this.path = null;
    this.world = null;
    this.background = null;
    this.view = null; // {x0, y0, scale}
    this.blockages = new Map(); // id -> {floor, points, cleared}
  }
  setWorld(world) {
    this.world = world; this.background = null;
    for (const b of world.blockages || []) this.blockages.set(b.id, b);
    this.draw();
  }
  setBlockage(b) {
    if (b.cleared) this.blockages.delete(b.id); else this.blockages.set(b.id, b);
    this.draw();
  }
  setPath(waypoints) { this.path = waypoints; this.draw(); }
  // the robot's telemetry: its pose, floor (null on a world with no floors: no map drawn under it),
  // what it holds and what it has moved
  setRobot(t) {
    const floor = t.floor ?? null;
    if (floor !== this.floor) this.trail = []; // another floor: the trail drawn was on the last one
    this.floor = floor;
    this.moved = Array.isArray(t.moved) ? t.moved : [];
    this.holding = t.holding || null;
    this.holdingFrom = t.holding_from || null;
    this.setPose(t.pose || {});
  }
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
    if (this.path) for (const w of this.path) if (w.length < 3 || w[2] === this.floor) pts.push({ x: w[0], y: w[1] });
    // the whole floor when it is known: where its things are, not only where the robot went
    const f = this.floorData();
    if (f && f.walls) for (const [x0, y0, x1, y1] of f.walls) pts.push({ x: x0, y: y0 }, { x: x1, y: y1 });
    if (!pts.length) pts.push({ x: 0, y: 0 });
    let [x0, x1, y0, y1] = [Infinity, -Infinity, Infinity, -Infinity];
    for (const p of pts) { x0 = Math.min(x0, p.x); x1 = Math.max(x1, p.x); y0 = Math.min(y0, p.y); y1 = Math.max(y1, p.y); }
    const cx = (x0 + x1) / 2, cy = (y0 + y1) / 2;
    const scale = Math.min(this.canvas.width / (Math.max(x1 - x0, 3) * 1.1), this.canvas.height / (Math.max(y1 - y0, 3) * 1.1));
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
    this.drawBlockages();
    this.drawThings();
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
  floorData() {
    const w = this.world;
    if (!w || !Array.isArray(w.floors) || this.floor == null) return null;
    return w.floors.find((f) => f.floor === this.floor) || null;
  }
  // the world's things as they are now: moved ones where they were left, the held one not on the floor
  things() {
    const w = this.world;
    if (!w || !Array.isArray(w.objects) || this.floor == null) return [];
    const out = [];
    for (const o of w.objects) {
      const near = (p) => p && p.floor === o.floor && Math.hypot(p.x - o.x, p.y - o.y) <= NEAR_M;
      const m = this.moved.find((m) => m.name === o.name && near(m.from));
      const at = m ? { ...o, x: m.to.x, y: m.to.y, floor: m.to.floor } : o;
      const held = this.holding && at.name === this.holding && this.holdingFrom &&
        at.floor === this.holdingFrom.floor && Math.hypot(at.x - this.holdingFrom.x, at.y - this.holdingFrom.y) <= NEAR_M;
      if (!held && at.floor === this.floor) out.push(at);
    }
    return out;
  }
  drawThings() {
    const { ctx } = this;
    const things = this.things();
    this.canvas.dataset.floor = this.floor ?? "";
    this.canvas.dataset.things = things.map((o) => o.name).join(",");
    ctx.font = "11px sans-serif";
    // labels of things close together (a306's 易燃物 and 危险品) are moved down a line until they no
    // longer cover one another
    const placed = [];
    const overlaps = (r) => placed.some((q) => r.x < q.x + q.w && q.x < r.x + r.w && r.y < q.y + q.h && q.y < r.y + r.h);
    for (const o of things) {
      const [sx, sy] = o.size || [0.2, 0.2];
      const [ax, ay] = this.toPx(o.x - sx / 2, o.y + sy / 2);
      const [bx, by] = this.toPx(o.x + sx / 2, o.y - sy / 2);
      ctx.fillStyle = o.obstacle ? "#6e7681" : "#f0883e";
      ctx.fillRect(ax, ay, Math.max(bx - ax, 4), Math.max(by - ay, 4));
      const label = { x: bx + 3, y: ay, w: ctx.measureText(o.name).width, h: 12 };
      for (let k = 0; k < 4 && overlaps(label); k++) label.y += 12;
      placed.push(label);
      ctx.fillStyle = "#c9d1d9";
      ctx.fillText(o.name, label.x, label.y + 9);
    }
    if (this.holding && this.pose) {
      const [px, py] = this.toPx(this.pose.x, this.pose.y);
      ctx.fillStyle = "#f0883e";
      ctx.fillText(`夹着 ${this.holding}`, px + 10, py + 14);
    }
  }
  drawBlockages() {
    const here = [...this.blockages.values()].filter((b) => b.floor === this.floor);
    this.canvas.dataset.blockages = String(here.length);
    const r = Math.max(0.05 * this.view.scale, 2);
    this.ctx.fillStyle = "#f85149";
    for (const b of here) for (const [x, y] of b.points) {
      const [px, py] = this.toPx(x, y);
      this.ctx.fillRect(px - r, py - r, 2 * r, 2 * r);
    }
  }
  drawWalls() {
    const f = this.floorData();
    if (!f || !f.walls) return;
    this.ctx.fillStyle = "#3a4653";
    for (const [x0, y0, x1, y1] of f.walls) {
      const [ax, ay] = this.toPx(x0, y1); const [bx, by] = this.toPx(x1, y0);
      this.ctx.fillRect(ax, ay, Math.max(bx - ax, 1), Math.max(by - ay, 1));
    }
  }
}
