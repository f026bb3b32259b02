"""Loading parameter files: TOML → SI values with sources → validated frozen schema (SPEC §10).

A value in a file is either bare (``mass = "18 t"``, taken as given by the user) or a table with
its provenance::

    mass = { value = "18000 kg", source = "Klimov 2023, Table 2 (GVW)" }

Strings with units are converted once, here, to the SI unit of the field's kind. Unknown keys,
missing keys, wrong units and out-of-range values raise one :class:`UserInputError` naming the
file, the dotted key and what is allowed. Overrides (``--set vehicle.mass="19 t"``) are applied to
the raw values before validation, so they get the same checks. Overriding ``vehicle.mass`` alone
rescales both axle loads in proportion (the load distribution stays that of the file).
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, Mapping

from pydantic import BaseModel, ValidationError

from ..errors import UserInputError
from ..units import to_si, unit_label
from .fields import kind_of
from .schema import BusParameters

PRESET_PACKAGE = "tractionosc.params.presets"
_PROVENANCE_KEYS = {"value", "source", "note"}


@dataclass(frozen=True)
class ParameterSet:
    """Validated parameters plus, for each dotted key, its unit kind and its source."""

    values: BusParameters
    sources: Mapping[str, str] = field(default_factory=dict)
    origin: str = ""

    def rows(self) -> list[dict[str, Any]]:
        """One row per leaf: key, SI value, unit label, source."""
        out: list[dict[str, Any]] = []

        def walk(model: BaseModel, prefix: str) -> None:
            for name, info in type(model).model_fields.items():
                value = getattr(model, name)
                key = f"{prefix}{name}"
                if isinstance(value, BaseModel):
                    walk(value, key + ".")
                    continue
                kind = kind_of(info)
                out.append({"key": key, "value": value,
                            "unit": unit_label(kind) if kind and kind != "dimensionless" else "",
                            "description": info.description or "",
                            "source": self.sources.get(key, "default")})

        walk(self.values, "")
        return out

    def to_dict(self) -> dict[str, Any]:
        nested: dict[str, Any] = {}
        for row in self.rows():
            *parents, leaf = row["key"].split(".")
            node = nested
            for part in parents:
                node = node.setdefault(part, {})
            node[leaf] = {k: row[k] for k in ("value", "unit", "source")}
        return nested

    def to_toml(self) -> str:
        """The values as a TOML document (SI numbers, sources as comments) for result metadata."""
        lines: list[str] = []
        section = None
        for row in self.rows():
            *parents, leaf = row["key"].split(".")
            head = ".".join(parents)
            if head != section:
                lines.append(f"\n[{head}]" if head else "")
                section = head
            lines.append(f"{leaf} = {_toml_value(row['value'])}")
        return "\n".join(lines).strip() + "\n"


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    return '"' + str(value).replace("\\", "\\\\").replace('"', '\\"') + '"'


def preset_names() -> list[str]:
    """Names of the shipped parameter presets."""
    return sorted(p.name[:-5] for p in resources.files(PRESET_PACKAGE).iterdir() if p.name.endswith(".toml"))


def read_toml(path: str | Path) -> dict[str, Any]:
    """Read a TOML file, turning any I/O or syntax problem into one :class:`UserInputError`."""
    from ..io_utils import read_input

    src = str(path)
    data = read_input(path, "toml")
    try:
        return tomllib.loads(data.decode("utf-8"))
    except UnicodeDecodeError:
        raise UserInputError("not UTF-8 text: not a TOML file", source=src) from None
    except tomllib.TOMLDecodeError as exc:
        raise UserInputError(f"TOML syntax error: {exc}", source=src) from None


def load_parameters(name_or_path: str | Path, overrides: Mapping[str, Any] | None = None) -> ParameterSet:
    """Load a preset by name (``"ebus-18t"``) or a parameter file by path, apply overrides, validate."""
    text_name = str(name_or_path)
    if text_name in preset_names() and not Path(text_name).exists():
        resource = resources.files(PRESET_PACKAGE) / f"{text_name}.toml"
        raw = tomllib.loads(resource.read_text(encoding="utf-8"))
        origin = f"preset {text_name}"
    elif Path(text_name).suffix == ".toml" or Path(text_name).exists():
        raw = read_toml(text_name)
        origin = text_name
    else:
        raise UserInputError(f"no preset or file named {text_name!r}", allowed=", ".join(preset_names()))
    return build_parameters(raw, origin=origin, overrides=overrides)


def build_parameters(raw: Mapping[str, Any], *, origin: str,
                     overrides: Mapping[str, Any] | None = None) -> ParameterSet:
    """Validated parameters from raw TOML data: provenance split off, overrides applied, units converted."""
    values, sources = _split_provenance(raw, origin)
    overrides = dict(overrides or {})
    for key, value in overrides.items():
        _apply_override(values, key, value)
        sources[key] = "override (--set)"
    if "vehicle.mass" in overrides and not {"vehicle.front_axle_load", "vehicle.rear_axle_load"} & set(overrides):
        _rescale_axle_loads(values, origin)
    converted = _convert_units(values, BusParameters, origin, "")
    try:
        model = BusParameters.model_validate(converted)
    except ValidationError as exc:
        raise _one_line(exc, origin) from None
    return ParameterSet(values=model, sources=sources, origin=origin)


def _rescale_axle_loads(values: dict[str, Any], origin: str) -> None:
    vehicle = values.get("vehicle", {})
    mass = to_si(vehicle.get("mass"), "mass", field="vehicle.mass", source="--set")
    loads = {k: to_si(vehicle.get(k), "mass", field=f"vehicle.{k}", source=origin)
             for k in ("front_axle_load", "rear_axle_load")}
    total = sum(loads.values())
    if total > 0:
        for k, load in loads.items():
            vehicle[k] = load * mass / total


def _split_provenance(raw: Mapping[str, Any], origin: str, prefix: str = "") -> tuple[dict, dict]:
    values: dict[str, Any] = {}
    sources: dict[str, str] = {}
    for key, item in raw.items():
        dotted = f"{prefix}{key}"
        if isinstance(item, dict) and "value" in item:
            extra = set(item) - _PROVENANCE_KEYS
            if extra:
                raise UserInputError(f"unknown key(s) {', '.join(sorted(extra))} in a value table",
                                     source=origin, field=dotted, allowed="value, source, note")
            values[key] = item["value"]
            sources[dotted] = str(item.get("source", "unstated"))
        elif isinstance(item, dict):
            sub_values, sub_sources = _split_provenance(item, origin, dotted + ".")
            values[key] = sub_values
            sources.update(sub_sources)
        else:
            values[key] = item
            sources[dotted] = f"as given in {origin}"
    return values, sources


def _apply_override(values: dict[str, Any], key: str, value: Any) -> None:
    parts = key.split(".")
    node = values
    model: type[BaseModel] = BusParameters
    for i, part in enumerate(parts):
        fields = model.model_fields
        if part not in fields:
            where = ".".join(parts[:i]) or "top level"
            raise UserInputError(f"unknown parameter key {key!r}", field="--set",
                                 allowed=f"keys of {where}: {', '.join(fields)}")
        annotation = fields[part].annotation
        if i == len(parts) - 1:
            if isinstance(annotation, type) and issubclass(annotation, BaseModel):
                raise UserInputError(f"{key!r} is a section, not a value", field="--set")
            node[part] = value
            return
        if not (isinstance(annotation, type) and issubclass(annotation, BaseModel)):
            raise UserInputError(f"{'.'.join(parts[:i + 1])!r} is a value, not a section", field="--set")
        node = node.setdefault(part, {})
        model = annotation


def _convert_units(values: Any, model: type[BaseModel], origin: str, prefix: str) -> Any:
    if not isinstance(values, dict):
        raise UserInputError("expected a table", source=origin, field=prefix.rstrip(".") or "top level")
    out = dict(values)
    for name, info in model.model_fields.items():
        if name not in out:
            continue
        annotation = info.annotation
        if isinstance(annotation, type) and issubclass(annotation, BaseModel):
            out[name] = _convert_units(out[name], annotation, origin, f"{prefix}{name}.")
            continue
        kind = kind_of(info)
        if kind and isinstance(out[name], str):
            out[name] = to_si(out[name], kind, field=f"{prefix}{name}", source=origin)
    return out


_CONSTRAINT_WORDS = {"greater_than": ">", "greater_than_equal": ">=", "less_than": "<", "less_than_equal": "<="}


def _one_line(exc: ValidationError, origin: str) -> UserInputError:
    errors = exc.errors(include_url=False)
    first = errors[0]
    key = ".".join(str(p) for p in first["loc"]) or "top level"
    kind = first["type"]
    ctx = first.get("ctx", {}) or {}
    more = f" (and {len(errors) - 1} more problem{'s' if len(errors) > 2 else ''})" if len(errors) > 1 else ""
    allowed = None
    if kind in _CONSTRAINT_WORDS:
        bound = next(iter(ctx.values()))
        message = f"value {first.get('input')!r} is out of range"
        allowed = f"{_CONSTRAINT_WORDS[kind]} {bound}"
    elif kind == "extra_forbidden":
        parent = _model_at(first["loc"][:-1])
        message = "unknown key"
        allowed = ", ".join(parent.model_fields) if parent else None
    elif kind == "missing":
        message = "missing key"
    elif kind in ("float_type", "float_parsing", "int_type", "int_parsing", "int_from_float"):
        message = f"expected a number, got {first.get('input')!r}"
    elif kind in ("bool_type", "bool_parsing"):
        message = f"expected true or false, got {first.get('input')!r}"
    elif kind in ("string_type",):
        message = f"expected a string, got {first.get('input')!r}"
    elif kind in ("model_type", "model_attributes_type", "dict_type"):
        message = "expected a table"
    else:
        message = first["msg"].removeprefix("Value error, ")
    return UserInputError(message + more, source=origin, field=key, allowed=allowed)


def _model_at(loc: tuple) -> type[BaseModel] | None:
    model: type[BaseModel] = BusParameters
    for part in loc:
        info = model.model_fields.get(str(part))
        if info is None or not (isinstance(info.annotation, type) and issubclass(info.annotation, BaseModel)):
            return None
        model = info.annotation
    return model
