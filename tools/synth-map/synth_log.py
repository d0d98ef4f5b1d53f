#!/usr/bin/env python3
"""A CARMEN log (FLASER) of a drive along a polyline through a synthetic ROS map (synth_map.py).

Every `--step` metres along the path, one scan of 180 beams over 180 degrees (FLASER's
convention, beam i at -90 + i degrees from the heading), each range found by stepping the beam
through the map in quarter cells up to --max-range (81.83 = no return, as CARMEN writes it), with
Gaussian noise of --noise metres. The laser pose and the odometry pose are the true pose (the
log's reference = its odometry; replay adds motion noise with `--odometry reference`).

For `floorcast replay` on the 300 x 300 m rooms map (docs/scaling.md):
  synth_log.py site-src/map.yaml --path 2,105.3:150,105.3 --step 0.25 --out site.log
"""
import argparse
import math
import os
import random
import sys


def read_map(yaml_path):
    meta = {}
    for line in open(yaml_path):
        if ":" in line:
            k, v = line.split(":", 1)
            meta[k.strip()] = v.strip()
    res = float(meta["resolution"])
    origin = [float(x) for x in meta["origin"].strip("[]").split(",")[:2]]
    pgm = yaml_path.rsplit("/", 1)[0] + "/" + meta["image"] if "/" in yaml_path else meta["image"]
    data = open(pgm, "rb").read()
    # P5 header: magic, width, height, maxval, then one byte per pixel, top row first.
    fields, at = [], 0
    while len(fields) < 4:
        while data[at:at + 1].isspace():
            at += 1
        end = at
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[at:end])
        at = end
    if fields[0] != b"P5" or int(fields[3]) != 255:
        sys.exit("synth_log: %s is not an 8-bit binary PGM" % pgm)
    cols, rows = int(fields[1]), int(fields[2])
    pixels = data[at + 1:]
    if len(pixels) != cols * rows:
        sys.exit("synth_log: %s holds %d pixels, expected %d" % (pgm, len(pixels), cols * rows))
    return pixels, cols, rows, res, origin


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("yaml")
    p.add_argument("--path", required=True, help="waypoints x,y:x,y:... in metres")
    p.add_argument("--step", type=float, default=0.25, help="metres between scans (0.25)")
    p.add_argument("--max-range", type=float, default=12.0, help="metres (12)")
    p.add_argument("--noise", type=float, default=0.02, help="range noise sigma, metres (0.02)")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--out", required=True)
    a = p.parse_args(argv)
    pixels, cols, rows, res, origin = read_map(a.yaml)
    pts = [tuple(float(v) for v in w.split(",")) for w in a.path.split(":")]
    if len(pts) < 2 or any(len(q) != 2 for q in pts):
        sys.exit("synth_log: --path needs two or more x,y waypoints")
    if not (0.01 <= a.step <= 10):
        sys.exit("synth_log: --step must be in 0.01..10 m")
    rng = random.Random(a.seed)

    def blocked(x, y):
        c = int((x - origin[0]) / res)
        r = int((y - origin[1]) / res)
        if c < 0 or r < 0 or c >= cols or r >= rows:
            return True
        return pixels[(rows - 1 - r) * cols + c] < 128

    def cast(x, y, th):
        dx, dy = math.cos(th), math.sin(th)
        d, h = 0.0, res / 4
        while d < a.max_range:
            d += h
            if blocked(x + d * dx, y + d * dy):
                return max(0.0, d + rng.gauss(0.0, a.noise))
        return None

    poses = []
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        length, th = math.hypot(x1 - x0, y1 - y0), math.atan2(y1 - y0, x1 - x0)
        n = max(1, int(length / a.step))
        poses += [(x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * i / n, th) for i in range(n)]
    poses.append((pts[-1][0], pts[-1][1], poses[-1][2]))
    with open(a.out + ".tmp", "w") as f:
        f.write("# synth_log.py %s --path %s --step %g\n" % (a.yaml, a.path, a.step))
        for i, (x, y, th) in enumerate(poses):
            if blocked(x, y):
                sys.exit("synth_log: pose %d (%.2f, %.2f) is in an obstacle" % (i, x, y))
            ranges = []
            for b in range(180):
                r = cast(x, y, th + math.radians(b - 90))
                ranges.append("81.83" if r is None else "%.3f" % r)
            t = 1000.0 + 0.25 * i
            f.write("FLASER 180 %s %.4f %.4f %.5f %.4f %.4f %.5f %.3f synth %.3f\n" %
                    (" ".join(ranges), x, y, th, x, y, th, t, t))
    os.replace(a.out + ".tmp", a.out)


if __name__ == "__main__":
    main(sys.argv[1:])
