"""`wetgran sweep plan`: the runs of a sweep, their state and their estimated cost.

Cost model (one core per run; wetgran's pair loop runs on one thread):
    steps       = shear.strain / (I dt)        (gammadot = I in the reduced units of MODEL.md 1)
    core-hours  = N steps / speed / 3600
with dt the time step wetgran will use (time_step.dt, or the contact duration at the typical force
a^2 P (1 + 1/P*) over time_step.safety: src/wetgran/integrate/time_step.hpp, re-derived below) and
speed in particle-steps per second: the median over the sweep's finished runs (summary.json) when
there are any, else [cost] speed of the sweep file, else DEFAULT_SPEED. A shared packing costs
roughly PACKING_STEP_FACTOR times the steps of the bare compression from packing.initial_phi to
Phi ~ 0.64 at packing.compression_rate (relaxation near jamming takes the rest); it is small
next to the shear of a run.
"""

from __future__ import annotations

import json
import math
import os
import statistics
from dataclasses import dataclass

from .spec import Run, Sweep, format_value

# Measured on the development machine: the N = 4000 validation runs (P* = 1 and dry, I = 0.1, all
# observers on, one core) ran at 3.5e6-5e6 particle-steps/s; rounded down for the busier wet
# systems at P* < 1 and for a shared machine.
DEFAULT_SPEED = 3.0e6
PACKING_STEP_FACTOR = 3.0
RCP = 0.64


def contact_duration(kappa: float, nu: float, force: float) -> float:
    """pi sqrt(m_r / K_N) at the deflection where F_N^e = force (MODEL.md 3.1, a = m = 1):
    Etilde = kappa^(3/2), delta = (3 F / Etilde)^(2/3), K_N = (Etilde / 2) delta^(1/2), m_r = 1/2."""
    del nu  # K_N does not depend on nu; kept to mirror HertzMindlin::from_material
    etilde = kappa ** 1.5
    delta = (3.0 * force / etilde) ** (2.0 / 3.0)
    k_n = etilde / 2.0 * math.sqrt(delta)
    return math.pi * math.sqrt(0.5 / k_n)


def time_step(params: dict) -> float:
    if params["time_step.dt"] > 0:
        return float(params["time_step.dt"])
    pstar = params["capillary.Pstar"]
    f0 = 0.0 if math.isinf(pstar) else 1.0 / pstar
    return contact_duration(params["material.kappa"], params["material.nu"], 1.0 + f0) / params["time_step.safety"]


def shear_steps(params: dict) -> float:
    return params["shear.strain"] / (params["shear.I"] * time_step(params))


def packing_steps(params: dict) -> float:
    dt = contact_duration(params["material.kappa"], params["material.nu"], 1.0) / params["time_step.safety"]
    t = math.log(RCP / params["packing.initial_phi"]) / (3.0 * params["packing.compression_rate"])
    return PACKING_STEP_FACTOR * t / dt


@dataclass
class RunState:
    status: str           # "done" | "partial" | "started" | "new" | "failed(exit N)" | "changed"
    strain_done: float    # strain reached (last time-series row), 0 for new runs
    summary: dict | None


def run_dir(out: str, run: Run) -> str:
    return os.path.join(out, "runs", run.id)


def read_summary(path: str) -> dict | None:
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, json.JSONDecodeError):
        return None


def source_runs_again(run_dir: str) -> bool:
    """A start state's source finished without its checkpoint (a kept sweep directory): its job
    must run the source again (job.py), at the cost of the whole run."""
    return os.path.exists(os.path.join(run_dir, "summary.json")) and \
        not os.path.exists(os.path.join(run_dir, "checkpoint.bin"))


def last_strain(timeseries: str) -> float:
    """The strain of the last complete row of timeseries.csv (0 when absent or empty)."""
    try:
        with open(timeseries, "rb") as f:
            f.seek(0, os.SEEK_END)
            size = f.tell()
            f.seek(max(0, size - 65536))
            lines = f.read().decode("utf-8", "replace").splitlines()
    except OSError:
        return 0.0
    for line in reversed(lines):
        head = line.split(",", 1)[0]
        try:
            return float(head)
        except ValueError:
            continue
    return 0.0


def job_failed(code: int | None) -> bool:
    """Whether a job's last exit code (job.py's EXIT_MEANING) is a failure: not a success, not a
    stop by a signal with a checkpoint written (130: a session's end, a batch time limit), which
    the next attempt resumes."""
    return code not in (None, 0, 130)


def last_exit(out: str, run_id: str) -> int | None:
    """Exit code of the last job attempt (logs/<id>.status.json, written by `job`), if any."""
    s = read_summary(os.path.join(out, "logs", run_id + ".status.json"))
    return s.get("exit") if isinstance(s, dict) else None


def run_state(out: str, run: Run) -> RunState:
    from .manifest import config_mismatch
    d = run_dir(out, run)
    summary = read_summary(os.path.join(d, "summary.json"))
    started = summary is not None or os.path.exists(os.path.join(d, "checkpoint.bin"))
    if started and config_mismatch(d, run.explicit) is not None:
        # `sweep run` will start it afresh (its parameters changed in the sweep file or base)
        return RunState("changed", 0.0, None)
    if summary is not None:
        return RunState("done", run.params["shear.strain"], summary)
    code = last_exit(out, run.id)
    failed = f"failed(exit {code})" if job_failed(code) else None
    if os.path.exists(os.path.join(d, "checkpoint.bin")):
        return RunState(failed or "partial", last_strain(os.path.join(d, "timeseries.csv")), None)
    if os.path.isdir(d) and os.listdir(d):
        return RunState(failed or "started", 0.0, None)
    return RunState(failed or "new", 0.0, None)


def measured_speed(out: str, runs: list[Run]) -> tuple[float | None, int]:
    speeds = []
    for r in runs:
        s = read_summary(os.path.join(run_dir(out, r), "summary.json"))
        if s and isinstance(s.get("particle_steps_per_second"), (int, float)) and s["particle_steps_per_second"] > 0:
            speeds.append(float(s["particle_steps_per_second"]))
    return (statistics.median(speeds) if speeds else None), len(speeds)


def choose_speed(sweep: Sweep, out: str, override: float | None) -> tuple[float, str]:
    if override:
        return override, "given with --speed"
    measured, n = measured_speed(out, sweep.runs)
    if measured:
        return measured, f"median of {n} finished run(s) of this sweep (summary.json)"
    if "speed" in sweep.cost:
        return sweep.cost["speed"], "[cost] speed of the sweep file (no finished runs yet)"
    return DEFAULT_SPEED, ("default (no finished runs yet): the N = 4000 validation runs on one core of "
                           "the development machine, rounded down; pass --speed to change")


def plan_rows(sweep: Sweep, out: str, speed: float) -> list[dict]:
    rows = []
    for r in sweep.runs:
        p = r.params
        dt = time_step(p)
        steps = shear_steps(p)
        core_h = p["system.N"] * steps / speed / 3600.0
        state = run_state(out, r)
        if state.status == "done":
            remaining = 0.0
            actual = state.summary.get("wall_seconds")
            actual = actual / 3600.0 if isinstance(actual, (int, float)) else None
        else:
            frac = max(0.0, 1.0 - state.strain_done / p["shear.strain"])
            remaining = core_h * frac
            actual = None
        rows.append({"id": r.id, "groups": r.groups, "status": state.status, "strain_done": state.strain_done,
                     "N": p["system.N"], "axes": {k: p[k] for k in sweep.axis_keys if k in p},
                     "seed": r.seed, "strain": p["shear.strain"], "dt": dt, "steps": steps,
                     "core_hours": core_h, "remaining_core_hours": remaining, "actual_hours": actual,
                     "packing": r.packing})
    return rows


def packing_rows(sweep: Sweep, out: str, speed: float) -> list[dict]:
    rows = []
    for pid, info in sweep.packings.items():
        exists = os.path.exists(os.path.join(out, "packings", pid + ".bin"))
        row = {"id": pid, "status": "done" if exists else "new", "from_run": info.get("from_run")}
        if row["from_run"]:
            # Free from the source's last checkpoint; a finished source without one (a kept sweep
            # directory) is run again for it.
            source = sweep.run(row["from_run"])
            p = source.params
            d = run_dir(out, source)
            again = not exists and source_runs_again(d)
            steps = shear_steps(p) if again else 0.0
            row["source_again"] = again
        else:
            p = sweep.run(info["run"]).params
            steps = packing_steps(p)
        row.update({"N": p["system.N"], "seed": p["system.seed"], "steps": steps,
                    "core_hours": p["system.N"] * steps / speed / 3600.0})
        rows.append(row)
    return rows


def runtime_minutes(core_hours: float, cap_minutes: float | None = None) -> int:
    """A batch time limit for a job: 1.5 x the estimate + 30 min (speeds differ between machines);
    runs longer than the cap resume from their checkpoint on the retry."""
    minutes = int(math.ceil(core_hours * 60 * 1.5 + 30))
    if cap_minutes:
        minutes = min(minutes, int(cap_minutes))
    return minutes


def format_plan(sweep: Sweep, out: str, speed: float, speed_source: str) -> str:
    rows = plan_rows(sweep, out, speed)
    packs = packing_rows(sweep, out, speed)
    lines = []
    groups = {}
    for r in sweep.runs:
        for g in r.groups:
            groups[g] = groups.get(g, 0) + 1
    lines.append(f"sweep {sweep.name}: {len(rows)} runs ("
                 + ", ".join(f"{g} {n}" for g, n in groups.items()) + f"), {len(packs)} packing(s)")
    lines.append(f"sweep file {sweep.path}; base config {sweep.base_path}")
    lines.append(f"output directory {os.path.abspath(out)}")
    lines.append(f"speed {speed:.3g} particle-steps/s per core: {speed_source}")
    lines.append("cost = N * strain / (I dt) / speed, one core per run")
    lines.append("")
    axis_cols = [k.split(".")[1] for k in sweep.axis_keys]
    header = ["id", "status"] + axis_cols + ["seed", "N", "strain", "dt", "steps", "core-h", "groups"]
    table = []
    for row in rows:
        status = row["status"]
        if row["strain_done"] and status != "done":
            status += f"@{row['strain_done']:.3g}"
        table.append([row["id"], status] + [format_value(row["axes"].get(k, "")) for k in sweep.axis_keys]
                     + [str(row["seed"]), str(row["N"]), format_value(row["strain"]), f"{row['dt']:.4g}",
                        f"{row['steps']:.3g}", f"{row['core_hours']:.3g}", "+".join(row["groups"])])
    widths = [max(len(h), *(len(t[i]) for t in table)) for i, h in enumerate(header)]
    lines.append("  ".join(h.ljust(w) for h, w in zip(header, widths)).rstrip())
    for t in table:
        lines.append("  ".join(c.ljust(w) for c, w in zip(t, widths)).rstrip())
    lines.append("")
    for p in packs:
        if p["from_run"]:
            if p["status"] == "done":
                how = f"made from {p['from_run']}"
            elif p["source_again"]:
                how = f"{p['from_run']} run again (its checkpoint was dropped), ~{p['core_hours']:.3g} core-h"
            else:
                how = f"from the last checkpoint of {p['from_run']}"
            lines.append(f"packing {p['id']} ({p['status']}): start state, {how}")
        else:
            lines.append(f"packing {p['id']} ({p['status']}): N = {p['N']}, seed = {p['seed']}, "
                         f"~{p['steps']:.3g} steps, ~{p['core_hours']:.3f} core-h (rough)")
    total = sum(r["core_hours"] for r in rows) + sum(p["core_hours"] for p in packs)
    remaining = sum(r["remaining_core_hours"] for r in rows) + sum(
        p["core_hours"] for p in packs if p["status"] != "done")
    longest = max(rows, key=lambda r: r["core_hours"])
    counts = {}
    for r in rows:
        counts[r["status"]] = counts.get(r["status"], 0) + 1
    lines.append("")
    lines.append("runs: " + ", ".join(f"{n} {s}" for s, n in counts.items()))
    lines.append(f"estimated cost: {total:.1f} core-hours in total, {remaining:.1f} core-hours remaining; "
                 f"longest run {longest['id']}: {longest['core_hours']:.2f} h")
    return "\n".join(lines)
