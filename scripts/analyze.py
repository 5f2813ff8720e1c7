#!/usr/bin/env python3
"""Summarise a warpgrasp database (the output folder of `warpgrasp generate`) with pandas.

Prints, per category and method (warped, naive): transfers (source grasp x target), transfers
with a valid (collision-free, force-closure) selected grasp, of them those the functional judge
accepts (where the objects carry ground truth), the phase that produced the selected grasp, and
the candidates' FC rate; saves plots (PNG) of success per category and stage and of epsilon.

Usage: python3 scripts/analyze.py DB_FOLDER [--plots PLOT_FOLDER]
Needs pandas, pyarrow and matplotlib (scripts/setup.sh installs them into target/pyenv).
"""

import argparse
import sys
from pathlib import Path

import pandas as pd


def load(folder: Path) -> pd.DataFrame:
    """Reads every part file of the folder as one table (checkpoints in .units/ are skipped)."""
    df = pd.read_parquet(folder, engine="pyarrow")
    if df.empty:
        sys.exit(f"{folder}: no rows")
    return df


def transfer_table(df: pd.DataFrame) -> pd.DataFrame:
    """One row per (category, method): transfers, successes, success rate, winning stages."""
    keys = ["category", "source_object", "source_grasp", "target_object", "method"]
    units = df.groupby(keys, observed=True)
    per_unit = pd.DataFrame({
        "success": units.apply(lambda u: bool((u.selected & (u.status == "ok")).any()), include_groups=False),
        "functional": units.apply(
            lambda u: bool((u.selected & (u.status == "ok") & (u.functional == True)).any()),  # noqa: E712
            include_groups=False,
        ),
        "stage": units.apply(
            lambda u: u.loc[u.selected, "stage"].astype(str).iloc[0] if u.selected.any() else "none",
            include_groups=False,
        ),
    }).reset_index()
    table = per_unit.groupby(["category", "method"], observed=True).agg(
        transfers=("success", "size"), successes=("success", "sum"), functional=("functional", "sum")
    )
    table["success_rate"] = table.successes / table.transfers
    table["functional_rate"] = table.functional / table.transfers
    stages = per_unit[per_unit.success].pivot_table(
        index=["category", "method"], columns="stage", values="success", aggfunc="size", fill_value=0,
        observed=True,
    )
    candidates = df.groupby(["category", "method"], observed=True).agg(
        candidates=("status", "size"), fc_rate=("fc", "mean")
    )
    return table.join(stages, how="left").join(candidates).fillna(0)


def plots(df: pd.DataFrame, table: pd.DataFrame, out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    written = []
    stage_columns = [c for c in ("feasibility", "sampling", "realignment") if c in table.columns]
    fig, ax = plt.subplots(figsize=(7, 4))
    if stage_columns:
        table[stage_columns].plot.bar(stacked=True, ax=ax)
    ax.set_ylabel("transfers with a valid selected grasp")
    ax.set_title("Success per category and method, by the stage that produced the grasp")
    fig.tight_layout()
    path = out / "success_by_stage.png"
    fig.savefig(path, dpi=100)
    written.append(path)
    plt.close(fig)
    if table.functional.sum() > 0:
        fig, ax = plt.subplots(figsize=(7, 4))
        table.functional_rate.unstack("method").plot.bar(ax=ax)
        ax.set_ylabel("stable and functional transfers (share)")
        ax.set_ylim(0, 1)
        ax.set_title("Functional success per category: warped contacts vs the naive method")
        fig.tight_layout()
        path = out / "functional_by_category.png"
        fig.savefig(path, dpi=100)
        written.append(path)
        plt.close(fig)
    fig, ax = plt.subplots(figsize=(7, 4))
    for method, group in df[df.status == "ok"].groupby("method", observed=True):
        group.epsilon.dropna().plot.hist(bins=30, alpha=0.5, ax=ax, label=str(method))
    ax.set_xlabel("epsilon (valid candidates)")
    ax.legend()
    fig.tight_layout()
    path = out / "epsilon.png"
    fig.savefig(path, dpi=100)
    written.append(path)
    plt.close(fig)
    return written


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("db", type=Path)
    parser.add_argument("--plots", type=Path, default=None)
    args = parser.parse_args()
    df = load(args.db)
    table = transfer_table(df)
    pd.set_option("display.width", 160)
    print(f"{len(df)} candidates in {args.db}")
    print(table.to_string(float_format=lambda v: f"{v:.3f}"))
    if args.plots is not None:
        for path in plots(df, table, args.plots):
            print(f"wrote {path}")


if __name__ == "__main__":
    main()
