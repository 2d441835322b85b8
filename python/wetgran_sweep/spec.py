"""Sweep files: load, validate, expand into runs (docs/sweeps.md describes the format).

A sweep file names a base config and the values to vary:

    [sweep]    base = "../examples/wet_standard.toml", replicas = 3, name, seeds, digits
    [set]      "section.key" = value          fixed overrides of every run
    [grid]     "section.key" = list | range   the Cartesian product (first key outermost)
    [variants.NAME]  at = {...}, "section.key" = list | range, replicas = 1, start_from = {...}
    [packings] shared = true
    [analysis] delta_max = 0.2, quasistatic_I = 0.01, acceptance = 0.05
    [cost]     speed = 2e6

Runs with the same effective parameters are one run (a variant point that coincides with a grid
point is the grid run, listed in both groups). A run's id is built from its grid values (always)
and the other values that differ from the base (for example `Pstar1_I0.1_lawsoulie_s2`), so it
depends only on the run's parameters, never on the order of the file.

A variant with `start_from = {"section.key" = value, ...}` starts each of its runs from the last
state of the sweep's run at those values (other keys as in [set] and the base) with the same seed,
instead of from a packing: the source's final checkpoint becomes a start packing
(`wetgran packing --from`), and the run's id gets `_from<values>` before its seed.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
import re
import tomllib
from dataclasses import dataclass, field

from .errors import SweepError
from .schema import Schema

TOP_TABLES = ("sweep", "set", "grid", "variants", "packings", "analysis", "cost")
SWEEP_FIELDS = ("name", "base", "replicas", "seeds", "digits")
RANGE_FIELDS = ("from", "to", "factor", "points", "step", "scale", "digits")
ANALYSIS_DEFAULTS = {"delta_max": 0.2, "quasistatic_I": 0.01, "acceptance": 0.05,
                     "yield_locus_Pstar_min": 1.0}
COST_FIELDS = ("speed",)
# Config keys that do not change the packing (isotropic, frictionless, dry compression:
# src/wetgran/engine/packing.cpp reads N, seed, aspect, kappa, nu, zeta, safety, skin and
# packing.*): runs differing only in these share one packing.
PACKING_IRRELEVANT_SECTIONS = ("capillary", "shear", "output", "measure", "barostat")
PACKING_IRRELEVANT_KEYS = ("material.mu", "time_step.dt", "packing.file")
SEED = "system.seed"


@dataclass
class Run:
    id: str
    point: str                 # the id without the replica suffix: runs differing only by seed
    groups: list[str]          # "grid" and/or variant names
    seed: int
    overrides: dict[str, object]  # passed to wetgran run with --set (canonical values)
    params: dict[str, object]     # every config key: defaults <- base <- overrides
    packing: str | None = None    # id of the shared packing, None if the run makes its own
    explicit: dict[str, object] = field(default_factory=dict)  # base config values <- overrides: what the
    # sweep decides (not wetgran's defaults, so that a key added to wetgran later changes no run)
    start_spec: dict[str, object] | None = None  # a variant's start_from table, None: from a packing
    start_from: str | None = None  # id of the run whose last state this run starts from

    def set_arguments(self, packing_file: str | None) -> list[str]:
        args = [f"{k}={toml_value(v)}" for k, v in self.overrides.items()]
        if packing_file:
            args.append(f"packing.file={toml_value(packing_file)}")
        return args


@dataclass
class Sweep:
    name: str
    path: str
    base_path: str
    base_text: str
    base_values: dict[str, object]
    set_values: dict[str, object]
    grid_keys: list[str]
    axis_keys: list[str]          # grid keys, then every other key varied by a variant
    variants: dict[str, dict]
    runs: list[Run]
    packings: dict[str, dict]     # packing id -> {"run": id of a run that uses it, "params": ...}
    shared_packings: bool
    analysis: dict[str, float]
    cost: dict[str, float]
    schema: Schema
    reference: dict[str, object] = field(default_factory=dict)  # defaults <- base <- [set]

    def run(self, run_id: str) -> Run:
        for r in self.runs:
            if r.id == run_id:
                return r
        raise SweepError(f"no run {run_id!r} in sweep {self.name}")


def toml_value(v) -> str:
    """A value as TOML for `wetgran run --set key=VALUE`."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isinf(v):
            return '"inf"'
        return repr(v)
    return json.dumps(str(v))


def format_value(v) -> str:
    """A value for ids and tables: 0.436, 1e-06, inf, soulie, false."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "inf" if math.isinf(v) else format(v, ".12g")
    return str(v)


def same_value(a, b) -> bool:
    if isinstance(a, bool) or isinstance(b, bool):
        return a is b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return float(a) == float(b)
    return a == b


def round_significant(x: float, digits: int) -> float:
    if x == 0 or not math.isfinite(x):
        return x
    return float(f"{x:.{digits}g}")


def _expand_range(spec: dict, where: str, digits: int) -> list:
    unknown = sorted(set(spec) - set(RANGE_FIELDS))
    if unknown:
        raise SweepError(f"{where}: unknown field(s) {', '.join(unknown)} in a range; a range is "
                         "{from, to, factor} (geometric), {from, to, points[, scale = \"log\"|\"linear\"]} "
                         "or {from, to, step} (arithmetic)")
    if "from" not in spec or "to" not in spec:
        raise SweepError(f"{where}: a range needs 'from' and 'to'")
    lo, hi = spec["from"], spec["to"]
    for name, v in (("from", lo), ("to", hi)):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise SweepError(f"{where}: range '{name}' = {v!r} must be a finite number")
    kinds = [k for k in ("factor", "points", "step") if k in spec]
    if len(kinds) != 1:
        raise SweepError(f"{where}: a range needs exactly one of 'factor', 'points', 'step' (got "
                         f"{', '.join(kinds) or 'none'})")
    digits = spec.get("digits", digits)
    if isinstance(digits, bool) or not isinstance(digits, int) or not 1 <= digits <= 17:
        raise SweepError(f"{where}: range 'digits' = {digits!r} must be an integer from 1 to 17")
    kind = kinds[0]
    tol = 1e-9
    if kind == "factor":
        f = spec["factor"]
        if isinstance(f, bool) or not isinstance(f, (int, float)) or not f > 1:
            raise SweepError(f"{where}: range 'factor' = {f!r} must be a number above 1")
        if not 0 < lo <= hi:
            raise SweepError(f"{where}: a geometric range needs 0 < from <= to (got from = {lo}, to = {hi})")
        n = int(math.floor(math.log(hi / lo) / math.log(f) + tol)) + 1
        values = [round_significant(lo * f**k, digits) for k in range(n)]
    elif kind == "points":
        n = spec["points"]
        scale = spec.get("scale", "log")
        if isinstance(n, bool) or not isinstance(n, int) or n < 2:
            raise SweepError(f"{where}: range 'points' = {n!r} must be an integer >= 2")
        if scale not in ("log", "linear"):
            raise SweepError(f"{where}: range 'scale' = {scale!r} must be \"log\" or \"linear\"")
        if not lo < hi:
            raise SweepError(f"{where}: a range needs from < to (got from = {lo}, to = {hi})")
        if scale == "log":
            if lo <= 0:
                raise SweepError(f"{where}: a log range needs from > 0 (got {lo})")
            values = [round_significant(lo * (hi / lo) ** (k / (n - 1)), digits) for k in range(n)]
        else:
            values = [round_significant(lo + (hi - lo) * k / (n - 1), 12) for k in range(n)]
        values[0], values[-1] = float(lo), float(hi)
    else:
        if "scale" in spec:
            raise SweepError(f"{where}: 'scale' goes with 'points', not with 'step'")
        s = spec["step"]
        if isinstance(s, bool) or not isinstance(s, (int, float)) or not s > 0:
            raise SweepError(f"{where}: range 'step' = {s!r} must be a positive number")
        if not lo <= hi:
            raise SweepError(f"{where}: a range needs from <= to (got from = {lo}, to = {hi})")
        n = int(math.floor((hi - lo) / s + tol)) + 1
        values = [round_significant(lo + k * s, 12) for k in range(n)]
    if kind != "points" and "scale" in spec:
        raise SweepError(f"{where}: 'scale' goes with 'points'")
    return values


def _flatten(table: dict, where: str, reserved: tuple[str, ...] = ()) -> dict[str, object]:
    """{"capillary.Pstar": v} or {"capillary": {"Pstar": v}} (TOML dotted keys) -> {"capillary.Pstar": v}."""
    out: dict[str, object] = {}
    for k, v in table.items():
        if k in reserved:
            continue
        if "." in k:
            out[k] = v
        elif isinstance(v, dict) and "from" not in v:
            for k2, v2 in v.items():
                if isinstance(v2, dict) and "from" not in v2:
                    raise SweepError(f"{where}: {k}.{k2} is a table; config keys are section.key "
                                     "(two levels, e.g. \"shear.I\")")
                out[f"{k}.{k2}"] = v2
        else:
            raise SweepError(f"{where}: {k!r} is not a config key; write section.key, e.g. \"shear.I\" "
                             "(quoted, or as a TOML dotted key)")
    return out


def _values(schema: Schema, key: str, raw, where: str, digits: int) -> list:
    if isinstance(raw, dict):
        values = _expand_range(raw, f"{where} {key}", digits)
        if schema.spec(key, where).kind == "integer":
            values = [int(round(v)) for v in values]
    elif isinstance(raw, list):
        if not raw:
            raise SweepError(f"{where} {key}: empty list of values")
        values = raw
    else:
        values = [raw]
    checked = [schema.check(key, v, where) for v in values]
    for i, a in enumerate(checked):
        for b in checked[:i]:
            if same_value(a, b):
                raise SweepError(f"{where} {key}: value {format_value(a)} appears twice")
    return checked


def _check_cross_keys(params: dict, where: str):
    """The cross-key rules of src/wetgran/io/config.cpp (parse_config), checked early."""
    strain, transient = params.get("shear.strain"), params.get("shear.transient")
    if isinstance(transient, (int, float)) and isinstance(strain, (int, float)) and transient >= strain:
        raise SweepError(f"{where}: shear.transient = {format_value(transient)} must be below "
                         f"shear.strain = {format_value(strain)}")
    every = params.get("output.every")
    if isinstance(every, (int, float)) and isinstance(strain, (int, float)) and every > strain:
        raise SweepError(f"{where}: output.every = {every} exceeds shear.strain = {format_value(strain)}")
    pstar, v, skin = params.get("capillary.Pstar"), params.get("capillary.V"), params.get("neighbor.skin")
    if isinstance(pstar, float) and math.isfinite(pstar) and isinstance(v, (int, float)) and \
            isinstance(skin, (int, float)) and v ** (1 / 3) + 1 + skin > 3:
        raise SweepError(f"{where}: capillary.V = {v} too large for the neighbour search "
                         "(1 + V^(1/3) + neighbor.skin must stay below 3 a)")


def _short_names(keys: list[str]) -> dict[str, str]:
    names = {}
    for k in keys:
        short = k.split(".")[1]
        clash = [o for o in keys if o != k and o.split(".")[1] == short]
        names[k] = k.replace(".", "-") if clash else short
    return names


def _id_text(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9.+-]", "", text)


def packing_file(pid: str) -> str:
    return f"packings/{pid}.bin"


def start_packing_id(source: Run) -> str:
    """The start packing made from a source run's last state. Its id hashes what the sweep decides
    about the source, so that a source run with other parameters gives another file (and the runs
    that start from it, whose packing.file changes, start again)."""
    decided = {"explicit": {k: format_value(v) for k, v in sorted(source.explicit.items())},
               "packing": source.packing}
    digest = hashlib.sha256(json.dumps(decided, sort_keys=True).encode()).hexdigest()[:8]
    return f"from_{source.id}_{digest}"


def packing_id(params: dict) -> str:
    relevant = {k: format_value(v) for k, v in sorted(params.items())
                if k.split(".")[0] not in PACKING_IRRELEVANT_SECTIONS and k not in PACKING_IRRELEVANT_KEYS}
    digest = hashlib.sha256(json.dumps(relevant, sort_keys=True).encode()).hexdigest()[:8]
    return f"N{params['system.N']}_seed{params[SEED]}_{digest}"


def _replicas(table: dict, where: str, default_seeds: list[int] | None, seed0: int) -> list[int]:
    if "replicas" in table and "seeds" in table:
        raise SweepError(f"{where}: give 'replicas' or 'seeds', not both")
    if "seeds" in table:
        seeds = table["seeds"]
        if not isinstance(seeds, list) or not seeds or any(
                isinstance(s, bool) or not isinstance(s, int) or s < 0 for s in seeds):
            raise SweepError(f"{where} seeds = {seeds!r}: must be a non-empty list of integers >= 0")
        if len(set(seeds)) != len(seeds):
            raise SweepError(f"{where} seeds = {seeds!r}: a seed appears twice")
        return list(seeds)
    if "replicas" in table:
        r = table["replicas"]
        if isinstance(r, bool) or not isinstance(r, int) or r < 1:
            raise SweepError(f"{where} replicas = {r!r}: must be an integer >= 1")
        return [seed0 + i for i in range(r)]
    return default_seeds if default_seeds is not None else [seed0]


def load_sweep(path: str, schema: Schema) -> Sweep:
    try:
        with open(path, "rb") as f:
            doc = tomllib.load(f)
    except OSError as e:
        raise SweepError(f"cannot read sweep file {path}: {e.strerror}") from e
    except tomllib.TOMLDecodeError as e:
        raise SweepError(f"{path}: not valid TOML: {e}") from e
    return build_sweep(doc, path, schema)


def build_sweep(doc: dict, path: str, schema: Schema, base_text: str | None = None) -> Sweep:
    """Validate a parsed sweep file and expand it. base_text: the base config (read from
    [sweep] base, relative to the sweep file, when None)."""
    unknown = sorted(set(doc) - set(TOP_TABLES))
    if unknown:
        raise SweepError(f"{path}: unknown table(s) [{'], ['.join(unknown)}]; a sweep file has "
                         f"[{'], ['.join(TOP_TABLES)}] (docs/sweeps.md)")
    for t in TOP_TABLES:
        if t in doc and not isinstance(doc[t], dict):
            raise SweepError(f"{path}: '{t}' must be a table [{t}]")
    sweep_t = doc.get("sweep", {})
    bad = sorted(set(sweep_t) - set(SWEEP_FIELDS))
    if bad:
        raise SweepError(f"[sweep]: unknown field(s) {', '.join(bad)}; known: {', '.join(SWEEP_FIELDS)}")
    if "base" not in sweep_t:
        raise SweepError("[sweep] base: missing; name the base config, e.g. base = \"../examples/wet_standard.toml\"")
    if not isinstance(sweep_t["base"], str):
        raise SweepError("[sweep] base must be a path (a string)")
    name = sweep_t.get("name", os.path.splitext(os.path.basename(path))[0])
    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9._-]+", name):
        raise SweepError(f"[sweep] name = {name!r}: use letters, digits, '.', '_' and '-'")
    digits = sweep_t.get("digits", 4)
    if isinstance(digits, bool) or not isinstance(digits, int) or not 1 <= digits <= 17:
        raise SweepError(f"[sweep] digits = {digits!r}: must be an integer from 1 to 17")

    base_path = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(path)), sweep_t["base"]))
    if base_text is None:
        try:
            with open(base_path, encoding="utf-8") as f:
                base_text = f.read()
        except OSError as e:
            raise SweepError(f"[sweep] base = {sweep_t['base']!r}: cannot read {base_path}: {e.strerror}") from e
    try:
        base_doc = tomllib.loads(base_text)
    except tomllib.TOMLDecodeError as e:
        raise SweepError(f"[sweep] base {base_path}: not valid TOML: {e}") from e
    base_values = {}
    for section, table in base_doc.items():
        if not isinstance(table, dict):
            raise SweepError(f"base config {base_path}: {section!r} must be a table [{section}]")
        for k, v in table.items():
            key = f"{section}.{k}"
            base_values[key] = schema.check(key, v, f"base config {base_path}:")
    if base_values.get("packing.file"):
        raise SweepError(f"base config {base_path}: packing.file is set; the sweep manages packings "
                         "([packings] shared = true shares one per (N, seed); false: each run makes its own)")

    set_values = {}
    for key, v in _flatten(doc.get("set", {}), "[set]").items():
        if isinstance(v, (list, dict)):
            raise SweepError(f"[set] {key}: takes one value; put lists and ranges in [grid] or a variant")
        set_values[key] = schema.check(key, v, "[set]")

    reference = schema.defaults()
    reference.update(base_values)
    reference.update(set_values)

    grid_raw = _flatten(doc.get("grid", {}), "[grid]")
    grid = {k: _values(schema, k, v, "[grid]", digits) for k, v in grid_raw.items()}
    for k in grid:
        if k in set_values:
            raise SweepError(f"[grid] {k}: also in [set]; a key is either fixed or varied")
    for k in ("packing.file",):
        if k in grid or k in set_values:
            raise SweepError(f"{k}: managed by the sweep ([packings] shared = true|false), not a sweep key")

    seed0 = reference[SEED]
    default_seeds = _replicas(sweep_t, "[sweep]", None, seed0)
    seeded = len(default_seeds) > 1 or "seeds" in sweep_t
    if SEED in grid and seeded:
        raise SweepError(f"[grid] {SEED}: varied in [grid] and by [sweep] replicas/seeds; use one of them")
    if SEED in set_values and seeded:
        raise SweepError(f"[set] {SEED}: fixed in [set] but [sweep] replicas/seeds vary it; use one of them")

    packings_t = doc.get("packings", {})
    bad = sorted(set(packings_t) - {"shared"})
    if bad:
        raise SweepError(f"[packings]: unknown field(s) {', '.join(bad)}; known: shared")
    shared = packings_t.get("shared", True)
    if not isinstance(shared, bool):
        raise SweepError("[packings] shared must be true or false")

    analysis = dict(ANALYSIS_DEFAULTS)
    for k, v in doc.get("analysis", {}).items():
        if k not in ANALYSIS_DEFAULTS:
            raise SweepError(f"[analysis]: unknown field {k}; known: {', '.join(ANALYSIS_DEFAULTS)}")
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not v > 0:
            raise SweepError(f"[analysis] {k} = {v!r}: must be a positive number")
        analysis[k] = float(v)
    cost = {}
    for k, v in doc.get("cost", {}).items():
        if k not in COST_FIELDS:
            raise SweepError(f"[cost]: unknown field {k}; known: {', '.join(COST_FIELDS)}")
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not v > 0:
            raise SweepError(f"[cost] {k} = {v!r}: must be a positive number (particle-steps per second)")
        cost[k] = float(v)

    # Variants: each is a list of fixed points ('at', a table or an array of tables whose values
    # may themselves be lists or ranges) times the product of its own keys.
    variants: dict[str, dict] = {}
    for vname, vt in doc.get("variants", {}).items():
        where = f"[variants.{vname}]"
        if not re.fullmatch(r"[A-Za-z0-9_-]+", vname) or vname == "grid":
            raise SweepError(f"{where}: variant names use letters, digits, '_' and '-' (and are not 'grid')")
        if not isinstance(vt, dict):
            raise SweepError(f"{where} must be a table")
        at_raw = vt.get("at", {})
        at_list = at_raw if isinstance(at_raw, list) else [at_raw]
        points = []
        for i, at in enumerate(at_list):
            w = f"{where} at" + (f"[{i}]" if isinstance(at_raw, list) else "")
            if not isinstance(at, dict):
                raise SweepError(f"{w}: must be a table of section.key = value, e.g. at = {{\"shear.I\" = 0.1}}")
            flat = _flatten(at, w)
            axes = {k: _values(schema, k, v, w, digits) for k, v in flat.items()}
            points.append(axes)
        own = {k: _values(schema, k, v, where, digits)
               for k, v in _flatten(vt, where, reserved=("at", "replicas", "seeds", "start_from")).items()}
        start = _start_from(schema, vt, where)
        for p in points:
            both = sorted(set(p) & set(own))
            if both:
                raise SweepError(f"{where}: {', '.join(both)} both in 'at' and varied; a key is one or the other")
        if not own and not any(points):
            raise SweepError(f"{where}: varies nothing; give 'at' and/or section.key = [values]")
        seeds = _replicas(vt, where, default_seeds, seed0)
        for p in points + [own]:
            if SEED in p and (len(seeds) > 1 or "seeds" in vt or seeded):
                raise SweepError(f"{where}: {SEED} varied while replicas/seeds also set the seed")
            if "packing.file" in p:
                raise SweepError(f"{where}: packing.file is managed by the sweep, not a sweep key")
        variants[vname] = {"points": points, "own": own, "seeds": seeds, "start": start}

    if not grid and not variants:
        raise SweepError(f"{path}: nothing to run; give a [grid] and/or [variants.NAME] tables")

    axis_keys = list(grid)
    for v in variants.values():
        for p in v["points"] + [v["own"]]:
            for k in p:
                if k not in axis_keys:
                    axis_keys.append(k)
    if SEED in axis_keys:
        axis_keys.remove(SEED)
    start_keys = [k for v in variants.values() for k in (v["start"] or {}) if k not in axis_keys]
    short = _short_names(axis_keys + list(dict.fromkeys(start_keys)))

    runs: list[Run] = []
    by_params: dict[str, Run] = {}

    def add(values: dict[str, object], seed: int, group: str, start: dict | None = None):
        overrides = dict(set_values)
        overrides.update(values)
        if SEED not in values and (seeded or SEED not in set_values):
            overrides[SEED] = seed
        seed = overrides.get(SEED, seed)
        params = dict(reference)
        params.update(overrides)
        label = ", ".join(f"{k} = {format_value(v)}" for k, v in values.items())
        _check_cross_keys(params, f"[{'grid' if group == 'grid' else 'variants.' + group}] run at {label}")
        sig = json.dumps({"params": {k: format_value(v) for k, v in sorted(params.items())},
                          "start": {k: format_value(v) for k, v in sorted((start or {}).items())} if start else None})
        if sig in by_params:
            r = by_params[sig]
            if group not in r.groups:
                r.groups.append(group)
            return
        parts = [short[k] + _id_text(format_value(params[k])) for k in axis_keys
                 if k in grid or (k in params and not same_value(params[k], reference[k]))]
        point = "_".join(parts) or "base"
        if start:
            differ = [k for k in start if not same_value(start[k], params[k])] or list(start)
            point += "_from" + "+".join(short[k] + _id_text(format_value(start[k])) for k in differ)
        run_id = f"{point}_s{seed}"
        if any(r.id == run_id for r in runs):
            raise SweepError(f"two different runs would both be called {run_id}; rename a variant key "
                             "or report this as a bug")
        r = Run(run_id, point, [group], seed, overrides, params, explicit={**base_values, **overrides},
                start_spec=start)
        if shared and not start:
            r.packing = packing_id(params)
        by_params[sig] = r
        runs.append(r)

    def product(axes: dict[str, list]):
        keys = list(axes)
        for combo in itertools.product(*(axes[k] for k in keys)):
            yield dict(zip(keys, combo))

    for values in (product(grid) if grid else []):
        for seed in default_seeds:
            add(values, seed, "grid")
    for vname, v in variants.items():
        for p in v["points"]:
            for at_values in product(p):
                for own_values in product(v["own"]):
                    for seed in v["seeds"]:
                        add({**at_values, **own_values}, seed, vname, v["start"])
    _resolve_starts(runs, reference)

    packings: dict[str, dict] = {}
    for r in runs:
        if r.packing and r.packing not in packings:
            packings[r.packing] = {"run": r.id, "N": r.params["system.N"], "seed": r.seed}
            if r.start_from:
                packings[r.packing]["from_run"] = r.start_from
    return Sweep(name, os.path.abspath(path), base_path, base_text, base_values, set_values,
                 list(grid), axis_keys, variants, runs, packings, shared, analysis, cost, schema,
                 reference)


def _start_from(schema: Schema, vt: dict, where: str) -> dict[str, object] | None:
    if "start_from" not in vt:
        return None
    raw = vt["start_from"]
    example = 'e.g. start_from = {"capillary.Pstar" = 0.1, "shear.I" = 0.178}'
    if not isinstance(raw, dict) or not raw:
        raise SweepError(f"{where} start_from: must be a table of section.key = value naming the run whose "
                         f"last state starts this variant's runs, {example}")
    start = {}
    for k, v in _flatten(raw, f"{where} start_from").items():
        if isinstance(v, (list, dict)):
            raise SweepError(f"{where} start_from {k}: takes one value (it names one run per seed), {example}")
        if k in (SEED, "packing.file"):
            raise SweepError(f"{where} start_from {k}: not allowed; each run starts from the source run of "
                             "its own seed, and the sweep manages packing.file")
        start[k] = schema.check(k, v, f"{where} start_from")
    return start


def _resolve_starts(runs: list[Run], reference: dict):
    """Each run with a start_from table starts from the run (of a packing, same seed) whose
    parameters are [set] and the base with the table's values."""
    def sig(params: dict) -> str:
        return json.dumps({k: format_value(v) for k, v in sorted(params.items())})

    plain = {sig(r.params): r for r in runs if r.start_spec is None}
    for r in runs:
        if r.start_spec is None:
            continue
        where = f"[variants.{r.groups[0]}] start_from"
        values = ", ".join(f"{k} = {format_value(v)}" for k, v in r.start_spec.items())
        want = dict(reference)
        want.update(r.start_spec)
        want[SEED] = r.seed
        source = plain.get(sig(want))
        if source is None:
            near = [o for o in runs if o.start_spec is None
                    and all(same_value(o.params[k], v) for k, v in r.start_spec.items())]
            seen = (f"runs at these values: {', '.join(o.id for o in near)}" if near else
                    "no run of the sweep has these values")
            raise SweepError(f"{where} = {{{values}}}: the sweep has no run at these values (other keys as in "
                             f"[set] and the base) with seed {r.seed}, which {r.id} would start from; {seen}. "
                             "Add the source point to [grid] or to a variant with these seeds")
        if source.params["system.N"] != r.params["system.N"]:
            raise SweepError(f"{where} = {{{values}}}: {source.id} has system.N = {source.params['system.N']}, "
                             f"{r.id} has {r.params['system.N']}; a run starts from a state of its own N")
        r.start_from = source.id
        r.packing = start_packing_id(source)
        r.explicit["packing.file"] = packing_file(r.packing)
