#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Checks a ROS 1 bag written by `slam2d convert` against the CARMEN log it came from, with
Debian's python3-rosbag as the independent reader: the topics and their types, then every
FLASER as /odom, /tf and /scan at its stamp with the log's values (ranges as float32, headings
as 2 atan2(z, w)), and base_link -> laser once on /tf_static.

  check_ros1_bag.py LOG BAG [--compression none|bz2|lz4]
Prints one JSON line of counts and first values; exits 1 with the reason on a mismatch.
"""
import argparse
import gzip
import json
import math
import struct
import sys

import rosbag


def fail(why):
    sys.stderr.write("check_ros1_bag: %s\n" % why)
    sys.exit(1)


def expect(cond, why):
    if not cond:
        fail(why)


def f32(v):
    return struct.unpack("f", struct.pack("f", v))[0]


def read_log(path):
    opener = gzip.open if path.endswith(".gz") else open
    scans = []
    with opener(path, "rt") as log:
        for line in log:
            f = line.split()
            if not f or f[0] != "FLASER":
                continue
            n = int(f[1])
            secs, _, frac = f[n + 8].partition(".")
            scans.append({"ranges": [float(r) for r in f[2:2 + n]],
                          "odom": [float(v) for v in f[n + 5:n + 8]],
                          "stamp": (int(secs), int((frac + "000000000")[:9]))})
    return scans


def check_stamp(header, s, what):
    got = (header.stamp.secs, header.stamp.nsecs)
    expect(got == s["stamp"], "%s: stamp %s != %s" % (what, got, s["stamp"]))


def check_pose(p, q, s, what):
    expect((p.x, p.y) == tuple(s["odom"][:2]), "%s: position %s,%s != %s" % (what, p.x, p.y, s["odom"]))
    yaw = 2.0 * math.atan2(q.z, q.w)
    expect(q.x == 0 and q.y == 0 and yaw == s["odom"][2], "%s: yaw %r != %r" % (what, yaw, s["odom"][2]))


def check_scan(m, s, i):
    what = "/scan message %d" % i
    check_stamp(m.header, s, what)
    expect(m.header.frame_id == "laser", "%s: frame %s" % (what, m.header.frame_id))
    n = len(s["ranges"])
    inc = math.pi / (n - 1) if n % 2 == 1 else math.pi / n
    expect(m.angle_min == f32(-math.pi / 2), "%s: angle_min %r" % (what, m.angle_min))
    expect(m.angle_increment == f32(inc), "%s: angle_increment %r" % (what, m.angle_increment))
    expect(m.angle_max == f32(-math.pi / 2 + (n - 1) * inc), "%s: angle_max %r" % (what, m.angle_max))
    expect(len(m.ranges) == n, "%s: %d ranges, the log has %d" % (what, len(m.ranges), n))
    for k, (got, want) in enumerate(zip(m.ranges, s["ranges"])):
        expect(got == f32(want), "%s: range %d %r != %r" % (what, k, got, want))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("log")
    p.add_argument("bag")
    p.add_argument("--compression", default=None)
    a = p.parse_args()
    scans = read_log(a.log)
    got = {"/scan": [], "/odom": [], "/tf": [], "/tf_static": []}
    with rosbag.Bag(a.bag) as bag:
        info = bag.get_type_and_topic_info()
        types = {t: v.msg_type for t, v in info.topics.items()}
        expect(types == {"/scan": "sensor_msgs/LaserScan", "/odom": "nav_msgs/Odometry",
                         "/tf": "tf2_msgs/TFMessage", "/tf_static": "tf2_msgs/TFMessage"},
               "topics %s" % types)
        if a.compression is not None:
            c = bag.get_compression_info().compression
            expect(c == a.compression, "compression %s, not %s" % (c, a.compression))
        last = None
        for topic, msg, t in bag.read_messages():
            expect(last is None or t >= last, "record times step back at %s" % t)
            last = t
            got[topic].append(msg)
    for t in ("/scan", "/odom", "/tf"):
        expect(len(got[t]) == len(scans), "%s: %d messages, the log has %d FLASER" % (t, len(got[t]), len(scans)))
    expect(len(got["/tf_static"]) == 1, "/tf_static: not one message")
    st = got["/tf_static"][0].transforms[0]
    expect(st.header.frame_id == "base_link" and st.child_frame_id == "laser", "/tf_static frames")
    for i, s in enumerate(scans):
        o = got["/odom"][i]
        check_stamp(o.header, s, "/odom message %d" % i)
        expect(o.header.frame_id == "odom" and o.child_frame_id == "base_link", "/odom frames")
        check_pose(o.pose.pose.position, o.pose.pose.orientation, s, "/odom message %d" % i)
        tf = got["/tf"][i].transforms[0]
        check_stamp(tf.header, s, "/tf message %d" % i)
        check_pose(tf.transform.translation, tf.transform.rotation, s, "/tf message %d" % i)
        check_scan(got["/scan"][i], s, i)
    first = got["/scan"][0]
    print(json.dumps({"scans": len(got["/scan"]), "odom": len(got["/odom"]), "tf": len(got["/tf"]),
                      "tf_static": len(got["/tf_static"]), "first_range": first.ranges[0],
                      "first_stamp": [first.header.stamp.secs, first.header.stamp.nsecs]}))


if __name__ == "__main__":
    main()
