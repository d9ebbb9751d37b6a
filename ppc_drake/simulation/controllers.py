"""The controllers a closed loop can fly: the built-in ones by name, and a user's own (a plug-in)
by `package.module:factory` or `path/to/file.py:factory` (docs/plugins.md).

A controller has a name, which is what rows, files, plots and tables call it, and a spec, which
is what selects it again (a worker process or a rerun resolves the spec): for a built-in
controller both are its name.
"""

import dataclasses as dc
import functools
import hashlib
import importlib
import importlib.util
import re
import sys
from pathlib import Path

from pydrake.systems.framework import System

from ppc_drake.models.ppc_law import PPC_FAMILY
from ppc_drake.systems.plugin_controller import PLUGIN_INPUTS, PluginController, PluginError

__all__ = [
    "CONTROLLERS",
    "FILTERED",
    "PLUGIN_INPUTS",
    "RESERVED",
    "Controller",
    "PluginError",
    "resolve_controller",
    "resolve_controllers",
]

# The paper's controller, its two ablations (docs/model.md §4.4), our feed-forward variants
# (the PPC family, models/ppc_law.PPC_FAMILY), the PID baseline, the PID with the safety filter
# and the corridor MPC (docs/mpc-cbf.md).
CONTROLLERS = (*PPC_FAMILY, "pid", "pid-cbf", "mpc")
# The controllers whose force passes the corridor's barrier filter before it is held.
FILTERED = ("pid-cbf", "ppc-ff-cbf")
# Words the command line gives a meaning of its own.
RESERVED = ("both", "all")
_NAME = re.compile(r"[a-z0-9][a-z0-9_.-]*")


@dc.dataclass(frozen=True)
class Controller:
    """A controller as the studies see it: its name, its spec, and for a plug-in its factory
    and the SHA-256 (first 16 hex digits) of the file that defines it."""

    name: str
    spec: str
    factory: object = None  # make(scenario) -> a Drake System; None for a built-in controller
    source_sha256: str | None = None

    @property
    def is_plugin(self):
        """True for a user's controller."""
        return self.factory is not None

    def make_system(self, scenario):
        """The plug-in's Drake system for `scenario`, held per control period and checked."""
        who = f"controller {self.spec}"
        try:
            system = self.factory(scenario)
        except Exception as err:  # the user's code: whatever it raises, one line
            raise PluginError(f"{who}: the factory raised {_one_line(err)}") from None
        if not isinstance(system, System):
            raise PluginError(
                f"{who}: the factory returned {type(system).__name__}, not a Drake System"
            )
        return PluginController(
            system,
            n_axes=len(scenario.axis_names()),
            period_s=scenario.control_period_s,
            who=who,
        )


def _one_line(err):
    return f"{type(err).__name__}: {' '.join(str(err).split())}"


def _load_module(where, spec):
    """The plug-in's module, imported by dotted name or from a .py file (relative to the
    working directory)."""
    if where.endswith(".py"):
        path = Path(where)
        if not path.is_file():
            raise PluginError(f"controller {spec}: no file {where}")
        name = f"ppc_drake_plugin_{hashlib.sha256(str(path.resolve()).encode()).hexdigest()[:12]}"
        module_spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(module_spec)
        sys.modules[name] = module  # what pickle and dataclasses look a module up by
        try:
            module_spec.loader.exec_module(module)
        except Exception as err:
            del sys.modules[name]
            raise PluginError(
                f"controller {spec}: importing {where} raised {_one_line(err)}"
            ) from None
        return module
    try:
        return importlib.import_module(where)
    except Exception as err:  # ModuleNotFoundError, or whatever the module raises on import
        raise PluginError(f"controller {spec}: cannot import {where} ({_one_line(err)})") from None


@functools.cache
def resolve_controller(spec):
    """The Controller that `spec` names: a built-in name (CONTROLLERS) or a plug-in's
    `module:factory` / `file.py:factory`; PluginError (one line) if it cannot be used."""
    if spec in CONTROLLERS:
        return Controller(name=spec, spec=spec)
    where, sep, attribute = spec.rpartition(":")
    if not sep or not where or not attribute:
        raise PluginError(
            f"controller {spec!r}: not one of {', '.join(CONTROLLERS)}, and not a plug-in "
            "(package.module:factory or path/to/file.py:factory)"
        )
    module = _load_module(where, spec)
    factory = getattr(module, attribute, None)
    if not callable(factory):
        raise PluginError(f"controller {spec}: {where} has no callable {attribute!r}")
    stem = Path(where).stem if where.endswith(".py") else where.rpartition(".")[2]
    name = getattr(factory, "name", None) or stem
    if not isinstance(name, str) or not _NAME.fullmatch(name):
        raise PluginError(
            f"controller {spec}: its name {name!r} must be lower-case letters, digits, "
            "'.', '_' or '-' (it names files and table rows)"
        )
    if name in CONTROLLERS or name in RESERVED:
        taken = "a built-in controller's" if name in CONTROLLERS else "a word of the command line"
        raise PluginError(
            f"controller {spec}: its name {name!r} is {taken}; give the factory another "
            "(factory.name = ...)"
        )
    source = getattr(module, "__file__", None)
    digest = hashlib.sha256(Path(source).read_bytes()).hexdigest()[:16] if source else None
    return Controller(name=name, spec=spec, factory=factory, source_sha256=digest)


def resolve_controllers(specs):
    """The Controllers of `specs`, in order; PluginError if two share a name."""
    controllers = [resolve_controller(s) for s in specs]
    names = [c.name for c in controllers]
    for name in names:
        if names.count(name) > 1:
            clash = [c.spec for c in controllers if c.name == name]
            raise PluginError(f"controllers {' and '.join(clash)} share the name {name!r}")
    return controllers
