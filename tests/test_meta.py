"""Tests that walk the package (python-control style): every verb, every public function, the README's
tour as written, every option a message suggests, and the signals a user sends."""

from __future__ import annotations

import importlib
import inspect
import json
import os
import pkgutil
import re
import signal
import subprocess
import sys
import time
import tokenize
from pathlib import Path

import pytest
from typer.main import get_command

import tractionosc
from tractionosc.cli import app
from tractionosc.data import recording_path

from .conftest import assert_one_line_error

ROOT = Path(__file__).resolve().parents[1]
EX = ROOT / "examples"
R = recording_path("wheel_speeds.csv").parent


def _leaf_commands(group, path: tuple[str, ...] = ()) -> dict:
    if hasattr(group, "commands"):  # a group (typer vendors its own click: no isinstance on click.Group)
        out = {}
        for name, sub in group.commands.items():
            out.update(_leaf_commands(sub, (*path, name)))
        return out
    return {path: group}


COMMANDS = _leaf_commands(get_command(app))
ALL_OPTIONS = {opt for cmd in COMMANDS.values() for p in cmd.params
               for opt in (*getattr(p, "opts", ()), *getattr(p, "secondary_opts", ()))} | {"--version"}

#: A cheap valid invocation of every verb that has --json ({tmp} is a fresh folder).
JSON_RUNS = {
    ("simulate",): ["simulate", f"{EX}/belt-coulomb.toml", "--t-end", "1", "--out", "{tmp}/o.nc"],
    ("export-fmu",): ["export-fmu", f"{EX}/belt-coulomb.toml", "--out", "{tmp}/m.fmu"],
    ("map",): ["map", "straight-accel-dry", "--x", "road.mu=0.4,0.8", "--y", "drive.shaft_damping=150,300", "--t-end",
               "0.5", "--out", "{tmp}/m.nc"],
    ("scenarios", "list"): ["scenarios", "list"],
    ("modes",): ["modes", "straight-accel-dry"],
    ("nature",): ["nature", "straight-accel-dry"],
    ("sweep",): ["sweep", f"{EX}/sweep-belt-speed.toml", "--no-progress", "--out", "{tmp}/s.nc"],
    ("table",): ["table", "{tmp}/store", "--out", "{tmp}/t.nc"],
    ("analyze",): ["analyze"],
    ("hopf",): ["hopf", f"{EX}/brusselator.toml", "--param", "B", "--range", "1", "3"],
    ("cycles",): ["cycles", f"{EX}/van-der-pol.toml", "--param", "mu", "--range", "-0.5", "0.5", "--max-points", "10"],
    ("psd",): ["psd", f"{R}/wheel_speeds.csv"],
    ("detect",): ["detect", f"{R}/wheel_speeds.csv"],
    ("compare",): ["compare", f"{R}/wheel_speeds.csv", f"{R}/wheel_speeds.csv", "--pair", "FL=FR"],
    ("params", "show"): ["params", "show", "ebus-18t"],
    ("laws", "list"): ["laws", "list"],
    ("tire", "show"): ["tire", "show", "CityBus_Pac02Tire.tir"],
    ("tire", "eval"): ["tire", "eval", "CityBus_Pac02Tire.tir", "--fz", "30000"],
    ("reproduce",): ["reproduce", "--no-progress", "--out", "{tmp}/report"],
    ("rig", "wheel-drum"): ["rig", "wheel-drum", "--slip", "0.05"],
    ("rig", "quarter-car"): ["rig", "quarter-car", "--frequency", "2 Hz"],
    ("rig", "drive-line"): ["rig", "drive-line"],
    ("rig", "cleat"): ["rig", "cleat"],
    ("rig", "links"): ["rig", "links"],
    ("rig", "windup"): ["rig", "windup"],
    ("calibrate",): ["calibrate", f"{EX}/road-test-straight-accel.csv", "--scenario", "straight-accel-dry", "--t-end",
                     "12", "--map", f"{EX}/road-test-map.toml", "--free", "drive.shaft_stiffness", "--no-progress"],
    ("suppress",): ["suppress", "straight-accel-dry", "--strategy", "active_damping", "--t-end", "3", "--no-linearise",
                    "--no-progress"],
    ("damage",): ["damage", f"{EX}/road-test-straight-accel.csv", "--channel", "T_RL", "--duty",
                  f"{EX}/duty-road-test.toml"],
}


#: Commands that make what a verb of JSON_RUNS reads.
SETUP = {("table",): ["sweep", f"{EX}/sweep-belt-speed.toml", "--no-progress", "--out", "{tmp}/store"]}


def _no_nan(text: str):
    raise AssertionError(f"{text} is not JSON")


def _has_json(cmd) -> bool:
    return any("--json" in getattr(p, "opts", ()) for p in cmd.params)


def test_the_walk_finds_every_verb():
    names = {" ".join(p) for p in COMMANDS}
    assert {"reproduce", "simulate", "modes", "sweep", "analyze", "hopf", "cycles", "psd", "detect", "compare",
            "params show", "laws list", "laws plot", "tire show", "tire eval", "tire plot", "scenarios list",
            "rig wheel-drum", "rig quarter-car", "rig drive-line", "suppress", "calibrate", "export-fmu", "map",
            "nature"} <= names
    missing = [" ".join(p) for p, c in COMMANDS.items() if _has_json(c) and p not in JSON_RUNS]
    assert not missing, f"verbs with --json but no sample run here: {missing}"


@pytest.mark.parametrize("path", sorted(COMMANDS), ids=[" ".join(p) for p in sorted(COMMANDS)])
def test_every_verb_has_help_and_refuses_an_unknown_option(cli, path):
    result = cli(*path, "--help")
    assert result.code == 0 and "Usage:" in result.out and result.err == ""
    assert (COMMANDS[path].help or "").strip(), "every verb says what it does"
    assert_one_line_error(cli(*path, "--frobnicate"))


@pytest.mark.parametrize("path", [p for p in sorted(JSON_RUNS) if p != ("reproduce",)],
                         ids=[" ".join(p) for p in sorted(JSON_RUNS) if p != ("reproduce",)])
def test_every_json_verb_prints_valid_json(cli, path, tmp_path):
    if path in SETUP:  # what the verb reads, made first
        assert cli(*[a.replace("{tmp}", str(tmp_path)) for a in SETUP[path]]).code == 0
    args = [a.replace("{tmp}", str(tmp_path)) for a in JSON_RUNS[path]]
    result = cli(*args, "--json")
    assert result.code == 0, result.err
    json.loads(result.out, parse_constant=_no_nan)  # strict JSON: no NaN or Infinity (issue 30)


@pytest.mark.slow
def test_reproduce_json(cli, tmp_path, monkeypatch, reproduced):
    """``reproduce --json`` prints the job's result; the job is the session's one run of it (``reproduced``, whose
    report tests/test_reproduce.py reads), handed to the verb in place of a second run of several minutes: the
    verb passes the folder and the processes asked for, and no progress display."""
    from tractionosc import reproduce

    done, _ = reproduced
    asked = {}

    def job(out, progress=None, processes=None):
        asked.update(out=Path(out), progress=progress, processes=processes)
        return done

    monkeypatch.setattr(reproduce, "run_reproduce", job)
    args = [a.replace("{tmp}", str(tmp_path)) for a in JSON_RUNS[("reproduce",)]]
    result = cli(*args, "--processes", "1", "--json")
    assert result.code == 0, result.err
    printed = json.loads(result.out)
    assert printed["summary"] == str(done.summary) and Path(printed["summary"]).exists()
    assert len(printed["figures"]) == len(done.figures) > 0
    assert asked == {"out": tmp_path / "report", "progress": None, "processes": 1}


def _modules():
    for info in pkgutil.walk_packages(tractionosc.__path__, "tractionosc."):
        if not info.name.endswith("__main__"):  # importing it runs the command line
            yield importlib.import_module(info.name)


def test_every_public_function_and_class_has_a_docstring():
    missing = []
    for mod in _modules():
        for name, obj in vars(mod).items():
            if name.startswith("_") or getattr(obj, "__module__", None) != mod.__name__:
                continue
            if (inspect.isfunction(obj) or inspect.isclass(obj)) and not (obj.__doc__ or "").strip():
                missing.append(f"{mod.__name__}.{name}")
    assert not missing, missing


def _string_literals(path: Path):
    with path.open("rb") as fh:
        for tok in tokenize.tokenize(fh.readline):
            if tok.type == tokenize.STRING:
                yield tok.string


def test_every_option_a_message_suggests_exists():
    """Any ``--option`` in the package's strings (error messages, help, docs) is an option of some verb."""
    suggested = {}
    for path in (ROOT / "src" / "tractionosc").rglob("*.py"):
        for text in _string_literals(path):
            for opt in re.findall(r"(?<![\w-])--[a-z][a-z0-9-]*", text):
                suggested.setdefault(opt, str(path.relative_to(ROOT)))
    unknown = {o: p for o, p in suggested.items() if o not in ALL_OPTIONS}
    assert not unknown, unknown
    assert {"--disorder", "--duplicates", "--nans", "--max-gap", "--set"} <= set(suggested)


def _tour() -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    block = text.split("## A short tour", 1)[1].split("```bash", 1)[1].split("```", 1)[0]
    return [line for line in block.splitlines() if line.strip()]


@pytest.mark.slow
def test_every_command_of_the_readme_tour_runs_as_written(tmp_path):
    """The tour is run line by line as a user pastes it, in a fresh folder beside the examples."""
    for name in ("examples", "src", "benchmarks"):
        (tmp_path / name).symlink_to(ROOT / name)
    lines = _tour()
    assert len(lines) >= 20
    bin_dir = Path(sys.executable).parent
    env = dict(os.environ, PATH=f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}")
    script = "set -eo pipefail\n" + "\n".join(f"echo '>>> {i}'\n{line}" for i, line in enumerate(lines))
    proc = subprocess.run(["bash", "-c", script], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=900)
    done = re.findall(r">>> (\d+)", proc.stdout)
    failed = lines[int(done[-1])] if done else lines[0]
    assert proc.returncode == 0, f"tour line failed: {failed}\n{proc.stderr[-1500:]}"


# ---- signals: Ctrl-C and SIGTERM end any verb at once, leaving nothing ------------------------------
@pytest.fixture(scope="module")
def compiled_runs(tmp_path_factory):
    """Both runs once, briefly, so that their compiled code is cached: the test measures the answer to
    a signal during the run, not the time a cold start spends inside LLVM (where a signal also waits)."""
    out = tmp_path_factory.mktemp("warm") / "o.nc"
    for args in (["simulate", f"{EX}/belt-stribeck.toml", "--t-end", "1"],
                 ["simulate", "straight-accel-dry", "--t-end", "0.2", "--no-progress"]):
        subprocess.run([sys.executable, "-m", "tractionosc", *args, "--out", str(out)], check=True,
                       capture_output=True, timeout=600)


def _caught_signals(pid: int) -> int:
    """The process's mask of caught signals (Linux ``/proc/PID/status`` SigCgt), 0 if it is gone."""
    try:
        text = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return 0
    return int(re.search(r"^SigCgt:\s*([0-9a-f]+)", text, re.M).group(1), 16)


def _cpu_seconds(pid: int) -> float:
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _wait_until(proc, ready, what: str, timeout: float = 120.0) -> None:
    deadline = time.monotonic() + timeout
    while not ready():
        assert proc.poll() is None, f"the run ended before the signal ({what}): make it longer"
        assert time.monotonic() < deadline, f"not {what} after {timeout} s"
        time.sleep(0.01)


def _run_and_signal(args, out, sig, *, inherit_ignored: bool, moment: str, env=None):
    """Start the command with SIGINT inherited ignored or default (set explicitly: the suite itself may
    run where it is ignored), wait for the sign of readiness, send ``sig``; (status, stderr, seconds)."""
    def dispositions():
        signal.signal(signal.SIGINT, signal.SIG_IGN if inherit_ignored else signal.SIG_DFL)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)

    # -X faulthandler: should the run not end, SIGABRT makes it print where every thread is
    proc = subprocess.Popen([sys.executable, "-X", "faulthandler", "-m", "tractionosc", *args, "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=dispositions,
                            env=env)
    try:
        bits = (1 << (signal.SIGINT - 1)) | (1 << (signal.SIGTERM - 1))
        _wait_until(proc, lambda: _caught_signals(proc.pid) & bits == bits, "handling signals")
        if moment == "running":  # its imports and compiled-code loading done: integrating (or compiling, cold)
            start = _cpu_seconds(proc.pid)
            _wait_until(proc, lambda: _cpu_seconds(proc.pid) - start > 4.0, "4 s of CPU into the run")
        sent = time.monotonic()
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        proc.send_signal(signal.SIGABRT)
        try:
            _, err = proc.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            proc.kill()
            err = "(no dump)"
        pytest.fail(f"the process did not end after the signal; where it was:\n{err[-4000:]}")
    finally:
        if proc.poll() is None:
            proc.kill()
    return proc.returncode, err, time.monotonic() - sent


SIGNAL_CASES = [pytest.param(signal.SIGTERM, 143, "terminated", False, id="term"),
                pytest.param(signal.SIGINT, 130, "interrupted", False, id="int"),
                pytest.param(signal.SIGINT, 130, "interrupted", True, id="int-inherited-ignored")]
SIGNAL_RUNS = [pytest.param(["simulate", f"{EX}/belt-stribeck.toml", "--t-end", "400000"], id="belt"),  # 40 M samples
               pytest.param(["simulate", "straight-accel-dry", "--t-end", "3600", "--no-progress"], id="bus")]


def _assert_ended_cleanly(status, err, elapsed, code, word, folder):
    assert status == code, (status, err[-2000:])
    assert elapsed < 2.5, elapsed
    assert err.strip().splitlines() == [f"tractionosc: {word}"], err[-2000:]
    assert list(folder.iterdir()) == []  # no result, no temporary file


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="readiness is read from Linux /proc")
@pytest.mark.parametrize("moment", ["early", "running"])
@pytest.mark.parametrize("sig,code,word,ignored", SIGNAL_CASES)
@pytest.mark.parametrize("args", SIGNAL_RUNS)
def test_signals_end_a_run_within_a_second_or_two(compiled_runs, tmp_path, args, sig, code, word, ignored, moment):
    """At once after the handlers are installed (imports under way) and 4 CPU-seconds into the run."""
    status, err, elapsed = _run_and_signal(args, tmp_path / "o.nc", sig, inherit_ignored=ignored, moment=moment)
    _assert_ended_cleanly(status, err, elapsed, code, word, tmp_path)


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="readiness is read from Linux /proc")
@pytest.mark.parametrize("sig,code,word,ignored", SIGNAL_CASES[:2])
def test_signals_end_a_compilation_within_a_second_or_two(tmp_path, sig, code, word, ignored):
    """With empty compile caches the bus spends its first seconds in LLVM, where Python's handlers do not
    run: the watchdog (tractionosc.interrupts) ends the process, removing what it was writing."""
    out = tmp_path / "out"
    out.mkdir()
    env = {**os.environ, "TRACTIONOSC_CACHE": str(tmp_path / "cache"), "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    status, err, elapsed = _run_and_signal(SIGNAL_RUNS[1].values[0], out / "o.nc", sig, inherit_ignored=ignored,
                                           moment="running", env=env)
    _assert_ended_cleanly(status, err, elapsed, code, word, out)


@pytest.fixture
def two_busy_cores():
    burners = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(2)]
    yield
    for b in burners:
        b.kill()
        b.wait()


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="readiness is read from Linux /proc")
@pytest.mark.parametrize("moment", ["running"])  # the early moment is the same code path, loaded or not
@pytest.mark.parametrize("sig,code,word,ignored", SIGNAL_CASES)
@pytest.mark.parametrize("args", SIGNAL_RUNS)
def test_signals_end_a_run_on_a_loaded_machine(compiled_runs, two_busy_cores, tmp_path, args, sig, code, word,
                                               ignored, moment):
    status, err, elapsed = _run_and_signal(args, tmp_path / "o.nc", sig, inherit_ignored=ignored, moment=moment)
    _assert_ended_cleanly(status, err, elapsed, code, word, tmp_path)


def test_deferred_interrupts_raise_after_the_block():
    from tractionosc.io_utils import Terminated, deferred_interrupts

    done = []
    with pytest.raises(Terminated):
        with deferred_interrupts():
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(0.05)
            done.append("the block finished first")
    assert done
    before = signal.getsignal(signal.SIGINT)  # the default handler, or SIG_IGN in a job started with `&`
    with pytest.raises(KeyboardInterrupt):
        with deferred_interrupts():
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.05)
    assert signal.getsignal(signal.SIGINT) is before  # restored


# ---- random valid-looking parameter sets on the bus twin ------------------------------------------
def _numeric_keys():
    from tractionosc.params import load_parameters

    return [(r["key"], r["value"]) for r in load_parameters("ebus-18t").rows()
            if isinstance(r["value"], float) and not isinstance(r["value"], bool)]


NUMERIC_KEYS = _numeric_keys()


def _value_strategy():
    from hypothesis import strategies as st

    return st.one_of(st.floats(-0.7, 0.7).map(lambda e: ("scale", 10 ** e)),  # in range, mostly
                     st.sampled_from([("set", 0.0), ("scale", -1.0), ("scale", 1e6), ("scale", 1e-6)]))


def _within_schema(key: str, value: float) -> float:
    """``value`` moved inside the schema's own bounds of ``key`` (an efficiency of 1.2 is not a bus)."""
    from tractionosc.params.schema import BusParameters

    model, *path, name = [BusParameters, *key.split(".")]
    for part in path:
        model = model.model_fields[part].annotation
        if not isinstance(model, type):  # a table of named sections: not varied here
            return value
    for bound in model.model_fields[name].metadata:
        for attr, clip in (("le", min), ("ge", max), ("lt", min), ("gt", max)):
            limit = getattr(bound, attr, None)
            if limit is not None:
                value = clip(value, limit * (0.999 if attr == "lt" else 1.001 if attr == "gt" else 1.0))
    return value


@pytest.mark.slow
def test_plausible_parameter_sets_run_in_every_scenario(cli, tmp_path_factory):
    """Issue 30, item 7: a bus is a bus within ±25 % of the preset's values (masses, stiffnesses, dampings,
    gains, the tyre, the road): every such set runs in every scenario — no refusal, a finite result, the power
    balance closed. (The numerical constants and the fatigue data are left out: they are not the bus.)"""
    import numpy as np
    import xarray as xr
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    from tractionosc.bus.scenario import scenario_ids

    # the body's outline is consistent in itself (tracks within the width, the wheelbase within the length):
    # one dimension alone moved by a quarter may not be a bus, and is refused for that, rightly
    outline = ("vehicle.width", "vehicle.length", "vehicle.front_track", "vehicle.rear_track", "vehicle.wheelbase",
               "tire.unloaded_radius", "tire.rolling_radius", "vehicle.front_axle_load", "vehicle.rear_axle_load")
    keys = [(k, v) for k, v in NUMERIC_KEYS if not k.startswith(("numerics.", "fatigue.", "ecu.", "road.seed"))
            and k not in outline and v != 0]

    @settings(max_examples=int(os.environ.get("TRACTIONOSC_FUZZ_EXAMPLES", 30)), deadline=None,
              derandomize="TRACTIONOSC_FUZZ_EXAMPLES" not in os.environ,
              suppress_health_check=[HealthCheck.function_scoped_fixture])
    @given(st.lists(st.tuples(st.sampled_from(keys), st.floats(0.75, 1.25)), min_size=1, max_size=4,
                    unique_by=lambda item: item[0][0]),
           st.sampled_from(scenario_ids()))
    def check(changes, scenario):
        out = tmp_path_factory.mktemp("run") / "o.nc"
        sets = []
        for (key, preset), factor in changes:
            sets += ["--set", f"{key}={_within_schema(key, preset * factor)!r}"]
        span = [] if os.environ.get("TRACTIONOSC_FUZZ_FULL") else ["--t-end", "3"]  # whole scenarios: set it
        result = cli("simulate", scenario, *span, "--no-progress", *sets, "--out", out)
        if result.code != 0 and "rolls over" in result.err:  # a physical outcome the twin says, not a failure
            assert_one_line_error(result)
            return
        assert result.code == 0, (scenario, sets, result.err[-500:])
        with xr.open_dataset(out) as ds:
            for name, da in ds.data_vars.items():
                assert np.all(np.isfinite(da.values)), (name, sets)
            assert ds.attrs["power_balance_residual"] < 1e-4, (ds.attrs["power_balance_residual"], sets)

    check()


@pytest.mark.slow
def test_random_parameter_sets_run_clean_or_fail_clean(cli, tmp_path_factory):
    """Keys from `params show ebus-18t`, values in and a little (or far) outside their ranges: either a
    finite result with its power balance closed, or one clean error — never NaN in a written file."""
    import numpy as np
    import xarray as xr
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    @settings(max_examples=int(os.environ.get("TRACTIONOSC_FUZZ_EXAMPLES", 100)), deadline=None,
              derandomize="TRACTIONOSC_FUZZ_EXAMPLES" not in os.environ,
              suppress_health_check=[HealthCheck.function_scoped_fixture])
    @given(st.lists(st.tuples(st.sampled_from(NUMERIC_KEYS), _value_strategy()), min_size=1, max_size=4,
                    unique_by=lambda item: item[0][0]),
           st.sampled_from(["straight-accel-dry", "turn-accel-dry", "accel-complex-brake"]))
    def check(changes, scenario):
        out = tmp_path_factory.mktemp("run") / "o.nc"
        sets = []
        for (key, preset), (how, factor) in changes:
            sets += ["--set", f"{key}={factor if how == 'set' else preset * factor!r}"]
        result = cli("simulate", scenario, "--t-end", "1", "--no-progress", *sets, "--out", out)
        assert "Traceback" not in result.err
        if result.code == 0:
            ds = xr.open_dataset(out)
            try:
                for name, da in ds.data_vars.items():
                    assert np.all(np.isfinite(da.values)), (name, sets)
                assert ds.attrs["power_balance_residual"] < 1e-4, (ds.attrs["power_balance_residual"], sets)
            finally:
                ds.close()
        else:
            assert_one_line_error(result)
            assert not out.exists()

    check()
