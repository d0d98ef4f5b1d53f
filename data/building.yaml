# The building manifest (format: docs/formats.md#buildingyaml, campus: docs/campus.md).
# Written by tools/campus-gen (deterministic); the module sources beside it are its
# "CAD exports". Map frame per module: x right, y up, metres, origin at the print's
# cropped lower-left corner.
format_version: 1
name: campus
robot_radius_m: 0.17      # Roomba 500/600: 0.34 m diameter
clearance_m: 0.03
defaults:
  pixel_size_m: 0.01        # prints at 1 px = 1 cm
  resolution_m: 0.05
  gap_close_m: 0.05
modules:
  - id: 0
    name: "Entrance hall"
    plan: modules/00/plan.png
    walls: modules/00/walls.csv
    boundary: modules/00/boundary.csv
    csv_units: m
    floor: 0
    building_offset_m: [0, 0]
    seeds: [[20.01, 10.01]]
  - id: 1
    name: "Office wing"
    plan: modules/01/plan.png
    walls: modules/01/walls.csv
    boundary: modules/01/boundary.csv
    csv_units: m
    floor: 0
    building_offset_m: [40, 0]
    seeds: [[24.76, 10.01]]
  - id: 2
    name: "Lecture centre"
    plan: modules/02/plan.png
    walls: modules/02/walls.csv
    boundary: modules/02/boundary.csv
    csv_units: m
    floor: 0
    building_offset_m: [89.5, 0]
    seeds: [[22.51, 10.01]]
  - id: 3
    name: "Cafeteria"
    plan: modules/03/plan.png
    walls: modules/03/walls.csv
    boundary: modules/03/boundary.csv
    csv_units: m
    floor: 0
    building_offset_m: [134.5, 0]
    seeds: [[15.01, 10.01]]
  - id: 4
    name: "Library"
    plan: modules/04/plan.png
    walls: modules/04/walls.csv
    boundary: modules/04/boundary.csv
    csv_units: m
    floor: 0
    building_offset_m: [164.5, 0]
    seeds: [[17.51, 10.01]]
  - id: 5
    name: "Gallery"
    plan: modules/05/plan.png
    walls: modules/05/walls.csv
    boundary: modules/05/boundary.csv
    csv_units: mm
    floor: 1
    building_offset_m: [0, 0]
    seeds: [[20.01, 10.01]]
  - id: 6
    name: "Seminar wing"
    plan: modules/06/plan.png
    walls: modules/06/walls.csv
    boundary: modules/06/boundary.csv
    csv_units: mm
    floor: 1
    building_offset_m: [40, 0]
    seeds: [[24.76, 10.01]]
  - id: 7
    name: "Lecture centre, upper level"
    plan: modules/07/plan.png
    walls: modules/07/walls.csv
    boundary: modules/07/boundary.csv
    csv_units: mm
    floor: 1
    building_offset_m: [89.5, 0]
    seeds: [[22.51, 10.01]]
  - id: 8
    name: "Study area"
    plan: modules/08/plan.png
    walls: modules/08/walls.csv
    boundary: modules/08/boundary.csv
    csv_units: mm
    floor: 1
    building_offset_m: [134.5, 0]
    seeds: [[15.01, 10.01]]
  - id: 9
    name: "Library, upper level"
    plan: modules/09/plan.png
    walls: modules/09/walls.csv
    boundary: modules/09/boundary.csv
    csv_units: mm
    floor: 1
    building_offset_m: [164.5, 0]
    seeds: [[17.51, 10.01]]
  - id: 10
    name: "Administration"
    plan: modules/10/plan.png
    walls: modules/10/walls.csv
    boundary: modules/10/boundary.csv
    csv_units: cm
    floor: 2
    building_offset_m: [0, 0]
    seeds: [[20.01, 10.01]]
  - id: 11
    name: "Research offices"
    plan: modules/11/plan.png
    walls: modules/11/walls.csv
    boundary: modules/11/boundary.csv
    csv_units: cm
    floor: 2
    building_offset_m: [40, 0]
    seeds: [[24.76, 10.01]]
  - id: 12
    name: "Meeting rooms"
    plan: modules/12/plan.png
    walls: modules/12/walls.csv
    boundary: modules/12/boundary.csv
    csv_units: cm
    floor: 2
    building_offset_m: [89.5, 0]
    seeds: [[22.51, 10.01]]
  - id: 13
    name: "Laboratories"
    plan: modules/13/plan.png
    walls: modules/13/walls.csv
    boundary: modules/13/boundary.csv
    csv_units: cm
    floor: 2
    building_offset_m: [134.5, 0]
    seeds: [[15.01, 10.01]]
  - id: 14
    name: "Studio"
    plan: modules/14/plan.png
    walls: modules/14/walls.csv
    boundary: modules/14/boundary.csv
    csv_units: cm
    floor: 2
    building_offset_m: [164.5, 0]
    seeds: [[17.51, 10.01]]
portals:
  - id: d00-01
    kind: door
    from: {module: 0, segment: [[40.01, 9.41], [40.01, 10.61]]}
    to: {module: 1, segment: [[0.01, 9.41], [0.01, 10.61]]}
  - id: d01-02
    kind: door
    from: {module: 1, segment: [[49.51, 9.41], [49.51, 10.61]]}
    to: {module: 2, segment: [[0.01, 9.41], [0.01, 10.61]]}
  - id: d02-03
    kind: door
    from: {module: 2, segment: [[45.01, 9.41], [45.01, 10.61]]}
    to: {module: 3, segment: [[0.01, 9.41], [0.01, 10.61]]}
  - id: d03-04
    kind: door
    from: {module: 3, segment: [[30.01, 9.41], [30.01, 10.61]]}
    to: {module: 4, segment: [[0.01, 9.41], [0.01, 10.61]]}
  - id: d05-06
    kind: door
    from: {module: 5, segment: [[40.01, 9.41], [40.01, 10.61]]}
    to: {module: 6, segment: [[0.01, 9.41], [0.01, 10.61]]}
  - id: d06-07
    kind: door
    from: {module: 6, segment: [[49.51, 9.41], [49.51, 10.61]]}
    to: {module: 7, segment: [[0.01, 9.41], [0.01, 10.61]]}
  - id: d07-08
    kind: door
    from: {module: 7, segment: [[45.01, 9.41], [45.01, 10.61]]}
    to: {module: 8, segment: [[0.01, 9.41], [0.01, 10.61]]}
  - id: d08-09
    kind: door
    from: {module: 8, segment: [[30.01, 9.41], [30.01, 10.61]]}
    to: {module: 9, segment: [[0.01, 9.41], [0.01, 10.61]]}
  - id: d10-11
    kind: door
    from: {module: 10, segment: [[40.01, 9.41], [40.01, 10.61]]}
    to: {module: 11, segment: [[0.01, 9.41], [0.01, 10.61]]}
  - id: d11-12
    kind: door
    from: {module: 11, segment: [[49.51, 9.41], [49.51, 10.61]]}
    to: {module: 12, segment: [[0.01, 9.41], [0.01, 10.61]]}
  - id: d12-13
    kind: door
    from: {module: 12, segment: [[45.01, 9.41], [45.01, 10.61]]}
    to: {module: 13, segment: [[0.01, 9.41], [0.01, 10.61]]}
  - id: d13-14
    kind: door
    from: {module: 13, segment: [[30.01, 9.41], [30.01, 10.61]]}
    to: {module: 14, segment: [[0.01, 9.41], [0.01, 10.61]]}
  - id: l02-07
    kind: lift
    from: {module: 2, segment: [[38.61, 13.51], [39.61, 13.51]]}
    to: {module: 7, segment: [[38.61, 13.51], [39.61, 13.51]]}
  - id: l07-12
    kind: lift
    from: {module: 7, segment: [[38.61, 13.51], [39.61, 13.51]]}
    to: {module: 12, segment: [[38.61, 13.51], [39.61, 13.51]]}
  - id: l04-09
    kind: lift
    from: {module: 4, segment: [[30.61, 13.51], [31.61, 13.51]]}
    to: {module: 9, segment: [[30.61, 13.51], [31.61, 13.51]]}
  - id: l09-14
    kind: lift
    from: {module: 9, segment: [[30.61, 13.51], [31.61, 13.51]]}
    to: {module: 14, segment: [[30.61, 13.51], [31.61, 13.51]]}
