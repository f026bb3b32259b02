"""A run of the twin and what is measured on it, below the studies and the sweeps that both use them: the
oscillation metric and zones of SPEC §6.2 (:mod:`.metrics`), the driven wheels' columns of a run
(:mod:`.columns`), and a scenario's run with its modal table and metric (:mod:`.twin_run`)."""
