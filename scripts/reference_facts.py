"""The time-series facts of REFERENCE.md's list that `wetgran analyze` does not tabulate, per run
of a sweep directory (docs/reproduction.md, the comparison table):

- the shear stress's fluctuation: standard deviation of the rows' sigma_12 over the steady
  window, relative to its mean (REFERENCE.md: ~20 % at N = 4000, P* = 1, I = 0.1; it does not say
  over which sampling interval, and the rows here are 0.02 strain units apart);
- sigma_22's mean and standard deviation over the steady window, in P;
- when Phi settles: the first strain from which the running mean of Phi over 1 strain unit
  stays within 1 % of the steady window's mean to the end (REFERENCE.md: ~5 strain units; the
  start from the packing dilates Phi by 10-25 %, and a 1-unit mean at N = 4000 fluctuates by up
  to ~0.5 % at large I). NaN: the running mean leaves the band at the end, a flow that still
  drifts.

Usage: /usr/bin/python3 scripts/reference_facts.py SWEEP_DIR [RUN_ID_SUBSTRING ...]
Prints one line per finished run (a run with summary.json).
"""
import json
import pathlib
import sys

import numpy as np

SETTLED = 0.01    # relative band about the steady mean of Phi
WINDOW = 1.0      # strain units of the running mean


def settling_strain(strain, phi, steady_from):
    """First strain from which the running mean over WINDOW stays in the band (module doc)."""
    step = np.median(np.diff(strain))
    width = max(1, int(round(WINDOW / step)))
    running = np.convolve(phi, np.ones(width) / width, mode="valid")
    centre = strain[width // 2: width // 2 + len(running)]
    steady_mean = phi[strain >= steady_from].mean()
    band = SETTLED * steady_mean
    outside = np.nonzero(np.abs(running - steady_mean) > band)[0]
    if len(outside) == 0:
        return float(centre[0])
    last = outside[-1]
    return float(centre[last + 1]) if last + 1 < len(centre) else float("nan")


def facts(run):
    table = np.genfromtxt(run / "timeseries.csv", delimiter=",", names=True)
    summary = json.loads((run / "summary.json").read_text())
    steady = table["strain"] >= summary["strain_discarded"] - 1e-12
    s12 = table["sigma_xy"][steady]
    s22 = table["sigma_yy"][steady]
    return {
        "shear_stress_rel_std": float(s12.std() / abs(s12.mean())),
        "sigma_22_mean": float(s22.mean()),
        "sigma_22_std": float(s22.std()),
        "phi_settles_at": settling_strain(table["strain"], table["phi"], summary["strain_discarded"]),
        "strain_discarded": summary["strain_discarded"],
    }


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    sweep = pathlib.Path(argv[1])
    wanted = argv[2:]
    print(f"{'run':58} {'sd(s12)/<s12>':>13} {'<s22>':>7} {'sd(s22)':>8} {'Phi settles':>11} {'discarded':>9}")
    for run in sorted((sweep / "runs").iterdir()):
        if not (run / "summary.json").exists() or (wanted and not any(w in run.name for w in wanted)):
            continue
        f = facts(run)
        print(f"{run.name:58} {f['shear_stress_rel_std']:13.3f} {f['sigma_22_mean']:7.4f} {f['sigma_22_std']:8.4f} "
              f"{f['phi_settles_at']:11.2f} {f['strain_discarded']:9.1f}")


if __name__ == "__main__":
    main(sys.argv)
