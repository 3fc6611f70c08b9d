"""The report's tables and figures (deploy/report.sh) from the project's own runs in one folder:

- table1_summary.csv: cdik-table1 --summary-csv, one row per method and clearance (ur10e_box circumnavigation);
- circumnavigation.csv and tracked_[<method>_]<mm>mm.csv: cdik-table1 --out-dir (the reference, the runs);
- bimanual_<method>.csv: cdik-track on bimanual_ur5 along cdik-bimanual-path's path.

Writes into the same folder: table1.md / table1.csv (the paper's Table I beside the baselines), bimanual.md /
bimanual.csv, and the PNGs: fig2a_paths.png (the paper's Fig. 2a: traced paths at two clearances, and the
tool's distance from the reference over time), cycle_ecdf_ur10e_box.png and cycle_ecdf_bimanual.png (the paper's
Fig. 2c: ECDF of the cycle time and of its IK and CDS parts, with 95 % confidence bands),
distance_hist_ur10e_box.png and distance_hist_bimanual.png (per cycle, the independent minimum distance,
cdik_reference's). Methods: cdik, plain CLIK ("clik"), the velocity damper projecting in cdik's metric and in the
joint velocities' ("velocity-damper", "velocity-damper-joint"; components/tools baselines.hpp).
"""

import argparse
import csv
import math
import sys
from pathlib import Path

METHODS = ["cdik", "clik", "velocity-damper", "velocity-damper-joint"]
LABELS = {"cdik": "cdik", "clik": "plain CLIK", "velocity-damper": "velocity damper (cdik's metric)",
          "velocity-damper-joint": "velocity damper (joint metric)"}
# Paper, Table I (cdik's method): e_p and e_v as median +- IQR, by clearance in mm.
PAPER_TABLE1 = {5: ("5 ± 1.1", "0.3 ± 2.2"), 10: ("9.8 ± 0.3", "0.5 ± 4.7"), 15: ("15 ± 1.2", "0.9 ± 7.1")}
# The tests' tolerance below a clearance before a cycle counts as a violation, m (ClearanceKept.*).
VIOLATION_TOLERANCE_M = 3e-4


def read_rows(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def column(rows, name, scale=1.0):
    """The finite values of a column (empty cells skipped), times scale."""
    values = []
    for row in rows:
        cell = row.get(name, "")
        if cell == "":
            continue
        value = float(cell)
        if math.isfinite(value):
            values.append(value * scale)
    return values


def percentile(values, fraction):
    """Linear interpolation between the closest ranks (numpy's default)."""
    if not values:
        return float("nan")
    ordered = sorted(values)
    position = fraction * (len(ordered) - 1)
    below = int(math.floor(position))
    above = min(below + 1, len(ordered) - 1)
    weight = position - below
    return ordered[below] * (1.0 - weight) + ordered[above] * weight


def ecdf(values):
    """x sorted, y = i / n at the i-th value (1-based): the empirical CDF's steps."""
    ordered = sorted(values)
    n = len(ordered)
    return ordered, [(i + 1) / n for i in range(n)]


def dkw_half_width(n, alpha=0.05):
    """Dvoretzky-Kiefer-Wolfowitz: the true CDF lies within the ECDF +- this everywhere with probability 1 - alpha."""
    return math.sqrt(math.log(2.0 / alpha) / (2.0 * n))


def per_cycle(rows):
    """Rows of one cycle share t (one row per chain): the first row of each cycle, in order."""
    seen = set()
    cycles = []
    for row in rows:
        if row["t"] not in seen:
            seen.add(row["t"])
            cycles.append(row)
    return cycles


def fmt(value, digits=2):
    return "-" if value is None or not math.isfinite(value) else f"{value:.{digits}f}"


def table1_rows(summary):
    """Table I's rows: per method and clearance, the figures of cdik-table1's summary (mm, mm/s, us)."""
    rows = []
    for method in METHODS:
        for row in summary:
            if row["method"] != method:
                continue
            rows.append({
                "method": method,
                "clearance_mm": float(row["clearance_mm"]),
                "e_p_mm": (float(row["e_p_median_mm"]), float(row["e_p_iqr_mm"])),
                "e_v_mm_s": (float(row["e_v_median_mm_s"]), float(row["e_v_iqr_mm_s"])),
                "min_distance_mm": float(row["min_distance_independent_mm"]),
                "violation_fraction": int(row["violation_cycles"]) / max(1, int(row["cycles"])),
                "over_acceleration": int(row.get("over_acceleration_cycles", 0) or 0),
                "cycle_us": (float(row["cycle_p50_us"]), float(row["cycle_p99_us"])),
                "ik_us": (float(row["ik_p50_us"]), float(row["ik_p99_us"])),
                "cds_us": (float(row["cds_p50_us"]), float(row["cds_p99_us"])),
            })
    return rows


def table1_markdown(rows):
    lines = [
        "| method | clearance (mm) | e_p (mm) | e_v (mm/s) | min distance (mm) | cycles below the clearance "
        "| cycles over an acceleration limit | cycle p50 / p99 (us) | IK p50 / p99 (us) | CDS p50 / p99 (us) "
        "| paper e_p / e_v |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for row in rows:
        clearance = row["clearance_mm"]
        paper = PAPER_TABLE1.get(int(round(clearance))) if row["method"] == "cdik" else None
        lines.append(
            f"| {LABELS[row['method']]} | {clearance:g} | {fmt(row['e_p_mm'][0])} ± {fmt(row['e_p_mm'][1])} "
            f"| {fmt(row['e_v_mm_s'][0])} ± {fmt(row['e_v_mm_s'][1])} | {fmt(row['min_distance_mm'])} "
            f"| {100.0 * row['violation_fraction']:.1f} % | {row['over_acceleration']} "
            f"| {fmt(row['cycle_us'][0], 1)} / {fmt(row['cycle_us'][1], 1)} "
            f"| {fmt(row['ik_us'][0], 1)} / {fmt(row['ik_us'][1], 1)} "
            f"| {fmt(row['cds_us'][0], 1)} / {fmt(row['cds_us'][1], 1)} "
            f"| {paper[0] + ' / ' + paper[1] if paper else '-'} |")
    return "\n".join(lines) + "\n"


def table1_csv(rows, path):
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["method", "clearance_mm", "e_p_median_mm", "e_p_iqr_mm", "e_v_median_mm_s", "e_v_iqr_mm_s",
                         "min_distance_independent_mm", "violation_fraction", "over_acceleration_cycles",
                         "cycle_p50_us", "cycle_p99_us",
                         "ik_p50_us", "ik_p99_us", "cds_p50_us", "cds_p99_us"])
        for row in rows:
            writer.writerow([row["method"], f"{row['clearance_mm']:g}", *row["e_p_mm"], *row["e_v_mm_s"],
                             row["min_distance_mm"], row["violation_fraction"], row["over_acceleration"],
                             *row["cycle_us"], *row["ik_us"],
                             *row["cds_us"]])


def bimanual_summary(method, rows, clearance_m, chain_clearance_m):
    """Per method on bimanual_ur5: minimum distances (mm) to the obstacles and between the arms, the share of
    cycles below either clearance, cycle time percentiles (us)."""
    cycles = per_cycle(rows)
    obstacle_mm = column(rows, "independent_min_distance", 1e3)
    between_mm = column(cycles, "independent_min_chain_distance", 1e3)
    below = 0
    by_t = {}
    for row in rows:
        by_t.setdefault(row["t"], []).append(row)
    for group in by_t.values():
        obstacle = min(float(r["independent_min_distance"]) for r in group)
        between_cell = group[0].get("independent_min_chain_distance", "")
        between = float(between_cell) if between_cell else math.inf
        if obstacle < clearance_m - VIOLATION_TOLERANCE_M or between < chain_clearance_m - VIOLATION_TOLERANCE_M:
            below += 1
    return {
        "method": method,
        "min_obstacle_mm": min(obstacle_mm) if obstacle_mm else float("nan"),
        "min_between_arms_mm": min(between_mm) if between_mm else float("nan"),
        "violation_fraction": below / max(1, len(by_t)),
        "cycle_us": (percentile(column(cycles, "cycle_us"), 0.5), percentile(column(cycles, "cycle_us"), 0.99)),
        "ik_us": (percentile(column(cycles, "ik_us"), 0.5), percentile(column(cycles, "ik_us"), 0.99)),
        "cds_us": (percentile(column(cycles, "cds_us"), 0.5), percentile(column(cycles, "cds_us"), 0.99)),
        "cycles": len(by_t),
    }


def bimanual_markdown(rows):
    lines = [
        "| method | min distance to obstacles (mm) | min distance between the arms (mm) | cycles below a clearance "
        "| cycle p50 / p99 (us) | IK p50 / p99 (us) | CDS p50 / p99 (us) |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for row in rows:
        lines.append(
            f"| {LABELS[row['method']]} | {fmt(row['min_obstacle_mm'])} | {fmt(row['min_between_arms_mm'])} "
            f"| {100.0 * row['violation_fraction']:.1f} % "
            f"| {fmt(row['cycle_us'][0], 1)} / {fmt(row['cycle_us'][1], 1)} "
            f"| {fmt(row['ik_us'][0], 1)} / {fmt(row['ik_us'][1], 1)} "
            f"| {fmt(row['cds_us'][0], 1)} / {fmt(row['cds_us'][1], 1)} |")
    return "\n".join(lines) + "\n"


def bimanual_csv(rows, path):
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["method", "min_obstacle_mm", "min_between_arms_mm", "violation_fraction", "cycle_p50_us",
                         "cycle_p99_us", "ik_p50_us", "ik_p99_us", "cds_p50_us", "cds_p99_us", "cycles"])
        for row in rows:
            writer.writerow([row["method"], row["min_obstacle_mm"], row["min_between_arms_mm"],
                             row["violation_fraction"], *row["cycle_us"], *row["ik_us"], *row["cds_us"],
                             row["cycles"]])


# ---- figures ----

def box_edges(centre, size):
    """The 12 edges of an axis-aligned box as pairs of corners."""
    half = [0.5 * s for s in size]
    corners = [[centre[i] + sign[i] * half[i] for i in range(3)]
               for sign in [(x, y, z) for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]]
    edges = []
    for a in range(8):
        for b in range(a + 1, 8):
            if sum(1 for i in range(3) if corners[a][i] != corners[b][i]) == 1:
                edges.append((corners[a], corners[b]))
    return edges


def figure_paths(plt, folder, clearances_mm, out):
    """Fig. 2a: the reference and the tool's path at two clearances per method (3D, the paper's view), and below
    the tool's distance from the reference over time."""
    reference = read_rows(folder / "circumnavigation.csv")
    ref_xyz = [[float(r[k]) for r in reference] for k in ("x", "y", "z")]
    fig = plt.figure(figsize=(12.5, 6.0), dpi=100)
    colours = ["tab:blue", "tab:orange"]
    first_err_ax = None
    largest_error = 0.0
    for col, method in enumerate(METHODS):
        ax = fig.add_subplot(2, len(METHODS), col + 1, projection="3d")
        for a, b in box_edges((0.0, -0.8, 0.0), (0.36, 0.24, 0.36)):
            ax.plot(*[[a[i], b[i]] for i in range(3)], color="0.6", linewidth=0.8)
        ax.plot(*ref_xyz, color="black", linewidth=0.9, label="reference")
        err_ax = fig.add_subplot(2, len(METHODS), col + 1 + len(METHODS), sharey=first_err_ax)
        first_err_ax = first_err_ax or err_ax
        for colour, clearance in zip(colours, clearances_mm):
            prefix = "" if method == "cdik" else method + "_"
            path = folder / f"tracked_{prefix}{int(clearance)}mm.csv"
            if not path.exists():
                continue
            rows = read_rows(path)
            ax.plot(*[[float(r[k]) for r in rows] for k in ("x", "y", "z")], color=colour, linewidth=1.1,
                    label=f"ρ0 = {clearance:g} mm")
            # The reference sample in force at each cycle: the latest with t <= the cycle's t.
            t_ref = [float(r["t"]) for r in reference]
            errors, times, cursor = [], [], 0
            for row in rows:
                t = float(row["t"])
                while cursor + 1 < len(t_ref) and t_ref[cursor + 1] <= t + 1e-12:
                    cursor += 1
                errors.append(1e3 * math.dist([float(row[k]) for k in ("x", "y", "z")],
                                              [ref_xyz[i][cursor] for i in range(3)]))
                times.append(t)
            err_ax.plot(times, errors, color=colour, linewidth=0.9, label=f"ρ0 = {clearance:g} mm")
            largest_error = max([largest_error] + errors)
            err_ax.axhline(clearance, color=colour, linestyle=":", linewidth=0.8)
        ax.set_title(LABELS[method], fontsize=10)
        ax.set_xlabel("x (m)", labelpad=-4)
        ax.set_ylabel("y (m)", labelpad=-4)
        ax.set_zlabel("z (m)", labelpad=-4)
        ax.tick_params(labelsize=7, pad=-2)
        ax.view_init(elev=22, azim=-50)
        ax.grid(False)  # the panes' grids add nothing to a path on a box, and half the PNG's size
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            axis.pane.set_alpha(0.0)
        ax.set_box_aspect((0.36, 0.24, 0.36))
        if col == 0:
            ax.legend(fontsize=7, loc="upper left")
        err_ax.set_xlabel("t (s)")
        err_ax.set_ylabel("e_p: tool to reference (mm)")
        err_ax.grid(alpha=0.3)
        err_ax.legend(fontsize=7)
    first_err_ax.set_ylim(0.0, 1.05 * largest_error)  # shared by the row: the same scale for every method
    fig.suptitle("Fig. 2a: traced paths on ur10e_box (reference on the box surface, tool tangent to it)", fontsize=11)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def figure_cycle_ecdf(plt, runs, title, out):
    """Fig. 2c: per method, the ECDF of the cycle time and of its IK and CDS parts, with the DKW 95 % band.
    `runs`: method -> per-cycle rows. CDS is 0 for plain CLIK (it has none) and left out there."""
    fig, axes = plt.subplots(1, len(runs), figsize=(14.0, 3.6), dpi=100, sharex=True, sharey=True)
    for ax, (method, cycles) in zip(axes, runs.items()):
        for name, label, colour in (("cycle_us", "total", "black"), ("ik_us", "IK", "tab:blue"),
                                    ("cds_us", "CDS", "tab:red")):
            values = [v for v in column(cycles, name) if v > 0.0]
            if not values:
                continue
            x, y = ecdf(values)
            band = dkw_half_width(len(values))
            ax.step(x, y, where="post", color=colour, linewidth=1.1,
                    label=f"{label}: p50 {percentile(values, 0.5):.1f}, p99 {percentile(values, 0.99):.1f} us")
            ax.fill_between(x, [max(0.0, v - band) for v in y], [min(1.0, v + band) for v in y], step="post",
                            color=colour, alpha=0.15, linewidth=0)
        ax.set_xscale("log")
        ax.set_title(LABELS[method], fontsize=10)
        ax.set_xlabel("time per cycle (us)")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8, loc="lower right")
    axes[0].set_ylabel("ECDF (95 % band)")
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def figure_distance_hist(plt, series, title, clearance_lines, out, limit_mm, bin_mm):
    """Per method, a histogram of the per-cycle independent minimum distance (mm) of each series up to
    limit_mm (the share beyond in the legend); the clearances dotted. `series`: method -> [(label, values_mm,
    colour)]."""
    fig, axes = plt.subplots(1, len(series), figsize=(14.0, 3.6), dpi=100, sharex=True)
    bins = [i * bin_mm for i in range(int(round(limit_mm / bin_mm)) + 1)]
    for ax, (method, entries) in zip(axes, series.items()):
        for label, values, colour in entries:
            shown = [v for v in values if v <= limit_mm]
            beyond = 100.0 * (len(values) - len(shown)) / max(1, len(values))
            ax.hist(shown, bins=bins, histtype="step", color=colour, linewidth=1.1,
                    label=f"{label}: min {min(values):.2f} mm" + (f", {beyond:.0f} % beyond" if beyond else ""))
        for clearance in clearance_lines:
            ax.axvline(clearance, color="0.3", linestyle=":", linewidth=0.9)
        ax.set_yscale("log")
        ax.set_ylim(bottom=0.8)  # a bin of a single cycle stays visible
        ax.set_title(LABELS[method], fontsize=10)
        ax.set_xlabel(f"minimum distance per cycle (mm, bins of {bin_mm:g})")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    axes[0].set_ylabel("cycles")
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


def report_markdown(folder, written):
    """One page with the tables and the figures (relative links), to open from the folder."""
    parts = ["# cdik report: the paper's Table I and Fig. 2 from this build's runs\n",
             "Methods: cdik; plain CLIK (cdik's CLIK integrated, no collision handling); the velocity damper "
             "(d_dot >= -xi (d - d_s) / (d_i - d_s) on every pair within d_i, on top of the CLIK velocity, projected "
             "in cdik's CDS metric or in the joint velocities' identity). Distances by cdik_reference at every "
             "commanded state.\n",
             "## Table I (ur10e_box circumnavigation)\n", (folder / "table1.md").read_text()]
    if "bimanual.md" in written:
        parts += ["## bimanual_ur5\n", (folder / "bimanual.md").read_text()]
    parts += [f"![{name}]({name})\n" for name in written if name.endswith(".png")]
    return "\n".join(parts)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", type=Path, help="the runs' folder; the tables and figures are written into it")
    parser.add_argument("--clearances", default="5,10,15", help="Table I's clearances, mm")
    parser.add_argument("--path-clearances", default="5,15", help="Fig. 2a's two clearances, mm")
    parser.add_argument("--timing-clearance", type=float, default=10.0,
                        help="the ur10e_box run whose cycle times the ECDF shows, mm")
    parser.add_argument("--bimanual-clearance", type=float, default=10.0, help="bimanual_ur5's rho_0, mm")
    parser.add_argument("--bimanual-chain-clearance", type=float, default=10.0,
                        help="bimanual_ur5's chain_clearance, mm")
    args = parser.parse_args(argv)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as error:
        print(f"report_figures: matplotlib is missing ({error}); run deploy/install-deps.sh", file=sys.stderr)
        return 2
    folder = args.folder
    clearances = [float(c) for c in args.clearances.split(",")]
    written = []

    rows = table1_rows(read_rows(folder / "table1_summary.csv"))
    (folder / "table1.md").write_text(table1_markdown(rows))
    table1_csv(rows, folder / "table1.csv")
    written += ["table1.md", "table1.csv"]

    figure_paths(plt, folder, [float(c) for c in args.path_clearances.split(",")], folder / "fig2a_paths.png")
    written.append("fig2a_paths.png")

    timing_mm = int(args.timing_clearance)
    box_runs = {}
    for method in METHODS:
        prefix = "" if method == "cdik" else method + "_"
        path = folder / f"tracked_{prefix}{timing_mm}mm.csv"
        if path.exists():
            box_runs[method] = read_rows(path)
    figure_cycle_ecdf(plt, box_runs, f"Cycle time on ur10e_box (circumnavigation, ρ0 = {timing_mm} mm)",
                      folder / "cycle_ecdf_ur10e_box.png")
    written.append("cycle_ecdf_ur10e_box.png")
    colours = ["tab:blue", "tab:green", "tab:orange", "tab:purple"]
    series = {}
    for method in METHODS:
        entries = []
        for colour, clearance in zip(colours, clearances):
            prefix = "" if method == "cdik" else method + "_"
            path = folder / f"tracked_{prefix}{int(clearance)}mm.csv"
            if path.exists():
                entries.append((f"ρ0 {clearance:g} mm", column(read_rows(path), "independent_min_distance", 1e3),
                                colour))
        if entries:
            series[method] = entries
    figure_distance_hist(plt, series, "ur10e_box: arm to obstacles per cycle (cdik_reference)", clearances,
                         folder / "distance_hist_ur10e_box.png", 30.0, 0.25)
    written.append("distance_hist_ur10e_box.png")

    bimanual = {m: read_rows(folder / f"bimanual_{m}.csv") for m in METHODS if (folder / f"bimanual_{m}.csv").exists()}
    if bimanual:
        summaries = [bimanual_summary(m, r, 1e-3 * args.bimanual_clearance, 1e-3 * args.bimanual_chain_clearance)
                     for m, r in bimanual.items()]
        (folder / "bimanual.md").write_text(bimanual_markdown(summaries))
        bimanual_csv(summaries, folder / "bimanual.csv")
        figure_cycle_ecdf(plt, {m: per_cycle(r) for m, r in bimanual.items()},
                          "Cycle time on bimanual_ur5 (two UR5: reach for the central box, hand over)",
                          folder / "cycle_ecdf_bimanual.png")
        series = {m: [("each arm to obstacles", column(r, "independent_min_distance", 1e3), "tab:blue"),
                      ("between the arms", column(per_cycle(r), "independent_min_chain_distance", 1e3), "tab:red")]
                  for m, r in bimanual.items()}
        figure_distance_hist(plt, series, "bimanual_ur5: minimum distances per cycle (cdik_reference)",
                             sorted({args.bimanual_clearance, args.bimanual_chain_clearance}),
                             folder / "distance_hist_bimanual.png", 40.0, 0.5)
        written += ["bimanual.md", "bimanual.csv", "cycle_ecdf_bimanual.png", "distance_hist_bimanual.png"]
    (folder / "report.md").write_text(report_markdown(folder, written))
    written.append("report.md")
    print("report_figures: wrote " + ", ".join(written) + f" in {folder}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
