"""Run wetgran and LAMMPS alternately on the standard workloads and summarise (bench/run)."""
import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
# A run is "quiet" if the hypervisor took at most this many CPUs from the VM while it ran
# (--quiet-steal): the figures over quiet pairs are those of the code rather than of the host.
QUIET_STEAL = 0.1


def steal_ticks(proc_stat):
    """CPU time the hypervisor gave to others while a vCPU of this VM wanted to run (the steal
    column of /proc/stat's "cpu" line, in clock ticks, summed over the CPUs); None if the kernel
    does not report it."""
    for line in proc_stat.splitlines():
        fields = line.split()
        if fields and fields[0] == "cpu":
            return int(fields[8]) if len(fields) > 8 else None
    return None


def read_steal_ticks():
    try:
        return steal_ticks(pathlib.Path("/proc/stat").read_text())
    except OSError:
        return None


def stolen_cpus(ticks_before, ticks_after, seconds, ticks_per_second):
    """CPUs taken by the hypervisor on average over `seconds` of wall time (0: none, 2: both of
    2 vCPUs all the time); None if steal is not reported."""
    if ticks_before is None or ticks_after is None or seconds <= 0:
        return None
    return (ticks_after - ticks_before) / ticks_per_second / seconds


def run_json(cmd, env=None):
    """The program's last output line (JSON), with the CPUs the hypervisor took while it ran."""
    ticks0, t0 = read_steal_ticks(), time.monotonic()
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, env=env).stdout
    ticks1, t1 = read_steal_ticks(), time.monotonic()
    return {**json.loads(out.strip().splitlines()[-1]),
            "stolen_cpus": stolen_cpus(ticks0, ticks1, t1 - t0, os.sysconf("SC_CLK_TCK"))}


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


def pairwise_median(numerator, denominator, kept=None):
    """Median over the pairs of numerator[p] / denominator[p] (runs of one pair are minutes apart),
    over the pairs with kept[p] if given; None if no pair is kept."""
    kept = [True] * len(numerator) if kept is None else kept
    ratios = [a / b for a, b, k in zip(numerator, denominator, kept, strict=True) if k]
    return statistics.median(ratios) if ratios else None


def target_figures(samples, peer, quiet=None):
    """The issue's target figures from the per-pair speeds (particle-steps/s), each the median of
    the pairwise ratios: per workload wetgran against LAMMPS (`ratio_1t`, `ratio_2t` against
    `pair granular`, `ratio_hh_1t`, `ratio_hh_2t` against `gran/hertz/history`; LAMMPS runs the dry
    workload only), the 2-thread gain (`speedup_2t`, and LAMMPS's 2-rank gains
    `lammps_speedup_2r`, `lammps_hh_speedup_2r`); the cost per grain of wet against dry
    (`dry_over_wet_1t`, `_2t`: the target is at most 1.5) and the speed of large against wet
    (`large_over_wet_1t`, `_2t`: the target is at least 0.85).
    quiet, if given, says for each run whether it was quiet, in the shape of samples and peer
    together ({workload: {series: [bool per pair]}, "peer": {series: [...]}}): each figure is then
    over the pairs whose two runs were quiet (None if none), and figure + "_pairs" counts them."""
    def series(workload, name):
        values = peer[name] if name.startswith("lammps") else samples[workload][name]
        if quiet is None:
            return values, None
        return values, quiet["peer"][name] if name.startswith("lammps") else quiet[workload][name]

    def figure(into, key, a, b):
        (num, num_quiet), (den, den_quiet) = a, b
        kept = None if quiet is None else [x and y for x, y in zip(num_quiet, den_quiet, strict=True)]
        into[key] = pairwise_median(num, den, kept)
        if quiet is not None:
            into[key + "_pairs"] = sum(kept)

    out = {}
    for w in samples:
        f = out[w] = {}
        for key, a, b in (("ratio_1t", "wetgran_1t", "lammps_1r"), ("ratio_2t", "wetgran_2t", "lammps_2r"),
                          ("ratio_hh_1t", "wetgran_1t", "lammps_hh_1r"), ("ratio_hh_2t", "wetgran_2t", "lammps_hh_2r"),
                          ("speedup_2t", "wetgran_2t", "wetgran_1t"), ("lammps_speedup_2r", "lammps_2r", "lammps_1r"),
                          ("lammps_hh_speedup_2r", "lammps_hh_2r", "lammps_hh_1r")):
            figure(f, key, series(w, a), series(w, b))
    for t in ("1t", "2t"):
        if "dry" in samples and "wet" in samples:
            figure(out["wet"], f"dry_over_wet_{t}", series("dry", f"wetgran_{t}"), series("wet", f"wetgran_{t}"))
        if "wet" in samples and "large" in samples:
            figure(out["large"], f"large_over_wet_{t}", series("large", f"wetgran_{t}"), series("wet", f"wetgran_{t}"))
    return out


def thread_balance(raw, workload):
    """For each 2-thread wetgran run of `workload`, the slowest thread's time in its share of the
    pair loop over the fastest's (wetgran_workload's `thread_pairs_us`; 1.0: equal halves). Runs
    without the per-thread times (older builds) are left out."""
    ratios = []
    for r in raw:
        times = r.get("thread_pairs_us") or []
        if r.get("run") == f"wetgran_{workload}_2t" and len(times) >= 2 and min(times) > 0:
            ratios.append(max(times) / min(times))
    return ratios


def print_quiet_figures(results, workloads, stolen, limit):
    one = [x for g in stolen.values() for k, v in g.items() if k.endswith(("_1t", "_1r")) for x in v]
    two = [x for g in stolen.values() for k, v in g.items() if k.endswith(("_2t", "_2r")) for x in v]
    print(f"\nCPUs taken by the hypervisor during a run (steal), median (max): 1 thread or rank "
          f"{statistics.median(one):.2f} ({max(one):.2f}), 2 threads or ranks {statistics.median(two):.2f} ({max(two):.2f})")
    print(f"over the quiet pairs only (both runs compared stole <= {limit} CPUs; pairs in brackets):")
    keys = ("ratio_1t", "ratio_hh_1t", "speedup_2t", "lammps_speedup_2r", "dry_over_wet_1t", "large_over_wet_1t")
    print(f"{'workload':8} " + " ".join(f"{k:>20}" for k in keys))
    for w in workloads:
        q = results[w]["quiet"]
        cells = [f"{q[k]:.2f} ({q[k + '_pairs']})" if q.get(k) is not None
                 else (f"- ({q[k + '_pairs']})" if k in q else "") for k in keys]
        print(f"{w:8} " + " ".join(f"{c:>20}" for c in cells))


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--pairs", type=int, default=3)
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--workloads", default="dry,wet,large")
    ap.add_argument("--lammps-skin", type=float, default=float(os.environ.get("LAMMPS_SKIN", "0.1")))
    ap.add_argument("--build", default=str(ROOT / "build"))
    ap.add_argument("--out", default=str(ROOT / "bench/results.json"))
    ap.add_argument("--quiet-steal", type=float, default=QUIET_STEAL,
                    help="CPUs the hypervisor may take during a run that counts as quiet (default %(default)s)")
    args = ap.parse_args()
    if not args.quiet_steal >= 0.0:
        ap.error(f"--quiet-steal = {args.quiet_steal}: must be >= 0 (CPUs taken by the hypervisor)")
    build = pathlib.Path(args.build)
    workloads = args.workloads.split(",")
    samples = {w: {k: [] for k in ("wetgran_1t", "wetgran_2t")} for w in workloads}
    peer = {k: [] for k in ("lammps_1r", "lammps_2r", "lammps_hh_1r", "lammps_hh_2r")}
    # The CPUs the hypervisor took during each run, in the shape target_figures' `quiet` takes.
    stolen = {**{w: {k: [] for k in s} for w, s in samples.items()}, "peer": {k: [] for k in peer}}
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
            stolen["peer"][k].append(r["stolen_cpus"])
            raw.append({"pair": p, "run": k, **r})
        for w in workloads:
            for t in (1, 2):
                v, r = (wetgran(build, w, t, args.steps) if t == 1
                        else on_two_cpus(build, lambda: wetgran(build, w, t, args.steps)))
                samples[w][f"wetgran_{t}t"].append(v)
                stolen[w][f"wetgran_{t}t"].append(r["stolen_cpus"])
                raw.append({"pair": p, "run": f"wetgran_{w}_{t}t", **r})
        print(f"pair {p + 1}/{args.pairs} done", file=sys.stderr)
    results = {"steps": args.steps, "pairs": args.pairs, "lammps_skin": args.lammps_skin, "raw": raw}
    for w in workloads:
        entry = {k: statistics.median(v) for k, v in samples[w].items()}
        entry.update({k: statistics.median(v) for k, v in peer.items()})
        results[w] = entry
    for w, figures in target_figures(samples, peer).items():
        results[w].update(figures)
    steal_known = all(x is not None for group in stolen.values() for v in group.values() for x in v)
    if steal_known:
        results["quiet_steal"] = args.quiet_steal
        quiet = {g: {k: [x <= args.quiet_steal for x in v] for k, v in group.items()} for g, group in stolen.items()}
        for w, figures in target_figures(samples, peer, quiet).items():
            results[w]["stolen_cpus"] = {k: statistics.median(v) for k, v in {**stolen[w], **stolen["peer"]}.items()}
            results[w]["quiet"] = figures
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
    if steal_known:
        print_quiet_figures(results, workloads, stolen, args.quiet_steal)
    balance = {w: thread_balance(raw, w) for w in workloads}
    if any(balance.values()):
        print("each thread's share of the pair loop on 2 threads, slowest over fastest, median (range): " +
              ", ".join(f"{w} {statistics.median(v):.2f} ({min(v):.2f}-{max(v):.2f})" for w, v in balance.items() if v))
    states = [r["cores_before"]["two_threads"] for r in raw if "cores_before" in r]
    print("the 2 CPUs before the 2-thread runs: " +
          ", ".join(f"{states.count(s)} x {s}" for s in dict.fromkeys(states)))
    transfers = [r["cores_before"]["line_transfer_ns"] for r in raw if "line_transfer_ns" in r.get("cores_before", {})]
    if transfers:
        print(f"a cache line from one CPU to the other, before the 2-thread runs: median {statistics.median(transfers):.0f} ns "
              f"({min(transfers):.0f}-{max(transfers):.0f})")


if __name__ == "__main__":
    main()
