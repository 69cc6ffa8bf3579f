// The operator console: one WebSocket to the host, the views it updates, and the inputs it sends.
import { Link } from "./link.js";
import { MapView } from "./mapview.js";
import { Webcam } from "./webcam.js";
import { Microphone } from "./microphone.js";

const $ = (id) => document.getElementById(id);
const state = { robot: $("robot").value || null, mode: "combined", plan: null, interaction: null };
const map = new MapView($("map"));
const link = new Link(`${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/ws/console/`);

const POSTURES = ["1Up", "1Left", "1Right", "PalmLeft", "PalmRight", "Stop", "BackUp", "BackDown", "Three",
  "LUpLeft", "LDownLeft", "LUpRight", "LDownRight", "Spread", "Fist", "TwoTogether", "Victory", "ILY",
  "Shaka", "OK", "ThumbUp", "Pinch", "Rock", "Four", "ThumbDown"];
for (const p of POSTURES) $("capture-label").append(new Option(p, p));

function say(text, cls = "") {
  const el = document.createElement("div");
  el.textContent = text;
  if (cls) el.className = cls;
  $("messages").replaceChildren(el);
}

function setLink(connected) {
  const el = $("link");
  el.textContent = connected ? "已连接" : "未连接";
  el.className = "pill " + (connected ? "on" : "off");
  el.dataset.state = connected ? "on" : "off";
}

function setMode(mode) {
  state.mode = mode;
  document.querySelectorAll(".mode").forEach((b) => b.classList.toggle("active", b.dataset.mode === mode));
}

// what the host's statuses and the robot's part states read as; data-status keeps the raw value
const WORDS = {
  queued: "排队中", running: "执行中", done: "完成", failed: "失败", rejected: "未执行", waiting: "等待补充",
  cancelled: "已取消", answered: "已答复", pending: "待发送", acked: "已送达", stopped: "已停止", 查询: "查询",
  down: "放下", lifted: "抬起", open: "张开", closed: "闭合", extended: "伸出", retracted: "收回",
  left_limb: "左臂", right_limb: "右臂", clamp: "夹钳", scissors: "剪刀", speculum: "窥镜",
};
const word = (w) => WORDS[w] || w;
// a record that is the check of an order on a condition says what the look found, and which
// record did (or refused) what follows it
function statusOf(rec) {
  const c = rec.condition;
  if (!c) return word(rec.status);
  const found = { done: `发现${c.thing}`, failed: `未发现${c.thing}`, queued: `待检查${c.thing}`, running: `检查${c.thing}中` };
  return (found[rec.status] || word(rec.status)) + (c.followup != null ? ` → #${c.followup}` : "");
}

const fmt = (x, d = 3) => (typeof x === "number" ? x.toFixed(d) : "–");

function showTelemetry(t) {
  const p = t.pose || {};
  $("pose").textContent = `x ${fmt(p.x)} m · y ${fmt(p.y)} m · z ${fmt(p.z)} m · 航向 ${fmt(p.yaw, 1)}°`;
  $("pose").dataset.x = p.x; $("pose").dataset.y = p.y; $("pose").dataset.yaw = p.yaw;
  $("gait").textContent = t.gait || "–";
  $("speed").textContent = t.speed_mm_s != null ? `${t.speed_mm_s} mm/s` : "–";
  $("limbs").textContent = t.limbs ? Object.entries(t.limbs).map(([k, v]) => `${word(k)} ${word(v)}`).join(" · ") : "–";
  $("tools").textContent = (t.tools ? Object.entries(t.tools).map(([k, v]) => `${word(k)} ${word(v)}`).join(" · ") : "–") +
    (t.holding ? ` · 夹着${t.holding}` : "");
  const s = t.stability;
  $("stability").textContent = s ? `${s.stable ? "稳定" : "不稳定"} (裕度 ${fmt(s.margin_m, 3)} m)` : "–";
  map.setRobot(t);
}

// One planned action as an operator reads it; the raw parameters stay in its tooltip.
const LIMBS = { left_limb: "左臂", right_limb: "右臂" };
const TOOLS = { clamp: "夹钳", scissors: "剪刀", speculum: "窥镜" };
const TOOL_OPS = { open: "张开", close: "闭合", extend: "伸出", retract: "收回" };
const num = (x, d = 1) => (typeof x === "number" ? String(+x.toFixed(d)) : "?");
function heading(deg) {
  const h = Math.round(deg);
  return { 0: "向前", 180: "向后", [-180]: "向后", 90: "向左", [-90]: "向右" }[h] || `朝 ${num(deg)}°`;
}
function describeAction(type, a) {
  const pace = [a.speed_mm_s != null ? `${a.speed_mm_s} mm/s` : "", a.gait || ""].filter(Boolean).join(" · ");
  switch (type) {
    case "walk": return `行走 ${num(a.distance_m, 2)} m ${heading(a.heading_deg)} · ${pace}`;
    case "turn": return `${a.angle_deg >= 0 ? "左转" : "右转"} ${num(Math.abs(a.angle_deg))}°`;
    case "follow_path": {
      const w = a.waypoints || [], end = w[w.length - 1] || [];
      const floor = end.length > 2 ? (end[2] === 0 ? " 室外" : ` ${end[2]}楼`) : "";
      return `沿路线行走 ${w.length} 个路点 → (${num(end[0])}, ${num(end[1])})${floor} · ${pace}`;
    }
    case "body_rotate": return `机身旋转 ${num(a.angle_deg)}°`;
    case "body_height": return a.level === "hunker" ? "机身降低" : "机身升起";
    case "set_gait": return `切换步态 ${a.gait}`;
    case "set_speed": return `速度设为 ${a.speed_mm_s} mm/s`;
    case "limb_lift": return `抬起${LIMBS[a.limb] || a.limb}`;
    case "limb_lower": return `放下${LIMBS[a.limb] || a.limb}`;
    case "limb_reach": return `${LIMBS[a.limb] || a.limb}伸到 (${num(a.x, 2)}, ${num(a.y, 2)}, ${num(a.z, 2)}) m`;
    case "tool": return `${TOOL_OPS[a.op] || a.op}${TOOLS[a.tool] || a.tool}`;
    case "observe": return a.object ? `观察 ${a.object}` : "观察四周";
    case "wait": return `等待 ${num(a.duration_s)} s`;
    case "stop": return "停止";
    default: return type;
  }
}

function showInteraction(rec) {
  if (!rec) return;
  state.interaction = rec;
  const cmd = rec.fused_command || rec.command;
  $("command-json").textContent = JSON.stringify(cmd, null, 1);
  $("brackets").textContent = rec.brackets || brackets(cmd);
  $("command-status").textContent = statusOf(rec) + (rec.reason ? ` · ${rec.reason}` : "");
  $("command-status").className = `status ${rec.condition && ["done", "failed"].includes(rec.status) ? "s-looked" : `s-${rec.status}`}`;
  $("command-status").dataset.status = rec.status;
  const ol = $("plan");
  ol.replaceChildren();
  // a route question (去a306怎么走) has a plan to show and nothing sent: no outcomes
  const answered = rec.status === "answered";
  const shown = answered ? ((rec.plan && rec.plan.actions) || []).map((a) => ({ type: a.type, action: a, status: "查询" }))
    : (rec.actions || []);
  const route = [];
  for (const a of shown) {
    const li = document.createElement("li");
    const params = Object.entries(a.action).filter(([k]) => !["id", "type", "source", "estimate_s"].includes(k))
      .map(([k, v]) => `${k}=${typeof v === "object" ? JSON.stringify(v).slice(0, 60) : v}`).join(" ");
    li.innerHTML = `<span class="step"></span> <span class="bar-outer"><span class="bar-inner"></span></span> <small></small>`;
    const step = li.querySelector(".step");
    step.textContent = describeAction(a.type, a.action) + (a.action.estimate_s ? ` · 约 ${Math.ceil(a.action.estimate_s)} s` : "");
    step.title = `${a.type} ${params}`;
    li.dataset.type = a.type;
    li.querySelector(".bar-inner").style.width = `${Math.round((a.progress || 0) * 100)}%`;
    li.querySelector("small").textContent = word(a.status) + (a.result && a.result.reason ? ` · ${a.result.reason}` : "");
    li.dataset.status = a.status;
    ol.append(li);
    if (a.type === "follow_path" && a.action.waypoints) route.push(...a.action.waypoints);
  }
  // the whole way the plan walks (去a306检查一下然后回来: there and back); none: no stale route
  map.setPath(route.length ? route : null);
  if (answered) say(`${rec.text}：${rec.reason}`, "route");
  else if (!rec.plan && rec.reason) say(`未执行：${rec.reason}`, "error");
  addHistory(rec);
}

const MODE_ZH = { posture: "手势模式", speech: "语音模式", combined: "组合模式" };
const SOURCE_ZH = { text: "文字", speech: "语音", posture: "手势", fused: "语音+手势" };

function addHistory(rec) {
  let li = document.querySelector(`#history li[data-id="${rec.id}"]`);
  if (!li) {
    li = document.createElement("li");
    li.dataset.id = rec.id;
    $("history").prepend(li);
    while ($("history").children.length > 50) $("history").lastChild.remove();
  }
  li.textContent = `#${rec.id} [${MODE_ZH[rec.mode] || rec.mode}·${SOURCE_ZH[rec.source] || rec.source}] ${rec.text || "(手势)"} → ${statusOf(rec)}`;
  li.className = rec.condition && ["done", "failed"].includes(rec.status) ? "s-looked" : `s-${rec.status}`;
  li.dataset.status = rec.status;
  // a said or typed command comes back to the box to send again or edit
  if (rec.text) {
    li.title = "点击重新填入指令框";
    li.onclick = () => { $("command-text").value = rec.text; $("command-text").focus(); };
  }
}

// The paper's bracket notation, for display (the host sends its own rendering with dispatches).
function brackets(cmd) {
  if (!cmd || !cmd.actions) return "";
  const q = (s) => `'${s}'`;
  return "[" + cmd.actions.map((a) => {
    const mods = [];
    if (a.direction) mods.push(`[${q("towards")},${q("pre")}],[${q(a.direction)},${q("dir")}]`);
    if (a.distance) { const [k, v] = Object.entries(a.distance)[0]; mods.push(`[${q(v)},${q("dis")}],[${q(k)},${q("unit")}]`); }
    if (a.angle_deg) mods.push(`[${q(a.angle_deg)},${q("dis")}],[${q("deg")},${q("unit")}]`);
    if (a.target) mods.push(`[${q(a.target.name)},${q("dis_g")}]`);
    const obj = a.object ? `[[[${q(a.object.name)},${q("obj")}]${a.object.dir ? `,[${q(a.object.dir)},${q("dir")}]` : ""}]]` : "0";
    const use = a.use ? `[[${q(a.use)},${q("use")}]]` : "0";
    return `[${q(a.verb)},${mods.length ? `[[${mods.join(",")}]]` : "0"},${obj},${use}]`;
  }).join(",") + "]";
}

function prompt(text, withConfirm) {
  $("prompt").hidden = false;
  $("prompt-text").textContent = text;
  $("confirm").hidden = !withConfirm;
}
function clearPrompt() { $("prompt").hidden = true; }

link.on("open", () => say("已连接到主机"));
link.on("close", () => { say("与主机断开，正在重连…", "error"); });
link.on("state", (m) => {
  if (m.mode) setMode(m.mode);
  // a robot picked before the host answered the pick stays picked (the first state may name the default)
  if (m.robot && (!state.picking || m.robot === state.picking)) { state.picking = null; state.robot = m.robot; $("robot").value = m.robot; }
  if (m.robots) for (const r of m.robots) if (r.id === state.robot) setLink(r.connected);
});
link.on("link", (m) => { if (m.robot === state.robot) setLink(m.connected); });
link.on("telemetry", (m) => { if (m.robot === state.robot) { setLink(true); showTelemetry(m.telemetry); } });
// What robots found in the way that the map does not show: drawn on the map in red and listed
// under it, each with a button that clears it when the way is open again.
function showBlockages() {
  const ul = $("blockages");
  ul.replaceChildren();
  for (const b of map.blockages.values()) {
    const n = b.points.length || 1;
    const x = b.points.reduce((s, p) => s + p[0], 0) / n, y = b.points.reduce((s, p) => s + p[1], 0) / n;
    const li = document.createElement("li");
    li.dataset.id = b.id;
    const text = document.createElement("span");
    const where = b.where || `${b.floor}楼 (${x.toFixed(1)}, ${y.toFixed(1)})`;
    text.textContent = `障碍：${where}附近${b.robot ? `，${b.robot} 遇到` : ""}`;
    const clear = document.createElement("button");
    clear.type = "button";
    clear.textContent = "已清除";
    clear.title = "路已经通了：路线可以再从这里走";
    clear.addEventListener("click", () => {
      clear.disabled = true;
      fetch(`/api/blockages/${b.id}`, { method: "DELETE", credentials: "same-origin" })
        .then((r) => { if (!r.ok) { clear.disabled = false; say("没能清除这个障碍", "error"); } })
        .catch(() => { clear.disabled = false; say("没能清除这个障碍", "error"); });
    });
    li.append(text, clear);
    ul.append(li);
  }
  ul.hidden = map.blockages.size === 0;
}
link.on("blockage", (m) => {
  map.setBlockage(m.blockage);
  showBlockages();
  if (m.note) say(m.note);      // a robot saw it gone on its way
});
link.on("camera", (m) => { if (m.robot === state.robot) $("camera").src = `data:image/jpeg;base64,${m.jpeg}`; });
// 剪断那边的电线 waits for a pointing (or 确认): the panel shows that command, not the last one sent,
// until it is sent, refused or dropped; the running one's reports only update the history meanwhile
function showPending(m, label) {
  if (!m.command) return;
  state.pending = true;
  $("command-json").textContent = JSON.stringify(m.command, null, 1);
  $("brackets").textContent = m.brackets || brackets(m.command);
  $("command-status").textContent = label;
  $("command-status").className = "status s-waiting";
  $("command-status").dataset.status = "waiting";
  $("plan").replaceChildren();
}
function endPending() { state.pending = false; }

link.on("interaction", (m) => {
  if (!state.pending && (!state.interaction || m.interaction.id >= state.interaction.id)) showInteraction(m.interaction);
  else addHistory(m.interaction);
});
link.on("dispatched", (m) => {
  endPending();
  clearPrompt();
  showInteraction({ ...m.interaction, brackets: m.brackets });
  // 如果发现…就…: the look is sent; say what follows it, and on what
  if (m.event && m.event.kind === "conditional") say(m.event.text);
});
link.on("route", (m) => { endPending(); showInteraction(m.interaction); });
link.on("ask", (m) => { prompt(m.text || m.prompt || "请指向目标方向", false); showPending(m, "等待指向"); });
link.on("confirm_request", (m) => { prompt(m.text || m.prompt || "确认执行？", true); showPending(m, "等待确认"); });
link.on("rejected", (m) => { endPending(); clearPrompt(); say(`已拒绝：${m.text || m.reason}`, "error"); });
link.on("cancelled", (m) => { endPending(); clearPrompt(); say(m.text || "已取消"); });
link.on("mode", (m) => { setMode(m.mode); say(m.text || `已切换到${MODE_ZH[m.mode] || m.mode}`); });
link.on("ack", (m) => say(m.text || "好的"));
link.on("info", (m) => say(m.text));
link.on("error", (m) => { state.picking = null; say(m.reason, "error"); });
link.on("transcript", (m) => {
  const t = m.transcript;
  $("command-text").value = t.text;
  const warn = (t.warnings || []).includes("clipped") ? "（录音削波，请离麦克风远一点）" : "";
  say(`识别：${t.text}` + (t.raw && t.raw !== t.text ? `  ← 原始：${t.raw}` : "") + warn, warn ? "error" : "");
});
link.on("posture", (m) => { $("posture-now").textContent = `${m.posture.posture} (${m.posture.hand || "?"})`; });
function drawBoxes(dets) {
  const c = $("overlay"), v = $("webcam"), ctx = c.getContext("2d");
  c.width = v.videoWidth || 640; c.height = v.videoHeight || 480;
  ctx.clearRect(0, 0, c.width, c.height);
  ctx.lineWidth = 3; ctx.font = "16px sans-serif";
  for (const [i, d] of dets.slice(0, 2).entries()) {
    const [x0, y0, x1, y1] = d.box;
    ctx.strokeStyle = ctx.fillStyle = i === 0 ? "#3fb950" : "#d29922";
    ctx.strokeRect(x0, y0, x1 - x0, y1 - y0);
    ctx.fillText(`${d.posture} ${(d.score * 100).toFixed(0)}%`, x0 + 4, Math.max(16, y0 - 4));
  }
}

link.on("detections", (m) => {
  drawBoxes(m.detections);
  $("detections").replaceChildren(...m.detections.slice(0, 3).map((d) => {
    const li = document.createElement("li");
    li.textContent = `${d.posture} ${(d.score * 100).toFixed(0)}% ${d.hand || ""}`;
    return li;
  }));
});
link.on("captured", (m) => say(`已保存样本 ${m.posture}`));

$("command-form").addEventListener("submit", (e) => {
  e.preventDefault();
  const text = $("command-text").value.trim();
  if (!text) return;
  link.send({ type: "command", text, robot: state.robot });
  say(`发送：${text}`);
});
$("stop").addEventListener("click", () => link.send({ type: "stop", robot: state.robot }));
document.addEventListener("keydown", (e) => { if (e.key === "Escape") link.send({ type: "stop", robot: state.robot }); });
$("robot").addEventListener("change", () => {
  state.robot = state.picking = $("robot").value;
  link.send({ type: "robot", robot: state.robot });
});
document.querySelectorAll(".mode").forEach((b) => b.addEventListener("click", () => link.send({ type: "mode", mode: b.dataset.mode })));
$("confirm").addEventListener("click", () => link.send({ type: "confirm" }));
$("cancel").addEventListener("click", () => link.send({ type: "cancel" }));
$("follow").addEventListener("change", (e) => link.send({ type: "follow", on: e.target.checked }));
$("capture").addEventListener("click", () => link.send({ type: "capture", posture: $("capture-label").value }));

const webcam = new Webcam($("webcam"), (jpeg, t) => link.sendBinary(1, { t }, jpeg));
$("cam-toggle").addEventListener("click", async () => {
  try {
    const on = await webcam.toggle();
    $("cam-toggle").textContent = on ? "关闭摄像头" : "开启摄像头";
  } catch (err) { say(`摄像头不可用：${err.message}`, "error"); }
});

const mic = new Microphone((blob, fmt, duration) => link.sendBinary(2, { fmt, duration_s: duration }, blob));
const micBtn = $("mic");
const startMic = async () => { try { await mic.start(); micBtn.classList.add("active"); say("正在听…"); } catch (err) { say(`麦克风不可用：${err.message}`, "error"); } };
const stopMic = () => { mic.stop(); micBtn.classList.remove("active"); };
micBtn.addEventListener("mousedown", startMic);
micBtn.addEventListener("mouseup", stopMic);
micBtn.addEventListener("mouseleave", () => mic.recording && stopMic());

fetch("/api/world", { credentials: "same-origin" }).then((r) => (r.ok ? r.json() : null))
  .then((w) => { if (w) { map.setWorld(w); showBlockages(); } }).catch(() => {});
link.connect();
