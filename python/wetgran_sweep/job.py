"""The two kinds of Snakemake job, run in the sweep directory (the Snakefile's workdir).

`job RUN_ID`: a finished run (summary.json, same parameters) is left alone; a run directory with a
checkpoint of the same parameters is resumed (`wetgran run --resume`, bitwise identical to an
uninterrupted run); anything else starts afresh (`wetgran run base.toml --set ... --force`).
`packing PID`: makes a shared packing with a throw-away run stopped after its first step, or a
start packing (a variant's start_from) from the source run's last checkpoint with `wetgran packing
--from`. A kept sweep directory has dropped the checkpoints of finished runs: the source is then run
again from its job in packings/.scratch-PID (resumable), and its summary compared with the kept one.

wetgran runs as a child; SIGTERM/SIGINT/SIGHUP are passed on to it, so a batch system's time limit
or a Ctrl-C makes it write a checkpoint (exit 130) that the retry resumes. Each attempt's exit code
goes to logs/<id>.status.json for `sweep run`'s failure report and `sweep plan`.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time

from .manifest import config_mismatch, params_from_json
from .plan import read_summary
from .schema import wetgran_executable

EXIT_MEANING = {0: "done", 1: "bad input", 3: "numerical blow-up (see the log)",
                130: "interrupted: checkpoint written"}


def _run_forwarding(cmd: list[str]) -> int:
    print("+ " + " ".join(cmd), flush=True)
    child = subprocess.Popen(cmd)
    forwarded = []

    def forward(signum, _frame):
        forwarded.append(signum)
        try:  # wetgran checkpoints on SIGTERM and SIGINT; a hang-up is a SIGTERM to it
            child.send_signal(signal.SIGTERM if signum == signal.SIGHUP else signum)
        except ProcessLookupError:
            pass

    old = {s: signal.signal(s, forward) for s in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP)}
    try:
        while True:
            try:
                code = child.wait()
                break
            except InterruptedError:
                continue
    finally:
        for s, h in old.items():
            signal.signal(s, h)
    return code


def _meaning(code: int) -> str:
    if code < 0:
        return f"killed by signal {-code}"
    return EXIT_MEANING.get(code, "error")


def _record(run_id: str, code: int, started: float):
    os.makedirs("logs", exist_ok=True)
    path = os.path.join("logs", run_id + ".status.json")
    attempts = 0
    try:
        with open(path, encoding="utf-8") as f:
            attempts = json.load(f).get("attempts", 0)
    except (OSError, json.JSONDecodeError):
        pass
    with open(path, "w", encoding="utf-8") as f:
        json.dump({"exit": code, "meaning": _meaning(code), "attempts": attempts + 1,
                   "seconds": round(time.time() - started, 3),
                   "finished": time.strftime("%Y-%m-%dT%H:%M:%S")}, f)
        f.write("\n")


def _load_job(name: str) -> dict:
    with open(os.path.join("jobs", name + ".json"), encoding="utf-8") as f:
        return json.load(f)


def run_job(run_id: str) -> int:
    started = time.time()
    job = _load_job(run_id)
    params = params_from_json(job["explicit"])
    exe = wetgran_executable()
    d = os.path.join("runs", run_id)
    print(f"=== wetgran sweep job {run_id}, {time.strftime('%Y-%m-%d %H:%M:%S')}, host {os.uname().nodename}",
          flush=True)
    if os.path.exists(os.path.join(d, "summary.json")):
        why = config_mismatch(d, params)
        if why is None:
            print(f"{d}: finished already (summary.json); nothing to do", flush=True)
            return 0
        print(f"{d}: finished with other parameters ({why}); starting again", flush=True)
    if os.path.exists(os.path.join(d, "checkpoint.bin")):
        why = config_mismatch(d, params)
        if why is None:
            code = _run_forwarding([exe, "run", "--resume", d])
            if code != 1 or os.environ.get("WETGRAN_SWEEP_RESTART_REFUSED", "0") != "1":
                _record(run_id, code, started)
                return code
            print(f"{d}: wetgran refused to resume (exit 1); starting again (--restart-refused)", flush=True)
        else:
            print(f"{d}: checkpoint of other parameters ({why}); starting again", flush=True)
    code = _run_forwarding(_start_command(exe, job["base"], job["set"], d))
    _record(run_id, code, started)
    return code


def _start_command(exe: str, base: str, set_args: list[str], out: str) -> list[str]:
    cmd = [exe, "run", base]
    for s in set_args:
        cmd += ["--set", s]
    return cmd + ["--out", out, "--force"]


# Delta among them: a source homogeneous when kept may localize when done again on another build.
COMPARED = ("mu", "phi", "Delta")


def _compare_summaries(kept_dir: str, again_dir: str):
    """How the source run done again compares with the kept one: bitwise the same with the same
    build; another build (or -march) differs in the last bits, which grow into another trajectory
    of the same flow."""
    def means(d):
        s = read_summary(os.path.join(d, "summary.json")) or {}
        return {k: s[k]["mean"] for k in COMPARED if isinstance(s.get(k), dict)}
    kept, again = means(kept_dir), means(again_dir)
    for k in COMPARED:
        if k in kept and k in again:
            same = "identical" if kept[k] == again[k] else f"differs by {again[k] - kept[k]:+.3g}"
            print(f"{k}: {again[k]:.6g} done again, {kept[k]:.6g} kept ({same})", flush=True)


def _packing_from(exe: str, state: str, file: str) -> int:
    """`wetgran packing --from state`, refused (exit 1, nothing written) when the checkpoint is not
    the run's last state (steps of summary.json): a checkpoint of an earlier attempt, kept or
    copied beside a summary written later."""
    cmd = [exe, "packing", "--from", state, "--out", file, "--force"]
    print("+ " + " ".join(cmd), flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True)
    sys.stdout.write(p.stdout)
    sys.stderr.write(p.stderr)
    sys.stdout.flush()
    m = re.search(r"shear step (\d+)", p.stdout)
    want = (read_summary(os.path.join(state, "summary.json")) or {}).get("steps")
    if p.returncode == 0 and m and isinstance(want, int) and int(m.group(1)) != want:
        print(f"{state}/checkpoint.bin is at shear step {m.group(1)}, the run ended at step {want}: "
              "not its last state", file=sys.stderr, flush=True)
        os.remove(file)
        return 1
    return p.returncode


def _source_state(pid: str, job: dict, exe: str, trust_checkpoint: bool = True) -> tuple[int, str]:
    """(exit code, directory whose checkpoint.bin is the source's last state)."""
    source = os.path.join("runs", job["from_run"])
    explicit = params_from_json(job["source"]["explicit"])
    if not os.path.exists(os.path.join(source, "summary.json")):
        print(f"{source} has not finished (no summary.json): nothing to start from", file=sys.stderr, flush=True)
        return 1, source
    why = config_mismatch(source, explicit)
    if why is not None:
        print(f"{source} holds a run of other parameters ({why}); run the sweep so that it is redone",
              file=sys.stderr, flush=True)
        return 1, source
    if trust_checkpoint and os.path.exists(os.path.join(source, "checkpoint.bin")):
        return 0, source
    scratch = os.path.join("packings", f".scratch-{pid}")
    why = ("its checkpoint.bin is not its last state" if trust_checkpoint is False else
           "has no checkpoint.bin (a kept sweep directory drops those of finished runs)")
    print(f"{source} {why}: running it again in {scratch} for its last state", flush=True)
    if os.path.exists(os.path.join(scratch, "summary.json")) and config_mismatch(scratch, explicit) is None:
        code = 0
    else:
        code = 1
        if os.path.exists(os.path.join(scratch, "checkpoint.bin")) and config_mismatch(scratch, explicit) is None:
            code = _run_forwarding([exe, "run", "--resume", scratch])
            if code == 1:  # refused (another engine revision): the scratch run is disposable
                print(f"{scratch}: resume refused; starting it again", flush=True)
        if code == 1:
            code = _run_forwarding(_start_command(exe, job["base"], job["source"]["set"], scratch))
    if code == 0:
        _compare_summaries(source, scratch)
    return code, scratch


def _start_packing_job(pid: str, job: dict, started: float) -> int:
    exe = wetgran_executable()
    code, state = _source_state(pid, job, exe)
    if code == 0:
        code = _packing_from(exe, state, job["file"])
        if code == 1 and not state.startswith("packings"):  # a stale checkpoint: run the source again
            code, state = _source_state(pid, job, exe, trust_checkpoint=False)
            if code == 0:
                code = _packing_from(exe, state, job["file"])
    if code == 0 and state.startswith("packings"):
        shutil.rmtree(state, ignore_errors=True)
    _record("packing-" + pid, code, started)
    return code


def packing_job(pid: str) -> int:
    started = time.time()
    job = _load_job("packing-" + pid)
    if os.path.exists(job["file"]):
        print(f"{job['file']} exists; nothing to do", flush=True)
        return 0
    if "from_run" in job:
        return _start_packing_job(pid, job, started)
    exe = wetgran_executable()
    scratch = os.path.join("packings", f".scratch-{pid}")
    cmd = [exe, "run", job["base"]]
    for s in job["set"]:
        cmd += ["--set", s]
    # The packing is written to packing.file before shear starts; stop right after the first step.
    cmd += ["--set", f"packing.file={json.dumps(job['file'])}", "--stop-at", "1e-300", "--out", scratch, "--force"]
    code = _run_forwarding(cmd)
    shutil.rmtree(scratch, ignore_errors=True)
    if code == 0 and not os.path.exists(job["file"]):
        print(f"wetgran exited 0 but wrote no {job['file']}", file=sys.stderr)
        code = 1
    _record("packing-" + pid, code, started)
    return code
