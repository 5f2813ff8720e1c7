"""Compares two warpgrasp databases row for row: the check that a refactor changed no output.

    python scripts/compare-databases.py OLD_DB NEW_DB [--ignore time_us ...]

Each database is an output folder or a part file. Rows are matched by their ids (category,
objects, grasp, method, variant, stage, sample); every other column must be equal (floats bit for
bit, lists item for item), except those ignored (by default time_us, which measures the
machine). Exit status 0 when equal, 1 with the differing columns otherwise.
"""

import argparse
import sys

import pandas as pd

IDS = ["category", "source_object", "source_grasp", "target_object", "method", "variant",
       "stage", "sample"]


def load(path, ignore):
    frame = pd.read_parquet(path).drop(columns=ignore)
    for column in frame.columns:
        if isinstance(frame[column].dtype, pd.CategoricalDtype):
            frame[column] = frame[column].astype(str)
    return frame.sort_values(IDS).reset_index(drop=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old")
    parser.add_argument("new")
    parser.add_argument("--ignore", nargs="*", default=["time_us"])
    args = parser.parse_args()
    old, new = load(args.old, args.ignore), load(args.new, args.ignore)
    if list(old.columns) != list(new.columns):
        print(f"columns differ:\n  {list(old.columns)}\n  {list(new.columns)}")
        return 1
    if len(old) != len(new):
        print(f"{len(old)} rows against {len(new)}")
        return 1
    differing = [(c, int((old[c].map(repr) != new[c].map(repr)).sum())) for c in old.columns]
    differing = [(c, n) for c, n in differing if n]
    if differing:
        print("differing columns (rows):", ", ".join(f"{c} ({n})" for c, n in differing))
        return 1
    print(f"{len(old)} rows, {len(old.columns)} columns: equal (ignoring {', '.join(args.ignore)})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
