format_version: 1
name: one
modules:
  - {id: 0, name: a, plan: modules/0/plan.png}
