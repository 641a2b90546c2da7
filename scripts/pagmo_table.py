#!/usr/bin/python3
"""The table of the pagmo algorithms on stage 2 (results/pagmo/README.md): per algorithm, on the paper's
gain box and on the wide box (poly7 reference), the median final f [IQR] over repetitions 0..N-1 (f is
the RMS tracking error in m of the best gains found, for runs that complete the cycle), the best f and
the median wall time per run. Read from the run files of one or more run stores (the pagmo suite and
the study share the instances, budget and campaign seed); an algorithm found in two stores is an error.
Quartiles: linear interpolation between order statistics (R-7, as `tunebench report`).

    scripts/pagmo_table.py STORE [STORE ...] [--repetitions N]   (default N = 10)
"""
import glob
import json
import os
import sys

import numpy as np

ORDER = ["de", "sade", "de1220", "cmaes", "xnes", "pso", "pso_gen", "bee_colony", "gwo", "sea", "sga",
         "simulated_annealing", "ihs", "compass_search", "gaco", "cstrs_self_adaptive"]


def main():
    args = sys.argv[1:]
    n = 10
    if "--repetitions" in args:
        k = args.index("--repetitions")
        n = int(args[k + 1])
        del args[k:k + 2]
    runs = {}  # (algorithm, box) -> {repetition: run}
    source = {}
    for store in args:
        for path in glob.glob(os.path.join(store, "runs", "*.json")):
            r = json.load(open(path))
            if not r["solver"].startswith("pagmo:algorithm=") or not r["problem"].startswith("servo.stage2:trajectory=poly7,"):
                continue
            if "objective=" in r["problem"] and "objective=rms" not in r["problem"] or "sensor." in r["problem"]:
                continue
            a = r["solver"].split(",")[0].split("=")[1]
            box = "wide" if "bounds=wide" in r["problem"] else "paper"
            if source.setdefault(a, store) != store:
                sys.exit(f"pagmo_table: {a} is in {source[a]} and in {store}")
            if r["repetition"] < n:
                runs.setdefault((a, box), {})[r["repetition"]] = r
    g = lambda v: f"{v:.4g}"
    print("| algorithm | paper box: median f [IQR] (m) | best | wall s | wide box: median f [IQR] (m) | best | wall s | runs |")
    print("|---|---|---|---|---|---|---|---|")
    for a in ORDER:
        cells = [f"`{a}`"]
        counts = []
        for box in ("paper", "wide"):
            rs = runs.get((a, box), {})
            counts.append(len(rs))
            if len(rs) < n:
                cells += [f"{len(rs)} of {n} runs", "", ""]
                continue
            f = np.array([r["f"] for r in rs.values()])
            q1, med, q3 = np.quantile(f, [0.25, 0.5, 0.75])
            wall = np.median([r["wall_seconds"] for r in rs.values()])
            cells += [f"{g(med)} [{g(q1)}, {g(q3)}]", g(f.min()), f"{wall:.1f}"]
        cells.append(" / ".join(str(c) for c in counts))
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
