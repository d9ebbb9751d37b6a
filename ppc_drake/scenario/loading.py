"""Scenarios from presets, YAML overlays and KEY=VALUE overrides; written back as YAML that
reruns them exactly."""

import dataclasses as dc
import difflib
import re
import typing
from importlib import resources
from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

from ppc_drake.scenario.schema import Scenario, ScenarioError
from ppc_drake.scenario.validation import validate


def package_file(folder, name):
    """A YAML file shipped with the package: folder is "presets", "tuned", "tune",
    "campaigns" or "search"."""
    return resources.files("ppc_drake.scenario") / folder / name


def preset_names():
    """The names of the scenarios shipped with the package."""
    folder = resources.files("ppc_drake.scenario") / "presets"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".yaml"))


def _field_names(schema, seen=None):
    """Every field name in the schema tree of `schema` (dataclasses and pydrake's __fields__)."""
    seen = set() if seen is None else seen
    if schema in seen:
        return set()
    seen.add(schema)
    if dc.is_dataclass(schema):
        hints = typing.get_type_hints(schema)
        names = set(hints)
        kinds = list(hints.values())
    elif hasattr(schema, "__fields__"):
        names = {f.name for f in schema.__fields__}
        kinds = [f.type for f in schema.__fields__]
    else:
        return set()
    while kinds:
        kind = kinds.pop()
        kinds += list(typing.get_args(kind))  # X | None, list[X]
        names |= _field_names(kind, seen)
    return names


def unknown_field_hint(message, schema):
    """ " (did you mean 'K11'?)" for the first unknown field named in a yaml_load_typed message."""
    found = re.search(r"fields \['([^']+)'", message)
    if not found:
        return ""
    names = sorted(_field_names(schema))
    wrong = found.group(1)
    if wrong in names:  # a field of another group: the message cannot say which one was meant
        return ""
    same_case = [n for n in names if n.lower() == wrong.lower()]
    close = same_case or difflib.get_close_matches(wrong, names, n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _read(path):
    try:
        return Path(path).read_text()
    except OSError as err:
        raise ScenarioError(f"--config {path}: cannot read ({err.strerror})") from None


def _load(schema, text, where, defaults):
    """yaml_load_typed with its errors as one ScenarioError line that says where."""
    try:
        return yaml_load_typed(schema=schema, data=text, defaults=defaults)
    except AssertionError:  # what yaml_load_typed raises for a scalar where a mapping belongs
        raise ScenarioError(f"{where}: a value is given where a group of fields belongs") from None
    except Exception as err:  # yaml_load_typed raises RuntimeError/ValueError/yaml errors
        msg = " ".join(str(err).split())
        raise ScenarioError(f"{where}: {msg}{unknown_field_hint(msg, schema)}") from None


def _overlay(scenario, text, where):
    return _load(Scenario, text, where, scenario)


def _set_to_yaml(assignment):
    """Turn 'ppc.K11=5' into the YAML text 'ppc: {K11: 5}'."""
    key, sep, value = assignment.partition("=")
    if not sep or not key.strip():
        raise ScenarioError(f"--set {assignment!r}: expected KEY=VALUE")
    text = value.strip() or "''"
    for part in reversed(key.strip().split(".")):
        text = f"{{{part}: {text}}}"
    return text[1:-1]


def assignment(key, value):
    """The KEY=VALUE text that sets `key` to `value` (a float, or each of a vector's, to its
    last bit)."""
    if isinstance(value, float):
        return f"{key}={value!r}"
    if isinstance(value, (list, tuple, np.ndarray)):
        return f"{key}=[{', '.join(repr(float(v)) for v in value)}]"
    return f"{key}={value}"


def field_value(scenario, key):
    """The value of the dotted scenario key (e.g. "ppc.K11"); ScenarioError if there is none."""
    value = scenario
    for part in key.split("."):
        if isinstance(value, dict):  # controller_gains: its keys are the plug-in's gains
            if part not in value:
                raise ScenarioError(f"{key!r} is not a scenario field")
            value = value[part]
            continue
        # A group is a dataclass or a pydrake schema class (simulator_config); a number is not.
        group = dc.is_dataclass(value) or hasattr(type(value), "__fields__")
        if not group or not hasattr(value, part):
            raise ScenarioError(f"{key!r} is not a scenario field")
        value = getattr(value, part)
    return value


def apply_assignments(scenario, assignments):
    """The scenario with KEY=VALUE overrides applied, validated."""
    for assignment in assignments:
        scenario = _overlay(scenario, _set_to_yaml(assignment), f"--set {assignment}")
    validate(scenario)
    return scenario


def load_scenario(name="paper-orbit", config_files=(), assignments=(), *, overlay_text=None):
    """Build a scenario from a preset name, YAML overlays (files, then overlay_text) and KEY=VALUE
    overrides, then validate it."""
    if name not in preset_names():
        raise ScenarioError(f"scenario: unknown {name!r}; known: {', '.join(preset_names())}")
    preset = package_file("presets", f"{name}.yaml")
    scenario = _overlay(Scenario(), preset.read_text(), f"preset {name}")
    scenario.name = name
    for path in config_files:
        scenario = _overlay(scenario, _read(path), f"--config {path}")
    if overlay_text is not None:
        scenario = _overlay(scenario, overlay_text, "scenario overlay")
    return apply_assignments(scenario, assignments)


def load_yaml_file(schema, path, defaults):
    """A YAML file of `schema` laid over `defaults`; ScenarioError names the file and the fault."""
    return _load(schema, _read(path), f"--config {path}", defaults)


def _with_nulls(value, data):
    """`data` (the plain YAML tree of dataclass `value`) with every None field written as null.

    yaml_dump_typed leaves out fields that are None; loaded over a preset, such a file would
    keep the preset's value (its plant, its steady_from_s) instead of None.
    """
    out = {}
    for field in dc.fields(value):
        item = getattr(value, field.name)
        if item is None:
            out[field.name] = None
        elif field.name not in data:
            continue
        elif dc.is_dataclass(item):
            out[field.name] = _with_nulls(item, data[field.name])
        elif isinstance(item, list) and item and dc.is_dataclass(item[0]):
            out[field.name] = [_with_nulls(x, d) for x, d in zip(item, data[field.name])]
        else:
            out[field.name] = data[field.name]
    return out


def dump_scenario(scenario):
    """The fully resolved scenario as YAML text: laid over any preset with --config, it gives
    this scenario exactly (every field written, None as null, floats to the last bit)."""
    import yaml  # PyYAML, which pydrake's own YAML support requires

    data = yaml.safe_load(yaml_dump_typed(scenario))
    return yaml.safe_dump(
        _with_nulls(scenario, data), sort_keys=False, default_flow_style=None, width=100
    )
