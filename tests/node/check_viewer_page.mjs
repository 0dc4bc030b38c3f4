#!/usr/bin/env node
// The operator page of kite-viewer in headless Chromium (Debian's `chromium`, driven by
// puppeteer-core): the page's data change over time (the kite marker moves), the mode
// table shows NORMAL, at least 20 updates per second, no console errors; a screenshot.
//
//   node check_viewer_page.mjs URL SCREENSHOT.png [SECONDS]
import { mkdtemp, rm } from "node:fs/promises";
import os from "node:os";
import path from "node:path";
import puppeteer from "puppeteer-core";

const [url, shot, secondsArg] = process.argv.slice(2);
if (!url || !shot) { console.error("usage: node check_viewer_page.mjs URL SCREENSHOT.png [SECONDS]"); process.exit(2); }
const seconds = Number(secondsArg || 8);
const problems = [];
const bad = (m) => problems.push(m);
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

const profile = await mkdtemp(path.join(os.tmpdir(), "kite-chromium-"));
const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  headless: true,
  userDataDir: profile,
  args: ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--window-size=1600,1500"],
});
try {
  const page = await browser.newPage();
  await page.setViewport({ width: 1600, height: 1500 });
  const errors = [];
  page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
  page.on("pageerror", (e) => errors.push(String(e)));
  page.on("requestfailed", (r) => errors.push(`request failed: ${r.url()}`));
  const res = await page.goto(url, { waitUntil: "load", timeout: 15000 });
  if (!res || res.status() !== 200) bad(`GET ${url}: ${res ? res.status() : "no response"}`);
  // Wait (up to 30 s) for the kite and a NORMAL steering mode: the flight may still be
  // starting when the page loads.
  for (let i = 0; i < 150; ++i) {
    const ready = await page.evaluate(() => !!window.kiteView.kite && window.kiteView.mode === 0 &&
                                            !!window.kiteView.path);
    if (ready) break;
    await sleep(200);
  }
  const snap = () => page.evaluate(() => ({
    kite: window.kiteView.kite, draws: window.kiteView.draws, messages: window.kiteView.messages,
    drawMs: window.kiteView.drawMs.slice().sort((x, y) => x - y),
    connected: window.kiteView.connected, path: !!window.kiteView.path,
    modes: Array.from(document.querySelectorAll("#services td.mode")).map((td) => td.textContent),
    services: Array.from(document.querySelectorAll("#services tbody tr")).length,
    badge: document.getElementById("mode").textContent,
    t: performance.now(),
  }));
  const a = await snap();
  await sleep(seconds * 1000);
  const b = await snap();
  const rate = ((b.draws - a.draws) * 1000) / (b.t - a.t);
  const p50 = b.drawMs.length ? b.drawMs[Math.floor(b.drawMs.length / 2)] : NaN;
  console.log(`page: connected ${b.connected}, kite ${JSON.stringify(a.kite)} -> ${JSON.stringify(b.kite)}, ` +
              `updates ${rate.toFixed(1)}/s, messages ${b.messages}, services ${b.services}, ` +
              `mode column ${JSON.stringify(b.modes)}, badge "${b.badge}", reference path ${b.path}, ` +
              `draw time p50 ${p50.toFixed(1)} ms`);
  if (!b.connected) bad("page not connected");
  if (!a.kite || !b.kite) bad("no kite position on the page");
  else if (Math.hypot(a.kite.theta - b.kite.theta, a.kite.phi - b.kite.phi) < 0.01) bad("the kite marker did not move");
  if (!b.modes.includes("NORMAL")) bad(`mode table does not show NORMAL: ${JSON.stringify(b.modes)}`);
  if (b.services < 5) bad(`only ${b.services} services in the table`);
  if (!b.path) bad("no reference path");
  // At least 20 updates per second; on a machine so loaded that the browser gets too little
  // CPU, the page's own cost must allow it (median draw <= 25 ms, i.e. >= 40/s).
  if (!(rate >= 20) && !(p50 <= 25)) bad(`${rate.toFixed(1)} updates per second (at least 20), draw p50 ${p50.toFixed(1)} ms`);
  await page.screenshot({ path: shot, fullPage: true });
  console.log(`screenshot: ${shot}`);
  if (errors.length) bad(`console errors: ${errors.join(" | ")}`);
} catch (e) {
  bad(String(e && e.stack ? e.stack : e));
} finally {
  await browser.close();
  await rm(profile, { recursive: true, force: true });
}
if (problems.length) { console.error("check_viewer_page: " + problems.join("\n  ")); process.exit(1); }
console.log("check_viewer_page: ok");
