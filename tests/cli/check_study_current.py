#!/usr/bin/python3
"""The committed study's report and the README's copy of it are current: `tunebench report` of
results/study/runs (without plots) writes the same summary.csv, summary_targets.csv, summary_baseline.csv
and stopping.csv as results/study/report holds, and the README contains, verbatim, the headline table
and the sentences that scripts/headline_table.py makes from that report. A change to the report's
statistics or to the script must regenerate results/study/report and the README (commands in
results/study/README.md).

    check_study_current.py TUNEBENCH SOURCE_DIR WORKDIR

Exits 1 naming every file or passage that differs.
"""
import os
import shutil
import subprocess
import sys


def main():
    tunebench, source, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    store = os.path.join(source, "results", "study", "runs")
    committed = os.path.join(source, "results", "study", "report")
    fresh = os.path.join(work, "report")
    problems = []
    r = subprocess.run([tunebench, "report", store, "--out", fresh, "--baseline", "firefly"], capture_output=True,
                       text=True, cwd=source)
    if r.returncode != 0:
        sys.exit(f"FAILED: tunebench report exit {r.returncode}: {r.stderr[-2000:]}")
    for name in ("summary.csv", "summary_targets.csv", "summary_baseline.csv", "stopping.csv"):
        a = open(os.path.join(fresh, name)).read()
        b = open(os.path.join(committed, name)).read()
        if a != b:
            problems.append(f"results/study/report/{name} differs from a fresh `tunebench report` of the store")
    readme = open(os.path.join(source, "README.md")).read()
    script = os.path.join(source, "scripts", "headline_table.py")
    for extra, what in (([], "headline table"), (["--findings"], "findings")):
        r = subprocess.run(["/usr/bin/python3", script, store, committed] + extra, capture_output=True, text=True,
                           cwd=source)
        if r.returncode != 0:
            problems.append(f"headline_table.py {' '.join(extra)} exit {r.returncode}: {r.stderr[-500:]}")
        elif r.stdout.strip() not in readme:
            problems.append(f"README.md does not contain the current {what} of results/study/report")
    if problems:
        print("FAILED:\n  " + "\n  ".join(problems))
        sys.exit(1)
    print("ok: the study's report and the README's table and findings are current")


main()
