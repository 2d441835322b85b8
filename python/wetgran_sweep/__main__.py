"""Command line of the sweep tools; `wetgran sweep ...` and `wetgran analyze ...` exec this module
(src/wetgran/app/sweep_command.cpp) with PYTHONPATH and WETGRAN_EXE set."""

from __future__ import annotations

import argparse
import json
import os
import sys

from .errors import SweepError

EPILOG_SWEEP = "Sweep file format, outputs and the SLURM command lines: docs/sweeps.md."


def _load(path: str):
    from .schema import load_schema
    from .spec import load_sweep
    schema, _ = load_schema()
    return load_sweep(path, schema)


def _out(args, sweep) -> str:
    return args.out or os.path.join("runs", sweep.name)


def cmd_plan(args) -> int:
    from .manifest import write_sweep_dir
    from .plan import choose_speed, format_plan, packing_rows, plan_rows
    sweep = _load(args.sweep)
    out = _out(args, sweep)
    speed, source = choose_speed(sweep, out, args.speed)
    if args.write:
        write_sweep_dir(sweep, out, speed)
    if args.json:
        rows = plan_rows(sweep, out, speed)
        for r in rows:
            r["axes"] = {k: (str(v) if isinstance(v, float) and v == float("inf") else v) for k, v in r["axes"].items()}
        print(json.dumps({"name": sweep.name, "out": os.path.abspath(out), "speed": speed, "speed_source": source,
                          "runs": rows, "packings": packing_rows(sweep, out, speed),
                          "core_hours": sum(r["core_hours"] for r in rows)}, indent=1))
    else:
        print(format_plan(sweep, out, speed, source))
    return 0


def cmd_run(args, extra: list[str]) -> int:
    from .manifest import write_sweep_dir
    from .plan import choose_speed
    from .schema import wetgran_executable
    from .workflow import run_sweep
    sweep = _load(args.sweep)
    out = _out(args, sweep)
    speed, _ = choose_speed(sweep, out, args.speed)
    manifest = write_sweep_dir(sweep, out, speed, args.max_runtime)
    return run_sweep(out, manifest, wetgran_executable(), args.jobs, args.cluster, args.account,
                     args.partition, args.retries, not args.stop_on_failure, args.dry_run, extra,
                     mem_mb=args.mem_mb, threads=args.threads, restart_refused=args.restart_refused)


def cmd_analyze(args) -> int:
    from .analyze import analyze
    return analyze(args.sweep_dir, out=args.out, delta_max=args.delta_max, figures=not args.no_figures,
                   fit_I_max=args.fit_I_max)


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="wetgran", description="wetgran sweeps: plan, run (Snakemake), analyze.")
    sub = p.add_subparsers(dest="command", required=True)

    sweep = sub.add_parser("sweep", help="plan or run a parameter sweep", epilog=EPILOG_SWEEP)
    ssub = sweep.add_subparsers(dest="action", required=True)
    plan = ssub.add_parser("plan", help="list the runs of a sweep with their state and estimated cost",
                           description="List the runs of SWEEP.toml (id, parameters, state) with the estimated "
                                       "cost in core-hours: N strain / (I dt) / speed, with speed (particle-steps/s) "
                                       "measured on the sweep's finished runs when there are any.",
                           epilog=EPILOG_SWEEP)
    plan.add_argument("sweep", metavar="SWEEP.toml")
    plan.add_argument("--out", metavar="DIR", help="sweep directory (default: runs/<name>, as .gitignore expects)")
    plan.add_argument("--speed", type=float, metavar="PS", help="particle-steps per second per core for the estimate")
    plan.add_argument("--json", action="store_true", help="print the plan as JSON")
    plan.add_argument("--write", action="store_true",
                      help="also write the sweep directory (sweep.json, jobs/) without running anything")

    run = ssub.add_parser("run", help="run (or continue) a sweep through Snakemake",
                          description="Run every run of SWEEP.toml that has no summary.json yet through Snakemake: "
                                      "jobs resume from their checkpoint, failed jobs are retried, the others go on, "
                                      "failures are listed at the end. Arguments after -- go to snakemake.",
                          epilog=EPILOG_SWEEP)
    run.add_argument("sweep", metavar="SWEEP.toml")
    run.add_argument("--out", metavar="DIR", help="sweep directory (default: runs/<name>, as .gitignore expects)")
    run.add_argument("-j", "--jobs", type=int, default=1, metavar="N",
                     help="runs at a time: local cores, or batch jobs in flight with --cluster (default 1)")
    run.add_argument("--cluster", metavar="slurm|CMD",
                     help="'slurm': Snakemake's SLURM executor (--slurm); any other text: a submit command "
                          "for Snakemake's --cluster, e.g. \"sbatch -p short -t {resources.runtime} -c 1\"")
    run.add_argument("--account", help="SLURM account (with --cluster slurm)")
    run.add_argument("--partition", help="SLURM partition (with --cluster slurm)")
    run.add_argument("--retries", type=int, default=1, help="retries of a failed job; each resumes (default 1)")
    run.add_argument("--max-runtime", type=float, metavar="MIN",
                     help="cap of a job's time limit, minutes (a longer run resumes on the retry)")
    run.add_argument("--threads", type=int, default=1, metavar="T",
                     help="threads per run (OMP_NUM_THREADS; -j counts cores, so -j 8 --threads 4 runs 2 at once "
                          "locally; default 1)")
    run.add_argument("--mem-mb", type=int, default=2000, metavar="MB",
                     help="memory of a batch job, MiB (default 2000; N = 4000 needs ~100)")
    run.add_argument("--speed", type=float, metavar="PS", help="particle-steps/s for the time limits")
    run.add_argument("--restart-refused", action="store_true",
                     help="start a run afresh when wetgran refuses to resume its checkpoint (exit 1, e.g. one "
                          "written by an older wetgran); by default the run fails and keeps its checkpoint")
    run.add_argument("--stop-on-failure", action="store_true", help="stop at the first failure (no --keep-going)")
    run.add_argument("-n", "--dry-run", action="store_true", help="show what Snakemake would run")

    an = sub.add_parser("analyze", help="analyse a sweep directory: results, fits, figures, report",
                        description="Collect the runs of SWEEP_DIR into results.csv, fit the constitutive laws "
                                    "(docs/analysis.md), draw the figures and write report.md.")
    an.add_argument("sweep_dir", metavar="SWEEP_DIR")
    an.add_argument("--out", metavar="DIR", help="output directory (default SWEEP_DIR/analysis)")
    an.add_argument("--delta-max", type=float, help="localization bound on mean Delta (default: the sweep "
                                                     "file's [analysis] delta_max, else 0.2)")
    an.add_argument("--fit-I-max", type=float, metavar="I", help="fit the constitutive laws over the points with "
                                                                 "I <= this only (default: every point)")
    an.add_argument("--no-figures", action="store_true", help="tables and report only")

    job = sub.add_parser("job", help=argparse.SUPPRESS)
    job.add_argument("id")
    pk = sub.add_parser("packing", help=argparse.SUPPRESS)
    pk.add_argument("id")
    return p


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    extra: list[str] = []
    if "--" in argv:
        i = argv.index("--")
        argv, extra = argv[:i], argv[i + 1:]
    args = parser().parse_args(argv)
    try:
        if args.command == "sweep" and args.action == "plan":
            return cmd_plan(args)
        if args.command == "sweep" and args.action == "run":
            return cmd_run(args, extra)
        if extra:
            raise SweepError("arguments after -- go with `sweep run` only")
        if args.command == "analyze":
            return cmd_analyze(args)
        if args.command == "job":
            from .job import run_job
            return run_job(args.id)
        if args.command == "packing":
            from .job import packing_job
            return packing_job(args.id)
    except SweepError as e:
        print(f"wetgran: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    return 2


if __name__ == "__main__":
    sys.exit(main())
