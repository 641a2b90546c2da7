#!/usr/bin/python3
"""Compares a freshly generated results folder with the committed one, cell by cell.

    compare_tables.py NEW_DIR COMMITTED_DIR --rtol R [--readme README.md]

For each of table1.csv and table2.csv: same rows and columns; text cells equal; every number in a
cell (cells read "median [min, max]") within the relative tolerance R of the committed number. With
--readme, the README must show the committed Table II (results/paper/table2.md) verbatim, so that a
change that moves the numbers cannot leave the README stale. Exits 1 naming every difference.
"""
import argparse
import csv
import re
import sys

NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")


def read(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def compare_cell(new, old, rtol):
    new_nums, old_nums = NUMBER.findall(new), NUMBER.findall(old)
    if NUMBER.sub("#", new) != NUMBER.sub("#", old) or len(new_nums) != len(old_nums):
        return f"'{new}' != '{old}'"
    for a, b in zip(new_nums, old_nums):
        x, y = float(a), float(b)
        if abs(x - y) > rtol * max(abs(y), 1e-300):
            return f"{a} vs committed {b} (relative difference {abs(x - y) / abs(y):.2e} > {rtol:g})"
    return None


def main():
    p = argparse.ArgumentParser()
    p.add_argument("new_dir")
    p.add_argument("committed_dir")
    p.add_argument("--rtol", type=float, required=True)
    p.add_argument("--readme")
    a = p.parse_args()
    problems = []
    for name in ("table1.csv", "table2.csv"):
        new, old = read(f"{a.new_dir}/{name}"), read(f"{a.committed_dir}/{name}")
        if len(new) != len(old):
            problems.append(f"{name}: {len(new)} rows, committed {len(old)}")
            continue
        for i, (rn, ro) in enumerate(zip(new, old)):
            if len(rn) != len(ro):
                problems.append(f"{name} row {i}: {len(rn)} columns, committed {len(ro)}")
                continue
            for j, (cn, co) in enumerate(zip(rn, ro)):
                why = compare_cell(cn, co, a.rtol)
                if why:
                    problems.append(f"{name} row {i} ('{ro[0]}') column {j} ('{old[0][j]}'): {why}")
    if a.readme:
        readme = open(a.readme).read()
        table = [l for l in open(f"{a.committed_dir}/table2.md").read().splitlines() if l.startswith("|")]
        missing = [l for l in table if l not in readme]
        if missing:
            problems.append(f"{a.readme} does not show the committed Table II; first missing row: {missing[0]}")
    for line in problems:
        print(line)
    if problems:
        print(f"{len(problems)} difference(s) from {a.committed_dir}")
        return 1
    print(f"{a.new_dir} reproduces {a.committed_dir} within {a.rtol:g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
