"""tetherdyn: space tether deployment dynamics from Python.

The same library as the ``tetherdyn`` command line, with the same validation and one-line
messages (bad input raises ``ValueError``; a failed integration raises ``IntegrationError``)
and the same numbers to the last bit. Computations release the GIL and run on the library's
threads; results do not depend on the thread count.

>>> import tetherdyn as td
>>> m = td.Mission(tension="75mN", mass="17.5kg", speed="4m/s", altitude="1200km", length="2.85km")
>>> r = td.map(m)                     # every initial position: AD, PFD, bands, final lengths
>>> round(r.pfd, 2), r.final_length.shape
(18.41, (37, 37))

Quantities are strings with a unit ("75mN", "2.85km") or numbers in SI units (0.075, 2850.0).
A nondimensional mission is ``Mission(nd_tension=2.0, nd_speed=1.5)``. The flexible tether
(``tetherdyn deploy --model flexible``) is ``Mission(model="flexible", mass_a="900kg",
mass_b="25kg", segments=10, ...)``; ``deploy`` and ``map`` run it.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np

from . import _core
from ._core import IntegrationError

__all__ = [
    "Mission",
    "DeployResult",
    "FlexDeployResult",
    "MapResult",
    "GridResult",
    "IntegrationError",
    "deploy",
    "map",
    "grid",
    "elevator",
    "ElevatorResult",
    "long",
    "design",
    "DesignResult",
    "identify",
    "IdentifyResult",
    "study",
    "StudyResult",
    "long_study",
    "LongStudyResult",
    "validate",
    "ValidationResult",
    "LongRun",
    "LongResult",
    "BAND_LABELS",
]

__version__ = _core.__version__

#: The five bands of final length, in the order of ``MapResult.bands``.
BAND_LABELS = ("[0,25)%", "[25,50)%", "[50,75)%", "[75,100)%", "full")

_OUTCOMES = np.array(_core.OUTCOMES)


def _options(rtol, atol, eps, time_limit, formulation, method) -> Dict[str, Any]:
    return {
        "rtol": rtol,
        "atol": atol,
        "eps": eps,
        "time_limit": time_limit,
        "formulation": formulation,
        "method": method,
    }


class Mission:
    """A short-tether mission, validated when it is made.

    Keyword arguments are the CLI's flags in snake_case: ``tension``, ``mass``, ``speed``,
    ``altitude``, ``length`` (strings with units or SI numbers; any not given takes the default
    mission's value, h = 1200 km, Lf = 2.85 km, T0 = 75 mN, mbar = 17.5 kg, L'0 = 4 m/s), or
    ``nd_tension`` and ``nd_speed``; ``constants`` ("earth" or "mantri2007"); the deployer law
    ``law`` ("constant", "quadratic", "feedback", "prescribed") with its parameters
    (``friction_k``, ``feedback_a``, ``t_max``, ``rate``, ``exp_c``, ...) and the brake
    (``brake="stick-slip"``, ``static_friction``). Raises ``ValueError`` with the CLI's
    one-line message for bad input.

    ``model="flexible"`` chooses the flexible tether (docs/flexible.md): it needs ``mass_a`` and
    ``mass_b`` and takes the flexible flags in snake_case (``linear_density``, ``stiffness``,
    ``material``, ``diameter``, ``damping_ratio``, ``segments``, ``perigee``, ``apogee``,
    ``eccentricity``, ``inclination``, ``j2``, ``drag``, ``area_a``, ``area_b``, ``cd_a``, ``cd_b``,
    ``tether_cd``, ``start``, ``stretch``, ``duration``, ``max_duration``, ``sample_interval``);
    the dumbbell refuses them by name (and takes ``mass_a``, ``mass_b`` as mbar).

    The keywords are :attr:`Mission.FIELDS`, the library's field table (the CLI's flags and the
    mission file's keys) in snake_case, and ``file``.
    """

    #: Every keyword a mission takes (besides ``file``): the library's field table, in its order.
    FIELDS = tuple(_core.MISSION_FIELDS)

    def __init__(self, **fields: Any) -> None:
        self._fields = {k: v for k, v in fields.items() if v is not None}
        info, note = _core.resolve_mission(self._fields)
        self._info = json.loads(info)
        #: The deprecation note of an old-style mission file, or None.
        self.note: Optional[str] = note

    @classmethod
    def from_file(cls, path: str, **overrides: Any) -> "Mission":
        """Reads a TOML mission file (the CLI's ``--mission``); keyword fields override it."""
        return cls(file=str(path), **overrides)

    @property
    def fields(self) -> Dict[str, Any]:
        """The fields as given."""
        return dict(self._fields)

    @property
    def label(self) -> str:
        return self._info["label"]

    @property
    def nd_tension(self) -> float:
        """T~0 = T0 / (mbar Lf Omega^2)."""
        return self._info["nd_tension"]

    @property
    def nd_speed(self) -> float:
        """L~'0 = L'0 / (Omega Lf)."""
        return self._info["nd_speed"]

    @property
    def law(self) -> str:
        return self._info["law"]

    @property
    def model(self) -> str:
        """``dumbbell`` or ``flexible``."""
        return self._info.get("model", "dumbbell")

    @property
    def dimensional(self) -> Optional[Dict[str, Any]]:
        """The dimensional mission in SI units (tension_n, mass_kg, ...), or None."""
        return self._info["mission"]

    @property
    def constants(self) -> str:
        return self._info["constants"]

    def to_dict(self) -> Dict[str, Any]:
        return dict(self._info)

    def __repr__(self) -> str:
        return f"Mission({self.label}; T~0={self.nd_tension:.6g}, L~'0={self.nd_speed:.6g})"


class _Run:
    """A run with a ``summary`` dict and a ``series`` dict of numpy arrays: attributes not defined
    on the class are looked up in ``series``, then in ``summary`` (``r.t_s``, ``r.steps``)."""

    summary: Dict[str, Any]
    series: Dict[str, np.ndarray]

    def __getattr__(self, name: str) -> Any:
        series = self.__dict__.get("series", {})
        if name in series:
            return series[name]
        summary = self.__dict__.get("summary", {})
        if name in summary:
            return summary[name]
        raise AttributeError(name)

    def to_dict(self) -> Dict[str, Any]:
        return {"summary": dict(self.summary), "series": {k: v.tolist() for k, v in self.series.items()}}


@dataclass
class DeployResult(_Run):
    """One deployment: ``summary`` (the CLI's ``deploy --json`` without ``out_dir``) and the
    time series as numpy arrays in ``series`` (t_nd, t_s, length_frac, length_m, length_rate_nd,
    length_rate_m_s, theta_deg, phi_deg, theta_rate_nd, phi_rate_nd, tension_nd, tension_n; the
    dimensional ones only for a dimensional mission)."""

    mission: Mission
    summary: Dict[str, Any]
    series: Dict[str, np.ndarray]
    #: The run's (theta, phi, options), for ``to_png`` (which runs the deployment again).
    _figure_args: Optional[Tuple[float, float, Dict[str, Any]]] = field(default=None, repr=False, compare=False)

    @property
    def outcome(self) -> str:
        return self.summary["outcome"]

    @property
    def final_length_fraction(self) -> float:
        return self.summary["final_length_fraction"]

    def to_png(self, path: Union[str, "os.PathLike[str]"]) -> None:
        """Writes the figure of the run (the CLI's ``deploy.png``, byte for byte) to ``path``; the
        deployment is run again (quick, and the same to the last bit)."""
        self._figure(path, svg=False)

    def to_svg(self, path: Union[str, "os.PathLike[str]"]) -> None:
        """Like ``to_png``, as SVG (the CLI's ``deploy.svg``)."""
        self._figure(path, svg=True)

    def _figure(self, path: Any, svg: bool) -> None:
        if self._figure_args is None:
            raise ValueError("path: this DeployResult was not made by tetherdyn.deploy; it has no figure")
        theta, phi, opts = self._figure_args
        _core.deploy_figure(os.fspath(path), self.mission._fields, (theta, phi), opts, svg=svg)

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"DeployResult({s['outcome']} at {100 * s['final_length_fraction']:.4g} % of Lf, "
            f"t~ = {s['stop_time_nd']:.6g}, {len(self.series['t_nd'])} samples)"
        )


@dataclass
class FlexDeployResult(_Run):
    """One flexible run (``deploy`` of a ``Mission(model="flexible", ...)``): ``summary`` (the
    CLI's ``deploy --model flexible --json`` without ``runtime_s`` and ``out_dir``), the samples
    in ``series`` (trajectory.csv's columns: t_s, length_deployed_m, exit_speed_m_s,
    distance_ab_m, theta_deg, phi_deg, tension_a_n, tension_b_n, max_strain, slack_segments,
    nodes, energy_j), every body at every sample in ``nodes`` (t_s, node from A = 0 to B, x_m,
    y_m, z_m in the orbital frame relative to A: nodes.csv) and every link's tension in
    ``links`` (t_s, link from A's = 0, tension_n)."""

    mission: Mission
    summary: Dict[str, Any]
    series: Dict[str, np.ndarray]
    nodes: Dict[str, np.ndarray]
    links: Dict[str, np.ndarray]

    @property
    def outcome(self) -> str:
        return self.summary["outcome"]

    @property
    def final_length_m(self) -> float:
        return self.summary["final_length_m"]

    def shape_at(self, k: int) -> np.ndarray:
        """The bodies' positions (rows A to B; x, y, z in m) at the ``k``-th sample time."""
        times = np.unique(self.nodes["t_s"])
        sel = self.nodes["t_s"] == times[k]
        return np.stack([self.nodes[c][sel] for c in ("x_m", "y_m", "z_m")], axis=1)

    def to_dict(self) -> Dict[str, Any]:
        d = super().to_dict()
        d["nodes"] = {k: v.tolist() for k, v in self.nodes.items()}
        d["links"] = {k: v.tolist() for k, v in self.links.items()}
        return d

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"FlexDeployResult({s['outcome']} at {s['final_length_m']:.6g} m, t = {s['final_time_s']:.6g} s, "
            f"max tension {s['max_tension_n']:.4g} N, {len(self.series['t_s'])} samples)"
        )


@dataclass
class MapResult:
    """A whole IP map: AD, PFD (percent), the solid-angle metrics, the five bands, and per-IP
    arrays over (theta0 rows, phi0 columns): ``final_length`` (L/Lf), ``stop_time_nd`` and
    ``outcome`` (strings)."""

    mission: Mission
    summary: Dict[str, Any]
    theta_deg: np.ndarray
    phi_deg: np.ndarray
    final_length: np.ndarray
    stop_time_nd: np.ndarray
    outcome: np.ndarray
    ip_grid: Dict[str, Any] = field(default_factory=dict)
    options: Dict[str, Any] = field(default_factory=dict)
    #: Flexible maps: the stop time in s and each IP's largest tension in N (else None), and the
    #: model's numbers (segments, mass_a_kg, mass_b_kg, mbar_kg, max_tension_n).
    stop_time_s: Optional[np.ndarray] = None
    max_tension_n: Optional[np.ndarray] = None
    flexible: Optional[Dict[str, Any]] = None

    @property
    def ad(self) -> float:
        return self.summary["ad"]

    @property
    def pfd(self) -> float:
        return self.summary["pfd"]

    @property
    def ad_solid_angle(self) -> float:
        return self.summary["ad_solid_angle"]

    @property
    def pfd_solid_angle(self) -> float:
        return self.summary["pfd_solid_angle"]

    @property
    def bands(self) -> List[float]:
        """Shares of the five bands in percent (see ``BAND_LABELS``)."""
        return list(self.summary["bands"])

    @property
    def band_counts(self) -> List[int]:
        return list(self.summary["band_counts"])

    @property
    def did_not_finish(self) -> int:
        return self.summary["did_not_finish"]

    @property
    def failed(self) -> int:
        return self.summary["failed"]

    @property
    def grazing(self) -> int:
        return self.summary["grazing"]

    @property
    def n_ips(self) -> int:
        return self.summary["n_ips"]

    def to_dict(self) -> Dict[str, Any]:
        return {
            "label": self.mission.label,
            "summary": dict(self.summary),
            "theta_deg": self.theta_deg.tolist(),
            "phi_deg": self.phi_deg.tolist(),
            "final_length": self.final_length.tolist(),
            "stop_time_nd": self.stop_time_nd.tolist(),
            "outcome": self.outcome.tolist(),
            "ip_grid": dict(self.ip_grid),
            "options": dict(self.options),
            **({} if self.flexible is None else {
                "flexible": dict(self.flexible),
                "stop_time_s": self.stop_time_s.tolist(),
                "max_tension_n": self.max_tension_n.tolist(),
            }),
        }

    def to_png(self, path: Union[str, "os.PathLike[str]"], *, surface: bool = False) -> None:
        """Writes the map's figure to ``path``: the bands over the IP plane (the CLI's
        ``deployment_map.png``, byte for byte), or with ``surface`` the deployed length as a 3D
        surface (``deployment_surface.png``)."""
        self._figure(path, surface, svg=False)

    def to_svg(self, path: Union[str, "os.PathLike[str]"], *, surface: bool = False) -> None:
        """Like ``to_png``, as SVG (the CLI's ``deployment_map.svg``, ``deployment_surface.svg``)."""
        self._figure(path, surface, svg=True)

    def _figure(self, path: Any, surface: bool, svg: bool) -> None:
        _core.map_figure(
            os.fspath(path),
            (self.mission.label, json.dumps(self.ip_grid), json.dumps(self.summary)),
            ([float(x) for x in np.ravel(self.final_length)], [str(o) for o in np.ravel(self.outcome)]),
            surface=surface,
            svg=svg,
        )

    def __repr__(self) -> str:
        return (
            f"MapResult({self.mission.label}: AD {self.ad:.2f} %, PFD {self.pfd:.2f} %, "
            f"{self.n_ips} IPs, {self.did_not_finish} did not finish)"
        )


@dataclass
class GridResult:
    """AD and PFD (percent) over a (T~0 rows, L~'0 columns) grid, with the axes."""

    nd_tension: np.ndarray
    nd_speed: np.ndarray
    ad: np.ndarray
    pfd: np.ndarray
    ad_solid_angle: np.ndarray
    pfd_solid_angle: np.ndarray
    did_not_finish: np.ndarray
    grazing: np.ndarray
    spec: Dict[str, Any]

    def to_dict(self) -> Dict[str, Any]:
        d = {k: getattr(self, k).tolist() for k in (
            "nd_tension", "nd_speed", "ad", "pfd", "ad_solid_angle", "pfd_solid_angle",
            "did_not_finish", "grazing")}
        d["spec"] = dict(self.spec)
        return d

    def to_png(self, path: Union[str, "os.PathLike[str]"], *, metric: str = "ad") -> None:
        """Writes the heatmap of ``metric`` (``"ad"`` or ``"pfd"``) to ``path``: the CLI's
        ``grid_ad.png`` or ``grid_pfd.png``, byte for byte."""
        self._figure(path, metric, svg=False)

    def to_svg(self, path: Union[str, "os.PathLike[str]"], *, metric: str = "ad") -> None:
        """Like ``to_png``, as SVG (the CLI's ``grid_ad.svg``, ``grid_pfd.svg``)."""
        self._figure(path, metric, svg=True)

    def _figure(self, path: Any, metric: str, svg: bool) -> None:
        _core.grid_figure(
            os.fspath(path), json.dumps(self.spec), (self.ad.tolist(), self.pfd.tolist()),
            metric=metric, svg=svg,
        )

    def __repr__(self) -> str:
        n, m = self.ad.shape
        return (
            f"GridResult({n} x {m}: T~0 {self.nd_tension[0]:.4g}..{self.nd_tension[-1]:.4g}, "
            f"L~'0 {self.nd_speed[0]:.4g}..{self.nd_speed[-1]:.4g}; AD {self.ad.min():.2f}..{self.ad.max():.2f} %)"
        )


def _ips(ip_step: Any, theta_range: Any, phi_range: Any, keep_going: Any) -> Dict[str, Any]:
    """The IP-grid and failure keywords, grouped as ``_core``'s map-like functions take them."""
    return dict(ip_step=ip_step, theta_range=theta_range, phi_range=phi_range, keep_going=keep_going)


def _mission(mission: Optional[Mission]) -> Mission:
    if mission is None:
        return Mission()
    if not isinstance(mission, Mission):
        raise ValueError(f"mission: expected a tetherdyn.Mission, got {type(mission).__name__}")
    return mission


def deploy(
    mission: Optional[Mission] = None,
    theta: Optional[float] = None,
    phi: Optional[float] = None,
    *,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    eps: Optional[float] = None,
    time_limit: Optional[float] = None,
    formulation: Optional[str] = None,
    method: Optional[str] = None,
) -> Union[DeployResult, FlexDeployResult]:
    """Deploys ``mission`` (default: the built-in mission) from the initial position
    (``theta``, ``phi``) in degrees (default 0, 0; a flexible deployed start: theta 180), like
    ``tetherdyn deploy``; a flexible mission gives a ``FlexDeployResult`` (its options: ``rtol``,
    ``atol``)."""
    m = _mission(mission)
    opts = _options(rtol, atol, eps, time_limit, formulation, method)
    if m.model == "flexible":
        summary, series, nodes, links = _core.flexible_deploy(
            m._fields, opts,
            theta=None if theta is None else float(theta),
            phi=None if phi is None else float(phi),
        )
        return FlexDeployResult(m, json.loads(summary), dict(series), dict(nodes), dict(links))
    theta, phi = float(theta or 0.0), float(phi or 0.0)
    summary, series = _core.deploy(m._fields, theta, phi, opts)
    return DeployResult(m, json.loads(summary), dict(series), _figure_args=(theta, phi, opts))


def map(  # noqa: A001 - mirrors the CLI's `map`
    mission: Optional[Mission] = None,
    *,
    ip_step: Optional[float] = None,
    theta_range: Optional[Tuple[float, float]] = None,
    phi_range: Optional[Tuple[float, float]] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    eps: Optional[float] = None,
    time_limit: Optional[float] = None,
    formulation: Optional[str] = None,
    method: Optional[str] = None,
    keep_going: bool = False,
) -> MapResult:
    """Deploys ``mission`` from every initial position, like ``tetherdyn map``: IPs every
    ``ip_step`` degrees (default 5: 37 x 37) over ``theta_range`` and ``phi_range`` (default
    (-90, 90)). Raises ``IntegrationError`` when an IP's integration fails, unless
    ``keep_going``. A flexible mission runs ``map --model flexible`` (options ``rtol``,
    ``atol``): the same AD, PFD and bands, with ``stop_time_s``, ``max_tension_n`` and
    ``flexible`` set."""
    m = _mission(mission)
    flexible = m.model == "flexible"
    out, arrays = (_core.flexible_map if flexible else _core.map)(
        m._fields,
        _options(rtol, atol, eps, time_limit, formulation, method),
        _ips(ip_step, theta_range, phi_range, keep_going),
    )
    d = json.loads(out)
    extra = {}
    if flexible:
        extra = dict(
            stop_time_s=arrays["stop_time_s"],
            max_tension_n=arrays["max_tension_n"],
            flexible={k: d[k] for k in ("segments", "mass_a_kg", "mass_b_kg", "mbar_kg", "max_tension_n")},
        )
    return MapResult(
        mission=m,
        summary=d["summary"],
        theta_deg=arrays["theta_deg"],
        phi_deg=arrays["phi_deg"],
        final_length=arrays["final_length"],
        stop_time_nd=arrays["stop_time_nd"],
        outcome=_OUTCOMES[arrays["outcome_code"]],
        ip_grid=d["ip_grid"],
        options=d["options"],
        **extra,
    )


def grid(
    *,
    nd_tension_range: Tuple[float, float] = (0.1, 220.0),
    nd_speed_range: Tuple[float, float] = (0.2, 22.0),
    points: Optional[int] = None,
    tension_points: Optional[int] = None,
    speed_points: Optional[int] = None,
    log: bool = False,
    log_tension: bool = False,
    log_speed: bool = False,
    friction_k_nd: Optional[float] = None,
    law: Optional[str] = None,
    brake: Optional[str] = None,
    nd_static_friction: Optional[float] = None,
    ip_step: Optional[float] = None,
    theta_range: Optional[Tuple[float, float]] = None,
    phi_range: Optional[Tuple[float, float]] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    eps: Optional[float] = None,
    time_limit: Optional[float] = None,
    formulation: Optional[str] = None,
    method: Optional[str] = None,
    keep_going: bool = False,
) -> GridResult:
    """AD and PFD over a grid of nondimensional (T~0, L~'0), like ``tetherdyn grid``
    (default 30 x 30 linear; ``log=True, points=101`` gives the log plots). The deployer law is
    constant friction, or quadratic with ``friction_k_nd`` = k~ at every point (``law`` may name
    it: "constant" or "quadratic"); ``brake`` is "locking" (default) or "stick-slip" with
    ``nd_static_friction`` (default T~s = T~0 at each point), as ``--brake`` and
    ``--nd-static-friction``."""
    n = 30 if points is None else points
    spec, arrays = _core.grid(_options(rtol, atol, eps, time_limit, formulation, method), dict(
        nd_tension_range=tuple(nd_tension_range),
        nd_speed_range=tuple(nd_speed_range),
        tension_points=n if tension_points is None else tension_points,
        speed_points=n if speed_points is None else speed_points,
        log_tension=log or log_tension,
        log_speed=log or log_speed,
        friction_k_nd=friction_k_nd,
        ip_step=ip_step,
        theta_range=theta_range,
        phi_range=phi_range,
        keep_going=keep_going,
        law=law,
        brake=brake,
        nd_static_friction=nd_static_friction,
    ))
    return GridResult(spec=json.loads(spec), **{k: arrays[k] for k in (
        "nd_tension", "nd_speed", "ad", "pfd", "ad_solid_angle", "pfd_solid_angle",
        "did_not_finish", "grazing")})


@dataclass
class ElevatorResult:
    """Space-elevator sizing (chapter 3): ``sizing`` (taper ratio, masses, tensions, radii in SI,
    as ``tetherdyn_analysis::elevator::Sizing``; the CLI's ``elevator --json`` has the same
    numbers, lengths there in km), the body and material used, and the taper profile
    (``radius_m``, ``altitude_m``, ``area_ratio`` = A(r)/A(R))."""

    body: str
    material: str
    strength_pa: float
    density_kg_m3: float
    safety_factor: float
    sizing: Dict[str, Any]
    radius_m: np.ndarray
    altitude_m: np.ndarray
    area_ratio: np.ndarray

    @property
    def taper_ratio(self) -> float:
        """A(rs)/A(R), eq. (3.1)."""
        return self.sizing["taper_ratio"]

    def to_dict(self) -> Dict[str, Any]:
        return {
            "body": self.body, "material": self.material, "strength_pa": self.strength_pa,
            "density_kg_m3": self.density_kg_m3, "safety_factor": self.safety_factor,
            "sizing": dict(self.sizing), "radius_m": self.radius_m.tolist(),
            "altitude_m": self.altitude_m.tolist(), "area_ratio": self.area_ratio.tolist(),
        }

    def __repr__(self) -> str:
        return (
            f"ElevatorResult({self.material} on {self.body}, safety factor {self.safety_factor:g}: "
            f"taper ratio {self.taper_ratio:.6g}, tether {self.sizing['tether_mass_kg']:.4g} kg)"
        )


def elevator(
    *,
    body: Optional[str] = None,
    material: Optional[str] = None,
    strength: Any = None,
    density: Any = None,
    safety_factor: Optional[float] = None,
    top_radius: Any = None,
    payload: Any = None,
    anchor_tension: Any = None,
    gm: Any = None,
    radius: Any = None,
    rotation_period: Any = None,
    points: int = 501,
) -> ElevatorResult:
    """Sizes a space elevator like ``tetherdyn elevator``: body (earth, mantri2007, mars, moon;
    ``gm``, ``radius``, ``rotation_period`` override it), material by name or ``strength`` and
    ``density``, ``safety_factor`` (default 1), ``top_radius`` (default the balance radius) and
    ``payload`` (default 1 t) or ``anchor_tension``."""
    fields = dict(body=body, material=material, strength=strength, density=density,
                  safety_factor=safety_factor, top_radius=top_radius, payload=payload,
                  anchor_tension=anchor_tension, gm=gm, radius=radius, rotation_period=rotation_period)
    out, cols = _core.elevator({k: v for k, v in fields.items() if v is not None}, points=points)
    d = json.loads(out)
    return ElevatorResult(
        body=d["body"], material=d["material"], strength_pa=d["strength_pa"],
        density_kg_m3=d["density_kg_m3"], safety_factor=d["safety_factor"], sizing=d["sizing"],
        radius_m=cols["radius_m"], altitude_m=cols["altitude_m"], area_ratio=cols["area_ratio"],
    )


@dataclass
class LongRun(_Run):
    """One long-tether run (chapter 4): ``summary`` (``tetherdyn_analysis::long::RunResult`` in SI:
    outcome, event_time_s, final_length_m, r_min_m, theta_max_rad, tension, ...) and the sampled
    trajectory in ``series`` (t_s, length_m, r_m, nu_rad, theta_rad, length_rate_m_s,
    altitude_a_m, altitude_b_m, angular_momentum_kg_m2_s, energy_j)."""

    summary: Dict[str, Any]
    series: Dict[str, np.ndarray]

    @property
    def model(self) -> str:
        return self.summary["model"]

    @property
    def outcome(self) -> str:
        return self.summary["outcome"]


    def __repr__(self) -> str:
        s = self.summary
        return (
            f"LongRun({s['model']}: {s['outcome']} after {s['event_time_s'] / 86400:.4g} d, "
            f"L = {s['final_length_m'] / 1e3:.6g} km, {len(self.series['t_s'])} samples)"
        )


@dataclass
class LongResult:
    """The runs of one ``long`` call: one per model (``model="both"``: massless, then bead).
    Attributes not found here are the first run's (``r.outcome``, ``r.t_s``, ...)."""

    runs: List[LongRun]
    #: The deprecation note of an old-style case file, or None.
    note: Optional[str] = None

    def by_model(self, model: str) -> LongRun:
        for r in self.runs:
            if r.model == model:
                return r
        raise KeyError(model)

    def __getattr__(self, name: str) -> Any:
        runs = self.__dict__.get("runs")
        if runs:
            return getattr(runs[0], name)
        raise AttributeError(name)

    def to_dict(self) -> Dict[str, Any]:
        return {"runs": [r.to_dict() for r in self.runs]}

    def __repr__(self) -> str:
        return "LongResult(" + "; ".join(repr(r) for r in self.runs) + ")"


def long(*, case: Any = None, **fields: Any) -> LongResult:  # noqa: A001 - mirrors the CLI's `long`
    """Deploys a long tether from high orbit like ``tetherdyn long``: keywords are its flags in
    snake_case (``mass``, ``mass_ratio``, ``speed``, ``initial_length``, ``final_length``,
    ``altitude``, ``eccentricity``, ``start``, ``theta``, ``duration``, ``linear_density``,
    ``bead_spacing``, ``thrust_a``, ``thrust_b``, ``escape_radius``, ``body``, ``rtol``,
    ``samples``, ``model`` = massless | bead | both, ``material``, ``area``); quantities are
    strings with units or SI numbers. ``case``: a TOML case file (``tetherdyn long --case``) under
    the keywords. Raises ``ValueError`` for bad input and ``IntegrationError`` when an
    integration fails."""
    runs, notes = _core.long({k: v for k, v in fields.items() if v is not None},
                             case=None if case is None else str(case))
    return LongResult([LongRun(json.loads(summary), dict(series)) for summary, series in runs],
                      note=notes[0] if notes else None)


@dataclass
class DesignResult:
    """What ``design`` found (``tetherdyn_analysis::short::design::DesignReport``, SI units): ``start``
    (the mission's direct run: ad, pfd, nd_tension, nd_speed, meets), ``target``, ``ranges`` and
    ``recommendations`` (raise L'0, lower T0, raise mbar, then the combined change; each with
    ``reachable``, ``changes`` from/to in SI and its verifying ``result``)."""

    mission: Mission
    report: Dict[str, Any]

    @property
    def start(self) -> Dict[str, Any]:
        return self.report["start"]

    @property
    def recommendations(self) -> List[Dict[str, Any]]:
        return self.report["recommendations"]

    def recommendation(self, parameter: str) -> Dict[str, Any]:
        """The recommendation for "speed", "tension", "mass" or "combined"."""
        for r in self.recommendations:
            if r["parameter"] == parameter:
                return r
        raise KeyError(parameter)

    def to_dict(self) -> Dict[str, Any]:
        return dict(self.report)

    def __repr__(self) -> str:
        reach = [r["parameter"] for r in self.recommendations if r["reachable"]]
        return (
            f"DesignResult(start AD {self.start['ad']:.2f} %, PFD {self.start['pfd']:.2f} %; "
            f"target reachable by: {', '.join(reach) or 'none'})"
        )


def design(
    mission: Optional[Mission] = None,
    *,
    tension_range: Any = None,
    speed_range: Any = None,
    mass_range: Any = None,
    target_pfd: Optional[float] = None,
    target_ad: Optional[float] = None,
    ip_step: Optional[float] = None,
    theta_range: Optional[Tuple[float, float]] = None,
    phi_range: Optional[Tuple[float, float]] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    eps: Optional[float] = None,
    time_limit: Optional[float] = None,
    formulation: Optional[str] = None,
    method: Optional[str] = None,
    keep_going: bool = False,
) -> DesignResult:
    """Adjusts a mission until it meets a deployment target, like ``tetherdyn design``: ranges as
    "MIN,MAX" strings ("50mN,200mN") or (min, max) pairs (strings with units or SI numbers;
    default the dissertation's T0 [50, 200] mN and L'0 [3, 6] m/s, mbar fixed), target
    ``target_pfd`` (default 100) or ``target_ad`` in percent."""
    m = _mission(mission)
    ranges = dict(tension_range=tension_range, speed_range=speed_range, mass_range=mass_range,
                  target_pfd=target_pfd, target_ad=target_ad)
    out = _core.design(
        m._fields,
        _options(rtol, atol, eps, time_limit, formulation, method),
        {k: v for k, v in ranges.items() if v is not None},
        _ips(ip_step, theta_range, phi_range, keep_going),
    )
    return DesignResult(m, json.loads(out))


@dataclass
class IdentifyResult:
    """What ``identify`` found (``tetherdyn_analysis::short::design::IdentifyReport``, SI units):
    ``designs`` ranked (tension_n, mass_kg, speed_m_s, margin and the verifying ``verified`` run),
    the ``subgrid`` over the operating box, ``n_meeting``, and the mission file's own design
    evaluated at this h and Lf (``file_design``, or None)."""

    constants: str
    report: Dict[str, Any]
    file_design: Optional[Dict[str, Any]]

    @property
    def designs(self) -> List[Dict[str, Any]]:
        return self.report["designs"]

    @property
    def n_meeting(self) -> int:
        return self.report["n_meeting"]

    def to_dict(self) -> Dict[str, Any]:
        return {"constants": self.constants, "report": dict(self.report), "file_design": self.file_design}

    def __repr__(self) -> str:
        d = self.designs
        best = (
            f"best T0 {1e3 * d[0]['tension_n']:.4g} mN, mbar {d[0]['mass_kg']:.4g} kg, "
            f"L'0 {d[0]['speed_m_s']:.4g} m/s" if d else "no design meets the target"
        )
        return f"IdentifyResult({len(d)} designs, {self.n_meeting} sub-grid points meet the target; {best})"


def identify(
    mission: Optional[Mission] = None,
    *,
    altitude: Any = None,
    length: Any = None,
    constants: Optional[str] = None,
    tension_range: Any = None,
    speed_range: Any = None,
    mass_range: Any = None,
    target_pfd: Optional[float] = None,
    target_ad: Optional[float] = None,
    subgrid_points: Optional[int] = None,
    designs: Optional[int] = None,
    ip_step: Optional[float] = None,
    theta_range: Optional[Tuple[float, float]] = None,
    phi_range: Optional[Tuple[float, float]] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    eps: Optional[float] = None,
    time_limit: Optional[float] = None,
    formulation: Optional[str] = None,
    method: Optional[str] = None,
    keep_going: bool = False,
) -> IdentifyResult:
    """Chooses design parameters for a new mission from operating ranges, like ``tetherdyn
    identify``: at ``altitude`` (default 1200 km) and ``length`` (default 3 km), T0, mbar and L'0
    inside the ranges (default T0 [50, 200] mN, mbar [10, 17.5] kg, L'0 [3, 6] m/s) meeting the
    target (default PFD 100 %). ``mission`` gives the deployer law (``Mission(law="quadratic",
    friction_k=...)``); a ``Mission.from_file`` also gives h, Lf, the constants and its own design,
    which is evaluated."""
    fields = {} if mission is None else _mission(mission)._fields
    request = dict(altitude=altitude, length=length, constants=constants, tension_range=tension_range,
                   speed_range=speed_range, mass_range=mass_range, target_pfd=target_pfd,
                   target_ad=target_ad, subgrid_points=subgrid_points, designs=designs)
    out = _core.identify(
        fields,
        _options(rtol, atol, eps, time_limit, formulation, method),
        {k: v for k, v in request.items() if v is not None},
        _ips(ip_step, theta_range, phi_range, keep_going),
    )
    d = json.loads(out)
    return IdentifyResult(d["constants"], d["report"], d["file_design"])


# --- study, long_study (parity helper) ---


def _columns(rows: List[Dict[str, Any]]) -> Dict[str, np.ndarray]:
    """The rows' numeric fields as numpy arrays (None -> NaN), the text fields as string arrays."""
    cols: Dict[str, np.ndarray] = {}
    for k in (rows[0] if rows else {}):
        vals = [r[k] for r in rows]
        if all(isinstance(v, str) or v is None for v in vals) and any(isinstance(v, str) for v in vals):
            cols[k] = np.array(["" if v is None else v for v in vals])
        elif all(isinstance(v, int) and not isinstance(v, bool) for v in vals):
            cols[k] = np.array(vals, dtype=np.int64)
        else:
            cols[k] = np.array([np.nan if v is None else v for v in vals], dtype=float)
    return cols


@dataclass
class StudyResult:
    """A parameter study (``tetherdyn study``): ``rows`` are the CLI's ``study --json`` rows
    (study.csv: varied, tension_mn, mass_kg, speed_ms, altitude_km, length_km, nd_tension,
    nd_speed, ad, pfd, ad_solid_angle, pfd_solid_angle, did_not_finish, held, and Table 2.1's
    published values, or with the flexible model the end masses, segments, max_tension_n and the
    dumbbell's AD/PFD of the same mission); ``columns`` the same as numpy arrays."""

    mission: Mission
    rows: List[Dict[str, Any]]
    columns: Dict[str, np.ndarray]

    def __getattr__(self, name: str) -> Any:
        cols = self.__dict__.get("columns", {})
        if name in cols:
            return cols[name]
        raise AttributeError(name)

    def to_dict(self) -> Dict[str, Any]:
        return {"rows": [dict(r) for r in self.rows]}

    def __repr__(self) -> str:
        return f"StudyResult({len(self.rows)} rows around {self.mission.label})"


def study(
    mission: Optional[Mission] = None,
    *,
    table_2_1: bool = False,
    vary_tension: Any = None,
    vary_mass: Any = None,
    vary_mass_a: Any = None,
    vary_mass_b: Any = None,
    vary_speed: Any = None,
    vary_altitude: Any = None,
    vary_length: Any = None,
    ip_step: Optional[float] = None,
    theta_range: Optional[Tuple[float, float]] = None,
    phi_range: Optional[Tuple[float, float]] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    eps: Optional[float] = None,
    time_limit: Optional[float] = None,
    formulation: Optional[str] = None,
    method: Optional[str] = None,
    keep_going: bool = False,
) -> StudyResult:
    """One-at-a-time parameter studies around ``mission``, like ``tetherdyn study``: each
    ``vary_*`` list ("50mN,75mN" or ["50mN", 0.075]) replaces one parameter of the mission in
    turn; ``table_2_1=True`` runs the nine rows of the dissertation's Table 2.1 with the
    published AD and PFD. A flexible mission (``Mission(model="flexible", ...)``) runs
    ``study --model flexible`` (``vary_mass_a``, ``vary_mass_b`` instead of ``vary_mass``;
    options ``rtol``, ``atol``). Raises ``IntegrationError`` when an IP's integration fails,
    unless ``keep_going``."""
    m = _mission(mission)
    vary = dict(vary_tension=vary_tension, vary_mass=vary_mass, vary_mass_a=vary_mass_a,
                vary_mass_b=vary_mass_b, vary_speed=vary_speed, vary_altitude=vary_altitude,
                vary_length=vary_length)
    out = _core.study(
        m._fields,
        _options(rtol, atol, eps, time_limit, formulation, method),
        {k: v for k, v in vary.items() if v is not None},
        _ips(ip_step, theta_range, phi_range, keep_going),
        table_2_1=bool(table_2_1),
    )
    rows = json.loads(out)
    return StudyResult(m, rows, _columns(rows))


@dataclass
class LongStudyResult:
    """A long-tether study (``tetherdyn long-study``): ``rows`` are the CLI's ``--json`` ``cases``
    (summary.csv: index, model, mass_ratio, speed_m_s, eccentricity, altitude_km, theta0_deg,
    outcome, event_time_s, ...), ``columns`` the same as numpy arrays and ``runs`` each case's
    ``LongRun`` (its sampled trajectory, at most the study's trace samples), in index order."""

    rows: List[Dict[str, Any]]
    columns: Dict[str, np.ndarray]
    runs: List[LongRun]
    #: The deprecation note of an old-style study file, or None.
    note: Optional[str] = None

    def __getattr__(self, name: str) -> Any:
        cols = self.__dict__.get("columns", {})
        if name in cols:
            return cols[name]
        raise AttributeError(name)

    def to_dict(self) -> Dict[str, Any]:
        return {"rows": [dict(r) for r in self.rows], "runs": [r.to_dict() for r in self.runs]}

    def __repr__(self) -> str:
        return f"LongStudyResult({len(self.rows)} cases)"


def long_study(
    *,
    model: Optional[str] = None,
    mass_ratios: Any = None,
    speeds: Any = None,
    eccentricities: Any = None,
    altitudes: Any = None,
    thetas: Any = None,
    case: Any = None,
    **fields: Any,
) -> LongStudyResult:
    """Every combination of the lists, like ``tetherdyn long-study``: ``mass_ratios`` (default
    -0.8, -0.4, 0, 0.4, 0.8), ``speeds`` (default 1, 5, 10, 25 m/s), ``eccentricities``,
    ``altitudes`` and ``thetas`` (degrees; default the case's), each "a,b,c" or a list; ``model``
    massless (default) or bead; the other keywords are ``long``'s case fields (``mass``,
    ``final_length``, ``duration``, ``samples``, ...). ``case``: a TOML study file
    (``tetherdyn long-study --case``) under the keywords."""
    lists = dict(model=model, mass_ratios=mass_ratios, speeds=speeds,
                 eccentricities=eccentricities, altitudes=altitudes, thetas=thetas)
    table, runs, notes = _core.long_study(
        {k: v for k, v in fields.items() if v is not None},
        {k: v for k, v in lists.items() if v is not None},
        case=None if case is None else str(case),
    )
    rows = json.loads(table)
    return LongStudyResult(rows, _columns(rows), [LongRun(json.loads(s), dict(c)) for s, c in runs],
                           note=notes[0] if notes else None)


@dataclass
class ValidationResult:
    """The validation report (``tetherdyn validate --json``, validation.json): ``checks``,
    ``failed``, ``unsupported``, ``passed`` and the ``cases`` with every check (quantity,
    expected, computed, tolerance, ...)."""

    report: Dict[str, Any]

    @property
    def passed(self) -> bool:
        return self.report["pass"]

    @property
    def cases(self) -> List[Dict[str, Any]]:
        return self.report["cases"]

    def to_dict(self) -> Dict[str, Any]:
        return dict(self.report)

    def __repr__(self) -> str:
        r = self.report
        return (
            f"ValidationResult({r['checks'] - r['failed'] - r['unsupported']} of {r['checks']} checks pass, "
            f"{r['unsupported']} unsupported, {r['failed']} fail)"
        )


def validate(cases: Optional[List[str]] = None, *, quick: bool = False) -> ValidationResult:
    """Runs the validation cases like ``tetherdyn validate`` (``cases``: names as ``--case``,
    default all; ``quick``: the quick subset, ``--quick``)."""
    if isinstance(cases, str):
        cases = [cases]
    return ValidationResult(json.loads(_core.validate(list(cases or []), quick=quick)))
