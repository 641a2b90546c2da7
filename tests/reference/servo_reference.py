#!/usr/bin/python3
"""Independent reference model of tunebench's closed-loop servo simulation.

Written from the documentation only (docs/servo-model.md sections 1-3, docs/trajectory.md, and for the
controller law the project specification, shared/SPEC.md section 2, checked against the paper's eqs. (3)
and (9): docs/servo-model.md section 2 cites "the spec's section 2" but does not print the law), without
reading the C++ code under problems/: the test
reference.simulate_matches_independent_model compares the project's `tunebench simulate` against it, so
wrong coefficients in the C++ code show up as disagreements instead of being copied here.

Model (docs/servo-model.md, section 1), state x = (y, v, p1, p2, xv):

    M dv/dt      = A1 p1 - A2 p2 - B v - Fc tanh(v / vs)
    dp1/dt       = beta / V1(y) (Q1 - A1 v),   V1 = V10 + A1 y
    dp2/dt       = beta / V2(y) (A2 v - Q2),   V2 = V20 + A2 (L - y)
    tau_v dxv/dt = sat(u) - xv                 (tau_v <= 0: ideal valve, xv = sat(u))
    xv >= 0: Q1 = Kv1 xv sqrt(max(ps - p1, 0)), Q2 = Kv2 xv sqrt(max(p2 - p0, 0))
    xv <  0: Q1 = Kv1 xv sqrt(max(p1 - p0, 0)), Q2 = Kv2 xv sqrt(max(ps - p2, 0))

Controller (section 2; digital, every Ts, zero-order hold; its own model without Fc, vs, tau_v):

    e = y - y_d, de = v - v_d, a_hat = (v_k - v_{k-1}) / Ts (a_d at k = 0), dde = a_hat - a_d
    v_r = v_d - lambda e, a_r = a_d - lambda de, j_r = j_d - lambda dde
    z = de + lambda e, dz = dde + lambda de
    F_Hd = M a_r + B v_r - Kd z,  dF_Hd = M j_r + B a_r - Kd dz,  F_H = A1 p1 - A2 p2
    N = dF_Hd - Kp (F_H - F_Hd) + (A1^2 f1 + A2^2 f2) v,  f_i = beta / V_i(y)
    g1, g2 of the branch sign(N) (N = 0: extend), square-root arguments floored at sqrt_floor
    u = clamp(N / (A1 f1 Kv1 g1 + A2 f2 Kv2 g2), -u_max, u_max)

Simulation (section 3): samples t_k = k Ts, k = 0..N; each period [t_k, t_k+1] is integrated afresh by
scipy's DOP853 with u_k held; failures (y outside [0, L], p1 or p2 outside [0, 2 ps]) are terminal
solve_ivp events, so the failure time is the crossing time itself.

Usage:
    servo_reference.py cases.json values.json     compute every case of cases.json
    servo_reference.py --case NAME [--cases F]    print one case's result as JSON
    servo_reference.py --gains KP,KD,LAMBDA [--set plant.X=V ...]   an ad-hoc run
    (--csv FILE with --case or --gains: one row per sample, the columns of `tunebench simulate --csv`)
"""

import argparse
import datetime
import json
import math
import os
import platform
import sys
import time

import numpy as np
import scipy
from scipy.integrate import solve_ivp

HERE = os.path.dirname(os.path.abspath(__file__))

# ---------------------------------------------------------------------------------------------------
# Parameters: rig P1 (docs/servo-model.md, section 1 table; section 2 for the controller's own model).
A_PISTON = math.pi / 4.0 * 0.025 ** 2

PLANT_DEFAULTS = {
    "A1": A_PISTON, "A2": A_PISTON, "L": 0.2, "V10": 3.0e-5, "V20": 3.0e-5, "beta": 1.0e9,
    "ps": 5.0e6, "p0": 1.0e5, "Kv1": 1.886e-8, "Kv2": 1.886e-8, "u_max": 10.0, "tau_v": 3.0e-3,
    "M": 10.0, "B": 500.0, "Fc": 143.0, "vs": 1.0e-3,
}
# The controller's model: the 13 shared symbols plus Ts and the square-root floor; no Fc, vs, tau_v.
SHARED = ("A1", "A2", "L", "V10", "V20", "beta", "ps", "p0", "Kv1", "Kv2", "u_max", "M", "B")
CONTROLLER_DEFAULTS = dict({k: PLANT_DEFAULTS[k] for k in SHARED}, Ts=1.0e-3, sqrt_floor=1.0e3)

# Integration tolerances. rtol = 1e-11 on every component; the absolute tolerances only matter where a
# component passes near zero and are set far below what any metric can resolve:
#   y  1e-13 m    the metrics are tracking errors of 1e-5..1e-3 m read to 1e-4..1e-3 relative, i.e. to
#                 1e-9 m at the finest: 1e-13 m is 4 orders below (and rtol*y = 1e-12 m dominates anyway);
#   v  1e-11 m/s  velocities are up to 0.066 m/s and pass through 0 at every reversal, where the Coulomb
#                 tanh(v/vs) with vs = 1e-3 m/s is steepest: 1e-11 m/s is 1e-8 of vs, so the friction
#                 force is resolved to 1e-8 x Fc there;
#   p  1e-3 Pa    pressures are 1e5..1e7 Pa (rtol gives 2.5e-5 Pa); 1e-3 Pa matters only in a chamber
#                 heading for 0 Pa (a failure), and is 1e-3 s x 1 Pa/s-level, far inside the 1 ms failure
#                 time tolerance; it is also 1e-9 of the controller's 1e3 Pa square-root floor;
#   xv 1e-11 V    the opening is 0.01..10 V and crosses 0 at every reversal (the valve's kink).
RTOL = 1e-11
ATOL = (1e-13, 1e-11, 1e-3, 1e-3, 1e-11)


def make_params(case):
    """Plant, controller and sensor parameters of a case: rig.X first (both models), then plant.X and
    controller.X (one model each), in that order, as the check passes them to the project."""
    plant = dict(PLANT_DEFAULTS)
    ctrl = dict(CONTROLLER_DEFAULTS)
    for k, val in case.get("rig", {}).items():
        if k not in SHARED:
            raise KeyError(f"rig.{k}: not one of the shared symbols {SHARED}")
        plant[k] = float(val)
        ctrl[k] = float(val)
    for k, val in case.get("plant", {}).items():
        if k not in plant:
            raise KeyError(f"plant.{k}: unknown")
        plant[k] = float(val)
    for k, val in case.get("controller", {}).items():
        if k not in ctrl:
            raise KeyError(f"controller.{k}: unknown")
        ctrl[k] = float(val)
    sensor = {"quantum": 0.0}
    for k, val in case.get("sensor", {}).items():
        if k != "quantum":
            raise KeyError(f"sensor.{k}: only the quantum can be reproduced independently "
                           "(the noise sequence is the project's RNG)")
        sensor[k] = float(val)
    return plant, ctrl, sensor


# ---------------------------------------------------------------------------------------------------
# poly7 reference (docs/trajectory.md; SPEC section 3.1): 0.100 -> 0.160 m in 0-2 s, hold 2-4 s,
# back in 4-6 s, s(tau) = 35 tau^4 - 84 tau^5 + 70 tau^6 - 20 tau^7; derivatives analytically.
POLY7_T = 6.0
Y_LOW, STROKE, T_MOVE = 0.100, 0.060, 2.0


def _s_derivs(tau):
    t2 = tau * tau
    t3 = t2 * tau
    t4 = t3 * tau
    s0 = t4 * (35.0 - 84.0 * tau + 70.0 * t2 - 20.0 * t3)
    s1 = t3 * (140.0 - 420.0 * tau + 420.0 * t2 - 140.0 * t3)
    s2 = t2 * (420.0 - 1680.0 * tau + 2100.0 * t2 - 840.0 * t3)
    s3 = tau * (840.0 - 5040.0 * tau + 8400.0 * t2 - 4200.0 * t3)
    return s0, s1, s2, s3


def poly7(t):
    """(y_d, v_d, a_d, j_d) at time t [s]."""
    if t <= 0.0 or t >= POLY7_T:
        return Y_LOW, 0.0, 0.0, 0.0
    if t < T_MOVE:
        sign, base, tau = 1.0, Y_LOW, t / T_MOVE
    elif t <= 2.0 * T_MOVE:
        return Y_LOW + STROKE, 0.0, 0.0, 0.0
    else:
        sign, base, tau = -1.0, Y_LOW + STROKE, (t - 2.0 * T_MOVE) / T_MOVE
    s0, s1, s2, s3 = _s_derivs(tau)
    h = STROKE * sign
    return (base + h * s0, h * s1 / T_MOVE, h * s2 / T_MOVE ** 2, h * s3 / T_MOVE ** 3)


# ---------------------------------------------------------------------------------------------------
def quantise(y, q):
    """q round(y / q), round half away from zero."""
    if q <= 0.0:
        return y
    r = y / q
    return q * math.copysign(math.floor(abs(r) + 0.5), r)


def control(c, gains, ref, y, v, p1, p2, a_hat):
    """One sample of the cascade law (SPEC section 2 / paper eqs. 3, 9), in the controller's model c."""
    Kp, Kd, lam = gains
    y_d, v_d, a_d, j_d = ref
    e = y - y_d
    de = v - v_d
    dde = a_hat - a_d
    v_r = v_d - lam * e
    a_r = a_d - lam * de
    j_r = j_d - lam * dde
    z = de + lam * e
    dz = dde + lam * de
    F_Hd = c["M"] * a_r + c["B"] * v_r - Kd * z
    dF_Hd = c["M"] * j_r + c["B"] * a_r - Kd * dz
    A1, A2 = c["A1"], c["A2"]
    F_H = A1 * p1 - A2 * p2
    f1 = c["beta"] / (c["V10"] + A1 * y)
    f2 = c["beta"] / (c["V20"] + A2 * (c["L"] - y))
    N = dF_Hd - Kp * (F_H - F_Hd) + (A1 * A1 * f1 + A2 * A2 * f2) * v
    fl, ps, p0 = c["sqrt_floor"], c["ps"], c["p0"]
    if N >= 0.0:
        g1 = math.sqrt(max(ps - p1, fl))
        g2 = math.sqrt(max(p2 - p0, fl))
    else:
        g1 = math.sqrt(max(p1 - p0, fl))
        g2 = math.sqrt(max(ps - p2, fl))
    D = A1 * f1 * c["Kv1"] * g1 + A2 * f2 * c["Kv2"] * g2
    u = N / D
    um = c["u_max"]
    return min(max(u, -um), um)


def flows(p, xv, p1, p2):
    """Plant orifice flows (Q1, Q2) at opening xv."""
    if xv >= 0.0:
        return (p["Kv1"] * xv * math.sqrt(max(p["ps"] - p1, 0.0)),
                p["Kv2"] * xv * math.sqrt(max(p2 - p["p0"], 0.0)))
    return (p["Kv1"] * xv * math.sqrt(max(p1 - p["p0"], 0.0)),
            p["Kv2"] * xv * math.sqrt(max(p["ps"] - p2, 0.0)))


def make_rhs(p, ideal):
    """Right-hand side for one period; the held command is passed as the argument us = sat(u_k)."""
    A1, A2, L, V10, V20 = p["A1"], p["A2"], p["L"], p["V10"], p["V20"]
    beta, ps, p0, Kv1, Kv2 = p["beta"], p["ps"], p["p0"], p["Kv1"], p["Kv2"]
    M, B, Fc, vs, tau_v = p["M"], p["B"], p["Fc"], p["vs"], p["tau_v"]
    sqrt, tanh = math.sqrt, math.tanh
    inv_tau = 0.0 if ideal else 1.0 / tau_v

    def rhs(t, x, us):
        y, v, p1, p2, xv = x.tolist()
        if xv >= 0.0:
            Q1 = Kv1 * xv * sqrt(ps - p1 if ps > p1 else 0.0)
            Q2 = Kv2 * xv * sqrt(p2 - p0 if p2 > p0 else 0.0)
        else:
            Q1 = Kv1 * xv * sqrt(p1 - p0 if p1 > p0 else 0.0)
            Q2 = Kv2 * xv * sqrt(ps - p2 if ps > p2 else 0.0)
        return np.array((v,
                         (A1 * p1 - A2 * p2 - B * v - Fc * tanh(v / vs)) / M,
                         beta / (V10 + A1 * y) * (Q1 - A1 * v),
                         beta / (V20 + A2 * (L - y)) * (A2 * v - Q2),
                         0.0 if ideal else (us - xv) * inv_tau))
    return rhs


def make_events(p):
    """Terminal events, positive inside the valid range: y, L - y, p1, p2, 2 ps - p1, 2 ps - p2."""
    L, pmax = p["L"], 2.0 * p["ps"]
    fns = [lambda t, x, us: x[0], lambda t, x, us: L - x[0],
           lambda t, x, us: x[2], lambda t, x, us: x[3],
           lambda t, x, us: pmax - x[2], lambda t, x, us: pmax - x[3]]
    names = ["position y below 0", "position y above L", "pressure p1 below 0", "pressure p2 below 0",
             "pressure p1 above 2 ps", "pressure p2 above 2 ps"]
    for f in fns:
        f.terminal = True
        f.direction = -1
    return fns, names


def inside(p, x):
    return (all(math.isfinite(c) for c in x) and 0.0 <= x[0] <= p["L"]
            and 0.0 <= x[2] <= 2.0 * p["ps"] and 0.0 <= x[3] <= 2.0 * p["ps"])


def sample_count(T, Ts):
    """N = T/Ts, rounded when within 1e-6 of an integer, else truncated (docs/servo-model.md, section 3)."""
    r = T / Ts
    n = round(r)
    return int(n) if abs(r - n) <= 1e-6 else int(math.floor(r))


def simulate(case, series=None):
    """One cycle; if series is a list, one row (t, y_d, y, e, u, p1, p2) per sample is appended to it."""
    plant, ctrl, sensor = make_params(case)
    gains = tuple(float(g) for g in case["gains"])
    ideal = plant["tau_v"] <= 0.0
    Ts = ctrl["Ts"]
    N = sample_count(POLY7_T, Ts)
    q = sensor["quantum"]
    rhs = make_rhs(plant, ideal)
    events, event_names = make_events(plant)
    um_plant = plant["u_max"]

    y0 = poly7(0.0)[0]
    p10 = 0.5 * (plant["ps"] + plant["p0"])
    x = [y0, 0.0, p10, p10 * plant["A1"] / plant["A2"], 0.0]

    e_abs_max = 0.0
    e_sq = 0.0
    u_sq = 0.0
    u_abs_max = 0.0
    q1_max = q2_max = 0.0
    p1_min = p2_min = math.inf
    p1_max = p2_max = -math.inf
    samples = 0
    failed = False
    failure_time = None
    failure_reason = ""
    v_prev = None
    h_guess = Ts / 20.0
    steps = 0
    nfev = 0

    if not inside(plant, x):
        failed, failure_time, failure_reason = True, 0.0, "initial state outside the valid range"
        N = -1

    for k in range(N + 1):
        t_k = k * Ts
        y, v, p1, p2, xv = x
        ref = poly7(t_k)
        a_hat = ref[2] if v_prev is None else (v - v_prev) / Ts
        v_prev = v
        u = control(ctrl, gains, ref, quantise(y, q), v, p1, p2, a_hat)
        if not math.isfinite(u):
            failed, failure_time, failure_reason = True, t_k, "non-finite controller output"
            break
        us = min(max(u, -um_plant), um_plant)
        if ideal:
            xv = us
            x[4] = us
        Q1, Q2 = flows(plant, xv, p1, p2)
        # sample k enters the metrics
        e = y - ref[0]
        e_abs_max = max(e_abs_max, abs(e))
        e_sq += e * e
        u_sq += u * u
        u_abs_max = max(u_abs_max, abs(u))
        q1_max = max(q1_max, abs(Q1))
        q2_max = max(q2_max, abs(Q2))
        p1_min, p1_max = min(p1_min, p1), max(p1_max, p1)
        p2_min, p2_max = min(p2_min, p2), max(p2_max, p2)
        samples += 1
        if series is not None:
            series.append((t_k, ref[0], y, e, u, p1, p2))
        if k == N:
            break
        t_next = (k + 1) * Ts
        sol = solve_ivp(rhs, (t_k, t_next), np.array(x), method="DOP853", rtol=RTOL, atol=ATOL,
                        args=(us,), events=events, first_step=min(h_guess, t_next - t_k),
                        max_step=Ts)
        steps += len(sol.t) - 1
        nfev += sol.nfev
        if len(sol.t) > 2:
            h_guess = float(np.max(np.diff(sol.t)))
        if sol.status == 1:
            hits = [(float(te[0]), i) for i, te in enumerate(sol.t_events) if len(te)]
            failure_time, i = min(hits)
            failed, failure_reason = True, f"{event_names[i]} at t = {failure_time:.9g} s"
            break
        if sol.status != 0:
            failed, failure_time = True, float(sol.t[-1])
            failure_reason = f"integration failed at t = {failure_time:.9g} s: {sol.message}"
            break
        x = sol.y[:, -1].tolist()
        if not inside(plant, x):  # e.g. non-finite, or an event missed at the very end of the period
            failed, failure_time = True, t_next
            failure_reason = f"state outside the valid range at t = {t_next:.9g} s"
            break

    n = max(samples, 1)
    return {
        "max_error_m": e_abs_max,
        "rms_error_m": math.sqrt(e_sq / n),
        "rms_u_V": math.sqrt(u_sq / n),
        "max_abs_u_V": u_abs_max,
        "max_flow_chamber1_m3s": q1_max,
        "max_flow_chamber2_m3s": q2_max,
        "p1_min_Pa": p1_min if samples else 0.0,
        "p1_max_Pa": p1_max if samples else 0.0,
        "p2_min_Pa": p2_min if samples else 0.0,
        "p2_max_Pa": p2_max if samples else 0.0,
        "failed": failed,
        "failure_time_s": failure_time,
        "failure_reason": failure_reason,
        "samples_done": samples,
        "samples_planned": sample_count(POLY7_T, Ts) + 1,
        "integration_steps": steps,
        "rhs_evaluations": nfev,
    }


# ---------------------------------------------------------------------------------------------------
def load_cases(path):
    with open(path) as f:
        return json.load(f)["cases"]


PHYSICS_KEYS = ("gains", "rig", "plant", "controller", "sensor")


def physics_definition(case):
    """The fields of a case that this model uses (the check refuses values.json when they changed)."""
    return {k: case[k] for k in PHYSICS_KEYS if k in case}


def run_case(case, series=None):
    t0 = time.perf_counter()
    r = simulate(case, series)
    r["compute_seconds"] = round(time.perf_counter() - t0, 3)
    return r


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("cases_json", nargs="?")
    ap.add_argument("values_json", nargs="?")
    ap.add_argument("--case", help="print one case of --cases as JSON")
    ap.add_argument("--cases", default=os.path.join(HERE, "cases.json"))
    ap.add_argument("--gains", help="ad-hoc run: KP,KD,LAMBDA")
    ap.add_argument("--set", action="append", default=[], metavar="GROUP.X=V",
                    help="ad-hoc run: plant.X, controller.X, rig.X or sensor.quantum")
    ap.add_argument("--csv", help="with --case or --gains: write t_s,y_d_m,y_m,e_m,u_V,p1_Pa,p2_Pa per sample")
    a = ap.parse_args(argv)

    if a.gains or a.case:
        if a.gains:
            case = {"name": "ad-hoc", "gains": [float(g) for g in a.gains.split(",")]}
            for s in a.set:
                key, val = s.split("=", 1)
                group, sym = key.split(".", 1)
                case.setdefault(group, {})[sym] = float(val)
        else:
            matches = [c for c in load_cases(a.cases) if c["name"] == a.case]
            if not matches:
                sys.exit(f"no case '{a.case}' in {a.cases}")
            case = matches[0]
        series = [] if a.csv else None
        r = run_case(case, series)
        if a.csv:
            with open(a.csv, "w") as f:
                f.write("t_s,y_d_m,y_m,e_m,u_V,p1_Pa,p2_Pa\n")
                for row in series:
                    f.write(",".join(repr(float(c)) for c in row) + "\n")
        print(json.dumps({"case": case, "result": r}, indent=2))
        return 0

    if not (a.cases_json and a.values_json):
        ap.error("give cases.json and values.json, or --case NAME, or --gains")
    cases = load_cases(a.cases_json)
    t_all = time.perf_counter()
    out = {}
    for c in cases:
        r = run_case(c)
        out[c["name"]] = dict({"definition": physics_definition(c)}, **r)
        print(f"{c['name']:32s} failed={r['failed']!s:5s} t_fail={r['failure_time_s']} "
              f"rms_e={r['rms_error_m']:.6e} max_e={r['max_error_m']:.6e} ({r['compute_seconds']} s)",
              flush=True)
    total = time.perf_counter() - t_all
    header = {
        "generated_by": "tests/reference/servo_reference.py (independent model, written from "
                        "docs/servo-model.md sections 1-3, docs/trajectory.md and shared/SPEC.md "
                        "section 2)",
        "command": "/usr/bin/python3 tests/reference/servo_reference.py tests/reference/cases.json "
                   "tests/reference/values.json",
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "integrator": "scipy.integrate.solve_ivp DOP853, restarted at every controller sample, "
                      "terminal events for the failure rules",
        "rtol": RTOL,
        "atol": {"y_m": ATOL[0], "v_ms": ATOL[1], "p1_Pa": ATOL[2], "p2_Pa": ATOL[3], "xv_V": ATOL[4]},
        "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "compute_seconds_total": round(total, 1),
        "machine": platform.machine(),
    }
    with open(a.values_json, "w") as f:
        json.dump({"header": header, "cases": out}, f, indent=2)
        f.write("\n")
    print(f"wrote {a.values_json} ({len(out)} cases, {total:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
