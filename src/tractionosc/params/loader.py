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

import os
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, Mapping, get_args, get_origin

from pydantic import BaseModel, ValidationError

from ..errors import UserInputError
from ..io_utils import path_exists
from ..toml_input import parse_toml
from ..units import to_si, unit_label
from .fields import kind_of
from .schema import PER_MOTOR_KEYS, PER_MOTOR_SECTIONS, BusParameters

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
                if isinstance(value, dict):  # a table of named sections ([motors.RL], ...)
                    for entry, section in value.items():
                        walk(section, f"{key}.{entry}.")
                    continue
                if value is None:  # an optional value left out (a motor's own value: the shared one applies)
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
        """The values as a TOML document (SI numbers) for result metadata, written by tomlkit (keys quoted and
        strings escaped by the library, never pasted)."""
        import tomlkit

        nested: dict[str, Any] = {}
        for row in self.rows():
            *parents, leaf = row["key"].split(".")
            node = nested
            for part in parents:
                node = node.setdefault(part, {})
            node[leaf] = row["value"]
        return tomlkit.dumps(nested)


def preset_names() -> list[str]:
    """Names of the shipped parameter presets."""
    return sorted(p.name[:-5] for p in resources.files(PRESET_PACKAGE).iterdir() if p.name.endswith(".toml"))


def read_toml(path: str | Path) -> dict[str, Any]:
    """Read a TOML file, turning any I/O or syntax problem into one :class:`UserInputError`."""
    from ..io_utils import read_input

    src = str(path)
    data = read_input(path, "toml")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise UserInputError("not UTF-8 text: not a TOML file", source=src) from None
    return parse_toml(text, src)


#: Tables a parameter file replaces as a whole when it is laid over a preset (``--params``): a file that lists
#: two front motors means those two, not those plus the preset's rear ones.
WHOLE_TABLES = ("axles", "motors")


#: The longest chain of ``base =`` files (a calibrated preset over its prior is two).
MAX_BASE_CHAIN = 16


def _identity(name: str) -> str:
    """A preset's name, or a file's real path: the same file spelled differently is the same file."""
    if name in preset_names() and not path_exists(name):
        return f"preset:{name}"
    try:
        return os.path.realpath(name)
    except (OSError, ValueError):
        return name


def _read_parameter_file(name_or_path: str | Path, _chain: tuple[str, ...] = ()) -> tuple[dict[str, Any], str]:
    """Raw data and origin of a preset or file; ``base = "NAME_OR_FILE"`` lays the file over another one (a
    calibrated preset over its prior: only what changed is written, with its own source)."""
    text_name = str(name_or_path)
    if text_name in preset_names() and not path_exists(text_name):
        resource = resources.files(PRESET_PACKAGE) / f"{text_name}.toml"
        raw, origin = parse_toml(resource.read_text(encoding="utf-8"), f"preset {text_name}"), f"preset {text_name}"
    elif Path(text_name).suffix == ".toml" or path_exists(text_name):
        raw, origin = read_toml(text_name), text_name
    else:
        raise UserInputError(f"no preset or file named {text_name!r}", allowed=", ".join(preset_names()))
    base = raw.pop("base", None)
    if base is None:
        return raw, origin
    if not isinstance(base, str) or not base.strip():
        raise UserInputError(f"got {base!r}", source=origin, field="base", allowed="a preset name or a TOML path")
    if base not in preset_names() and not Path(base).is_absolute() and not origin.startswith("preset "):
        base = str(Path(text_name).parent / base)  # a file's base is relative to the file
    here = _identity(text_name)
    if _identity(base) in {_identity(c) for c in _chain} | {here}:
        raise UserInputError(f"{base!r} is its own base (a cycle after {len(_chain) + 1} files)", source=origin,
                             field="base", allowed="a chain of bases without a cycle")
    if len(_chain) + 1 >= MAX_BASE_CHAIN:
        raise UserInputError(f"a chain of more than {MAX_BASE_CHAIN} files laid over each other", source=origin,
                             field="base", allowed=f"at most {MAX_BASE_CHAIN} files in a chain of bases")
    base_raw, base_origin = _read_parameter_file(base, _chain + (text_name,))
    for table in WHOLE_TABLES:
        if table in raw:
            base_raw.pop(table, None)
    _merge_raw(base_raw, raw)
    return base_raw, f"{origin} (over {base_origin})"


def _merge_raw(base: dict[str, Any], top: Mapping[str, Any]) -> None:
    """Merge raw TOML sections; a value's own table (``{ value, source }``) replaces the base's whole."""
    for key, value in top.items():
        if isinstance(value, dict) and "value" not in value and isinstance(base.get(key), dict):
            _merge_raw(base[key], value)
        else:
            base[key] = value


def load_parameters(name_or_path: str | Path, overrides: Mapping[str, Any] | None = None, *,
                    layer: str | Path | None = None) -> ParameterSet:
    """Load a preset by name (``"ebus-18t"``) or a parameter file by path, lay the parameter file ``layer``
    over it (``--params``: a full preset or a partial one; its ``[axles]`` and ``[motors]`` replace the base's
    whole), apply overrides, validate."""
    raw, origin = _read_parameter_file(name_or_path)
    if layer is None:
        return build_parameters(raw, origin=origin, overrides=overrides)
    values, sources = _split_provenance(raw, origin)
    top_raw, top_origin = _read_parameter_file(layer)
    top_values, top_sources = _split_provenance(top_raw, top_origin)
    for table in WHOLE_TABLES:
        if table in top_values:
            values.pop(table, None)
            sources = {k: v for k, v in sources.items() if not k.startswith(table + ".")}
    _merge(values, top_values)
    sources.update(top_sources)
    return _validated(values, sources, f"{top_origin} (over {origin})", overrides)


def _merge(base: dict[str, Any], top: Mapping[str, Any]) -> None:
    for key, value in top.items():
        if isinstance(value, dict) and isinstance(base.get(key), dict):
            _merge(base[key], value)
        else:
            base[key] = value


def build_parameters(raw: Mapping[str, Any], *, origin: str,
                     overrides: Mapping[str, Any] | None = None) -> ParameterSet:
    """Validated parameters from raw TOML data: provenance split off, overrides applied, units converted."""
    values, sources = _split_provenance(raw, origin)
    return _validated(values, sources, origin, overrides)


def _validated(values: dict[str, Any], sources: dict[str, str], origin: str,
               overrides: Mapping[str, Any] | None) -> ParameterSet:
    overrides = dict(overrides or {})
    for key, value in overrides.items():
        _apply_override(values, key, value)
        sources[key] = "override (--set)"
    axle_keys = {"vehicle.front_axle_load", "vehicle.rear_axle_load"} & set(overrides)
    if "vehicle.mass" in overrides and not axle_keys:
        _rescale_axle_loads(values, origin)
    elif axle_keys and "vehicle.mass" not in overrides:  # a load put on an axle adds to the vehicle's mass
        vehicle = values.get("vehicle", {})
        vehicle["mass"] = sum(to_si(vehicle.get(k), "mass", field=f"vehicle.{k}", source="--set")
                              for k in ("front_axle_load", "rear_axle_load"))
        sources["vehicle.mass"] = "front_axle_load + rear_axle_load (an axle load set by --set)"
    converted = _convert_units(values, BusParameters, origin, "")
    try:
        model = BusParameters.model_validate(converted)
    except ValidationError as exc:
        raise one_line_error(exc, origin) from None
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


def _section_model(annotation: Any) -> tuple[str, type[BaseModel]] | None:
    """``("section", M)`` for a field holding one section, ``("table", M)`` for a table of named sections
    (``dict[str, M]``, as ``[motors.RL]``), None for a value."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return "section", annotation
    args = get_args(annotation)
    if get_origin(annotation) is dict and len(args) == 2 and isinstance(args[1], type) and issubclass(args[1], BaseModel):
        return "table", args[1]
    return None


def _apply_override(values: dict[str, Any], key: str, value: Any) -> None:
    """Set dotted ``key`` in the raw ``values``; a shared drive or motor key (``motor.peak_torque``) sets every
    motor's value, so the motors' own values of that key are dropped."""
    parts = key.split(".")
    node = values
    model: type[BaseModel] = BusParameters
    i = 0
    while i < len(parts):
        part = parts[i]
        fields = model.model_fields
        if part not in fields:
            where = ".".join(parts[:i]) or "top level"
            raise UserInputError(f"unknown parameter key {key!r}", field="--set",
                                 allowed=f"keys of {where}: {', '.join(fields)}")
        child = _section_model(fields[part].annotation)
        if i == len(parts) - 1:
            if child is not None:
                raise UserInputError(f"{key!r} is a section, not a value", field="--set")
            node[part] = value
            break
        if child is None:
            raise UserInputError(f"{'.'.join(parts[:i + 1])!r} is a value, not a section", field="--set")
        node = node.setdefault(part, {})
        if not isinstance(node, dict):
            raise UserInputError(f"{'.'.join(parts[:i + 1])!r} is not a table in the file", field="--set")
        kind, model = child
        if kind == "table":  # the next part names the entry (a new name adds one)
            i += 1
            if i == len(parts) - 1:
                raise UserInputError(f"{key!r} is a section, not a value", field="--set",
                                     allowed=f"{key}.<key> with a key of {', '.join(model.model_fields)}")
            node = node.setdefault(parts[i], {})
        i += 1
    if len(parts) == 2 and parts[0] in PER_MOTOR_SECTIONS and PER_MOTOR_KEYS.get(parts[1]) == parts[0]:
        for block in (values.get("motors") or {}).values():
            if isinstance(block, dict):
                block.pop(parts[1], None)


def convert_units(values: Any, model: type[BaseModel], origin: str, prefix: str) -> Any:
    """``values`` (raw TOML) with every quantity string of ``model``'s fields converted to SI; errors name
    ``origin`` and the key under ``prefix``."""
    return _convert_units(values, model, origin, prefix)


def _convert_units(values: Any, model: type[BaseModel], origin: str, prefix: str) -> Any:
    if not isinstance(values, dict):
        raise UserInputError("expected a table", source=origin, field=prefix.rstrip(".") or "top level")
    out = dict(values)
    for name, info in model.model_fields.items():
        if name not in out:
            continue
        child = _section_model(info.annotation)
        if child is not None and child[0] == "section":
            out[name] = _convert_units(out[name], child[1], origin, f"{prefix}{name}.")
            continue
        if child is not None:
            table = out[name]
            if not isinstance(table, dict):
                raise UserInputError("expected a table", source=origin, field=f"{prefix}{name}")
            out[name] = {entry: _convert_units(section, child[1], origin, f"{prefix}{name}.{entry}.")
                         for entry, section in table.items()}
            continue
        kind = kind_of(info)
        if kind and isinstance(out[name], str):
            out[name] = to_si(out[name], kind, field=f"{prefix}{name}", source=origin)
    return out


_CONSTRAINT_WORDS = {"greater_than": ">", "greater_than_equal": ">=", "less_than": "<", "less_than_equal": "<="}


def one_line_error(exc: ValidationError, origin: str, *, prefix: str = "",
                   model: type[BaseModel] = BusParameters) -> UserInputError:
    """The first problem of a pydantic validation of ``model`` as one :class:`UserInputError` naming ``origin``
    and the dotted key (under ``prefix``), with what is allowed; the count of further problems said."""
    errors = exc.errors(include_url=False)
    first = errors[0]
    key = ".".join([prefix] * bool(prefix) + [str(p) for p in first["loc"]]) or "top level"
    kind = first["type"]
    ctx = first.get("ctx", {}) or {}
    more = f" (and {len(errors) - 1} more problem{'s' if len(errors) > 2 else ''})" if len(errors) > 1 else ""
    allowed = None
    if kind in _CONSTRAINT_WORDS:
        bound = next(iter(ctx.values()))
        message = f"value {first.get('input')!r} is out of range"
        allowed = f"{_CONSTRAINT_WORDS[kind]} {bound}"
    elif kind == "extra_forbidden":
        parent = _model_at(first["loc"][:-1], model)
        message = "unknown key"
        allowed = ", ".join(parent.model_fields) if parent else None
    elif kind == "missing":
        message = "missing key"
    elif kind in ("float_type", "float_parsing"):
        message = f"expected a number, got {first.get('input')!r}"
    elif kind in ("int_type", "int_parsing", "int_from_float"):
        message = f"expected a whole number, got {first.get('input')!r}"
    elif kind in ("bool_type", "bool_parsing"):
        message = f"expected true or false, got {first.get('input')!r}"
    elif kind in ("string_type",):
        message = f"expected a string, got {first.get('input')!r}"
    elif kind in ("model_type", "model_attributes_type", "dict_type"):
        message = "expected a table"
    else:
        message = first["msg"].removeprefix("Value error, ")
    return UserInputError(message + more, source=origin, field=key, allowed=allowed)


def _model_at(loc: tuple, model: type[BaseModel] = BusParameters) -> type[BaseModel] | None:
    parts = list(loc)
    while parts:
        info = model.model_fields.get(str(parts.pop(0)))
        child = _section_model(info.annotation) if info is not None else None
        if child is None:
            return None
        kind, model = child
        if kind == "table":
            if not parts:
                return None
            parts.pop(0)
    return model
