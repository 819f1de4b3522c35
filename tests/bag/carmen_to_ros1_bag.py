#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Writes a ROS 1 bag from a CARMEN log with Debian's python3-rosbag: the independent writer
the bag reader's tests compare against. Each FLASER becomes a sensor_msgs/LaserScan on /scan
(frame "laser", 180-degree scanner from -90 degrees as CARMEN defines FLASER) and its odometry
pose a nav_msgs/Odometry on /odom (odom -> base_link) at the same stamp, or, with --odom-in-tf,
a tf2_msgs/TFMessage on /tf, or, with --no-odometry, nothing. /tf_static holds base_link -> laser (--laser-offset X,Y,THETA).
Stamps are taken from the log's text, so they are exact; so are headings (see quaternion). The
bag's record (receive) times never step back, as a recorder's do: a stamp earlier than the one
before it (Intel has such) is recorded at the latest time so far, so the bag keeps the log's
order.

  carmen_to_ros1_bag.py LOG OUT.bag [--compression none|bz2|lz4] [--max-scans N]
      [--max-range R] [--odom-in-tf | --no-odometry] [--laser-offset X,Y,THETA] [--no-return-inf]
"""
import argparse
import gzip
import math

import rosbag
import rospy
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage


def stamp(text):
    secs, _, frac = text.partition(".")
    return rospy.Time(int(secs), int((frac + "000000000")[:9]))


def yaw(z, w):
    return 2.0 * math.atan2(z, w)


def quaternion(theta):
    """(0, 0, sin(theta/2), cos(theta/2)), nudged by at most 16 ulps in z and 64 in w to the
    encoding whose yaw (2 atan2(z, w), the planar formula) is theta exactly, so that the
    bag holds the log's heading without rounding and runs can be compared byte for byte."""
    z0, w0 = math.sin(theta / 2.0), math.cos(theta / 2.0)

    def nudged(v, k):
        for _ in range(abs(k)):
            v = math.nextafter(v, math.inf if k > 0 else -math.inf)
        return v

    for dz in sorted(range(-16, 17), key=abs):
        for dw in sorted(range(-64, 65), key=abs):
            z, w = nudged(z0, dz), nudged(w0, dw)
            if yaw(z, w) == theta:
                return 0.0, 0.0, z, w
    return 0.0, 0.0, z0, w0


def transform(t, parent, child, x, y, theta):
    m = TransformStamped()
    m.header.stamp = t
    m.header.frame_id = parent
    m.child_frame_id = child
    m.transform.translation.x, m.transform.translation.y = x, y
    q = m.transform.rotation
    q.x, q.y, q.z, q.w = quaternion(theta)
    return m


def scan_message(f, t, max_range, no_return_inf):
    n = int(f[1])
    s = LaserScan()
    s.header.stamp = t
    s.header.frame_id = "laser"
    s.angle_min = -math.pi / 2.0
    s.angle_increment = math.pi / (n - 1) if n % 2 == 1 else math.pi / n
    s.angle_max = s.angle_min + (n - 1) * s.angle_increment
    s.range_min = 0.0
    s.range_max = max_range
    ranges = [float(r) for r in f[2:2 + n]]
    if no_return_inf:
        ranges = [math.inf if r >= max_range else r for r in ranges]
    s.ranges = ranges
    return s


def main():
    p = argparse.ArgumentParser()
    p.add_argument("log")
    p.add_argument("out")
    p.add_argument("--compression", default="none", choices=["none", "bz2", "lz4"])
    p.add_argument("--max-scans", type=int, default=0)
    p.add_argument("--max-range", type=float, default=30.0)
    p.add_argument("--odom-in-tf", action="store_true")
    p.add_argument("--no-odometry", action="store_true")
    p.add_argument("--no-return-inf", action="store_true")
    p.add_argument("--laser-offset", default="0,0,0")
    a = p.parse_args()
    ox, oy, oth = (float(v) for v in a.laser_offset.split(","))
    opener = gzip.open if a.log.endswith(".gz") else open
    scans = 0
    latest = None
    with opener(a.log, "rt") as log, rosbag.Bag(a.out, "w", compression=a.compression) as bag:
        for line in log:
            f = line.split()
            if not f or f[0] != "FLASER":
                continue
            n = int(f[1])
            t = stamp(f[n + 8])
            latest = t if latest is None or t > latest else latest
            if scans == 0:
                bag.write("/tf_static", TFMessage([transform(t, "base_link", "laser", ox, oy, oth)]), latest)
            x, y, theta = (float(v) for v in f[n + 5:n + 8])
            if a.no_odometry:
                pass
            elif a.odom_in_tf:
                bag.write("/tf", TFMessage([transform(t, "odom", "base_link", x, y, theta)]), latest)
            else:
                o = Odometry()
                o.header.stamp = t
                o.header.frame_id = "odom"
                o.child_frame_id = "base_link"
                o.pose.pose.position.x, o.pose.pose.position.y = x, y
                q = o.pose.pose.orientation
                q.x, q.y, q.z, q.w = quaternion(theta)
                bag.write("/odom", o, latest)
            bag.write("/scan", scan_message(f, t, a.max_range, a.no_return_inf), latest)
            scans += 1
            if a.max_scans and scans >= a.max_scans:
                break
    print("wrote %d scans to %s" % (scans, a.out))


if __name__ == "__main__":
    main()
