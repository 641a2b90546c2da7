#!/usr/bin/python3
"""Draw the figures of `tunebench report --plots` from the CSVs tunebench wrote (docs/report.md,
"Figures"). Every number drawn comes from those files; this script computes no statistics.

    /usr/bin/python3 scripts/plot_report.py PLOTS_DIR STOPPING_CSV

Reads, from PLOTS_DIR (written by `tunebench report` into OUT/plots):
  problems.csv       problem_index, problem, targets
  convergence.csv    problem_index, problem, solver, axis (evaluations | evaluation_equivalents), x,
                     runs, median, q1, q3 (best f over the runs)
  ecdf.csv           problem_index, problem, solver, evaluations, fraction, run_target_pairs
  boxes.csv          problem_index, problem, solver, n, q1, median, q3, whisker_low, whisker_high
  final_values.csv   problem_index, problem, solver, repetition, f, outlier
and STOPPING_CSV (OUT/stopping.csv: saved_mean, penalty_median per solver x criterion x threshold x
target). Writes, per problem index I, PLOTS_DIR/convergence_pI, ecdf_pI, final_pI and (when the store
has shadow data for the problem) stopping_pI, each as .png (150 dpi) and .svg. Solvers differ by line
style and marker as well as by grey level, so the figures read in grey scale.

Exit status 0, or 1 if a CSV is missing or malformed (named on stderr).
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# The same data give the same SVG bytes: fixed element ids, no creation date (regenerated reports do not
# differ from committed ones by noise).
matplotlib.rcParams["svg.hashsalt"] = "tunebench"

LINES = ["-", "--", "-.", ":", (0, (5, 1, 1, 1, 1, 1)), (0, (1, 2)), (0, (8, 2)), (0, (3, 1, 3, 3))]
MARKERS = ["o", "s", "^", "D", "v", "x", "+", "*", "P", "h"]
GREYS = ["0.0", "0.35", "0.55", "0.2", "0.45", "0.65", "0.1", "0.3"]


def style(i):
    return dict(linestyle=LINES[i % len(LINES)], marker=MARKERS[i % len(MARKERS)],
                color=GREYS[i % len(GREYS)], markersize=4, markevery=0.1, linewidth=1.2)


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def short(spec, limit=48):
    return spec if len(spec) <= limit else spec[:limit - 3] + "..."


def labels(specs, limit=48):
    """Shortened specs; where two shorten to the same text, each gets its position [k] in the list."""
    out = [short(s, limit) for s in specs]
    return [t + " [%d]" % (k + 1) if out.count(t) > 1 else t for k, t in enumerate(out)]


def num(text):
    return float(text) if text not in ("", "inf") else math.inf


def save(fig, stem):
    fig.tight_layout()
    fig.savefig(stem + ".png", dpi=150)
    fig.savefig(stem + ".svg", metadata={"Date": None})
    plt.close(fig)


def solvers_of(rows):
    out = []
    for r in rows:
        if r["solver"] not in out:
            out.append(r["solver"])
    return out


def log_ok(values):
    return all(v > 0 for v in values) and values


def value_scale(ax, values):
    """Log scale for positive values; symmetric log (linear below the smallest positive value) when
    some are zero or negative but the positive ones span more than two decades; else linear."""
    values = [v for v in values if math.isfinite(v)]
    if log_ok(values):
        ax.set_yscale("log")
        return
    positive = [v for v in values if v > 0]
    if positive and max(abs(v) for v in values) / min(positive) > 100:
        ax.set_yscale("symlog", linthresh=min(positive))
        if min(values) >= 0:
            ax.set_ylim(bottom=0)


def convergence(rows, problem, stem):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, axis, label in ((axes[0], "evaluations", "objective evaluations"),
                            (axes[1], "evaluation_equivalents", "evaluation equivalents")):
        part = [r for r in rows if r["axis"] == axis]
        ys = []
        names = solvers_of(part)
        for i, (s, lab) in enumerate(zip(names, labels(names))):
            rs = [r for r in part if r["solver"] == s]
            x = [num(r["x"]) for r in rs]
            med, q1, q3 = ([num(r[k]) for r in rs] for k in ("median", "q1", "q3"))
            ax.plot(x, med, label=lab, **style(i))
            ax.fill_between(x, q1, q3, color=GREYS[i % len(GREYS)], alpha=0.18, linewidth=0)
            ys += q1 + q3
        ax.set_xscale("log")
        value_scale(ax, ys)
        ax.set_xlabel(label)
        ax.set_ylabel("best f (median, IQR band)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("Convergence on " + short(problem, 80), fontsize=10)
    save(fig, stem)


def ecdf(rows, problem, targets, stem):
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    names = solvers_of(rows)
    for i, (s, lab) in enumerate(zip(names, labels(names))):
        rs = [r for r in rows if r["solver"] == s]
        x = [1.0] + [num(r["evaluations"]) for r in rs]
        y = [0.0] + [num(r["fraction"]) for r in rs]
        ax.step(x, y, where="post", label=lab, **style(i))
    ax.set_xscale("log")
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel("objective evaluations")
    ax.set_ylabel("fraction of (run, target) pairs reached")
    ax.set_title("Runtime ECDF on " + short(problem, 60) + "\ntargets: " + targets.replace(";", ", "), fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    save(fig, stem)


def boxes(box_rows, value_rows, problem, stem):
    stats = []
    for r, lab in zip(box_rows, labels([r["solver"] for r in box_rows], 30)):
        fliers = [num(v["f"]) for v in value_rows if v["solver"] == r["solver"] and v["outlier"] == "true"]
        stats.append(dict(label=lab + "\n(n=" + r["n"] + ")", q1=num(r["q1"]), med=num(r["median"]),
                          q3=num(r["q3"]), whislo=num(r["whisker_low"]), whishi=num(r["whisker_high"]), fliers=fliers))
    fig, ax = plt.subplots(figsize=(max(5.0, 1.4 * len(stats) + 2), 4.2))
    ax.bxp(stats, showfliers=True, medianprops=dict(color="black", linewidth=1.6),
           boxprops=dict(color="black"), flierprops=dict(marker="o", markerfacecolor="0.6", markersize=4))
    vals = [v for s in stats for v in (s["whislo"], s["whishi"])] + [f for s in stats for f in s["fliers"]]
    value_scale(ax, vals)
    ax.set_ylabel("final f of the feasible runs")
    ax.set_title("Final values on " + short(problem, 70), fontsize=9)
    ax.tick_params(axis="x", labelsize=7)
    ax.grid(True, axis="y", alpha=0.3)
    save(fig, stem)


def stopping(rows, problem, stem):
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    groups = []
    for r in rows:
        key = (r["solver"], r["criterion"])
        if key not in groups:
            groups.append(key)
    ys = []
    distinct = list(dict.fromkeys(s for s, _ in groups))
    name_of = dict(zip(distinct, labels(distinct, 30)))
    for i, (s, c) in enumerate(groups):
        lab = name_of[s]
        rs = [r for r in rows if r["solver"] == s and r["criterion"] == c and r["penalty_median"] != ""]
        x = [num(r["saved_mean"]) for r in rs]
        y = [num(r["penalty_median"]) for r in rs]
        st = style(i)
        st["markevery"] = 1
        ax.plot(x, y, label=lab + " / " + c, **st)
        for r, xv, yv in zip(rs, x, y):
            ax.annotate("%g" % float(r["threshold"]), (xv, yv), fontsize=6, textcoords="offset points", xytext=(3, 3))
        ys += y
    value_scale(ax, ys)
    ax.set_xlabel("evaluations saved, mean of 1 - E_stop / E_budget")
    ax.set_ylabel("error penalty f(stop) - f(budget), median")
    ax.set_title("Stopping trade-off on " + short(problem, 60) + " (labels: thresholds)", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    save(fig, stem)


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 1
    d, stopping_csv = sys.argv[1], sys.argv[2]
    try:
        problems = read(os.path.join(d, "problems.csv"))
        conv = read(os.path.join(d, "convergence.csv"))
        ec = read(os.path.join(d, "ecdf.csv"))
        bx = read(os.path.join(d, "boxes.csv"))
        fv = read(os.path.join(d, "final_values.csv"))
        st = read(stopping_csv)
    except (OSError, csv.Error) as e:
        print("plot_report.py: " + str(e), file=sys.stderr)
        return 1
    for p in problems:
        i, spec = p["problem_index"], p["problem"]
        rows = [r for r in conv if r["problem_index"] == i]
        if rows:
            convergence(rows, spec, os.path.join(d, "convergence_p" + i))
        rows = [r for r in ec if r["problem_index"] == i]
        if rows:
            ecdf(rows, spec, p["targets"], os.path.join(d, "ecdf_p" + i))
        rows = [r for r in bx if r["problem_index"] == i]
        if rows:
            boxes(rows, [r for r in fv if r["problem_index"] == i], spec, os.path.join(d, "final_p" + i))
        # The stopping study at the problem's hardest target (its last), as in stopping.md.
        targets = [t for t in p["targets"].split(";") if t]
        rows = [r for r in st if r["problem"] == spec and (not targets or r["target"] == targets[-1])]
        if rows:
            stopping(rows, spec, os.path.join(d, "stopping_p" + i))
    return 0


if __name__ == "__main__":
    sys.exit(main())
