// Reads a sitenav MCAP log back with independent code (@mcap/core, Foxglove's reader) and checks
// it against Foxglove's own message schemas (@foxglove/schemas, validated with ajv):
//   node check_mcap.js FILE [TOPIC=N | TOPIC>=N]... [--covariance]
// - the indexed reader: footer, summary (its CRC), statistics, chunk indexes; every message read
//   through the index, a seek to the second half of the time span and a topic filter agree with
//   a full read and with the statistics;
// - the stream reader with CRC validation over the whole file (every chunk's CRC), and the data
//   section's CRC of the Data End record recomputed from the bytes;
// - every channel: JSON messages, a jsonschema schema named as Foxglove's type of its topic, and
//   every message valid against Foxglove's JSON schema of that type;
// - the expected message counts per topic; --covariance: some /estimate has a variance > 0.
"use strict";
const fs = require("fs");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const { crc32 } = require("@foxglove/crc");
const foxglove = require("@foxglove/schemas/jsonschema");
const Ajv = require("ajv");

const kTypes = {
  "/map": "foxglove.Grid",
  "/plan": "foxglove.SceneUpdate",
  "/tf": "foxglove.FrameTransform",
  "/machine": "foxglove.PoseInFrame",
  "/estimate": "foxglove.Odometry",
  "/movers": "foxglove.SceneUpdate",
  "/boxes": "foxglove.SceneUpdate",
  "/events": "foxglove.Log",
};

function fail(file, what) {
  console.error(`mcap: ${file}: ${what}`);
  process.exit(1);
}

function readable(bytes) {
  return {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  };
}

const validators = {};
function validator(type) {
  if (!validators[type]) {
    const schema = foxglove[type.replace("foxglove.", "")];
    if (!schema) throw new Error(`no Foxglove schema ${type}`);
    validators[type] = new Ajv({ strict: false, allErrors: true }).compile(schema);
  }
  return validators[type];
}

function checkMessage(file, topic, data, state) {
  const type = kTypes[topic];
  let msg;
  try {
    msg = JSON.parse(new TextDecoder().decode(data));
  } catch (e) {
    fail(file, `${topic}: a message is not JSON: ${e.message}`);
  }
  const validate = validator(type);
  if (!validate(msg)) fail(file, `${topic}: not a valid ${type}: ${JSON.stringify(validate.errors).slice(0, 600)}`);
  if (topic === "/map") {
    const bytes = Buffer.from(msg.data, "base64");
    if (bytes.length === 0 || bytes.length % msg.row_stride !== 0 || msg.row_stride !== msg.column_count)
      fail(file, `/map: ${bytes.length} bytes of data for rows of ${msg.row_stride}`);
    if (![...bytes].every((b) => b === 0 || b === 100)) fail(file, "/map: occupancy other than 0 / 100");
  }
  if (topic === "/tf" && (msg.parent_frame_id !== "map" || msg.child_frame_id !== "base_link"))
    fail(file, `/tf: ${msg.parent_frame_id} -> ${msg.child_frame_id}`);
  if (topic === "/estimate" && msg.pose_covariance[0] > 0 && msg.pose_covariance[7] > 0) state.covariance = true;
}

async function indexed(file, bytes, state) {
  const reader = await McapIndexedReader.Initialize({ readable: readable(bytes) });
  const stats = reader.statistics;
  if (!stats) fail(file, "no Statistics record in the summary");
  if (reader.chunkIndexes.length === 0 && stats.messageCount > 0n) fail(file, "no chunk indexes");
  const topics = {};
  for (const [id, ch] of reader.channelsById) {
    const schema = reader.schemasById.get(ch.schemaId);
    const type = kTypes[ch.topic];
    if (!type) fail(file, `unexpected topic ${ch.topic}`);
    if (ch.messageEncoding !== "json") fail(file, `${ch.topic}: message encoding ${ch.messageEncoding}`);
    if (!schema || schema.name !== type || schema.encoding !== "jsonschema")
      fail(file, `${ch.topic}: schema ${schema && schema.name} (${schema && schema.encoding}), expected ${type}`);
    if (JSON.parse(new TextDecoder().decode(schema.data)).title !== type) fail(file, `${ch.topic}: schema title`);
    topics[id] = ch.topic;
  }
  const all = [];
  for await (const m of reader.readMessages()) {
    checkMessage(file, topics[m.channelId], m.data, state);
    all.push(m);
  }
  if (BigInt(all.length) !== stats.messageCount) fail(file, `read ${all.length} messages, statistics say ${stats.messageCount}`);
  const counts = {};
  for (const m of all) counts[topics[m.channelId]] = (counts[topics[m.channelId]] || 0) + 1;
  for (const [id, n] of stats.channelMessageCounts)
    if (BigInt(counts[topics[id]] || 0) !== n) fail(file, `${topics[id]}: ${counts[topics[id]]} messages, statistics say ${n}`);
  for (let i = 1; i < all.length; ++i)
    if (all[i].logTime < all[i - 1].logTime) fail(file, "messages not in log-time order");
  // Seeking: the second half of the span through the index equals the full read's second half.
  const mid = (stats.messageStartTime + stats.messageEndTime) / 2n;
  let seeked = 0;
  for await (const m of reader.readMessages({ startTime: mid, endTime: stats.messageEndTime })) {
    if (m.logTime < mid) fail(file, "a seek returned a message before its start time");
    ++seeked;
  }
  if (seeked !== all.filter((m) => m.logTime >= mid).length) fail(file, `seek to ${mid} ns: ${seeked} messages`);
  let tf = 0;
  for await (const m of reader.readMessages({ topics: ["/tf"] })) tf += topics[m.channelId] === "/tf" ? 1 : 0;
  if (tf !== (counts["/tf"] || 0)) fail(file, `topic filter /tf: ${tf} messages`);
  return { counts, chunks: reader.chunkIndexes.length, total: all.length, footer: reader.footer };
}

function streamed(file, bytes, footer) {
  const reader = new McapStreamReader({ validateCrcs: true });
  reader.append(bytes);
  let messages = 0, dataEnd;
  for (let r; (r = reader.nextRecord()); ) {
    if (r.type === "Message") ++messages;
    if (r.type === "DataEnd") dataEnd = r;
  }
  if (!reader.done()) fail(file, "the stream reader did not reach the end");
  if (!dataEnd) fail(file, "no Data End record");
  // Data End is the last record of the data section: 13 bytes before the summary.
  const end = Number(footer.summaryStart) - 13;
  const crc = crc32(bytes.subarray(0, end));
  if (dataEnd.dataSectionCrc !== crc) fail(file, `data section CRC ${dataEnd.dataSectionCrc}, computed ${crc}`);
  return messages;
}

async function main() {
  const [file, ...rules] = process.argv.slice(2);
  const bytes = new Uint8Array(fs.readFileSync(file));
  const state = { covariance: false };
  const r = await indexed(file, bytes, state);
  if (streamed(file, bytes, r.footer) !== r.total) fail(file, "the stream reader read another number of messages");
  for (const rule of rules) {
    if (rule === "--covariance") {
      if (!state.covariance) fail(file, "no /estimate with a positive variance");
      continue;
    }
    const m = /^(\/\w+)(>=|=)(\d+)$/.exec(rule);
    if (!m) fail(file, `bad rule ${rule}`);
    const n = r.counts[m[1]] || 0;
    if (m[2] === "=" ? n !== Number(m[3]) : n < Number(m[3])) fail(file, `${m[1]}: ${n} messages, expected ${m[2]} ${m[3]}`);
  }
  const summary = Object.entries(r.counts).map(([t, n]) => `${t} ${n}`).join(", ");
  console.log(`mcap: ${file}: ${r.total} messages in ${r.chunks} chunk(s), valid (${summary})`);
}

main().catch((e) => fail(process.argv[2], e.stack || String(e)));
