"""scripts/lammps_crosscheck.py without LAMMPS: the input it derives from the benchmark's peer input
(which it must track), and its reading of a LAMMPS log."""

import importlib.util
import math
import os
import unittest

import numpy as np

from helpers import REPO

spec = importlib.util.spec_from_file_location("lammps_crosscheck", os.path.join(REPO, "scripts", "lammps_crosscheck.py"))
crosscheck = importlib.util.module_from_spec(spec)
spec.loader.exec_module(crosscheck)


class DerivedInput(unittest.TestCase):
    def test_the_benchmark_run_is_replaced_by_a_measured_production_run(self):
        text = crosscheck.lammps_input()
        self.assertNotIn("# ---- 3. the benchmark", text)
        self.assertNotIn("WETGRAN_BENCH", text)
        self.assertEqual(text.count("run             ${steps}"), 1)
        self.assertLess(text.index("fix             shear all deform 1 xy erate ${rate} remap v"),
                        text.index("CROSSCHECK production"))

    def test_the_stress_is_the_total_one_about_the_affine_profile(self):
        text = crosscheck.lammps_input()
        self.assertIn("compute         pk all pressure tdef", text)
        self.assertIn("compute         tdef all temp/deform", text)
        self.assertIn(crosscheck.THERMO, text)
        # The diagnostics come before the thermo line that prints them.
        self.assertLess(text.index("variable        mustar"), text.index(crosscheck.THERMO))

    def test_every_parameter_the_script_sets_is_a_variable_of_the_input(self):
        text = crosscheck.lammps_input()
        for name in ("N", "rate", "phi", "dt", "warmup", "steps", "thermo_every"):
            self.assertIn(f"${{{name}}}", text, name)


class LogReading(unittest.TestCase):
    LOG = "\n".join([
        "Step Time v_phinow v_sigma22 v_mustar c_zmean",
        "  100 0.1 0.5 9.0 0.9 3.0",  # warm-up: not measured
        "CROSSCHECK production",
        "Step Time v_phinow v_sigma22 v_mustar c_zmean",
        "  200 0.2 0.5 1.0 0.60 1.2",
        "WARNING: six words in this line",  # six fields, not numbers
        "  300 0.3 0.5 1.2 0.70 1.4",
        "Loop time of 1.0 on 1 procs for 200 steps with 4000 atoms",
    ])

    def test_only_the_numeric_rows_of_the_production_run_are_read(self):
        rows = crosscheck.production_rows(self.LOG)
        np.testing.assert_array_equal(rows[:, 0], [200, 300])
        np.testing.assert_allclose(rows[:, 3], [1.0, 1.2])
        np.testing.assert_allclose(rows[:, 4], [0.60, 0.70])

    def test_block_means_give_the_standard_error_of_the_block_averages(self):
        x = np.repeat([1.0, 2.0, 3.0, 4.0], 5)  # 4 blocks of 5 with means 1, 2, 3, 4
        mean, error = crosscheck.block_mean(x, 4)
        self.assertAlmostEqual(mean, 2.5)
        self.assertAlmostEqual(error, np.std([1, 2, 3, 4], ddof=1) / math.sqrt(4))
        mean, error = crosscheck.block_mean(np.full(40, 0.64), 10)
        self.assertAlmostEqual(mean, 0.64, places=12)
        self.assertAlmostEqual(error, 0.0, places=12)


if __name__ == "__main__":
    unittest.main()
