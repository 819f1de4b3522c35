// SPDX-License-Identifier: MIT
// Writes a ROS 2 MCAP bag from a CARMEN log with @mcap/core and @foxglove/rosmsg2-serialization
// (CDR): the independent writer the MCAP reader's tests compare against. The same layout as
// carmen_to_ros1_bag.py: /scan (sensor_msgs/msg/LaserScan, frame "laser"), /odom
// (nav_msgs/msg/Odometry, odom -> base_link) or, with --odom-in-tf, /tf; /tf_static holds
// base_link -> laser. Stamps come from the log's text, so they are exact.
//
//   node carmen_to_mcap.js LOG OUT [--compression none|lz4|zstd] [--max-scans N]
//       [--max-range R] [--odom-in-tf] [--chunk-size BYTES] [--folder]
// With --folder, OUT is a rosbag2 folder: OUT/<name>_0.mcap and OUT/metadata.yaml.
"use strict";
const fs = require("fs");
const path = require("path");
const zlib = require("zlib");
const { McapWriter } = require("@mcap/core");
const { parse } = require("@foxglove/rosmsg");
const { MessageWriter } = require("@foxglove/rosmsg2-serialization");
const zstd = require("@foxglove/wasm-zstd");
const lz4 = require("lz4js");

const SEP = "\n================================================================================\n";
const TIME = "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec";
const HEADER = "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id";
const VECTOR3 = "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z";
const QUAT = "MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w";
const POINT = "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z";
const SCHEMAS = {
  "sensor_msgs/msg/LaserScan": [
    "std_msgs/Header header\nfloat32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\n" +
      "float32 time_increment\nfloat32 scan_time\nfloat32 range_min\nfloat32 range_max\n" +
      "float32[] ranges\nfloat32[] intensities",
    HEADER, TIME],
  "nav_msgs/msg/Odometry": [
    "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n" +
      "geometry_msgs/TwistWithCovariance twist",
    HEADER, TIME,
    "MSG: geometry_msgs/PoseWithCovariance\ngeometry_msgs/Pose pose\nfloat64[36] covariance",
    "MSG: geometry_msgs/Pose\ngeometry_msgs/Point position\ngeometry_msgs/Quaternion orientation",
    POINT, QUAT,
    "MSG: geometry_msgs/TwistWithCovariance\ngeometry_msgs/Twist twist\nfloat64[36] covariance",
    "MSG: geometry_msgs/Twist\ngeometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular",
    VECTOR3],
  "tf2_msgs/msg/TFMessage": [
    "geometry_msgs/TransformStamped[] transforms",
    "MSG: geometry_msgs/TransformStamped\nstd_msgs/Header header\nstring child_frame_id\n" +
      "geometry_msgs/Transform transform",
    HEADER, TIME,
    "MSG: geometry_msgs/Transform\ngeometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation",
    VECTOR3, QUAT],
};

function stamp(text) {
  const [sec, frac = ""] = text.split(".");
  return { sec: Number(sec), nanosec: Number((frac + "000000000").slice(0, 9)) };
}
const nanos = (t) => BigInt(t.sec) * 1000000000n + BigInt(t.nanosec);

const yaw = (z, w) => 2.0 * Math.atan2(z, w);
function nextAfter(v, k) {
  const b = new Float64Array([v]);
  const i = new BigInt64Array(b.buffer);
  i[0] += BigInt(v >= 0 ? k : -k);  // away from or toward zero by |k| ulps
  return b[0];
}
// (0, 0, sin(theta/2), cos(theta/2)), nudged by a few ulps to the encoding whose yaw
// (2 atan2(z, w)) is theta, as carmen_to_ros1_bag.py does.
function quaternion(theta) {
  const z0 = Math.sin(theta / 2), w0 = Math.cos(theta / 2);
  const order = (n) => [0, ...Array.from({ length: n }, (_, i) => [i + 1, -(i + 1)]).flat()];
  for (const dz of order(16)) {
    for (const dw of order(64)) {
      const z = nextAfter(z0, dz), w = nextAfter(w0, dw);
      if (yaw(z, w) === theta) return { x: 0, y: 0, z, w };
    }
  }
  return { x: 0, y: 0, z: z0, w: w0 };
}

function args() {
  const a = { compression: "none", maxScans: 0, maxRange: 30, odomInTf: false, chunkSize: 256 * 1024, folder: false };
  const rest = [];
  const argv = process.argv.slice(2);
  for (let i = 0; i < argv.length; ++i) {
    const v = argv[i];
    if (v === "--compression") a.compression = argv[++i];
    else if (v === "--max-scans") a.maxScans = Number(argv[++i]);
    else if (v === "--max-range") a.maxRange = Number(argv[++i]);
    else if (v === "--chunk-size") a.chunkSize = Number(argv[++i]);
    else if (v === "--odom-in-tf") a.odomInTf = true;
    else if (v === "--folder") a.folder = true;
    else rest.push(v);
  }
  [a.log, a.out] = rest;
  return a;
}

function compressor(kind) {
  if (kind === "zstd") return (data) => ({ compression: "zstd", compressedData: zstd.compress(data, 3) });
  if (kind === "lz4") return (data) => ({ compression: "lz4", compressedData: Uint8Array.from(lz4.compress(data)) });
  return undefined;
}

async function main() {
  const a = args();
  await zstd.isLoaded;
  let file = a.out;
  if (a.folder) {
    fs.mkdirSync(a.out, { recursive: true });
    file = path.join(a.out, path.basename(a.out) + "_0.mcap");
  }
  const fd = fs.openSync(file, "w");
  let pos = 0n;
  const writable = {
    position: () => pos,
    write: async (buf) => { fs.writeSync(fd, buf); pos += BigInt(buf.byteLength); },
  };
  const writer = new McapWriter({ writable, chunkSize: a.chunkSize, compressChunk: compressor(a.compression) });
  await writer.start({ profile: "ros2", library: "slam2d test fixture (@mcap/core)" });
  const channels = {}, serializers = {};
  const counts = {};
  async function channel(topic, type) {
    const text = SCHEMAS[type].join(SEP);
    const schemaId = await writer.registerSchema({ name: type, encoding: "ros2msg", data: new TextEncoder().encode(text) });
    channels[topic] = await writer.registerChannel({ topic, schemaId, messageEncoding: "cdr", metadata: new Map() });
    serializers[topic] = new MessageWriter(parse(text, { ros2: true }));
    counts[topic] = { type, n: 0 };
  }
  await channel("/scan", "sensor_msgs/msg/LaserScan");
  await channel(a.odomInTf ? "/tf" : "/odom", a.odomInTf ? "tf2_msgs/msg/TFMessage" : "nav_msgs/msg/Odometry");
  await channel("/tf_static", "tf2_msgs/msg/TFMessage");
  const write = (topic, msg, t) => {
    counts[topic].n += 1;
    return writer.addMessage({ channelId: channels[topic], sequence: counts[topic].n, logTime: nanos(t),
                               publishTime: nanos(t), data: serializers[topic].writeMessage(msg) });
  };
  const tf = (t, parent, child, x, y, theta) => ({
    header: { stamp: t, frame_id: parent }, child_frame_id: child,
    transform: { translation: { x, y, z: 0 }, rotation: quaternion(theta) } });
  let text = fs.readFileSync(a.log);
  if (a.log.endsWith(".gz")) text = zlib.gunzipSync(text);
  let scans = 0;
  for (const line of text.toString().split("\n")) {
    const f = line.trim().split(/\s+/);
    if (f[0] !== "FLASER") continue;
    const n = Number(f[1]);
    const t = stamp(f[n + 8]);
    if (scans === 0) await write("/tf_static", { transforms: [tf(t, "base_link", "laser", 0, 0, 0)] }, t);
    const [x, y, theta] = f.slice(n + 5, n + 8).map(Number);
    if (a.odomInTf) {
      await write("/tf", { transforms: [tf(t, "odom", "base_link", x, y, theta)] }, t);
    } else {
      await write("/odom", {
        header: { stamp: t, frame_id: "odom" }, child_frame_id: "base_link",
        pose: { pose: { position: { x, y, z: 0 }, orientation: quaternion(theta) }, covariance: new Array(36).fill(0) },
        twist: { twist: { linear: { x: 0, y: 0, z: 0 }, angular: { x: 0, y: 0, z: 0 } }, covariance: new Array(36).fill(0) },
      }, t);
    }
    const inc = n % 2 === 1 ? Math.PI / (n - 1) : Math.PI / n;
    await write("/scan", {
      header: { stamp: t, frame_id: "laser" }, angle_min: -Math.PI / 2, angle_max: -Math.PI / 2 + (n - 1) * inc,
      angle_increment: inc, time_increment: 0, scan_time: 0, range_min: 0, range_max: a.maxRange,
      ranges: Float32Array.from(f.slice(2, 2 + n).map(Number)), intensities: new Float32Array(0) }, t);
    scans += 1;
    if (a.maxScans && scans >= a.maxScans) break;
  }
  await writer.end();
  fs.closeSync(fd);
  if (a.folder) {
    const topics = Object.entries(counts).map(([name, c]) =>
      `    - topic_metadata:\n        name: ${name}\n        type: ${c.type}\n        serialization_format: cdr\n` +
      `        offered_qos_profiles: ""\n      message_count: ${c.n}`).join("\n");
    fs.writeFileSync(path.join(a.out, "metadata.yaml"),
      "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: mcap\n" +
      `  relative_file_paths:\n    - ${path.basename(file)}\n  duration:\n    nanoseconds: 0\n` +
      "  starting_time:\n    nanoseconds_since_epoch: 0\n" +
      `  message_count: ${Object.values(counts).reduce((s, c) => s + c.n, 0)}\n` +
      `  topics_with_message_count:\n${topics}\n  compression_format: ""\n  compression_mode: ""\n`);
  }
  console.log(`wrote ${scans} scans to ${a.out}`);
}

main().catch((e) => { console.error(e); process.exit(1); });
