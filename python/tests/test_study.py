"""Python's `study`, `long_study`, `validate` and `grid`'s law and brake: the keyword forms and
rules of the Python layer itself (the CLI comparisons are in test_parity.py)."""

import numpy as np
import pytest

import tetherdyn as td


def test_study_lists_as_text_as_python_lists_and_as_one_number():
    a = td.study(vary_tension="50mN,75mN", ip_step=45)
    b = td.study(vary_tension=["50mN", 0.075], ip_step=45)
    c = td.study(vary_tension=0.05, ip_step=45)
    assert a.rows == b.rows
    assert c.rows == a.rows[:1]
    assert [r["varied"] for r in a.rows] == ["tension", "tension"]
    # Columns as numpy arrays, the same numbers as the rows.
    assert a.ad.tolist() == [r["ad"] for r in a.rows]
    assert a.did_not_finish.dtype == np.int64
    assert "2 rows" in repr(a)
    with pytest.raises(ValueError, match=r"^vary-speed: expected a list of values"):
        td.study(vary_speed={"a": 1})


def test_study_table_2_1_has_the_published_values():
    t = td.study(table_2_1=True, ip_step=45)
    assert len(t.rows) == 9
    assert all(r["published_ad"] is not None and r["varied"] is None for r in t.rows)
    assert t.ad_diff.tolist() == [r["ad"] - r["published_ad"] for r in t.rows]


def test_grid_law_and_brake_keywords():
    small = dict(points=2, ip_step=45)
    k = td.grid(friction_k_nd=0.5, **small)
    assert td.grid(law="quadratic", friction_k_nd=0.5, **small).ad.tolist() == k.ad.tolist()
    assert td.grid(law="constant", **small).ad.tolist() == td.grid(**small).ad.tolist()
    assert k.spec["nd_k"] == 0.5
    s = td.grid(brake="stick-slip", **small)
    assert s.spec["options"]["brake"] == {"brake": "stick-slip", "nd_static_friction": None}
    with pytest.raises(ValueError, match=r"^friction-k-nd: the quadratic law needs"):
        td.grid(law="quadratic", **small)
    with pytest.raises(ValueError, match=r"^friction-k-nd: only used by the quadratic law"):
        td.grid(law="constant", friction_k_nd=0.5, **small)
    with pytest.raises(ValueError, match=r"^law: unknown 'feedback' \(allowed: constant, quadratic\)$"):
        td.grid(law="feedback", **small)
    with pytest.raises(ValueError, match=r"^brake: unknown brake 'sticky'"):
        td.grid(brake="sticky", **small)


def test_long_study_rows_and_runs():
    r = td.long_study(mass_ratios=[0, 0.4], speeds="5m/s", duration="1d")
    assert len(r.rows) == len(r.runs) == 2
    assert [x["index"] for x in r.rows] == [0, 1]
    assert r.mass_ratio.tolist() == [0.0, 0.4]
    for row, run in zip(r.rows, r.runs):
        assert row["outcome"] == run.outcome
        assert run.t_s[-1] == run.summary["event_time_s"]
    with pytest.raises(ValueError, match=r"^long_study: unknown field 'cases'"):
        td.long_study(cases="x.toml")


def test_long_and_long_study_read_a_case_file(tmp_path):
    study = tmp_path / "study.toml"
    study.write_text('duration = "1d"\nmass-ratios = [0, 0.4]\nspeeds = ["5m/s"]\n')
    by_file = td.long_study(case=study)
    assert by_file.rows == td.long_study(mass_ratios=[0, 0.4], speeds="5m/s", duration="1d").rows
    assert by_file.note is None
    case = tmp_path / "case.toml"
    case.write_text('final-length = "3000km"\nspeed = 25\nmodel = "both"\n'
                    '[body]\nname = "x"\ngm_m3_s2 = 3.986e14\nradius_m = 6.378e6\nrotation_period_s = 86164.0\n')
    r = td.long(case=str(case), speed="20m/s")
    assert [x.model for x in r.runs] == ["massless", "bead"]
    assert r.note.startswith("note: case: ") and "gm-m3-s2" in r.note
    same = td.long(final_length="3000km", speed="20m/s", model="both", case=None)
    assert r.runs[0].summary["steps"] != 0 and same.note is None
    with pytest.raises(ValueError, match=r"^case: cannot read"):
        td.long(case=tmp_path / "missing.toml")


def test_validate():
    v = td.validate("table-3-1")
    assert v.passed and [c["name"] for c in v.cases] == ["table-3-1"]
    assert "checks pass" in repr(v)
    with pytest.raises(ValueError, match=r"^case: unknown 'nope'"):
        td.validate(["nope"])


def test_deploy_refuses_a_formulation_with_the_prescribed_law():
    m = td.Mission(law="prescribed", rate=0.5)
    assert td.deploy(m).outcome
    with pytest.raises(ValueError, match=r"^formulation: does not apply to law prescribed"):
        td.deploy(m, formulation="cartesian")
    # The formulation's own check comes first, as on the CLI.
    with pytest.raises(ValueError, match=r"^formulation: unknown 'bogus'"):
        td.deploy(m, formulation="bogus")


def test_ctrl_c_stops_a_long_study():
    # KeyboardInterrupt while the library runs: the run's cancellation token stops it at its next
    # check (between cases and between a run's segments) and the KeyboardInterrupt is raised
    # (the whole study takes about 3 s in a release build).
    import _thread
    import threading
    import time

    timer = threading.Timer(0.2, _thread.interrupt_main)
    timer.start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        td.long_study(model="bead", bead_spacing="10km", mass_ratios="0,0.1,0.2,0.3,0.4",
                      speeds="10m/s,20m/s,30m/s,40m/s")
    timer.join()
    assert time.monotonic() - t0 < 2.0


def test_ctrl_c_stops_a_log_grid_within_a_second():
    # The 101 x 101 log grid takes several seconds; a KeyboardInterrupt while it runs cancels
    # the command's token (the grid stops after the chunk in progress) and is raised, cleanly:
    # a KeyboardInterrupt, not a PanicException.
    import _thread
    import threading
    import time

    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        td.grid(log=True, points=101)
    timer.join()
    assert time.monotonic() - t0 < 0.3 + 1.0


def test_ctrl_c_stops_a_flexible_map():
    import _thread
    import threading
    import time

    m = td.Mission(model="flexible", mass_a="1000kg", mass_b="25kg", length="20km",
                   stiffness="5e4N", altitude="350km", tension="0.02N", speed="2m/s")
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        td.map(m, ip_step=10)
    timer.join()
    assert time.monotonic() - t0 < 0.3 + 1.0
