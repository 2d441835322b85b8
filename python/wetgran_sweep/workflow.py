"""`wetgran sweep run`: lay out the sweep directory and hand the jobs to Snakemake.

Snakemake decides what to run from the files: a run whose runs/<id>/summary.json exists (and is
newer than its jobs/<id>.json) is skipped; the others are started or resumed by the job. Failed
jobs are retried (`retries:` in workflow/Snakefile, --retries here); with --keep-going the other
runs go on, and the failures are listed at the end with the tail of their logs.
"""

from __future__ import annotations

import glob
import os
import shutil
import signal
import subprocess
import sys
import time

from .errors import SweepError
from .plan import job_failed, read_summary

PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))
PYTHON_DIR = os.path.dirname(PACKAGE_DIR)


def snakefile() -> str:
    """workflow/Snakefile beside python/ (source tree) or share/wetgran/workflow (install tree)."""
    path = os.path.join(os.path.dirname(PYTHON_DIR), "workflow", "Snakefile")
    if not os.path.exists(path):
        raise SweepError(f"cannot find the sweep workflow {path} (expected beside {PYTHON_DIR})")
    return path


def snakemake_program() -> list[str]:
    exe = shutil.which("snakemake")
    if exe:
        return [exe]
    raise SweepError("snakemake is not installed; install it with `apt-get install -y snakemake` "
                     "(Debian 12: Snakemake 7.21; listed in deps/apt-packages.txt, `make deps`)")


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            cmdline = f.read()
        return b"wetgran_sweep" in cmdline  # a recycled pid belongs to something else
    except OSError:
        return True


def base_command(out: str, exe: str, retries: int, mem_mb: int = 2000, threads: int = 1,
                 restart_refused: bool = False) -> list[str]:
    return snakemake_program() + [
        "--snakefile", snakefile(), "--directory", os.path.abspath(out),
        "--config", "manifest=sweep.json", f"wetgran={exe}", f"python={sys.executable}",
        f"pythonpath={PYTHON_DIR}", f"retries={retries}", f"mem_mb={mem_mb}",
        f"threads={threads}", f"restart_refused={int(restart_refused)}",
    ]


def clear_stale_lock(out: str, exe: str):
    """Snakemake leaves its lock behind when it is killed (SIGKILL, a lost login session). The
    lock is stale when the `sweep run` that took it (pid in .sweep-run.pid) is gone."""
    locks = glob.glob(os.path.join(out, ".snakemake", "locks", "*"))
    if not locks:
        return
    pid = None
    try:
        with open(os.path.join(out, ".sweep-run.pid"), encoding="utf-8") as f:
            pid = int(f.read().strip())
    except (OSError, ValueError):
        pass
    if pid is not None and pid != os.getpid() and _alive(pid):
        raise SweepError(f"another `wetgran sweep run` (pid {pid}) is working in {out}; wait for it or stop it "
                         f"(kill -INT {pid})")
    print(f"wetgran sweep: removing the stale Snakemake lock of an earlier, killed sweep run"
          f"{f' (pid {pid})' if pid else ''}", file=sys.stderr)
    subprocess.run(base_command(out, exe, 0) + ["--unlock", "--quiet"], check=False,
                   stdout=subprocess.DEVNULL)


def cluster_arguments(cluster: str | None, account: str | None, partition: str | None,
                      jobs: int) -> list[str]:
    if not cluster:
        return ["--cores", str(jobs)]
    args = ["--jobs", str(jobs), "--latency-wait", "60"]
    if cluster == "slurm":
        args.append("--slurm")
        res = []
        if account:
            res.append(f"slurm_account={account!r}")  # quoted: Snakemake evals resource values
        if partition:
            res.append(f"slurm_partition={partition!r}")
        if res:
            args += ["--default-resources"] + res
    else:
        if account or partition:
            raise SweepError("--account/--partition go with --cluster slurm; put them in your own "
                             "--cluster command instead")
        args += ["--cluster", cluster]
    return args


def failure_report(out: str, manifest: dict) -> tuple[list[str], list[str]]:
    failed, missing = [], []
    for r in manifest["runs"]:
        if read_summary(os.path.join(out, "runs", r["id"], "summary.json")) is not None:
            continue
        status = read_summary(os.path.join(out, "logs", r["id"] + ".status.json"))
        (failed if status and job_failed(status.get("exit")) else missing).append(r["id"])
    for pid, p in manifest["packings"].items():
        status = read_summary(os.path.join(out, "logs", f"packing-{pid}.status.json"))
        if not os.path.exists(os.path.join(out, p["file"])) and status and job_failed(status.get("exit")):
            failed.append("packing-" + pid)
    return failed, missing


def tail(path: str, n: int = 6) -> str:
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            lines = [l.rstrip("\n").split("\r")[-1] for l in f.readlines()]
    except OSError:
        return "    (no log)"
    return "\n".join("    " + l for l in lines[-n:])


def _wait_for_group(pgid: int, timeout: float = 120.0):
    """Snakemake may exit before its jobs do (it gives up on a job whose shell was signalled):
    wait until the jobs' wetgran have written their checkpoints and status, so that the report
    below is right and a `sweep run` started next does not meet them still running."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return
        except PermissionError:
            return
        time.sleep(0.1)


def run_sweep(out: str, manifest: dict, exe: str, jobs: int, cluster: str | None, account: str | None,
              partition: str | None, retries: int, keep_going: bool, dry_run: bool, extra: list[str],
              mem_mb: int = 2000, threads: int = 1, restart_refused: bool = False) -> int:
    if retries < 0 or jobs < 1 or mem_mb < 1 or threads < 1:
        raise SweepError("--retries must be >= 0; -j, --threads and --mem-mb >= 1")
    clear_stale_lock(out, exe)
    cmd = base_command(out, exe, retries, mem_mb, threads, restart_refused) + ["--rerun-incomplete", "--rerun-triggers", "mtime"]
    cmd += cluster_arguments(cluster, account, partition, jobs)
    if keep_going:
        cmd.append("--keep-going")
    if dry_run:
        cmd += ["--dry-run", "--quiet"]
    cmd += extra
    print("wetgran sweep: " + " ".join(cmd), file=sys.stderr, flush=True)
    pid_file = os.path.join(out, ".sweep-run.pid")
    if not dry_run:
        with open(pid_file, "w", encoding="utf-8") as f:
            f.write(f"{os.getpid()}\n")
    # Snakemake and its local jobs get a process group of their own (in the same session, so the
    # same autogroup), and a signal to `sweep run` goes to all of them: Snakemake alone would only
    # stop scheduling and wait for the running jobs, for hours; each job's wetgran instead writes
    # its checkpoint and stops (exit 130). wetgran checkpoints on SIGTERM and SIGINT, not SIGHUP
    # (a closed terminal), which is passed on as SIGTERM. The handlers are in place before
    # Snakemake starts, so that no signal finds it running alone.
    group: list[int] = []
    caught: list[int] = []

    def forward(signum, _frame):
        caught.append(signum)
        if group:
            try:
                os.killpg(group[0], signal.SIGTERM if signum == signal.SIGHUP else signum)
            except ProcessLookupError:
                pass

    old = {s: signal.signal(s, forward) for s in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP)}
    try:
        child = subprocess.Popen(cmd, process_group=0)
        group.append(child.pid)
        if caught:
            forward(caught[0], None)
        code = child.wait()
        _wait_for_group(child.pid)
    finally:
        for s, h in old.items():
            signal.signal(s, h)
    if dry_run:
        return code
    failed, missing = failure_report(out, manifest)
    done = len(manifest["runs"]) - len([f for f in failed if not f.startswith("packing-")]) - len(missing)
    print(f"\nwetgran sweep: {done} of {len(manifest['runs'])} runs finished in {out}", file=sys.stderr)
    for f in failed:
        print(f"  FAILED {f}: {out}/logs/{f}.log\n{tail(os.path.join(out, 'logs', f + '.log'))}", file=sys.stderr)
    if missing:
        print(f"  not finished (not started, or stopped): {', '.join(missing)}", file=sys.stderr)
    if failed or missing:
        print("  run `wetgran sweep run` again to resume them; `wetgran sweep plan` shows their state",
              file=sys.stderr)
        return code or 1
    if code == 0:
        try:
            os.remove(pid_file)
        except OSError:
            pass
    return code
