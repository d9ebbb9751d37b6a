"""Scenarios: the schema, loading with overlays and overrides, validation, and the shipped
presets (presets/), tuned gain overlays (tuned/) and campaign files (campaigns/)."""

from ppc_drake.scenario.loading import (
    apply_assignments,
    assignment,
    dump_scenario,
    field_value,
    load_scenario,
    load_yaml_file,
    package_file,
    preset_names,
    unknown_field_hint,
)
from ppc_drake.scenario.schema import AXIS_NAMES, RBF_BOX_FIELDS, Scenario, ScenarioError
from ppc_drake.scenario.validation import validate

__all__ = [
    "AXIS_NAMES",
    "RBF_BOX_FIELDS",
    "Scenario",
    "ScenarioError",
    "apply_assignments",
    "assignment",
    "dump_scenario",
    "field_value",
    "load_scenario",
    "load_yaml_file",
    "package_file",
    "preset_names",
    "unknown_field_hint",
    "validate",
]
