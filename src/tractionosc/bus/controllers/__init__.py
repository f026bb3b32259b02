"""Controllers of the twin: parts with their own states, parameters and outputs, composed with the plant.

The plant is ``f(t, x, u, p)`` (:func:`tractionosc.bus.plant.plant_into`); the signal vector ``u``
(:data:`tractionosc.bus.layout.U`) is written by a chain of controllers, each a module of this package that
defines

* ``NAME`` — its key in a scenario's ``[controllers]`` table;
* ``ROLE`` — ``"first"`` (the driver), ``"last"`` (the powertrain, which turns the pedals and the other
  controllers' requests into the motor and brake commands) or ``"optional"`` (chosen by the scenario);
* ``SECTION`` — the preset section holding its default parameters, or None; ``Settings`` — the pydantic
  schema of its parameters (what its ``[controllers.NAME]`` table may give), or None;
* ``STATES``, ``OUTPUTS`` — ``(name, per, unit, description)`` with ``per`` ``""`` (one value) or
  ``"motor"`` (one per motor);
* ``auto(bp, scenario)`` — optional: True chooses the controller without a ``[controllers]`` line (the
  driver's response lag chooses itself in speed mode);
* ``parameter_block(settings, ctx)`` — its block of the parameter vector (a NumPy array);
* ``control(t, y, p, c, x, o, u, dy, out)`` — numba-compiled: reads the state ``y`` (ideal sensors), the
  parameters (its own block at ``p[c:]``) and the signals so far; writes signals, the rates of its own states
  ``dy[x:]`` and its outputs ``out[o:]``.

A **sampled** controller (one that runs on the control unit, ``[ecu]``: the traction control, active damping,
the regeneration limiter) also defines ``SAMPLED = True``, ``memory(settings, ctx)`` — the initial contents of its
part of the control unit's memory ``w`` (filter states, the detector's state, pending commands) — and
``sample(t, y, p, c, x, w, m)``, numba-compiled, called at every tick of the unit's clock with its memory at
``w[m:]``: it reads only what the unit measures (:mod:`.ecu`: rotor and wheel speeds, phase currents, the
vehicle-speed estimate) and writes the commands it holds until the next tick into its own states ``y[x:]``
(which its ``control`` keeps constant, rate zero, and applies to the signals) through :func:`.ecu.publish`,
which delays them by the unit's computation delay.

The chain runs the driver, the optional controllers in the order of the ``[controllers]`` table, then the
powertrain; :mod:`tractionosc.bus.compiled` composes it with the plant in one place. Adding a controller is
one module here (found by :func:`registry`), its ``Settings`` schema and a line in the conformance test.
"""

from __future__ import annotations

import importlib
import pkgutil
from dataclasses import dataclass
from functools import lru_cache
from types import ModuleType
from typing import Any, Mapping

import numpy as np

from ...errors import UserInputError


@lru_cache(maxsize=1)
def registry() -> dict[str, ModuleType]:
    """Every controller module of this package by ``NAME``."""
    found = {}
    for info in pkgutil.iter_modules(__path__):
        module = importlib.import_module(f"{__name__}.{info.name}")
        if hasattr(module, "NAME") and hasattr(module, "control"):
            found[module.NAME] = module
    return found


def kinds() -> tuple[str, ...]:
    """Every controller's name, in the order that numbers them: the kind column of the controller table
    (:data:`tractionosc.bus.layout.CONTROLLER_COLS`) holds a controller's index here, by which the one compiled
    chain of :mod:`tractionosc.bus.compiled` dispatches."""
    return tuple(sorted(registry()))


def optional_names() -> list[str]:
    """Names a scenario's ``[controllers]`` table may give."""
    return sorted(n for n, m in registry().items() if m.ROLE == "optional")


@dataclass(frozen=True)
class Choice:
    """One controller of a chain: its module and its validated settings (None for a controller without)."""

    name: str
    module: ModuleType
    settings: Any = None


@dataclass(frozen=True)
class BuildContext:
    """What a controller's parameter block may be built from: the parameters, the scenario, the layout, the
    offsets ``(offset, rows)`` of the tables already in the parameter vector (``"profile"``, ``"path"``) and the
    path's point spacing (m)."""

    params: Any
    scenario: Any
    layout: Any
    tables: Mapping[str, tuple[int, int]]
    path_ds: float


def parse_table(raw: Any, source: str) -> dict[str, dict | None]:
    """A scenario's ``[controllers]`` table → ``{name: settings table}`` for the chosen ones, ``None`` for those
    switched off (``name = false``); names checked against the registry."""
    if not isinstance(raw, dict):
        raise UserInputError("expected a table of controller = true | false | {settings}", source=source,
                             field="controllers")
    out: dict[str, dict | None] = {}
    for name, value in raw.items():
        if name not in optional_names():
            raise UserInputError("unknown controller", source=source, field=f"controllers.{name}",
                                 allowed=", ".join(optional_names()))
        if isinstance(value, bool):
            out[name] = {} if value else None
        elif isinstance(value, dict):
            out[name] = dict(value)
        else:
            raise UserInputError(f"expected true, false or a table of settings, got {value!r}", source=source,
                                 field=f"controllers.{name}")
    return out


def _settings(module: ModuleType, bp, table: Mapping[str, Any] | None, source: str):
    if module.Settings is None:
        if table:
            raise UserInputError("this controller takes no settings", source=source, field=f"controllers.{module.NAME}")
        return None
    from ...params.loader import convert_units, one_line_error
    from pydantic import ValidationError

    values = getattr(bp, module.SECTION).model_dump() if module.SECTION else {}
    values.update(convert_units(dict(table or {}), module.Settings, source, f"controllers.{module.NAME}."))
    try:
        return module.Settings.model_validate(values)
    except ValidationError as exc:
        raise one_line_error(exc, source, prefix=f"controllers.{module.NAME}", model=module.Settings) from None


def chain(bp, scenario) -> list[Choice]:
    """The controllers of a run in chain order: the driver, the optional ones the scenario's ``[controllers]``
    chooses (``name = true`` or a table of settings, which enables it unless the table says ``enabled = false``;
    a controller whose preset section says ``enabled = true``, or whose module's ``auto(bp, scenario)`` says so —
    those first —, is chosen unless the table switches it off), the powertrain."""
    reg = registry()
    table = dict(getattr(scenario, "controllers", {}) or {})
    for name in reversed(optional_names()):  # those that choose themselves go first: they shape the driver's output
        auto = getattr(reg[name], "auto", None)
        if name not in table and auto is not None and auto(bp, scenario):
            table = {name: {}, **table}
    for name in optional_names():
        section = reg[name].SECTION
        if name not in table and section and getattr(getattr(bp, section), "enabled", False):
            table[name] = {}
    out = [Choice(n, m, _settings(m, bp, {}, scenario.source)) for n, m in reg.items() if m.ROLE == "first"]
    for name, settings in table.items():
        if settings is None:
            continue
        module = reg[name]
        if module.Settings is not None and "enabled" in module.Settings.model_fields:
            settings = {"enabled": True, **settings}  # naming it in the table chooses it (unless enabled = false)
        chosen = _settings(module, bp, settings, scenario.source)
        if getattr(chosen, "enabled", True) is False:
            continue
        out.append(Choice(name, module, chosen))
    out += [Choice(n, m, _settings(m, bp, {}, scenario.source)) for n, m in reg.items() if m.ROLE == "last"]
    return out


def parameter_blocks(choices: list[Choice], ctx: BuildContext) -> list[np.ndarray]:
    """Each controller's parameter block, in chain order."""
    return [np.asarray(c.module.parameter_block(c.settings, ctx), float) for c in choices]


def is_sampled(module: ModuleType, settings: Any = None) -> bool:
    """Whether a controller runs on the control unit's clock (see the package docstring); with ``settings``,
    whether it does with them (a module may say so per settings with ``ticks(settings)``: the traction control's
    threshold method is continuous)."""
    if not getattr(module, "SAMPLED", False):
        return False
    return settings is None or not hasattr(module, "ticks") or bool(module.ticks(settings))


def memories(choices: list[Choice], ctx: BuildContext) -> list[np.ndarray]:
    """Each controller's initial part of the control unit's memory, in chain order (empty for a continuous one)."""
    return [np.asarray(c.module.memory(c.settings, ctx), float) if is_sampled(c.module) else np.zeros(0)
            for c in choices]
