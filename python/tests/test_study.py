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
    with pytest.raises(ValueError, match=r"^long_study: unknown field 'case'"):
        td.long_study(case="x.toml")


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
