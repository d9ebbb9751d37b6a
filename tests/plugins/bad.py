"""Plug-in controllers that are wrong in each way the product must report in one line."""

import numpy as np
from pydrake.common.value import Value
from pydrake.systems.framework import BasicVector, LeafSystem
from pydrake.systems.primitives import ConstantVectorSource

from tests.plugins.good import _Law


def returns_number(scenario):
    """Not a System."""
    return 3


def raises(scenario):
    """The factory itself fails."""
    raise RuntimeError("no gains\nfor this scenario")


def force_too_wide(scenario):
    """A force of n + 1 entries."""
    n = len(scenario.axis_names())
    return _Law(n + 1, [], lambda context, v: np.zeros(n + 1))


def no_force(scenario):
    """An output under another name."""
    source = ConstantVectorSource(np.zeros(len(scenario.axis_names())))
    return source  # its output port is "y0"


def state_too_narrow(scenario):
    """A state input of n instead of 2n."""
    n = len(scenario.axis_names())
    return _Law(n, [("state", n)], lambda context, v: np.zeros(n))


def unknown_input(scenario):
    """An input the closed loop has nothing to connect to."""
    n = len(scenario.axis_names())
    return _Law(n, [("wind", 3)], lambda context, v: np.zeros(n))


class _Abstract(LeafSystem):
    def __init__(self, n):
        super().__init__()
        self.DeclareAbstractInputPort("state", Value[object](None))
        self.DeclareVectorOutputPort("force", BasicVector(n), lambda c, o: o.SetZero())


def abstract_state(scenario):
    """A state input that is not a vector."""
    return _Abstract(len(scenario.axis_names()))


def nan_after_5_s(scenario):
    """A NaN force from t = 5 s on."""
    n = len(scenario.axis_names())
    return _Law(n, [], lambda context, v: np.full(n, np.nan if context.get_time() >= 5 else 0.0))


def inf_after_5_s(scenario):
    """An infinite force from t = 5 s on."""
    n = len(scenario.axis_names())
    return _Law(n, [], lambda context, v: np.full(n, np.inf if context.get_time() >= 5 else 0.0))


def raises_after_5_s(scenario):
    """An exception inside the law at t = 5 s."""
    n = len(scenario.axis_names())

    def law(context, v):
        if context.get_time() >= 5:
            raise ZeroDivisionError("gain schedule ran out")
        return np.zeros(n)

    return _Law(n, [], law)


def raises_at_start(scenario):
    """An exception inside the law from t = 0."""
    n = len(scenario.axis_names())

    def law(context, v):
        raise KeyError("missing table")

    return _Law(n, [], law)


NOT_CALLABLE = 3


def _zero_force_named(name, doc):
    """A zero-force factory whose name is `name`."""

    def factory(scenario):
        return ConstantVectorSource(np.zeros(len(scenario.axis_names())))

    factory.name, factory.__doc__ = name, doc
    return factory


named_pid = _zero_force_named("pid", "A name that is a built-in controller's.")
named_all = _zero_force_named("all", "A name that is a word of the command line.")
badly_named = _zero_force_named("My Law/2", "A name that cannot name a file.")
slash_named = _zero_force_named("law/2", "A name that starts well, then cannot name a file.")
