"""Runs that start from another run's last state (a variant's start_from, docs/sweeps.md):

- expansion: the source is the run at the start_from values with the run's own seed; the run's id
  says where it starts; its start packing is made from the source and named after what the sweep
  decides about the source; a start run never merges with the same parameters from a packing;
- refusals that name the key: no such source (for that seed), lists, the seed, another N;
- end to end through Snakemake: the started run begins in the source's final cell and solid
  fraction; a kept sweep directory without the source's checkpoint runs the source again and
  gives the same start state and the same time series; a changed source starts the run again.
"""

import csv
import glob
import json
import os
import shutil
import subprocess
import time
import unittest

from helpers import DATA, TempDir, sweep_from_text, wetgran

from wetgran_sweep.errors import SweepError

SWEEP = os.path.join(DATA, "start_sweep.toml")
SOURCE, STARTED = "Pstar1_I0.1_s5", "Pstar1_I0.05_fromI0.1_s5"
BASE = 'base = "tiny_base.toml"'   # N = 128, seed = 5, P* = 1, I = 0.1


def read_text(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def rows_of(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


class Expansion(unittest.TestCase):
    def test_source_per_seed_id_and_start_packing(self):
        s = sweep_from_text(f"""
[sweep]
{BASE}
replicas = 2
[grid]
"capillary.Pstar" = [1, 0.5]
"shear.I" = [0.1]
[variants.slow]
at = {{"capillary.Pstar" = 0.5, "shear.I" = 0.01}}
"shear.strain" = [0.8]
start_from = {{"capillary.Pstar" = 0.5, "shear.I" = 0.1}}
""")
        started = [r for r in s.runs if "slow" in r.groups]
        self.assertEqual([r.id for r in started], ["Pstar0.5_I0.01_strain0.8_fromI0.1_s5",
                                                   "Pstar0.5_I0.01_strain0.8_fromI0.1_s6"])
        for r, seed in zip(started, (5, 6)):
            self.assertEqual(r.start_from, f"Pstar0.5_I0.1_s{seed}")
            source = s.run(r.start_from)
            self.assertTrue(r.packing.startswith(f"from_{source.id}_"))
            self.assertEqual(r.explicit["packing.file"], f"packings/{r.packing}.bin")
            self.assertIn(f'packing.file="packings/{r.packing}.bin"', r.set_arguments(f"packings/{r.packing}.bin"))
            self.assertEqual(s.packings[r.packing]["from_run"], source.id)
            self.assertIsNone(source.start_from)
            self.assertNotIn("packing.file", source.explicit)
        self.assertNotEqual(started[0].packing, started[1].packing)
        # two shared packings (one per seed) and two start states
        self.assertEqual(sum("from_run" not in p for p in s.packings.values()), 2)
        self.assertEqual(sum("from_run" in p for p in s.packings.values()), 2)

    def test_start_packing_follows_the_source_parameters(self):
        text = f"""
[sweep]
{BASE}
[set]
"capillary.V" = {{v}}
[grid]
"shear.I" = [0.1]
[variants.slow]
at = {{{{"shear.I" = 0.01}}}}
start_from = {{{{"shear.I" = 0.1}}}}
"""
        a = sweep_from_text(text.format(v=1e-3))
        b = sweep_from_text(text.format(v=2e-3))
        self.assertEqual(a.runs[1].id, b.runs[1].id)
        self.assertNotEqual(a.runs[1].packing, b.runs[1].packing)
        self.assertEqual(a.runs[1].packing, sweep_from_text(text.format(v=1e-3)).runs[1].packing)

    def test_unshared_packings(self):
        """Without shared packings the source makes its own; the started run still gets a start state."""
        s = sweep_from_text(f"""
[sweep]
{BASE}
[grid]
"shear.I" = [0.1]
[variants.slow]
at = {{"shear.I" = 0.05}}
start_from = {{"shear.I" = 0.1}}
[packings]
shared = false
""")
        source, started = s.runs
        self.assertIsNone(source.packing)
        self.assertEqual(started.start_from, source.id)
        self.assertEqual(list(s.packings), [started.packing])
        self.assertEqual(s.packings[started.packing]["from_run"], source.id)

    def test_same_parameters_from_a_packing_and_from_a_run_are_two_runs(self):
        s = sweep_from_text(f"""
[sweep]
{BASE}
[grid]
"shear.I" = [0.1, 0.05]
[variants.again]
at = {{"shear.I" = 0.05}}
start_from = {{"shear.I" = 0.1}}
""")
        self.assertEqual([r.id for r in s.runs], ["I0.1_s5", "I0.05_s5", "I0.05_fromI0.1_s5"])
        self.assertEqual(s.runs[1].params, s.runs[2].params)
        self.assertIsNone(s.runs[1].start_from)
        self.assertEqual(s.runs[2].start_from, "I0.1_s5")

    def test_start_from_the_same_values_names_them_all(self):
        s = sweep_from_text(f"""
[sweep]
{BASE}
[grid]
"shear.I" = [0.1]
[variants.longer]
at = {{"shear.I" = 0.1}}
"shear.strain" = [1.0]
start_from = {{"shear.I" = 0.1}}
""")
        self.assertEqual(s.runs[1].id, "I0.1_strain1_fromI0.1_s5")
        self.assertEqual(s.runs[1].start_from, "I0.1_s5")


class Refused(unittest.TestCase):
    def refused(self, body, *fragments):
        with self.assertRaises(SweepError) as cm:
            sweep_from_text(f"[sweep]\n{BASE}\n[grid]\n\"shear.I\" = [0.1]\n" + body)
        for frag in fragments:
            self.assertIn(frag, str(cm.exception))

    def test_no_source_run(self):
        self.refused('[variants.v]\nat = {"shear.I" = 0.05}\nstart_from = {"shear.I" = 0.2}\n',
                     "[variants.v] start_from", "shear.I = 0.2", "seed 5", "no run of the sweep has these values")

    def test_no_source_run_of_that_seed(self):
        self.refused('[variants.v]\nat = {"shear.I" = 0.05}\nseeds = [6]\nstart_from = {"shear.I" = 0.1}\n',
                     "seed 6", "runs at these values: I0.1_s5")

    def test_bad_values(self):
        self.refused('[variants.v]\nat = {"shear.I" = 0.05}\nstart_from = {"shear.I" = [0.1, 0.2]}\n',
                     "start_from shear.I", "one value")
        self.refused('[variants.v]\nat = {"shear.I" = 0.05}\nstart_from = {"system.seed" = 1}\n',
                     "start_from system.seed", "not allowed")
        self.refused('[variants.v]\nat = {"shear.I" = 0.05}\nstart_from = 0.1\n', "start_from", "must be a table")
        self.refused('[variants.v]\nat = {"shear.I" = 0.05}\nstart_from = {"shear.I" = -1}\n', "shear.I")

    def test_other_N(self):
        self.refused('[variants.big]\nat = {"system.N" = 256}\n'
                     '[variants.v]\nat = {"shear.I" = 0.05}\nstart_from = {"system.N" = 256}\n',
                     "system.N = 256", "its own N")


@unittest.skipUnless(shutil.which("snakemake"), "snakemake not installed (apt-get install snakemake)")
class EndToEnd(TempDir):
    def sweep(self, command, out, sweep=SWEEP):
        args = [wetgran(), "sweep", command, sweep, "--out", out] + (["-j", "2"] if command == "run" else [])
        return subprocess.run(args, capture_output=True, text=True, timeout=120)

    def test_started_run_begins_where_its_source_ended(self):
        out = os.path.join(self.tmp, "sweep")
        p = self.sweep("run", out)
        self.assertEqual(p.returncode, 0, p.stderr[-3000:])
        self.assertIn("2 of 2 runs finished", p.stderr)
        last = rows_of(os.path.join(out, "runs", SOURCE, "timeseries.csv"))[-1]
        first = rows_of(os.path.join(out, "runs", STARTED, "timeseries.csv"))[0]
        self.assertAlmostEqual(float(last["strain"]), 0.5, places=3)
        self.assertEqual(first["L2"], last["L2"])
        self.assertEqual(first["phi"], last["phi"])
        packing, = glob.glob(os.path.join(out, "packings", f"from_{SOURCE}_*.bin"))
        self.assertIn(f"packing --from runs/{SOURCE}",
                      read_text(os.path.join(out, "logs", f"packing-{os.path.basename(packing)[:-4]}.log")))

        a = subprocess.run([wetgran(), "analyze", out, "--no-figures"], capture_output=True, text=True)
        self.assertEqual(a.returncode, 0, a.stderr)
        starts = {r["id"]: r["start_from"] for r in rows_of(os.path.join(out, "analysis", "results.csv"))}
        self.assertEqual(starts, {SOURCE: "", STARTED: SOURCE})

        self.check_stale_source_checkpoint_is_not_used(out, packing)
        self.check_kept_directory_runs_the_source_again(out, packing)
        self.check_changed_source_starts_the_run_again(out)

    def check_stale_source_checkpoint_is_not_used(self, out, packing):
        """A checkpoint beside the source's summary that is not its last state (here another run's)
        is refused, and the source is run again for the start state."""
        stale = os.path.join(self.tmp, "stale")
        shutil.copytree(out, stale, ignore=shutil.ignore_patterns(".snakemake", ".sweep-run.pid"))
        name = os.path.basename(packing)
        shutil.copyfile(os.path.join(stale, "runs", STARTED, "checkpoint.bin"),
                        os.path.join(stale, "runs", SOURCE, "checkpoint.bin"))
        os.remove(os.path.join(stale, "packings", name))
        shutil.rmtree(os.path.join(stale, "runs", STARTED))
        p = self.sweep("run", stale)
        self.assertEqual(p.returncode, 0, p.stderr[-3000:])
        log = read_text(os.path.join(stale, "logs", f"packing-{name[:-4]}.log"))
        self.assertIn("not its last state", log)
        self.assertIn("running it again", log)
        with open(packing, "rb") as a, open(os.path.join(stale, "packings", name), "rb") as b:
            self.assertEqual(a.read(), b.read())

    def check_kept_directory_runs_the_source_again(self, out, packing):
        """Kept as results (no checkpoints, no Snakemake state), the start state and the started
        run removed: the source is run again in a scratch directory, not in its own, and the start
        state and the started run come out bitwise the same."""
        kept = os.path.join(self.tmp, "kept")
        shutil.copytree(out, kept, ignore=shutil.ignore_patterns("checkpoint.bin", ".snakemake", ".sweep-run.pid"))
        name = os.path.basename(packing)
        os.remove(os.path.join(kept, "packings", name))
        shutil.rmtree(os.path.join(kept, "runs", STARTED))
        now = time.time()
        for root, _dirs, files in os.walk(kept):
            for f in files:
                t = now if os.path.basename(root) == "jobs" else now - 100.0
                os.utime(os.path.join(root, f), (t, t))
        source_summary = os.path.join(kept, "runs", SOURCE, "summary.json")
        with open(os.path.join(out, "sweep.json")) as f:  # the batch time of the start state's job
            fresh = json.load(f)["packings"][name[:-4]]["runtime_min"]
        plan = self.sweep("plan", kept)
        self.assertEqual(plan.returncode, 0, plan.stderr)
        self.assertIn(f"{SOURCE} run again (its checkpoint was dropped)", plan.stdout)
        p = self.sweep("run", kept)
        self.assertEqual(p.returncode, 0, p.stderr[-3000:])
        self.assertLess(os.path.getmtime(source_summary), now - 50.0)  # the kept run is not redone
        with open(os.path.join(kept, "sweep.json")) as f:
            again = json.load(f)["packings"][name[:-4]]["runtime_min"]
        self.assertEqual(fresh, 30)  # from the checkpoint: the minimum
        self.assertGreater(again, fresh)  # the source's whole run
        log = read_text(os.path.join(kept, "logs", f"packing-{name[:-4]}.log"))
        self.assertIn("running it again", log)
        self.assertIn("mu: ", log)
        self.assertIn("(identical)", log)
        for path in (os.path.join("packings", name), os.path.join("runs", STARTED, "timeseries.csv")):
            with open(os.path.join(out, path), "rb") as a, open(os.path.join(kept, path), "rb") as b:
                self.assertEqual(a.read(), b.read(), path)
        self.assertEqual(glob.glob(os.path.join(kept, "packings", ".scratch-*")), [])

    def check_changed_source_starts_the_run_again(self, out):
        """Another [set] value changes the source, hence its start state's name and the started
        run's packing.file: the plan shows both runs changed."""
        changed = os.path.join(self.tmp, "changed.toml")
        with open(SWEEP) as f, open(changed, "w") as g:
            g.write(f.read().replace('base = "tiny_base.toml"', f'base = "{os.path.join(DATA, "tiny_base.toml")}"')
                    + '\n[set]\n"shear.transient" = 0.2\n')
        plan = self.sweep("plan", out, changed)
        self.assertEqual(plan.returncode, 0, plan.stderr)
        self.assertIn("runs: 2 changed", plan.stdout)


if __name__ == "__main__":
    unittest.main()
