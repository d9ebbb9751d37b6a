"""Files are written whole or not at all."""

import pytest

from ppc_drake.output.files import write_atomic, write_csv, write_json


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "metrics.json"
    target.write_text("old")

    def half_then_fail(tmp):
        with open(tmp, "w") as f:
            f.write("half")
        raise RuntimeError("killed mid-write")

    with pytest.raises(RuntimeError):
        write_atomic(target, half_then_fail)
    assert target.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["metrics.json"]


def test_json_and_csv_are_written_whole(tmp_path):
    write_json(tmp_path / "a.json", {"x": 1})
    assert (tmp_path / "a.json").read_text() == '{\n  "x": 1\n}\n'
    write_csv(tmp_path / "a.csv", [{"run": 0, "status": "ok"}, {"run": 1, "status": None}])
    assert (tmp_path / "a.csv").read_text().splitlines() == ["run,status", "0,ok", "1,"]
    assert (tmp_path / "a.csv").stat().st_mode & 0o777 == 0o644
