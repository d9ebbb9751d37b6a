"""What produced a result: the versions and the package's source hash, written beside it."""

import hashlib
import platform
from importlib import metadata
from pathlib import Path

import numpy as np


def source_hash():
    """SHA-256 (first 16 hex digits) of the package's own sources and data files: what changes
    when any code, preset or overlay that could change a result does."""
    package = Path(__file__).parent.parent
    digest = hashlib.sha256()
    # readme.py only renders the README from result files: it changes no result.
    for path in sorted(
        p
        for p in package.rglob("*")
        if p.suffix in (".py", ".yaml") and p.is_file() and p.name != "readme.py"
    ):
        digest.update(
            path.relative_to(package).as_posix().encode() + b"\0" + path.read_bytes() + b"\0"
        )
    return digest.hexdigest()[:16]


def versions():
    """The versions that produced a result: Python, drake, numpy, numba (it compiles the law, so
    its code generation can move the last digits), ppc-drake and its source hash."""
    return {
        "python": platform.python_version(),
        "drake": metadata.version("drake"),
        "numpy": np.__version__,
        "numba": metadata.version("numba"),
        "ppc_drake": metadata.version("ppc-drake"),
        "ppc_drake_source": source_hash(),
    }


def machine():
    """What a timing was measured on: the CPU, Python, drake, numpy, numba, the platform, and
    the package's source hash (the code timed)."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    v = versions()
    return {
        "cpu": cpu,
        "python": v["python"],
        "drake": v["drake"],
        "numpy": v["numpy"],
        "numba": v["numba"],
        "platform": platform.platform(),
        "ppc_drake_source": v["ppc_drake_source"],
    }
