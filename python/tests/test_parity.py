"""The parity test (issue 23, item 8): one table of inputs, good and bad, covering every command
and both short-tether models, each run through the three front ends: the CLI (exit code and
the stderr line), the server (`tetherdyn serve` on a free loopback port: HTTP status and the JSON
`error`/`field`) and Python (the exception class and message, or the result).

- Bad input: all three give the same one-line message (the CLI prints ``error: <msg>``, the
  server's ``error``, Python's ``str(exception)``), with the CLI's exit code 2, HTTP 400 and
  ``ValueError``.
- Good input: the numbers are bit-identical (the CLI's ``--json`` and written files, Python's
  results and the server's JSON; every float compared through its shortest round-trip decimal,
  so -0.0 and 0.0 differ).

The server has endpoints for map, deploy and grid of the dumbbell only (docs/serve.md): the rows
with ``server=None`` (the flexible model, study, design, identify, long, long-study, elevator,
validate, and the flexible fields) are compared CLI against Python only. A row whose front ends
disagree today in a layer outside python/ is marked ``xfail(strict=True)`` with the disagreement.

The CLI binary comes from $TETHERDYN_BIN (conftest.py); without it the test fails.
"""

from __future__ import annotations

import csv
import json
import os
import subprocess
import threading
import urllib.error
import urllib.request
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional

import numpy as np
import pytest

import tetherdyn as td

from conftest import ROOT, cli_exe


# --- the three front ends ---------------------------------------------------------------------


def run_cli(args: List[str], good: bool, tmp: str):
    """(exit code, stdout, stderr, output folder) of the CLI run in `tmp`."""
    out = os.path.join(tmp, "out")
    extra = ["--json", "--out", out] if good else []
    p = subprocess.run([str(cli_exe()), *args, *extra], capture_output=True, text=True, cwd=tmp)
    return p.returncode, p.stdout, p.stderr, out


class Server:
    """`tetherdyn serve --port 0`, started once for the module."""

    def __init__(self) -> None:
        self.proc = subprocess.Popen(
            [str(cli_exe()), "serve", "--port", "0", "--threads", "2"],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        line = self.proc.stdout.readline()
        urls = [w for w in line.split() if w.startswith("http://")]
        if not urls:
            self.proc.kill()
            raise RuntimeError(f"tetherdyn serve printed no URL: {line!r} {self.proc.stderr.read()}")
        self.base = urls[0].rstrip("/")
        # Drain stdout so that the server never blocks on a full pipe.
        threading.Thread(target=self.proc.stdout.read, daemon=True).start()

    def post(self, path: str, body: Dict[str, Any]):
        req = urllib.request.Request(
            self.base + path,
            data=json.dumps(body).encode(),
            headers={"Content-Type": "application/json"},
            method="POST",
        )
        try:
            with urllib.request.urlopen(req, timeout=120) as r:
                return r.status, json.loads(r.read())
        except urllib.error.HTTPError as e:
            return e.code, json.loads(e.read())

    def close(self) -> None:
        self.proc.kill()
        self.proc.wait()


@pytest.fixture(scope="module")
def server():
    s = Server()
    yield s
    s.close()


def value(text: str) -> Any:
    """A flag's value as JSON/Python takes it: an integer, a number, or the text as given."""
    for conv in (int, float):
        try:
            return conv(text)
        except ValueError:
            pass
    return text


def flags_to_fields(args: List[str]) -> Dict[str, Any]:
    """`--ip-step 30 --log` -> {"ip-step": 30, "log": True} (the server's fields)."""
    out: Dict[str, Any] = {}
    i = 0
    while i < len(args):
        k = args[i][2:]
        if i + 1 < len(args) and not args[i + 1].startswith("--"):
            out[k] = value(args[i + 1])
            i += 2
        else:
            out[k] = True
            i += 1
    return out


PAIRS = {"theta_range", "phi_range", "nd_tension_range", "nd_speed_range"}
MISSION = set(td._core.MISSION_FIELDS)


def py_call(command: str, args: List[str], py_extra: Dict[str, Any]):
    """The Python call of a CLI command line: mission fields go to `Mission`, the rest to the
    function as keywords in snake_case (ranges of the IP grid and the grid axes as pairs)."""
    kw = {k.replace("-", "_"): v for k, v in flags_to_fields(args).items()}
    for k in PAIRS & kw.keys():
        kw[k] = tuple(float(x) for x in str(kw[k]).split(","))
    kw.update(py_extra)
    if command in ("long", "long-study", "elevator", "grid"):
        fn = {"long": td.long, "long-study": td.long_study, "elevator": td.elevator, "grid": td.grid}[command]
        return fn(**kw)
    if command == "validate":
        return td.validate(kw.pop("case", None), **kw)
    fields = {k: kw.pop(k) for k in list(kw) if k in MISSION and not (command == "identify" and k in ("altitude", "length", "constants"))}
    if "mission" in kw:
        fields["file"] = kw.pop("mission")
    fn = {"map": td.map, "deploy": td.deploy, "study": td.study, "design": td.design, "identify": td.identify}[command]
    return fn(td.Mission(**fields), **kw)


# --- comparing ----------------------------------------------------------------------------------


def exact(x: Any) -> str:
    """A value's exact text: floats by their shortest round-trip decimal (so -0.0 != 0.0)."""
    if isinstance(x, np.ndarray):
        x = x.tolist()
    return json.dumps(x, sort_keys=True)


def same(what: str, a: Any, b: Any) -> None:
    assert exact(a) == exact(b), f"{what}: {exact(a)[:300]} != {exact(b)[:300]}"


def same_keys(what: str, a: Dict[str, Any], b: Dict[str, Any], need: List[str], skip=("runtime_s", "out_dir", "wall_time_s")) -> None:
    """The keys both have (less `skip`) hold the same values; `need` must be among them."""
    common = (a.keys() & b.keys()) - set(skip)
    missing = set(need) - common
    assert not missing, f"{what}: keys {sorted(missing)} missing from one side"
    for k in sorted(common):
        same(f"{what}.{k}", a[k], b[k])


def csv_column(path: str, name: str) -> List[float]:
    with open(path, newline="") as f:
        return [float(r[name]) for r in csv.DictReader(f)]


def check_map(cli, out, py, api):
    same_keys("map summary", cli, py.summary,
              ["ad", "pfd", "ad_solid_angle", "pfd_solid_angle", "bands", "band_counts", "n_ips", "did_not_finish"])
    same("nd_tension", cli["nd_tension"], py.mission.nd_tension)
    same("ip_grid", cli["ip_grid"], py.ip_grid)
    same("final_length", csv_column(os.path.join(out, "ips.csv"), "final_length_fraction"), py.final_length.ravel())
    same("stop_time_nd", csv_column(os.path.join(out, "ips.csv"), "stop_time_nd"), py.stop_time_nd.ravel())
    if py.flexible is not None:
        same_keys("flexible", cli, py.flexible, ["segments", "mbar_kg", "max_tension_n"])
    if api is not None:
        same_keys("map server summary", api["summary"], cli, ["ad", "pfd", "bands", "n_ips", "options", "ip_grid"])
        same("server final_length", [r["final_length_fraction"] for r in api["ips"]], py.final_length.ravel())


def check_deploy(cli, out, py, api):
    skip = ("runtime_s", "out_dir")
    same("deploy summary", {k: v for k, v in cli.items() if k not in skip},
         {k: v for k, v in py.summary.items() if k not in skip})
    traj = os.path.join(out, "trajectory.csv")
    cols = ["t_nd", "length_frac", "theta_deg", "phi_deg", "tension_nd"] if isinstance(py, td.DeployResult) \
        else ["t_s", "length_deployed_m", "theta_deg", "phi_deg", "tension_a_n"]
    for c in cols:
        same(f"trajectory.{c}", csv_column(traj, c), py.series[c])
    if api is not None:
        same("deploy server summary", api["summary"], py.summary)
        for c in cols:
            same(f"server rows.{c}", [r[c] for r in api["rows"]], py.series[c])


def check_grid(cli, out, py, api):
    pts = cli["points"]
    for k in ("ad", "pfd", "ad_solid_angle", "pfd_solid_angle"):
        same(f"grid.{k}", [p[k] for p in pts], py.__dict__[k].ravel())
    # Python's count arrays are floats (GridResult); the counts must be the same numbers.
    same("grid.did_not_finish", [p["did_not_finish"] for p in pts], py.did_not_finish.ravel().astype(int))
    same("nd_tension axis", cli["axes"]["nd_tension"]["values"], py.nd_tension)
    same("nd_speed axis", cli["axes"]["nd_speed"]["values"], py.nd_speed)
    same("grid options", cli["options"], py.spec["options"])
    same("grid nd_k", cli["nd_k"], py.spec["nd_k"])
    if api is not None:
        same("server points", api["points"], pts)
        same("server options", api["options"], cli["options"])


def check_rows(cli, out, py, api):
    same("rows", cli, py.rows)


def check_long_study(cli, out, py, api):
    same("cases", cli["cases"], py.rows)


def check_long(cli, out, py, api):
    runs = cli["runs"] or [cli]
    assert len(runs) == len(py.runs)
    for c, p in zip(runs, py.runs):
        same_keys("long run", c, p.summary, ["outcome", "event_time_s", "steps", "rhs_evals", "angular_momentum_rel_drift"])
        same("final length", c["final_length_km"], p.summary["final_length_m"] / 1e3)
        same("r_min", c["r_min_km"], p.summary["r_min_m"] / 1e3)


def check_elevator(cli, out, py, api):
    same_keys("elevator", cli, py.sizing, ["taper_ratio", "tether_mass_kg", "counterweight_mass_kg", "mass_ratio"])
    same("material", cli["material"]["name"], py.material)
    same("strength", cli["material"]["strength_pa"], py.strength_pa)
    profile = os.path.join(out, "taper_profile.csv")
    same("area_ratio", csv_column(profile, "area_ratio"), py.area_ratio)
    same("radius", csv_column(profile, "radius_km"), py.radius_m / 1e3)


def check_design(cli, out, py, api):
    # The CLI's JSON is its own table (design_tables.rs: units of the flags); Python's the
    # library's DesignReport in SI: the same numbers.
    same_keys("design start", cli, py.start, ["nd_tension", "nd_speed", "ad", "pfd", "did_not_finish"])
    same("meets", cli["meets_target"], py.start["meets"])
    assert len(cli["recommendations"]) == len(py.recommendations)
    for c, p in zip(cli["recommendations"], py.recommendations):
        for k in ("parameter", "reachable", "normalised_change"):
            same(f"recommendation.{k}", c[k], p[k])
        if p["result"] is not None:
            same_keys("recommendation result", c, p["result"], ["ad", "pfd", "nd_tension", "nd_speed"])
        for cc, pc in zip(c["changes"], p["changes"]):
            same("changed parameter", cc["parameter"], pc["parameter"])
            same("normalised", cc["normalised"], pc["normalised"])
            if cc["unit"] == pc["unit_si"]:
                same("from", cc["from"], pc["from_si"])
                same("to", cc["to"], pc["to_si"])


def check_identify(cli, out, py, api):
    for k in ("subgrid", "n_meeting", "rejected_on_verification"):
        same(f"identify.{k}", cli[k], py.report[k])
    assert len(cli["designs"]) == len(py.designs)
    for c, p in zip(cli["designs"], py.designs):
        same("mass", c["mass_kg"], p["mass_kg"])
        same("speed", c["speed_ms"], p["speed_m_s"])
        same("tension", c["tension_mn"], p["tension_n"] * 1e3)
    assert (cli["file_design"] is None) == (py.file_design is None)
    if py.file_design is not None:
        for k in ("nd_tension", "nd_speed", "ad", "pfd"):
            same(f"file_design.{k}", cli["file_design"][k], py.file_design[k])


def check_validate(cli, out, py, api):
    same("validation", cli, py.report)


CHECK = {
    "map": check_map, "deploy": check_deploy, "grid": check_grid, "study": check_rows,
    "long-study": check_long_study, "long": check_long, "elevator": check_elevator,
    "design": check_design, "identify": check_identify,
    "validate": check_validate,
}
ENDPOINT = {"map": "/api/map", "deploy": "/api/deploy", "grid": "/api/grid"}


# --- the table ----------------------------------------------------------------------------------


@dataclass
class Row:
    id: str
    args: List[str]                   # the CLI's command line
    good: bool                        # a result (True) or an input error (False)
    server: bool = True               # also through the server (map, deploy, grid of the dumbbell)
    py: Dict[str, Any] = field(default_factory=dict)  # Python keywords over those of `args`
    xfail: Optional[str] = None       # the disagreement of today, in a layer outside python/


FLEX = ["--model", "flexible", "--mass-a", "200kg", "--mass-b", "20kg", "--length", "2km", "--segments", "4",
        "--tension", "10mN", "--speed", "2m/s", "--altitude", "350km", "--linear-density", "0.33kg/km"]
IP = ["--ip-step", "30"]


def flex(**over: str) -> List[str]:
    """FLEX with some flags' values replaced (`segments="0"`)."""
    out = list(FLEX)
    for k, v in over.items():
        out[out.index("--" + k.replace("_", "-")) + 1] = v
    return out


IPG = ["--ip-step", "45"]
GRID = ["--points", "2", "--ip-step", "45"]
LONG = ["--duration", "1d"]


def example(name: str) -> str:
    return str(ROOT / "examples" / name)


ROWS = [
    # map, dumbbell
    Row("map-default", ["map", *IP], True),
    Row("map-mission", ["map", "--tension", "60mN", "--speed", "3.5", *IP], True),
    Row("map-quadratic", ["map", "--law", "quadratic", "--friction-k", "0.02", *IP], True),
    Row("map-nd", ["map", "--nd-tension", "2", "--nd-speed", "1.5", *IP], True),
    Row("map-stick-slip", ["map", "--brake", "stick-slip", *IP], True),
    Row("map-feedback", ["map", "--law", "feedback", "--t-max", "4N", *IPG], True),
    Row("map-ranges", ["map", "--theta-range", "-60,60", "--phi-range", "0,90", *IP], True),
    Row("map-mantri2007", ["map", "--constants", "mantri2007", *IP], True),
    Row("map-keep-going", ["map", "--keep-going", *IP], True),
    Row("map-mission-file", ["map", "--mission", example("table-2-1-base.toml"), "--tension", "50mN", *IP], True,
        server=False),
    Row("map-mission-file-missing", ["map", "--mission", example("nope.toml")], False, server=False),
    Row("map-bad-tension", ["map", "--tension", "-5mN"], False),
    Row("map-bad-unit", ["map", "--mass", "2.85km"], False),
    Row("map-bad-law", ["map", "--law", "sticky"], False),
    Row("map-bad-ip-step", ["map", "--ip-step", "0"], False),
    Row("map-bad-rtol", ["map", "--rtol", "1e-300"], False),
    Row("map-bad-theta-range", ["map", "--theta-range", "50,10"], False),
    Row("map-both-tensions", ["map", "--nd-tension", "2", "--tension", "75mN"], False),
    Row("map-bad-formulation", ["map", "--formulation", "bogus"], False),
    Row("map-prescribed", ["map", "--law", "prescribed", "--rate", "0.5"], False),
    Row("map-bad-static-friction", ["map", "--brake", "stick-slip", "--static-friction", "50mN"], False),
    Row("map-dumbbell-refuses-segments", ["map", "--segments", "4"], False, server=False),
    Row("map-dumbbell-refuses-segments-server", ["map", "--segments", "4"], False),
    Row("map-bad-model", ["map", "--model", "sticky"], False, server=False),
    # map, flexible
    Row("map-flexible", ["map", *FLEX, "--ip-step", "90"], True, server=False),
    Row("map-flexible-no-mass-b", ["map", "--model", "flexible", "--mass-a", "900kg"], False, server=False),
    Row("map-flexible-eps", ["map", *FLEX, "--eps", "1e-6"], False, server=False),
    Row("map-flexible-segments", ["map", *flex(segments="0")], False, server=False),
    # deploy, dumbbell
    Row("deploy-ip", ["deploy", "--theta", "10", "--phi", "5"], True),
    Row("deploy-quadratic", ["deploy", "--law", "quadratic", "--friction-k", "0.02", "--theta", "20"], True),
    Row("deploy-stick-slip", ["deploy", "--brake", "stick-slip", "--theta", "30"], True),
    Row("deploy-prescribed", ["deploy", "--law", "prescribed", "--rate", "0.5"], True),
    Row("deploy-nd", ["deploy", "--nd-tension", "2", "--nd-speed", "1.5"], True),
    Row("deploy-cartesian", ["deploy", "--formulation", "cartesian", "--theta", "10"], True),
    Row("deploy-feedback", ["deploy", "--law", "feedback", "--t-max", "4N", "--theta", "10"], True),
    Row("deploy-mission-file", ["deploy", "--mission", example("tag-like-2-4-1.toml"), "--theta", "5"], True,
        server=False),
    Row("deploy-prescribed-formulation",
        ["deploy", "--law", "prescribed", "--rate", "0.5", "--formulation", "cartesian"], False),
    Row("deploy-prescribed-bad-formulation",
        ["deploy", "--law", "prescribed", "--rate", "0.5", "--formulation", "bogus"], False),
    Row("deploy-bad-theta", ["deploy", "--theta", "200"], False),
    Row("deploy-bad-speed", ["deploy", "--speed", "-1"], False),
    Row("deploy-bad-method", ["deploy", "--method", "bogus"], False),
    Row("deploy-bad-feedback", ["deploy", "--law", "feedback", "--t-min", "100mN", "--t-max", "50mN"], False),
    # deploy, flexible
    Row("deploy-flexible", ["deploy", *FLEX], True, server=False),
    Row("deploy-flexible-ip", ["deploy", *FLEX, "--theta", "20", "--phi", "10"], True, server=False),
    Row("deploy-flexible-time-limit", ["deploy", *FLEX, "--time-limit", "5"], False, server=False),
    Row("deploy-flexible-no-masses", ["deploy", "--model", "flexible"], False, server=False),
    Row("deploy-flexible-eccentricity", ["deploy", *FLEX, "--eccentricity", "0.95"], False, server=False),
    # grid
    Row("grid-small", ["grid", *GRID], True),
    Row("grid-quadratic", ["grid", *GRID, "--friction-k-nd", "0.5"], True),
    Row("grid-quadratic-law", ["grid", *GRID, "--friction-k-nd", "0.5"], True, py=dict(law="quadratic")),
    Row("grid-stick-slip", ["grid", *GRID, "--brake", "stick-slip"], True),
    Row("grid-stick-slip-fixed", ["grid", *GRID, "--brake", "stick-slip", "--nd-static-friction", "300"], True),
    Row("grid-log", ["grid", "--tension-points", "2", "--speed-points", "3", "--log", "--ip-step", "45"], True),
    Row("grid-bad-points", ["grid", "--points", "0"], False),
    Row("grid-bad-range", ["grid", "--nd-tension-range", "5,1"], False),
    Row("grid-bad-brake", ["grid", "--brake", "sticky"], False),
    Row("grid-static-friction-locking", ["grid", "--nd-static-friction", "5"], False),
    Row("grid-static-friction-low", ["grid", "--brake", "stick-slip", "--nd-static-friction", "1"], False),
    Row("grid-bad-k", ["grid", "--friction-k-nd", "-1"], False),
    # study
    Row("study-tension", ["study", "--vary-tension", "50mN,75mN", *IPG], True, server=False),
    Row("study-speed-mass-quadratic",
        ["study", "--vary-speed", "3m/s,5m/s", "--vary-mass", "10kg", "--law", "quadratic", "--friction-k", "0.02", *IPG],
        True, server=False),
    Row("study-list-values", ["study", "--vary-length", "2km,3km", *IPG], True, server=False,
        py=dict(vary_length=["2km", 3000.0])),
    Row("study-mission-file", ["study", "--mission", example("tag-like-2-4-1.toml"), "--vary-speed", "3m/s,6m/s", *IPG],
        True, server=False),
    Row("study-table-2-1", ["study", "--table-2-1", *IPG], True, server=False),
    Row("study-stick-slip", ["study", "--brake", "stick-slip", "--vary-tension", "50mN", *IPG], True, server=False),
    Row("study-stick-slip-fixed", ["study", "--brake", "stick-slip", "--static-friction", "100mN",
                                   "--vary-tension", "50mN,75mN", *IPG], True, server=False),
    Row("study-flexible", ["study", *FLEX, "--vary-mass-b", "20kg,25kg", "--ip-step", "90"], True, server=False),
    Row("study-no-list", ["study"], False, server=False),
    Row("study-bad-list", ["study", "--vary-tension", "-1mN"], False, server=False),
    Row("study-bad-list-unit", ["study", "--vary-speed", "3kg"], False, server=False),
    Row("study-mass-a-dumbbell", ["study", "--vary-mass-a", "900kg"], False, server=False),
    Row("study-table-and-list", ["study", "--table-2-1", "--vary-speed", "3m/s"], False, server=False),
    Row("study-nondimensional", ["study", "--nd-tension", "2", "--nd-speed", "1.5", "--vary-speed", "3m/s"], False,
        server=False),
    Row("study-feedback", ["study", "--law", "feedback", "--t-max", "4N", "--vary-speed", "3m/s"], False, server=False),
    Row("study-static-friction", ["study", "--brake", "stick-slip", "--static-friction", "80mN",
                                  "--vary-tension", "100mN"], False, server=False),
    Row("study-flexible-vary-mass", ["study", *FLEX, "--vary-mass", "10kg"], False, server=False),
    Row("study-flexible-table", ["study", *FLEX, "--table-2-1"], False, server=False),
    Row("study-flexible-eps", ["study", *FLEX, "--eps", "1e-6", "--vary-speed", "3m/s"], False, server=False),
    # design, identify
    Row("design-default", ["design", *IPG], True, server=False),
    Row("design-bad-range", ["design", "--tension-range", "200mN,50mN"], False, server=False),
    Row("design-bad-target", ["design", "--target-pfd", "150"], False, server=False),
    Row("identify-small", ["identify", "--subgrid-points", "3", *IPG], True, server=False),
    Row("identify-quadratic", ["identify", "--law", "quadratic", "--friction-k", "0.02", "--subgrid-points", "3", *IPG],
        True, server=False),
    Row("identify-file-design", ["identify", "--mission", example("tag-like-2-4-1.toml"), "--subgrid-points", "3", *IPG],
        True, server=False),
    Row("design-mission-file", ["design", "--mission", example("tag-like-2-4-1.toml"), *IPG], True, server=False),
    Row("identify-bad-mass-range", ["identify", "--mass-range", "0kg,1kg"], False, server=False),
    Row("identify-bad-points", ["identify", "--subgrid-points", "1"], False, server=False),
    # long, long-study
    Row("long-massless", ["long", *LONG], True, server=False),
    Row("long-both", ["long", "--model", "both", *LONG], True, server=False),
    Row("long-material", ["long", "--material", "kevlar", *LONG], True, server=False),
    Row("long-bad-mass", ["long", "--mass", "-1"], False, server=False),
    Row("long-bad-model", ["long", "--model", "sticky"], False, server=False),
    Row("long-bad-start", ["long", "--start", "sideways"], False, server=False),
    Row("long-study-small", ["long-study", "--mass-ratios", "0,0.4", "--speeds", "5m/s", *LONG], True, server=False),
    Row("long-study-bead", ["long-study", "--model", "bead", "--mass-ratios", "0", "--speeds", "5", *LONG], True,
        server=False),
    Row("long-study-list-values", ["long-study", "--mass-ratios", "0", "--speeds", "1,5", "--thetas", "0,10", *LONG],
        True, server=False, py=dict(speeds=[1, "5m/s"], thetas=[0.0, 10])),
    Row("long-study-both", ["long-study", "--model", "both"], False, server=False),
    Row("long-study-empty-item", ["long-study", "--mass-ratios", "0,,1"], False, server=False),
    Row("long-study-bad-speed", ["long-study", "--speeds", "fast"], False, server=False),
    Row("long-study-bad-ratio", ["long-study", "--mass-ratios", "2"], False, server=False),
    # elevator
    Row("elevator-default", ["elevator"], True, server=False),
    Row("elevator-kevlar", ["elevator", "--material", "kevlar", "--safety-factor", "2"], True, server=False),
    Row("elevator-points", ["elevator", "--points", "11", "--top-radius", "100000km"], True, server=False),
    Row("elevator-bad-points", ["elevator", "--points", "1"], False, server=False),
    Row("elevator-too-many-points", ["elevator", "--points", "200000"], False, server=False),
    Row("elevator-mars", ["elevator", "--body", "mars", "--safety-factor", "2"], True, server=False),
    Row("elevator-bad-body", ["elevator", "--body", "pluto"], False, server=False),
    Row("elevator-bad-safety", ["elevator", "--safety-factor", "0"], False, server=False),
    # validate
    Row("validate-libration", ["validate", "--case", "libration"], True, server=False),
    Row("validate-table-3-1", ["validate", "--case", "table-3-1", "--quick"], True, server=False),
    Row("validate-bad-case", ["validate", "--case", "nope"], False, server=False),
]


def params():
    out = []
    for r in ROWS:
        marks = [pytest.mark.xfail(strict=True, reason=r.xfail)] if r.xfail else []
        out.append(pytest.param(r, id=r.id, marks=marks))
    return out


def test_the_table_covers_every_command_both_models_and_sixty_inputs():
    commands = {r.args[0] for r in ROWS}
    assert commands == {"map", "deploy", "grid", "study", "design", "identify", "long", "long-study",
                        "elevator", "validate"}
    for c in ("map", "deploy", "study"):
        assert any(r.args[0] == c and "flexible" in r.args for r in ROWS), c
    assert len(ROWS) >= 60
    assert sum(r.good for r in ROWS) >= 25 and sum(not r.good for r in ROWS) >= 25
    assert len({r.id for r in ROWS}) == len(ROWS)
    for r in ROWS:
        assert not r.server or (r.args[0] in ENDPOINT and "flexible" not in r.args), r.id


@pytest.mark.parametrize("row", params())
def test_parity(row: Row, server, tmp_path):
    command, args = row.args[0], row.args[1:]
    code, stdout, stderr, out = run_cli(row.args, row.good, str(tmp_path))
    api = None
    if row.server:
        status, api = server.post(ENDPOINT[command], flags_to_fields(args))
    if row.good:
        assert code == 0, stderr
        cli = json.loads(stdout)
        if api is not None:
            assert status == 200, api
        CHECK[command](cli, out, py_call(command, args, row.py), api)
        return
    # Bad input: exit code 2, HTTP 400, ValueError, and one message line from all three.
    line = stderr.strip()
    assert line.startswith("error: ") and "\n" not in line, line
    msgs = {"cli": line[len("error: "):]}
    with pytest.raises(Exception) as e:
        py_call(command, args, row.py)
    msgs["python"] = str(e.value)
    if api is not None:
        msgs["server"] = api.get("error")
    assert len(set(msgs.values())) == 1, f"the front ends disagree: {msgs}"
    assert code == 2, f"exit {code}: {stderr}"
    assert type(e.value) is ValueError, repr(e.value)
    if api is not None:
        assert status == 400, api
        # The field the message names.
        assert api["field"] == msgs["cli"].split(":", 1)[0], api
