"""The one-page summary of a night of scripts/nightly.sh, and the history over the nights kept.

    python scripts/nightly-summary.py OUT NIGHT [PREVIOUS]

Reads OUT/NIGHT/{generate.json,eval.json,diff.json} (PREVIOUS: the name of the night diffed
against, empty or absent on the first night) and every other night folder of OUT; writes
OUT/NIGHT/summary.md, OUT/throughput.jsonl (one line per night) and OUT/rates.png (success and
hold rates of the selected grasps per category and method, over the nights).
"""

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def lines(path):
    if not path.is_file():
        return []
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def throughput(night):
    """The night's generate summaries (one per shard) as one line, or None."""
    runs = lines(night / "generate.json")
    if not runs:
        return None
    candidates = sum(r["candidates"] for r in runs)
    # Rows the early stop skipped are not computed candidates, nor are the rows of units a
    # resumed run took from checkpoints (older summaries count neither: derived from the rows).
    computed = sum(r.get("computed", r["candidates"] - r.get("skipped", 0)) for r in runs)
    wall = sum(r["wall_s"] for r in runs)
    core_s = sum(r["wall_s"] * r["threads"] for r in runs)
    # The units the runs computed (a resumed run's checkpointed ones were computed before).
    units = sum(r["units"] - r.get("resumed", 0) for r in runs)
    memory = [r["peak_rss_mib"] for r in runs if r.get("peak_rss_mib") is not None]
    return {
        "night": night.name,
        "candidates": candidates,
        "computed": computed,
        "valid": sum(r["valid"] for r in runs),
        "failed_units": sum(r["failed"] for r in runs),
        "wall_s": wall,
        # Shards run one after another take the sum of their wall times; as a job array with
        # a node per shard, about the longest.
        "shards": len(runs),
        "longest_shard_s": max(r["wall_s"] for r in runs),
        "threads": max(r["threads"] for r in runs),
        "candidates_per_s": candidates / wall if wall > 0 else None,
        "computed_per_core_s": computed / core_s if core_s > 0 else None,
        "core_s_per_transfer": core_s / units if units > 0 else None,
        "peak_rss_mib": max(memory) if memory else None,
    }


def groups(diff):
    """The groups of one category and method."""
    return [g for g in diff["groups"] if g["category"] is not None and g["method"] is not None]


def value(label):
    """A label of a selected grasp as `diff` prints it."""
    return {True: "true", False: "false", None: "none"}[label]


def percent(rate):
    return "-" if rate is None else f"{100 * rate:.1f} %"


def side(pair, show=str):
    old, new = show(pair["old"]), show(pair["new"])
    return old if old == new else f"{old} -> {new}"


def plot(nights, path):
    """Success and hold rates (NEW side of each night's diff) per category and method: one
    colour per category, solid with warps, dashed naive."""
    series = {}
    for name, diff in nights:
        for g in groups(diff):
            key = (g["category"], g["method"])
            series.setdefault(key, {"success": {}, "hold": {}})
            series[key]["success"][name] = g["success_rate"]["new"]
            series[key]["hold"][name] = g["hold_rate"]["new"]
    names = [name for name, _ in nights]
    categories = sorted({category for category, _ in series})
    colours = {c: plt.get_cmap("tab10")(i % 10) for i, c in enumerate(categories)}
    figure, axes = plt.subplots(1, 2, figsize=(12, 4), sharey=True)
    for axis, measure in zip(axes, ["success", "hold"]):
        for (category, method), values in sorted(series.items()):
            xs = [i for i, n in enumerate(names) if values[measure].get(n) is not None]
            ys = [100 * values[measure][names[i]] for i in xs]
            if xs:
                style = "--" if method == "naive" else "-"
                axis.plot(xs, ys, style, marker="o", color=colours[category],
                          label=f"{category} ({method})")
        axis.set_title(f"{measure} rate of the selected grasps")
        axis.set_xticks(range(len(names)), names, rotation=30, ha="right", fontsize=7)
        axis.set_ylim(-5, 105)
        axis.set_ylabel("% of transfers")
    axes[1].legend(fontsize=7, loc="center left", bbox_to_anchor=(1.02, 0.5))
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)


def main():
    out, night = Path(sys.argv[1]), sys.argv[2]
    previous = sys.argv[3] if len(sys.argv) > 3 and sys.argv[3] else None
    here = out / night
    folders = sorted(p for p in out.iterdir() if p.is_dir() and (p / "diff.json").is_file())
    history = [t for t in (throughput(p) for p in folders) if t is not None]
    (out / "throughput.jsonl").write_text("".join(json.dumps(t) + "\n" for t in history))
    nights = [(p.name, json.loads((p / "diff.json").read_text())) for p in folders]
    plot(nights, out / "rates.png")

    diff = json.loads((here / "diff.json").read_text())
    evaluation = json.loads((here / "eval.json").read_text()) if (here / "eval.json").is_file() else None
    run = throughput(here)
    page = [f"# Nightly database {night}", ""]
    if previous:
        page.append(f"Previous night: {previous} (the diff below is {previous} -> {night}).")
    else:
        page.append("Previous night: none (first night: the diff is the database against itself).")
    page.append("")
    if run:
        rate, per_core = run["candidates_per_s"], run["computed_per_core_s"]
        memory = "" if run["peak_rss_mib"] is None else f", peak RSS {run['peak_rss_mib']:.0f} MiB"
        page.append(
            f"Generated {run['candidates']} candidates ({run['valid']} valid, "
            f"{run['failed_units']} failed units) in {run['wall_s']:.1f} s on {run['threads']} "
            f"threads: {rate:.1f} candidates/s, {per_core:.1f} computed per core, "
            f"{run['core_s_per_transfer']:.2f} core-s per transfer{memory}." if rate else "Generated nothing.")
        if run["shards"] > 1:
            page.append(
                f"{run['shards']} shards, {run['wall_s']:.1f} s in all, the longest "
                f"{run['longest_shard_s']:.1f} s (one after another they take the sum; as a job "
                f"array with a node per shard, about the longest).")
    if evaluation:
        page.append(
            f"Evaluation: {evaluation['warped_functional']}/{evaluation['transfers']} functional "
            f"with warps, {evaluation['naive_functional']}/{evaluation['transfers']} naive "
            f"([report](eval/report.md)).")
    page += ["", "![Success and hold rates per category over the nights](../rates.png)", ""]
    page += [
        "| category | method | transfers | valid | selected changed | functional | success | hold | time per candidate |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for g in diff["groups"]:
        functional = next(l for l in g["labels"] if l["label"] == "functional")
        time_ratio = "-" if g["time_ratio"] is None else f"x{g['time_ratio']:.2f}"
        page.append(
            f"| {g['category'] or '(all)'} | {g['method'] or '(both)'} | {side(g['transfers'])} "
            f"| {side(g['valid'])} | {g['changed']} | {side(functional['selected'])} "
            f"(-{functional['lost']} +{functional['gained']}) | {side(g['success_rate'], percent)} "
            f"| {side(g['hold_rate'], percent)} | {time_ratio} |")
    flips = [f for g in groups(diff) for l in g["labels"] for f in l["flips"]]
    page += ["", f"Label flips of the selected grasps: {len(flips)}.", ""]
    for f in flips:
        k = f["key"]
        page.append(
            f"- {f['label']}: {k['category']}/{k['source_object']}/{k['source_grasp']} -> "
            f"{k['target_object']} ({k['method']}): {value(f['old'])} -> {value(f['new'])}")
    for which in ["old", "new"]:
        only = diff["only"][which]
        if only["transfers"]:
            page.append("")
            page.append(
                f"Only in the {'previous' if which == 'old' else 'new'} night: "
                f"{len(only['objects'])} objects ({', '.join(only['objects'])}), "
                f"{len(only['grasps'])} grasps, {len(only['transfers'])} transfers.")
    if diff.get("fail_on"):
        page += ["", "Thresholds:", ""]
        for check in diff["fail_on"]:
            verdict = "**exceeded**" if check["exceeded"] else "ok"
            page.append(f"- `{check['threshold']}`: {check['value']}, {verdict}")
    page.append("")
    (here / "summary.md").write_text("\n".join(page))


if __name__ == "__main__":
    main()
