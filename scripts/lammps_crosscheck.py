#!/usr/bin/python3
"""Cross-check of wetgran's dry steady shear flows against LAMMPS, an independent code running the
same contact model (bench/peer/lammps/README.md maps it term by term).

LAMMPS cannot servo L2 under Lees-Edwards shear, so for each wetgran run it shears a cell of the
same N at wetgran's steady solid fraction Phi and shear rate gammadot = I (reduced units), with
the volume fixed, and measures the stress. If both codes solve the same model, LAMMPS must find
sigma_22 ~ P = 1 and the same mu* = -sigma_12 / sigma_22 (both with the kinetic stress, taken about
the affine profile). A mismatch would be a bug in one of them; agreement shows that a difference
from published values is not wetgran's alone.

    /usr/bin/python3 scripts/lammps_crosscheck.py RUN_DIR [RUN_DIR ...] [--out FILE.json]
        [--warmup STRAIN] [--strain STRAIN] [--blocks 10] [--work DIR]

RUN_DIR is a finished dry wetgran run (summary.json, config.toml). Default: 5 strain units of
warm-up, then 10 measured; errors are those of the means of --blocks consecutive blocks.
Cost: N * steps / (1.6e6 .. 6e6) seconds per run on one core (about 2-10 min at I >= 0.1).
"""
import argparse
import json
import math
import pathlib
import subprocess
import sys
import tomllib

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
PEER = ROOT / "bench" / "peer" / "lammps" / "in.granular.lmp"

# Diagnostics added to the peer's setup: the total stress, its kinetic part taken about the
# affine profile (temp/deform), and mu* = -p_xy / p_yy as wetgran defines it.
DIAGNOSTICS = """
compute         tdef all temp/deform
compute         pk all pressure tdef
variable        sigma22 equal c_pk[2]
variable        mustar equal -c_pk[4]/c_pk[2]
"""
THERMO = "thermo_style    custom step time v_phinow v_sigma22 v_mustar c_zmean"
PRODUCTION = """
thermo          ${thermo_every}
print "CROSSCHECK production"
run             ${steps}
"""


def lammps_input() -> str:
    """The peer benchmark's setup (gas, compression, shear warm-up) with a production run in place
    of the timed benchmark."""
    text = PEER.read_text()
    setup, found, _ = text.partition("# ---- 3. the benchmark")
    if not found:
        sys.exit(f"{PEER}: no '# ---- 3. the benchmark' section to replace")
    setup = setup.replace("thermo_style    custom step time v_phinow v_p v_pyy v_mueff c_zmean",
                          DIAGNOSTICS + THERMO)
    if THERMO not in setup:
        sys.exit(f"{PEER}: its thermo_style line changed; update {__file__}")
    return setup + PRODUCTION


def block_mean(x: np.ndarray, blocks: int) -> tuple[float, float]:
    n = len(x) // blocks * blocks
    b = x[:n].reshape(blocks, -1).mean(axis=1)
    return float(x.mean()), float(b.std(ddof=1) / math.sqrt(blocks))


def production_rows(log: str) -> np.ndarray:
    rows, on = [], False
    for line in log.splitlines():
        if "CROSSCHECK production" in line:
            on = True
            continue
        fields = line.split()
        if on and len(fields) == 6:
            try:
                rows.append([float(f) for f in fields])
            except ValueError:
                pass
    return np.array(rows)


def crosscheck(run: pathlib.Path, args, work: pathlib.Path) -> dict:
    summary = json.loads((run / "summary.json").read_text())
    config = tomllib.loads((run / "config.toml").read_text())
    if str(config["capillary"]["Pstar"]) != "inf":
        sys.exit(f"{run}: P* = {config['capillary']['Pstar']}; LAMMPS has no capillary law, dry runs only")
    I = float(config["shear"]["I"])
    N = int(config["system"]["N"])
    # summary.json (docs/output.md): steady means as {"mean", "error", ...}, and the run's dt.
    phi = summary["phi"]["mean"]
    mu_mean, mu_error = summary["mu"]["mean"], summary["mu"]["error"]
    dt = float(summary["dt"])
    steps_per_strain = 1.0 / (I * dt)
    warmup = int(round(args.warmup * steps_per_strain))
    steps = int(round(args.strain * steps_per_strain))
    thermo_every = max(1, steps // 200)
    work.mkdir(parents=True, exist_ok=True)
    (work / "in.crosscheck.lmp").write_text(lammps_input())
    cmd = ["lmp", "-in", "in.crosscheck.lmp", "-log", "log.lammps", "-screen", "none",
           "-var", "N", str(N), "-var", "rate", repr(I), "-var", "phi", repr(phi), "-var", "dt", repr(dt),
           "-var", "warmup", str(warmup), "-var", "steps", str(steps), "-var", "thermo_every", str(thermo_every)]
    print(f"{run.name}: LAMMPS at I = {I}, Phi = {phi:.5f}, {warmup} + {steps} steps", flush=True)
    subprocess.run(cmd, cwd=work, check=True)
    rows = production_rows((work / "log.lammps").read_text())
    if len(rows) < 2 * args.blocks:
        sys.exit(f"{work}/log.lammps: {len(rows)} thermo rows in production, too few")
    s22, s22_err = block_mean(rows[:, 3], args.blocks)
    mus, mus_err = block_mean(rows[:, 4], args.blocks)
    z, z_err = block_mean(rows[:, 5], args.blocks)
    return {"run": run.name, "I": I, "N": N, "phi": phi, "dt": dt,
            "wetgran": {"mu": mu_mean, "mu_error": mu_error, "sigma_22": 1.0},
            "lammps": {"sigma_22": s22, "sigma_22_error": s22_err, "mu": mus, "mu_error": mus_err,
                       "z": z, "z_error": z_err, "warmup_strain": args.warmup, "strain": args.strain,
                       "blocks": args.blocks}}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("runs", nargs="+", type=pathlib.Path)
    p.add_argument("--out", type=pathlib.Path, help="write the results as JSON here")
    p.add_argument("--warmup", type=float, default=5.0, help="strain units before measuring")
    p.add_argument("--strain", type=float, default=10.0, help="strain units measured")
    p.add_argument("--blocks", type=int, default=10, help="blocks for the error of the means")
    p.add_argument("--work", type=pathlib.Path, default=ROOT / "runs" / "lammps-crosscheck")
    args = p.parse_args()
    if args.warmup < 0 or args.strain <= 0 or args.blocks < 2:
        sys.exit("--warmup must be >= 0, --strain > 0 and --blocks >= 2")
    results = [crosscheck(r, args, args.work / r.name) for r in args.runs]
    print(f"{'run':<24} {'Phi':>8} {'wetgran mu*':>18} {'LAMMPS mu*':>18} {'LAMMPS sigma_22':>18}")
    for r in results:
        w, l = r["wetgran"], r["lammps"]
        print(f"{r['run']:<24} {r['phi']:8.5f} {w['mu']:10.4f} +- {w['mu_error']:.4f} "
              f"{l['mu']:10.4f} +- {l['mu_error']:.4f} {l['sigma_22']:10.4f} +- {l['sigma_22_error']:.4f}")
    if args.out:
        args.out.write_text(json.dumps(results, indent=1) + "\n")


if __name__ == "__main__":
    main()
