#!/usr/bin/env python3
"""Lines per room of the tree, and the public headers, as a markdown table.

Usage: scripts/code-shape.py [ROOT]

A room is a library folder: each src/<library>, optim/, identify/, each room of
runner/ (runner/<room>/, each runner/kinds/<kind>/, runner/report/svg/), apps/,
python/ and mpi/. Its lines are those of its .cc files and its internal headers
beside them, plus its public headers in include/railopt/<room>/. Needs only the
Python standard library.
"""
import os
import sys


def room_of(rel):
    parts = rel.split("/")
    if parts[0] == "include":
        parts = parts[2:]
        if parts[0] != "runner":
            parts = ["src"] + parts if parts[0] not in ("optim", "identify") else parts
    if parts[0] == "src":
        return "/".join(parts[:2])
    if parts[0] == "runner":
        if parts[1] == "kinds" and len(parts) > 3:
            return "/".join(parts[:3])
        if parts[1:3] == ["report", "svg"] and len(parts) > 3:
            return "runner/report/svg"
        return "/".join(parts[:2]) if len(parts) > 2 else "runner"
    return parts[0]


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "."
    lines, files = {}, {}
    for top in ["src", "optim", "identify", "runner", "apps", "python", "mpi", "include"]:
        for folder, _, names in os.walk(os.path.join(root, top)):
            for name in names:
                if not name.endswith((".cc", ".h")):
                    continue
                rel = os.path.relpath(os.path.join(folder, name), root)
                room = room_of(rel)
                with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
                    count = sum(1 for _ in f)
                lines[room] = lines.get(room, 0) + count
                files[room] = files.get(room, 0) + 1
    print("| room | files | lines |")
    print("|---|---:|---:|")
    for room in sorted(lines):
        print("| `%s/` | %d | %d |" % (room, files[room], lines[room]))
    runner = sum(v for k, v in lines.items() if k.startswith("runner"))
    print("| **runner/ in all** | %d | %d |" % (
        sum(v for k, v in files.items() if k.startswith("runner")), runner))
    public = sum(1 for folder, _, names in os.walk(os.path.join(root, "include"))
                 for name in names if name.endswith(".h"))
    print("\npublic headers in include/: %d" % public)
    return 0


if __name__ == "__main__":
    sys.exit(main())
