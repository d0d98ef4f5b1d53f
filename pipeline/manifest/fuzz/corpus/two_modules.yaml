format_version: 1
name: fuzz
robot_radius_m: 0.17
clearance_m: 0.03
defaults:
  pixel_size_m: 0.01
  resolution_m: 0.05
  gap_close_m: 0.05
modules:
  - id: 0
    name: "Hall"
    plan: modules/0/plan.png
    walls: modules/0/walls.csv
    boundary: modules/0/boundary.csv
    csv_units: m
    floor: 0
    building_offset_m: [0, 0]
    seeds: [[2.01, 1.01]]
  - id: 1
    name: Wing
    plan: modules/1/plan.png
    csv_units: mm
    pixel_size_m: 0.02
    resolution_m: 0.1
    origin_m: [1, -2]
    floor: 1
    building_offset_m: [40, 0]
    seeds: [[1, 1], [2, 2]]
    gap_close_m: 0.1
portals:
  - id: d00-01
    kind: door
    from: {module: 0, segment: [[4.01, 0.41], [4.01, 1.61]]}
    to: {module: 1, segment: [[0.01, 0.41], [0.01, 1.61]]}
  - id: l01
    kind: lift
    from: {module: 1, segment: [[1, 1], [1.5, 1]]}
    to: {module: 0, segment: [[1, 1], [1.5, 1]]}
