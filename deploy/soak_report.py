"""Figures of deploy/soak.sh from its logs: the listener's summary and per-command CSV, the node's timing log
(one row per cycle, with the stamp of the command it wrote) and log (the first cycle using each map), and the
node's CPU ticks. Each command deadline miss at the listener is traced to the node's cycles by the command's
header.stamp: the node woke late (a host stall: the thread was not running), the cycle's own CPU time exceeded
the period (cdik's overrun), or the node's cycles were on time and the sample was late on its way (a transport
or listener stall)."""

import argparse
import csv
import json
import re
from pathlib import Path


def percentile(values, p):
    if not values:
        return float("nan")
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(p * (len(ordered) - 1) + 0.5))]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--cpu-ticks", type=float, nargs=2, required=True)
    parser.add_argument("--wall", type=float, nargs=2, required=True)
    parser.add_argument("--clk-tck", type=float, default=100.0)
    parser.add_argument("--period-ms", type=float, default=8.0)
    args = parser.parse_args()
    out = args.out
    summary = json.loads((out / "listener.json").read_text())
    deadline_ms = summary["deadline_ms"]
    period_us = args.period_ms * 1e3

    cycles = []
    with open(out / "timing.csv") as f:
        for row in csv.DictReader(f):
            cycles.append(row)
    by_stamp = {round(float(r["stamp_s"]), 6): i for i, r in enumerate(cycles)}
    timer = [float(r["lateness_us"]) for r in cycles if r["trigger"] == "timer"]
    compute_overruns = [r for r in cycles if float(r["cpu_us"]) > period_us]
    wall_overruns = [r for r in cycles if float(r["cycle_us"]) > period_us]

    commands = []
    with open(out / "commands.csv") as f:
        for row in csv.DictReader(f):
            commands.append((float(row["t_receive_s"]), float(row["stamp_s"])))
    misses = []
    for (t_a, s_a), (t_b, s_b) in zip(commands, commands[1:]):
        gap_ms = (t_b - t_a) * 1e3
        if gap_ms <= deadline_ms:
            continue
        i_a = by_stamp.get(round(s_a, 6))
        i_b = by_stamp.get(round(s_b, 6))
        if i_a is None or i_b is None:
            cause = "not in the node's timing log"
        elif i_b - i_a > 1:
            cause = f"{i_b - i_a - 1} command(s) written by the node never arrived (lost or replaced in transport)"
        else:
            cycle = cycles[i_b]
            lateness = float(cycle["lateness_us"])
            cpu = float(cycle["cpu_us"])
            stamp_gap_ms = (s_b - s_a) * 1e3
            if cpu > period_us:
                cause = f"cdik's overrun: cycle {cycle['cycle']} used {cpu:.0f} us CPU"
            elif stamp_gap_ms > deadline_ms:
                cause = (f"host stall in the node: cycle {cycle['cycle']} woke {lateness:.0f} us late "
                         f"({cpu:.0f} us CPU, {float(cycle['cycle_us']):.0f} us wall)")
            else:
                cause = (f"on time at the node (stamps {stamp_gap_ms:.1f} ms apart): delivery stalled "
                         f"(host stall in transport or listener)")
        misses.append((t_b, gap_ms, cause))

    log = (out / "node.log").read_text()
    # The map in use at the loop's first cycle was written while the node was still starting (no loop to use it
    # yet): it is reported apart, not as the loop's write -> use latency.
    all_used = [(int(m.group(1)), float(m.group(2)), float(m.group(3))) for m in
                re.finditer(r"cycle (\d+): obstacle map \d+ in use, (-?[\d.]+) ms after its write \(header.stamp\), "
                            r"(-?[\d.]+) ms", log)]
    at_start = [u for u in all_used if u[0] <= 1]
    used = [u for u in all_used if u[0] > 1]
    maps_text = (out / "maps.txt").read_text()
    written = re.search(r"(\d+) maps of (\d+) bytes written", maps_text)
    write_to_use = [u[1] for u in used]
    rejected = log.count("rejected /octomap")
    stale = log.count(" is stale (")

    cpu_s = (args.cpu_ticks[1] - args.cpu_ticks[0]) / args.clk_tck
    wall_s = args.wall[1] - args.wall[0]

    print(f"=== soak: {summary['span_s']:.1f} s, {summary['commands']} commands at {summary['rate_hz']:.2f} Hz")
    print(f"  command deadline ({deadline_ms:.0f} ms) misses at the listener: {summary['dds_deadline_misses']} "
          f"(Fast DDS), {summary['gaps_over_deadline']} gaps over it (measured)   [target <= 1]")
    for t, gap, cause in misses:
        print(f"    at {t:7.3f} s: {gap:5.1f} ms gap: {cause}")
    print(f"  node cycles {len(cycles)}: {len(wall_overruns)} over the period (wall), cdik's own overruns "
          f"{len(compute_overruns)}   [target 0]")
    print(f"  loop wake-up jitter (timer cycles): p50 {percentile(timer, 0.5):.0f} us, p99 "
          f"{percentile(timer, 0.99):.0f} us, max {max(timer) if timer else float('nan'):.0f} us   [target p99 <= 200]")
    step = [float(r["step_us"]) for r in cycles]
    publish = [float(r["publish_us"]) for r in cycles]
    print(f"  step() p50 {percentile(step, 0.5):.0f} us, p99 {percentile(step, 0.99):.0f} us; command write() p50 "
          f"{percentile(publish, 0.5):.0f} us, p99 {percentile(publish, 0.99):.0f} us")
    if written:
        print(f"  maps: {written.group(1)} written ({int(written.group(2)) / 1048576:.2f} MiB each), {len(used)} "
              f"taken into use by the loop, {rejected} rejected, {stale} stale episodes")
    print(f"  map write -> first cycle using it: p50 {percentile(write_to_use, 0.5):.1f} ms, p99 "
          f"{percentile(write_to_use, 0.99):.1f} ms, max {max(write_to_use) if write_to_use else float('nan'):.1f} ms "
          f"({sum(1 for w in write_to_use if w > 50.0)} over 50 ms)   [target each <= 50]")
    for cycle, write_ms, _ in at_start:
        print(f"    (not counted: the map in use at cycle {cycle}, the loop's first, was written {write_ms:.1f} ms before; "
              f"it arrived during start-up)")
    print(f"  node CPU: {cpu_s:.2f} s over {wall_s:.1f} s = {100.0 * cpu_s / wall_s:.1f} % of one core   "
          f"[target <= 15 %]")
    print(f"  tracking error median {summary['tracking_error_median_mm']:.2f} mm; min distance "
          f"{summary['min_distance_m'] * 1e3:.2f} mm ({summary['closest_pair']})")
    ok = (summary["gaps_over_deadline"] <= 1 and not compute_overruns and percentile(timer, 0.99) <= 200.0
          and write_to_use and max(write_to_use) <= 50.0 and 100.0 * cpu_s / wall_s <= 15.0)
    print("  all targets met" if ok else "  TARGETS MISSED")


if __name__ == "__main__":
    main()
