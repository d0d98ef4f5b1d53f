#!/usr/bin/env python3
"""Synthetic ROS maps (PGM + map_server YAML) for raycast-gen's scaling measurements.

Two layouts (docs/scaling.md, docs/performance.md):
  corridor  a long corridor (e.g. 20 000 x 200 cells): walls round it and a 30 cm pillar every
            5 m along its centre line, so a table is wide but quick to cast.
  rooms     square rooms (10 m by default) on a lattice, 20 cm walls with a 1 m door in the
            middle of every wall, a 30 cm pillar in every room's centre, walls round the site:
            the 300 x 300 m case at 5 cm is --cols 6000 --rows 6000.

Import with `map-tools grid --from-ros OUT/map.yaml --out DIR`. Pure Python (no numpy): every
row is one of a few patterns, built once and repeated.
"""
import argparse
import os
import sys

FREE, WALL = 254, 0


def cells(metres, res):
    return max(1, int(round(metres / res)))


def corridor(cols, rows, res):
    wall, pillar, every = cells(0.2, res), cells(0.3, res), cells(5.0, res)
    plain = bytearray([FREE]) * cols
    plain[:wall] = bytes([WALL]) * wall
    plain[cols - wall:] = bytes([WALL]) * wall
    with_pillars = bytearray(plain)
    for c in range(every, cols - every // 2, every):
        with_pillars[c:c + pillar] = bytes([WALL]) * pillar
    full = bytes([WALL]) * cols
    mid = rows // 2
    for r in range(rows):
        if r < wall or r >= rows - wall:
            yield full
        elif mid - pillar // 2 <= r < mid - pillar // 2 + pillar:
            yield bytes(with_pillars)
        else:
            yield bytes(plain)


def rooms(cols, rows, res, room_m):
    period, wall = cells(room_m, res), cells(0.2, res)
    door, pillar = cells(1.0, res), cells(0.3, res)

    def along(n, base, opening, value):
        # One line of cells across the site: `base` everywhere, `value` on the lattice's walls
        # (every `period`, `wall` thick, the outer ones too) but `opening` in each wall's door.
        line = bytearray([base]) * n
        for k in range(0, n, period):
            line[k:k + wall] = bytes([value]) * len(line[k:k + wall])
        line[n - wall:] = bytes([value]) * wall
        return line

    # A row crossing the rooms: walls at the vertical lattice lines, free between.
    inside = along(cols, FREE, FREE, WALL)
    # A row inside a vertical wall's door: only the outer walls stay.
    in_door = bytearray(inside)
    for k in range(period, cols - wall, period):
        in_door[k:k + wall] = bytes([FREE]) * wall
    # A row on a horizontal wall: wall everywhere but the doors in the middle of each room's
    # side (not at the outer walls).
    on_wall = bytearray([WALL]) * cols
    for k in range(0, cols, period):
        d0 = k + (period - door) // 2
        on_wall[d0:min(cols - wall, d0 + door)] = bytes([FREE]) * len(
            on_wall[d0:min(cols - wall, d0 + door)])
    outer = bytes([WALL]) * cols
    # A row through the pillars in the rooms' centres (within the doors' rows).
    pillars = bytearray(in_door)
    for k in range(0, cols - period // 2, period):
        p0 = k + (period - pillar) // 2
        pillars[p0:p0 + pillar] = bytes([WALL]) * pillar
    for r in range(rows):
        if r < wall or r >= rows - wall:
            yield outer
            continue
        k = r % period
        if k < wall:
            yield bytes(on_wall)
        elif (period - pillar) // 2 <= k < (period - pillar) // 2 + pillar:
            yield bytes(pillars)
        elif (period - door) // 2 <= k < (period - door) // 2 + door:
            yield bytes(in_door)
        else:
            yield bytes(inside)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("layout", choices=["corridor", "rooms"])
    p.add_argument("--cols", type=int, required=True)
    p.add_argument("--rows", type=int, required=True)
    p.add_argument("--res", type=float, default=0.05, help="cell size in metres (0.05)")
    p.add_argument("--room", type=float, default=10.0, help="rooms: room side in metres (10)")
    p.add_argument("--out", required=True, help="output directory (map.pgm, map.yaml)")
    a = p.parse_args(argv)
    if not (16 <= a.cols <= 100000 and 16 <= a.rows <= 100000):
        sys.exit("synth_map: --cols and --rows must be in 16..100000")
    if not (0.001 <= a.res <= 1.0):
        sys.exit("synth_map: --res must be in 0.001..1 m")
    if a.layout == "rooms" and not (2.0 <= a.room <= a.res * min(a.cols, a.rows)):
        sys.exit("synth_map: --room must be at least 2 m and fit the map")
    os.makedirs(a.out, exist_ok=True)
    rows = corridor(a.cols, a.rows, a.res) if a.layout == "corridor" else rooms(
        a.cols, a.rows, a.res, a.room)
    pgm = os.path.join(a.out, "map.pgm")
    with open(pgm + ".tmp", "wb") as f:
        f.write(b"P5\n%d %d\n255\n" % (a.cols, a.rows))
        for row in rows:
            f.write(row)
    os.replace(pgm + ".tmp", pgm)
    with open(os.path.join(a.out, "map.yaml"), "w") as f:
        f.write("image: map.pgm\nresolution: %g\norigin: [0, 0, 0.0]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n" % a.res)


if __name__ == "__main__":
    main(sys.argv[1:])
