#!/usr/bin/env node
// Checks of kite-viewer (services/viewer) from the Foxglove ecosystem's own client
// (@foxglove/ws-protocol over `ws`) and decoder (@foxglove/omgidl-serialization).
//
//   node check_viewer.mjs record URL SECONDS OUT.json   subscribe to kite/state and
//        steering/command, decode each with the advertised schema, save what came
//   node check_viewer.mjs compare OUT.json FLIGHT.mcap  the same messages in the recording
//        of the same flight: bytes, decoded values, timestamp = header.stamp_ns, rates
//   node check_viewer.mjs stall URL SECONDS             subscribe to everything, never read
//   node check_viewer.mjs many URL SECONDS N            N clients at once, all channels
//   node check_viewer.mjs bad URL                       malformed frame, unknown channel id,
//        path outside the assets, oversized message, garbage HTTP: answered or closed,
//        while a good client keeps receiving
// Exit 0 on success, 1 with the problems listed, 2 on usage.
import { readFile, writeFile, open } from "node:fs/promises";
import net from "node:net";
import crypto from "node:crypto";
import WebSocket from "ws";
import wsProtocol from "@foxglove/ws-protocol";
const { FoxgloveClient } = wsProtocol;
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { McapIndexedReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import { loadDecompressHandlers } from "@mcap/support";

const TOPICS = ["kite/state", "steering/command"];
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const problems = [];
const bad = (m) => problems.push(m);
const jsonSafe = (v) => JSON.parse(JSON.stringify(v, (k, x) => (typeof x === "bigint" ? x.toString() : x)));

function connect(url) {
  const ws = new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]);
  const client = new FoxgloveClient({ ws });
  const channels = new Promise((resolve, reject) => {
    client.on("advertise", (chs) => resolve(chs));
    client.on("error", (e) => reject(e));
    setTimeout(() => reject(new Error("no advertise within 10 s")), 10000);
  });
  return { ws, client, channels };
}

async function record(url, seconds, out) {
  const { client, channels } = connect(url);
  const chs = await channels;
  const got = { advertise: chs, statuses: [], topics: {} };
  client.on("status", (s) => got.statuses.push(s));
  const bySub = new Map();
  for (const topic of TOPICS) {
    const ch = chs.find((c) => c.topic === topic);
    if (!ch) { bad(`${topic} not advertised`); continue; }
    if (ch.encoding !== "cdr" || ch.schemaEncoding !== "omgidl") bad(`${topic}: ${ch.encoding}/${ch.schemaEncoding}`);
    const reader = new MessageReader(ch.schemaName, parseIDL(ch.schema));
    got.topics[topic] = { schemaName: ch.schemaName, schema: ch.schema, messages: [] };
    bySub.set(client.subscribe(ch.id), { topic, reader });
  }
  const t0 = process.hrtime.bigint();
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    const s = bySub.get(subscriptionId);
    if (!s) return bad(`message for unknown subscription ${subscriptionId}`);
    const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    const m = s.reader.readMessage(bytes);
    got.topics[s.topic].messages.push({
      timestamp: timestamp.toString(), rx_ns: (process.hrtime.bigint() - t0).toString(),
      hex: Buffer.from(bytes).toString("hex"), decoded: jsonSafe(m),
    });
  });
  await sleep(seconds * 1000);
  client.close();
  await writeFile(out, JSON.stringify(got));
  for (const t of TOPICS) console.log(`${t}: ${got.topics[t] ? got.topics[t].messages.length : 0} messages`);
}

async function compare(file, mcap) {
  const got = JSON.parse(await readFile(file, "utf8"));
  const handle = await open(mcap, "r");
  const reader = await McapIndexedReader.Initialize({
    readable: new FileHandleReadable(handle), decompressHandlers: await loadDecompressHandlers() });
  const recorded = {};
  const schemas = {};
  for (const [id, ch] of reader.channelsById) {
    if (!TOPICS.includes(ch.topic)) continue;
    const sc = reader.schemasById.get(ch.schemaId);
    schemas[ch.topic] = { name: sc.name, idl: new TextDecoder().decode(sc.data), reader: new MessageReader(sc.name, parseIDL(new TextDecoder().decode(sc.data))) };
    recorded[ch.topic] = new Map();
    recorded[id] = ch.topic;
  }
  for await (const m of reader.readMessages({ topics: TOPICS })) {
    const topic = recorded[m.channelId];
    const dec = schemas[topic].reader.readMessage(m.data);
    // Several samples may carry one header.seq (a fallback command repeats its input's).
    const key = dec.header.seq.toString();
    if (!recorded[topic].has(key)) recorded[topic].set(key, []);
    recorded[topic].get(key).push({ hex: Buffer.from(m.data).toString("hex"), stamp: dec.header.stamp_ns });
  }
  await handle.close();
  for (const topic of TOPICS) {
    const g = got.topics[topic];
    if (!g) { bad(`${topic}: nothing received`); continue; }
    if (g.schemaName !== schemas[topic].name) bad(`${topic}: advertised schema ${g.schemaName} != recorded ${schemas[topic].name}`);
    if (g.schema !== schemas[topic].idl) bad(`${topic}: advertised IDL differs from the recording's schema`);
    const msgs = g.messages;
    if (msgs.length < 200) { bad(`${topic}: only ${msgs.length} messages`); continue; }
    let matched = 0, sameBytes = 0, stampOk = 0, valuesOk = 0;
    for (const m of msgs) {
      const seq = String(m.decoded.header.seq);
      if (m.timestamp === String(m.decoded.header.stamp_ns)) ++stampOk;
      const list = recorded[topic].get(seq);
      if (!list) continue;
      ++matched;
      const r = list.find((x) => x.hex === m.hex) || list[0];
      if (r.hex === m.hex) ++sameBytes;
      // The decoded values of the viewer's message equal the recording's (decoded again here).
      const rd = jsonSafe(schemas[topic].reader.readMessage(Buffer.from(r.hex, "hex")));
      if (JSON.stringify(rd) === JSON.stringify(m.decoded)) ++valuesOk;
    }
    const stamps = msgs.map((m) => BigInt(m.timestamp));
    const first = stamps[0], last = stamps[stamps.length - 1];
    let inRange = 0;
    for (const list of recorded[topic].values()) for (const r of list) if (r.stamp >= first && r.stamp <= last) ++inRange;
    const spanS = Number(last - first) / 1e9;
    const rate = (msgs.length - 1) / spanS;
    const recRate = (inRange - 1) / spanS;
    let monotonic = true;
    for (let i = 1; i < stamps.length; ++i) if (stamps[i] < stamps[i - 1]) monotonic = false;
    console.log(`${topic}: received ${msgs.length}, in the recording ${matched} (same bytes ${sameBytes}, ` +
                `same values ${valuesOk}), timestamp = header.stamp_ns ${stampOk}; recorded over the same ` +
                `span ${inRange}; rate ${rate.toFixed(1)} Hz (recording ${recRate.toFixed(1)} Hz) over ${spanS.toFixed(1)} s; ` +
                `stamps non-decreasing ${monotonic}`);
    if (matched < 0.99 * msgs.length) bad(`${topic}: ${msgs.length - matched} received messages not in the recording`);
    if (sameBytes !== matched) bad(`${topic}: ${matched - sameBytes} messages differ in bytes from the recording`);
    if (valuesOk !== matched) bad(`${topic}: ${matched - valuesOk} messages differ in decoded values`);
    if (stampOk !== msgs.length) bad(`${topic}: ${msgs.length - stampOk} message timestamps != header.stamp_ns`);
    // >= 90 %: kite-run runs the viewer at nice 10, and on a loaded 2-core machine its
    // best-effort readers lose a few samples before the server sees them (measured 96-100 %;
    // the server itself decimated none: viewer.json). A display may lose a sample; a
    // systematic loss, a duplicate or a changed byte fails.
    if (msgs.length < 0.9 * inRange) bad(`${topic}: received ${msgs.length} of ${inRange} recorded in the same span`);
    // The flight's own rate (a loaded machine loses samples before the viewer sees them).
    if (!(rate >= 0.9 * recRate && rate <= 1.03 * recRate)) bad(`${topic}: rate ${rate.toFixed(1)} Hz, recording ${recRate.toFixed(1)} Hz`);
    if (!(recRate > 50)) bad(`${topic}: the recording itself has only ${recRate.toFixed(1)} Hz`);
    // kite/state follows the measurements; a steering command may carry an older input
    // stamp (its fallback), as in the recording, so only kite/state must be in order.
    if (!monotonic && topic === "kite/state") bad(`${topic}: timestamps go backwards`);
  }
}

async function stall(url, seconds) {
  const { ws, client, channels } = connect(url);
  const chs = await channels;
  for (const ch of chs) client.subscribe(ch.id);
  await sleep(200);
  ws._socket.pause();  // never read again: the server's writes back up in the kernel
  console.log(`stalled client subscribed to ${chs.length} channels, not reading`);
  await sleep(seconds * 1000);
  ws.terminate();
}

async function many(url, seconds, n) {
  const counts = new Array(n).fill(0);
  const clients = [];
  for (let i = 0; i < n; ++i) {
    const c = connect(url);
    c.client.on("message", () => ++counts[i]);
    clients.push(c);
  }
  for (const c of clients) for (const ch of await c.channels) c.client.subscribe(ch.id);
  await sleep(seconds * 1000);
  for (const c of clients) c.client.close();
  console.log(`${n} clients, messages each: ${counts.join(" ")}`);
  for (let i = 0; i < n; ++i) if (counts[i] < 50 * seconds) bad(`client ${i}: only ${counts[i]} messages`);
}

// Raw TCP: send bytes, collect the answer until the server closes or `ms` passes.
function raw(url, bytes, ms = 3000) {
  const u = new URL(url);
  return new Promise((resolve) => {
    const chunks = [];
    const s = net.connect(Number(u.port), u.hostname, () => s.write(bytes));
    let closed = false;
    s.on("data", (d) => chunks.push(d));
    s.on("error", () => {});
    s.on("close", () => { closed = true; finish(); });
    const timer = setTimeout(finish, ms);
    function finish() { clearTimeout(timer); s.destroy(); resolve({ data: Buffer.concat(chunks), closed }); }
  });
}

// Raw WebSocket: the handshake, then (after the 101, as RFC 6455 wants) `frame`; collects
// the answer until the server closes or `ms` passes.
function rawWs(url, frame, ms = 3000) {
  const u = new URL(url);
  return new Promise((resolve) => {
    const chunks = [];
    let sent = false, closed = false;
    const s = net.connect(Number(u.port), u.hostname, () => s.write(handshake()));
    s.on("data", (d) => {
      chunks.push(d);
      if (!sent && Buffer.concat(chunks).includes("\r\n\r\n")) { sent = true; s.write(frame); }
    });
    s.on("error", () => {});
    s.on("close", () => { closed = true; finish(); });
    const timer = setTimeout(finish, ms);
    function finish() { clearTimeout(timer); s.destroy(); resolve({ data: Buffer.concat(chunks), closed }); }
  });
}

function handshake(path = "/") {
  const key = crypto.randomBytes(16).toString("base64");
  return `GET ${path} HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n` +
         `Sec-WebSocket-Key: ${key}\r\nSec-WebSocket-Version: 13\r\nSec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n`;
}

async function badInput(url) {
  // The good client: kite/state all along.
  const { client, channels } = connect(url);
  const chs = await channels;
  let good = 0;
  client.on("message", () => ++good);
  client.subscribe(chs.find((c) => c.topic === "kite/state").id);
  await sleep(1000);
  const alive = async (what) => {
    const before = good;
    await sleep(700);
    if (good - before < 30) bad(`after ${what}: the good client got ${good - before} messages in 0.7 s`);
  };

  // 1. Malformed WebSocket frame: an unmasked client frame with reserved opcode 0x3.
  let r = await rawWs(url, Buffer.from([0x83, 0x02, 0x41, 0x42]));
  if (!r.data.toString("latin1").startsWith("HTTP/1.1 101")) bad("malformed frame: no 101 handshake");
  if (!r.closed) bad("malformed frame: connection not closed");
  const close = r.data.indexOf(Buffer.from([0x88]));
  console.log(`malformed frame: closed ${r.closed}, close frame ${close >= 0 ? "code " + r.data.readUInt16BE(close + 2) : "none"}`);
  await alive("a malformed frame");

  // 2. Unknown channel id: a status error, the connection stays.
  const c2 = connect(url);
  await c2.channels;
  const status = new Promise((res) => { c2.client.on("status", res); setTimeout(() => res(null), 3000); });
  c2.client.subscribe(987654);
  const st = await status;
  console.log(`unknown channel id: status ${st ? JSON.stringify(st) : "none"}`);
  if (!st || st.level !== 2 || !/unknown channel id 987654/.test(st.message)) bad("unknown channel id: no error status");
  if (c2.ws.readyState !== WebSocket.OPEN) bad("unknown channel id: connection closed");
  c2.client.close();
  await alive("an unknown channel id");

  // 3. Paths outside the assets.
  for (const p of ["/../../../../etc/passwd", "/..%2f..%2fetc%2fpasswd", "/%2e%2e/%2e%2e/etc/passwd", "//etc/passwd"]) {
    r = await raw(url, `GET ${p} HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n`);
    const text = r.data.toString("latin1");
    const code = text.slice(9, 12);
    console.log(`GET ${p}: ${code}`);
    if (code !== "404" && code !== "400") bad(`GET ${p}: status ${code}`);
    if (text.includes("root:")) bad(`GET ${p}: served /etc/passwd`);
  }
  await alive("paths outside the assets");

  // 4. Oversized messages: a WebSocket text message above viewer.max_request_bytes (close
  //    1009) and an HTTP request with a large body (413).
  const big = new WebSocket(url, ["foxglove.websocket.v1"]);
  const code = await new Promise((res) => {
    big.on("open", () => big.send("x".repeat(200000)));
    big.on("close", (c) => res(c));
    big.on("error", () => {});
    setTimeout(() => res(-1), 5000);
  });
  console.log(`oversized WebSocket message: close code ${code}`);
  if (code !== 1009) bad(`oversized WebSocket message: close code ${code}, expected 1009`);
  r = await raw(url, `POST / HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 10000000\r\n\r\n` + "y".repeat(100000));
  console.log(`oversized HTTP request: ${r.data.toString("latin1").slice(0, 12)}`);
  if (!r.data.toString("latin1").startsWith("HTTP/1.1 413")) bad("oversized HTTP request: no 413");
  await alive("oversized messages");

  // 5. Garbage instead of HTTP.
  r = await raw(url, Buffer.from("\x16\x03\x01\x00\xa5garbage\r\n\r\n", "latin1"));
  console.log(`garbage request: ${r.data.toString("latin1").slice(0, 12) || "(closed)"}`);
  if (!r.closed) bad("garbage request: connection not closed");
  await alive("a garbage request");

  // 6. Not JSON on the WebSocket: a status error, still connected.
  const c3 = connect(url);
  await c3.channels;
  const st3 = new Promise((res) => { c3.client.on("status", res); setTimeout(() => res(null), 3000); });
  c3.ws.send("{not json");
  const s3 = await st3;
  if (!s3 || s3.level !== 2) bad("text frame that is not JSON: no error status");
  c3.client.close();
  client.close();
  console.log(`good client received ${good} kite/state messages throughout`);
}

const [cmd, ...a] = process.argv.slice(2);
try {
  if (cmd === "record" && a.length === 3) await record(a[0], Number(a[1]), a[2]);
  else if (cmd === "compare" && a.length === 2) await compare(a[0], a[1]);
  else if (cmd === "stall" && a.length === 2) await stall(a[0], Number(a[1]));
  else if (cmd === "many" && a.length === 3) await many(a[0], Number(a[1]), Number(a[2]));
  else if (cmd === "bad" && a.length === 1) await badInput(a[0]);
  else { console.error("usage: see the header of check_viewer.mjs"); process.exit(2); }
} catch (e) {
  bad(`${cmd}: ${e && e.stack ? e.stack : e}`);
}
if (problems.length) {
  console.error(`check_viewer ${cmd}: ${problems.length} problem(s):\n  ` + problems.join("\n  "));
  process.exit(1);
}
console.log(`check_viewer ${cmd}: ok`);
process.exit(0);
