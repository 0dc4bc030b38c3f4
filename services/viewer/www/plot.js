// Canvas plots of the operator page: axes with units, ticks, legend. No libraries.
"use strict";

const Plot = (() => {
  const C = { bg: "#161c24", grid: "#2a3340", axis: "#8b95a5", text: "#e6e9ef" };
  const M = { l: 74, r: 16, t: 30, b: 44 };

  function niceStep(span, n) {
    const raw = span / Math.max(1, n);
    const p = Math.pow(10, Math.floor(Math.log10(raw)));
    const f = raw / p;
    return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * p;
  }
  function fmt(v, step) {
    const d = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
    return v.toFixed(Math.min(d, 4));
  }

  // frame(ctx, opts): background, grid, ticks, axis labels and title; returns the mapping.
  function frame(cv, o) {
    const ctx = cv.getContext("2d");
    const W = cv.width, H = cv.height;
    ctx.fillStyle = C.bg;
    ctx.fillRect(0, 0, W, H);
    const x0 = M.l, x1 = W - M.r, y0 = H - M.b, y1 = M.t;
    const sx = (x) => x0 + ((x - o.x[0]) / (o.x[1] - o.x[0])) * (x1 - x0);
    const sy = (y) => y0 - ((y - o.y[0]) / (o.y[1] - o.y[0])) * (y0 - y1);
    ctx.font = "14px DejaVu Sans, sans-serif";
    ctx.lineWidth = 1;
    const xs = niceStep(o.x[1] - o.x[0], 8), ys = niceStep(o.y[1] - o.y[0], 5);
    ctx.strokeStyle = C.grid;
    ctx.fillStyle = C.axis;
    ctx.textAlign = "center";
    ctx.textBaseline = "top";
    for (let v = Math.ceil(o.x[0] / xs) * xs; v <= o.x[1] + 1e-9; v += xs) {
      ctx.beginPath(); ctx.moveTo(sx(v), y0); ctx.lineTo(sx(v), y1); ctx.stroke();
      ctx.fillText(fmt(v, xs), sx(v), y0 + 4);
    }
    ctx.textAlign = "right";
    ctx.textBaseline = "middle";
    for (let v = Math.ceil(o.y[0] / ys) * ys; v <= o.y[1] + 1e-9; v += ys) {
      ctx.beginPath(); ctx.moveTo(x0, sy(v)); ctx.lineTo(x1, sy(v)); ctx.stroke();
      ctx.fillText(fmt(v, ys), x0 - 6, sy(v));
    }
    ctx.strokeStyle = C.axis;
    ctx.strokeRect(x0, y1, x1 - x0, y0 - y1);
    ctx.fillStyle = C.text;
    ctx.textAlign = "center";
    ctx.textBaseline = "bottom";
    ctx.fillText(o.xLabel, (x0 + x1) / 2, H - 4);
    ctx.save();
    ctx.translate(16, (y0 + y1) / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.textBaseline = "top";
    ctx.fillText(o.yLabel, 0, -8);
    ctx.restore();
    ctx.font = "bold 15px DejaVu Sans, sans-serif";
    ctx.textAlign = "left";
    ctx.textBaseline = "top";
    ctx.fillText(o.title, x0, 6);
    return { ctx, sx, sy, x0, x1, y0, y1 };
  }

  function legend(f, items) {
    const ctx = f.ctx;
    ctx.font = "13px DejaVu Sans, sans-serif";
    ctx.textAlign = "right";
    ctx.textBaseline = "top";
    let x = f.x1 - 4;
    for (let i = items.length - 1; i >= 0; --i) {
      const it = items[i];
      const w = ctx.measureText(it.label).width;
      ctx.fillStyle = it.color;
      ctx.fillText(it.label, x, 8);
      ctx.fillRect(x - w - 18, 14, 12, 3);
      x -= w + 30;
    }
  }

  function line(f, pts, color, width, dash) {
    const ctx = f.ctx;
    ctx.save();
    ctx.beginPath();
    ctx.rect(f.x0, f.y1, f.x1 - f.x0, f.y0 - f.y1);
    ctx.clip();
    ctx.strokeStyle = color;
    ctx.lineWidth = width || 2;
    ctx.setLineDash(dash || []);
    ctx.beginPath();
    let pen = false;
    for (const [x, y] of pts) {
      if (!Number.isFinite(x) || !Number.isFinite(y)) { pen = false; continue; }
      if (pen) ctx.lineTo(f.sx(x), f.sy(y)); else ctx.moveTo(f.sx(x), f.sy(y));
      pen = true;
    }
    ctx.stroke();
    ctx.restore();
  }

  // Time series: o = {title, yLabel, window_s, now, series:[{pts, color, label}],
  // bounds:[{v, color, label}], y: [lo, hi] or auto}.
  function timeSeries(cv, o) {
    // The window ends now; before the window is full it starts at the first sample (t = 0).
    const t0 = Math.max(0, o.now - o.window_s), t1 = Math.max(o.now, t0 + 5);
    let lo = Infinity, hi = -Infinity;
    for (const s of o.series) for (const [t, v] of s.pts) {
      if (t >= t0 && Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    }
    for (const b of o.bounds || []) if (Number.isFinite(b.v)) { lo = Math.min(lo, b.v); hi = Math.max(hi, b.v); }
    if (o.y) { lo = o.y[0]; hi = o.y[1]; }
    if (!Number.isFinite(lo)) { lo = 0; hi = 1; }
    if (hi - lo < 1e-9) { lo -= 0.5 * Math.max(1e-3, Math.abs(lo)); hi += 0.5 * Math.max(1e-3, Math.abs(hi)); }
    const pad = 0.06 * (hi - lo);
    const f = frame(cv, { title: o.title, xLabel: o.xLabel || "time [s]", yLabel: o.yLabel,
                          x: [t0, t1], y: [lo - pad, hi + pad] });
    const items = [];
    for (const b of o.bounds || []) {
      if (!Number.isFinite(b.v)) continue;
      line(f, [[t0, b.v], [t1, b.v]], b.color, 1.5, [6, 4]);
      if (b.label) items.push({ label: b.label, color: b.color });
    }
    for (const s of o.series) {
      line(f, s.pts.filter((p) => p[0] >= t0 - 1), s.color, 2);
      items.push({ label: s.label, color: s.color });
    }
    legend(f, items);
    return f;
  }

  return { frame, line, legend, timeSeries };
})();
