#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Small ROS 1 bags with known contents, written with Debian's python3-rosbag, for the bag
reader's tests. Robot path: x = t m, y = 0, heading 0.1 t rad (t from 0); odometry every 0.1 s,
scans at 0.05 + 0.1 k s (between odometry samples), 5 beams from -0.5 rad in 0.25 rad steps,
ranges [1, nan, inf, 0.05, 2], range_min 0.1, range_max 20. The laser sits at (0.3, -0.1, pi)
in base_link.

  ros1_bag_cases.py CASE OUT.bag
    odom        /odom (odom -> base_link), /tf_static base_link -> laser; one scan at -0.05 s,
                before the first odometry
    tf          no odometry topic: /tf map -> odom and odom -> base_footprint (moving),
                /tf_static base_footprint -> base_link -> laser
    two_scans   as odom, plus a second LaserScan topic /scan2
    tf_loop     as tf, plus /tf_static base_footprint -> odom (a loop), recorded first
    bad_size    as odom, every other scan with 3 ranges
    no_odom     scans and /tf_static only
"""
import math
import sys

import rosbag
import rospy
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage

LASER = (0.3, -0.1, math.pi)


def at(t):
    return rospy.Time.from_sec(100.0 + t)


def quat(q, theta):
    q.x, q.y, q.z, q.w = 0.0, 0.0, math.sin(theta / 2.0), math.cos(theta / 2.0)


def tf(t, parent, child, x, y, theta):
    m = TransformStamped()
    m.header.stamp, m.header.frame_id, m.child_frame_id = at(t), parent, child
    m.transform.translation.x, m.transform.translation.y = x, y
    quat(m.transform.rotation, theta)
    return m


def scan(t, n=5):
    s = LaserScan()
    s.header.stamp, s.header.frame_id = at(t), "laser"
    s.angle_min, s.angle_increment = -0.5, 0.25
    s.angle_max = -0.5 + 4 * 0.25
    s.range_min, s.range_max = 0.1, 20.0
    s.ranges = [1.0, math.nan, math.inf, 0.05, 2.0][:n]
    return s


def main():
    case, out = sys.argv[1], sys.argv[2]
    with rosbag.Bag(out, "w") as bag:
        base = "base_footprint" if case in ("tf", "tf_loop") else "base_link"
        statics = [tf(0, "base_link", "laser", *LASER)]
        if base == "base_footprint":
            statics = [tf(0, "base_footprint", "base_link", 0.0, 0.0, 0.0),
                       tf(0, "base_link", "laser", *LASER)]
        if case == "tf_loop":
            statics.append(tf(0, "base_footprint", "odom", 0.0, 0.0, 0.0))
        bag.write("/tf_static", TFMessage(statics), at(-0.5))
        if case == "odom":
            bag.write("/scan", scan(-0.05), at(-0.05))
        for k in range(21):
            t = 0.1 * k
            if case in ("odom", "two_scans", "bad_size"):
                o = Odometry()
                o.header.stamp, o.header.frame_id, o.child_frame_id = at(t), "odom", "base_link"
                o.pose.pose.position.x = t
                quat(o.pose.pose.orientation, 0.1 * t)
                bag.write("/odom", o, at(t))
            elif case in ("tf", "tf_loop"):
                bag.write("/tf", TFMessage([tf(t, "map", "odom", 5.0, 0.0, 0.0),
                                            tf(t, "odom", base, t, 0.0, 0.1 * t)]), at(t))
            if k < 20:
                ts = t + 0.05
                bag.write("/scan", scan(ts, 3 if case == "bad_size" and k % 2 else 5), at(ts))
                if case == "two_scans":
                    bag.write("/scan2", scan(ts), at(ts))


if __name__ == "__main__":
    main()
