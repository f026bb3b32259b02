"""Issue 25's new strategies tuned on the preset, unchanged, on twins that differ (docs/validation-suppression.md,
"Judged by nature"): the inertia decoupling at part pedal and the combined strategy's tip-in / tip-out, under the
model errors of :data:`tractionosc.studies.suppression.VARIATIONS` (c_m +-50 %, mass 15 / 19 t, mu 0.3 / 0.9, tyre
vertical and longitudinal stiffness +-30 %, current-loop lag x3).

    python docs/scripts/suppression_robustness.py
"""

from tractionosc.errors import TractionoscError
from tractionosc.studies.suppression import VARIATIONS, compare, variation_overrides

CASES = (("inertia_decoupling", "straight-part-pedal"), ("inertia_decoupling", "turn-part-pedal-dry"),
         ("combined", "tip-in-out-dry"))


def main() -> None:
    print("| strategy | scenario | variation | 3-15 Hz reduction RL / RR | final speed change | ring p-p reduction "
          "(tip-in, tip-out) | 10 % settling on [s] |")
    print("|---|---|---|---|---|---|---|")
    for strategy, sid in CASES:
        for name in VARIATIONS:
            try:
                rows = compare(sid, strategy, overrides=variation_overrides(name, sid), linearise=False,
                               natures=strategy == "combined")
            except TractionoscError as exc:
                print(f"| {strategy} | `{sid}` | {name} | refused: {exc} | | | |")
                continue
            red = " / ".join(f"{100 * r['reduction']:.0f} %" for r in rows)
            r = rows[0]
            loss = 100 * (r["final_speed_on"] / r["final_speed_off"] - 1)
            rings = settle = "—"
            if strategy == "combined":
                rings = ", ".join(f"{100 * (1 - b['peak_to_peak_Nm'] / a['peak_to_peak_Nm']):.0f} %"
                                  for a, b in zip(r["rings_off"], r["rings_on"]))
                settle = ", ".join("> 1" if b["settling_s"] is None else f"{b['settling_s']:.2f}" for b in r["rings_on"])
            print(f"| {strategy} | `{sid}` | {name} | {red} | {loss:+.1f} % | {rings} | {settle} |", flush=True)


if __name__ == "__main__":
    main()
