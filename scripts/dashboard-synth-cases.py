#!/usr/bin/env python3
"""A large study folder for the dashboard's load-time figures (results/dashboard.md).

Copies a real, complete study folder SOURCE to TARGET and grows its case
database to N cases by appending the source's own rows again and again, in
order (schema, name sets, state and metadata untouched). Each copy's unit-box
point is shifted by copy x 1e-12 in its first coordinate, as the database's
unique index on the point needs; the metrics, objectives and constraints are
the source's, so the front is the source's front. Not real evaluations: a
database of the real shape and size, for timing reads, never for results.

Usage: scripts/dashboard-synth-cases.py SOURCE_FOLDER TARGET_FOLDER N
"""
import json
import shutil
import sqlite3
import struct
import sys


def shifted_point(point, shift):
    """The point with `shift` added to its first coordinate: a blob of little-endian doubles
    (schema 3, docs/recorder.md) or a JSON array (schema 2)."""
    if isinstance(point, bytes):
        coordinates = list(struct.unpack("<%dd" % (len(point) // 8), point))
        coordinates[0] += shift
        return struct.pack("<%dd" % len(coordinates), *coordinates)
    coordinates = json.loads(point)
    coordinates[0] += shift
    return json.dumps(coordinates)


def main():
    source, target, total = sys.argv[1], sys.argv[2], int(sys.argv[3])
    shutil.copytree(source, target)
    db = sqlite3.connect(target + "/cases.sqlite")
    columns = [r[1] for r in db.execute("PRAGMA table_info(cases)") if r[1] != "id"]
    rows = db.execute("SELECT %s FROM cases ORDER BY id" % ", ".join(columns)).fetchall()
    point = columns.index("point")
    have = len(rows)
    insert = "INSERT INTO cases (%s) VALUES (%s)" % (", ".join(columns), ", ".join("?" * len(columns)))
    copy = 0
    while have < total:
        copy += 1
        batch = []
        for row in rows[: total - have]:
            shifted = list(row)
            shifted[point] = shifted_point(row[point], copy * 1e-12)
            batch.append(shifted)
        db.executemany(insert, batch)
        db.commit()
        have += len(batch)
    db.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    db.close()
    print("%s: %d cases (%d copies of %d)" % (target, have, copy, len(rows)))


if __name__ == "__main__":
    main()
