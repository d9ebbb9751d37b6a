"""Figures of runs, campaigns, searches and the towing study, drawn on matplotlib Figures
(never pyplot: the program's backend is left alone and no window is opened)."""

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from ppc_drake.models.prescribed_performance import prescribed_bound

_STYLE = {
    "ppc": dict(color="tab:blue", label="PPC-RBFNN"),
    "pid": dict(color="tab:orange", label="PID"),
    "ppc-only": dict(color="tab:green", label="PPC only"),
    "rbfnn-only": dict(color="tab:purple", label="RBFNN only"),
    "ppc-ff": dict(color="tab:red", label="PPC-FF (ours)"),
    "ppc-ff-bias": dict(color="tab:cyan", label="PPC-FF-bias (ours)"),
}
# Plug-in controllers (docs/plugins.md), by their names: colours no built-in uses.
_PLUGIN_COLORS = ("tab:brown", "tab:pink", "tab:olive", "tab:gray", "gold")


def style(name):
    """The colour and legend label of a controller's curves: a plug-in is labelled by its name
    and coloured by it (the same name, the same colour, in every figure)."""
    if name in _STYLE:
        return _STYLE[name]
    index = sum(name.encode()) % len(_PLUGIN_COLORS)
    return dict(color=_PLUGIN_COLORS[index], label=name)


def _save(fig, path):
    """Lay out and write as PNG at 110 dpi."""
    fig.tight_layout()
    fig.savefig(path, dpi=110, format="png")


def _run_label(name, result):
    """The legend entry of a run: its controller, and how it ended unless it completed inside."""
    label = style(name)["label"]
    if result.status == "ok":
        return label
    if result.status == "breached":
        stopped = ", run stopped" if result.stopped_early else ""
        return f"{label} (breached at {result.breach['t_s']:.1f} s{stopped})"
    return f"{label} ({result.status} at {result.sim_time_s:.1f} s)"


RATIO_AXIS_LIMIT = 3.0  # |e|/e_h drawn up to this; a run beyond it is clipped and said so


def plot_tracking_error(results, path, *, scenario, title):
    """The paper's Fig. 9 / 12 for each axis: e_j/e_h on a linear axis (the corridor is +-1),
    and e_j in metres over the steady window with the corridor +-e_h drawn."""
    axis_names = scenario.axis_names()
    fig = Figure(figsize=(11.5, 2.6 * len(axis_names) + 1.2))
    axes = fig.subplots(
        len(axis_names), 2, sharex="col", gridspec_kw={"width_ratios": [1.4, 1]}, squeeze=False
    )
    # The corridor over the whole planned run, not over what a run that stopped logged.
    t_plan = np.linspace(0.0, scenario.duration_s, 2001)
    e_h = prescribed_bound(t_plan, scenario.bound)
    start = scenario.steady_from()
    window = t_plan >= start
    peak = max(
        float(np.nanmax(np.abs(r.series["error"]).max(axis=1) / r.series["bound"][:, 0]))
        for r in results.values()
    )
    limit = 1.25 if peak <= 1.2 else min(1.05 * peak, RATIO_AXIS_LIMIT)
    handles = {}
    for row, axis_name in enumerate(axis_names):
        ratio_ax, metre_ax = axes[row]
        corridor = ratio_ax.axhspan(-1.0, 1.0, color="0.93", zorder=0)
        ratio_ax.axhline(1.0, color="k", ls="--", lw=0.8)
        ratio_ax.axhline(-1.0, color="k", ls="--", lw=0.8)
        metre_ax.plot(t_plan[window], e_h[window], "k--", lw=0.8)
        metre_ax.plot(t_plan[window], -e_h[window], "k--", lw=0.8)
        handles["corridor: |e| < e_h (dashed: its edges)"] = corridor
        inner, row_peak = [], 0.0
        for name, result in results.items():
            t, e = result.series["t"], result.series["error"][:, row]
            ratio = e / result.series["bound"][:, 0]
            row_peak = max(row_peak, float(np.nanmax(np.abs(ratio))))
            (line,) = ratio_ax.plot(
                t, np.clip(ratio, -limit, limit), lw=1.0, color=style(name)["color"]
            )
            handles.setdefault(_run_label(name, result), line)
            steady = t >= start
            metre_ax.plot(t[steady], e[steady], lw=1.0, color=style(name)["color"])
            if steady.any():
                inner.append(np.abs(e[steady]).max())
            if result.breach and result.breach["axis"] == axis_name:
                side = np.sign(e[np.argmin(np.abs(t - result.breach["t_s"]))]) or 1.0
                (mark,) = ratio_ax.plot(
                    result.breach["t_s"],
                    side * min(result.breach["error_m"] / result.breach["bound_m"], limit),
                    "rx",
                    ms=9,
                    mew=2,
                )
                handles["first breach"] = mark
        if row_peak > limit:
            ratio_ax.text(
                0.99,
                0.03,
                f"clipped at {limit:g}: max |e|/e_h = {row_peak:.3g}",
                transform=ratio_ax.transAxes,
                ha="right",
                fontsize=7,
                color="0.3",
            )
        ratio_ax.set_ylim(-limit, limit)
        ratio_ax.set_ylabel(f"$e_{axis_name} / e_h$")
        ratio_ax.grid(alpha=0.3)
        metre_ax.set_xlim(start, scenario.duration_s)
        # Zoomed to the steady errors, where the controllers differ; the corridor is drawn when
        # it is within 3x of them, else its width is written in (a band beyond the view would
        # grey the whole panel).
        largest = max(inner) if inner else float(e_h[window].min())
        narrowest = float(e_h[window].min())
        half = 1.1 * narrowest if narrowest <= 3 * largest else 1.3 * largest
        metre_ax.set_ylim(-half, half)
        if narrowest > half:
            metre_ax.text(
                0.5,
                0.97,
                f"corridor |e| < e_h = {narrowest:.3g}–{float(e_h[window].max()):.3g} m:"
                " beyond this view",
                transform=metre_ax.transAxes,
                ha="center",
                va="top",
                fontsize=7,
                color="0.3",
            )
        metre_ax.set_ylabel(f"$e_{axis_name}$ (m)")
        metre_ax.grid(alpha=0.3)
    axes[0, 0].set_title("error relative to the corridor, e / e_h")
    axes[0, 1].set_title(f"error (m), steady window t >= {start:g} s")
    axes[-1, 0].set_xlabel("t (s)")
    axes[-1, 1].set_xlabel("t (s)")
    fig.suptitle(f"{title}: tracking error, {', '.join(style(n)['label'] for n in results)}")
    fig.legend(
        list(handles.values()),
        list(handles),
        loc="lower center",
        ncol=min(4, len(handles)),
        fontsize=8,
        frameon=False,
    )
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    fig.savefig(path, dpi=110, format="png")


def plot_planar_path(results, path, *, title, table_size_m=3.0):
    """The paper's Fig. 11: planned and flown paths in the X-Y plane, on the 3 m x 3 m table."""
    fig = Figure(figsize=(6.5, 6.5))
    ax = fig.subplots()
    first = next(iter(results.values()))
    ref = first.series["reference"]
    ax.plot(ref[:, 0], ref[:, 1], "k--", lw=1.0, label="planned $y_r$")
    for name, result in results.items():
        state = result.series["state"]
        ax.plot(
            state[:, 0],
            state[:, 1],
            lw=1.0,
            color=style(name)["color"],
            label=_run_label(name, result),
        )
    ax.set_title(f"{title}: planned and flown paths")
    # The paper does not say where the path lies on the table: centre the path's box on it.
    centre = (ref[:, :2].max(axis=0) + ref[:, :2].min(axis=0)) / 2.0
    half = table_size_m / 2.0
    ax.add_patch(
        Rectangle(
            centre - half,
            table_size_m,
            table_size_m,
            fill=False,
            ec="0.4",
            lw=1.5,
            label=f"table {table_size_m:g} m x {table_size_m:g} m",
        )
    )
    ax.set_xlim(centre[0] - 1.1 * half, centre[0] + 1.1 * half)
    ax.set_ylim(centre[1] - 1.1 * half, centre[1] + 1.1 * half)
    ax.set_aspect("equal")
    ax.set_xlabel("X (m)")
    ax.set_ylabel("Y (m)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper right", fontsize=8)
    _save(fig, path)


def plot_campaign(campaign, summary):
    """Error envelopes over time (median and 5-95 % band of max_j |e_j|, with e_h) and
    histograms of the steady error, per controller."""
    fig = Figure(figsize=(12, 4.5))
    ax_env, ax_hist = fig.subplots(1, 2)
    rows = campaign.read_rows()
    all_errors = [
        float(r["steady_max_abs_error_m"])
        for r in rows
        if r["steady_max_abs_error_m"] not in ("", None)
    ]
    # One set of bins for every controller, so that their histograms compare.
    bins = np.linspace(min(all_errors), max(all_errors), 41) if all_errors else 20
    corridor = None  # (t, e_h) of a simulated run: none when every draw was invalid
    for controller in campaign.names:
        # "<run>-<controller>.npy"; a glob on the suffix would also take "3-ppc-only" for "only".
        paths = (campaign.out / "series").glob(f"*-{controller}.npy")
        series = [np.load(p) for p in sorted(paths) if p.stem.split("-", 1)[1] == controller]
        if not series:
            continue
        # Runs stopped by a breach are shorter: the envelope is over the runs that went the
        # whole way (the legend says how many).
        full = [s for s in series if len(s) == max(len(s) for s in series)]
        stack = np.array([s[:, 1] for s in full])
        t = full[0][:, 0]
        look = style(controller)
        ax_env.fill_between(
            t,
            np.percentile(stack, 5, axis=0),
            np.percentile(stack, 95, axis=0),
            color=look["color"],
            alpha=0.2,
        )
        ax_env.plot(
            t,
            np.median(stack, axis=0),
            lw=1.0,
            label=f"{look['label']} ({len(full)} full runs)",
            color=look["color"],
        )
        corridor = (t, full[0][:, 2])
        errors = [
            float(r["steady_max_abs_error_m"])
            for r in rows
            if r["controller"] == controller and r["steady_max_abs_error_m"] not in ("", None)
        ]
        if errors:
            ax_hist.hist(
                errors,
                bins=bins,
                alpha=0.6,
                color=look["color"],
                label=look["label"],
            )
    if corridor is not None:
        ax_env.plot(*corridor, "k--", lw=0.8, label="$e_h$")
        ax_env.set_yscale("log")
        ax_env.legend(fontsize=8)
    else:
        ax_env.text(
            0.5,
            0.5,
            "no run was simulated (every draw invalid)",
            ha="center",
            transform=ax_env.transAxes,
        )
    ax_env.set_xlabel("t (s)")
    ax_env.set_ylabel("max$_j$ |e$_j$| (m): median, 5-95 %")
    ax_env.grid(alpha=0.3)
    ax_hist.set_xlabel("steady max|e| (m)")
    ax_hist.set_ylabel("runs")
    ax_hist.grid(alpha=0.3)
    if ax_hist.get_legend_handles_labels()[0]:
        ax_hist.legend(fontsize=8)
    else:
        ax_hist.text(
            0.5,
            0.5,
            "no run flew its whole steady window",
            ha="center",
            transform=ax_hist.transAxes,
        )
    fig.suptitle(
        f"{summary['scenario']}: {summary['runs']} runs per controller "
        f"({', '.join(campaign.names)}), noise seed random_seed + run"
    )
    _save(fig, campaign.out / "envelopes.png")


def plot_search_history(path, history, controller):
    """Objective of each candidate (infeasible ones at the top) and the best so far."""
    fig = Figure(figsize=(8, 4.5))
    ax = fig.subplots()
    index = np.array([h["candidate"] for h in history])
    objective = np.array([h["objective_m"] for h in history])
    feasible = np.isfinite(objective)
    top = objective[feasible].max() * 1.5 if feasible.any() else 1.0
    ax.scatter(index[feasible], objective[feasible], s=14, label="feasible (no breach)")
    ax.scatter(
        index[~feasible],
        np.full((~feasible).sum(), top),
        s=14,
        marker="x",
        c="tab:red",
        label="infeasible (breach, stall or invalid)",
    )
    best = np.minimum.accumulate(np.where(feasible, objective, np.inf))
    ax.step(
        index,
        np.where(np.isfinite(best), best, np.nan),
        where="post",
        c="k",
        lw=1,
        label="best so far",
    )
    ax.set_yscale("log")
    ax.set_xlabel("candidate (0 = the scenario's own gains)")
    ax.set_ylabel("worst steady max|e| over the seeds (m)")
    ax.set_title(f"tune {controller}")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    _save(fig, path)


def plot_falsification(path, convergence, title):
    """The lowest robustness found so far against the evaluations, per search method; below
    the zero line the corridor was left (or the run stalled or failed)."""
    fig = Figure(figsize=(8, 4.5))
    ax = fig.subplots()
    for method, curve in convergence.items():
        if curve:
            index, low = np.array(curve).T
            ax.step(index + 1, low, where="post", label=method)
    ax.axhline(0.0, c="tab:red", lw=1, ls="--", label="corridor left")
    ax.set_xlabel("evaluations")
    ax.set_ylabel("lowest robustness so far (1 - max|e|/e_h; < 0: violated)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    _save(fig, path)


def plot_towing(scenario, rows, *, series_dir, path):
    """Top view of the site with the flown root paths, and the truss's clearance over time."""
    fig = Figure(figsize=(13, 6))
    top, clear = fig.subplots(1, 2, gridspec_kw={"width_ratios": [0.7, 1.5]})
    for box in scenario.site.boxes:
        (cx, cy, _), (sx, sy, _) = box.center_m, box.size_m
        top.add_patch(Rectangle((cx - sx / 2, cy - sy / 2), sx, sy, color="0.6"))
        top.annotate(box.name, (cx, cy + sy / 2), ha="center", va="bottom", fontsize=8)
    drawn = set()
    worst_map = None
    for row in rows:
        s = np.load(Path(series_dir) / f"truss{row['truss']}-{row['controller']}.npz")
        look = dict(style(row["controller"]))
        name = look.pop("label")
        label = name if row["controller"] not in drawn else None
        drawn.add(row["controller"])
        top.plot(
            s["position_m"][:, 0], s["position_m"][:, 1], lw=0.8, alpha=0.7, label=label, **look
        )
        clear.plot(s["t"], s["clearance_m"], lw=0.8, alpha=0.7, label=label, **look)
        if (
            worst_map is None or s["t"].size > worst_map[0].size
        ):  # the plan is every run's: take the longest
            worst_map = (
                s["t"],
                s["corridor_clearance_m"] - max(r["deflection_bound_m"] for r in rows),
                s["nominal_clearance_m"],
                s["reference_m"],
            )
    # The plan's terms from the longest run (a stopped run covers part of it only).
    times, guaranteed, nominal, planned = worst_map
    top.plot(planned[:, 0], planned[:, 1], "k--", lw=0.8)
    clear.plot(times, nominal, "k--", lw=0.8, label="undeformed truss on the planned path")
    final = np.asarray(scenario.path.waypoints_m[-1])
    tip = final + scenario.truss.length_m * np.asarray(scenario.truss.axis) / np.linalg.norm(
        scenario.truss.axis
    )
    top.plot([final[0], tip[0]], [final[1], tip[1]], color="tab:brown", lw=4, alpha=0.5)
    top.annotate(
        "towed truss, placed",
        (final[0], final[1] + 0.3 * scenario.truss.length_m),
        rotation=90,
        ha="right",
        va="center",
        fontsize=8,
        color="tab:brown",
    )
    top.set_aspect("equal")
    top.set_xlabel("X, along-track (m)")
    top.set_ylabel("Y (m)")
    top.set_title("top view: planned (dashed) and flown root paths")
    top.grid(alpha=0.3)
    clear.plot(
        times,
        guaranteed,
        color="tab:gray",
        ls=":",
        label="guaranteed by the clearance map (a-priori deflection bound), worst truss",
    )
    clear.axhline(0.0, color="k", lw=0.6)
    clear.set_yscale("symlog", linthresh=1.0)
    clear.set_xlabel("t (s)")
    clear.set_ylabel("clearance of the truss to the site (m)")
    clear.set_title(f"clearance of the truss to the site, {len(rows)} runs")
    clear.legend(fontsize=8)
    clear.grid(alpha=0.3)
    _save(fig, path)
