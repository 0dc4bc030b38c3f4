// The operator page: a Foxglove WebSocket client (foxglove.websocket.v1) of kite-viewer on
// the page's own address. It subscribes to the json/* twins of the topics, which the
// server decodes from CDR with the same schema-driven decoder the recordings are checked
// with (common/mcap/cdr.hpp): one decoding rule, none in this file.
"use strict";

const DEG = 180 / Math.PI;
const MODES = ["NORMAL", "FALLBACK", "FAULT", "STARTING"];
const WANTED = ["kite/state", "steering/command", "guidance/heading_command",
                "guidance/reference_path", "guidance/limits", "model/parameters", "system/health"];
const TRACK_S = 6;       // [s] recent track in the wind window
const FAST_S = 20;       // [s] window of the 100 Hz plots
const SLOW_S = 300;      // [s] window of K, t_d, C0, l_r

// State, also read by the browser test (tests/viewer).
const view = (window.kiteView = {
  connected: false, messages: 0, draws: 0, t0: null, now: 0,
  kite: null, track: [], path: null, plan: null, delayPlan: null,
  gamma: [], gammaCmd: [], gammaRate: [], delta: [], latency: [],
  K: [], td: [], C0: [], lr: [], limits: null, mode: null, services: {},
  msgRate: 0, drawRate: 0, errors: [], drawMs: [], slowVersion: 0, tableVersion: 0,
});

function secs(stamp) {
  const s = Number(stamp) / 1e9;
  if (view.t0 === null) view.t0 = s;
  return s - view.t0;
}
function push(arr, t, v, keep_s) {
  arr.push([t, v]);
  while (arr.length > 0 && arr[0][0] < t - keep_s) arr.shift();
}

const handlers = {
  "kite/state": (m, t) => {
    view.kite = { theta: m.theta, phi: m.phi, gamma: m.gamma, t };
    push(view.track, t, [m.phi * DEG, m.theta * DEG], TRACK_S);
    push(view.gamma, t, m.gamma, FAST_S);
    view.now = Math.max(view.now, t);
  },
  "steering/command": (m, t) => {
    if (view.mode !== m.mode) ++view.tableVersion;
    view.mode = m.mode;
    push(view.delta, t, m.delta, FAST_S);
    const lat = (Number(m.header.publish_stamp_ns) - Number(m.header.stamp_ns)) / 1e6;
    if (m.mode !== 2 && Number(m.header.stamp_ns) > 0 && lat >= 0) push(view.latency, t, lat, FAST_S);
    view.now = Math.max(view.now, t);
  },
  "guidance/heading_command": (m, t) => {
    const last = view.gammaCmd[view.gammaCmd.length - 1];
    if (last && t > last[0]) push(view.gammaRate, t, (m.gamma_cmd - last[1]) / (t - last[0]), FAST_S);
    push(view.gammaCmd, t, m.gamma_cmd, FAST_S);
    view.plan = m.predicted_trajectory.map((p) => [p.phi * DEG, p.theta * DEG]);
    view.delayPlan = m.delay_prediction.map((p) => [p.phi * DEG, p.theta * DEG]);
  },
  "guidance/reference_path": (m) => {
    view.path = m.points.map((p) => [p.phi * DEG, p.theta * DEG]);
  },
  "guidance/limits": (m, t) => {
    view.limits = m;
    push(view.C0, t, m.c0, SLOW_S);
    push(view.lr, t, m.l_r, SLOW_S);
    ++view.slowVersion;
  },
  "model/parameters": (m, t) => {
    if (!m.valid) return;
    push(view.K, t, m.params.K, SLOW_S);
    push(view.td, t, m.params.t_d, SLOW_S);
    ++view.slowVersion;
  },
  "system/health": (m) => {
    const deadlines = (m.deadlines || []).reduce((a, d) => a + Number(d.missed_deadlines), 0);
    view.services[m.service] = {
      state: String(m.state).replace("SERVICE_", ""), deadlines,
      p99: m.cycle_time_p99_us, text: m.text, seen: performance.now(),
    };
    ++view.tableVersion;
  },
};

// ---- Foxglove WebSocket client ---------------------------------------------------------

let bySub = new Map();
function connect() {
  const ws = new WebSocket(`ws://${location.host}/`, ["foxglove.websocket.v1"]);
  ws.binaryType = "arraybuffer";
  const dec = new TextDecoder();
  ws.onopen = () => { view.connected = true; };
  ws.onclose = () => { view.connected = false; bySub = new Map(); setTimeout(connect, 1000); };
  ws.onerror = () => {};
  ws.onmessage = (ev) => {
    if (typeof ev.data === "string") {
      const msg = JSON.parse(ev.data);
      if (msg.op === "advertise") {
        const subs = [];
        for (const ch of msg.channels) {
          if (ch.encoding !== "json" || !ch.topic.startsWith("json/")) continue;
          const topic = ch.topic.slice(5);
          if (!WANTED.includes(topic)) continue;
          const id = subs.length + 1;
          bySub.set(id, topic);
          subs.push({ id, channelId: ch.id });
        }
        ws.send(JSON.stringify({ op: "subscribe", subscriptions: subs }));
      } else if (msg.op === "status" && msg.level >= 2) {
        view.errors.push(msg.message);
      }
      return;
    }
    const dv = new DataView(ev.data);
    if (dv.byteLength < 13 || dv.getUint8(0) !== 1) return;
    const topic = bySub.get(dv.getUint32(1, true));
    if (!topic) return;
    const t = secs(dv.getBigUint64(5, true));
    const m = JSON.parse(dec.decode(new Uint8Array(ev.data, 13)));
    handlers[topic](m, t);
    ++view.messages;
  };
}

// ---- drawing -----------------------------------------------------------------------------

function drawWindow() {
  const cv = document.getElementById("window");
  const f = Plot.frame(cv, { title: "Wind window", xLabel: "azimuth \u03c6 [deg]",
                             yLabel: "elevation \u03b8 [deg]", x: [-70, 70], y: [0, 80] });
  const items = [];
  if (view.path) {
    Plot.line(f, view.path.concat([view.path[0]]), "#4f8cff", 2, [8, 5]);
    items.push({ label: "reference eight", color: "#4f8cff" });
  }
  Plot.line(f, view.track.map((p) => p[1]), "#9aa6b8", 2);
  items.push({ label: `track (${TRACK_S} s)`, color: "#9aa6b8" });
  if (view.delayPlan && view.delayPlan.length) {
    Plot.line(f, view.delayPlan, "#ffb347", 3);
    items.push({ label: "delay prediction", color: "#ffb347" });
  }
  if (view.plan && view.plan.length) {
    Plot.line(f, view.plan, "#ff5fd2", 3);
    items.push({ label: "MPC prediction", color: "#ff5fd2" });
  }
  if (view.kite) {
    const x = f.sx(view.kite.phi * DEG), y = f.sy(view.kite.theta * DEG);
    const ctx = f.ctx;
    ctx.fillStyle = "#ffe14d";
    ctx.beginPath(); ctx.arc(x, y, 9, 0, 2 * Math.PI); ctx.fill();
    // heading: gamma = 0 towards the zenith, positive towards +phi (screen +x).
    const g = view.kite.gamma;
    ctx.strokeStyle = "#ffe14d"; ctx.lineWidth = 3;
    ctx.beginPath(); ctx.moveTo(x, y); ctx.lineTo(x + 30 * Math.sin(g), y - 30 * Math.cos(g)); ctx.stroke();
    items.push({ label: "kite", color: "#ffe14d" });
  }
  Plot.legend(f, items);
}

function drawPlots() {
  const now = view.now;
  const lm = view.limits ? view.limits.l_m : NaN;
  const lr = view.limits ? view.limits.l_r : NaN;
  Plot.timeSeries(document.getElementById("heading"), {
    title: "Heading \u03b3, command \u03b3_cmd and bound l_m", yLabel: "heading [rad]", window_s: FAST_S, now,
    series: [{ pts: view.gamma, color: "#9aa6b8", label: "\u03b3 (estimate)" },
             { pts: view.gammaCmd, color: "#ff5fd2", label: "\u03b3_cmd" }],
    bounds: [{ v: lm, color: "#e05555", label: "\u00b1 l_m" }, { v: -lm, color: "#e05555" }],
  });
  Plot.timeSeries(document.getElementById("rate_plot"), {
    title: "Command rate d\u03b3_cmd/dt and bound l_r", yLabel: "rate [rad/s]", window_s: FAST_S, now,
    series: [{ pts: view.gammaRate, color: "#ff5fd2", label: "d\u03b3_cmd/dt" }],
    bounds: [{ v: lr, color: "#e05555", label: "\u00b1 l_r" }, { v: -lr, color: "#e05555" }],
  });
  Plot.timeSeries(document.getElementById("delta"), {
    title: "Steering input \u03b4", yLabel: "\u03b4 [m]", window_s: FAST_S, now,
    series: [{ pts: view.delta, color: "#5fd28a", label: "\u03b4" }],
  });
  Plot.timeSeries(document.getElementById("latency_plot"), {
    title: "End-to-end latency (steering publish \u2212 measurement stamp)", yLabel: "latency [ms]",
    window_s: FAST_S, now, series: [{ pts: view.latency, color: "#ffb347", label: "latency" }],
  });
}

// K, t_d, C0, l_r change twice per figure-eight cycle: redrawn when they do (and every
// second, for the moving time axis).
let slowDrawn = -1, slowAt = 0;
function drawSlowPlots() {
  const ms = performance.now();
  if (view.slowVersion === slowDrawn && ms - slowAt < 1000) return;
  slowDrawn = view.slowVersion;
  slowAt = ms;
  const now = view.now;
  const slow = (id, title, y, pts, color, label) => Plot.timeSeries(document.getElementById(id), {
    title, yLabel: y, window_s: SLOW_S, now, series: [{ pts, color, label }] });
  slow("gain", "Identified steering gain K", "K [rad/(s m)]", view.K, "#4f8cff", "K");
  slow("delay", "Identified dead time t_d", "t_d [s]", view.td, "#4f8cff", "t_d");
  slow("c0", "Nominal gain C0 of the Smith predictor", "C0 [m/rad]", view.C0, "#5fd28a", "C0");
  slow("lr", "Command rate bound l_r", "l_r [rad/s]", view.lr, "#5fd28a", "l_r");
}

let tableDrawn = -1;
function drawTable() {
  if (view.tableVersion === tableDrawn) return;
  tableDrawn = view.tableVersion;
  const body = document.querySelector("#services tbody");
  const names = Object.keys(view.services).sort();
  const rows = names.map((n) => {
    const s = view.services[n];
    const mode = n === "tracking_loop" && view.mode !== null ? MODES[view.mode] || "?" : "";
    const cls = s.state === "RUNNING" ? "ok" : s.state === "FAULT" ? "bad" : "warn";
    const esc = (x) => String(x).replace(/[&<>]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;" })[c]);
    return `<tr><td>${esc(n)}</td><td><span class="badge ${cls}">${esc(s.state)}</span></td>` +
           `<td class="mode">${mode}</td><td class="num">${s.deadlines}</td>` +
           `<td class="num">${s.p99}</td><td>${esc(s.text || "")}</td></tr>`;
  });
  const html = rows.join("");
  if (body.innerHTML !== html) body.innerHTML = html;
}

let lastRate = performance.now(), lastMsgs = 0, lastDraws = 0;
function drawHeader() {
  const c = document.getElementById("conn");
  c.textContent = view.connected ? "connected" : "disconnected";
  c.className = "badge " + (view.connected ? "ok" : "bad");
  const m = document.getElementById("mode");
  const name = view.mode === null ? "?" : MODES[view.mode] || "?";
  m.textContent = "steering " + name;
  m.className = "badge " + (name === "NORMAL" ? "ok" : name === "FAULT" ? "bad" : "warn");
  document.getElementById("clock").textContent = `t = ${view.now.toFixed(1)} s`;
  const ms = performance.now();
  if (ms - lastRate >= 1000) {
    view.msgRate = ((view.messages - lastMsgs) * 1000) / (ms - lastRate);
    view.drawRate = ((view.draws - lastDraws) * 1000) / (ms - lastRate);
    lastRate = ms; lastMsgs = view.messages; lastDraws = view.draws;
  }
  document.getElementById("rate").textContent =
    `${view.drawRate.toFixed(0)} updates/s (${view.msgRate.toFixed(0)} messages/s)`;
  const l = view.latency[view.latency.length - 1];
  document.getElementById("latency").textContent = l ? `latency ${l[1].toFixed(2)} ms` : "latency \u2013";
}

let drawnMessages = -1;
function draw() {
  drawHeader();
  if (view.messages === drawnMessages) return;  // nothing new
  drawnMessages = view.messages;
  const t0 = performance.now();
  drawWindow();
  drawPlots();
  drawSlowPlots();
  drawTable();
  view.drawMs.push(performance.now() - t0);
  if (view.drawMs.length > 200) view.drawMs.shift();
  ++view.draws;
}

connect();
setInterval(draw, 33);  // about 30 updates per second while data arrive
