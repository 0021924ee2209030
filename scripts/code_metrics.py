#!/usr/bin/env python3
"""Code-shape figures of the tree: the largest files of runner/, the longest
functions, and the study-kind names compared outside the kind registry.

Usage: scripts/code_metrics.py [--top N] [ROOT]

A function is counted from the line of its opening brace's declaration to its
closing brace: a definition starts at a line that ends in `{` after a `)`
(possibly `) const {`, `) override {`, ...) with the brace at the same nesting
depth as the enclosing namespace or class. Lambdas and nested blocks count as
part of their function. This is a reading aid, not a parser.
"""
import argparse
import os
import re
import sys

SOURCE_DIRS = ["src", "optim", "identify", "runner", "apps"]
KIND_NAMES = ["evaluate", "reproduce", "optimize", "sweep", "pareto", "identify"]
# Where a kind's name may be spelled: the kind's own file and the registry.
KIND_HOMES = re.compile(r"runner/(kinds/|study_kind\.cc)")
DEFINITION = re.compile(r"\)\s*(const)?\s*(override|final|noexcept)?\s*(->\s*[\w:<>]+)?\s*\{\s*$")


def source_files(root):
    for top in SOURCE_DIRS:
        for folder, _, files in os.walk(os.path.join(root, top)):
            for name in sorted(files):
                if name.endswith((".cc", ".h")):
                    yield os.path.join(folder, name)


def strip_strings(line):
    line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
    return line.split("//", 1)[0]


def functions(path):
    """(name, first line, length) of each function definition in a file."""
    with open(path, encoding="utf-8", errors="replace") as f:
        lines = f.readlines()
    found, depth, start, name, start_depth = [], 0, None, "", 0
    for number, raw in enumerate(lines, 1):
        line = strip_strings(raw)
        if start is None and DEFINITION.search(line) and not line.lstrip().startswith(
            ("if", "for", "while", "switch", "} else", "else", "catch", "do")
        ):
            head = line.split("(")[0].split()
            if head and "=" not in line.split("(")[0] and "[" not in line.split("(")[0]:
                start, name, start_depth = number, head[-1], depth
        depth += line.count("{") - line.count("}")
        if start is not None and depth <= start_depth:
            found.append((name, start, number - start + 1))
            start = None
    return found


def kind_comparisons(path, rel):
    if KIND_HOMES.search(rel):
        return []
    hits = []
    names = "|".join(KIND_NAMES)
    pattern = re.compile(r'(==|!=)\s*"(%s)"|"(%s)"\s*(==|!=)' % (names, names))
    with open(path, encoding="utf-8", errors="replace") as f:
        for number, line in enumerate(f, 1):
            if pattern.search(line.split("//", 1)[0]):
                hits.append((rel, number, line.strip()))
    return hits


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("root", nargs="?", default=".")
    parser.add_argument("--top", type=int, default=5)
    args = parser.parse_args()
    sizes, longest, comparisons = [], [], []
    for path in source_files(args.root):
        rel = os.path.relpath(path, args.root)
        with open(path, encoding="utf-8", errors="replace") as f:
            count = sum(1 for _ in f)
        if rel.startswith("runner/"):
            sizes.append((count, rel))
        longest += [(length, rel, name, line) for name, line, length in functions(path)]
        comparisons += kind_comparisons(path, rel)
    print("largest files in runner/:")
    for count, rel in sorted(sizes, reverse=True)[: args.top]:
        print("  %5d  %s" % (count, rel))
    print("longest functions:")
    for length, rel, name, line in sorted(longest, reverse=True)[: args.top]:
        print("  %5d  %s:%d %s" % (length, rel, line, name))
    print("study-kind names compared outside the registry: %d" % len(comparisons))
    for rel, number, text in comparisons:
        print("  %s:%d %s" % (rel, number, text))
    return 0


if __name__ == "__main__":
    sys.exit(main())
