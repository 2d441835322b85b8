"""MODEL.md 5 on a sweep's points: fits per family, quasistatic yield locus with the Mohr-Coulomb
test, effective-pressure predictions (docs/analysis.md)."""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from .fits import FitResult, inverse_phi_fit, mohr_coulomb_test, power_law_fit
from .results import Point
from .spec import format_value

FITS_COLUMNS = ["Pstar", "mu0", "mu0_error", "c", "c_error", "alpha", "alpha_error", "phi0", "phi0_error",
                "e", "e_error", "nu", "nu_error", "chi2_mu", "chi2_phi"]
FAMILY_IGNORES = ("shear.I", "system.seed")


@dataclass
class Family:
    """Points that differ only by the inertial number: one constitutive curve."""

    key: str
    pstar: float
    differs: dict                 # parameters (other than P*, I) that differ from the sweep's reference
    points: list[Point]
    standard: bool = False
    used: list[Point] = field(default_factory=list)
    excluded: list[tuple[Point, str]] = field(default_factory=list)
    mu_fit: FitResult | None = None
    phi_fit: FitResult | None = None

    @property
    def label(self) -> str:
        p = "P* = " + format_value(self.pstar)
        if self.differs:
            p += ", " + ", ".join(f"{k.split('.')[1]} = {format_value(v)}" for k, v in self.differs.items())
        return p

    def sorted_points(self) -> list[Point]:
        return sorted(self.points, key=lambda p: p.params["shear.I"])


def families(points: list[Point], reference: dict) -> list[Family]:
    by: dict[str, list[Point]] = {}
    for p in points:
        key = "|".join(f"{k}={format_value(v)}" for k, v in sorted(p.params.items()) if k not in FAMILY_IGNORES)
        by.setdefault(key, []).append(p)
    fams = []
    for key, pts in by.items():
        params = pts[0].params
        differs = {k: v for k, v in params.items()
                   if k not in FAMILY_IGNORES + ("capillary.Pstar", "packing.file")
                   and k in reference and format_value(reference[k]) != format_value(v)}
        fams.append(Family(key, params["capillary.Pstar"], differs, pts))
    # The standard model: the most common set of parameters other than (P*, I) among the points.
    rest = Counter(tuple(sorted(f.differs.items(), key=lambda kv: kv[0])) for f in fams for _ in f.points)
    if rest:
        common = rest.most_common(1)[0][0]
        for f in fams:
            f.standard = tuple(sorted(f.differs.items(), key=lambda kv: kv[0])) == common
    fams.sort(key=lambda f: (not f.standard, -f.pstar if math.isfinite(f.pstar) else -math.inf, f.key))
    return fams


def fit_family(f: Family, I_max: float = math.inf):
    """Fits of one family over its points with I <= I_max that did not localize."""
    f.used, f.excluded = [], []
    for p in f.sorted_points():
        if p.params["shear.I"] > I_max:
            f.excluded.append((p, f"I above the fit range (--fit-I-max {format_value(I_max)})"))
        elif p.localized:
            f.excluded.append((p, f"localized (Delta = {p.mean.get('Delta', math.nan):.3g})"))
        elif not (math.isfinite(p.mean.get("mu", math.nan)) and p.sigma("mu") > 0):
            f.excluded.append((p, "no mu* or error bar"))
        else:
            f.used.append(p)
    I = np.array([p.params["shear.I"] for p in f.used], dtype=float)
    f.mu_fit = power_law_fit(I, [p.mean["mu"] for p in f.used], [p.sigma("mu") for p in f.used],
                             names=("mu0", "c", "alpha"))
    f.phi_fit = inverse_phi_fit(I, [p.mean.get("phi", math.nan) for p in f.used],
                                [p.sigma("phi") for p in f.used])


def fits_row(f: Family) -> dict:
    row = {"Pstar": format_value(f.pstar)}
    for fit, names in ((f.mu_fit, ("mu0", "c", "alpha")), (f.phi_fit, ("phi0", "e", "nu"))):
        for n in names:
            ok = fit is not None and fit.ok
            row[n] = fit.value(n) if ok else math.nan
            row[n + "_error"] = fit.error(n) if ok else math.nan
    row["chi2_mu"] = f.mu_fit.chi2 if f.mu_fit and f.mu_fit.ok else math.nan
    row["chi2_phi"] = f.phi_fit.chi2 if f.phi_fit and f.phi_fit.ok else math.nan
    return row


def fits_all_row(f: Family) -> dict:
    row = {"family": f.label, "standard": str(f.standard).lower(), **fits_row(f)}
    for tag, fit in (("mu", f.mu_fit), ("phi", f.phi_fit)):
        row[f"n_{tag}"] = fit.n if fit else 0
        row[f"dof_{tag}"] = fit.dof if fit else 0
        row[f"p_{tag}"] = fit.pvalue if fit and fit.ok else math.nan
        row[f"message_{tag}"] = (fit.message if fit else "") or ("ok" if fit and fit.ok else "")
    row["excluded"] = " ".join(p.point for p, _ in f.excluded)
    return row


FITS_ALL_COLUMNS = ["family", "standard"] + FITS_COLUMNS + ["n_mu", "dof_mu", "p_mu", "message_mu", "n_phi",
                                                            "dof_phi", "p_phi", "message_phi", "excluded"]


def quasistatic_point(f: Family, I_max: float) -> Point | None:
    """The homogeneous point at the lowest I of the family (None if none); preferably I <= I_max."""
    pts = [p for p in f.sorted_points() if not p.localized and math.isfinite(p.mean.get("mu", math.nan))]
    return pts[0] if pts else None


def quasistatic_mu(f: Family, I_max: float) -> tuple[float, float, str]:
    """mu*_0 of a family: the fitted mu0 when the fit succeeded, else mu* of its lowest-I point if
    that point has I <= I_max (the quasistatic limit is nearly reached there, REFERENCE.md)."""
    if f.mu_fit is not None and f.mu_fit.ok:
        return f.mu_fit.value("mu0"), f.mu_fit.error("mu0"), "fit"
    p = quasistatic_point(f, I_max)
    if p is not None and p.params["shear.I"] <= I_max * (1 + 1e-9):
        return p.mean["mu"], p.sigma("mu"), f"I = {format_value(p.params['shear.I'])} run"
    return math.nan, math.nan, "none"


YIELD_COLUMNS = ["Pstar", "sigma22", "sigma12", "sigma12_error", "mu0", "mu0_error", "source"]
MC_COLUMNS = ["subset", "n", "c", "c_error", "mu1", "mu1_error", "chi2", "dof", "pvalue", "accepted"]


def yield_locus(fams: list[Family], I_max: float) -> list[dict]:
    """Quasistatic yield points in units of F0/a^2: sigma_22 = P = P* F0/a^2 (the servo target),
    |sigma_12| = mu*_0 sigma_22."""
    rows = []
    for f in fams:
        if not f.standard or not math.isfinite(f.pstar):
            continue
        mu0, err, source = quasistatic_mu(f, I_max)
        if not math.isfinite(mu0):
            continue
        rows.append({"Pstar": format_value(f.pstar), "sigma22": f.pstar, "sigma12": mu0 * f.pstar,
                     "sigma12_error": err * f.pstar, "mu0": mu0, "mu0_error": err, "source": source})
    return rows


def mohr_coulomb_rows(locus: list[dict], pstar_min: float, acceptance: float) -> list[dict]:
    rows = []
    for subset, sel in (("all P*", locus), (f"P* >= {format_value(pstar_min)}",
                                            [r for r in locus if r["sigma22"] >= pstar_min])):
        t = mohr_coulomb_test([r["sigma22"] for r in sel], [r["sigma12"] for r in sel],
                              [r["sigma12_error"] for r in sel], acceptance)
        rows.append({"subset": subset, "n": t["n"], "c": t["c"], "c_error": t["c_error"], "mu1": t["mu1"],
                     "mu1_error": t["mu1_error"], "chi2": t["chi2"], "dof": t["dof"], "pvalue": t["pvalue"],
                     "accepted": "" if t["accepted"] is None else str(t["accepted"]).lower(), "_fit": t["fit"]})
    return rows


EFFECTIVE_COLUMNS = ["Pstar", "inv_Pstar", "mu0", "mu0_error", "mu0_source", "I", "beta", "beta_error",
                     "mu0_pred_beta", "mu0_pred_beta_error", "z", "z_c", "phi", "beta_estimate",
                     "beta_estimate_error", "mu0_pred_estimate", "mu0_pred_estimate_error", "mu0_dry",
                     "mu0_dry_error"]


def effective_pressure(fams: list[Family], I_max: float) -> list[dict]:
    """mu*_0 = (1 + beta) mu*_0(dry), beta measured (-sigma^cap_22 / sigma_22) at the family's
    quasistatic point, and beta = (z + z_c) Phi / (2 pi P*) from z, z_c, Phi of that point."""
    dry = [f for f in fams if f.standard and math.isinf(f.pstar)]
    if not dry:
        return []
    mu_dry, mu_dry_err, _ = quasistatic_mu(dry[0], I_max)
    rows = []
    for f in fams:
        if not f.standard or not math.isfinite(f.pstar):
            continue
        mu0, mu0_err, source = quasistatic_mu(f, I_max)
        p = quasistatic_point(f, I_max)
        if p is None:
            continue
        beta, dbeta = p.mean.get("beta", math.nan), p.sigma("beta")
        z, z_c, phi = p.mean.get("z", math.nan), p.mean.get("z_c", math.nan), p.mean.get("phi", math.nan)
        dz, dzc, dphi = p.sigma("z"), p.sigma("z_c"), p.sigma("phi")
        est = (z + z_c) * phi / (2 * math.pi * f.pstar)
        # z and z_c are strongly correlated (z = z_c + z_d): add their errors linearly (an upper bound).
        d_est = math.hypot((dz + dzc) * phi, (z + z_c) * dphi) / (2 * math.pi * f.pstar)
        row = {"Pstar": format_value(f.pstar), "inv_Pstar": 1.0 / f.pstar, "mu0": mu0, "mu0_error": mu0_err,
               "mu0_source": source, "I": p.params["shear.I"], "beta": beta, "beta_error": dbeta,
               "z": z, "z_c": z_c, "phi": phi, "beta_estimate": est, "beta_estimate_error": d_est,
               "mu0_dry": mu_dry, "mu0_dry_error": mu_dry_err}
        for tag, b, db in (("beta", beta, dbeta), ("estimate", est, d_est)):
            row[f"mu0_pred_{tag}"] = (1 + b) * mu_dry
            row[f"mu0_pred_{tag}_error"] = math.hypot(mu_dry * db, (1 + b) * mu_dry_err)
        rows.append(row)
    return rows
