#!/usr/bin/python3
"""A compact Markdown table of a `tunebench report` folder, for a README: per problem and solver, the
runs with a feasible end, median final f [IQR], the success rate and ERT (in evaluation equivalents, the
budget's unit) at one target of the report's ladder, median evaluation equivalents, the median
evaluations to the CV stop (the stopping study's e_stop_median of the criterion cv at one threshold, with
how many runs it fired in; population solvers only) and the rank-sum test against the baseline. Numbers are copied from the report's CSV files
(the table computes nothing but formatting; --findings compares them); solver labels are the suite
file's spellings, matched to the canonical specs by their order in the manifest.

    scripts/headline_table.py RUN_STORE REPORT_DIR [--target-index I] [--cv-threshold T] [--findings]

--target-index: which target of each problem's ladder (0 = the easiest; default 2, i.e. 1.01 f* for the
default ladder f* (1 + 10^k), k = 0..-4). "no test": the baseline did not run on the problem, or one side
has no feasible run.
The last column, on problems scored on held-out plants (heldout=true, or a robust objective): the median over
the feasible runs of heldout_mean_rms_error_m, the mean RMS error of the run's answer over the held-out set of
plant variations (docs/stage2.md), so the robust instance's row can be compared with the nominal one's.
--cv-threshold: the CV stop's threshold (default 1e-4, the paper preset's cv_tol, docs/firefly.md).
"n/a" in that column: the solver logs no generations (not a population method).
--findings: instead of the table, two sentences made from the same success counts (the README's "what
the study shows": every number and every comparison word in them is computed, none is typed in):
  1. per problem, the population method with the highest success rate against the gradient solver
     with the highest: on how many problems the first rate is higher, the same or lower, with the
     counts (tied solvers: both named, or their number when more than two tie);
  2. Firefly (each of its configurations) against the solver with the highest success rate, each
     summed over the problems it ran on (a rate: the robust problem runs fewer solvers);
  and, when the report holds a robust problem (objective=mean or worst) and its nominal counterpart (the
  same options without objective/tuning_*, with heldout=true), a third: for how many of the solvers that
  ran both the robust answers' median held-out mean RMS error is lower or higher than the nominal
  answers', with the range of the solvers' medians of diverged held-out plants on each.
  Under them, the report's stopping verdict (stopping_verdict.csv: for the CV stop at 1e-2, 1e-3 and
  1e-4, whether it saves evaluations without losing accuracy, and on which pairs it loses), with the
  suite file's spellings.
  Families, from the solver's name (after restarts:solver=, when restarted): population methods are
  firefly, pagmo and NLopt's GN_ISRES, GN_ESCH and GN_CRS2_LM; gradient solvers are ipopt, ceres and
  NLopt's LD_ and GD_ algorithms; the others (COBYLA, DIRECT, ...) are in neither. Exits 1 when a
  sentence has nothing to say (no problem where both families ran, no Firefly, a target index past
  the ladders).
"""
import csv
import json
import os
import re
import sys
import tomllib

HELDOUT_MEAN = "metric.heldout_mean_rms_error_m_median"  # the report's column the held-out figures come from
HELDOUT_DIVERGED = "metric.heldout_diverged_median"


def main():
    store, report = sys.argv[1], sys.argv[2]
    ti = int(sys.argv[sys.argv.index("--target-index") + 1]) if "--target-index" in sys.argv else 2
    cv = float(sys.argv[sys.argv.index("--cv-threshold") + 1]) if "--cv-threshold" in sys.argv else 1e-4
    manifest = json.load(open(os.path.join(store, "manifest.json")))
    with open(manifest["suite_file"], "rb") as f:
        suite = tomllib.load(f)
    labels = {}
    problem_labels = {}  # canonical spec -> the suite file's spelling
    for written, resolved in zip(suite["problems"], manifest["suite"]["problems"]):
        problem_labels[resolved["spec"]] = written["spec"]
        for w, c in zip(written.get("solvers", suite.get("solvers", [])), resolved["solvers"]):
            labels[c] = w
    rows = list(csv.DictReader(open(os.path.join(report, "summary.csv"))))
    targets = {}
    for t in csv.DictReader(open(os.path.join(report, "summary_targets.csv"))):
        targets.setdefault((t["problem"], t["solver"]), []).append(t)
    if "--findings" in sys.argv:
        text = findings(rows, targets, labels, problem_labels, ti, report)
        if text is None:
            sys.exit("headline_table.py --findings: nothing to compare (no problem where a population method and a "
                     "gradient solver both have a success count at this target index, or no Firefly run)")
        print(text)
        return
    cv_stop = {}
    for t in csv.DictReader(open(os.path.join(report, "stopping.csv"))):
        if t["criterion"] == "cv" and abs(float(t["threshold"]) - cv) <= 1e-12 * cv:
            cv_stop.setdefault((t["problem"], t["solver"]), t)  # target-independent: the first row
    base_file = os.path.join(report, "summary_baseline.csv")  # only with report --baseline
    base = ({(b["problem"], b["solver"]): b for b in csv.DictReader(open(base_file))}
            if os.path.exists(base_file) else {})
    baseline = next(iter(base.values()))["baseline"] if base else None
    g = lambda v: f"{float(v):.4g}" if v not in ("", None) else "n/a"
    has_heldout = {r["problem"] for r in rows if r.get(HELDOUT_MEAN) not in ("", None)}
    out = []
    problem = None
    for r in rows:
        if r["problem"] != problem:
            problem = r["problem"]
            h = problem in has_heldout
            out += ["", f"`{problem_labels.get(problem, problem.split(':')[0])}` ({problem.count(',') + 1} options, see the report)", "",
                    "| solver | feasible / runs | median f [IQR] | success at target | ERT [eval. equiv.] | median eval. equiv. "
                    f"| evals to CV stop ({cv:g}), fired | vs baseline: p Holm, A |" + (" held-out mean RMS [m] |" if h else ""),
                    "|---|---|---|---|---|---|---|---|" + ("---|" if h else "")]
        ts = sorted(targets.get((r["problem"], r["solver"]), []), key=lambda t: -float(t["target"]))
        t = ts[ti] if len(ts) > ti else None
        med = g(r["f_median"])
        if r["f_median_marked_best"] == "true":
            med = f"**{med}**"
        b = base.get((r["problem"], r["solver"]))
        c = cv_stop.get((r["problem"], r["solver"]))
        cv_text = f"{g(c['e_stop_median'])}, {c['fired']}/{c['runs']}" if c else "n/a"
        out.append(f"| `{labels.get(r['solver'], r['solver'])}` | {r['feasible']} / {r['runs']} | {med} [{g(r['f_iqr'])}] | " +
                   (f"{t['successes']}/{t['runs']} at {g(t['target'])} [{float(t['wilson95_lower']):.2f}, {float(t['wilson95_upper']):.2f}]"
                    if t else "n/a") + f" | {g(t['ert_equivalents']) if t and t['ert_equivalents'] != 'inf' else 'inf'} | "
                   f"{g(r['evaluation_equivalents_median'])} | {cv_text} | " +
                   (f"{float(b['p_holm']):.2g}, {float(b['a_vargha_delaney']):.2f}" if b
                    else "baseline" if r["solver"] == baseline else "no test") + " |" +
                   (f" {g(r.get(HELDOUT_MEAN))} |" if h else ""))
    print("\n".join(out))



def family(label):
    """'population', 'gradient' or 'other', from the suite file's spelling of a solver."""
    head = label[len("restarts:solver="):] if label.startswith("restarts:solver=") else label
    name, _, options = head.partition(":")
    m = re.match(r"algorithm=([A-Za-z0-9_]+)", options)
    algorithm = m.group(1).upper() if m else ""
    if name in ("firefly", "pagmo") or (name == "nlopt" and algorithm in ("GN_ISRES", "GN_ESCH", "GN_CRS2_LM")):
        return "population"
    if name in ("ipopt", "ceres") or (name == "nlopt" and algorithm.startswith(("LD_", "GD_"))):
        return "gradient"
    return "other"


def findings(rows, targets, labels, problem_labels, ti, report):
    def target_row(problem, solver):
        ts = sorted(targets.get((problem, solver), []), key=lambda t: -float(t["target"]))
        return ts[ti] if len(ts) > ti else None

    problems = list(dict.fromkeys(r["problem"] for r in rows))
    name = lambda p: f"`{problem_labels.get(p, p)}`"
    solver_name = lambda c: f"`{labels.get(c, c)}`"
    counts = {"more": [], "as many": [], "fewer": []}
    ratios = set()
    firefly = {}  # label -> [successes, runs]
    best_total = {}
    for p in problems:
        fstar = min((float(r["f_best"]) for r in rows if r["problem"] == p and r["f_best"] not in ("", "nan")),
                    default=None)
        best = {"population": (-1.0, []), "gradient": (-1.0, [])}  # family -> (success rate, [(solver, runs)])
        for r in rows:
            if r["problem"] != p:
                continue
            t = target_row(p, r["solver"])
            if t is None:
                continue
            if fstar and fstar > 0:
                ratios.add(f"{float(t['target']) / fstar:.6g}")
            k, n = int(t["successes"]), int(t["runs"])
            label = labels.get(r["solver"], r["solver"])
            fam = family(label)
            if fam in best and n > 0:
                if k / n > best[fam][0]:
                    best[fam] = (k / n, [(r["solver"], k, n)])
                elif k / n == best[fam][0]:
                    best[fam][1].append((r["solver"], k, n))
            if label.startswith("firefly"):
                firefly.setdefault(label, [0, 0])
                firefly[label][0] += k
                firefly[label][1] += n
            best_total.setdefault(r["solver"], [0, 0])
            best_total[r["solver"]][0] += k
            best_total[r["solver"]][1] += n
        (kp, sp), (kg, sg) = best["population"], best["gradient"]
        if kp < 0 or kg < 0:
            continue
        word = "more" if kp > kg else "as many" if kp == kg else "fewer"

        def who(group, plural):
            if len(group) > 2:
                return f"{len(group)} {plural} at " + ", ".join(sorted({f"{k}/{n}" for _, k, n in group}))
            return " and ".join(f"{solver_name(s)} {k}/{n}" for s, k, n in group)
        counts[word].append(f"{name(p)}: {who(sp, 'population methods')} against {who(sg, 'gradient solvers')}")
    at = f"{next(iter(ratios))} f*" if len(ratios) == 1 else "the table's target"
    compared = sum(len(v) for v in counts.values())
    if compared == 0 or not firefly:
        return None
    s1 = (f"At {at} (f*: the best feasible final f of any run on the problem), the most successful population method "
          f"reached the target at a higher rate than the most successful gradient solver on {len(counts['more'])} "
          f"of the {compared} problems where both ran, at the same rate on {len(counts['as many'])} and at a lower "
          f"rate on {len(counts['fewer'])} (" + "; ".join(counts["more"] + counts["as many"] + counts["fewer"]) + ").")
    rate = lambda v: v[0] / v[1] if v[1] else 0.0  # by rate: a solver may run on fewer problems
    top = max((rate(v) for v in best_total.values()), default=0.0)
    leaders = [s for s, v in best_total.items() if rate(v) == top]
    s2 = ("Summed over the problems each ran on, " +
          ", ".join(f"{solver_name(next(c for c in best_total if labels.get(c, c) == l))} reached it in "
                    f"{k} of {n} runs" for l, (k, n) in firefly.items()) +
          "; the solver" + ("s" if len(leaders) > 1 else "") + " with the highest rate, " + " and ".join(
              f"{solver_name(s)}, in {best_total[s][0]} of {best_total[s][1]}" for s in leaders) + ".")
    s3 = heldout_sentence(rows, problem_labels)
    return s1 + " " + s2 + (" " + s3 if s3 else "") + stopping_verdict(report, labels, problem_labels)


def stopping_verdict(report, labels, problem_labels):
    """The report's stopping verdict (stopping_verdict.csv: one computed sentence per threshold of the CV
    stop), as a list under the findings, with the suite file's spellings for the canonical specs."""
    path = os.path.join(report, "stopping_verdict.csv")
    if not os.path.exists(path):
        return ""
    names = {**labels, **problem_labels}
    out = []
    for row in csv.DictReader(open(path)):
        out.append(re.sub(r"`([^`]+)`", lambda m: f"`{names.get(m[1], m[1])}`", row["sentence"]))
    return "\n\nThe stopping verdict (the report's stopping.md):\n\n" + "\n".join(f"- {s}" for s in out) if out else ""


def heldout_sentence(rows, problem_labels):
    """Robust tuning against nominal tuning on the held-out plants: for each robust problem (objective=mean
    or worst) and its nominal counterpart (the same options without objective/tuning_*, with heldout=true),
    how many of the solvers that ran both have a lower or a higher median held-out mean RMS error on the
    robust one, and the range of their medians of held-out diverged plants. None when no such pair."""
    strip_robust = lambda o: {x for x in o if not x.startswith(("objective=", "tuning_samples=", "tuning_seed="))}
    options = {p: set(p.split(":", 1)[1].split(",")) for p in dict.fromkeys(r["problem"] for r in rows) if ":" in p}
    value = lambda r, k: float(r[k]) if r.get(k) not in ("", None, "nan") else None
    by_solver = lambda p: {r["solver"]: r for r in rows if r["problem"] == p and value(r, HELDOUT_MEAN) is not None}
    span = lambda v: "n/a" if not v else f"{min(v):g}" if min(v) == max(v) else f"{min(v):g} to {max(v):g}"
    out = []
    for robust, o in options.items():
        if not any(x in ("objective=mean", "objective=worst") for x in o):
            continue
        nominal = next((p for p, q in options.items() if "heldout=true" in q and not any(x.startswith("objective=") for x in q)
                        and q - {"heldout=true"} == strip_robust(o)), None)
        if nominal is None:
            continue
        rr, rn = by_solver(robust), by_solver(nominal)
        pairs = [(rr[s], rn[s]) for s in rr if s in rn]
        if not pairs:
            continue
        lower = sum(value(a, HELDOUT_MEAN) < value(b, HELDOUT_MEAN) for a, b in pairs)
        higher = sum(value(a, HELDOUT_MEAN) > value(b, HELDOUT_MEAN) for a, b in pairs)
        dr = [v for v in (value(a, HELDOUT_DIVERGED) for a, _ in pairs) if v is not None]
        dn = [v for v in (value(b, HELDOUT_DIVERGED) for _, b in pairs) if v is not None]
        out.append(f"Scored on the held-out plants, the answers of the robust instance `{problem_labels.get(robust, robust)}` "
                   f"had a lower median held-out mean RMS error than those of `{problem_labels.get(nominal, nominal)}` "
                   f"for {lower} of the {len(pairs)} solvers that ran both and a higher one for {higher} (medians "
                   f"of diverged held-out plants per solver: {span(dr)} against {span(dn)}).")
    return " ".join(out) if out else None

main()
