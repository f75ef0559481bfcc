#!/usr/bin/env python3
"""Reproduce the figures and numbers of seed 000 (Franchi & Gabellieri) Sec. IV-V and App. C.

Writes ``reports/paper/`` (or ``--out DIR``): Fig. 1a/1b/1c (bank law), Fig. 2 (attitude, thrust and
drag vs tension for the Sec. V aircraft, both readings of its geometry), Table I with the signs
computed, the Sec. V numbers for both readings, Table IV's derived quantities recomputed, PNG + SVG
figures, CSV data, ``results.json`` and ``paper.md``. Every number is computed; the only numbers typed
in are the seed's own inputs and printed values (``SEED_*`` below), which are what is being checked.

Library use: ``reproduce(out_dir) -> dict`` (results, figure paths, discrepancies). The folder is
built in a temporary sibling and swapped in at the end, so a failed run leaves the old one intact.
"""
from __future__ import annotations

import argparse
import json
import math
import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
if str(REPO) not in sys.path:  # running from a checkout without installing
    sys.path.insert(0, str(REPO))

from ifd import bank  # noqa: E402
from ifd.aircraft import load_aircraft  # noqa: E402
from ifd.parallel import solve_parallel  # noqa: E402
from ifd.views import parallel_table  # noqa: E402
from ifd.polar import k_alpha_from, lift_slope_finite_wing, oswald_k  # noqa: E402

# --- what the seed prints (inputs and claims under test) -----------------------------------------
#: Sec. V: the aircraft is aircraft/paper-2kg; the circle and speed as printed.
SEED_SEC_V = dict(L=20.0, theta_deg=60.0, r=18.544, v0=11.7, rho=1.225, tensions=(10.0, 16.0, 1.5),
                  zero_bank_tension=16.0, alpha_deg=16.0, S=0.25, AR=5.6, e=0.8, CL_alpha=4.3, CD0=0.035, m=2.0)
#: Table IV / App. C nominal inputs and printed derived values (value, printed decimals).
SEED_TABLE_IV = {
    "Class A": dict(b=2.12, S=0.80, m=3.0, V=18.0, e=0.80, CL_alpha_used=4.35,
                    printed=dict(AR=(5.62, 2), CL_alpha=(4.35, 2), k=(0.0708, 4), k_alpha=(1.34, 2), q=(198, 0))),
    "Class B": dict(b=5.00, S=2.615, m=40.0, V=27.0, e=0.90, CL_alpha_used=5.10,
                    printed=dict(AR=(9.56, 2), CL_alpha=(5.10, 2), k=(0.0370, 4), k_alpha=(0.962, 3), q=(447, 0))),
}
#: Table IV ranges: inputs (lo, hi) and printed derived ranges ((lo, hi), decimals).
SEED_TABLE_IV_RANGES = {
    "Class A": dict(b=(1.0, 3.0), S=(0.2, 0.9), AR=(5.0, 7.0), e=(0.75, 0.85), V=(15.0, 25.0),
                    printed=dict(AR=((5, 7), 0), CL_alpha=((4.2, 4.7), 1), k=((0.05, 0.08), 2),
                                 k_alpha=((1.1, 1.4), 1), q=((138, 383), 0))),
    "Class B": dict(b=(4.0, 6.0), S=(1.3, 4.5), AR=(8.0, 12.0), e=(0.85, 0.92), V=(25.0, 30.0),
                    printed=dict(AR=((8, 12), 0), CL_alpha=((4.9, 5.3), 1), k=((0.03, 0.05), 2),
                                 k_alpha=((0.83, 1.10), 2), q=((383, 551), 0))),
}
RHO_ISA = 1.225
G = 9.80665


def _plt():
    import matplotlib

    matplotlib.use("Agg", force=True)
    matplotlib.rcParams.update({"svg.hashsalt": "ifd-paper", "font.size": 9, "axes.grid": True, "grid.alpha": 0.3})
    import matplotlib.pyplot as plt

    return plt


def _save(fig, out: Path, name: str) -> str:
    plt = _plt()
    fig.savefig(out / f"{name}.png", dpi=120, bbox_inches="tight", metadata={"Software": None})
    fig.savefig(out / f"{name}.svg", bbox_inches="tight", metadata={"Date": None, "Creator": None})
    plt.close(fig)
    return f"{name}.png"


def _csv(out: Path, name: str, rows: list[dict]) -> str:
    import pandas as pd

    pd.DataFrame(rows).to_csv(out / f"{name}.csv", index=False)
    return f"{name}.csv"


def _half_unit(decimals: int) -> float:
    return 0.5 * 10.0 ** (-decimals)


# --- Fig. 1 --------------------------------------------------------------------------------------

def figure1(out: Path, kappa: float) -> dict:
    plt = _plt()
    files = {}
    eta = np.linspace(0.0, 4.0, 401)
    thetas_deg = [30.0, 45.0, 60.0, 75.0, 90.0]
    fig, ax = plt.subplots(figsize=(5.2, 3.6))
    rows = []
    for td in thetas_deg:
        th = math.radians(td)
        mu = np.degrees(bank.bank_angle(eta, kappa, th))
        line, = ax.plot(eta, mu, label=f"theta = {td:g} deg")
        ax.axhline(-td, color=line.get_color(), ls=":", lw=0.8)
        e0 = float(bank.zero_bank_eta(kappa, th))
        if e0 <= eta[-1]:
            ax.plot([e0], [0.0], "o", color=line.get_color(), ms=4)
        rows += [dict(theta_deg=td, eta=float(x), mu_deg=float(y)) for x, y in zip(eta, mu)]
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel("normalised tension eta = F_ext/(m g)")
    ax.set_ylabel("bank mu [deg] (+ inward)")
    ax.set_title(f"Fig. 1a: bank vs tension (kappa = {kappa:.4f}); dots: eq. 43, dotted: -theta")
    ax.legend(fontsize=7)
    files["fig1a"] = _save(fig, out, "fig1a_bank_vs_eta")
    files["fig1a_csv"] = _csv(out, "fig1a_bank_vs_eta", rows)

    theta = np.radians(np.linspace(5.0, 90.0, 341))
    fig, ax = plt.subplots(figsize=(5.2, 3.6))
    rows = []
    for e in [0.0, 0.5, 1.0, 2.0, 4.0]:
        mu = np.degrees(bank.bank_angle(e, kappa, theta))
        ax.plot(np.degrees(theta), mu, label=f"eta = {e:g}")
        rows += [dict(eta=e, theta_deg=float(x), mu_deg=float(y)) for x, y in zip(np.degrees(theta), mu)]
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel("colatitude theta [deg]")
    ax.set_ylabel("bank mu [deg] (+ inward)")
    ax.set_title(f"Fig. 1b: bank vs colatitude (kappa = {kappa:.4f})")
    ax.legend(fontsize=7)
    files["fig1b"] = _save(fig, out, "fig1b_bank_vs_theta")
    files["fig1b_csv"] = _csv(out, "fig1b_bank_vs_theta", rows)

    E, TH = np.meshgrid(np.linspace(0.0, 4.0, 81), np.radians(np.linspace(5.0, 90.0, 86)))
    MU = np.degrees(bank.bank_angle(E, kappa, TH))
    fig, ax = plt.subplots(figsize=(5.6, 3.8))
    lim = np.abs(MU).max()
    pc = ax.pcolormesh(E, np.degrees(TH), MU, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="auto", rasterized=True)
    fig.colorbar(pc, ax=ax, label="bank mu [deg]")
    ax.contour(E, np.degrees(TH), MU, levels=[0.0], colors="k", linewidths=2.2)
    th_l = np.radians(np.linspace(5.0, 90.0, 400))
    e_l = bank.zero_bank_eta(kappa, th_l)
    keep = e_l <= 4.0
    ax.plot(e_l[keep], np.degrees(th_l[keep]), "--", color="gold", lw=1.2, label="eq. 43: eta = kappa/sin^2 theta")
    ax.set_xlabel("eta")
    ax.set_ylabel("colatitude theta [deg]")
    ax.set_title("Fig. 1c: bank over (eta, theta); black: mu = 0 contour")
    ax.legend(loc="upper right", fontsize=7)
    files["fig1c"] = _save(fig, out, "fig1c_bank_heatmap")
    files["fig1c_csv"] = _csv(out, "fig1c_bank_heatmap", [
        dict(eta=float(a), theta_deg=float(b), mu_deg=float(c))
        for a, b, c in zip(E.ravel(), np.degrees(TH).ravel(), MU.ravel())])
    return files


# --- Table I -------------------------------------------------------------------------------------

def table1(L: float) -> tuple[list[dict], dict]:
    """Signs of Sec. IV-D's sensitivities over a grid of locus points, and their agreement with finite differences."""
    kappa, theta = np.meshgrid(np.geomspace(1e-3, 10.0, 60), np.linspace(0.02, math.pi / 2 - 0.02, 60))
    s = bank.zero_bank_sensitivities(kappa, theta, L=L)
    eta0 = s["eta0"]
    f = bank.bank_angle
    h = 1e-6
    fd = {
        "eta": (f(eta0 * (1 + h), kappa, theta) - f(eta0 * (1 - h), kappa, theta)) / (2 * h * eta0),
        "kappa": (f(eta0, kappa * (1 + h), theta) - f(eta0, kappa * (1 - h), theta)) / (2 * h * kappa),
        "theta": (f(eta0, kappa, theta + h) - f(eta0, kappa, theta - h)) / (2 * h),
        "L": (f(eta0, kappa / (1 + h), theta) - f(eta0, kappa / (1 - h), theta)) / (2 * h * L),
    }
    seed_sign = {"eta": "-", "kappa": "+", "theta": "-", "L": "-"}
    label = {"eta": "eta (normalised external force)", "kappa": "kappa (dimensionless speed squared)",
             "theta": "theta (colatitude)", "L": "L (tether length)"}
    rows = []
    for k in ("eta", "kappa", "theta", "L"):
        v = s[k]
        sign = "+" if np.all(v > 0) else "-" if np.all(v < 0) else "mixed"
        rel = np.max(np.abs(v - fd[k]) / np.maximum(np.abs(v), 1e-300))
        rows.append(dict(parameter=label[k], sign_computed=sign, sign_seed=seed_sign[k], agrees=sign == seed_sign[k],
                         min=float(v.min()), max=float(v.max()), max_rel_diff_vs_finite_difference=float(rel),
                         points=int(v.size)))
    # Sec. IV-E: "less than it would without the tether" -- mu decreases with eta everywhere (D > 0).
    E, TH = np.meshgrid(np.linspace(0, 20, 201), np.linspace(0.02, math.pi / 2, 100))
    dmu = bank.bank_sensitivities(E, 0.7, TH)["eta"]
    extra = {"mu_decreasing_in_eta_everywhere": bool(np.all(dmu < 0)),
             "asymptote_error_at_eta_1e6_deg": float(np.degrees(np.max(np.abs(
                 bank.bank_angle(1e6, 0.7, TH[:, 0]) - bank.bank_asymptote(TH[:, 0])))))}
    return rows, extra


# --- Sec. V and Fig. 2 ---------------------------------------------------------------------------

def sec5(out: Path) -> tuple[dict, list[dict], dict]:
    plt = _plt()
    p = SEED_SEC_V
    ac = load_aircraft("paper-2kg")
    lo, hi, step = p["tensions"]
    F = lo + step * np.arange(int(round((hi - lo) / step)) + 1)
    readings = {
        "A": dict(label="theta = 60 deg with L = 20 m (r = L sin theta)", kw=dict(colatitude=math.radians(p["theta_deg"]))),
        "B": dict(label="r = 18.544 m with L = 20 m (theta = asin(r/L))", kw=dict(radius=p["r"])),
    }
    files, rows, summary = {}, [], {}
    for key, rd in readings.items():
        sol = solve_parallel(ac, p["L"], p["v0"], F, rho=p["rho"], g=G, **rd["kw"])
        geo = sol.geometry
        tab = parallel_table(sol)
        tab.insert(0, "reading", key)
        rows += tab.to_dict("records")
        F0 = float(sol.zero_bank_tension[0])
        s0 = solve_parallel(ac, p["L"], p["v0"], F0, rho=p["rho"], g=G, **rd["kw"])  # at the zero-bank tension
        at16 = solve_parallel(ac, p["L"], p["v0"], p["zero_bank_tension"], rho=p["rho"], g=G, **rd["kw"])
        summary[key] = dict(
            description=rd["label"], radius_m=float(geo.r[0]), colatitude_deg=math.degrees(float(geo.theta[0])),
            height_m=float(geo.z0[0]), zero_bank_tension_N=F0,
            bank_at_16N_deg=math.degrees(float(at16.mu)), phi_at_16N_deg=math.degrees(float(at16.phi)),
            alpha_at_16N_deg=math.degrees(float(at16.alpha)), thrust_at_16N_N=float(at16.T),
            alpha_at_zero_bank_deg=math.degrees(float(s0.alpha)), thrust_at_zero_bank_N=float(s0.T),
            alpha_cardano_at_16N_deg=math.degrees(float(at16.alpha_cardano)),
            feasible_at_16N=bool(at16.feasible), reasons_at_16N=";".join(at16.reasons))
        fig, axes = plt.subplots(1, 2, figsize=(9.5, 3.6))
        ax = axes[0]
        ax.plot(F, np.degrees(sol.mu), "o-", label="bank mu (wind axis)")
        ax.plot(F, np.degrees(sol.phi), "s--", label="JSBSim roll phi")
        ax.plot(F, np.degrees(sol.alpha), "^-", label="alpha")
        ax.plot(F, np.degrees(sol.euler_frd[1]), "v--", label="pitch theta (Euler)")
        ax.axhline(math.degrees(ac.polar.alpha_valid[1]), color="r", ls=":", lw=0.9, label="polar validity limit")
        ax.axvline(F0, color="0.4", ls=":", lw=0.9)
        ax.set_xlabel("cable tension F_ext [N]")
        ax.set_ylabel("[deg]")
        ax.set_title(f"Fig. 2 reading {key}: attitude (zero bank at {F0:.2f} N)")
        ax.legend(fontsize=7)
        ax = axes[1]
        ax.plot(F, sol.T, "o-", label="thrust T (eq. 37)")
        ax.plot(F, sol.T_cardano, "x--", label="thrust, Cardano (eq. 39)")
        ax.plot(F, sol.drag, "s-", label="drag D")
        ax.set_xlabel("cable tension F_ext [N]")
        ax.set_ylabel("[N]")
        ax.set_title(f"r = {float(geo.r[0]):.3f} m, theta = {math.degrees(float(geo.theta[0])):.2f} deg, v0 = {p['v0']} m/s")
        ax.legend(fontsize=7)
        files[f"fig2_reading_{key}"] = _save(fig, out, f"fig2_reading_{key}")
        files[f"fig2_reading_{key}_csv"] = _csv(out, f"fig2_reading_{key}", tab.to_dict("records"))
    # Which reading matches the seed's other claims: bank near zero at 16 N and alpha ~ 16 deg there.
    score = {k: (abs(v["bank_at_16N_deg"]), abs(v["alpha_at_16N_deg"] - p["alpha_deg"])) for k, v in summary.items()}
    best_bank = min(score, key=lambda k: score[k][0])
    best_alpha = min(score, key=lambda k: score[k][1])
    verdict = dict(closer_zero_bank_at_16N=best_bank, closer_alpha_16deg_at_16N=best_alpha,
                   matching_reading=best_bank if best_bank == best_alpha else "ambiguous")
    return summary, rows, dict(files=files, verdict=verdict)


# --- Table IV ------------------------------------------------------------------------------------

def _derived(b, S, e, V, CL_alpha_used=None):
    AR = b * b / S
    a44 = lift_slope_finite_wing(AR, e)
    a = a44 if CL_alpha_used is None else CL_alpha_used
    return dict(AR=AR, CL_alpha=a44, k=oswald_k(AR, e), k_alpha=k_alpha_from(a, AR, e),
                k_alpha_eq44=k_alpha_from(a44, AR, e), q=0.5 * RHO_ISA * V * V)


def table4() -> tuple[list[dict], list[str]]:
    rows, mismatches = [], []
    for cls, p in SEED_TABLE_IV.items():
        d = _derived(p["b"], p["S"], p["e"], p["V"], p["CL_alpha_used"])
        for name, (printed, dec) in p["printed"].items():
            val = d[name]
            diff = val - printed
            bad = abs(diff) > _half_unit(dec) * (1 + 1e-12)
            how = {"AR": "b^2/S", "CL_alpha": "eq. 44, a0 = 2 pi", "k": "eq. 45, 1/(pi e AR)",
                   "k_alpha": "eq. 46 with the printed CL_alpha", "q": "rho V^2/2, rho = 1.225"}[name]
            rows.append(dict(quantity=f"{cls} nominal {name}", printed=printed, computed=val, difference=diff,
                             printed_rounding=_half_unit(dec), mismatch=bad, how=how))
            if bad:
                mismatches.append(f"Table IV {cls} nominal {name}: printed {printed}, computed {val:.6g} ({how})")
        # k_alpha from eq. 44's slope, for information
        rows.append(dict(quantity=f"{cls} nominal k_alpha (eq. 44 slope)", printed=p["printed"]["k_alpha"][0],
                         computed=d["k_alpha_eq44"], difference=d["k_alpha_eq44"] - p["printed"]["k_alpha"][0],
                         printed_rounding=_half_unit(p["printed"]["k_alpha"][1]),
                         mismatch=abs(d["k_alpha_eq44"] - p["printed"]["k_alpha"][0]) > _half_unit(p["printed"]["k_alpha"][1]),
                         how="eq. 46 with CL_alpha from eq. 44 (information)"))
    for cls, p in SEED_TABLE_IV_RANGES.items():
        # Over the box of inputs: AR from (b, S); CL_alpha, k, k_alpha from the printed AR and e bands; q from V.
        bb, SS = np.meshgrid(np.linspace(*p["b"], 201), np.linspace(*p["S"], 201))
        AR_bS = bb * bb / SS
        AA, EE = np.meshgrid(np.linspace(*p["AR"], 201), np.linspace(*p["e"], 201))
        a44 = 2 * np.pi / (1 + 2 * np.pi / (np.pi * EE * AA))
        k = 1 / (np.pi * EE * AA)
        V = np.linspace(*p["V"], 201)
        comp = dict(AR=(AR_bS.min(), AR_bS.max()), CL_alpha=(a44.min(), a44.max()), k=(k.min(), k.max()),
                    k_alpha=((a44 * a44 * k).min(), (a44 * a44 * k).max()),
                    q=((0.5 * RHO_ISA * V * V).min(), (0.5 * RHO_ISA * V * V).max()))
        how = {"AR": "b^2/S over the b and S ranges", "CL_alpha": "eq. 44 over the AR and e bands",
               "k": "eq. 45 over the AR and e bands", "k_alpha": "eq. 46 (eq. 44 slope) over the AR and e bands",
               "q": "rho V^2/2 over the V band"}
        for name, ((plo, phi), dec) in p["printed"].items():
            clo, chi = comp[name]
            tol = _half_unit(dec) * (1 + 1e-12)
            bad = abs(clo - plo) > tol or abs(chi - phi) > tol
            rows.append(dict(quantity=f"{cls} range {name}", printed=f"{plo}-{phi}", computed=f"{clo:.4g}-{chi:.4g}",
                             difference=f"{clo - plo:+.3g} / {chi - phi:+.3g}", printed_rounding=_half_unit(dec),
                             mismatch=bad, how=how[name]))
            if bad:
                mismatches.append(f"Table IV {cls} range {name}: printed {plo}-{phi}, computed {clo:.4g}-{chi:.4g} "
                                  f"({how[name]})")
    return rows, mismatches


# --- paper.md ------------------------------------------------------------------------------------

def _md_table(rows: list[dict], cols: list[str]) -> str:
    def fmt(x):
        if isinstance(x, float):
            return f"{x:.6g}"
        return str(x)
    out = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    out += ["| " + " | ".join(fmt(r.get(c, "")) for c in cols) + " |" for r in rows]
    return "\n".join(out)


def write_markdown(out: Path, res: dict) -> str:
    p = SEED_SEC_V
    s5 = res["sec5"]
    A, B = s5["A"], s5["B"]
    v = res["sec5_verdict"]
    ac_slope = lift_slope_finite_wing(p["AR"], p["e"])
    lines = [
        "# Seed 000 reproduction (Franchi & Gabellieri, Sec. IV-V, App. C)",
        "",
        "Generated by `scripts/reproduce_paper.py`; every number below is computed by `ifd` "
        "(`ifd.bank`, `ifd.parallel`), the seed's printed values are shown beside them.",
        "",
        "## Sec. V geometry: the two readings",
        "",
        f"The seed says L = {p['L']:g} m, colatitude {p['theta_deg']:g} deg *and* radius {p['r']} m; "
        f"r = L sin(theta) gives {A['radius_m']:.4f} m for 60 deg, and r = {p['r']} m needs "
        f"theta = {B['colatitude_deg']:.4f} deg. `ifd` refuses the three together (GeometryError naming both values).",
        "",
        _md_table([dict(reading=k, **s5[k]) for k in ("A", "B")],
                  ["reading", "radius_m", "colatitude_deg", "zero_bank_tension_N", "bank_at_16N_deg", "phi_at_16N_deg",
                   "alpha_at_16N_deg", "thrust_at_16N_N", "alpha_at_zero_bank_deg", "feasible_at_16N", "reasons_at_16N"]),
        "",
        f"Seed's claims: bank near zero at {p['zero_bank_tension']:g} N, alpha about {p['alpha_deg']:g} deg there. "
        f"Reading {v['closer_zero_bank_at_16N']} is closer on the bank "
        f"(|mu| = {abs(s5[v['closer_zero_bank_at_16N']]['bank_at_16N_deg']):.3f} deg vs "
        f"{abs(s5['A' if v['closer_zero_bank_at_16N'] == 'B' else 'B']['bank_at_16N_deg']):.3f} deg), reading "
        f"{v['closer_alpha_16deg_at_16N']} on alpha. **Matching reading: {v['matching_reading']}** "
        f"(r = {B['radius_m']:.3f} m, theta = {B['colatitude_deg']:.3f} deg; the printed 60 deg does not match).",
        "",
        f"Angle of attack: the seed's ~{p['alpha_deg']:g} deg point is outside the polar's validity "
        f"(+-{math.degrees(load_aircraft('paper-2kg').polar.alpha_valid[1]):g} deg, App. C: 'typically up to 8-12 deg'); "
        "`ifd` reports it as `alpha_beyond_validity` and does not move the limit. Fig. 2 sweep points outside "
        f"it: {res['sweep_out_of_validity']}.",
        "",
        f"Sec. V aircraft: the printed CL_alpha = {p['CL_alpha']} /rad; eq. 44 with AR = {p['AR']}, e = {p['e']} "
        f"gives {ac_slope:.4f} /rad ("
        + ("within" if abs(ac_slope - p['CL_alpha']) <= 0.05 else "OUTSIDE") + " the printed rounding +-0.05).",
        "",
        "Cardano (eqs. 38-39) beside the exact root at 16 N, reading B: "
        f"alpha {B['alpha_cardano_at_16N_deg']:.4f} deg vs {B['alpha_at_16N_deg']:.4f} deg. "
        f"With the seed's printed d = f_perp/(Q k) instead of f_perp/(Q k_alpha) (a defect) the formula gives "
        f"{res['cardano_printed_d_deg']:.3f} deg.",
        "",
        "Figures: " + ", ".join(f"`{res['files'][k]}`" for k in ("fig2_reading_B", "fig2_reading_A")) +
        " (Fig. 2 for both readings; CSV beside them).",
        "",
        "## Fig. 1 and Table I (Sec. IV-B to IV-E)",
        "",
        f"Fig. 1 uses kappa = v0^2/(g L) = {res['kappa']:.4f} of Sec. V: "
        + ", ".join(f"`{res['files'][k]}`" for k in ("fig1a", "fig1b", "fig1c")) + ". The mu = 0 contour "
        f"of Fig. 1c (black) lies on eq. 43 (dashed): largest |mu| along eq. 43 on the plotted range "
        f"{res['locus_max_abs_mu_deg']:.2e} deg.",
        "",
        _md_table(res["table1"], ["parameter", "sign_computed", "sign_seed", "agrees", "min", "max",
                                  "max_rel_diff_vs_finite_difference", "points"]),
        "",
        f"mu decreases with eta everywhere on the grid: {res['table1_extra']['mu_decreasing_in_eta_everywhere']}; "
        f"|mu + theta| at eta = 1e6: {res['table1_extra']['asymptote_error_at_eta_1e6_deg']:.2e} deg (asymptote mu -> -theta).",
        "",
        "## Table IV (App. C): derived quantities recomputed",
        "",
        _md_table(res["table4"], ["quantity", "printed", "computed", "difference", "printed_rounding", "mismatch", "how"]),
        "",
        "Mismatches larger than the printed rounding:" if res["table4_mismatches"] else
        "No mismatch larger than the printed rounding.",
        "",
    ]
    lines += [f"- {m}" for m in res["table4_mismatches"]]
    lines += ["", "## All discrepancies found", ""] + [f"- {d}" for d in res["discrepancies"]] + [""]
    text = "\n".join(lines)
    (out / "paper.md").write_text(text)
    return "paper.md"


# --- driver --------------------------------------------------------------------------------------

def reproduce(out_dir=REPO / "reports" / "paper", progress=None) -> dict:
    """Write everything into ``out_dir`` (swapped in atomically) and return the results (paths absolute)."""
    say = progress or (lambda msg: None)
    out_dir = Path(out_dir).resolve()
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".tmp-paper-", dir=out_dir.parent))
    try:
        p = SEED_SEC_V
        kappa = p["v0"] ** 2 / (G * p["L"])
        say("paper: Fig. 1")
        files = figure1(tmp, kappa)
        th_l = np.radians(np.linspace(5.0, 90.0, 400))
        locus_mu = float(np.degrees(np.max(np.abs(bank.bank_angle(bank.zero_bank_eta(kappa, th_l), kappa, th_l)))))
        say("paper: Table I")
        t1, t1x = table1(p["L"])
        files["table1_csv"] = _csv(tmp, "table1_signs", t1)
        say("paper: Sec. V / Fig. 2")
        s5, s5rows, s5x = sec5(tmp)
        files.update(s5x["files"])
        files["sec5_csv"] = _csv(tmp, "sec5_both_readings", s5rows)
        say("paper: Table IV")
        t4, t4m = table4()
        files["table4_csv"] = _csv(tmp, "table4_derived", t4)
        from ifd.small_angle import cardano_alpha_seed_printed_d

        ac = load_aircraft("paper-2kg")
        at16 = solve_parallel(ac, p["L"], p["v0"], p["zero_bank_tension"], radius=p["r"], rho=p["rho"], g=G)
        Q = float(at16.q) * ac.S_m2
        a_printed = float(cardano_alpha_seed_printed_d(float(at16.f_perp), Q, ac.polar.CL_alpha, ac.polar.CD0,
                                                       ac.polar.k_alpha, oswald_k(ac.b_m ** 2 / ac.S_m2, p["e"])))
        disc = [f"Sec. V: colatitude {p['theta_deg']:g} deg with L = {p['L']:g} m gives r = {s5['A']['radius_m']:.4f} m, "
                f"not {p['r']} m (r = {p['r']} m needs theta = {s5['B']['colatitude_deg']:.4f} deg); "
                f"reading {s5x['verdict']['matching_reading']} matches the seed's zero bank at {p['zero_bank_tension']:g} N"]
        for k in ("A", "B"):
            if not s5[k]["feasible_at_16N"]:
                disc.append(f"Sec. V reading {k}: alpha = {s5[k]['alpha_at_16N_deg']:.2f} deg at 16 N is outside the "
                            f"polar's validity ({s5[k]['reasons_at_16N']})")
        disc.append(f"Sec. IV-A: the printed Cardano d = f_perp/(Q k) gives alpha = {math.degrees(a_printed):.3f} deg at "
                    f"the Sec. V point, the corrected d = f_perp/(Q k_alpha) {s5['B']['alpha_cardano_at_16N_deg']:.3f} deg "
                    f"(exact root {s5['B']['alpha_at_16N_deg']:.3f} deg)")
        disc += [r["parameter"] + f": computed sign {r['sign_computed']} vs seed {r['sign_seed']}" for r in t1 if not r["agrees"]]
        disc += t4m
        lim = math.degrees(ac.polar.alpha_valid[1])
        n_out = {k: sum(1 for r in s5rows if r["reading"] == k and r["alpha_deg"] > lim) for k in ("A", "B")}
        n_all = {k: sum(1 for r in s5rows if r["reading"] == k) for k in ("A", "B")}
        sweep_out = ", ".join(f"reading {k}: {n_out[k]} of {n_all[k]}" for k in ("A", "B"))
        res = dict(kappa=kappa, sec5=s5, sweep_out_of_validity=sweep_out, locus_max_abs_mu_deg=locus_mu, sec5_verdict=s5x["verdict"], table1=t1, table1_extra=t1x, table4=t4,
                   table4_mismatches=t4m, cardano_printed_d_deg=math.degrees(a_printed), discrepancies=disc,
                   files=files)
        files["paper_md"] = write_markdown(tmp, res)
        (tmp / "results.json").write_text(json.dumps(res, indent=2, default=float))
        # swap in
        old = None
        if out_dir.exists():
            old = Path(tempfile.mkdtemp(prefix=".tmp-paper-old-", dir=out_dir.parent))
            out_dir.rename(old / "paper")
        tmp.rename(out_dir)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    # The report engineer's contract: "figures" (name -> image path), tables as lists of dicts, scalars.
    figs = {k: str(out_dir / v) for k, v in files.items() if v.endswith(".png")}
    return dict(
        out_dir=str(out_dir), figures=figs, files={k: str(out_dir / v) for k, v in files.items()},
        matching_reading=s5x["verdict"]["matching_reading"], kappa=kappa,
        sec5_readings=[dict(reading=k, **s5[k]) for k in ("A", "B")], table1=t1, table1_extra=t1x, table4=t4,
        table4_mismatches=t4m, discrepancies=disc, cardano_printed_d_deg=math.degrees(a_printed),
    )


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(REPO / "reports" / "paper"), help="output folder (default reports/paper)")
    args = ap.parse_args(argv)
    res = reproduce(args.out, progress=lambda m: print(m, file=sys.stderr))
    print(f"wrote {res['out_dir']} (matching reading: {res['matching_reading']}; "
          f"{len(res['discrepancies'])} discrepancies, see paper.md)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
