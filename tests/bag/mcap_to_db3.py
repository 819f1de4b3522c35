#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Writes a rosbag2 SQLite bag (.db3) with Python's sqlite3 from an uncompressed MCAP file
(carmen_to_mcap.js --compression none): the same CDR payloads (@foxglove/rosmsg2-serialization),
in the rosbag2 schema of one ROS 2 release, the independent writer the .db3 reader's tests
compare against. The MCAP file is parsed here, apart from slam2d's reader (https://mcap.dev/spec).
Record times never step back, as a recorder's do, so the bag keeps the MCAP file's order.

  mcap_to_db3.py IN.mcap OUT [--schema foxy|humble|iron] [--folder] [--split N]
      [--break scan-type|no-messages|short-row|orphan|not-rosbag2]
OUT is a .db3 file, or with --folder a rosbag2 folder: OUT/<name>_<i>.db3 (N files with
--split, the messages cut into N runs) and OUT/metadata.yaml (storage_identifier sqlite3).
"""
import argparse
import os
import sqlite3
import struct

# The tables each release's rosbag2_storage_sqlite3 creates (the columns slam2d reads are in all).
TOPICS = {
    "foxy": "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,"
            " serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL)",
    "iron": "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,"
            " serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL,"
            " type_description_hash TEXT NOT NULL)",
}
TOPICS["humble"] = TOPICS["foxy"]
MESSAGES = ("CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,"
            " timestamp INTEGER NOT NULL, data BLOB NOT NULL)")
EXTRA = {
    "foxy": [],
    "humble": ["CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL)",
               "INSERT INTO schema VALUES(3, 'humble')",
               "CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL,"
               " metadata TEXT NOT NULL)"],
    "iron": ["CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL)",
             "INSERT INTO schema VALUES(4, 'iron')",
             "CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL,"
             " metadata TEXT NOT NULL)",
             "CREATE TABLE message_definitions(id INTEGER PRIMARY KEY, topic_type TEXT NOT NULL,"
             " encoding TEXT NOT NULL, encoded_message_definition TEXT NOT NULL,"
             " type_description_hash TEXT NOT NULL)"],
}


def read_mcap(path):
    """(topic, type, log_time, payload) of every Message record, in file order; the topics
    [(name, type)] in Channel order. Chunks must be uncompressed."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89MCAP0\r\n", "not an MCAP file"
    schemas, channels, topics, messages = {}, {}, [], []

    def string(b, p):
        n, = struct.unpack_from("<I", b, p)
        return b[p + 4:p + 4 + n].decode(), p + 4 + n

    def records(b, p, end):
        while p < end:
            op, n = struct.unpack_from("<BQ", b, p)
            yield op, b[p + 9:p + 9 + n]
            p += 9 + n

    def walk(b, p, end):
        for op, body in records(b, p, end):
            if op == 0x03:  # Schema: id, name, encoding, data
                sid, = struct.unpack_from("<H", body, 0)
                schemas[sid], _ = string(body, 2)
            elif op == 0x04:  # Channel: id, schema_id, topic, message_encoding, metadata
                cid, sid = struct.unpack_from("<HH", body, 0)
                topic, _ = string(body, 4)
                channels[cid] = (topic, schemas[sid])
                topics.append(channels[cid])
            elif op == 0x05:  # Message: channel_id, sequence, log_time, publish_time, data
                cid, _, log_time, _ = struct.unpack_from("<HIQQ", body, 0)
                messages.append(channels[cid] + (log_time, bytes(body[22:])))
            elif op == 0x06:  # Chunk: start, end, size, crc, compression, records
                compression, p2 = string(body, 28)
                assert compression == "", "compressed chunk"
                n, = struct.unpack_from("<Q", body, p2)
                walk(body, p2 + 8, p2 + 8 + n)
            elif op == 0x0F:  # DataEnd
                return

    walk(data, 8, len(data) - 8)
    return topics, messages


def write_db3(path, schema, topics, messages, broken):
    if os.path.exists(path):
        os.remove(path)
    db = sqlite3.connect(path)
    if broken == "not-rosbag2":
        db.execute("CREATE TABLE notes(id INTEGER PRIMARY KEY, text TEXT)")
        db.commit()
        db.close()
        return
    for sql in [TOPICS[schema], MESSAGES] + EXTRA[schema]:
        db.execute(sql)
    db.execute("CREATE INDEX timestamp_idx ON messages (timestamp ASC)")
    ids = {}
    for name, type_ in topics:
        ids[name] = len(ids) + 1
        if broken == "scan-type" and name == "/scan":
            type_ = "std_msgs/msg/String"
        row = [ids[name], name, type_, "cdr", ""] + ([""] if schema == "iron" else [])
        db.execute("INSERT INTO topics VALUES(%s)" % ", ".join("?" * len(row)), row)
    latest = 0
    scans = 0
    for topic, _, log_time, payload in messages:
        latest = max(latest, log_time)
        scans += topic == "/scan"
        if broken == "short-row" and topic == "/scan" and scans == 10:
            payload = payload[:20]
        topic_id = 99 if broken == "orphan" and topic == "/scan" and scans == 10 else ids[topic]
        db.execute("INSERT INTO messages(topic_id, timestamp, data) VALUES(?, ?, ?)",
                   (topic_id, latest, payload))
    if broken == "no-messages":
        db.execute("DROP TABLE messages")
    db.commit()
    db.close()


def main():
    p = argparse.ArgumentParser()
    p.add_argument("mcap")
    p.add_argument("out")
    p.add_argument("--schema", default="humble", choices=sorted(TOPICS))
    p.add_argument("--folder", action="store_true")
    p.add_argument("--split", type=int, default=1)
    p.add_argument("--break", dest="broken", default="")
    a = p.parse_args()
    topics, messages = read_mcap(a.mcap)
    if not a.folder:
        write_db3(a.out, a.schema, topics, messages, a.broken)
        print("wrote %d messages to %s" % (len(messages), a.out))
        return
    os.makedirs(a.out, exist_ok=True)
    name = os.path.basename(os.path.normpath(a.out))
    files = []
    for i in range(a.split):
        part = messages[i * len(messages) // a.split:(i + 1) * len(messages) // a.split]
        files.append("%s_%d.db3" % (name, i))
        write_db3(os.path.join(a.out, files[-1]), a.schema, topics, part, a.broken)
    with open(os.path.join(a.out, "metadata.yaml"), "w") as m:
        m.write("rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n"
                "  relative_file_paths:\n%s\n  message_count: %d\n"
                "  compression_format: \"\"\n  compression_mode: \"\"\n"
                % ("\n".join("    - " + f for f in files), len(messages)))
    print("wrote %d messages to %s in %d files" % (len(messages), a.out, len(files)))


if __name__ == "__main__":
    main()
