#!/usr/bin/python3
"""Runs `tunebench run` on a suite and checks the run store it writes against the suite file itself and
against definitions recomputed here, never against numbers the program prints:

    check_run_store.py TUNEBENCH SUITE WORKDIR [MPIEXEC]

- runs.csv has one row per run, and the number of runs is problems x solvers x repetitions as the
  suite file (read here with tomllib) lists them; every run file parses and matches its row;
- each run's seed is derive_seed(campaign seed, problem, solver, repetition), recomputed here;
- each result respects its budget (evaluations from the suite file), f is the last entry of its
  improvement trace, on sphere f = sum(x^2) at the saved x;
- no temporary file is left;
- --resume after deleting one run file re-creates only that run, identical apart from timing fields;
- a second run without --resume and a changed suite with --resume are refused (exit 2), saying what
  changed;
- --threads 1 and --threads 2 give the same runs.csv apart from the wall-time column, and so do two
  shards (--shard 0/2, 1/2) into one folder;
- --dry-run lists every run and writes nothing; on a part-done store it marks the runs in it complete;
- every sitting that computed runs left a record in DIR/sittings, whose runs_finished add up to the run
  files written; --start-for with a duration already over starts no run, ends normally (exit 0) and
  leaves every run to --resume, which then completes the same store as a single sitting;
- with MPIEXEC (a build with TUNEBENCH_WITH_MPI): `MPIEXEC -np 2 tunebench run` gives the same
  runs.csv as one process, apart from the wall-time column.
Exits 1 with every problem found.
"""
import csv
import json
import os
import shutil
import subprocess
import sys
import tomllib

problems = []
TIMING = {"wall_seconds"}



# Variable names of the smoke suite's problems, from their documentation.
VARIABLES = {"sphere:dim=3": ["x0", "x1", "x2"], "rosenbrock:dim=2": ["x0", "x1"],
             "servo.stage2": ["Kp_1s", "Kd_Nsm", "lambda_1s"]}

def check(cond, what):
    if not cond:
        problems.append(what)


M64 = (1 << 64) - 1


def fnv1a64(text, basis=14695981039346656037):
    h = basis
    for byte in text.encode():
        h = ((h ^ byte) * 1099511628211) & M64
    return h


def splitmix64(x):
    x = (x + 0x9E3779B97F4A7C15) & M64
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & M64
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & M64
    return x ^ (x >> 31)


def derive_seed(seed, problem, solver, repetition):
    """core/seeding.hpp's derivation, written again from its definition."""
    h = splitmix64(seed)
    h = splitmix64(h ^ fnv1a64(problem))
    h = splitmix64(h ^ fnv1a64(solver, fnv1a64("\x1f")))
    return splitmix64(h ^ splitmix64(repetition))


def run(exe, *args, expect=0):
    p = subprocess.run([exe, *args], capture_output=True, text=True)
    check(p.returncode == expect, f"{' '.join(args)}: exit {p.returncode}, expected {expect}\n{p.stdout}\n{p.stderr}")
    return p


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def without_timing(rows):
    return [{k: v for k, v in r.items() if k not in TIMING} for r in rows]


def strip_timing(run_json):
    j = dict(run_json)
    j.pop("wall_seconds", None)
    j.pop("runs_in_flight", None)  # how the run was scheduled (a resumed stage-2 run may share lanes)
    cols = j.get("trace_columns", [])
    if "elapsed_s" in cols:
        i = cols.index("elapsed_s")
        j["trace"] = [[v for k, v in enumerate(t) if k != i] for t in j["trace"]]
    return j


def check_store(store, suite):
    n_runs = len(suite["problems"]) * len(suite["solvers"]) * suite.get("repetitions", 1)
    rows = read_csv(os.path.join(store, "runs.csv"))
    check(len(rows) == n_runs, f"{store}: runs.csv has {len(rows)} rows, the suite has {n_runs} runs")
    files = sorted(os.listdir(os.path.join(store, "runs")))
    check(len(files) == n_runs, f"{store}/runs: {len(files)} files, expected {n_runs}")
    for dirpath, _, names in os.walk(store):
        for n in names:
            check(not n.startswith("."), f"{dirpath}/{n}: a temporary file was left")
    manifest = json.load(open(os.path.join(store, "manifest.json")))
    jsonl = [json.loads(l) for l in open(os.path.join(store, "runs.jsonl"))]
    check(len(jsonl) == n_runs, f"{store}: runs.jsonl has {len(jsonl)} lines")
    seen = set()
    suite_budget = suite.get("budget", {}).get("evaluations", 0)
    for i, row in enumerate(rows):
        check(int(row["index"]) == i, f"row {i}: index {row['index']}")
        r = json.load(open(os.path.join(store, "runs", row["run_id"] + ".json")))
        where = f"{store}: run {row['run_id']}"
        check(r["suite_hash"] == manifest["suite_hash"], f"{where}: suite_hash differs from the manifest's")
        # One program made this store: each run names it, as the manifest does.
        check(r.get("build_revision") == manifest["build"]["git_revision"],
              f"{where}: build_revision {r.get('build_revision')!r}, the manifest's {manifest['build']['git_revision']!r}")
        check(r["problem"] == row["problem"] and r["solver"] == row["solver"], f"{where}: problem/solver differ from runs.csv")
        check(str(r["repetition"]) == row["repetition"], f"{where}: repetition differs")
        check(float(row["f_best"]) == r["f"], f"{where}: f_best {row['f_best']} vs the run file's {r['f']}")
        check(int(row["evaluations"]) == r["evaluations"], f"{where}: evaluations differ")
        check(jsonl[i]["run_id"] == row["run_id"], f"{where}: runs.jsonl line {i} is another run")
        seen.add((r["problem"], r["solver"], r["repetition"]))
        # The run's stream: derived from the campaign seed and what identifies the run, nothing else.
        expected_seed = derive_seed(suite.get("seed", 1), r["problem"], r["solver"], r["repetition"])
        check(r["run_seed"] == expected_seed and r["seed"] == suite.get("seed", 1),
              f"{where}: run_seed {r['run_seed']}, expected derive_seed(...) = {expected_seed}")
        # The budget of the suite file: the problem whose spec the canonical spec starts with.
        entry = [p for p in suite["problems"] if r["problem"].startswith(p["spec"].split(":")[0])]
        budget = entry[0].get("budget", {}).get("evaluations", suite_budget) if entry else suite_budget
        if budget:
            check(r["evaluations"] <= budget, f"{where}: {r['evaluations']} evaluations, budget {budget}")
        if r["feasible"]:
            trace = r["trace"]
            check(len(trace) > 0 and trace[-1][1] == r["f"], f"{where}: f is not the trace's last best_f")
            check(all(a[0] < b[0] and b[1] <= a[1] for a, b in zip(trace, trace[1:])), f"{where}: trace not monotone")
        # The answer by variable name (the names of docs/stage2.md and docs/problems.md; x0, x1, ... where a
        # problem names none): the run file's x, in both tables; other problems' columns empty.
        names = next((v for k, v in VARIABLES.items() if r["problem"].startswith(k)), None)
        if names is not None:
            named = {f"x.{n}" for n in names}
            for k, n in enumerate(names):
                want = r["x"][k] if k < len(r["x"]) else None
                got = row.get(f"x.{n}", "<no column>")
                check((got == "" and want is None) or (want is not None and got != "" and float(got) == want),
                      f"{where}: runs.csv x.{n} = {got!r}, the run file's x[{k}] = {want!r}")
                check(jsonl[i]["x"].get(n) == want, f"{where}: runs.jsonl x.{n} = {jsonl[i]['x'].get(n)!r}, want {want!r}")
            others = [c for c in row if c.startswith("x.") and c not in named and row[c] != ""]
            check(not others, f"{where}: columns of other problems' variables are filled: {others}")
        if r["problem"].startswith("sphere"):
            fx = sum(v * v for v in r["x"])
            check(abs(fx - r["f"]) <= 1e-12 * max(fx, 1e-300), f"{where}: f {r['f']} vs sum(x^2) {fx}")
    check(len(seen) == n_runs, f"{store}: {len(seen)} distinct (problem, solver, repetition), expected {n_runs}")
    return rows


def main():
    exe, suite_path, work = sys.argv[1:4]
    suite = tomllib.load(open(suite_path, "rb"))
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    a, b, c = (os.path.join(work, x) for x in ("threads2", "threads1", "shards"))

    run(exe, "run", suite_path, "--out", a, "--threads", "2")
    rows_a = check_store(a, suite)

    # Resume after deleting one run file: only that run is done again, with the same result.
    victim = rows_a[len(rows_a) // 2]["run_id"]
    victim_path = os.path.join(a, "runs", victim + ".json")
    before = json.load(open(victim_path))
    os.remove(victim_path)
    others = {f: os.stat(os.path.join(a, "runs", f)).st_mtime_ns for f in os.listdir(os.path.join(a, "runs"))}
    p = run(exe, "run", suite_path, "--out", a, "--resume")
    check(f"{len(rows_a) - 1} already complete, 1 to do" in p.stderr, f"resume: stderr does not say 1 to do:\n{p.stderr}")
    check(os.path.exists(victim_path), "resume did not re-create the deleted run file")
    if os.path.exists(victim_path):
        check(strip_timing(json.load(open(victim_path))) == strip_timing(before),
              "the re-created run file differs from the deleted one (apart from timing)")
    for f, t in others.items():
        check(os.stat(os.path.join(a, "runs", f)).st_mtime_ns == t, f"resume rewrote the complete run {f}")
    check_store(a, suite)

    # Refusals: the same folder without --resume, a changed suite with --resume.
    p = run(exe, "run", suite_path, "--out", a, expect=2)
    check("already holds this campaign" in p.stderr, f"rerun without --resume: {p.stderr}")
    changed = os.path.join(work, "changed.toml")
    reps = suite.get("repetitions", 1)
    with open(suite_path) as src, open(changed, "w") as dst:
        dst.write(src.read().replace(f"repetitions = {reps}", f"repetitions = {reps + 1}"))
    p = run(exe, "run", changed, "--out", a, "--resume", expect=2)
    check(f"repetitions: {reps} -> {reps + 1}" in p.stderr, f"changed suite: the message does not say what changed:\n{p.stderr}")

    # Thread count and shards do not change any result.
    run(exe, "run", suite_path, "--out", b, "--threads", "1")
    check(without_timing(check_store(b, suite)) == without_timing(rows_a), "--threads 1 and --threads 2 differ")
    p = run(exe, "run", suite_path, "--out", c, "--shard", "1/2")
    check(not os.path.exists(os.path.join(c, "runs.csv")), "runs.csv written before every shard was done")
    run(exe, "run", suite_path, "--out", c, "--shard", "0/2")
    check(without_timing(check_store(c, suite)) == without_timing(rows_a), "two shards differ from one process")

    # Sittings: store a was written by the first run (every run) and the resume (one run); the refused
    # commands and a resume with nothing to do leave no record.
    def sittings(store):
        folder = os.path.join(store, "sittings")
        if not os.path.isdir(folder):
            return []
        names = os.listdir(folder)
        check(all(n.endswith(".json") and not n.startswith(".") for n in names), f"{folder}: stray files {names}")
        records = [json.load(open(os.path.join(folder, f))) for f in names if f.endswith(".json") and not f.startswith(".")]
        return sorted(records, key=lambda x: x["started_unix_s"])

    run(exe, "run", suite_path, "--out", a, "--resume")
    sa = sittings(a)
    check([x["runs_finished"] for x in sa] == [len(rows_a), 1], f"{a}: sittings' runs_finished {[x['runs_finished'] for x in sa]}, expected [{len(rows_a)}, 1]")
    for x in sa:
        check(x["ended_at"] is not None and x["runs_failed"] == 0 and x["runs_not_started"] == 0,
              f"{a}: sitting {x['started_at']} did not end normally with every run done: {x}")
        check(0 <= x["cpu_seconds"] and x["updated_unix_s"] >= x["started_unix_s"], f"{a}: sitting times {x}")
        check(x["build_revision"] == json.load(open(os.path.join(a, "manifest.json")))["build"]["git_revision"],
              f"{a}: sitting build {x['build_revision']}")
    e = os.path.join(work, "start_for")
    p = run(exe, "run", suite_path, "--out", e, "--threads", "2", "--start-for", "1e-9s")
    check(f"{len(rows_a)} runs not started" in p.stderr, f"--start-for 1e-9s: stderr does not say so:\n{p.stderr}")
    check(os.listdir(os.path.join(e, "runs")) == [] and not os.path.exists(os.path.join(e, "runs.csv")),
          "--start-for 1e-9s started runs or wrote the tables")
    se = sittings(e)
    check(len(se) == 1 and se[0]["runs_finished"] == 0 and se[0]["runs_not_started"] == len(rows_a)
          and se[0]["ended_at"] is not None, f"--start-for 1e-9s: sitting record {se}")
    run(exe, "run", suite_path, "--out", e, "--resume", "--threads", "2")
    check(without_timing(check_store(e, suite)) == without_timing(rows_a), "the store completed after --start-for differs")
    check([x["runs_finished"] for x in sittings(e)] == [0, len(rows_a)], f"{e}: sittings {sittings(e)}")
    # A limit that falls mid-campaign (how many runs it starts depends on the machine): the runs that
    # started finish and are kept, the record counts them, and --resume completes the same store.
    g = os.path.join(work, "start_for_mid")
    run(exe, "run", suite_path, "--out", g, "--threads", "2", "--start-for", "0.05s")
    sg = sittings(g)
    n_files = len(os.listdir(os.path.join(g, "runs")))
    check(len(sg) == 1 and sg[0]["runs_finished"] == n_files and sg[0]["runs_failed"] == 0
          and sg[0]["runs_finished"] + sg[0]["runs_not_started"] == len(rows_a),
          f"--start-for 0.05s: {n_files} run files, sitting record {sg}")
    # --dry-run on a store part done: a copy of the complete store `a` without the run files of the
    # runs with an odd index; exactly those are estimated, the others listed as complete.
    h = os.path.join(work, "part_done")
    shutil.copytree(a, h)
    removed = {int(r["index"]) for r in rows_a if int(r["index"]) % 2 == 1}
    for r in rows_a:
        if int(r["index"]) in removed:
            os.remove(os.path.join(h, "runs", r["run_id"] + ".json"))
    p = run(exe, "run", suite_path, "--out", h, "--dry-run")
    listed = [l.split() for l in p.stdout.splitlines() if l.split()[:1] and l.split()[0].isdigit()]
    said_complete = {int(l[0]) for l in listed if l[3] == "complete"}
    check(said_complete == {int(r["index"]) for r in rows_a} - removed,
          f"--dry-run on a part-done store: runs listed complete {sorted(said_complete)}, removed {sorted(removed)}")
    check(f"in the store: {len(rows_a) - len(removed)} of these {len(rows_a)} runs complete; the rest: " in p.stdout,
          f"--dry-run on a part-done store:\n{p.stdout}")
    run(exe, "run", suite_path, "--out", g, "--resume", "--threads", "2")
    check(without_timing(check_store(g, suite)) == without_timing(rows_a), "the store completed after --start-for 0.05s differs")
    p = run(exe, "run", suite_path, "--out", e, "--resume", "--start-for", "1 week", expect=2)
    check("--start-for = '1 week' is not a duration" in p.stderr, f"--start-for '1 week': {p.stderr}")

    d = os.path.join(work, "dry")
    p = run(exe, "run", suite_path, "--out", d, "--dry-run")
    listed = [l for l in p.stdout.splitlines() if l.split()[:1] and l.split()[0].isdigit()]
    check(len(listed) == len(rows_a), f"--dry-run lists {len(listed)} runs, expected {len(rows_a)}")
    check(not os.path.exists(d), "--dry-run created the output folder")
    check("in the store:" not in p.stdout, f"--dry-run without a store speaks of one:\n{p.stdout}")

    if len(sys.argv) > 4:
        m = os.path.join(work, "mpi")
        env = dict(os.environ, ASAN_OPTIONS="detect_leaks=0")  # OpenMPI's own allocations under ASan
        p = subprocess.run([sys.argv[4], "--allow-run-as-root", "--oversubscribe", "-np", "2", exe, "run", suite_path,
                            "--out", m], capture_output=True, text=True, env=env)
        check(p.returncode == 0, f"mpirun -np 2: exit {p.returncode}\n{p.stdout}\n{p.stderr}")
        check("shard 1/2" in p.stderr, f"mpirun -np 2: no rank ran shard 1/2:\n{p.stderr}")
        if p.returncode == 0:
            check(without_timing(check_store(m, suite)) == without_timing(rows_a), "mpirun -np 2 differs from one process")

    for msg in problems:
        print("FAIL:", msg)
    if problems:
        sys.exit(1)
    print(f"run store checks passed ({len(rows_a)} runs)")


if __name__ == "__main__":  # check_lane_sharing.py imports strip_timing
    main()
