"""What the oscillation costs the drive line (issue 28): rainflow counting that streams
(:mod:`.rainflow`), S–N curves and Miner's rule (:mod:`.sn`), the damage of a torque history against a
component (:mod:`.damage`) and ``tractionosc damage`` for recordings and runs (:mod:`.api`).
docs/validation-fatigue.md gives the methods, their checks and the measured figures."""
