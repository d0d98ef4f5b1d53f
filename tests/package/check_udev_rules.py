#!/usr/bin/env python3
"""check_udev_rules.py FILE...: a syntax check of udev rules files, for systems whose udevadm
has no `verify` (it came with systemd 253; Debian 12 has 252). It follows udev(7): a rule is
comma-separated KEY[{attr}] OP "value" pairs; match keys take == and !=, assignment keys =, +=,
-= and :=; keys with an attribute need one; MODE is octal; every rule matches something and does
something. Prints each problem as FILE:LINE: message and exits 1 if there is any."""
import re
import sys

MATCH = {"ACTION", "DEVPATH", "KERNEL", "KERNELS", "NAME", "SYMLINK", "SUBSYSTEM", "SUBSYSTEMS",
         "DRIVER", "DRIVERS", "ATTR", "ATTRS", "SYSCTL", "ENV", "CONST", "TAG", "TAGS", "TEST",
         "PROGRAM", "RESULT"}
ASSIGN = {"NAME", "SYMLINK", "OWNER", "GROUP", "MODE", "SECLABEL", "ATTR", "SYSCTL", "ENV",
          "TAG", "RUN", "LABEL", "GOTO", "IMPORT", "OPTIONS"}
NEEDS_ATTR = {"ATTR", "ATTRS", "SYSCTL", "ENV", "CONST", "SECLABEL", "IMPORT"}
PAIR = re.compile(r'\s*(?P<key>[A-Z_]+)(?:\{(?P<attr>[^}]*)\})?\s*(?P<op>==|!=|\+=|-=|:=|=)\s*'
                  r'"(?P<value>(?:[^"\\]|\\.)*)"\s*(?P<sep>,|$)')


def check_rule(text):
    problems, pos, matches, assigns = [], 0, 0, 0
    while pos < len(text):
        m = PAIR.match(text, pos)
        if not m:
            return problems + [f"cannot parse at column {pos + 1}: {text[pos:pos + 30]!r}"]
        key, attr, op, value = m["key"], m["attr"], m["op"], m["value"]
        if key not in MATCH | ASSIGN:
            problems.append(f"unknown key {key}")
        elif op in ("==", "!="):
            if key not in MATCH:
                problems.append(f"{key} cannot be matched (it is an assignment)")
            matches += 1
        else:
            if key not in ASSIGN:
                problems.append(f"{key} cannot be assigned (it is a match)")
            assigns += 1
        if key in NEEDS_ATTR and not attr:
            problems.append(f"{key} needs an attribute: {key}{{name}}")
        if key == "MODE" and op != "==" and not re.fullmatch(r"0?[0-7]{3,4}", value):
            problems.append(f'MODE="{value}" is not an octal mode')
        pos = m.end()
        if m["sep"] == "," and pos >= len(text):
            problems.append("a comma ends the rule")
    if not matches:
        problems.append("the rule matches nothing")
    if not assigns:
        problems.append("the rule assigns nothing")
    return problems


def main(paths):
    bad = 0
    for path in paths:
        with open(path, encoding="utf-8") as f:
            lines = f.read().split("\n")
        rules = 0
        i = 0
        while i < len(lines):
            start, text = i + 1, lines[i]
            while text.endswith("\\") and i + 1 < len(lines):  # continuation lines
                i += 1
                text = text[:-1] + lines[i]
            i += 1
            if not text.strip() or text.lstrip().startswith("#"):
                continue
            rules += 1
            for p in check_rule(text.strip()):
                print(f"{path}:{start}: {p}")
                bad += 1
        if rules == 0:
            print(f"{path}: no rules")
            bad += 1
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
