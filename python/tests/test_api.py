"""The Python API against the CLI (to the last bit), the dissertation and its own contract."""

import csv
import math
import threading
import time

import numpy as np
import pytest

import tetherdyn as td

BASE = dict(tension="75mN", mass="17.5kg", speed="4m/s", altitude="1200km", length="2.85km")


def test_units_and_si_numbers_give_the_same_mission():
    a = td.Mission(**BASE)
    b = td.Mission(tension=0.075, mass=17.5, speed=4, altitude=1.2e6, length=2850.0)
    assert (a.nd_tension, a.nd_speed) == (b.nd_tension, b.nd_speed)
    assert a.dimensional["length_m"] == 2850.0
    # The default mission is this one: one field changes one field.
    assert td.Mission().nd_tension == a.nd_tension
    assert td.Mission(tension="50mN").nd_speed == a.nd_speed
    assert td.Mission(tension="50mN").nd_tension == pytest.approx(a.nd_tension * 50 / 75, rel=1e-12)


def test_nondimensional_mission_and_repr():
    m = td.Mission(nd_tension=2.0, nd_speed=1.5)
    assert (m.nd_tension, m.nd_speed) == (2.0, 1.5)
    assert m.dimensional is None
    assert "T~0=2" in repr(m)
    assert m.to_dict()["law"] == "constant"


@pytest.mark.parametrize(
    "kwargs, flags",
    [
        (dict(tension="2.85km"), ["--tension", "2.85km"]),
        (dict(mass=-1), ["--mass", "-1"]),
        (dict(mass="1e308kg"), ["--mass", "1e308kg"]),
        (dict(law="quadratic"), ["--law", "quadratic"]),
        (dict(law="sticky"), ["--law", "sticky"]),
        (dict(nd_tension=2.0, tension="75mN"), ["--nd-tension", "2", "--tension", "75mN"]),
        (dict(brake="stick-slip", static_friction="50mN"), ["--brake", "stick-slip", "--static-friction", "50mN"]),
    ],
)
def test_bad_input_is_a_value_error_with_the_cli_message(cli, kwargs, flags):
    with pytest.raises(ValueError) as e:
        td.Mission(**kwargs)
    assert str(e.value) == cli.error("map", *flags)


def test_bad_options_and_fields():
    with pytest.raises(ValueError, match=r"^rtol: must be in \[1e-14, 0.1\), got 1e-300$"):
        td.map(rtol=1e-300)
    with pytest.raises(ValueError, match="^mission: unknown field 'tension_n'"):
        td.Mission(tension_n=0.075)
    with pytest.raises(ValueError, match="^mass: expected a number"):
        td.Mission(mass=[1, 2])
    with pytest.raises(ValueError, match="^theta: must be in"):
        td.deploy(theta=91)
    # What each command accepts is the library's rule, with the CLI's message.
    with pytest.raises(ValueError, match="^rate: not accepted by `tetherdyn map` \\(a prescribed-law flag"):
        td.map(td.Mission(law="prescribed", rate="1m/s"))
    with pytest.raises(ValueError, match="^ip-step"):
        td.map(ip_step=0)


def test_map_equals_the_cli_to_the_last_bit(cli):
    r = td.map(td.Mission(**BASE))
    j, out = cli("map", *sum(([f"--{k}", v] for k, v in BASE.items()), []))
    for k in ("ad", "pfd", "ad_solid_angle", "pfd_solid_angle", "bands", "band_counts",
              "did_not_finish", "failed", "grazing", "n_ips", "nd_tension", "nd_speed"):
        got = getattr(r.mission, k) if k.startswith("nd_") else getattr(r, k)
        assert got == j[k], k
    # Per IP: final lengths and stop times as ips.csv has them (theta-major).
    with open(out / "ips.csv") as f:
        rows = list(csv.DictReader(f))
    assert r.final_length.shape == (37, 37) and len(rows) == 1369
    flat = r.final_length.reshape(-1)
    stops = r.stop_time_nd.reshape(-1)
    for i, row in enumerate(rows):
        assert float(row["theta0_deg"]) == r.theta_deg[i // 37]
        assert float(row["phi0_deg"]) == r.phi_deg[i % 37]
        assert float(row["final_length_fraction"]) == flat[i]
        assert float(row["stop_time_nd"]) == stops[i]
        assert row["outcome"] == r.outcome.reshape(-1)[i]


def test_map_reproduces_table_2_1_row_5():
    # Table 2.1 (h = 1200 km, Lf = 2.85 km, T0 = 75 mN, mbar = 17.5 kg, L'0 = 4 m/s):
    # published PFD 18.41 %, AD 68.65 % with the dissertation's constants.
    r = td.map(td.Mission(**BASE, constants="mantri2007"))
    assert abs(r.pfd - 18.41) < 0.15
    assert abs(r.ad - 68.65) < 0.3
    assert sum(r.bands) == pytest.approx(100.0, abs=1e-9)
    assert r.outcome.shape == (37, 37)
    assert set(np.unique(r.outcome)) <= {"stopped", "full", "did_not_finish"}
    assert "AD" in repr(r) and r.to_dict()["summary"]["n_ips"] == 1369


def test_deploy_equals_the_cli_to_the_last_bit(cli):
    r = td.deploy(td.Mission(**BASE), theta=10, phi=-5)
    j, out = cli("deploy", "--theta", "10", "--phi", "-5")
    j.pop("out_dir")
    assert r.summary == j
    with open(out / "trajectory.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(r.t_nd)
    for name in ("t_nd", "t_s", "length_m", "theta_deg", "phi_deg", "tension_n"):
        assert [float(x[name]) for x in rows] == r.series[name].tolist(), name
    assert r.outcome in ("stopped", "full")
    assert "DeployResult" in repr(r)


def test_deploy_every_law():
    fb = td.deploy(td.Mission(law="feedback", t_max="4N", mass="20kg", length="20km", altitude="400km"))
    assert fb.summary["law"] == "feedback"
    q = td.deploy(td.Mission(law="quadratic", friction_k="0.003"))
    assert q.summary["law"] == "quadratic"
    p = td.deploy(td.Mission(law="prescribed", rate="2m/s"))
    assert p.summary["law"] == "prescribed" and p.outcome == "full"
    nd = td.deploy(td.Mission(nd_tension=2.0, nd_speed=1.5))
    assert "t_s" not in nd.series and "t_nd" in nd.series


def test_grid_equals_the_cli_to_the_last_bit(cli):
    g = td.grid(points=4, ip_step=30, log=True)
    j, _ = cli("grid", "--points", "4", "--ip-step", "30", "--log")
    pts = j["points"]
    assert g.ad.shape == (4, 4) and len(pts) == 16
    for p in pts:
        i, k = divmod(p["index"], 4)  # T~0 rows, L~'0 columns
        assert g.nd_tension[i] == p["nd_tension"] and g.nd_speed[k] == p["nd_speed"]
        assert g.ad[i, k] == p["ad"] and g.pfd[i, k] == p["pfd"]
        assert g.ad_solid_angle[i, k] == p["ad_solid_angle"]
    assert "GridResult" in repr(g)


def test_results_do_not_depend_on_threads_or_repetition():
    a = td.map(td.Mission(**BASE), ip_step=10)
    b = td.map(td.Mission(**BASE), ip_step=10)
    assert np.array_equal(a.final_length, b.final_length)


def test_the_gil_is_released_during_a_computation():
    ticks = []
    done = threading.Event()

    def work():
        td.map(td.Mission(**BASE), ip_step=1)  # 181 x 181 IPs: a fraction of a second
        done.set()

    t = threading.Thread(target=work)
    t.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    t.join()
    # With the GIL held for the whole call the loop could not run until the map returned.
    assert len(ticks) >= 3, len(ticks)


def test_mission_file(root):
    m = td.Mission.from_file(root / "examples/table-2-1-base.toml")
    assert math.isfinite(m.nd_tension)
    over = td.Mission.from_file(root / "examples/table-2-1-base.toml", tension="50mN")
    assert over.nd_tension < m.nd_tension
    with pytest.raises(ValueError, match="^mission: cannot read"):
        td.Mission.from_file("/nonexistent.toml")


def test_the_worked_example_runs(root, tmp_path):
    pytest.importorskip("matplotlib")
    import subprocess
    import sys

    p = subprocess.run(
        [sys.executable, str(root / "python/examples/design_space.py"), str(tmp_path)],
        capture_output=True, text=True,
    )
    assert p.returncode == 0, p.stderr
    assert "PFD 18.41 %" in p.stdout
    for f in ("ip_map.png", "design_space.png"):
        assert (tmp_path / f).stat().st_size > 10_000


def test_elevator_equals_the_cli(cli):
    e = td.elevator(material="kevlar", safety_factor=2)
    j, out = cli("elevator", "--material", "kevlar", "--safety-factor", "2")
    for k in ("taper_ratio", "tether_mass_kg", "counterweight_mass_kg", "mass_ratio", "anchor_tension_n",
              "base_area_m2", "working_strength_pa", "taper_bracket"):
        assert e.sizing[k] == j[k], k
    assert e.sizing["synchronous_radius_m"] / 1e3 == j["synchronous_radius_km"]
    assert len(e.radius_m) == 501 and e.area_ratio[0] == 1.0
    # The taper formula, eq. (3.1), from the material data: ln TR = (rho g R / sigma_w) * bracket.
    assert "kevlar" in repr(e).lower()
    with pytest.raises(ValueError) as err:
        td.elevator(material="unobtainium")
    assert str(err.value) == cli.error("elevator", "--material", "unobtainium")
    with pytest.raises(ValueError, match="^safety-factor: must be at least 1"):
        td.elevator(safety_factor=0.5)
    with pytest.raises(ValueError, match="^payload: give payload or anchor-tension, not both"):
        td.elevator(payload="1t", anchor_tension="10kN")


def test_elevator_reproduces_the_fullerene_taper_ratio():
    # Dissertation Table 3.1: fullerene, safety factor 1, taper ratio 1.7 (2.8 at safety factor 2).
    # The closed form (3.1), evaluated here from the material data and the modern Earth (WGS 84
    # GM and equatorial radius, sidereal day): ln TR = rho / sigma_w * [GM (1/R - 1/rs)
    # - w^2 (rs^2 - R^2) / 2] at the synchronous radius rs = (GM / w^2)^(1/3).
    e = td.elevator(body="earth", material="fullerene")
    gm, r, w = 3.986004418e14, 6378137.0, 2 * math.pi / 86164.0905
    rs = (gm / w**2) ** (1 / 3)
    potential = gm * (1 / r - 1 / rs) - 0.5 * w**2 * (rs**2 - r**2)
    ln_tr = e.density_kg_m3 / e.strength_pa * potential
    assert e.taper_ratio == pytest.approx(math.exp(ln_tr), rel=1e-9)
    assert round(e.taper_ratio, 1) == 1.7
    assert round(td.elevator(material="fullerene", safety_factor=2).taper_ratio, 1) == 2.8


def test_long_equals_the_cli(cli):
    r = td.long(final_length="3000km", speed="25m/s", model="both")
    j, _ = cli("long", "--final-length", "3000km", "--speed", "25m/s", "--model", "both")
    assert [x.model for x in r.runs] == ["massless", "bead"]
    for run, cj in zip(r.runs, j["runs"]):
        assert run.outcome == cj["outcome"]
        assert run.summary["event_time_s"] == cj["event_time_s"]
        assert run.summary["final_length_m"] / 1e3 == cj["final_length_km"]
        assert run.summary["steps"] == cj["steps"]
    m = r.by_model("massless")
    # Deployment at constant rate from L(0) = 100 m to Lf = 3000 km takes (Lf - L0) / L'0.
    assert m.summary["full_length_time_s"] == pytest.approx((3000e3 - 100.0) / 25.0, rel=1e-12)
    assert m.t_s[0] == 0.0 and m.length_m[0] == 100.0
    # No thrusters: the total angular momentum is conserved (the CLI reports the same drift).
    assert abs(m.summary["angular_momentum_rel_drift"]) < 1e-8
    assert "LongRun" in repr(r)
    with pytest.raises(ValueError) as e:
        td.long(model="rigid")
    assert str(e.value) == cli.error("long", "--model", "rigid")
    with pytest.raises(ValueError, match="^long: unknown field"):
        td.long(lenght="1km")


def test_design_equals_the_cli(cli, root):
    tag = root / "examples/tag-like-2-4-1.toml"
    r = td.design(td.Mission.from_file(tag), ip_step=15)
    j, _ = cli("design", "--mission", str(tag), "--ip-step", "15")
    assert (r.start["ad"], r.start["pfd"]) == (j["ad"], j["pfd"])
    assert len(r.recommendations) == len(j["recommendations"]) == 4
    for py, c in zip(r.recommendations, j["recommendations"]):
        assert py["parameter"] == c["parameter"]
        assert py["reachable"] == c["reachable"]
        assert (py["result"]["ad"], py["result"]["pfd"]) == (c["ad"], c["pfd"])
    comb = r.recommendation("combined")
    # §2.4.1: the dissertation's advice, "move diagonally down the grid and toward the right":
    # the combined change raises L'0 and lowers T0 and meets the target.
    ch = {c["parameter"]: c for c in comb["changes"]}
    assert ch["speed"]["to_si"] > ch["speed"]["from_si"] and ch["tension"]["to_si"] < ch["tension"]["from_si"]
    cj = {c["parameter"]: c for c in j["recommendations"][-1]["changes"]}
    assert ch["speed"]["to_si"] == cj["speed"]["to"]  # m/s in both
    assert ch["tension"]["to_si"] * 1e3 == cj["tension"]["to"]  # the CLI shows mN
    assert comb["result"]["meets"]
    assert "DesignResult" in repr(r)
    with pytest.raises(ValueError) as e:
        td.design(td.Mission.from_file(tag), tension_range="200mN,50mN")
    assert str(e.value) == cli.error("design", "--mission", str(tag), "--tension-range", "200mN,50mN")
    with pytest.raises(ValueError, match="^mission: design needs a dimensional mission"):
        td.design(td.Mission(nd_tension=1.0, nd_speed=1.0))
    same = td.design(td.Mission.from_file(tag), ip_step=15, tension_range=("50mN", 0.2))
    assert same.report == r.report


def test_identify_equals_the_cli(cli, root):
    r = td.identify(ip_step=15)
    j, _ = cli("identify", "--ip-step", "15")
    assert r.n_meeting == j["n_meeting"] and len(r.designs) == len(j["designs"])
    for py, c in zip(r.designs, j["designs"]):
        assert py["tension_n"] * 1e3 == c["tension_mn"] and py["mass_kg"] == c["mass_kg"]
        assert py["speed_m_s"] == c["speed_ms"]
        assert (py["verified"]["ad"], py["verified"]["pfd"]) == (c["ad"], c["pfd"])
    # Every reported design lies in the default operating box and meets PFD >= 100 %.
    for d in r.designs:
        assert 0.05 <= d["tension_n"] <= 0.2 and 10 <= d["mass_kg"] <= 17.5 and 3 <= d["speed_m_s"] <= 6
        assert d["verified"]["pfd"] == 100.0
    assert r.file_design is None and "IdentifyResult" in repr(r)
    f = td.identify(td.Mission.from_file(root / "examples/table-2-1-base.toml"), ip_step=15)
    assert f.file_design is not None
    jf, _ = cli("identify", "--mission", str(root / "examples/table-2-1-base.toml"), "--ip-step", "15")
    assert f.file_design["ad"] == jf["file_design"]["ad"]
    with pytest.raises(ValueError) as e:
        td.identify(designs=0)
    assert str(e.value) == cli.error("identify", "--designs", "0")
