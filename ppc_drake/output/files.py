"""Files written whole or not at all: a reader (or a killed writer) never sees half of one."""

import csv
import json
import os
import tempfile
from pathlib import Path


def write_atomic(path, write):
    """Call write(temporary_path) in path's folder, then rename it to path."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=path.suffix)
    os.close(fd)
    os.chmod(tmp, 0o644)  # mkstemp's 0600 is for secrets; results are for sharing
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_text(path, text):
    """Write text to path atomically."""
    write_atomic(path, lambda tmp: Path(tmp).write_text(text))


def write_json(path, data):
    """Write data as indented JSON to path atomically."""
    write_text(path, json.dumps(data, indent=2) + "\n")


def write_csv(path, rows, fieldnames=None):
    """Write dict rows as CSV (header first; fieldnames default to the first row's keys)."""

    def write(tmp):
        with open(tmp, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=fieldnames or list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)

    write_atomic(path, write)
