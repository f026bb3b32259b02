"""The largest deviation of every output from MFeval over the stored reference grids (tests/reference/mf6/).

Run from the repository's root: ``python docs/scripts/mf6_deviations.py``. Prints, per output, the largest
|ours − MFeval| over every grid where it is compared, divided by the output's largest magnitude on that grid
(lengths: in metres), and the grid it occurs on; turn-slip M_z and M_zr are compared with MFeval's K_zγr0
put in (docs/validation-tire.md says why).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parents[2]))

from tests.test_mf6_reference import CASES, COLUMNS, LENGTHS, _mfeval_kz_gamma_r0, _ours  # noqa: E402
from tractionosc.laws.pacejka import steady_state  # noqa: E402

worst: dict[str, tuple[float, str]] = {}
for case in CASES:
    name, mode = case.rsplit("_", 1)
    turn_slip = mode.endswith("2")
    ours, _, ref = _ours(case, int(mode))
    if turn_slip:
        original = steady_state.kz_gamma_r0
        steady_state.kz_gamma_r0 = _mfeval_kz_gamma_r0
        patched, _, _ = _ours(case, int(mode), compiled=False)
        steady_state.kz_gamma_r0 = original
    for key, col in COLUMNS.items():
        values = patched[key] if turn_slip and key in ("mz", "residual_moment") else ours[key]
        r = ref[:, col]
        fin = np.isfinite(r)
        d = float(np.max(np.abs(values[fin] - r[fin])))
        rel = d if key in LENGTHS else d / max(float(np.max(np.abs(r[fin]))), 1e-300)
        if rel >= worst.get(key, (-1.0, ""))[0]:
            worst[key] = (rel, case)
print(f"{'output':20s} {'largest deviation':>18s}  grid")
for key, (rel, case) in worst.items():
    unit = " m" if key in LENGTHS else " (rel.)"
    print(f"{key:20s} {rel:16.2e}{unit:7s} {case}")
