"""The main job writes its figures and a summary whose measured checks are right."""

import re


def test_reproduce_writes_report(reproduced):
    result, calls = reproduced
    text = result.summary.read_text()
    # laws and tyres (five shipped files: three Chrono, two synthetic MF 6 examples), engine and analysis, bus, the suppression section's before/after figures of the cases
    # that oscillate (≥ 300 N·m off: active damping in two scenarios, the slip controller, the regeneration
    # limiter, the combined strategy's tip-in) and its trade-off front, the design maps (two pairs of keys, active
    # damping off and on), the calibration's spectra and the fatigue section's rainflow matrices and load
    # duration distributions (three scenarios)
    assert len(result.figures) == 20 + 8 + 2 + 6 + 4 + 2 + 1 + 3 and all(p.stat().st_size > 1000 for p in result.figures)
    assert "| 1 | 0.6 | 1 | 1 | 0.2 | 8.06888787" in text  # simulated stick-slip period, exact 8.068887872
    assert "local max at V = 1.00000" in text and "local min at V = 2.00000" in text
    assert "numerical peak μ = 0.800000 at s = 0.10000" in text
    assert "| 10 | braking, wheel locked | full |" in text and "hard / **soft**" in text  # computed, not copied
    assert "l1 = -0.1875 (Guckenheimer–Holmes 2a = -0.1875), supercritical" in text
    assert "| RL | 0.348 | 40 |" in text and "start 0.21 periods after the switch" in text
    # the detector on realistic logs: every case found where there is one, nothing false, car clean
    assert "| step at 12 s of 30 s | 12.00 | yes | 0.60 |" in text and "**no**" not in text
    assert "auto-oscillation): FL 0, FR 0, RL 0, RR 0." in text
    assert "### The metric's zones and the onset detector's, on the same runs" in text
    # the bus section: every scenario, the §6.2 table with computed verdicts
    assert "### What the paper says and what the twin shows (SPEC §6.2)" in text
    for sid in ("turn-accel-dry", "turn-regen-ice", "straight-accel-dry", "urban-route"):
        assert f"figures/bus-{sid}.png" in text
    assert "| `turn-accel-dry` |" in text and "**reproduced**" in text
    assert "Every statement over 8 road profiles" in text and "inner wheel locks first in" in text
    assert "| zones' nature |" in text and "f_torque 5." in text  # peak frequencies with their spread, natures
    # the self-excitation verdict: the corner's Hopf points with l1, the damping along the runs, computed
    assert "## Does the bus self-excite? (SPEC §4 asked of the bus, issue 24)" in text
    assert "(soft)" in text and "**Verdict: no drive-line or axle mode of the bus loses its damping" in text
    # the suppression section: the comparison table with computed reductions, the robustness table, figures
    assert "## Suppressing the oscillations (SPEC §8, issue 11)" in text and "### Robust to model error" in text
    # the slip controller's row; its uncontrolled amplitude is a wheel spinning up, sensitive to the last bit of the
    # vector maths (5,683 N·m on the machines of earlier sessions, 5,684 on this one, before and after issue 29
    # alike): read to 1 %
    off = re.search(r"\| `tcs-slip` \| traction_control \| RL \| ([\d,]+) → ", text)
    assert off and abs(float(off.group(1).replace(",", "")) - 5683.7) < 57, off
    assert text.count("| current-loop lag x3 | `") == 5 + 1 + 2  # active damping, slip controller, limiter
    assert "figures/suppress-traction_control-tcs-slip.png" in text
    # issue 25: the figures by nature of every case, the combined strategy's tip-in, the front over the gain
    assert "### Judged by nature (issue 25)" in text and "figures/suppress-front.png" in text
    assert "| `tip-in-out-dry` | combined | RL |" in text and "figures/suppress-combined-tip-in-out-dry.png" in text
    # the design maps: four, each cell simulated and linearised, and what they say computed from the counts
    assert "## Design maps (SPEC §8, issue 13)" in text and "figures/map-rear-load-mu-ad.png" in text
    assert "| drive.shaft_stiffness × road.mu | on |" in text and "Over the 36 cells: " in text
    # the calibration section: the hidden values found, the brake unidentifiable
    assert "## Calibrating the twin to a road test (issue 12)" in text and "figures/calibration-road-test.png" in text
    assert "| `brake.front_max_torque` [N·m] | preset | 18,000 | 18,000 | — | no: " in text
    assert "| `drive.shaft_stiffness` [N·m/rad] | 160,000 | 120,000 | 15" in text
    assert calls[-1][1] == calls[-1][2]  # progress reached its total
    assert not list(result.outdir.rglob("*.part*"))  # nothing half-written left behind
    # the HTML page beside it: the same sections, every figure interactive (drawn in a browser: test_html_report)
    page = result.html.read_text()
    assert page.count('class="plot"') == len(result.figures) and page.count("<h2 ") == text.count("\n## ")


def test_worked_example_without_the_io_extra(tmp_path, monkeypatch):
    """A plain install (no asammdf/cantools) still gets its report: the MDF example says what is missing."""
    from tractionosc.report.signals_section import worked_example
    from tractionosc.studies import signal_demos

    monkeypatch.setattr(signal_demos, "io_extra_available", lambda: False)
    assert signal_demos.truck_channels() is None
    timebase, car = signal_demos.car_channels()
    demos = signal_demos.SignalDemos(spectra=[], onset=None, evaluation=[], panels=[], car_false_zones={},
                                     car_timebase=timebase, car=car, truck=None)
    path, lines = worked_example(demos, tmp_path / "car.png")
    assert path.exists() and any("needs the io extra" in line for line in lines)
