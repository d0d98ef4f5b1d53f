format_version: 1
name: esc
modules:
  - id: 4294967299
    name: a
    plan: ../../../etc/passwd
    resolution_m: 1e-300
