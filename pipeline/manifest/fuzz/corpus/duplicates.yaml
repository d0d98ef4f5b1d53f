format_version: 1
name: dup
name: dup2
modules:
  - id: 0
    name: a
    plan: modules/0/plan.png
  - id: 0
    name: b
    plan: modules/1/plan.png
portals:
  - id: p
    kind: door
    from: {module: 0, segment: [[0, 0], [1, 0]]}
    to: {module: -1, segment: [[0, 0], [1, 0]]}
