"""Tests of deploy/report_figures.py: its statistics against numpy's and the DKW bound, the per-cycle and
clearance bookkeeping, and a whole run on small synthetic runs (every table and figure written, Table I's
figures formatted from the summary). Exit 77 (ctest: skipped) without numpy or matplotlib."""

import csv
import math
import sys
import tempfile
import unittest
from pathlib import Path

try:
    import matplotlib  # noqa: F401
    import numpy
except ImportError as missing:
    print(f"SKIP: {missing}")
    sys.exit(77)

sys.path.insert(0, str(Path(__file__).resolve().parent))
import report_figures  # noqa: E402

TRACK_COLUMNS = ["t", "chain", "x", "y", "z", "independent_min_distance", "cycle_us", "ik_us", "cds_us",
                 "independent_min_chain_distance"]


def write_csv(path, header, rows):
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        writer.writerows(rows)


class Statistics(unittest.TestCase):
    def test_percentile_is_numpys_linear(self):
        values = [5.0, 1.0, 9.5, 3.25, 7.0, 2.0, 8.0]
        for fraction in (0.0, 0.1, 0.5, 0.9, 0.99, 1.0):
            self.assertAlmostEqual(report_figures.percentile(values, fraction),
                                   float(numpy.percentile(values, 100 * fraction)), places=12)
        self.assertTrue(math.isnan(report_figures.percentile([], 0.5)))

    def test_ecdf_steps_and_dkw_band(self):
        x, y = report_figures.ecdf([3.0, 1.0, 2.0, 2.0])
        self.assertEqual(x, [1.0, 2.0, 2.0, 3.0])
        self.assertEqual(y, [0.25, 0.5, 0.75, 1.0])
        # P(sup |F_n - F| > eps) <= 2 exp(-2 n eps^2) = alpha.
        eps = report_figures.dkw_half_width(1000, 0.05)
        self.assertAlmostEqual(2.0 * math.exp(-2.0 * 1000 * eps * eps), 0.05, places=12)

    def test_column_skips_empty_and_non_finite_cells(self):
        rows = [{"a": "1.5"}, {"a": ""}, {"a": "inf"}, {"a": "2"}]
        self.assertEqual(report_figures.column(rows, "a", 2.0), [3.0, 4.0])

    def test_per_cycle_takes_the_first_row_of_each_time(self):
        rows = [{"t": "0", "chain": "left"}, {"t": "0", "chain": "right"}, {"t": "0.008", "chain": "left"}]
        self.assertEqual([r["chain"] for r in report_figures.per_cycle(rows)], ["left", "left"])

    def test_bimanual_counts_a_cycle_below_either_clearance_once(self):
        def row(t, chain, obstacle, between):
            return {"t": t, "chain": chain, "independent_min_distance": obstacle, "cycle_us": "10", "ik_us": "2",
                    "cds_us": "8", "independent_min_chain_distance": between}
        rows = [row("0", "left", "0.02", "0.02"), row("0", "right", "0.0095", "0.02"),  # an arm below rho_0
                row("1", "left", "0.02", "0.0096"), row("1", "right", "0.02", "0.0096"),  # the arms below it
                row("2", "left", "0.0098", "0.0098"), row("2", "right", "0.03", "0.0098")]  # within tolerance
        summary = report_figures.bimanual_summary("cdik", rows, 0.010, 0.010)
        self.assertEqual(summary["cycles"], 3)
        self.assertAlmostEqual(summary["violation_fraction"], 2.0 / 3.0)
        self.assertAlmostEqual(summary["min_obstacle_mm"], 9.5)
        self.assertAlmostEqual(summary["min_between_arms_mm"], 9.6)


class WholeRun(unittest.TestCase):
    def test_writes_every_table_and_figure(self):
        with tempfile.TemporaryDirectory() as name:
            folder = Path(name)
            summary_header = ["method", "clearance_mm", "e_p_median_mm", "e_p_iqr_mm", "e_v_median_mm_s",
                              "e_v_iqr_mm_s", "angle_median_deg", "min_distance_independent_mm",
                              "min_distance_own_mm", "violation_cycles", "overlap_cycles", "cycle_p50_us",
                              "cycle_p99_us", "ik_p50_us", "ik_p99_us", "cds_p50_us", "cds_p99_us", "cycles",
                              "not_ok_cycles", "over_acceleration_cycles"]
            summary = []
            for method in report_figures.METHODS:
                for clearance in (5, 10, 15):
                    summary.append([method, clearance, clearance + 0.004, 0.01, 0.012, 0.06, 0, clearance - 0.02,
                                    clearance - 0.02, 10 if method == "clik" else 0, 0, 27.1, 52.9, 4.3, 9.0,
                                    21.6, 44.0, 200, 0, 3 if method == "velocity-damper-joint" else 0])
            write_csv(folder / "table1_summary.csv", summary_header, summary)
            write_csv(folder / "circumnavigation.csv", ["t", "chain", "x", "y", "z", "qx", "qy", "qz", "qw"],
                      [[0.008 * k, "arm", 0.18, -0.68, -0.18 + 0.001 * k, 0, 0, 0, 1] for k in range(200)])
            for method in report_figures.METHODS:
                for clearance in (5, 10, 15):
                    prefix = "" if method == "cdik" else method + "_"
                    offset = 0.0 if method == "clik" else 1e-3 * clearance
                    write_csv(folder / f"tracked_{prefix}{clearance}mm.csv", TRACK_COLUMNS,
                              [[0.008 * k, "arm", 0.18, -0.68 + offset, -0.18 + 0.001 * k, offset + 1e-5 * k,
                                20 + k % 7, 4 + k % 3, 0 if method == "clik" else 15 + k % 5, ""]
                               for k in range(200)])
                write_csv(folder / f"bimanual_{method}.csv", TRACK_COLUMNS,
                          [[0.008 * (k // 2), "left" if k % 2 == 0 else "right", 0.5, 0.1, 0.0, 0.01 + 1e-4 * k,
                            40 + k % 9, 8, 0 if method == "clik" else 30 + k % 9, 0.012 + 1e-4 * k]
                           for k in range(400)])
            self.assertEqual(report_figures.main([str(folder)]), 0)
            for name in ("table1.md", "table1.csv", "bimanual.md", "bimanual.csv", "report.md", "fig2a_paths.png",
                         "cycle_ecdf_ur10e_box.png", "distance_hist_ur10e_box.png", "cycle_ecdf_bimanual.png",
                         "distance_hist_bimanual.png"):
                self.assertTrue((folder / name).stat().st_size > 0, name)
            table = (folder / "table1.md").read_text()
            self.assertIn("| cdik | 5 | 5.00 ± 0.01 | 0.01 ± 0.06 | 4.98 | 0.0 % | 0 | 27.1 / 52.9 | 4.3 / 9.0 "
                          "| 21.6 / 44.0 | 5 ± 1.1 / 0.3 ± 2.2 |", table)
            self.assertIn("| velocity damper (joint metric) | 15 | 15.00 ± 0.01 | 0.01 ± 0.06 | 14.98 | 0.0 % | 3 |",
                          table)
            self.assertIn("| plain CLIK | 10 |", table)
            self.assertIn("| 5.0 % |", table)  # 10 of clik's 200 cycles below the clearance
            self.assertEqual(len(report_figures.read_rows(folder / "table1.csv")), 3 * len(report_figures.METHODS))
            self.assertIn("![fig2a_paths.png](fig2a_paths.png)", (folder / "report.md").read_text())


if __name__ == "__main__":
    unittest.main()
