#!/usr/bin/python3
"""A mutation check anyone can rerun: applies each mutation of tests/mutations/mutations.toml to the source
tree one at a time, rebuilds the Release build incrementally, runs the tests the mutation names (a ctest -R
regex; by default every test labelled unit), restores the file, and prints which mutants the tests killed,
which survived, and the kill rate (killed / (killed + survived); mutants that do not compile are listed
apart and not counted).

    scripts/mutation-check.py [--build build] [--list tests/mutations/mutations.toml] [--only TEXT] [-j N]

--only: only the mutations whose name contains TEXT. Needs a configured build (scripts/setup.sh). Each
mutated file is restored byte for byte afterwards, also on Ctrl-C in its terminal (SIGINT to the whole
process group; a SIGKILL leaves the mutated file: `git diff` shows it); a mutation whose text is not found
exactly once is reported as stale (the code moved on: update the list). Takes about 1-3 minutes per
mutation on 2 cores (the rebuild and the tests); ctest stops at the first failing test.
"""
import argparse
import os
import re
import subprocess
import sys
import time
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cmd, timeout):
    try:
        r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=timeout)
        return r.returncode, r.stdout + r.stderr
    except subprocess.TimeoutExpired as e:
        return 124, (e.stdout or "") if isinstance(e.stdout, str) else ""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--list", default=os.path.join("tests", "mutations", "mutations.toml"))
    ap.add_argument("--only", default="")
    ap.add_argument("-j", type=int, default=os.cpu_count() or 2)
    args = ap.parse_args()
    with open(os.path.join(ROOT, args.list), "rb") as f:
        mutations = [m for m in tomllib.load(f)["mutation"] if args.only in m["name"]]
    if not os.path.exists(os.path.join(ROOT, args.build, "CTestTestfile.cmake")):
        sys.exit(f"mutation-check: {args.build}/ is not a configured build (run scripts/setup.sh)")
    code, out = run(["cmake", "--build", args.build, "-j", str(args.j)], 3600)
    if code != 0:
        sys.exit("mutation-check: the unmutated tree does not build:\n" + out[-3000:])
    results = []
    t_all = time.monotonic()
    for k, m in enumerate(mutations, 1):
        path = os.path.join(ROOT, m["file"])
        original = open(path, "rb").read()
        text = original.decode()
        count = text.count(m["find"])
        if count != 1:
            results.append((m, "stale", f"text found {count} times"))
            print(f"[{k}/{len(mutations)}] {m['name']}: stale ({count} matches in {m['file']})", flush=True)
            continue
        t0 = time.monotonic()
        try:
            with open(path, "w") as f:
                f.write(text.replace(m["find"], m["replace"]))
            code, out = run(["cmake", "--build", args.build, "-j", str(args.j)], 3600)
            if code != 0:
                verdict, why = "does not compile", ""
            else:
                select = ["-R", m["tests"]] if "tests" in m else ["-L", "unit"]
                code, out = run(["ctest", "--test-dir", args.build, "-j", str(args.j), "--stop-on-failure",
                                 "--timeout", "900"] + select, 7200)
                failed = re.findall(r"^\s*\d+ - (\S+) \(", out, re.M)
                if code < 0:  # ctest itself was stopped by a signal (an interrupt): no verdict
                    raise KeyboardInterrupt
                if code != 0:
                    verdict, why = "killed", failed[0] if failed else f"ctest exit {code}"
                else:
                    verdict, why = "survived", ""
        finally:
            with open(path, "wb") as f:
                f.write(original)
        results.append((m, verdict, why))
        print(f"[{k}/{len(mutations)}] {m['name']}: {verdict}{' by ' + why if why else ''} "
              f"({time.monotonic() - t0:.0f} s)", flush=True)
    run(["cmake", "--build", args.build, "-j", str(args.j)], 3600)  # the restored tree
    killed = sum(v == "killed" for _, v, _ in results)
    survived = [m for m, v, _ in results if v == "survived"]
    other = [(m, v, w) for m, v, w in results if v not in ("killed", "survived")]
    valid = killed + len(survived)
    print(f"\nmutation check: {killed} of {valid} mutants killed ({100.0 * killed / valid if valid else 0:.0f} %), "
          f"{len(mutations)} mutations, {time.monotonic() - t_all:.0f} s")
    for m in survived:
        print(f"  survived: {m['name']} ({m['file']}: {m['kind']})")
    for m, v, w in other:
        print(f"  {v}: {m['name']} ({m['file']}{': ' + w if w else ''})")
    return 0 if not survived and not other else 1


sys.exit(main())
