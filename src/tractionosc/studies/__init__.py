"""Studies: workflows that run models and return result objects, which the report renders and the command line
prints. Of the bus: the paper's §6.2 claims (:mod:`.paper`) over the runs of :mod:`tractionosc.runs` and their
oscillation metric, the nature of their zones (:mod:`.zone_nature`), the suppression strategies
(:mod:`.suppression`), the reported targets (:mod:`.targets`) and the calibration to them or to a road test
(:mod:`.calibrate`), and the detector's checks on simulated onsets (:mod:`.detector_checks`). The report's own
experiments, one module per section of ``tractionosc reproduce``: :mod:`.engine_demos`, :mod:`.belt_stability`,
:mod:`.signal_demos`, :mod:`.bus_study`, :mod:`.selfexcitation`, :mod:`.suppression_study`,
:mod:`.drive_line_damage`, :mod:`.design_maps`, :mod:`.calibration_study`. The vehicle is
:mod:`tractionosc.bus`; sweeps and the design map's engine are :mod:`tractionosc.sweeps`, which like the studies
make their runs and measure them through :mod:`tractionosc.runs`.
"""
