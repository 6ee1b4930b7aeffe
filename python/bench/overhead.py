"""Overhead of `tetherdyn.map()` from Python against the same map through the Rust library, in
one run (median of REPS maps each):

    python python/bench/overhead.py [REPS] [IP_STEP]

Needs the package installed (`pip install ./python`) and cargo (it builds the library's
`map_timing` example in release mode).
"""

import statistics
import subprocess
import sys
import time

import tetherdyn as td

reps = int(sys.argv[1]) if len(sys.argv) > 1 else 200
step = float(sys.argv[2]) if len(sys.argv) > 2 else 5.0
rounds = 5


def library():
    out = subprocess.run(
        ["cargo", "run", "--quiet", "--release", "-p", "tetherdyn-analysis", "--example", "map_timing",
         "--", str(reps), str(step)],
        check=True, capture_output=True, text=True,
    ).stdout.split()
    return float(out[0]), float(out[1])


def python():
    times = []
    for _ in range(reps):
        t = time.perf_counter()
        r = td.map(m, ip_step=step)
        times.append(time.perf_counter() - t)
    return statistics.median(times), r


m = td.Mission()
# Alternate the two, so that a slow phase of the machine hits both; report the median ratio.
ratios, libs, pys = [], [], []
for _ in range(rounds):
    lib_s, lib_ad = library()
    py_s, r = python()
    assert r.ad == lib_ad, (r.ad, lib_ad)  # the same map, bit for bit
    libs.append(lib_s)
    pys.append(py_s)
    ratios.append(py_s / lib_s)
print(f"map of the default mission, {r.n_ips} IPs, median of {reps} maps, {rounds} alternating rounds:")
print(
    f"  library {1e3 * statistics.median(libs):.3f} ms, Python {1e3 * statistics.median(pys):.3f} ms: "
    f"overhead {100 * (statistics.median(ratios) - 1):+.1f} % (rounds: "
    + ", ".join(f"{100 * (x - 1):+.1f}" for x in ratios) + ")"
)
