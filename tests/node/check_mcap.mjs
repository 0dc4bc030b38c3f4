#!/usr/bin/env node
// Ecosystem check: opens a kite MCAP recording with the MCAP project's own TypeScript
// reader (@mcap/core, indexed and streaming), decodes every message of every channel with
// the IDL embedded in its Schema (@foxglove/omgidl-parser + omgidl-serialization), and
// compares counts, metadata and selected field values with an expectations file.
//
//   node check_mcap.mjs FILE.mcap EXPECT.json
//
// EXPECT.json: { library, profile, message_count, channels: { TOPIC: { schema,
//   schema_encoding, message_encoding, count, metadata, samples: [ { index, sequence,
//   log_time, publish_time, data } ] } } }. In `data`, 64-bit integers are decimal
//   strings, enums are {"enum": NAME, "value": N}; other numbers match to 1e-9 relative.
// Exit 0 when everything matches, 1 with the list of mismatches otherwise, 2 on usage.
import { readFile, open } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";
import { loadDecompressHandlers } from "@mcap/support";
import { parseIDL } from "@foxglove/omgidl-parser";
import { MessageReader } from "@foxglove/omgidl-serialization";
import { crc32 } from "@foxglove/crc";

const [file, expectFile] = process.argv.slice(2);
if (!file || !expectFile) {
  console.error("usage: node check_mcap.mjs FILE.mcap EXPECT.json");
  process.exit(2);
}
const expect = JSON.parse(await readFile(expectFile, "utf8"));
const problems = [];
const bad = (msg) => problems.push(msg);

function match(actual, expected, path) {
  if (expected !== null && typeof expected === "object" && !Array.isArray(expected) && "enum" in expected) {
    if (Number(actual) !== expected.value) bad(`${path}: enum ${actual} != ${expected.value} (${expected.enum})`);
    return;
  }
  if (typeof expected === "string") {
    if (typeof actual === "bigint" || typeof actual === "number") {
      if (String(actual) !== expected) bad(`${path}: ${actual} != ${expected}`);
    } else if (actual !== expected) {
      bad(`${path}: ${JSON.stringify(actual)} != ${JSON.stringify(expected)}`);
    }
    return;
  }
  if (typeof expected === "number") {
    const a = Number(actual);
    if (!(Math.abs(a - expected) <= 1e-9 * Math.max(1, Math.abs(expected)))) bad(`${path}: ${actual} != ${expected}`);
    return;
  }
  if (typeof expected === "boolean") {
    if (actual !== expected) bad(`${path}: ${actual} != ${expected}`);
    return;
  }
  if (Array.isArray(expected)) {
    if (actual == null || typeof actual.length !== "number") return bad(`${path}: not an array`);
    if (actual.length !== expected.length) return bad(`${path}: length ${actual.length} != ${expected.length}`);
    expected.forEach((e, i) => match(actual[i], e, `${path}[${i}]`));
    return;
  }
  if (expected !== null && typeof expected === "object") {
    if (actual == null || typeof actual !== "object") return bad(`${path}: not an object`);
    for (const [k, v] of Object.entries(expected)) match(actual[k], v, `${path}.${k}`);
    return;
  }
  bad(`${path}: cannot compare with ${JSON.stringify(expected)}`);
}

const decompressHandlers = await loadDecompressHandlers();

// 1. Indexed reader: footer, summary CRC, statistics, chunk indexes, chunk CRCs.
const handle = await open(file, "r");
const reader = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle), decompressHandlers });
if (reader.header.library !== expect.library) bad(`library ${reader.header.library} != ${expect.library}`);
if (reader.header.profile !== expect.profile) bad(`profile ${reader.header.profile} != ${expect.profile}`);
if (!reader.statistics) bad("no Statistics record in the summary");
else if (Number(reader.statistics.messageCount) !== expect.message_count)
  bad(`statistics.messageCount ${reader.statistics.messageCount} != ${expect.message_count}`);
if (reader.chunkIndexes.length === 0) bad("no ChunkIndex records");

const decoders = new Map();
const byTopic = new Map();
for (const [id, ch] of reader.channelsById) {
  const exp = expect.channels[ch.topic];
  if (!exp) { bad(`unexpected channel ${ch.topic}`); continue; }
  const schema = reader.schemasById.get(ch.schemaId);
  if (!schema) { bad(`${ch.topic}: schema ${ch.schemaId} missing from summary`); continue; }
  if (schema.name !== exp.schema) bad(`${ch.topic}: schema name ${schema.name} != ${exp.schema}`);
  if (schema.encoding !== exp.schema_encoding) bad(`${ch.topic}: schema encoding ${schema.encoding}`);
  if (ch.messageEncoding !== exp.message_encoding) bad(`${ch.topic}: message encoding ${ch.messageEncoding}`);
  for (const [k, v] of Object.entries(exp.metadata ?? {})) {
    if (ch.metadata.get(k) !== v) bad(`${ch.topic}: metadata ${k}=${ch.metadata.get(k)} != ${v}`);
  }
  const n = reader.statistics?.channelMessageCounts.get(id);
  if (Number(n) !== exp.count) bad(`${ch.topic}: statistics count ${n} != ${exp.count}`);
  try {
    const defs = parseIDL(new TextDecoder().decode(schema.data));
    decoders.set(id, new MessageReader(schema.name, defs));
  } catch (e) {
    bad(`${ch.topic}: IDL of ${schema.name} does not parse: ${e.message}`);
  }
  byTopic.set(id, { topic: ch.topic, exp, count: 0, samples: new Map(exp.samples.map((s) => [s.index, s])) });
}
for (const topic of Object.keys(expect.channels)) {
  if (![...reader.channelsById.values()].some((c) => c.topic === topic)) bad(`missing channel ${topic}`);
}

let decoded = 0, matched = 0, lastLog = -1n;
for await (const m of reader.readMessages()) {
  if (m.logTime < lastLog) bad(`messages not in log-time order at ${m.logTime}`);
  lastLog = m.logTime;
  const st = byTopic.get(m.channelId);
  const dec = decoders.get(m.channelId);
  if (!st || !dec) continue;
  const index = st.count++;
  let value;
  try {
    value = dec.readMessage(m.data);
    ++decoded;
  } catch (e) {
    bad(`${st.topic}[${index}]: decode failed: ${e.message}`);
    continue;
  }
  const s = st.samples.get(index);
  if (s) {
    match(m.sequence, s.sequence, `${st.topic}[${index}].sequence`);
    match(m.logTime, s.log_time, `${st.topic}[${index}].log_time`);
    match(m.publishTime, s.publish_time, `${st.topic}[${index}].publish_time`);
    match(value, s.data, `${st.topic}[${index}].data`);
    st.samples.delete(index);
    ++matched;
  }
}
await handle.close();
for (const st of byTopic.values()) {
  if (st.count !== st.exp.count) bad(`${st.topic}: read ${st.count} messages, expected ${st.exp.count}`);
  for (const idx of st.samples.keys()) bad(`${st.topic}: sample ${idx} never seen`);
}

// 2. Streaming reader over the whole file: record framing, chunk CRCs, DataEnd CRC.
const bytes = await readFile(file);
const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
stream.append(bytes);
let streamed = 0, dataEndCrc;
for (let rec; (rec = stream.nextRecord()); ) {
  if (rec.type === "Message") ++streamed;
  if (rec.type === "DataEnd") dataEndCrc = rec.dataSectionCrc;
}
if (!stream.done()) bad("stream reader did not reach the end magic");
if (streamed !== expect.message_count) bad(`stream reader saw ${streamed} messages, expected ${expect.message_count}`);
// DataEnd is the 13-byte record just before the summary in kite files.
const summaryStart = Number(reader.footer.summaryStart);
if (dataEndCrc === undefined) bad("no DataEnd record");
else if (dataEndCrc !== 0) {
  const crc = crc32(bytes.subarray(0, summaryStart - 13));
  if (crc !== dataEndCrc) bad(`data section CRC ${dataEndCrc} != computed ${crc}`);
}

if (problems.length > 0) {
  console.error(`check_mcap: ${file}: ${problems.length} problem(s):`);
  for (const p of problems.slice(0, 50)) console.error(`  ${p}`);
  process.exit(1);
}
console.log(`check_mcap: ${file}: ok: ${reader.channelsById.size} channels, ${decoded} messages decoded, ` +
  `${matched} samples matched, ${reader.chunkIndexes.length} chunks, CRCs valid`);
