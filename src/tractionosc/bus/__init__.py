"""The electric bus digital twin (SPEC §6): parameters + scenario → compiled 55-state model → §9.1 data.

Data flow: :mod:`.build` turns the parameter preset and a :mod:`.scenario` into the parameter
vector; :mod:`.model` assembles the subsystems (:mod:`.chassis`, :mod:`.suspension`, :mod:`.tire`,
:mod:`.drive`, :mod:`.brakes`, :mod:`.controls`, :mod:`.road`) into one right-hand side addressed
through :mod:`.layout`; :mod:`.compiled` appends the engine's integration loop; :class:`.twin.BusTwin`
runs it and returns the dataset; :mod:`.modes`, :mod:`.metrics` and :mod:`.paper` analyse runs.
"""

from .modes import modes as modal_table
from .scenario import load_scenario, scenario_ids
from .twin import BusTwin

__all__ = ["BusTwin", "load_scenario", "modal_table", "scenario_ids"]
