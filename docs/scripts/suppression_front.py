"""The trade-off front of issue 25, item 4, for every scenario whose final speed measures the cost
(docs/validation-suppression.md, "Judged by nature"; the report draws it for straight-part-pedal and
straight-accel-dry): the damper's gain scanned with and
without the inertia decoupling, the least 3-15 Hz reduction over the driven wheels against the final speed's
change and against the torque held back. Writes docs/figures/suppress-front-every-scenario.png and prints a table.

    python docs/scripts/suppression_front.py [SCENARIO ...]
"""

import sys
from pathlib import Path

from tractionosc.report.suppression_section import front_figure
from tractionosc.studies.suppression import front

FIGURE = Path(__file__).resolve().parents[1] / "figures" / "suppress-front-every-scenario.png"
#: The scenarios whose final speed measures the cost (the others end at rest or spun round).
FORCED = ("straight-part-pedal", "turn-part-pedal-dry", "constant-pedal", "straight-accel-dry", "turn-accel-dry",
          "tcs-slip", "max-accel-slip")


def main(ids: list[str]) -> None:
    points = front(scenarios=ids, progress=lambda sid, strategy: print(f"  {sid} {strategy}", file=sys.stderr))
    print("| scenario | strategy | gain [N·m·s/rad] | least reduction | final speed change | torque held back, peak |")
    print("|---|---|---|---|---|---|")
    for p in points:
        speed = "—" if p["speed_change"] is None else f"{p['speed_change']:+.1f} %"
        print(f"| `{p['scenario']}` | {p['strategy']} | {p['gain']:,.0f} | {100 * p['reduction']:.0f} % | {speed} | "
              f"{100 * p['reserve_share']:.1f} % |")
    front_figure(points, FIGURE)
    print(f"\nfigure: {FIGURE}", file=sys.stderr)


if __name__ == "__main__":
    main(sys.argv[1:] or list(FORCED))
