"""The choices the paper leaves to us, varied, and whether the report's verdicts survive them.

Two studies, each run by `ppc-drake report`:
- the RBF design: box reach x width x node count (3 x 3 x 2 designs), each flying the paper's
  literal gains and the tuned paper-orbit preset with the full law and both ablations; the
  ablation verdicts are recomputed for every design;
- the adaptive-law drive: held (the drives of each sample, our default) or continuous (the
  paper's continuous-time laws), on the literal gains, the ablations and paper-orbit.
Runs go through the study executors (studies/executors.py, RunTask rows), so the studies use
every core.
"""

import csv
import itertools
import tempfile
from pathlib import Path

from ppc_drake.output.files import write_csv
from ppc_drake.output.markdown import table_lines
from ppc_drake.scenario import assignment, dump_scenario, load_scenario
from ppc_drake.simulation.run_status import status_counts
from ppc_drake.studies.campaign import RunTask, map_runs
from ppc_drake.studies.executors import Executor
from ppc_drake.studies.verdicts import ablation_verdict, outcome

# How close to the bound the boxes reach (|e| = reach e_h), the Gaussian width (normalised
# units) and the node counts (l1, l2): the paper's counts and a denser pair.
BOX_REACHES = (0.5, 0.95, 0.995)
WIDTHS = (0.25, 0.5, 1.0)
NODE_COUNTS = ((8, 256), (27, 729))
ABLATION_FAMILY = ("ppc", "ppc-only", "rbfnn-only")
TUNED_SEEDS = (0, 1, 2)
DRIVES = ("held", "continuous")

ROW_KEYS = (
    "study",
    "reach",
    "width",
    "l1",
    "l2",
    "drive",
    "scenario",
    "seed",
    "controller",
    "status",
    "completed_s",
    "breach_t_s",
    "breach_axis",
    "steady_max_abs_error_m",
    "message",
)


def designs():
    """Every (reach, width, (l1, l2)) of the RBF grid, the preset's design among them."""
    return list(itertools.product(BOX_REACHES, WIDTHS, NODE_COUNTS))


def _design_assignments(reach, width, nodes, drive="held"):
    values = {
        "ppc.rbf_box_reach": reach,
        "ppc.rbf_width": width,
        "ppc.l1": nodes[0],
        "ppc.l2": nodes[1],
        "ppc.adaptive_drive": drive,
    }
    return tuple(assignment(k, v) for k, v in values.items())


def _tasks(folder):
    """(task, labels) for both studies; labels are the row's design columns."""
    texts = {
        name: dump_scenario(load_scenario(name)) for name in ("paper-orbit-literal", "paper-orbit")
    }
    out, index = [], 0

    def add(study, reach, width, nodes, drive, name, seed, controller):
        nonlocal index
        assignments = _design_assignments(reach, width, nodes, drive) + (f"random_seed={seed}",)
        task = RunTask(
            name, texts[name], assignments, index, controller, str(Path(folder) / f"{index}.npy")
        )
        out.append(
            (
                task,
                {
                    "study": study,
                    "reach": reach,
                    "width": width,
                    "l1": nodes[0],
                    "l2": nodes[1],
                    "drive": drive,
                    "scenario": name,
                    "seed": seed,
                },
            )
        )
        index += 1

    for reach, width, nodes in designs():
        for controller in ABLATION_FAMILY:
            add("rbf", reach, width, nodes, "held", "paper-orbit-literal", 0, controller)
            for seed in TUNED_SEEDS:
                add("rbf", reach, width, nodes, "held", "paper-orbit", seed, controller)
    preset = load_scenario("paper-orbit").ppc
    design = (preset.rbf_box_reach, preset.rbf_width, (preset.l1, preset.l2))
    for drive in DRIVES:
        for controller in ABLATION_FAMILY:
            add("drive", *design, drive, "paper-orbit-literal", 0, controller)
        add("drive", *design, drive, "paper-orbit", 0, "ppc")
    return out


def run_studies(csv_path, executor=Executor(), log=print):
    """Fly both studies; write their rows to csv_path; return the rows (dicts, CSV strings)."""
    with tempfile.TemporaryDirectory() as folder:  # the runs' envelope series are not kept
        tasks = _tasks(folder)
        labels = {task.index: label for task, label in tasks}
        rows = {}

        def record(task, row):
            rows[task.index] = {**labels[task.index], **row}
            if len(rows) % 25 == 0 or len(rows) == len(tasks):
                log(f"  design choices: {len(rows)}/{len(tasks)} runs")

        map_runs([t for t, _ in tasks], record, executor)
    write_csv(csv_path, [{k: rows[i].get(k, "") for k in ROW_KEYS} for i in sorted(rows)], ROW_KEYS)
    return read_rows(csv_path)


def read_rows(csv_path):
    """The rows of a written study file."""
    with open(csv_path, newline="") as f:
        return list(csv.DictReader(f))


def _literal_metrics(row):
    """The fields of a row that the verdict functions read, as a metrics.json entry."""
    breach = (
        {"t_s": float(row["breach_t_s"]), "axis": row["breach_axis"]} if row["breach_t_s"] else None
    )
    steady = row["steady_max_abs_error_m"]
    return {
        "status": row["status"],
        "completed_s": float(row["completed_s"] or 0.0),
        "breach": breach,
        "steady_max_abs_error_m": [float(steady)] if steady else None,
    }


def _counts(rows):
    """The rows of one design's tuned runs as a summary entry: complete with every seed."""
    counts = status_counts(r["status"] for r in rows)
    return {
        **counts,
        "runs": len(rows),
        "simulated": len(rows) - counts["invalid"],
        "complete": sorted(int(r["seed"]) for r in rows) == sorted(TUNED_SEEDS),
    }


def rbf_table(rows):
    """Per RBF design: the literal outcomes, the tuned runs' worst steady error, and the two
    ablation verdicts recomputed with that design."""
    table = []
    for reach, width, (l1, l2) in designs():
        mine = [
            r
            for r in rows
            if r["study"] == "rbf"
            and float(r["reach"]) == reach
            and float(r["width"]) == width
            and int(r["l1"]) == l1
        ]
        literal = {
            r["controller"]: _literal_metrics(r)
            for r in mine
            if r["scenario"] == "paper-orbit-literal"
        }
        tuned = {
            c: [r for r in mine if r["scenario"] == "paper-orbit" and r["controller"] == c]
            for c in ABLATION_FAMILY
        }
        worst = {
            c: max(
                (
                    float(r["steady_max_abs_error_m"])
                    for r in tuned[c]
                    if r["steady_max_abs_error_m"]
                ),
                default=None,
            )
            for c in ABLATION_FAMILY
        }
        table.append(
            {
                "reach": reach,
                "width": width,
                "l1": l1,
                "l2": l2,
                "literal": literal,
                "tuned_counts": {c: _counts(tuned[c]) for c in ABLATION_FAMILY},
                "tuned_worst_steady_m": worst,
                "ppc_only_verdict": ablation_verdict(
                    ablation_literal=literal["ppc-only"],
                    full_literal=literal["ppc"],
                    ablation_tuned=_counts(tuned["ppc-only"]),
                    full_tuned=_counts(tuned["ppc"]),
                ),
                "rbfnn_only_verdict": ablation_verdict(
                    ablation_literal=literal["rbfnn-only"],
                    full_literal=literal["ppc"],
                    ablation_tuned=_counts(tuned["rbfnn-only"]),
                    full_tuned=_counts(tuned["ppc"]),
                ),
            }
        )
    return table


def drive_table(rows):
    """Per drive reading: how each run of the comparison ended."""
    return {
        drive: {
            (r["scenario"], r["controller"]): r
            for r in rows
            if r["study"] == "drive" and r["drive"] == drive
        }
        for drive in DRIVES
    }


def row_outcome(row):
    """How a study row ended, in words, with the breach axis or how close to the bound it was."""
    words = outcome(_literal_metrics(row))
    if "|e|/e_h" in row["message"]:
        words += " (" + row["message"][row["message"].rindex("|e|/e_h") :].rstrip(")") + ")"
    if row["steady_max_abs_error_m"]:
        words += f", steady max |e| {1000 * float(row['steady_max_abs_error_m']):.1f} mm"
    return words


def rbf_markdown(table):
    """The RBF sensitivity table and whether each ablation verdict survives the grid."""
    header = (
        "boxes reach",
        "width",
        "l1 / l2",
        "literal: PPC",
        "literal: PPC only",
        "literal: RBFNN only",
        "tuned (3 seeds): worst steady max |e|, PPC / PPC only / RBFNN only",
        "PPC-only verdict",
        "RBFNN-only verdict",
    )
    rows = []
    for d in table:
        lit = d["literal"]
        worst = " / ".join(
            f"{1000 * v:.1f}" if v is not None else "none"
            for v in d["tuned_worst_steady_m"].values()
        )
        tuned_failed = sum(
            c["breached"] + c["stalled"] + c["failed"] for c in d["tuned_counts"].values()
        )
        rows.append(
            [
                f"{d['reach']:g} e_h",
                f"{d['width']:g}",
                f"{d['l1']} / {d['l2']}",
                *(outcome(lit[c]) for c in ABLATION_FAMILY),
                f"{worst} mm" + (f" ({tuned_failed} runs failed)" if tuned_failed else ""),
                d["ppc_only_verdict"],
                d["rbfnn_only_verdict"],
            ]
        )
    lines = table_lines(header, rows)
    lines.append("")
    for key, name in (("ppc_only_verdict", "PPC only"), ("rbfnn_only_verdict", "RBFNN only")):
        words = {}
        for d in table:
            words.setdefault(d[key], 0)
            words[d[key]] += 1
        if len(words) == 1:
            lines.append(
                f"- {name}: the same verdict in all {len(table)} designs ({next(iter(words))}): "
                "robust to the RBF design."
            )
        else:
            lines.append(
                f"- {name}: the verdict **depends on the RBF design**: "
                + "; ".join(f"{v} in {k} of {len(table)}" for v, k in words.items())
                + "."
            )
    return "\n".join(lines)


def drive_markdown(drives):
    """Held against continuous drives, one row per run of the comparison."""
    rows = [
        [
            f"{scenario} / {controller}",
            row_outcome(drives["held"][(scenario, controller)]),
            row_outcome(drives["continuous"][(scenario, controller)])
            if (scenario, controller) in drives["continuous"]
            else "not run",
        ]
        for scenario, controller in drives["held"]
    ]
    lines = table_lines(("run", "held drives (default)", "continuous drives"), rows)
    return "\n".join(lines)


def rbf_json(table):
    """The RBF table as plain data for report.json."""
    return [
        {
            **{
                k: d[k]
                for k in (
                    "reach",
                    "width",
                    "l1",
                    "l2",
                    "tuned_worst_steady_m",
                    "tuned_counts",
                    "ppc_only_verdict",
                    "rbfnn_only_verdict",
                )
            },
            "literal": {
                c: {
                    "status": m["status"],
                    "breach_t_s": m["breach"]["t_s"] if m["breach"] else None,
                }
                for c, m in d["literal"].items()
            },
        }
        for d in table
    ]
