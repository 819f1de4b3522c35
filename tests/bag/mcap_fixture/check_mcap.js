// SPDX-License-Identifier: MIT
// Checks an MCAP file written by `slam2d convert` against the CARMEN log it came from, with
// independent readers: @mcap/core's indexed reader (footer, summary CRC, chunk indexes, chunk
// CRCs, statistics), the data section's CRC-32 from @foxglove/crc, and
// @foxglove/rosmsg2-serialization decoding each message by the schema the file carries. Every
// FLASER must come back as /odom, /tf and /scan at its stamp with the log's values (ranges as
// float32, headings as 2 atan2(z, w)); /tf_static holds base_link -> laser once.
//
//   node check_mcap.js LOG MCAP_OR_ROSBAG2_FOLDER
// Prints one JSON line of counts and first values; exits 1 with the reason on a mismatch.
"use strict";
const fs = require("fs");
const path = require("path");
const zlib = require("zlib");
const { McapIndexedReader } = require("@mcap/core");
const { crc32 } = require("@foxglove/crc");
const { parse } = require("@foxglove/rosmsg");
const { MessageReader } = require("@foxglove/rosmsg2-serialization");
const zstd = require("@foxglove/wasm-zstd");
const lz4 = require("lz4js");

function fail(why) {
  console.error("check_mcap: " + why);
  process.exit(1);
}
function expect(cond, why) {
  if (!cond) fail(why);
}

function readLog(file) {
  let text = fs.readFileSync(file);
  if (file.endsWith(".gz")) text = zlib.gunzipSync(text);
  const scans = [];
  for (const line of text.toString().split("\n")) {
    const f = line.trim().split(/\s+/);
    if (f[0] !== "FLASER") continue;
    const n = Number(f[1]);
    const [sec, frac = ""] = f[n + 8].split(".");
    scans.push({ ranges: f.slice(2, 2 + n).map(Number), odom: f.slice(n + 5, n + 8).map(Number),
                 sec: Number(sec), nanosec: Number((frac + "000000000").slice(0, 9)) });
  }
  return scans;
}

// A rosbag2 folder: its metadata.yaml's file and per-topic counts.
function resolve(target) {
  if (!fs.statSync(target).isDirectory()) return { file: target, counts: null };
  const meta = fs.readFileSync(path.join(target, "metadata.yaml"), "utf8");
  const file = /relative_file_paths:\s*\n\s*-\s*(\S+)/.exec(meta);
  expect(file, "metadata.yaml names no file");
  const counts = {};
  const re = /name:\s*(\S+)[\s\S]*?message_count:\s*(\d+)/g;
  for (let m; (m = re.exec(meta)) !== null;) counts[m[1]] = Number(m[2]);
  return { file: path.join(target, file[1]), counts };
}

function checkStamp(h, s, what) {
  expect(h.stamp.sec === s.sec && h.stamp.nanosec === s.nanosec,
         `${what}: stamp ${h.stamp.sec}.${h.stamp.nanosec} != ${s.sec}.${s.nanosec}`);
}
// The heading to within 2 ulps: V8's atan2 is not glibc's, by whose atan2 slam2d reads it
// exactly (the round-trip tests compare slam2d's outputs byte for byte).
function checkPose(p, q, s, what) {
  expect(p.x === s.odom[0] && p.y === s.odom[1], `${what}: position ${p.x},${p.y} != ${s.odom}`);
  const yaw = 2 * Math.atan2(q.z, q.w), theta = s.odom[2];
  expect(q.x === 0 && q.y === 0 && Math.abs(yaw - theta) <= 4 * Number.EPSILON * Math.abs(theta),
         `${what}: yaw ${yaw} != ${theta}`);
}

function checkScan(m, s, i) {
  const what = `/scan message ${i}`;
  checkStamp(m.header, s, what);
  expect(m.header.frame_id === "laser", `${what}: frame ${m.header.frame_id}`);
  const n = s.ranges.length;
  const inc = n % 2 === 1 ? Math.PI / (n - 1) : Math.PI / n;
  expect(m.angle_min === Math.fround(-Math.PI / 2), `${what}: angle_min ${m.angle_min}`);
  expect(m.angle_increment === Math.fround(inc), `${what}: angle_increment ${m.angle_increment}`);
  expect(m.angle_max === Math.fround(-Math.PI / 2 + (n - 1) * inc), `${what}: angle_max ${m.angle_max}`);
  expect(m.ranges.length === n, `${what}: ${m.ranges.length} ranges, the log has ${n}`);
  for (let k = 0; k < n; ++k) {
    expect(m.ranges[k] === Math.fround(s.ranges[k]), `${what}: range ${k} ${m.ranges[k]} != ${s.ranges[k]}`);
  }
}

async function main() {
  const [logFile, target] = process.argv.slice(2);
  await zstd.isLoaded;
  const scans = readLog(logFile);
  const { file, counts } = resolve(target);
  const bytes = fs.readFileSync(file);
  const reader = await McapIndexedReader.Initialize({
    readable: { size: async () => BigInt(bytes.length),
                read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)) },
    decompressHandlers: {
      lz4: (buf, size) => { const out = new Uint8Array(Number(size)); lz4.decompressFrame(buf, out); return out; },
      zstd: (buf, size) => zstd.decompress(buf, Number(size)),
    },
  });
  expect(reader.header.profile === "ros2", `profile ${reader.header.profile}`);
  const dataCrc = crc32(bytes.subarray(0, Number(reader.dataEndOffset)));
  expect(reader.dataSectionCrc === dataCrc, `data section CRC ${reader.dataSectionCrc} != ${dataCrc}`);
  const decoders = new Map(), topics = new Map();
  for (const [id, ch] of reader.channelsById) {
    const schema = reader.schemasById.get(ch.schemaId);
    expect(schema.encoding === "ros2msg" && ch.messageEncoding === "cdr", `channel ${ch.topic} encodings`);
    decoders.set(id, new MessageReader(parse(new TextDecoder().decode(schema.data), { ros2: true })));
    topics.set(id, ch.topic);
  }
  const got = { "/scan": [], "/odom": [], "/tf": [], "/tf_static": [] };
  let total = 0;
  for await (const msg of reader.readMessages({ validateCrcs: true })) {
    ++total;
    got[topics.get(msg.channelId)].push(decoders.get(msg.channelId).readMessage(msg.data));
  }
  const st = reader.statistics;
  expect(st && Number(st.messageCount) === total, `statistics: ${st && st.messageCount} messages, read ${total}`);
  expect(st.chunkCount === reader.chunkIndexes.length, "statistics: chunk count");
  for (const [id, n] of st.channelMessageCounts) {
    const topic = topics.get(id);
    expect(Number(n) === got[topic].length, `statistics: ${topic} ${n} != ${got[topic].length}`);
    if (counts) expect(counts[topic] === got[topic].length, `metadata.yaml: ${topic} ${counts[topic]}`);
  }
  for (const t of ["/scan", "/odom", "/tf"]) {
    expect(got[t].length === scans.length, `${t}: ${got[t].length} messages, the log has ${scans.length} FLASER`);
  }
  expect(got["/tf_static"].length === 1, "/tf_static: not one message");
  const st0 = got["/tf_static"][0].transforms[0];
  expect(st0.header.frame_id === "base_link" && st0.child_frame_id === "laser", "/tf_static frames");
  scans.forEach((s, i) => {
    const o = got["/odom"][i];
    checkStamp(o.header, s, `/odom message ${i}`);
    expect(o.header.frame_id === "odom" && o.child_frame_id === "base_link", "/odom frames");
    checkPose(o.pose.pose.position, o.pose.pose.orientation, s, `/odom message ${i}`);
    const tf = got["/tf"][i].transforms[0];
    checkStamp(tf.header, s, `/tf message ${i}`);
    checkPose(tf.transform.translation, tf.transform.rotation, s, `/tf message ${i}`);
    checkScan(got["/scan"][i], s, i);
  });
  console.log(JSON.stringify({ scans: got["/scan"].length, odom: got["/odom"].length, tf: got["/tf"].length,
                               tf_static: got["/tf_static"].length, chunks: reader.chunkIndexes.length,
                               first_range: got["/scan"][0].ranges[0], first_stamp: got["/scan"][0].header.stamp }));
}

main().catch((e) => fail(e.stack || String(e)));
