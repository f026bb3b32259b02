"""The electric bus digital twin (SPEC §6): parameters + scenario → compiled plant and controllers → §9.1 data.

Data flow: :mod:`.build` turns the parameter preset (with its ``[axles]`` and ``[motors]``, the layout of
:mod:`.layout`) and a :mod:`.scenario` into the parameter vector; :mod:`.plant` assembles the subsystems
(:mod:`.chassis`, :mod:`.suspension`, :mod:`.tire`, :mod:`.drive`, :mod:`.brakes`, :mod:`.road`) into the
plant ``f(t, x, u, p)``; the controllers of :mod:`.controllers` (driver, optional ones such as the traction
control, the powertrain) write ``u``; :mod:`.compiled` composes them in one place and appends the engine's
integration loop; :class:`.twin.BusTwin` runs it and returns the dataset; :mod:`.modes` linearises it. The studies that run
it — the paper's claims, suppression, calibration — are :mod:`tractionosc.studies`.
"""

from .modes import modes as modal_table
from .scenario import load_scenario, scenario_ids
from .twin import BusTwin

__all__ = ["BusTwin", "load_scenario", "modal_table", "scenario_ids"]
