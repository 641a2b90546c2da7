#!/usr/bin/python3
"""The ETA of `tunebench run` on a suite with uneven runs (bench/runner/run_eta.hpp):

    check_eta.py TUNEBENCH WORKDIR

The suite: two stage-2 problems whose runs differ 30-fold in cost (20 evaluation equivalents of the
paper box, then 600 of the same box with its held-out scoring), the cheap one first in the file, three
solvers, 16 repetitions, 8 runs in flight under lane sharing, 2 threads. stderr is a pipe, so every
finished run logs one line with its ETA; each line's time is taken here as it arrives, and the true
time left is the command's end minus that time. Checks, against those measured times only:
- every line from 10 % to 80 % of the campaign's wall time gives an ETA within 30 % of the true time left
  (the last fifth is left out: there the last runs compute alone, in emptier packs, and the ETA runs
  short; docs/runner.md, "Progress");
- the naive estimate (elapsed / runs finished x runs left) is printed beside it for the record, not checked.
Run alone (RUN_SERIAL): the other tests' load would change the machine's speed under the estimate. A
campaign whose ETAs miss is run once more (a virtual machine's speed varies from one campaign to the
next: the same campaign took 13.7-17.5 s here); the test fails when both miss.
"""
import os
import re
import shutil
import subprocess
import sys
import time

SUITE = """name = "uneven"
seed = 7
repetitions = 16
solvers = ["firefly", "pagmo:algorithm=de", "restarts:solver=nlopt:algorithm=LN_COBYLA"]

[budget]
evaluation_equivalents = 20

[[problems]]
spec = "servo.stage2:trajectory=poly7"

[[problems]]
spec = "servo.stage2:trajectory=poly7,heldout=true"
budget = { evaluation_equivalents = 600 }
"""


def seconds(text):
    m = re.fullmatch(r"(\d+)h(\d+)m", text)
    if m:
        return int(m[1]) * 3600 + int(m[2]) * 60
    m = re.fullmatch(r"(\d+)m(\d+)s", text)
    if m:
        return int(m[1]) * 60 + int(m[2])
    m = re.fullmatch(r"([0-9.]+)s", text)
    return float(m[1]) if m else None


def main():
    tunebench, work = sys.argv[1:3]
    for attempt in (1, 2):
        status = campaign(tunebench, work)
        if status == 0:
            return 0
        print(f"attempt {attempt} missed")
    return 1


def campaign(tunebench, work):
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    suite = os.path.join(work, "uneven.toml")
    with open(suite, "w") as f:
        f.write(SUITE)
    t0 = time.monotonic()
    p = subprocess.Popen([tunebench, "run", suite, "--out", os.path.join(work, "store"), "--threads", "2",
                          "--runs-in-flight", "8"], stderr=subprocess.PIPE, text=True)
    lines = [(time.monotonic(), line.rstrip("\n")) for line in p.stderr]
    p.wait()
    t1 = time.monotonic()
    if p.returncode != 0:
        print(f"FAILED: tunebench run exit {p.returncode}:\n" + "\n".join(l for _, l in lines[-20:]))
        return 1
    total = t1 - t0
    problems, checked, worst = [], 0, 0.0
    print(f"campaign: {total:.1f} s")
    for t, line in lines:
        m = re.match(r"run (\d+)/(\d+) .*\(ETA ([^)]*)\)$", line)
        if not m:
            continue
        done, runs, eta = int(m[1]), int(m[2]), seconds(m[3])
        true_left, elapsed = t1 - t, t - t0
        naive = elapsed / done * (runs - done)
        within = 0.1 * total <= elapsed <= 0.8 * total
        print(f"{done:>3}/{runs} at {elapsed:5.1f} s: ETA {m[3]:>6}, true {true_left:5.1f} s, naive {naive:5.1f} s"
              f"{'  (checked)' if within else ''}")
        if not within:
            continue
        checked += 1
        if eta is not None and true_left > 0:
            worst = max(worst, abs(eta - true_left) / true_left)
        if eta is None or abs(eta - true_left) > 0.3 * true_left:
            problems.append(f"run {done}/{runs} at {elapsed:.1f} s: ETA {m[3]} against {true_left:.1f} s left")
    if checked < 5:
        problems.append(f"only {checked} log lines between 10 % and 80 % of the campaign")
    if problems:
        print("FAILED:\n  " + "\n  ".join(problems))
        return 1
    print(f"ok: {checked} ETAs within 30 % (the farthest {100 * worst:.0f} % off)")
    return 0


sys.exit(main())
