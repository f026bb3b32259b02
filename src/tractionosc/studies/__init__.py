"""Studies of the bus: workflows that run the twin and return results — the paper's §6.2 claims (:mod:`.paper`)
over the runs of :mod:`.runs` and their oscillation metric (:mod:`.metrics`), the nature of their zones
(:mod:`.zone_nature`), the suppression strategies (:mod:`.suppression`), the reported targets (:mod:`.targets`)
and the calibration to them or to a road test (:mod:`.calibrate`), and the detector's checks on simulated onsets
(:mod:`.detector_checks`). The vehicle is :mod:`tractionosc.bus`; the report renders what these return;
sweeps and design maps are :mod:`tractionosc.sweeps`.
"""
