"""bench/compare.py's target figures are medians of the pairwise ratios, not ratios of medians:
the host's speed drifts between pairs minutes apart, and only runs of one pair share a state."""

import pathlib
import sys
import unittest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "bench"))
import compare  # noqa: E402

PEER = {"lammps_1r": [1.0, 2.0, 4.0], "lammps_2r": [1.5, 3.8, 7.2],
        "lammps_hh_1r": [2.0, 2.0, 2.0], "lammps_hh_2r": [3.0, 4.0, 3.2]}


class TargetFigures(unittest.TestCase):
    def test_the_gain_of_2_threads_is_the_median_of_the_pairs_ratios(self):
        # Pairwise 1.9, 1.1, 2.0: median 1.9, where the medians' ratio would be 2.2 / 2 = 1.1.
        samples = {"dry": {"wetgran_1t": [1.0, 2.0, 4.0], "wetgran_2t": [1.9, 2.2, 8.0]}}
        figures = compare.target_figures(samples, PEER)["dry"]
        self.assertAlmostEqual(figures["speedup_2t"], 1.9)
        self.assertAlmostEqual(figures["lammps_speedup_2r"], 1.8)  # 1.5, 1.9, 1.8
        self.assertAlmostEqual(figures["lammps_hh_speedup_2r"], 1.6)  # 1.5, 2.0, 1.6
        self.assertAlmostEqual(figures["ratio_1t"], 1.0)  # 1.0, 1.0, 1.0
        self.assertAlmostEqual(figures["ratio_2t"], 1.11111111)  # 1.2667, 0.5789, 1.1111
        self.assertAlmostEqual(figures["ratio_hh_1t"], 1.0)  # 0.5, 1.0, 2.0
        self.assertAlmostEqual(figures["ratio_hh_2t"], 0.63333333)  # 0.6333, 0.55, 2.5

    def test_per_grain_figures_compare_workloads_of_the_same_pair(self):
        samples = {"dry": {"wetgran_1t": [3.0, 6.0, 3.0], "wetgran_2t": [6.0, 6.0, 6.0]},
                   "wet": {"wetgran_1t": [2.0, 3.0, 2.5], "wetgran_2t": [4.0, 5.0, 4.0]},
                   "large": {"wetgran_1t": [1.8, 1.5, 2.5], "wetgran_2t": [4.0, 4.0, 2.0]}}
        figures = compare.target_figures(samples, PEER)
        self.assertAlmostEqual(figures["wet"]["dry_over_wet_1t"], 1.5)  # 1.5, 2.0, 1.2
        self.assertAlmostEqual(figures["wet"]["dry_over_wet_2t"], 1.5)  # 1.5, 1.2, 1.5
        self.assertAlmostEqual(figures["large"]["large_over_wet_1t"], 0.9)  # 0.9, 0.5, 1.0
        self.assertAlmostEqual(figures["large"]["large_over_wet_2t"], 0.8)  # 1.0, 0.8, 0.5
        self.assertNotIn("dry_over_wet_1t", figures["dry"])

    def test_per_grain_figures_need_both_workloads(self):
        samples = {"large": {"wetgran_1t": [1.0], "wetgran_2t": [2.0]}}
        figures = compare.target_figures(samples, {k: v[:1] for k, v in PEER.items()})
        self.assertNotIn("large_over_wet_1t", figures["large"])

    def test_pairs_missing_from_one_side_are_an_error(self):
        with self.assertRaises(ValueError):
            compare.pairwise_median([1.0, 2.0], [1.0])


if __name__ == "__main__":
    unittest.main()
