#!/usr/bin/env python3
"""SciPy reference for tetherdyn's short-tether engine, measured in one run.

Integrates the same Cartesian equations (docs/model.md §2.4) with the same events (L' = 0 falling,
L = Lf rising; both terminal) with scipy.integrate.solve_ivp (RK45 and DOP853) on a seeded sample
of the default mission's 1369 initial positions, then runs `tetherdyn map` on the same mission and
reports trajectories per second for both, the speed ratio, and the largest difference in final
length (fraction of Lf) on the sampled IPs.

Usage (from the repository root):
    pip install scipy numpy
    cargo build --release
    python3 bench/scipy_reference.py [--sample 150] [--rtol 1e-8] [--atol 1e-10]
"""
import argparse
import csv
import json
import math
import os
import random
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.integrate import solve_ivp

# The built-in default mission, with tetherdyn's default (modern) Earth constants.
GM, RE = 3.986004418e14, 6378137.0
H, LF, T0, MBAR, V0 = 1.2e6, 2850.0, 0.075, 17.5, 4.0
OMEGA = math.sqrt(GM / (RE + H) ** 3)
ND_T = T0 / (MBAR * LF * OMEGA**2)
ND_V = V0 / (OMEGA * LF)
EPS, T_MAX = 1e-6, 100.0


def rhs(_t, s):
    x, y, z, vx, vy, vz = s
    rho = math.sqrt(x * x + y * y + z * z)
    k = ND_T / rho
    return [vx, vy, vz, 2 * vy + 3 * x - k * x, -2 * vx - k * y, -z - k * z]


def stopped(_t, s):
    return s[0] * s[3] + s[1] * s[4] + s[2] * s[5]


stopped.terminal, stopped.direction = True, -1


def full(_t, s):
    return s[0] ** 2 + s[1] ** 2 + s[2] ** 2 - 1.0


full.terminal, full.direction = True, 1


def initial(theta_deg, phi_deg):
    th, ph = math.radians(theta_deg), math.radians(phi_deg)
    e = [math.cos(ph) * math.cos(th), math.cos(ph) * math.sin(th), math.sin(ph)]
    return [EPS * e[0], EPS * e[1], EPS * e[2], ND_V * e[0], ND_V * e[1], ND_V * e[2]]


def run_scipy(method, ips, rtol, atol):
    out = {}
    t = time.perf_counter()
    for th, ph in ips:
        sol = solve_ivp(rhs, (0.0, T_MAX), initial(th, ph), method=method, rtol=rtol, atol=atol,
                        events=(stopped, full))
        if sol.t_events[1].size:
            s = sol.y_events[1][0]
        elif sol.t_events[0].size:
            s = sol.y_events[0][0]
        else:
            s = sol.y[:, -1]
        out[(th, ph)] = math.sqrt(s[0] ** 2 + s[1] ** 2 + s[2] ** 2)
    return time.perf_counter() - t, out


def run_tetherdyn(binary, threads, reps):
    times, lengths = [], None
    with tempfile.TemporaryDirectory() as d:
        for _ in range(reps):
            cmd = [binary, "map", "--out", d, "--json", "--rtol", str(ARGS.rtol), "--atol", str(ARGS.atol)]
            if threads:
                cmd += ["--threads", str(threads)]
            res = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
            times.append(res["runtime_s"])
            n_traj = res["trajectories_integrated"]
        with open(os.path.join(d, "ips.csv")) as f:
            lengths = {(float(r["theta0_deg"]), float(r["phi0_deg"])): float(r["final_length_fraction"])
                       for r in csv.DictReader(f)}
    return statistics.median(times), n_traj, lengths


def main():
    binary = os.path.join("target", "release", "tetherdyn")
    if not os.path.exists(binary):
        sys.exit("build first: cargo build --release")
    grid = [(-90 + 5 * i, -90 + 5 * j) for i in range(37) for j in range(37)]
    ips = random.Random(2007).sample(grid, ARGS.sample)
    print(f"mission T~0 = {ND_T:.6f}, L~'0 = {ND_V:.6f}; rtol {ARGS.rtol:g}, atol {ARGS.atol:g}; "
          f"SciPy on {len(ips)} sampled IPs, tetherdyn on all 1369")
    rows = []
    ref = None
    for method in ("RK45", "DOP853"):
        dt, res = run_scipy(method, ips, ARGS.rtol, ARGS.atol)
        rows.append((f"SciPy solve_ivp {method}, 1 thread", len(ips) / dt, res))
        if method == "DOP853":
            ref = res
    for threads, label in ((1, "1 thread"), (0, "all threads")):
        dt, n_traj, lengths = run_tetherdyn(binary, threads, 9)
        rows.append((f"tetherdyn map (SIMD lanes), {label}", 1369 / dt, lengths))
        rows[-1] = rows[-1] + (n_traj / dt,)
    base = rows[0][1]
    print()
    print("| engine | IPs per second | ratio to SciPy RK45 | max abs. diff. in L/Lf vs SciPy DOP853 |")
    print("|---|---:|---:|---:|")
    for r in rows:
        diff = max(abs(r[2][ip] - ref[ip]) for ip in ips)
        extra = f" ({r[3]:,.0f} integrated trajectories/s)" if len(r) > 3 else ""
        print(f"| {r[0]} | {r[1]:,.0f}{extra} | {r[1] / base:,.0f}x | {diff:.1e} |")


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--sample", type=int, default=150)
    p.add_argument("--rtol", type=float, default=1e-8)
    p.add_argument("--atol", type=float, default=1e-10)
    ARGS = p.parse_args()
    main()
