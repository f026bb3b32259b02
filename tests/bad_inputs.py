"""A corpus of bad inputs over every verb and every file kind (issue: hardening).

Each case is ``(id, class, args, files)``. ``args`` may hold ``{tmp}`` (a fresh folder per case),
``{ex}`` (the examples folder), ``{R}`` (the shipped recordings) and ``{T}`` (the shipped tyres);
``files`` maps a name in ``{tmp}`` to its content: bytes or text, or a special kind — ``@fifo``,
``@dir``, ``@chardev`` (a character device made with mknod in ``{tmp}``, never a real /dev node),
``@sparse:N`` (a sparse file of N bytes), ``@copy:PATH`` (a copy, with ``{ex}``/``{R}``/``{T}``),
``@truncate:PATH:N``, ``@flip:PATH:N`` (a copy with N bytes flipped in its middle). Every case must
end with exit status 2, one line on stderr that starts ``tractionosc: error:``, no traceback, no file
left in ``{tmp}`` other than those it started with, within its time bound.
"""

from __future__ import annotations

CSV_OK = "time[s],torque[Nm]\n" + "".join(f"{k / 100:.2f},{2000 + (k % 7) * 3}\n" for k in range(400))
TOML_BELT = "@copy:{ex}/belt-coulomb.toml"
SYSTEM = "@copy:{ex}/brusselator.toml"
TIR = "@copy:{T}/CityBus_Pac02Tire.tir"


def _system(equations: str, parameters: str = "a = 1.0", states: str = '["x"]', guess: str = "x = 0.1") -> str:
    return (f'[system]\nname = "s"\nstates = {states}\n[parameters]\n{parameters}\n[equations]\n{equations}\n'
            f"[guess]\n{guess}\n[initial]\n{guess}\n[run]\nt_end = 1.0\nsample_rate = 100.0\n")


def _tir_with(key: str, value: str) -> str:
    return f"@edit:{{T}}/CityBus_Pac02Tire.tir:{key}:{value}"


CASES: list[tuple[str, str, list[str], dict[str, str | bytes]]] = []
#: What the one line must say, for cases that could otherwise end in an unrelated error.
NEEDLES: dict[str, str] = {}


def case(cid: str, cls: str, args: list[str], files: dict | None = None, needle: str | None = None) -> None:
    CASES.append((cid, cls, args, files or {}))
    if needle:
        NEEDLES[cid] = needle


# ---- output paths: every writer, every kind of bad target ----------------------------------------
WRITERS = {
    "laws-plot": (["laws", "plot", "coulomb", "--out"], ".png"),
    "tire-plot": (["tire", "plot", "CityBus_Pac02Tire.tir", "--out"], ".png"),
    "simulate-belt": (["simulate", "{ex}/belt-coulomb.toml", "--t-end", "1", "--out"], ".nc"),
    "simulate-bus": (["simulate", "straight-accel-dry", "--t-end", "0.2", "--no-progress", "--out"], ".nc"),
    "sweep": (["sweep", "{ex}/sweep-belt-speed.toml", "--no-progress", "--out"], ".nc"),
    "psd-plot": (["psd", "{R}/wheel_speeds.csv", "--plot"], ".png"),
    "compare-plot": (["compare", "{R}/wheel_speeds.csv", "{R}/wheel_speeds.csv", "--pair", "FL=FL", "--plot"], ".png"),
    "export-fmu": (["export-fmu", "{ex}/belt-coulomb.toml", "--out"], ".fmu"),
    "map": (["map", "straight-accel-dry", "--x", "road.mu=0.4,0.8", "--y", "drive.shaft_damping=150,300", "--t-end",
             "0.5", "--out"], ".nc"),
}
for name, (args, suffix) in WRITERS.items():
    case(f"out-missing-dir-{name}", "output path", [*args, "{tmp}/missing/dir/out" + suffix], needle="does not exist")
    case(f"out-is-dir-{name}", "output path", [*args, "{tmp}/adir" + suffix], {"adir" + suffix: "@dir"},
         needle="is a folder")
    case(f"out-proc-{name}", "output path", [*args, "/proc/tractionosc-test" + suffix], needle="cannot write")
    case(f"out-chardev-{name}", "output path", [*args, "{tmp}/null" + suffix], {"null" + suffix: "@chardev"},
         needle="device")
    case(f"out-fifo-{name}", "output path", [*args, "{tmp}/pipe" + suffix], {"pipe" + suffix: "@fifo"}, needle="pipe")
    case(f"out-parent-is-file-{name}", "output path", [*args, "{tmp}/file.txt/out" + suffix], {"file.txt": "x"},
         needle="not a folder")
case("out-wrong-suffix-plot", "output path", ["laws", "plot", "coulomb", "--out", "{tmp}/p.gif"])
case("out-wrong-suffix-psd", "output path", ["psd", "{R}/wheel_speeds.csv", "--plot", "{tmp}/p.docx"])
case("out-wrong-suffix-nc", "output path", ["simulate", "{ex}/belt-coulomb.toml", "--t-end", "1", "--out", "{tmp}/r.csv"])
case("out-wrong-suffix-fmu", "output path", ["export-fmu", "{ex}/belt-coulomb.toml", "--out", "{tmp}/m.zip"])
case("fmu-of-a-scenario", "usage", ["export-fmu", "straight-accel-dry", "--out", "{tmp}/m.fmu"],
     needle="not found")
case("out-reproduce-proc", "output path", ["reproduce", "--no-progress", "--out", "/proc/tractionosc-report"])
case("out-reproduce-file", "output path", ["reproduce", "--no-progress", "--out", "{tmp}/f"], {"f": "x"})

# ---- inputs that are not regular files -----------------------------------------------------------
INPUTS = {
    "tire-show": ["tire", "show", "{tmp}/in.tir"],
    "tire-eval": ["tire", "eval", "{tmp}/in.tir", "--fz", "30000", "--json"],
    "params-show": ["params", "show", "{tmp}/in.toml"],
    "simulate": ["simulate", "{tmp}/in.toml", "--out", "{tmp}/o.nc"],
    "modes": ["modes", "{tmp}/in.toml"],
    "hopf": ["hopf", "{tmp}/in.toml", "--param", "a", "--range", "0", "1"],
    "cycles": ["cycles", "{tmp}/in.toml", "--param", "a", "--range", "0", "1"],
    "sweep": ["sweep", "{tmp}/in.toml", "--out", "{tmp}/o.nc"],
    "export-fmu": ["export-fmu", "{tmp}/in.toml", "--out", "{tmp}/o.fmu"],
    "psd": ["psd", "{tmp}/in.csv"],
    "detect": ["detect", "{tmp}/in.csv"],
}
for name, args in INPUTS.items():
    target = next(a for a in args if a.startswith("{tmp}/in"))[6:]
    case(f"in-chardev-{name}", "input not a regular file", args, {target: "@chardev"}, needle="not a regular file")
    case(f"in-fifo-{name}", "input not a regular file", args, {target: "@fifo"}, needle="not a regular file")
    case(f"in-dir-{name}", "input not a regular file", args, {target: "@dir"}, needle="folder")
    case(f"in-huge-{name}", "input too large", args, {target: "@sparse:3000000000"},
         needle="larger than" if not target.endswith(".csv") else "binary")
case("in-dev-zero-tir", "input not a regular file", ["tire", "show", "/dev/zero"])
case("in-dev-zero-preset", "input not a regular file", ["params", "show", "/dev/zero"])
case("in-dev-zero-system", "input not a regular file", ["hopf", "/dev/zero", "--param", "a", "--range", "0", "1"])
case("in-dev-zero-recording", "input not a regular file", ["psd", "/dev/zero"])
case("in-fifo-map", "input not a regular file", ["psd", "{R}/wheel_speeds.csv", "--map", "{tmp}/m.toml"],
     {"m.toml": "@fifo"})
case("in-fifo-dbc", "input not a regular file", ["psd", "{R}/FCBF0606-00000001.MF4", "--dbc", "{tmp}/d.dbc"],
     {"d.dbc": "@fifo"})
case("in-chardev-dbc", "input not a regular file", ["psd", "{R}/FCBF0606-00000001.MF4", "--dbc", "{tmp}/d.dbc"],
     {"d.dbc": "@chardev"})

# ---- quantities -------------------------------------------------------------------------------------
for text in ["9**9**9 t", "0**-1 t", "1/0 t", "1e400 t", "inf t", "nan kg", "-inf kg", "1e400", "inf", "nan",
             "18 parsec", "2 t/", "(((((((((1 t", "18 t t", "t 18", "18 __class__", "１８ t", "1e-400000 t",
             "2**1024 kg", "18e99999 kg"]:
    case(f"qty-set-mass-{text}", "quantity", ["params", "show", "ebus-18t", "--set", f"vehicle.mass={text}"])
for key, value in [("driver.speed_kp", "inf"), ("drive.shaft_stiffness", "1e400"), ("drive.shaft_stiffness", "nan"),
                   ("road.mu", "-inf"), ("motor.peak_torque", "1e999")]:
    case(f"qty-set-{key}-{value}", "quantity", ["simulate", "straight-accel-dry", "--t-end", "0.2", "--no-progress",
                                                "--set", f"{key}={value}", "--out", "{tmp}/o.nc"])
for text in ["9**9**9 m/s", "1/0 m/s", "inf m/s", "nan", "0.5 kg"]:
    case(f"qty-law-param-{text}", "quantity", ["laws", "plot", "stribeck-poly", "-p", f"V21={text}",
                                               "--out", "{tmp}/p.png"])
case("qty-min-amplitude-expr", "quantity", ["detect", "{R}/wheel_speeds.csv", "--min-amplitude", "9**9**9 m/s"])
case("qty-min-amplitude-inf", "quantity", ["detect", "{R}/wheel_speeds.csv", "--min-amplitude", "inf"])
case("qty-min-amplitude-dim", "quantity", ["detect", "{R}/wheel_speeds.csv", "--min-amplitude", "3 kg"])
case("qty-tire-fz-inf", "quantity", ["tire", "eval", "CityBus_Pac02Tire.tir", "--fz", "inf", "--json"])
case("qty-tire-fz-nan", "quantity", ["tire", "eval", "CityBus_Pac02Tire.tir", "--fz", "nan", "--json"])
case("qty-tire-mu-inf", "quantity", ["tire", "show", "CityBus_Pac02Tire.tir", "--mu-road", "inf"])
case("qty-tire-kappa-grid", "quantity", ["tire", "eval", "CityBus_Pac02Tire.tir", "--kappa", "0:1:1e9", "--json"])
case("qty-tire-kappa-nan", "quantity", ["tire", "eval", "CityBus_Pac02Tire.tir", "--kappa", "nan:1:3", "--json"])
case("qty-t-end-inf", "quantity", ["simulate", "{ex}/belt-coulomb.toml", "--t-end", "inf", "--out", "{tmp}/o.nc"])
case("qty-t-end-nan", "quantity", ["simulate", "{ex}/belt-coulomb.toml", "--t-end", "nan", "--out", "{tmp}/o.nc"])
case("qty-t-end-neg", "quantity", ["simulate", "{ex}/belt-coulomb.toml", "--t-end", "-1", "--out", "{tmp}/o.nc"])
case("qty-modes-at-nan", "quantity", ["modes", "straight-accel-dry", "--at", "nan"])
case("qty-modes-at-inf", "quantity", ["modes", "straight-accel-dry", "--at", "inf"])
case("qty-workers-0", "quantity", ["sweep", "{ex}/sweep-belt-speed.toml", "--workers", "0", "--out", "{tmp}/o.nc"])

# ---- numbers in files ---------------------------------------------------------------------------------
for key, value in [("PCX1", "nan"), ("PDX1", "inf"), ("FNOMIN", "inf"), ("FNOMIN", "-1"), ("UNLOADED_RADIUS", "nan"),
                   ("PKX1", "1e400"), ("UNLOADED_RADIUS", "0")]:
    for verb in (["tire", "show", "{tmp}/bad.tir"], ["tire", "eval", "{tmp}/bad.tir", "--fz", "30000", "--json"],
                 ["tire", "plot", "{tmp}/bad.tir", "--out", "{tmp}/p.png"]):
        case(f"tir-{key}-{value}-{verb[1]}", "numbers in files", verb, {"bad.tir": _tir_with(key, value)})
case("tir-nan-in-bus", "numbers in files", ["simulate", "straight-accel-dry", "--t-end", "0.2", "--no-progress",
                                            "--set", "tire.tir_file={tmp}/bad.tir", "--out", "{tmp}/o.nc"],
     {"bad.tir": _tir_with("PCX1", "nan")})
PRESET = "@copy:{P}/ebus-18t.toml"
for line in ["mass = nan", "mass = inf", "mass = -inf", 'mass = "nan t"', "mass = 1e400"]:
    case(f"preset-{line}", "numbers in files", ["params", "show", "{tmp}/p.toml"],
         {"p.toml": f"@replace:{{P}}/ebus-18t.toml:^mass +=.*$:{line}"})
for key, value in [("t_end", "nan"), ("t_end", "inf"), ("sample_rate", "inf"), ("sample_rate", "1e9"),
                   ("rtol", "nan"), ("atol", "-1")]:
    case(f"runfile-{key}-{value}", "numbers in files", ["simulate", "{tmp}/r.toml", "--out", "{tmp}/o.nc"],
         {"r.toml": f"@replace:{{ex}}/belt-coulomb.toml:^{key} = .*$:{key} = {value}"})
for key, value in [("mass", "nan"), ("stiffness", "inf"), ("belt_speed", "nan")]:
    case(f"runfile-model-{key}-{value}", "numbers in files", ["simulate", "{tmp}/r.toml", "--out", "{tmp}/o.nc"],
         {"r.toml": f"@replace:{{ex}}/belt-coulomb.toml:^{key} = .*$:{key} = {value}"})
for key, value in [("static", "nan"), ("kinetic", "inf")]:
    case(f"runfile-law-{key}-{value}", "numbers in files", ["simulate", "{tmp}/r.toml", "--out", "{tmp}/o.nc"],
         {"r.toml": f"@replace:{{ex}}/belt-coulomb.toml:^{key} = .*$:{key} = {value}"})
for key, value in [("mass", "nan"), ("belt_speed", "inf"), ("static", "nan")]:
    case(f"fmu-runfile-{key}-{value}", "numbers in files", ["export-fmu", "{tmp}/r.toml", "--out", "{tmp}/o.fmu"],
         {"r.toml": f"@replace:{{ex}}/belt-coulomb.toml:^{key} = .*$:{key} = {value}"})
case("scenario-t-end-nan", "numbers in files", ["simulate", "{tmp}/s.toml", "--out", "{tmp}/o.nc", "--no-progress"],
     {"s.toml": '[scenario]\nid = "x"\ndescription = "d"\nt_end = nan\n'})
case("scenario-rate-inf", "numbers in files", ["simulate", "{tmp}/s.toml", "--out", "{tmp}/o.nc", "--no-progress"],
     {"s.toml": '[scenario]\nid = "x"\ndescription = "d"\nsample_rate = inf\n'})
case("map-scale-nan", "numbers in files", ["psd", "{R}/wheel_speeds.csv", "--map", "{tmp}/m.toml"],
     {"m.toml": '[wheel_speed.RL]\nchannel = "RL"\nscale = nan\n'}, needle="wheel_speed.RL.scale")
case("map-offset-inf", "numbers in files", ["psd", "{R}/wheel_speeds.csv", "--map", "{tmp}/m.toml"],
     {"m.toml": '[wheel_speed.RL]\nchannel = "RL"\noffset = inf\n'}, needle="wheel_speed.RL.offset")
case("sweep-grid-nan", "numbers in files", ["sweep", "{tmp}/s.toml", "--out", "{tmp}/o.nc", "--no-progress"],
     {"s.toml": 'base = "belt.toml"\n[grid]\n"model.belt_speed" = [0.5, nan]\n', "belt.toml": "@copy:{ex}/belt-stribeck.toml"})

# ---- user systems and analyses ------------------------------------------------------------------------
for cid, eqs in [("complex", 'x = "(-1)**0.5 * x"'), ("exp-exp", 'x = "exp(exp(x)) + a"'),
                 ("nested-powers", 'x = "x**x**x**x**x**x**x**x"'), ("div-zero", 'x = "1/(x - x)"'),
                 ("unknown-func", 'x = "frobnicate(x)"'), ("dunder", "x = \"__import__('os').system('true')\""),
                 ("lambda", 'x = "(lambda: 1)()"'), ("huge-power", 'x = "x**999999999"'),
                 ("log-neg", 'x = "log(-1 - x**2)"'), ("big-const", 'x = "1e400*x"')]:
    case(f"system-{cid}-simulate", "user system", ["simulate", "{tmp}/s.toml", "--out", "{tmp}/o.nc"],
         {"s.toml": _system(eqs)})
    case(f"system-{cid}-hopf", "user system", ["hopf", "{tmp}/s.toml", "--param", "a", "--range", "0", "1"],
         {"s.toml": _system(eqs)})
case("system-param-nan", "user system", ["hopf", "{tmp}/s.toml", "--param", "a", "--range", "0", "1"],
     {"s.toml": _system('x = "a - x"', parameters="a = nan")})
case("system-guess-inf", "user system", ["hopf", "{tmp}/s.toml", "--param", "a", "--range", "0", "1"],
     {"s.toml": _system('x = "a - x"', guess="x = inf")})
case("system-50-states", "user system", ["hopf", "{tmp}/s.toml", "--param", "a", "--range", "0", "1"],
     {"s.toml": _system("\n".join(f'x{i} = "a*x{i} - x{(i + 1) % 50}**3"' for i in range(50)),
                        states=str([f"x{i}" for i in range(50)]).replace("'", '"'),
                        guess="\n".join(f"x{i} = 0.1" for i in range(50)))})
case("hopf-range-huge", "user system", ["hopf", "{ex}/brusselator.toml", "--param", "B", "--range", "0", "1e300"])
case("hopf-range-nan", "user system", ["hopf", "{ex}/brusselator.toml", "--param", "B", "--range", "nan", "1"])
case("hopf-range-inf", "user system", ["hopf", "{ex}/brusselator.toml", "--param", "B", "--range", "1", "inf"])
case("hopf-unknown-param", "user system", ["hopf", "{ex}/brusselator.toml", "--param", "Z", "--range", "1", "2"])
case("cycles-max-points-0", "user system", ["cycles", "{ex}/van-der-pol.toml", "--param", "mu", "--range", "-0.5",
                                             "0.5", "--max-points", "0"])
case("cycles-range-empty", "user system", ["cycles", "{ex}/van-der-pol.toml", "--param", "mu", "--range", "1", "1"])

# ---- recordings ---------------------------------------------------------------------------------------
for size in (3000, 5000, 20000):
    case(f"mdf-truncated-{size}", "recording", ["psd", "{tmp}/c.mf4"], {"c.mf4": f"@truncate:{{R}}/FCBF0606-00000001.MF4:{size}"})
    case(f"mdf-truncated-{size}-dbc", "recording", ["psd", "{tmp}/c.mf4", "--dbc", "{R}/CSS-Electronics-SAE-J1939-DEMO.dbc"],
         {"c.mf4": f"@truncate:{{R}}/FCBF0606-00000001.MF4:{size}"})
for n in (64, 512):
    case(f"mdf-flipped-{n}", "recording", ["psd", "{tmp}/f.mf4"], {"f.mf4": f"@flip:{{R}}/FCBF0606-00000001.MF4:{n}"})
    case(f"mdf-flipped-{n}-dbc", "recording", ["psd", "{tmp}/f.mf4", "--dbc", "{R}/CSS-Electronics-SAE-J1939-DEMO.dbc"],
         {"f.mf4": f"@flip:{{R}}/FCBF0606-00000001.MF4:{n}"})
case("parquet-strings", "recording", ["psd", "{tmp}/s.parquet"], {"s.parquet": "@parquet-strings"})
case("parquet-foreign", "recording", ["psd", "{tmp}/s.parquet"], {"s.parquet": b"PAR1 nothing PAR1"})
case("csv-million-columns", "recording", ["psd", "{tmp}/w.csv"],
     {"w.csv": "time," + ",".join(f"c{i}" for i in range(1_000_000)) + "\n0," + ",".join("1" for _ in range(10)) + "\n"})
case("csv-one-row", "recording", ["psd", "{tmp}/o.csv"], {"o.csv": "time,a\n0,1\n"})
case("csv-all-nan", "recording", ["psd", "{tmp}/n.csv"], {"n.csv": "time,a\n" + "".join(f"{k},nan\n" for k in range(50))})
case("csv-nan-time", "recording", ["psd", "{tmp}/n.csv"], {"n.csv": "time,a\n" + "".join(f"{'nan' if k == 5 else k},{k % 3}\n" for k in range(50))})
case("csv-backwards", "recording", ["psd", "{tmp}/b.csv"], {"b.csv": "time,a\n" + "".join(f"{(k * 7) % 50},{k % 3}\n" for k in range(50))})
case("csv-duplicates", "recording", ["psd", "{tmp}/d.csv"], {"d.csv": "time,a\n" + "".join(f"{k // 2},{k % 3}\n" for k in range(50))})
case("csv-huge-gap", "recording", ["psd", "{tmp}/g.csv", "--max-gap", "1e12"],
     {"g.csv": "time,a\n" + "".join(f"{k * 0.01 if k < 20 else 1e9 + k * 0.01},{k % 3}\n" for k in range(40))})
case("csv-time-hours", "recording", ["psd", "{tmp}/h.csv"], {"h.csv": "time[h],a\n0,1\n1,2\n"})
case("csv-latin1", "recording", ["psd", "{tmp}/l.csv"], {"l.csv": "time,dr\xfcck\n0,1\n1,2\n".encode("latin-1")})
for opt, value in [("--fs", "1e9"), ("--fs", "0"), ("--fs", "-5"), ("--fs", "nan"), ("--fs", "inf"),
                   ("--max-gap", "nan"), ("--max-gap", "-1"), ("--df", "0"), ("--df", "nan"), ("--df", "inf"),
                   ("--nans", "maybe"), ("--resample", "cubic"), ("--time-column", "nope")]:
    case(f"psd{opt}-{value}", "recording", ["psd", "{R}/wheel_speeds.csv", opt, value])
for opt, value in [("--fs", "1e9"), ("--fs", "0"), ("--nans", "maybe"), ("--max-gap", "nan"), ("--threshold", "nan"),
                   ("--threshold", "1"), ("--threshold", "inf"), ("--min-amplitude", "0"), ("--min-amplitude", "nan")]:
    case(f"detect{opt}-{value}", "recording", ["detect", "{R}/wheel_speeds.csv", opt, value])
for band in (("1", "inf"), ("nan", "5"), ("-1", "5"), ("5", "1"), ("0", "1e300")):
    case(f"psd-band-{band[0]}-{band[1]}", "recording", ["psd", "{R}/wheel_speeds.csv", "--band", *band])
    case(f"detect-band-{band[0]}-{band[1]}", "recording", ["detect", "{R}/wheel_speeds.csv", "--band", *band])
for value in ("0", "nan", "-1"):
    case(f"compare-df-{value}", "recording", ["compare", "{R}/wheel_speeds.csv", "{R}/wheel_speeds.csv",
                                              "--pair", "FL=FL", "--df", value])
case("compare-no-pair", "recording", ["compare", "{R}/wheel_speeds.csv", "{R}/wheel_speeds.csv"])
case("compare-bad-pair", "recording", ["compare", "{R}/wheel_speeds.csv", "{R}/wheel_speeds.csv", "--pair", "FL"])
case("compare-missing-sim", "recording", ["compare", "{R}/wheel_speeds.csv", "{tmp}/none.nc", "--pair", "FL=v"])
case("compare-foreign-nc", "recording", ["compare", "{R}/wheel_speeds.csv", "{tmp}/x.nc", "--pair", "FL=v"],
     {"x.nc": b"CDF\x01 garbage" * 20})
case("nc-foreign", "recording", ["psd", "{tmp}/x.nc"], {"x.nc": b"\x89HDF\r\n\x1a\n" + b"\0" * 100})
case("dbc-foreign", "recording", ["psd", "{R}/FCBF0606-00000001.MF4", "--dbc", "{tmp}/d.dbc"], {"d.dbc": "not a dbc"})
case("dbc-on-csv", "recording", ["psd", "{R}/wheel_speeds.csv", "--dbc", "{R}/CSS-Electronics-SAE-J1939-DEMO.dbc"])

# ---- sizes and resources ------------------------------------------------------------------------------
case("bus-hour-at-5khz", "size", ["simulate", "{tmp}/s.toml", "--out", "{tmp}/o.nc", "--no-progress"],
     {"s.toml": '[scenario]\nid = "long"\ndescription = "an hour at 5 kHz"\nt_end = 3600.0\nsample_rate = 5000.0\n'
                '[driver]\nmode = "profile"\ntable = [["0 s", 0.5, 0.0], ["3600 s", 0.5, 0.0]]\n'}, needle="GiB")
case("bus-t-end-override-at-5khz", "size", ["simulate", "{tmp}/s.toml", "--t-end", "3600", "--out", "{tmp}/o.nc",
                                            "--no-progress"],
     {"s.toml": '[scenario]\nid = "short"\ndescription = "10 s at 5 kHz"\nt_end = 10.0\nsample_rate = 5000.0\n'
                '[driver]\nmode = "profile"\ntable = [["0 s", 0.5, 0.0], ["10 s", 0.5, 0.0]]\n'}, needle="GiB")
case("belt-long-fine", "size", ["simulate", "{ex}/belt-coulomb.toml", "--t-end", "1e9", "--out", "{tmp}/o.nc"],
     needle="samples requested")
case("sweep-100k-cases", "size", ["sweep", "{tmp}/s.toml", "--out", "{tmp}/o.nc", "--no-progress"],
     {"s.toml": 'base = "belt.toml"\n[grid]\n"model.belt_speed" = [' + ", ".join(f"{0.5 + k * 1e-6:.7f}" for k in range(400))
                + ']\n"model.mass" = [' + ", ".join(f"{1 + k * 1e-3:.4f}" for k in range(250)) + "]\n",
      "belt.toml": "@copy:{ex}/belt-stribeck.toml"}, needle="100,000 cases")
case("max-steps-5", "size", ["simulate", "{tmp}/r.toml", "--out", "{tmp}/o.nc"],
     {"r.toml": "@replace:{ex}/belt-coulomb.toml:^solver = .*$:solver = \"auto\"\nmax_steps = 5"},
     needle="raise run.max_steps")
case("tire-eval-grid-huge", "size", ["tire", "eval", "CityBus_Pac02Tire.tir", "--fz", "30000", "--kappa", "-1:1:100000",
                                     "--alpha", "0:0.1:100000", "--json"], needle="points")

# ---- words that promise what is not there -------------------------------------------------------------
case("unknown-verb", "usage", ["frobnicate"])
case("unknown-option", "usage", ["psd", "{R}/wheel_speeds.csv", "--frobnicate"])
case("missing-argument", "usage", ["psd"])
case("set-no-equals", "usage", ["params", "show", "ebus-18t", "--set", "vehicle.mass"])
case("set-unknown-key", "usage", ["params", "show", "ebus-18t", "--set", "vehicle.wings=2"])
case("scenario-unknown", "usage", ["simulate", "no-such-scenario", "--out", "{tmp}/o.nc"])
case("preset-unknown", "usage", ["params", "show", "no-such-preset"])
case("law-unknown", "usage", ["laws", "plot", "no-such-law", "--out", "{tmp}/p.png"])
case("tire-unknown", "usage", ["tire", "show", "no-such.tir"])
# a sweep's failing case is no bad input since issue 29 (one sweep engine): it is a row of the table with its
# error (tests/test_sweeps.py::test_a_failing_case_of_a_sweep_file_is_a_row_of_its_table)
case("out-suffix-tiff-refused", "output path", ["laws", "plot", "coulomb", "--out", "{tmp}/p.tiff"],
     needle="suffix")

# ---- structured input bounded (issue 30, item 4): nesting, arrays, base chains, in every kind of file --------
DEEP_ARRAY = "x = " + "[" * 3000 + "]" * 3000 + "\n"
DEEP_TABLE = "[" + ".".join(["t"] * 3000) + "]\nv = 1\n"
DEEP_INLINE = "x = " + "{a = " * 1500 + "1" + "}" * 1500 + "\n"
LONG_ARRAY = "x = [" + ", ".join("1" for _ in range(200_001)) + "]\n"
TOML_ENTRIES = {
    "params": (["params", "show", "{tmp}/f.toml"], "f.toml"),
    "simulate-run-file": (["simulate", "{tmp}/f.toml", "--out", "{tmp}/o.nc"], "f.toml"),
    "sweep-file": (["sweep", "{tmp}/f.toml", "--out", "{tmp}/o.nc", "--no-progress"], "f.toml"),
    "system-hopf": (["hopf", "{tmp}/f.toml", "--param", "a", "--range", "0", "1"], "f.toml"),
    "export-fmu": (["export-fmu", "{tmp}/f.toml", "--out", "{tmp}/o.fmu"], "f.toml"),
    "channel-map": (["detect", "{R}/wheel_speeds.csv", "--map", "{tmp}/f.toml"], "f.toml"),
    "targets": (["calibrate", "--targets", "{tmp}/f.toml", "--max-evaluations", "2", "--out", "{tmp}/o.toml"],
                "f.toml"),
    "duty": (["damage", "{tmp}/log.csv", "--channel", "torque", "--duty", "{tmp}/f.toml"], "f.toml"),
    "sn": (["damage", "{tmp}/log.csv", "--channel", "torque", "--sn", "{tmp}/f.toml"], "f.toml"),
    "map-params": (["map", "straight-accel-dry", "--x", "road.mu=0.4,0.8", "--y", "drive.shaft_damping=150,300",
                    "--params", "{tmp}/f.toml", "--out", "{tmp}/o.nc"], "f.toml"),
}
for entry, (args, name) in TOML_ENTRIES.items():
    for kind, text, needle in (("deep-array", DEEP_ARRAY, "levels deep"), ("deep-table", DEEP_TABLE, "levels deep"),
                               ("deep-inline", DEEP_INLINE, "levels deep"), ("long-array", LONG_ARRAY, "200,001")):
        case(f"toml-{kind}-{entry}", "structured input", args, {name: text, "log.csv": CSV_OK}, needle=needle)
case("base-chain-40", "structured input", ["params", "show", "{tmp}/c0.toml"],
     {f"c{k}.toml": f'base = "c{k + 1}.toml"\n' if k < 39 else 'base = "ebus-18t"\n' for k in range(40)},
     needle="chain of more than 16")
case("base-cycle-spelled-differently", "structured input", ["params", "show", "{tmp}/a.toml"],
     {"a.toml": 'base = "./b.toml"\n', "b.toml": 'base = "././a.toml"\n'}, needle="its own base")
case("scenario-deep", "structured input", ["simulate", "{tmp}/s.toml", "--out", "{tmp}/o.nc", "--no-progress"],
     {"s.toml": '[scenario]\nid = "deep"\n' + DEEP_ARRAY}, needle="levels deep")

# ---- fatigue (issue 28) ----------------------------------------------------------------------------------------
case("damage-not-a-torque", "fatigue", ["damage", "{R}/wheel_speeds.csv", "--channel", "FL"], needle="not a torque")
case("damage-exponent-zero", "fatigue", ["damage", "{tmp}/log.csv", "--channel", "torque[Nm]", "--exponent", "0"],
     {"log.csv": CSV_OK})
case("damage-exponent-negative", "fatigue", ["damage", "{tmp}/log.csv", "--channel", "torque", "--exponent", "-2"],
     {"log.csv": CSV_OK}, needle="positive")
case("damage-reference-cycles-nan", "fatigue", ["damage", "{tmp}/log.csv", "--channel", "torque",
                                                "--reference-cycles", "nan"], {"log.csv": CSV_OK}, needle="positive")
case("damage-sn-no-units", "fatigue", ["damage", "{tmp}/log.csv", "--channel", "torque", "--sn", "{tmp}/sn.toml"],
     {"log.csv": CSV_OK, "sn.toml": '[fatigue.shaft]\ndescription = "s"\nmethod = "rainflow"\nreference_load = 7000\n'
                                     'reference_cycles = 1e6\nexponent = 8\n'}, needle="unit")
case("damage-sn-goodman-without-ultimate", "fatigue", ["damage", "{tmp}/log.csv", "--channel", "torque", "--sn",
                                                       "{tmp}/sn.toml"],
     {"log.csv": CSV_OK, "sn.toml": '[fatigue.shaft]\ndescription = "s"\nmethod = "rainflow"\nreference_load = '
                                     '"7 kN*m"\nreference_cycles = 1e6\nexponent = 8\nmean_correction = "goodman"\n'},
     needle="ultimate_load")
case("damage-too-short", "fatigue", ["damage", "{tmp}/log.csv", "--channel", "torque", "--component", "shaft"],
     {"log.csv": "time,torque[N*m]\n0,1\n0.01,2\n"}, needle="too short")
case("damage-no-torque-channel-named", "fatigue", ["damage", "{tmp}/log.csv"], {"log.csv": CSV_OK},
     needle="--channel")
case("damage-duty-not-a-table", "fatigue", ["damage", "{tmp}/log.csv", "--channel", "torque", "--duty",
                                            "{tmp}/d.toml"], {"log.csv": CSV_OK, "d.toml": 'duty = 3\n'})
case("damage-duty-scale-negative", "fatigue", ["damage", "{tmp}/log.csv", "--channel", "torque", "--duty",
                                               "{tmp}/d.toml"], {"log.csv": CSV_OK, "d.toml": '[duty]\ntorque_scale = -1\n'},
     needle="positive")
case("damage-rotation-missing", "fatigue", ["damage", "{tmp}/log.csv", "--channel", "torque", "--duty",
                                            "{tmp}/d.toml"], {"log.csv": CSV_OK, "d.toml": '[duty]\nrotation = "n"\n'},
     needle="no channel 'n'")
case("damage-bins-one", "fatigue", ["damage", "{tmp}/log.csv", "--channel", "torque", "--bins", "1"],
     {"log.csv": CSV_OK}, needle="bins")
case("damage-params-and-sn", "fatigue", ["damage", "{tmp}/log.csv", "--channel", "torque", "--params", "ebus-18t",
                                         "--sn", "{tmp}/sn.toml"], {"log.csv": CSV_OK, "sn.toml": "x = 1\n"},
     needle="not both")

# ---- numbers are numbers, names are one name (issue 30, item 5) ---------------------------------------------
case("params-bool-as-number", "types", ["params", "show", "{tmp}/p.toml"],
     {"p.toml": 'base = "ebus-18t"\n[drive]\nshaft_stiffness = true\n'}, needle="expected a number")
case("params-yes-as-bool", "types", ["params", "show", "{tmp}/p.toml"],
     {"p.toml": 'base = "ebus-18t"\n[active_damping]\nenabled = "yes"\n'}, needle="expected true or false")
case("params-float-as-int", "types", ["params", "show", "{tmp}/p.toml"],
     {"p.toml": 'base = "ebus-18t"\n[road]\nseed = 2.5\n'}, needle="whole number")
case("set-bool-as-number", "types", ["params", "show", "ebus-18t", "--set", "drive.shaft_stiffness=true"],
     needle="expected a number")
case("system-nfkc-twin-names", "types", ["simulate", "{tmp}/s.toml", "--out", "{tmp}/o.nc"],
     {"s.toml": _system('x = "-ｘ"\n"ｘ" = "x"', states='["x", "ｘ"]', guess='x = 0.1\n"ｘ" = 0.2')}, needle="NFKC")
case("fmu-nfkc-twin-names", "types", ["export-fmu", "{tmp}/s.toml", "--out", "{tmp}/o.fmu"],
     {"s.toml": _system('x = "-ｘ"\n"ｘ" = "x"', states='["x", "ｘ"]', guess='x = 0.1\n"ｘ" = 0.2')}, needle="NFKC")
case("system-constant-overflows", "types", ["simulate", "{tmp}/s.toml", "--out", "{tmp}/o.nc"],
     {"s.toml": _system('x = "-1e308*1e308*x"')}, needle="range of a double")
case("fmu-constant-overflows", "types", ["export-fmu", "{tmp}/s.toml", "--out", "{tmp}/o.fmu"],
     {"s.toml": _system('x = "-1e308*1e308*x"')}, needle="range of a double")
case("tire-eval-load-absurd", "types", ["tire", "eval", "CityBus_Pac02Tire.tir", "--fz", "1e300", "--json"],
     needle="beyond what the file describes")
case("fatigue-name-injection", "types", ["params", "show", "{tmp}/p.toml"],
     {"p.toml": 'base = "ebus-18t"\n[fatigue."a]\\n[road"]\ndescription = "x"\nmethod = "rainflow"\n'
                'reference_load = "1 kN*m"\nreference_cycles = 1e6\nexponent = 5\n'}, needle="fatigue component name")

# ---- limits before work (issue 30, item 6) ---------------------------------------------------------------------
case("map-1e8-cells", "limits", ["map", "straight-accel-dry", "--x", "road.mu=0.1:0.9:10000", "--y",
                                 "drive.shaft_damping=100:400:10000", "--out", "{tmp}/m.nc"], needle="100,000")
case("map-110k-cells", "limits", ["map", "straight-accel-dry", "--x", "road.mu=0.1:0.9:332", "--y",
                                  "drive.shaft_damping=100:400:332", "--out", "{tmp}/m.nc"], needle="cells")
case("grid-list-too-long", "limits", ["sweep", "straight-accel-dry", "--grid",
                                      "road.mu=" + ",".join(["0.5"] * 10_001), "--out", "{tmp}/s", "--no-progress"],
     needle="at most 10,000")
case("rig-shaker-1mhz", "limits", ["rig", "quarter-car", "--frequency", "1 MHz"], needle="beyond what the rig runs")
case("rig-ten-million-seconds", "limits", ["rig", "drive-line", "--duration", "1e7"], needle="beyond what the rig runs")
case("rig-twist-nan", "limits", ["rig", "drive-line", "--twist", "nan"], needle="twist")
case("sweep-t-end-beyond", "limits", ["sweep", "straight-accel-dry", "--grid", "road.mu=0.5,0.8", "--t-end", "1e9",
                                      "--out", "{tmp}/s", "--no-progress"], needle="t-end")
TARGET = ('[[target]]\nid = "t"\nscenario = "straight-accel-dry"\nquantity = "peak_frequency"\n'
          'channel = "wheel_torque.RL"\nrange = ["6 Hz", "7 Hz"]\ntolerance = "0.5 Hz"\n')
case("targets-band-beyond-nyquist", "limits", ["calibrate", "--targets", "{tmp}/t.toml", "--out", "{tmp}/o.toml"],
     {"t.toml": TARGET + 'band = ["2 Hz", "5 kHz"]\n'}, needle="Nyquist")
case("targets-after-the-end", "limits", ["calibrate", "--targets", "{tmp}/t.toml", "--out", "{tmp}/o.toml"],
     {"t.toml": TARGET + 'after = "100 s"\n'}, needle="ends at")

# ---- structured input over the remaining entry points (issue 30, items 4 and 8) --------------------------------
MORE_TOML_ENTRIES = {
    "modes-params": (["modes", "straight-accel-dry", "--params", "{tmp}/f.toml"], "f.toml"),
    "suppress-params": (["suppress", "straight-accel-dry", "--strategy", "active_damping", "--params",
                         "{tmp}/f.toml"], "f.toml"),
    "rig-params": (["rig", "drive-line", "--params", "{tmp}/f.toml"], "f.toml"),
    "simulate-bus-params": (["simulate", "straight-accel-dry", "--params", "{tmp}/f.toml", "--out", "{tmp}/o.nc",
                             "--no-progress"], "f.toml"),
    "sweep-params": (["sweep", "straight-accel-dry", "--grid", "road.mu=0.5", "--params", "{tmp}/f.toml", "--out",
                      "{tmp}/s", "--no-progress"], "f.toml"),
    "sweep-cases-toml": (["sweep", "straight-accel-dry", "--cases", "{tmp}/f.toml", "--out", "{tmp}/s",
                          "--no-progress"], "f.toml"),
    "cycles-system": (["cycles", "{tmp}/f.toml", "--param", "a", "--range", "0", "1"], "f.toml"),
    "compare-map": (["compare", "{R}/wheel_speeds.csv", "{R}/wheel_speeds.csv", "--pair", "FL=FL", "--map",
                     "{tmp}/f.toml"], "f.toml"),
    "psd-map": (["psd", "{R}/wheel_speeds.csv", "--map", "{tmp}/f.toml"], "f.toml"),
    "calibrate-map": (["calibrate", "{ex}/road-test-straight-accel.csv", "--scenario", "straight-accel-dry",
                       "--map", "{tmp}/f.toml", "--free", "drive.shaft_stiffness", "--out", "{tmp}/o.toml"], "f.toml"),
    "damage-params": (["damage", "{tmp}/log.csv", "--channel", "torque", "--params", "{tmp}/f.toml"], "f.toml"),
    "simulate-scenario-file": (["simulate", "{tmp}/f.toml", "--out", "{tmp}/o.nc", "--no-progress"], "f.toml"),
}
for entry, (args, name) in MORE_TOML_ENTRIES.items():
    for kind, text, needle in (("deep-array", DEEP_ARRAY, "levels deep"), ("deep-table", DEEP_TABLE, "levels deep"),
                               ("deep-inline", DEEP_INLINE, "levels deep"), ("long-array", LONG_ARRAY, "200,001")):
        case(f"toml-{kind}-{entry}", "structured input", args, {name: text, "log.csv": CSV_OK}, needle=needle)
case("base-chain-40-simulate", "structured input", ["simulate", "straight-accel-dry", "--params", "{tmp}/c0.toml",
                                                    "--out", "{tmp}/o.nc", "--no-progress"],
     {f"c{k}.toml": f'base = "c{k + 1}.toml"\n' if k < 39 else 'base = "ebus-18t"\n' for k in range(40)},
     needle="chain of more than 16")
case("base-self-via-symlink", "structured input", ["params", "show", "{tmp}/a.toml"],
     {"a.toml": 'base = "sub/../a.toml"\n', "sub": "@dir"}, needle="its own base")

# ---- types over --set and files (issue 30, item 5) -------------------------------------------------------------
for key, value, needle in (("vehicle.mass", "true", "expected a number"), ("road.mu", "false", "expected a number"),
                           ("drive.gear_ratio", "true", "expected a number"),
                           ("traction_control.enabled", "yes", "expected true or false"),
                           ("active_damping.enabled", "on", "expected true or false"),
                           ("regen_limiter.enabled", "1", "expected true or false"),
                           ("road.seed", "2.5", "whole number"), ("ecu.delay_samples", "1.5", "whole number")):
    case(f"set-type-{key}-{value}", "types", ["params", "show", "ebus-18t", "--set", f"{key}={value}"], needle=needle)

# ---- scheduler addresses (issue 30, item 3) --------------------------------------------------------------------
for label, address in (("no-port", "tcp://localhost"), ("port-zero", "tcp://localhost:0"),
                       ("port-too-big", "tcp://localhost:70000"), ("shell-text", "tcp://h:8786;rm -rf ~"),
                       ("path", "tcp://h:8786/x"), ("space", "tcp://h :8786"), ("empty-host", "tcp://:8786"),
                       ("other-scheme", "udp://h:8786")):
    case(f"scheduler-{label}", "schedulers", ["sweep", "straight-accel-dry", "--grid", "road.mu=0.5,0.8", "--out",
                                             "{tmp}/s", "--no-progress", "--scheduler", address])

# ---- messages of bounded length (issue 30, item 5): the value quoted, the line still short -----------------------
LONG = "x" * 200_000
for label, args, files in (
        ("set-long-value", ["params", "show", "ebus-18t", "--set", f"vehicle.mass={LONG}"], {}),
        ("set-long-key", ["params", "show", "ebus-18t", "--set", f"vehicle.{LONG}=1"], {}),
        ("channel-long", ["psd", "{R}/wheel_speeds.csv", "--channel", LONG], {}),
        ("scenario-long", ["simulate", LONG, "--out", "{tmp}/o.nc"], {}),
        ("preset-long", ["params", "show", LONG], {}),
        ("grid-long-key", ["sweep", "straight-accel-dry", "--grid", f"{LONG}=1,2", "--out", "{tmp}/s", "--no-progress"],
         {}),
        ("damage-component-long", ["damage", "{tmp}/log.csv", "--channel", "torque", "--component", LONG],
         {"log.csv": CSV_OK}),
        ("params-string-huge", ["params", "show", "{tmp}/p.toml"],
         {"p.toml": f'base = "ebus-18t"\n[vehicle]\nmass = "{LONG} kg"\n'}),
        ("params-unknown-key-long", ["params", "show", "{tmp}/p.toml"],
         {"p.toml": f'base = "ebus-18t"\n[vehicle]\n{LONG} = 1\n'}),
        ("tir-long-line", ["tire", "show", "{tmp}/t.tir"], {"t.tir": "[MODEL]\nFITTYP = " + LONG + "\n"}),
        ("system-long-equation", ["simulate", "{tmp}/s.toml", "--out", "{tmp}/o.nc"],
         {"s.toml": _system(f'x = "{"+".join(["x"] * 50_000)}"')}),
        ("map-mixed-units-without-kind", ["map", "straight-accel-dry", "--x", "road.iso8608_class=B,C", "--y",
                                          "road.mu=0.4 m,0.8", "--out", "{tmp}/m.nc"], {}),
):
    case(f"message-{label}", "messages", args, files)
case("sweep-file-7e8-combinations", "limits", ["sweep", "{tmp}/s.toml", "--out", "{tmp}/o.nc", "--no-progress"],
     {"s.toml": 'base = "belt.toml"\n[grid]\n' + "".join(f'"model.p{k}" = [' + ", ".join(["1.0"] * 30) + "]\n"
                                                        for k in range(6)),
      "belt.toml": "@copy:{ex}/belt-stribeck.toml"}, needle="729,000,000 cases")
case("system-50-states-too-many-samples", "limits", ["simulate", "{tmp}/s.toml", "--out", "{tmp}/o.nc"],
     {"s.toml": '[system]\nname = "big"\nstates = [' + ", ".join(f'"x{i}"' for i in range(50)) + ']\n[parameters]\n'
                'a = 1.0\n[equations]\n' + "".join(f'x{i} = "-a*x{i}"\n' for i in range(50)) + '[guess]\n'
                + "".join(f"x{i} = 0.1\n" for i in range(50)) + '[initial]\n' + "".join(f"x{i} = 0.1\n" for i in range(50))
                + "[run]\nt_end = 49000.0\nsample_rate = 1000.0\n"}, needle="GiB")
case("hopf-power-towers-overflow", "messages", ["hopf", "{tmp}/s.toml", "--param", "a", "--range", "0", "1"],
     {"s.toml": '[system]\nname = "t"\nstates = ["x", "y"]\n[parameters]\na = 1.0\n[equations]\n'
                'x = "a*y - (x**y)**(y**x)"\ny = "-x + (y**x)**(x**y)"\n[guess]\nx = 0.5\ny = 0.5\n'},
     needle="no equilibrium")
case("tire-eval-slip-absurd", "limits", ["tire", "eval", "CityBus_Pac02Tire.tir", "--fz", "3.4e4",
                                                 "--kappa", "1e300", "--json"])
# ---- issue 24: the road's track coherence ------------------------------------------------------------
for key, value in [("road.coherence", "gaussian"), ("road.coherence_decay", "-1"), ("road.track_separation", "0 m"),
                   ("road.track_separation", "-2 m"), ("road.coherence_decay", "nan")]:
    case(f"coherence-{key}-{value}", "quantity", ["simulate", "straight-accel-dry", "--t-end", "0.2", "--no-progress",
                                                  "--set", f"{key}={value}", "--out", "{tmp}/o.nc"])
# ---- issue 24: mechanisms and link geometry ----------------------------------------------------------------
for key, value in [("mechanisms.power_hop", "true"), ("mechanisms.rear_instant_centre_height", "-0.1 m"),
                   ("mechanisms.rear_instant_centre_ahead", "0 m"), ("mechanisms.drive_reaction", "chassis"),
                   ("mechanisms.enveloping_spacing", "0 m"), ("mechanisms.tilted_contact", "yes"),
                   ("sensors.abs_teeth", "0"), ("sensors.logger_rate", "-100 Hz"),
                   ("mechanisms.windup_stiffness", "0 N*m/rad"), ("mechanisms.rear_axle_pitch_inertia", "-5 kg*m**2"),
                   ("mechanisms.windup_damping", "nan")]:
    case(f"mechanism-{key}-{value}", "quantity", ["simulate", "straight-accel-dry", "--t-end", "0.2", "--no-progress",
                                                  "--set", f"{key}={value}", "--out", "{tmp}/o.nc"])
# the wind-up without the links that hold it, or with inboard motors
for extra in (["--set", "mechanisms.anti_squat=false"], ["--set", "mechanisms.drive_reaction=body"]):
    case(f"windup-without-{extra[1]}", "quantity", ["simulate", "straight-accel-dry", "--t-end", "0.2", "--no-progress",
                                                   "--set", "mechanisms.axle_windup=true", *extra, "--out",
                                                   "{tmp}/o.nc"])
case("rig-windup-off", "quantity", ["rig", "windup", "--set", "mechanisms.axle_windup=false"])
for n in ("0", "-3", "100000"):
    case(f"modes-along-{n}", "quantity", ["modes", "straight-accel-dry", "--along", n])
