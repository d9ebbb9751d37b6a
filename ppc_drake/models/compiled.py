"""numba's compiler as this package uses it: for the per-sample arithmetic that the numpy
references (models/ppc_law.py, models/actuators.py) would spend in per-call overhead."""

import numba


def compiled(function):
    """numba.njit with numpy's floating-point semantics (a division by zero gives inf or NaN, as
    in the reference, not ZeroDivisionError), cached on disk where a cache can be written. No
    fastmath: it would reorder sums and break the agreement with the reference."""
    try:
        return numba.njit(cache=True, error_model="numpy")(function)
    except RuntimeError:  # no writable cache location: compile in each process instead
        return numba.njit(error_model="numpy")(function)
