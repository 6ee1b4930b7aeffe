"""The figures from Python (``to_png``, ``to_svg``) against the CLI's figure files of the same run:
the same drawing code (tetherdyn-figures), so the same bytes."""

import pytest

import tetherdyn as td

PNG = b"\x89PNG\r\n\x1a\n"

# A quick map: IPs every 30 degrees (7 x 7).
MAP_STEP = 30


def png(path):
    data = path.read_bytes()
    assert data.startswith(PNG) and len(data) > len(PNG), path
    return data


def test_deploy_figure_is_the_clis(cli, tmp_path):
    r = td.deploy(td.Mission(), 10, -5)
    r.to_png(tmp_path / "deploy.png")
    _, out = cli("deploy", "--theta", "10", "--phi", "-5", "--svg")
    assert png(tmp_path / "deploy.png") == png(out / "deploy.png")
    r.to_svg(tmp_path / "deploy.svg")
    assert (tmp_path / "deploy.svg").read_bytes() == (out / "deploy.svg").read_bytes()


def test_deploy_figure_of_a_varying_tension_law(cli, tmp_path):
    # A quadratic law draws L' and the tension too (a taller figure).
    m = td.Mission(law="quadratic", friction_k="0.003")
    r = td.deploy(m, 0, 0)
    r.to_png(tmp_path / "deploy.png")
    _, out = cli("deploy", "--law", "quadratic", "--friction-k", "0.003")
    assert png(tmp_path / "deploy.png") == png(out / "deploy.png")


def test_map_figures_are_the_clis(cli, tmp_path):
    r = td.map(td.Mission(), ip_step=MAP_STEP)
    r.to_png(tmp_path / "map.png")
    r.to_png(tmp_path / "surface.png", surface=True)
    _, out = cli("map", "--ip-step", str(MAP_STEP))
    assert png(tmp_path / "map.png") == png(out / "deployment_map.png")
    assert png(tmp_path / "surface.png") == png(out / "deployment_surface.png")


def test_flexible_map_figure_is_the_clis(cli, tmp_path):
    fast = dict(model="flexible", mass_a="200kg", mass_b="20kg", length="2km", segments=4,
                tension="10mN", speed="2m/s", altitude="350km", linear_density="0.33kg/km")
    r = td.map(td.Mission(**fast), ip_step=90)
    r.to_png(tmp_path / "map.png")
    flags = sum(([f"--{k.replace('_', '-')}", str(v)] for k, v in fast.items()), [])
    _, out = cli("map", *flags, "--ip-step", "90")
    assert png(tmp_path / "map.png") == png(out / "deployment_map.png")


def test_grid_figures_are_the_clis(cli, tmp_path):
    g = td.grid(points=4, ip_step=30, log=True)
    g.to_png(tmp_path / "ad.png")
    g.to_png(tmp_path / "pfd.png", metric="pfd")
    _, out = cli("grid", "--points", "4", "--ip-step", "30", "--log")
    assert png(tmp_path / "ad.png") == png(out / "grid_ad.png")
    assert png(tmp_path / "pfd.png") == png(out / "grid_pfd.png")
    assert png(tmp_path / "ad.png") != png(tmp_path / "pfd.png")


def test_figure_arguments_are_checked(tmp_path):
    g = td.grid(points=2, ip_step=90)
    with pytest.raises(ValueError, match=r"^metric: expected ad or pfd"):
        g.to_png(tmp_path / "x.png", metric="bands")
    with pytest.raises(OSError):
        g.to_png(tmp_path / "no such folder" / "x.png")
    assert not (tmp_path / "x.png").exists()
