#!/usr/bin/python3
"""Opens the files the tunebench commands wrote and checks their contents against independent
expectations (a definition recomputed here, or another output of the same run), not against constants
the program prints.

    check_outputs.py solve-save FILE          (a `solve --problem sphere:dim=N --save FILE` result)
    check_outputs.py simulate-csv CSV JSON    (`simulate --trajectory poly7 --csv CSV --json > JSON`)
    check_outputs.py paper DIR                (a `tunebench paper --out DIR` folder)
    check_outputs.py gains-file EXE GAINS OUT (`simulate --trajectory poly7 --gains-file GAINS > OUT`,
                                               against one `EXE simulate --gains ... --json` per line)

Exits 1 with every problem found.
"""
import csv
import json
import math
import re
import statistics
import sys

problems = []


def check(cond, what):
    if not cond:
        problems.append(what)


def close(a, b, rtol, what):
    check(abs(a - b) <= rtol * max(abs(b), 1e-300), f"{what}: {a!r} vs {b!r} (rtol {rtol:g})")


def solve_save(path):
    r = json.load(open(path))
    # sphere: f(x) = sum x_i^2, recomputed from the saved point.
    check(r["problem"].startswith("sphere"), f"{path}: not a sphere result ({r['problem']})")
    close(r["f"], sum(v * v for v in r["x"]), 1e-12, f"{path}: f against sum(x^2) of the saved x")
    check(r["status"] == "success" and r["feasible"], f"{path}: status {r['status']}, feasible {r['feasible']}")
    cols = r["trace_columns"]
    ie, ib = cols.index("evaluation"), cols.index("best_f")
    trace = r["trace"]
    check(len(trace) > 0, f"{path}: empty trace")
    evals = [t[ie] for t in trace]
    best = [t[ib] for t in trace]
    check(evals == sorted(evals) and len(set(evals)) == len(evals), f"{path}: trace evaluations not increasing")
    check(all(b2 < b1 for b1, b2 in zip(best, best[1:])), f"{path}: trace best_f not strictly decreasing")
    check(best[-1] == r["f"], f"{path}: last trace value {best[-1]} != f {r['f']}")
    check(evals[-1] <= r["evaluations"], f"{path}: trace beyond the evaluation count")


def poly7(t):
    """The poly7 reference of [10]: 0.1 -> 0.16 m in 0-2 s, hold, 0.16 -> 0.1 m in 4-6 s."""
    def s(tau):
        return 35 * tau**4 - 84 * tau**5 + 70 * tau**6 - 20 * tau**7
    if t <= 2.0:
        return 0.1 + 0.06 * s(max(t, 0.0) / 2.0)
    if t <= 4.0:
        return 0.16
    return 0.16 - 0.06 * s(min(t - 4.0, 2.0) / 2.0)


def simulate_csv(csv_path, json_path):
    rows = list(csv.DictReader(open(csv_path)))
    j = json.load(open(json_path))
    check(len(rows) == j["samples_done"], f"{csv_path}: {len(rows)} rows, the run simulated {j['samples_done']} samples")
    e = []
    for k, row in enumerate(rows):
        t, yd, y, ek = float(row["t_s"]), float(row["y_d_m"]), float(row["y_m"]), float(row["e_m"])
        close(t, k * 1e-3, 1e-12, f"{csv_path} row {k}: t") if k else check(t == 0.0, "first t is not 0")
        close(yd, poly7(t), 1e-12, f"{csv_path} row {k}: y_d against the poly7 definition")
        check(abs(ek - (y - yd)) <= 1e-15 + 1e-12 * abs(ek), f"{csv_path} row {k}: e != y - y_d")
        e.append(ek)
    # The metrics of the JSON output are those of the samples written to the CSV (17 digits each).
    close(j["rms_error_m"], math.sqrt(sum(v * v for v in e) / len(e)), 1e-12, "RMS of the CSV's e against rms_error_m")
    close(j["max_error_m"], max(abs(v) for v in e), 1e-15, "max |e| of the CSV against max_error_m")
    u = [float(row["u_V"]) for row in rows]
    close(j["rms_u_V"], math.sqrt(sum(v * v for v in u) / len(u)), 1e-12, "RMS of the CSV's u against rms_u_V")


NUM = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")


def cell_numbers(cell):
    return [float(v) for v in NUM.findall(cell)]


def median_range(values, digits):
    """What the tables print: median [min, max], each rounded to `digits` significant digits."""
    def r(v):
        return float(f"{v:.{digits - 1}e}")
    return [r(statistics.median(values)), r(min(values)), r(max(values))] if len(values) > 1 else [r(values[0])]


def paper(d):
    runs = list(csv.DictReader(open(f"{d}/runs.csv")))
    t2 = {row[0]: row for row in csv.reader(open(f"{d}/table2.csv"))}
    col = lambda name: [float(r[name]) for r in runs]  # noqa: E731
    # Table II is the median [min, max] of the per-seed data of runs.csv.
    for label, column, field in [("Maximum trajectory tracking error [m]", 1, "empirical_max_error_m"),
                                 ("Maximum trajectory tracking error [m]", 2, "optimized_max_error_m"),
                                 ("RMS tracking error (objective) [m]", 1, "empirical_rms_error_m"),
                                 ("RMS tracking error (objective) [m]", 2, "optimized_rms_error_m"),
                                 ("Maximum trajectory tracking error [m]", 3, "paper_gains_max_error_m")]:
        got = cell_numbers(t2[label][column])
        want = median_range(col(field), 5)
        for a, b in zip(got, want):
            close(a, b, 1e-4, f"table2 '{label}' column {column} against runs.csv {field}")
    # The reduction row: 100 (1 - optimized / empirical max error) per seed, recomputed here.
    red = [100 * (1 - float(r["optimized_max_error_m"]) / float(r["empirical_max_error_m"])) for r in runs]
    got = cell_numbers(t2["Reduction of the max error vs empirical [%]"][2])
    close(got[0], statistics.median(red), 0.05 / max(abs(statistics.median(red)), 1), "table2 reduction median")
    # Figure 4: the poly7 reference column is the poly7 definition; Figure 6: the representative seed's
    # errors give that seed's max error in runs.csv.
    fig4 = list(csv.DictReader(open(f"{d}/fig4_position_tracking.csv")))
    check(len(fig4) == 6001, f"fig4: {len(fig4)} rows, expected 6001")
    for row in fig4[::250]:
        close(float(row["poly7_y_d_m"]), poly7(float(row["t_s"])), 1e-9, f"fig4 poly7_y_d_m at t = {row['t_s']}")
    fig6 = list(csv.DictReader(open(f"{d}/fig6_position_error.csv")))
    emp = max(abs(float(r["e_empirical_m"])) for r in fig6)
    check(any(abs(emp - v) <= 1e-9 * v for v in col("empirical_max_error_m")),
          f"fig6: max |e_empirical| = {emp} is no seed's empirical_max_error_m in runs.csv")
    # Every seed's saved stage-2 result agrees with its runs.csv row.
    for r in runs:
        j = json.load(open(f"{d}/runs/stage2_seed{r['seed']}.json"))
        check(abs(j["x"][0] - float(r["Kp_1s"])) <= 1e-9 * abs(j["x"][0]), f"seed {r['seed']}: Kp in runs.csv and runs/")
        check(j["evaluations"] == int(r["stage2_evaluations"]), f"seed {r['seed']}: evaluations in runs.csv and runs/")


def gains_file(exe, gains_path, out_path):
    import subprocess
    sets = []
    for line in open(gains_path):
        line = line.split("#")[0].replace(",", " ").split()
        if line:
            sets.append(line)
    lines = [json.loads(l) for l in open(out_path) if l.strip()]
    check(len(lines) == len(sets) + 1, f"{out_path}: {len(lines)} lines for {len(sets)} gain sets (+1 summary)")
    summary = lines[-1].get("summary", {})
    check(summary.get("simulations") == len(sets), f"{out_path}: summary counts {summary.get('simulations')}")
    check(summary.get("sim_seconds_per_simulation", 0) > 0, f"{out_path}: no sim_seconds_per_simulation")
    failed = 0
    for g, batch in zip(sets, lines):
        one = json.loads(subprocess.run([exe, "simulate", "--trajectory", "poly7", "--gains", ",".join(g), "--json"],
                                        capture_output=True, text=True).stdout)
        failed += one["failed"]
        for key in ("max_error_m", "rms_error_m", "rms_u_V", "max_abs_u_V", "max_flow_chamber1_m3s",
                    "max_flow_chamber2_m3s", "failed", "diverged", "failure_reason", "failure_time_s",
                    "samples_done"):
            check(batch[key] == one[key], f"gains {g}: {key} batch {batch[key]!r} vs one by one {one[key]!r}")
        for key in ("runs", "substeps_per_period", "substeps_total", "unresolved"):
            check(batch["integration"][key] == one["integration"][key], f"gains {g}: integration.{key}")
    check(summary.get("failed") == failed, f"{out_path}: summary says {summary.get('failed')} failed, found {failed}")


def main():
    what = sys.argv[1]
    if what == "solve-save":
        solve_save(sys.argv[2])
    elif what == "simulate-csv":
        simulate_csv(sys.argv[2], sys.argv[3])
    elif what == "paper":
        paper(sys.argv[2])
    elif what == "gains-file":
        gains_file(sys.argv[2], sys.argv[3], sys.argv[4])
    else:
        print(f"unknown check '{what}'")
        return 2
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} problem(s)")
        return 1
    print(f"{what}: the outputs check out")
    return 0


if __name__ == "__main__":
    sys.exit(main())
