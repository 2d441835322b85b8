"""Run wetgran and LAMMPS alternately on the standard workloads and summarise (bench/run)."""
import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent


def run_json(cmd, env=None):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env).stdout
    return json.loads(out.strip().splitlines()[-1])


def wetgran(build, workload, threads, steps):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    r = run_json([str(build / "wetgran_workload"), "--workload", workload, "--threads", str(threads),
                  "--steps", str(steps), "--cache", str(build / "bench-cache")], env)
    return r["particle_steps_per_second"], r


def core_sharing(build):
    """How the 2 logical CPUs run now: a VM's may be 2 cores at one time, 1 core's 2 threads at another."""
    return run_json([str(build / "wetgran_core_sharing")])


def on_two_cpus(build, run):
    """A 2-thread run, with the state of the CPUs just before it (bounds its speed-up)."""
    cores = core_sharing(build)
    v, r = run()
    return v, {**r, "cores_before": cores}


def lammps(style, ranks, steps, skin):
    r = run_json([str(ROOT / "bench/peer/lammps/run_lammps.sh"), style, str(ranks), str(skin), str(steps)])
    return r["particle_steps_per_second"], r


def pairwise_median(numerator, denominator):
    """Median over the pairs of numerator[p] / denominator[p] (runs of one pair are minutes apart)."""
    return statistics.median(a / b for a, b in zip(numerator, denominator, strict=True))


def target_figures(samples, peer):
    """The issue's target figures from the per-pair speeds (particle-steps/s), each the median of
    the pairwise ratios: per workload wetgran against LAMMPS (`ratio_1t`, `ratio_2t` against
    `pair granular`, `ratio_hh_1t`, `ratio_hh_2t` against `gran/hertz/history`; LAMMPS runs the dry
    workload only), the 2-thread gain (`speedup_2t`, and LAMMPS's 2-rank gains
    `lammps_speedup_2r`, `lammps_hh_speedup_2r`); the cost per grain of wet against dry
    (`dry_over_wet_1t`, `_2t`: the target is at most 1.5) and the speed of large against wet
    (`large_over_wet_1t`, `_2t`: the target is at least 0.85)."""
    out = {}
    for w, s in samples.items():
        out[w] = {"ratio_1t": pairwise_median(s["wetgran_1t"], peer["lammps_1r"]),
                  "ratio_2t": pairwise_median(s["wetgran_2t"], peer["lammps_2r"]),
                  "ratio_hh_1t": pairwise_median(s["wetgran_1t"], peer["lammps_hh_1r"]),
                  "ratio_hh_2t": pairwise_median(s["wetgran_2t"], peer["lammps_hh_2r"]),
                  "speedup_2t": pairwise_median(s["wetgran_2t"], s["wetgran_1t"]),
                  "lammps_speedup_2r": pairwise_median(peer["lammps_2r"], peer["lammps_1r"]),
                  "lammps_hh_speedup_2r": pairwise_median(peer["lammps_hh_2r"], peer["lammps_hh_1r"])}
    for t in ("1t", "2t"):
        if "dry" in samples and "wet" in samples:
            out["wet"][f"dry_over_wet_{t}"] = pairwise_median(samples["dry"][f"wetgran_{t}"],
                                                              samples["wet"][f"wetgran_{t}"])
        if "wet" in samples and "large" in samples:
            out["large"][f"large_over_wet_{t}"] = pairwise_median(samples["large"][f"wetgran_{t}"],
                                                                  samples["wet"][f"wetgran_{t}"])
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--pairs", type=int, default=3)
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--workloads", default="dry,wet,large")
    ap.add_argument("--lammps-skin", type=float, default=float(os.environ.get("LAMMPS_SKIN", "0.1")))
    ap.add_argument("--build", default=str(ROOT / "build"))
    ap.add_argument("--out", default=str(ROOT / "bench/results.json"))
    args = ap.parse_args()
    build = pathlib.Path(args.build)
    workloads = args.workloads.split(",")
    samples = {w: {k: [] for k in ("wetgran_1t", "wetgran_2t")} for w in workloads}
    peer = {k: [] for k in ("lammps_1r", "lammps_2r", "lammps_hh_1r", "lammps_hh_2r")}
    raw = []
    for p in range(args.pairs):
        # One pair: LAMMPS (the dry peer figure) then wetgran on every workload, alternating.
        lam = {
            "lammps_1r": lammps("granular", 1, args.steps, args.lammps_skin),
            "lammps_2r": on_two_cpus(build, lambda: lammps("granular", 2, args.steps, args.lammps_skin)),
            "lammps_hh_1r": lammps("hertz_history", 1, args.steps, args.lammps_skin),
            "lammps_hh_2r": on_two_cpus(build, lambda: lammps("hertz_history", 2, args.steps, args.lammps_skin)),
        }
        for k, (v, r) in lam.items():
            peer[k].append(v)
            raw.append({"pair": p, "run": k, **r})
        for w in workloads:
            for t in (1, 2):
                v, r = (wetgran(build, w, t, args.steps) if t == 1
                        else on_two_cpus(build, lambda: wetgran(build, w, t, args.steps)))
                samples[w][f"wetgran_{t}t"].append(v)
                raw.append({"pair": p, "run": f"wetgran_{w}_{t}t", **r})
        print(f"pair {p + 1}/{args.pairs} done", file=sys.stderr)
    results = {"steps": args.steps, "pairs": args.pairs, "lammps_skin": args.lammps_skin, "raw": raw}
    for w in workloads:
        entry = {k: statistics.median(v) for k, v in samples[w].items()}
        entry.update({k: statistics.median(v) for k, v in peer.items()})
        results[w] = entry
    for w, figures in target_figures(samples, peer).items():
        results[w].update(figures)
    pathlib.Path(args.out).write_text(json.dumps(results, indent=2) + "\n")
    print(f"{'workload':8} {'wetgran 1t':>12} {'wetgran 2t':>12} {'LAMMPS 1r':>12} {'LAMMPS 2r':>12} "
          f"{'ratio 1t':>9} {'ratio 2t':>9} {'vs h/h 1t':>9} {'vs h/h 2t':>9}")
    for w in workloads:
        e = results[w]
        print(f"{w:8} {e['wetgran_1t']:12.3g} {e['wetgran_2t']:12.3g} {e['lammps_1r']:12.3g} {e['lammps_2r']:12.3g} "
              f"{e['ratio_1t']:9.2f} {e['ratio_2t']:9.2f} {e['ratio_hh_1t']:9.2f} {e['ratio_hh_2t']:9.2f}")
    print(f"\n{'workload':8} {'2t / 1t':>9} {'LAMMPS 2r / 1r':>15} {'h/h 2r / 1r':>12} {'per grain 1t / 2t':>18}")
    for w in workloads:
        e = results[w]
        per_grain = next((f"{e[k + '_1t']:.2f} / {e[k + '_2t']:.2f} ({k})" for k in ("dry_over_wet", "large_over_wet")
                          if k + "_1t" in e), "")
        print(f"{w:8} {e['speedup_2t']:9.2f} {e['lammps_speedup_2r']:15.2f} {e['lammps_hh_speedup_2r']:12.2f} "
              f" {per_grain}")
    states = [r["cores_before"]["two_threads"] for r in raw if "cores_before" in r]
    print("the 2 CPUs before the 2-thread runs: " +
          ", ".join(f"{states.count(s)} x {s}" for s in dict.fromkeys(states)))


if __name__ == "__main__":
    main()
