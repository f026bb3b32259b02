"""``modelDescription.xml`` of an exported model (FMI 2.0, Model Exchange and Co-Simulation).

Variables, in value-reference order (the same order :file:`runtime.c` reads them):

* states ``0 … n−1`` under their netCDF names (``x``, ``v``, …): ``local``, ``continuous``, ``initial="exact"``
  with the run file's start values;
* their derivatives ``der(x)`` …: ``local``, ``continuous``, ``derivative`` = the state's index;
* the model's outputs (``friction_force``, …): ``output``, ``continuous``, calculated;
* the parameters (``mass``, ``friction.R1``, …): ``parameter``, ``tunable``, ``initial="exact"``, with units;
* where the stick-slip switch is exported exactly, the Integer output ``stuck`` (1 while the contact sticks,
  as the netCDF ``stuck`` variable), discrete.

Units are declared in ``UnitDefinitions`` with their SI base-unit exponents (pint; radians counted as
``rad``). ``ModelStructure`` lists the outputs, the derivatives and, as FMI 2.0 §2.2.8 asks, every output
and derivative among the initial unknowns.
"""

from __future__ import annotations

import datetime as _dt
import math
import re
from dataclasses import dataclass
from typing import Sequence

from ..models.base import SymbolicModel

BASE_UNITS = {"[mass]": "kg", "[length]": "m", "[time]": "s", "[current]": "A", "[temperature]": "K",
              "[substance]": "mol", "[luminosity]": "cd"}


@dataclass(frozen=True)
class Variable:
    """One ScalarVariable: its name, kind (Real/Integer) and attributes."""

    name: str
    vr: int
    kind: str
    causality: str
    variability: str
    description: str = ""
    initial: str | None = None
    start: float | None = None
    unit: str = ""
    derivative: int | None = None
    nominal: float | None = None


def base_unit_exponents(unit: str) -> dict[str, float]:
    """SI base-unit exponents (and ``rad``) of a unit text such as ``N*m*s/rad`` (``factor`` if not 1)."""
    from ..units import registry

    ureg = registry()
    u = ureg.parse_units(unit)
    out: dict[str, float] = {}
    rad = sum(e for name, e in u._units.items() if name == "radian")
    q = (1.0 * u).to_base_units()
    for dim, exp in q.dimensionality.items():
        if exp:
            out[BASE_UNITS[dim]] = exp
    if rad:
        out["rad"] = rad
    factor = float(q.magnitude)
    if not math.isclose(factor, 1.0, rel_tol=1e-12):
        out["factor"] = factor
    return out


def derivative_unit(unit: str) -> str:
    """The unit of a state's time derivative, written as our unit texts are (``m/s`` → ``m/s**2``)."""
    if not unit:
        return "1/s"
    from ..units import registry

    u = registry().parse_units(unit) / registry().parse_units("s")
    return f"{u:~C}"


def variables(model: SymbolicModel, x0: Sequence[float], p0: Sequence[float], exact: bool) -> list[Variable]:
    """The ScalarVariables in value-reference order (see the module docstring)."""
    n, ny = len(model.states), len(model.outputs)
    out = [Variable(s.name, i, "Real", "local", "continuous", s.description, "exact", float(x0[i]), s.unit,
                    nominal=s.nominal if s.nominal != 1.0 else None)
           for i, s in enumerate(model.states)]
    out += [Variable(f"der({s.name})", n + i, "Real", "local", "continuous", f"time derivative of {s.name}",
                     None, None, derivative_unit(s.unit) if s.unit else "", derivative=i + 1)
            for i, s in enumerate(model.states)]
    out += [Variable(o.name, 2 * n + j, "Real", "output", "continuous", o.description, None, None, o.unit)
            for j, o in enumerate(model.outputs)]
    out += [Variable(name, 2 * n + ny + k, "Real", "parameter", "tunable", f"parameter {name}", "exact",
                     float(p0[k]), model.parameter_units.get(name, ""))
            for k, name in enumerate(model.parameter_names)]
    if exact:
        out.append(Variable("stuck", 0, "Integer", "output", "discrete", "1 while the contact sticks"))
    return out


def _number(v: float) -> str:
    return repr(float(v))


#: Characters XML 1.0 cannot hold at all, escaped or not (controls but tab, newline and return; lone surrogates).
_NOT_XML = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ud800-\udfff\ufffe\uffff]")


def xml_text(text: str) -> str:
    """``text`` with the characters XML cannot hold replaced by U+FFFD (a name or description with a control
    character stays a well-formed file); everything else is escaped by ElementTree when it writes."""
    return _NOT_XML.sub("\ufffd", str(text))


def _element(parent, tag: str, **attrs):
    import xml.etree.ElementTree as ET

    return ET.SubElement(parent, tag, {k.rstrip("_"): xml_text(v) for k, v in attrs.items() if v is not None})


def model_description(model: SymbolicModel, *, identifier: str, guid: str, x0: Sequence[float],
                      p0: Sequence[float], exact: bool, n_indicators: int, t_end: float, tolerance: float,
                      step: float, tool: str) -> str:
    """The XML text (see the module docstring), built as an ElementTree: every name, description and unit a
    user wrote reaches the file through the library's escaping, never pasted into markup."""
    import xml.etree.ElementTree as ET

    vs = variables(model, x0, p0, exact)
    units = sorted({v.unit for v in vs if v.unit})
    root = ET.Element("fmiModelDescription", {
        "fmiVersion": "2.0", "modelName": xml_text(model.name), "guid": guid, "description": xml_text(model.description),
        "generationTool": xml_text(tool),
        "generationDateAndTime": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "variableNamingConvention": "structured", "numberOfEventIndicators": str(n_indicators)})
    common = {"canGetAndSetFMUstate": "true", "canSerializeFMUstate": "true",
              "canNotUseMemoryManagementFunctions": "true"}
    _element(root, "ModelExchange", modelIdentifier=identifier, **common)
    _element(root, "CoSimulation", modelIdentifier=identifier, canHandleVariableCommunicationStepSize="true",
             **common)
    if units:
        defs = _element(root, "UnitDefinitions")
        for unit in units:
            element = _element(defs, "Unit", name=unit)
            exps = base_unit_exponents(unit)
            if exps:
                _element(element, "BaseUnit", **{k: _number(v) if k == "factor" else
                                                 str(int(v)) if float(v).is_integer() else str(v)
                                                 for k, v in exps.items()})
    _element(root, "DefaultExperiment", startTime="0.0", stopTime=_number(t_end), tolerance=_number(tolerance),
             stepSize=_number(step))
    variables_element = _element(root, "ModelVariables")
    for index, v in enumerate(vs, start=1):
        variables_element.append(ET.Comment(f" index {index} "))
        scalar = _element(variables_element, "ScalarVariable", name=v.name, valueReference=str(v.vr),
                          causality=v.causality, variability=v.variability, initial=v.initial,
                          description=v.description or None)
        _element(scalar, v.kind, start=None if v.start is None else _number(v.start), unit=v.unit or None,
                 nominal=None if v.nominal is None else _number(v.nominal),
                 derivative=None if v.derivative is None else str(v.derivative))
    index = {v.name: i for i, v in enumerate(vs, start=1)}
    outputs = [index[v.name] for v in vs if v.causality == "output"]
    derivatives = [index[v.name] for v in vs if v.derivative is not None]
    structure = _element(root, "ModelStructure")
    for tag, items in (("Outputs", outputs), ("Derivatives", derivatives), ("InitialUnknowns", sorted(outputs + derivatives))):
        if items:
            group = _element(structure, tag)
            for i in items:
                _element(group, "Unknown", index=str(i))
    ET.indent(root, space="  ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
