"""Scenario files of the twin (SPEC §6.1): manoeuvre, surface, driver, path, run settings.

A scenario is a TOML file::

    [scenario]
    id = "turn-accel-dry"                 # the name ``tractionosc scenarios list`` shows
    title = "..."; paper = "..."          # what it reproduces
    t_end = "20 s"; initial_speed = "10 km/h"; sample_rate = "200 Hz"
    road_profile = "iso8608"              # or "flat"
    stop_at_standstill = false
    [parameters]                          # overrides of the parameter preset, as --set
    "road.mu" = 0.8
    [driver]
    mode = "profile"                      # table rows [time, pedal, brake]; "speed": rows [time, speed]
    brake_mode = "blended"                # "regen", "mechanical"
    table = [["0 s", 1.0, 0.0]]
    [tire_law]                            # omitted: the .tir file of the preset (see tire_law.py)
    law = "rational"; mu_p = 0.8; s_p = 0.1; fz = "28 kN"
    [brake_law]                           # omitted: Coulomb friction brakes (see brakes.py)
    law = "brake-poly"; k = 1.0; omega1 = "5 rad/s"; omega2 = "9 rad/s"
    [path]                                # omitted: straight ahead
    segments = [{ straight = "10 m" }, { radius = "30 m", angle = "180 deg" }]   # radius > 0: left
    [controllers]                         # optional controllers in chain order (see bus/controllers)
    traction_control = { slip_threshold = 0.1 }   # true: the preset's settings; false: off

Every key is checked; errors name the file and the key. Command-line ``--set`` overrides are
applied after the file's ``[parameters]``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from ..errors import UserInputError
from ..io_utils import path_exists
from ..toml_input import parse_toml
from ..units import to_si
from .layout import BRAKE_MODES, DRIVER_MODES

SCENARIO_PACKAGE = "tractionosc.bus.scenarios"
_SCENARIO_KEYS = {"id", "title", "paper", "description", "t_end", "initial_speed", "sample_rate", "road_profile",
                  "stop_at_standstill", "rtol", "max_step", "preset"}
_DRIVER_KEYS = {"mode", "brake_mode", "table"}
_PATH_KEYS = {"segments"}
PATH_DS = 0.25  # m, spacing of the path polyline
T_END_MAX = 3600.0  # s: an hour of driving (road, path and output arrays stay a few hundred MB)
RATE_MAX = 5000.0  # Hz
#: The result's size, samples × (states + outputs), is bounded as well as its two factors: an hour at
#: 5 kHz is within each limit but is 2.2e9 values (18 GB). 2.5e8 values are 2 GB of float64.
MAX_RESULT_VALUES = 250_000_000


def check_result_size(t_end: float, rate: float, source: str | None = None, field: str = "scenario.sample_rate",
                      values_per_sample: int | None = None) -> None:
    """Refuse, before any work, a run whose result would not fit (the count and the limit said). Without
    ``values_per_sample`` (the layout not known yet) the fixed part of the layout is counted."""
    from .layout import N_FIXED_OUTPUTS, N_FIXED_STATES

    per_sample = values_per_sample or N_FIXED_STATES + N_FIXED_OUTPUTS
    samples = t_end * rate + 1
    values = samples * per_sample
    if values > MAX_RESULT_VALUES:
        raise UserInputError(f"{t_end:g} s at {rate:g} Hz is {samples:.3g} samples × {per_sample} values = "
                             f"{values:.3g} values ({values * 8 / 2**30:.0f} GiB)", source=source, field=field,
                             allowed=f"at most {MAX_RESULT_VALUES:.3g} values: a lower sample_rate or a shorter t_end")


@dataclass(frozen=True)
class Scenario:
    id: str
    title: str
    paper: str
    description: str
    source: str
    text: str
    t_end: float
    initial_speed: float
    sample_rate: float
    road_profile: str
    stop_at_standstill: bool
    rtol: float
    max_step: float
    preset: str
    overrides: Mapping[str, Any]
    driver_mode: str
    brake_mode: str
    table: np.ndarray  # (n, 4): t, pedal, brake, target speed
    segments: tuple[tuple[str, float, float], ...] = field(default_factory=tuple)  # (kind, length/radius, angle)
    tire_law: Any = None  # a tire_law.LawTable, or None for the .tir file
    brake_law: Any = None  # a laws.BrakeTorque (eq. 20), or None for the Coulomb brake
    controllers: Mapping[str, Any] = field(default_factory=dict)  # name → settings table, or None: off

    @property
    def steer(self) -> bool:
        return bool(self.segments)


def scenario_ids() -> list[str]:
    """Ids of the shipped scenario files."""
    return sorted(p.name[:-5] for p in resources.files(SCENARIO_PACKAGE).iterdir() if p.name.endswith(".toml"))


def paper_scenario_ids() -> list[str]:
    """Ids of the shipped scenarios that reproduce a figure or table of the paper (``paper`` names it): the
    report's §6.1 runs. The others (the part-pedal runs and the tip-in of issue 25) judge the strategies."""
    return [sid for sid in scenario_ids() if load_scenario(sid).paper]


def load_scenario(id_or_path: str | Path) -> Scenario:
    """A shipped scenario by id, or a scenario TOML file by path, parsed and checked."""
    name = str(id_or_path)
    if name in scenario_ids() and not path_exists(name):
        text = (resources.files(SCENARIO_PACKAGE) / f"{name}.toml").read_text(encoding="utf-8")
        source = f"scenario {name}"
    else:
        path = Path(name)
        if not path_exists(path):
            raise UserInputError(f"no scenario or file named {name!r}", allowed=", ".join(scenario_ids()))
        from ..io_utils import read_input

        try:
            text = read_input(path, "toml").decode("utf-8")
        except UnicodeDecodeError:
            raise UserInputError("not UTF-8 text: not a TOML file", source=name) from None
        source = name
    raw = parse_toml(text, source)
    return parse_scenario(raw, source=source, text=text)


def _unknown(section: str, given: Mapping[str, Any], allowed: set[str], source: str) -> None:
    extra = sorted(set(given) - allowed)
    if extra:
        raise UserInputError("unknown key", source=source, field=f"{section}.{extra[0]}" if section else extra[0],
                             allowed=", ".join(sorted(allowed)))


def _positive(value: Any, kind: str, source: str, key: str) -> float:
    x = to_si(value, kind, field=key, source=source)
    if not x > 0:
        raise UserInputError(f"must be > 0, got {value!r}", source=source, field=key)
    return x


def parse_scenario(raw: Mapping[str, Any], *, source: str, text: str = "") -> Scenario:
    """A :class:`Scenario` from the TOML of a scenario file; every section and value checked, errors name
    ``source``."""
    _unknown("", raw, {"scenario", "parameters", "driver", "path", "tire_law", "brake_law", "controllers"}, source)
    sc = raw.get("scenario")
    if not isinstance(sc, dict):
        raise UserInputError("missing [scenario] table", source=source, field="scenario")
    _unknown("scenario", sc, _SCENARIO_KEYS, source)
    for key in ("id", "t_end"):
        if key not in sc:
            raise UserInputError("missing key", source=source, field=f"scenario.{key}")
    for name in ("driver", "path", "tire_law", "brake_law"):
        if name in raw and not isinstance(raw[name], dict):
            raise UserInputError("expected a table", source=source, field=name)
    for key in ("id", "title", "paper", "description", "preset"):
        if key in sc and not isinstance(sc[key], str):
            raise UserInputError(f"expected a string, got {type(sc[key]).__name__}", source=source,
                                 field=f"scenario.{key}")
    t_end = _positive(sc["t_end"], "time", source, "scenario.t_end")
    if t_end > T_END_MAX:
        raise UserInputError(f"{sc['t_end']!r} is too long", source=source, field="scenario.t_end",
                             allowed=f"0 < t_end <= {T_END_MAX:g} s")
    speed = to_si(sc.get("initial_speed", 0.0), "speed", field="scenario.initial_speed", source=source)
    if not (np.isfinite(speed) and 0 <= speed <= 40):
        raise UserInputError(f"out of range: {sc.get('initial_speed')!r}", source=source,
                             field="scenario.initial_speed", allowed="0 to 144 km/h")
    rate = _positive(sc.get("sample_rate", 200.0), "frequency", source, "scenario.sample_rate")
    if rate > RATE_MAX:
        raise UserInputError(f"{sc.get('sample_rate')!r} is too high", source=source, field="scenario.sample_rate",
                             allowed=f"0 < sample_rate <= {RATE_MAX:g} Hz")
    check_result_size(t_end, rate, source)
    road_profile = str(sc.get("road_profile", "iso8608"))
    if road_profile not in ("iso8608", "flat"):
        raise UserInputError(f"unknown road profile {road_profile!r}", source=source, field="scenario.road_profile",
                             allowed="iso8608, flat")
    stop = sc.get("stop_at_standstill", False)
    if not isinstance(stop, bool):
        raise UserInputError("expected true or false", source=source, field="scenario.stop_at_standstill")
    rtol = to_si(sc.get("rtol", 1e-5), "dimensionless", field="scenario.rtol", source=source)
    if not 1e-10 <= rtol <= 1e-2:
        raise UserInputError(f"out of range: {rtol}", source=source, field="scenario.rtol", allowed="1e-10 to 1e-2")
    max_step = _positive(sc.get("max_step", 0.005), "time", source, "scenario.max_step")
    overrides = raw.get("parameters", {})
    if not isinstance(overrides, dict):
        raise UserInputError("expected a table of KEY = VALUE", source=source, field="parameters")
    drv = raw.get("driver", {})
    _unknown("driver", drv, _DRIVER_KEYS, source)
    mode = str(drv.get("mode", "profile"))
    if mode not in DRIVER_MODES:
        raise UserInputError(f"unknown driver mode {mode!r}", source=source, field="driver.mode",
                             allowed=", ".join(DRIVER_MODES))
    brake_mode = str(drv.get("brake_mode", "blended"))
    if brake_mode not in BRAKE_MODES:
        raise UserInputError(f"unknown brake mode {brake_mode!r}", source=source, field="driver.brake_mode",
                             allowed=", ".join(BRAKE_MODES))
    table = _driver_table(drv.get("table", [[0.0, 0.0, 0.0]] if mode == "profile" else [[0.0, speed]]),
                          mode, source)
    path = raw.get("path", {})
    _unknown("path", path, _PATH_KEYS, source)
    segments = _segments(path.get("segments", []), source)
    law = None
    if "tire_law" in raw:
        from .tire_law import tabulate

        if not isinstance(raw["tire_law"], dict):
            raise UserInputError("expected a table", source=source, field="tire_law")
        law = tabulate(raw["tire_law"], source=source)
    brake_law = None
    if "brake_law" in raw:
        from ..laws import make_law

        data = dict(raw["brake_law"])
        family = data.pop("law", "brake-poly")
        if family != "brake-poly":
            raise UserInputError(f"brake law {family!r} is not eq. (20)", source=source, field="brake_law.law",
                                 allowed="brake-poly")
        brake_law = make_law("brake-poly", data, source=source, prefix="brake_law")
    controllers = {}
    if "controllers" in raw:
        from .controllers import parse_table

        controllers = parse_table(raw["controllers"], source)
    return Scenario(id=str(sc["id"]), title=str(sc.get("title", sc["id"])), paper=str(sc.get("paper", "")),
                    description=str(sc.get("description", "")), source=source, text=text, t_end=t_end,
                    initial_speed=speed, sample_rate=rate, road_profile=road_profile, stop_at_standstill=stop,
                    rtol=rtol, max_step=max_step, preset=str(sc.get("preset", "ebus-18t")),
                    overrides=dict(overrides), driver_mode=mode, brake_mode=brake_mode, table=table,
                    segments=segments, tire_law=law, brake_law=brake_law, controllers=controllers)


def _driver_table(rows: Any, mode: str, source: str) -> np.ndarray:
    width = 3 if mode == "profile" else 2
    header = "[time, pedal, brake]" if mode == "profile" else "[time, speed]"
    if not isinstance(rows, list) or not rows:
        raise UserInputError(f"expected a list of rows {header}", source=source, field="driver.table")
    out = np.zeros((len(rows), 4))
    for i, row in enumerate(rows):
        key = f"driver.table[{i}]"
        if not isinstance(row, list) or len(row) != width:
            raise UserInputError(f"expected a row {header}", source=source, field=key)
        out[i, 0] = to_si(row[0], "time", field=key, source=source)
        if mode == "profile":
            for j in (1, 2):
                x = to_si(row[j], "dimensionless", field=key, source=source)
                if not 0.0 <= x <= 1.0:
                    raise UserInputError(f"pedal value {row[j]!r} outside 0..1", source=source, field=key)
                out[i, j] = x
        else:
            v = to_si(row[1], "speed", field=key, source=source)
            if not (np.isfinite(v) and 0 <= v <= 40):
                raise UserInputError(f"speed {row[1]!r} out of range", source=source, field=key,
                                     allowed="0 to 144 km/h")
            out[i, 3] = v
    if np.any(np.diff(out[:, 0]) <= 0) or out[0, 0] < 0:
        raise UserInputError("times must start at >= 0 and increase strictly", source=source, field="driver.table")
    return out


def _segments(items: Any, source: str) -> tuple[tuple[str, float, float], ...]:
    if not isinstance(items, list):
        raise UserInputError("expected a list of segments", source=source, field="path.segments")
    out = []
    for i, item in enumerate(items):
        key = f"path.segments[{i}]"
        if not isinstance(item, dict):
            raise UserInputError("expected a table", source=source, field=key)
        if set(item) == {"straight"}:
            out.append(("straight", _positive(item["straight"], "length", source, key), 0.0))
        elif set(item) == {"radius", "angle"}:
            radius = to_si(item["radius"], "length", field=key, source=source)
            angle = _positive(item["angle"], "angle", source, key)
            if not (np.isfinite(radius) and abs(radius) >= 5.0):
                raise UserInputError(f"radius {item['radius']!r} too small", source=source, field=key,
                                     allowed="|radius| >= 5 m (positive: left turn)")
            out.append(("arc", radius, angle))
        else:
            raise UserInputError(f"unknown segment keys {sorted(item)}", source=source, field=key,
                                 allowed="{straight = L} or {radius = R, angle = A}")
    total = sum(a if kind == "straight" else abs(a) * b for kind, a, b in out)
    if total > 1e5:
        raise UserInputError(f"the path is {total / 1e3:.0f} km long", source=source, field="path.segments",
                             allowed="a path of at most 100 km")
    return tuple(out)


def path_polyline(segments, extra_straight: float, ds: float = PATH_DS) -> np.ndarray:
    """Points every ``ds`` of arc length from (0, 0) heading +x, then ``extra_straight`` m straight on."""
    pts = [np.zeros(2)]
    heading = 0.0
    pos = np.zeros(2)
    pieces = list(segments) + [("straight", extra_straight, 0.0)]
    for kind, a, b in pieces:
        length = a if kind == "straight" else abs(a) * b
        n = max(1, int(round(length / ds)))
        step = length / n
        for _ in range(n):
            if kind == "straight":
                pos = pos + step * np.array([np.cos(heading), np.sin(heading)])
            else:
                dpsi = step / a  # signed: left for a > 0
                chord = 2 * abs(a) * np.sin(abs(dpsi) / 2)
                pos = pos + chord * np.array([np.cos(heading + dpsi / 2), np.sin(heading + dpsi / 2)])
                heading += dpsi
            pts.append(pos.copy())
    return np.array(pts)
