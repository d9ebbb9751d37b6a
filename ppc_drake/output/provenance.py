"""What produced a result: the versions and the source hash of the code that made it, written
beside it."""

import ast
import functools
import hashlib
import platform
from importlib import metadata
from pathlib import Path

import numpy as np

import ppc_drake

PACKAGE = Path(__file__).parent.parent


def _module_file(name):
    """The file of package module `name` ("ppc_drake.x.y"), or None if it is not one."""
    path = PACKAGE.parent.joinpath(*name.split("."))
    for candidate in (path.with_suffix(".py"), path / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _imported(path):
    """The package modules one file imports, anywhere in it (inside functions too)."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names |= {a.name for a in node.names if a.name.split(".")[0] == PACKAGE.name}
        elif isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] == PACKAGE.name:
            names.add(node.module)  # and the names that are modules themselves:
            names |= {f"{node.module}.{a.name}" for a in node.names}
            if node.module == PACKAGE.name:  # the public API, loaded on first use
                names |= {ppc_drake._API[a.name] for a in node.names if a.name in ppc_drake._API}
    return {n for n in names if _module_file(n) is not None}


def imported_closure(module):
    """The files of every package module that `module` imports, directly or through others,
    with the packages' __init__ files that importing them runs."""
    if _module_file(module) is None or module.split(".")[0] != PACKAGE.name:
        raise ValueError(f"{module!r} is not a module of {PACKAGE.name}")
    seen, todo = set(), [module]
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        parts = name.split(".")
        todo += [".".join(parts[:i]) for i in range(1, len(parts))]
        todo += sorted(_imported(_module_file(name)))
    return {_module_file(n) for n in seen}


@functools.cache
def source_hash(producer=None):
    """SHA-256 (first 16 hex digits) of the sources that can change a result, and of every data
    file (presets, overlays, campaigns). With `producer`, the module that makes the result
    ("ppc_drake.studies.campaign"), the sources are the package files it can import, directly
    or not: what its results are a function of. Without, the whole package: what changes when
    any code could change a result."""
    files = imported_closure(producer) if producer else set(PACKAGE.rglob("*.py"))
    files |= set(PACKAGE.rglob("*.yaml"))
    digest = hashlib.sha256()
    # readme.py only renders the README from result files: it changes no result.
    for path in sorted(p for p in files if p.is_file() and p.name != "readme.py"):
        digest.update(
            path.relative_to(PACKAGE).as_posix().encode() + b"\0" + path.read_bytes() + b"\0"
        )
    return digest.hexdigest()[:16]


def versions(producer=None):
    """The versions that produced a result: Python, drake, numpy, numba (it compiles the law, so
    its code generation can move the last digits), ppc-drake and its source hash; with
    `producer` (a module name), the hash of the sources that module can import, and its name."""
    v = {
        "python": platform.python_version(),
        "drake": metadata.version("drake"),
        "numpy": np.__version__,
        "numba": metadata.version("numba"),
        "ppc_drake": metadata.version("ppc-drake"),
        "ppc_drake_source": source_hash(producer),
    }
    if producer:
        v["ppc_drake_producer"] = producer
    return v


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
