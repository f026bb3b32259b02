"""Write examples/road-test-straight-accel.csv and its channel map: a road test of the paper's bus made by the
twin itself with hidden values (tractionosc.bus.road_test says which). `tractionosc calibrate` should find them:

    python examples/make_road_test.py
    tractionosc calibrate examples/road-test-straight-accel.csv --scenario straight-accel-dry --t-end 12 \\
        --map examples/road-test-map.toml --free drive.shaft_stiffness --free tire.longitudinal_stiffness
"""

from pathlib import Path

from tractionosc.bus.road_test import HIDDEN, write, write_map  # noqa: F401  (HIDDEN: the truth, for tests)

HERE = Path(__file__).parent


def main(out: Path = HERE / "road-test-straight-accel.csv", seed: int = 1) -> Path:
    """Write the road test (and the map beside the shipped one)."""
    if out.parent == HERE:
        write_map(HERE / "road-test-map.toml")
    return write(out, seed=seed)


if __name__ == "__main__":
    print(main())
