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

    def test_quiet_figures_keep_the_pairs_whose_two_runs_were_quiet(self):
        samples = {"dry": {"wetgran_1t": [1.0, 2.0, 4.0], "wetgran_2t": [1.9, 2.2, 8.0]}}
        quiet = {"dry": {"wetgran_1t": [True, True, False], "wetgran_2t": [False, True, True]},
                 "peer": {k: [True, True, True] for k in PEER}}
        figures = compare.target_figures(samples, PEER, quiet)["dry"]
        self.assertAlmostEqual(figures["speedup_2t"], 1.1)  # pair 2 only: 2.2 / 2.0
        self.assertEqual(figures["speedup_2t_pairs"], 1)
        self.assertAlmostEqual(figures["ratio_1t"], 1.0)  # pairs 1 and 2
        self.assertEqual(figures["ratio_1t_pairs"], 2)
        self.assertAlmostEqual(figures["ratio_2t"], 0.84502924)  # pairs 2 and 3: 0.5789, 1.1111
        self.assertEqual(figures["lammps_speedup_2r_pairs"], 3)

    def test_a_figure_without_a_quiet_pair_is_none(self):
        samples = {"dry": {"wetgran_1t": [1.0, 2.0, 4.0], "wetgran_2t": [1.9, 2.2, 8.0]},
                   "wet": {"wetgran_1t": [2.0, 3.0, 2.5], "wetgran_2t": [4.0, 5.0, 4.0]}}
        quiet = {"dry": {"wetgran_1t": [True, False, True], "wetgran_2t": [True] * 3},
                 "wet": {"wetgran_1t": [False, True, False], "wetgran_2t": [True] * 3},
                 "peer": {k: [True] * 3 for k in PEER}}
        figures = compare.target_figures(samples, PEER, quiet)
        self.assertIsNone(figures["wet"]["dry_over_wet_1t"])
        self.assertEqual(figures["wet"]["dry_over_wet_1t_pairs"], 0)
        self.assertAlmostEqual(figures["wet"]["dry_over_wet_2t"], 0.475)  # 0.475, 0.44, 2.0

    def test_pairs_missing_from_one_side_are_an_error(self):
        with self.assertRaises(ValueError):
            compare.pairwise_median([1.0, 2.0], [1.0])


class ThreadBalance(unittest.TestCase):
    def test_slowest_thread_over_fastest_per_2_thread_run(self):
        raw = [{"run": "wetgran_wet_2t", "thread_pairs_us": [200.0, 125.0]},
               {"run": "wetgran_wet_2t", "thread_pairs_us": [130.0, 143.0]},
               {"run": "wetgran_wet_1t", "thread_pairs_us": []},
               {"run": "wetgran_dry_2t", "thread_pairs_us": [100.0, 150.0]},
               {"run": "wetgran_wet_2t"},  # an older build: no per-thread times
               {"run": "lammps_2r"}]
        self.assertEqual([round(x, 6) for x in compare.thread_balance(raw, "wet")], [1.6, 1.1])
        self.assertEqual(compare.thread_balance(raw, "dry"), [1.5])
        self.assertEqual(compare.thread_balance(raw, "large"), [])


class Steal(unittest.TestCase):
    """The CPU time the hypervisor takes from the VM, from /proc/stat (man 5 proc: user nice system
    idle iowait irq softirq steal guest guest_nice, in clock ticks)."""

    STAT = "cpu  4500439 0 201652 2516837 5844 0 1817 151281 0 0\ncpu0 2250000 0 100000 1258000 2900 0 900 75000 0 0\n"

    def test_steal_is_the_eighth_value_of_the_cpu_line(self):
        self.assertEqual(compare.steal_ticks(self.STAT), 151281)

    def test_a_kernel_without_the_steal_column_reports_none(self):
        self.assertIsNone(compare.steal_ticks("cpu  4500439 0 201652 2516837 5844 0 1817\n"))
        self.assertIsNone(compare.stolen_cpus(None, 151873, 5.56, 100))

    def test_stolen_cpus_are_ticks_per_second_of_wall_time(self):
        # 587 ticks of 1/100 s in 5.56 s: the hypervisor held 1.06 of the 2 vCPUs on average.
        self.assertAlmostEqual(compare.stolen_cpus(151281, 151868, 5.56, 100), 1.0557554, places=6)

    @unittest.skipUnless(pathlib.Path("/proc/stat").exists(), "needs Linux's /proc/stat")
    def test_every_run_records_its_steal(self):
        r = compare.run_json([sys.executable, "-c", "print('{\"particle_steps_per_second\": 5}')"])
        self.assertEqual(r["particle_steps_per_second"], 5)
        self.assertGreaterEqual(r["stolen_cpus"], 0.0)


if __name__ == "__main__":
    unittest.main()
