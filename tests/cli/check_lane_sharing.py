#!/usr/bin/python3
"""ctest cli.lane_sharing_same_results: `tunebench run` with lane sharing equals one run per thread.

Runs SUITE twice: with lane sharing on 2 threads and 8 runs in flight, and with --no-lane-sharing on
1 thread. Every run file must be equal in every field but the times and the scheduling
(check_run_store.strip_timing: wall_seconds, the trace's elapsed_s, runs_in_flight). The log must
show that lanes were shared (more than one lane used per pack). Then a suite with a problem that computes outside the lane pool must run
with lane sharing off, and say so.

usage: check_lane_sharing.py TUNEBENCH SUITE WORKDIR SMOKE_SUITE
"""
import json
import pathlib
import re
import shutil
import subprocess
import sys

from check_run_store import strip_timing  # the same fields are timing in both checks


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"FAIL: {' '.join(cmd)} exited {p.returncode}\n{p.stdout}\n{p.stderr}")
    return p.stderr


def comparable(run_file):
    return strip_timing(json.loads(run_file.read_text()))


def main():
    exe, suite, work, smoke = sys.argv[1:5]
    work = pathlib.Path(work)
    shutil.rmtree(work, ignore_errors=True)
    shared, own = work / "shared", work / "own"
    log = run([exe, "run", suite, "--threads", "2", "--runs-in-flight", "8", "--out", str(shared)])
    m = re.search(r"lane sharing: (\d+) packs of (\d+) lanes, ([0-9.]+) lanes used per pack", log)
    if not m or "lane sharing: 8 runs in flight" not in log:
        sys.exit("FAIL: no lane-sharing summary in the log:\n" + log)
    if not float(m.group(3)) > 1.0:
        sys.exit(f"FAIL: no lanes were shared ({m.group(0)})")
    log_own = run([exe, "run", suite, "--threads", "1", "--no-lane-sharing", "--out", str(own)])
    if "lane sharing" in log_own:
        sys.exit("FAIL: --no-lane-sharing still shared lanes:\n" + log_own)
    files = sorted((own / "runs").glob("*.json"))
    if not files:
        sys.exit("FAIL: no run files")
    bad = 0
    for f in files:
        a, b = comparable(f), comparable(shared / "runs" / f.name)
        for key in sorted(set(a) | set(b)):
            if a.get(key) != b.get(key):
                bad += 1
                print(f"differs: {f.name} {key}: {str(a.get(key))[:120]} | {str(b.get(key))[:120]}")
    in_flight = {json.loads(f.read_text())["runs_in_flight"] for f in (shared / "runs").glob("*.json")}
    if in_flight != {8}:
        sys.exit(f"FAIL: runs_in_flight of the shared store is {in_flight}, expected {{8}}")
    if bad:
        sys.exit(f"FAIL: {bad} fields differ between lane sharing and one run per thread")
    print(f"{len(files)} runs equal with and without lane sharing ({m.group(0)})")
    # A suite with stage 1 (computed on the run's own thread): lane sharing off, and said so.
    log_smoke = run([exe, "run", smoke, "--threads", "2", "--out", str(work / "smoke")])
    if "lane sharing off (one run per thread): problem" not in log_smoke:
        sys.exit("FAIL: the smoke suite did not turn lane sharing off:\n" + log_smoke)
    print("lane sharing off for a suite with stage 1: ok")


if __name__ == "__main__":
    main()
