#!/usr/bin/env python3
"""check_depends.py BINARY DEPENDS: the libraries ldd shows BINARY loading, against a package's
Depends field. Each library the binary names itself (NEEDED) must come from a package Depends
names; each one it loads through those must come from a package that Depends brings along (the
closure over this machine's installed packages' Depends and Pre-Depends, what apt would install).
Prints one ok/FAIL line per library; exits 1 on any FAIL."""
import os
import re
import subprocess
import sys


def names(field):
    """The package names of a Depends field, alternatives included, versions and arch dropped."""
    out = set()
    for part in re.split(r"[,|]", field):
        part = re.sub(r"\(.*?\)", "", part).strip().split(":")[0]
        if part:
            out.add(part)
    return out


def run(*cmd):
    return subprocess.run(cmd, capture_output=True, text=True, check=False).stdout


def main(binary, depends):
    direct = names(depends)
    installed = {}
    for line in run("dpkg-query", "-W", "-f=${Package}\t${Depends}, ${Pre-Depends}, ${Provides}\n").splitlines():
        pkg, _, deps = line.partition("\t")
        installed[pkg] = names(deps)
    closure, queue = set(), list(direct)
    while queue:
        p = queue.pop()
        if p in closure:
            continue
        closure.add(p)
        queue.extend(installed.get(p, ()))
    needed = set(re.findall(r"Shared library: \[(.*?)\]", run("readelf", "-d", binary)))
    ldd = run("ldd", binary)
    fails = 0
    name = os.path.basename(binary)
    if "not found" in ldd:
        print(f"FAIL - {name}: ldd finds not every library:\n{ldd}")
        fails += 1
    libs = re.findall(r"^\s*(\S+) => (/\S+) \(", ldd, re.M)
    if not libs:
        print(f"FAIL - {name}: ldd lists no library")
        return 1
    # usrmerge: dpkg knows a file under whichever of /lib and /usr/lib its package used. One
    # dpkg-query for all (each call reads the whole file list).
    candidates = {}
    for lib, path in libs:
        real = os.path.realpath(path)
        candidates[lib] = [path, real, "/usr" + path, "/usr" + real, path.removeprefix("/usr"),
                           real.removeprefix("/usr")]
    owners = {}
    every = sorted({c for cs in candidates.values() for c in cs})
    for line in run("dpkg-query", "-S", *every).splitlines():
        pkgs, _, path = line.partition(": ")
        owners[path.strip()] = pkgs.split(",")[0].split(":")[0].strip()
    owner = {}
    for lib, cs in candidates.items():
        for c in cs:
            if c in owners:
                owner[lib] = owners[c]
                break
    for lib, path in libs:
        pkg = owner.get(lib)
        if pkg is None:
            print(f"FAIL - {name}: no package owns {path}")
            fails += 1
        elif lib in needed:
            ok = pkg in direct
            print(f"{'ok  ' if ok else 'FAIL'} - {name}: {lib} (needed) is in {pkg}, "
                  f"which Depends {'names' if ok else 'does not name'}")
            fails += not ok
        else:
            ok = pkg in closure
            print(f"{'ok  ' if ok else 'FAIL'} - {name}: {lib} (indirect) is in {pkg}, "
                  f"which Depends {'brings' if ok else 'does not bring'}")
            fails += not ok
    missing = needed - {lib for lib, _ in libs}
    for lib in sorted(missing):
        print(f"FAIL - {name}: NEEDED {lib} is not in ldd's list")
        fails += 1
    return 1 if fails else 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: check_depends.py BINARY DEPENDS")
    sys.exit(main(sys.argv[1], sys.argv[2]))
