#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes a slam2d world (sim/include/slam2d/sim/world.h's text format) for a long corridor
loop: a W x 0.6W outline around one solid block, 2.5 m of corridor between them, the block's
walls recessed by door alcoves (0.9-1.6 m wide, 0.3 m deep) every 3-14 m, a few cabinets on
the outer walls; the robot drives the loop twice. A large, sparse loop like the corridors of
MIT's Killian Court log, where drift before the loop closes is metres and the corridor's
axis is seen only through the alcoves.

Usage: bench/pipeline/make_loop_world.py WIDTH_M SEED > world.txt
(bench/pipeline/campus_world.txt is `make_loop_world.py 250 5`.)"""
import random
import sys


def main():
    width, seed = float(sys.argv[1]), int(sys.argv[2])
    random.seed(seed)
    height, c = width * 0.6, 2.5

    def edge(a, b):  # a block edge from a to b with alcoves recessed into the block
        (ax, ay), (bx, by) = a, b
        length = ((bx - ax) ** 2 + (by - ay) ** 2) ** 0.5
        dx, dy = (bx - ax) / length, (by - ay) / length
        ix, iy = -dy, dx
        s, out = random.uniform(3, 10), [(ax, ay)]
        while s < length - 3:
            w, d = random.uniform(0.9, 1.6), 0.3
            p0, p1 = (ax + dx * s, ay + dy * s), (ax + dx * (s + w), ay + dy * (s + w))
            out += [p0, (p0[0] + ix * d, p0[1] + iy * d), (p1[0] + ix * d, p1[1] + iy * d), p1]
            s += w + random.uniform(3, 14)
        return out

    corners = [(c, c), (width - c, c), (width - c, height - c), (c, height - c)]
    block = []
    for i in range(4):
        block += edge(corners[i], corners[(i + 1) % 4])
    print("# slam2d world: units m, headings in degrees")
    print(f"# written by bench/pipeline/make_loop_world.py {sys.argv[1]} {sys.argv[2]}")
    print("name campus")
    print("polygon 0 0 %g 0 %g %g 0 %g" % (width, width, height, height))
    print("solid " + " ".join("%.3f %.3f" % p for p in block))
    for _ in range(int(width / 12)):
        x = random.uniform(3, width - 3)
        print("solid %.2f 0 %.2f 0 %.2f 0.35 %.2f 0.35" % (x, x + 1, x + 1, x))
        x = random.uniform(3, width - 3)
        print("solid %.2f %.2f %.2f %.2f %.2f %.2f %.2f %.2f" %
              (x, height - 0.35, x + 1, height - 0.35, x + 1, height, x, height))
    h = c / 2
    print("start %g %g 0" % (h, h))
    for _ in range(2):
        for p in [(width - h, h), (width - h, height - h), (h, height - h), (h, h)]:
            print("waypoint %g %g" % p)
    print("waypoint %g %g" % (20, h))


if __name__ == "__main__":
    main()
