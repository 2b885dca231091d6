#!/usr/bin/python3
"""Independent reference tables for the hydrodynamic closures of fluidbed.

Written from docs/closures.md (sections 0-6, 9, 10) alone, with the Python standard
library (math, fractions, random, json) and NOT from the C++ code: the formulas are evaluated as
printed (powers with **, the angle with atan2 and then sin, the direction vectors with literal cross
products, C_D in its 1/Re form, the exact-mean projected area by quadrature), so that an error in
the C++ rearrangements (log-domain powers, C_D*Re forms, squared-incidence forms, vectorised exp/log,
AGM elliptic integral) shows up as a disagreement. u x w and u . w are computed exactly (fractions)
so that the tables stay accurate at angles within 1e-7 of 0 and 90 deg in any orientation.

Writes tests/closures/data/<family>-<name>.json, one file per registered model: rows of plugin-level
inputs (shape, rho_f, mu_f, slip, axis, fluid fraction, params as a case gives them) and expected
outputs (beta and force for drag, the voidage factor, force or torque vectors, Re, angle, whether the
inputs lie outside the fit's validity range), with the tolerance stored next to the data.

Usage:  tools/closure_reference.py            write every table
        tools/closure_reference.py --samples  print the documented sample values of docs/closures.md
"""
import datetime
import json
import math
import os
import random
import sys
from fractions import Fraction

GENERATOR = "tools/closure_reference.py"
OUT_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "closures", "data")

# Tolerance stored with every table. Both sides evaluate the same formulas in double precision; the
# C++ uses rearranged but mathematically identical forms, so agreement is expected to ~1e-14. Vector
# components are compared relative to the norm of the expected vector.
RTOL = 1e-10
ATOL = 0.0
DEGENERATE_TOL = 1e-12  # docs/closures.md §6

AIR = (1.2, 1.568e-5)       # rho_f [kg/m3], mu_f [Pa s] (paper Table 5)
WATER = (998.2, 1.002e-3)

# ---------------------------------------------------------------------------------------------
# Shapes (docs/closures.md §0): sphere of diameter D, or spherocylinder of diameter d and total length L.

AR4 = {"kind": "spherocylinder", "diameter": 0.003, "length": 0.012}
AR4_SMALL = {"kind": "spherocylinder", "diameter": 0.001, "length": 0.004}
AR2 = {"kind": "spherocylinder", "diameter": 0.002, "length": 0.004}
SPHERE = {"kind": "sphere", "diameter": 0.0053, "length": 0.0053}
SPHERE_SMALL = {"kind": "sphere", "diameter": 0.0005, "length": 0.0005}


def is_sphere(shape):
    return shape["kind"] == "sphere"


def rod_length(shape):
    """L_rod = L - d (docs/closures.md §0); zero for a sphere."""
    return 0.0 if is_sphere(shape) else shape["length"] - shape["diameter"]


def volume(shape):
    d = shape["diameter"]
    return math.pi * d ** 2 / 4 * rod_length(shape) + math.pi * d ** 3 / 6


def surface(shape):
    d = shape["diameter"]
    return math.pi * d * rod_length(shape) + math.pi * d ** 2


def d_v(shape):
    if is_sphere(shape):
        return shape["diameter"]
    return (6 * volume(shape) / math.pi) ** (1.0 / 3.0)


def is_ar4(shape):
    return (not is_sphere(shape)) and abs(shape["length"] / shape["diameter"] - 4.0) <= 1e-9 * 4.0


# ---------------------------------------------------------------------------------------------
# Vectors and the incidence angle (docs/closures.md §0, §6)

def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def norm(a):
    return math.sqrt(dot(a, a))


def scale(s, a):
    return [s * x for x in a]


def exact_cross(a, b):
    """u x w of the given doubles, computed exactly (rational arithmetic) and rounded once: near 0 and
    90 deg the plain double products cancel and would carry 1e-16 / sin(phi) relative errors."""
    f = [Fraction(x) for x in a], [Fraction(x) for x in b]
    (a0, a1, a2), (b0, b1, b2) = f
    return [float(a1 * b2 - a2 * b1), float(a2 * b0 - a0 * b2), float(a0 * b1 - a1 * b0)]


def exact_dot(a, b):
    return float(sum(Fraction(x) * Fraction(y) for x, y in zip(a, b)))


def incidence(u, w):
    """phi = atan2(|u x w|, |u . w|) in [0, pi/2], sin and cos of it, and whether the lift/torque
    direction degenerates. cos(phi) is taken as sin of the complementary angle atan2(|u . w|, |u x w|),
    which stays accurate near 90 deg where cos(atan2(..)) loses 1e-16 / cos(phi)."""
    c = exact_cross(u, w)
    d = exact_dot(u, w)
    phi = math.atan2(norm(c), abs(d))
    sin_phi, cos_phi = math.sin(phi), math.sin(math.atan2(abs(d), norm(c)))
    if norm(c) == 0 and d == 0:
        sin_phi, cos_phi = 0.0, 1.0
    uw = norm(u) * norm(w)
    degenerate = norm(w) == 0 or norm(c) <= DEGENERATE_TOL * uw or abs(d) <= DEGENERATE_TOL * uw
    return phi, sin_phi, cos_phi, degenerate


def lift_direction(u, w):
    """Eq. 23: e_L = sign(u.w) ((u x w) x w) / |(u x w) x w|."""
    v = exact_cross(exact_cross(u, w), w)
    return scale(math.copysign(1.0, exact_dot(u, w)) / norm(v), v)


def torque_direction(u, w):
    """Eq. 28: e_T = sign(w.u) (w x u) / |w x u|."""
    v = exact_cross(w, u)
    return scale(math.copysign(1.0, exact_dot(w, u)) / norm(v), v)


def reynolds(rho, mu, shape, w, eps_f, basis):
    """docs/closures.md §9: Re = rho_f d_v s |w| / mu_f, s = eps_f (superficial) or 1 (interstitial)."""
    s = eps_f if basis == "superficial" else 1.0
    return rho * d_v(shape) * s * norm(w) / mu, s


# ---------------------------------------------------------------------------------------------
# Hölzer & Sommerfeld (docs/closures.md §1)

def elliptic_e(k):
    """Complete elliptic integral of the second kind E(k) = int_0^{pi/2} sqrt(1 - k^2 sin^2 t) dt,
    by adaptive 7-point Gauss-Legendre quadrature (math only)."""
    nodes = [(0.0, 0.417959183673469387755102040816), (0.405845151377397166906606412077, 0.381830050505118944950369775489),
             (0.741531185599394439863864773281, 0.279705391489276667901467771424), (0.949107912342758524526189684048, 0.129484966168869693270611432679)]

    def f(t):
        return math.sqrt(max(0.0, 1.0 - (k * math.sin(t)) ** 2))

    def gl(a, b):
        m, h = 0.5 * (a + b), 0.5 * (b - a)
        s = nodes[0][1] * f(m)
        for x, wgt in nodes[1:]:
            s += wgt * (f(m - h * x) + f(m + h * x))
        return s * h

    def adapt(a, b, whole, depth):
        m = 0.5 * (a + b)
        left, right = gl(a, m), gl(m, b)
        if depth > 40 or abs(left + right - whole) <= 1e-16 * max(1.0, abs(whole)):
            return left + right
        return adapt(a, m, left, depth + 1) + adapt(m, b, right, depth + 1)

    return adapt(0.0, math.pi / 2, gl(0.0, math.pi / 2), 0)


def hs_sphericities(shape, sin_theta, cos_theta, lengthwise_area="cosine"):
    """(Phi, Phi_par, Phi_perp) at incidence theta. A sphere is exactly 1, 1, 1 (the Phi = 1 trap)."""
    if is_sphere(shape):
        return 1.0, 1.0, 1.0
    d = shape["diameter"]
    lr = rod_length(shape)
    a_e = math.pi * d_v(shape) ** 2 / 4
    phi = math.pi ** (1.0 / 3.0) * (6 * volume(shape)) ** (2.0 / 3.0) / surface(shape)
    a_perp = math.pi * d ** 2 / 4 + d * lr * abs(sin_theta)
    if lengthwise_area == "cosine":
        a_par = math.pi * d ** 2 / 4 + d * lr * abs(cos_theta)
    else:  # exact mean over viewing directions normal to the slip (docs/closures.md §1 pitfalls)
        a_par = math.pi * d ** 2 / 4 + d * lr * (2 / math.pi) * elliptic_e(abs(sin_theta))
    return phi, a_e / (surface(shape) / 2 - a_par), a_e / a_perp


def hs_newton(phi, log="decadic"):
    if phi >= 1.0:
        return 0.42
    lg = math.log10(phi) if log == "decadic" else math.log(phi)
    return 0.42 * 10 ** (0.4 * (-lg) ** 0.2)


def hs_cd(re, phi, phi_par, phi_perp, log="decadic"):
    return (8 / (re * math.sqrt(phi_par)) + 16 / (re * math.sqrt(phi)) + 3 / (math.sqrt(re) * phi ** 0.75)
            + hs_newton(phi, log) / phi_perp)


# ---------------------------------------------------------------------------------------------
# Di Felice (docs/closures.md §2)

def di_felice_chi(re):
    if re == 0:
        return 3.7  # limit Re -> 0
    return 3.7 - 0.65 * math.exp(-((1.5 - math.log10(re)) ** 2) / 2)


def di_felice_factor(re, eps_f):
    return eps_f ** (2 - di_felice_chi(re))


# ---------------------------------------------------------------------------------------------
# Sanjeevi et al. 2018 and Sanjeevi & Padding 2020 (docs/closures.md §3, §4), Table 2 and Table 4

TABLE2 = {
    "phi0": {"a": 2, "b": 11.3, "c": 0.69, "d": 0.77, "e": 0.42, "f": 4.84, "g": 0,
             "a1": 24.48, "a2": 3.965, "a3": 0.41, "a4": 0.0005, "a5": 0.15},
    "phi90": {"a": 3, "b": 17.2, "c": 0.79, "d": 3, "e": 11.12, "f": 11.12, "g": 0.57,
              "a1": 31.89, "a2": 5.519, "a3": 0.229, "a4": 0.0032, "a5": 1.089},
}
TABLE4 = {"a": 0.82, "b": 1.44, "c": 1.07, "d": 5.48, "e": 0.223}
TABLE3_LIFT = [1.884, 0.1324, 0.001668, -0.8159, 0.8562, 0.003624, 0.6598, -0.2621, 0.8021, 0.04384]
TABLE3_TORQUE = [-2.283, -0.01145, 4.09, -0.01395, 0.3406, 0.3609, 0.1355, 0.2356, 0.3612, 0.1358]


def merged_table2(overrides):
    t = {k: dict(v) for k, v in TABLE2.items()}
    for side, values in (overrides or {}).items():
        t[side].update(values)
    return t


def cd_isol(re, k):
    """Eq. 19 with the confirmed minus sign: (a1/Re + a2/Re^a3) exp(-a4 Re) + a5 (1 - exp(-a4 Re))."""
    return (k["a1"] / re + k["a2"] / re ** k["a3"]) * math.exp(-k["a4"] * re) + k["a5"] * (1 - math.exp(-k["a4"] * re))


def f_d_isol(re, k):
    """Eq. 18: F_d,isol = C_d,isol Re / 24."""
    return cd_isol(re, k) * re / 24


def f_mp(re, es, k):
    """Eq. 17, 20, 21: normalised multi-particle drag at phi = 0 or 90 degrees."""
    f_es = k["a"] * math.sqrt(es) * (1 - es) ** 2 + k["b"] * es / (1 - es) ** 2
    f_re_es = (re ** k["c"] * es ** k["d"] * (k["e"] * (1 - es) + k["f"] * es ** 3 / (1 - es))
               + k["g"] * es * (1 - es) ** 2 * re)
    return f_d_isol(re, k) * (1 - es) ** 2 + f_es + f_re_es


def zastawny(re, sin_a, cos_a, c):
    """Eqs. 24 / 29: (c1/Re^c2 + c3/Re^c4) sin(a)^(c5 + c6 Re^c7) cos(a)^(c8 + c9 Re^c10)."""
    return ((c[0] / re ** c[1] + c[2] / re ** c[3]) * sin_a ** (c[4] + c[5] * re ** c[6])
            * cos_a ** (c[7] + c[8] * re ** c[9]))


SIN45 = COS45 = math.sin(math.pi / 4)


def t_p_isol(re):
    """docs/closures.md §4 decision [D]: T_p,isol(Re) = (Re/16) C_T^Zastawny(Re, 45 deg), default Table 3."""
    return re / 16 * zastawny(re, SIN45, COS45, TABLE3_TORQUE)


def t_p_mag(re, es, k):
    """Eqs. 32, 33."""
    t_re_es = (re ** k["a"] * es ** k["b"] * (k["c"] * (1 - es) + k["d"] * es ** 3 / (1 - es))
               + k["e"] * es * (1 - es) ** 2 * re)
    return t_p_isol(re) * (1 - es) ** 2 + t_re_es


# ---------------------------------------------------------------------------------------------
# Models, plugin level (docs/closures.md §9, §10). Each returns the expected outputs for one row.

def near(x, bound):
    return abs(x - bound) <= 1e-9 * abs(bound)


def outside(re, lo, hi, es=None, es_lo=None, es_hi=None, shape_ok=True):
    """Whether the inputs lie outside a fit's range; None (not compared) within 1e-9 of a bound,
    where round-off decides."""
    if not shape_ok:
        return True
    bounds = [(re, lo), (re, hi)] + ([(es, es_lo), (es, es_hi)] if es is not None else [])
    if any(near(x, b) for x, b in bounds):
        return None
    o = not (lo <= re <= hi)
    if es is not None:
        o = o or not (es_lo <= es <= es_hi)
    return o


def voidage_factor(name, re, eps_f):
    return di_felice_factor(re, eps_f) if name == "di_felice" else 1.0


def drag_isolated(model, row):
    """hoelzer_sommerfeld and sanjeevi_padding_sp: beta_isol, composed with the voidage model."""
    p = row["params"]
    shape, rho, mu, w, eps_f = row["shape"], row["rho_f"], row["mu_f"], row["slip"], row["fluid_fraction"]
    re, _ = reynolds(rho, mu, shape, w, eps_f, p.get("reynolds", "superficial"))
    theta, sin_t, cos_t, _ = incidence(row["axis"], w) if row["axis"] is not None else (0.0, 0.0, 1.0, True)
    out = {"re": re}
    if row["axis"] is not None:
        out["angle_deg"] = math.degrees(theta)
    if norm(w) == 0:
        out.update(beta=0.0, beta_isolated=0.0, force=[0.0, 0.0, 0.0], outside_validity=False)
        out["voidage_factor"] = voidage_factor(p.get("voidage", "di_felice"), re, eps_f)
        return out
    if model == "hoelzer_sommerfeld":
        phis = hs_sphericities(shape, sin_t, cos_t, p.get("lengthwise_area", "cosine"))
        cd = hs_cd(re, *phis, log=p.get("newton_term_log", "decadic"))
        out["outside_validity"] = False
    else:
        t = merged_table2(p.get("coefficients"))
        cd0, cd90 = cd_isol(re, t["phi0"]), cd_isol(re, t["phi90"])
        cd = cd0 + (cd90 - cd0) * sin_t ** 2
        out["outside_validity"] = outside(re, 0.1, 2000, shape_ok=is_ar4(shape))
    beta_isol = 0.5 * cd * rho * math.pi / 4 * d_v(shape) ** 2 * norm(w)
    f = voidage_factor(p.get("voidage", "di_felice"), re, eps_f)
    out.update(beta_isolated=beta_isol, voidage_factor=f, beta=beta_isol * f, force=scale(beta_isol * f, w))
    return out


def drag_mp(row):
    p = row["params"]
    shape, rho, mu, w, eps_f = row["shape"], row["rho_f"], row["mu_f"], row["slip"], row["fluid_fraction"]
    re, s = reynolds(rho, mu, shape, w, eps_f, p.get("reynolds", "superficial"))
    theta, sin_t, _, _ = incidence(row["axis"], w)
    out = {"re": re, "angle_deg": math.degrees(theta)}
    if norm(w) == 0:
        out.update(beta=0.0, force=[0.0, 0.0, 0.0], outside_validity=False)
        return out
    es = 1 - eps_f
    t = merged_table2(p.get("coefficients"))
    f0, f90 = f_mp(re, es, t["phi0"]), f_mp(re, es, t["phi90"])
    fphi = f0 + (f90 - f0) * sin_t ** 2
    beta = 3 * math.pi * mu * d_v(shape) * fphi * s
    out.update(beta=beta, force=scale(beta, w),
               outside_validity=outside(re, 0.1, 1000, es, 0.1, 0.5, is_ar4(shape)))
    return out


def drag_gidaspow(row):
    p = row["params"]
    shape, rho, mu, w, eps_f = row["shape"], row["rho_f"], row["mu_f"], row["slip"], row["fluid_fraction"]
    es = 1 - eps_f
    dv = d_v(shape)
    vp = volume(shape)
    re = eps_f * rho * dv * norm(w) / mu
    out = {"re": re}
    if norm(w) == 0:
        out.update(beta=0.0, force=[0.0, 0.0, 0.0], outside_validity=False)
        return out
    switch = p.get("switch_fluid_fraction", 0.8)
    if eps_f < switch:
        beta_cell = 150 * es ** 2 * mu / (eps_f * dv ** 2) + 1.75 * es * rho * norm(w) / dv
        beta = beta_cell * vp / es
        out["branch"] = "ergun"
    else:
        cd = 24 / re * (1 + 0.15 * re ** 0.687) if re < 1000 else 0.44
        if es > 0:
            beta_cell = 0.75 * cd * es * eps_f * rho * norm(w) * eps_f ** -2.65 / dv
            beta = beta_cell * vp / es
        else:  # the divided form at eps_s = 0: beta_cell / eps_s
            beta = 0.75 * cd * eps_f * rho * norm(w) * eps_f ** -2.65 / dv * vp
        out["branch"] = "wen_yu"
    out.update(beta=beta, force=scale(beta, w), outside_validity=not is_sphere(shape))
    return out


def lift_or_torque(family, model, row):
    p = row["params"]
    shape, rho, mu, w, eps_f, u = row["shape"], row["rho_f"], row["mu_f"], row["slip"], row["fluid_fraction"], row["axis"]
    default_basis = "interstitial" if model == "zastawny" else "superficial"
    re, s = reynolds(rho, mu, shape, w, eps_f, p.get("reynolds", default_basis))
    alpha, sin_a, cos_a, degenerate = incidence(u, w)
    out = {"re": re, "angle_deg": math.degrees(alpha)}
    key = "force" if family == "lift" else "torque"
    dv = d_v(shape)
    es = 1 - eps_f
    if model == "zastawny":
        out["outside_validity"] = norm(w) > 0 and outside(re, 0.1, 2000, shape_ok=is_ar4(shape))
    else:
        out["outside_validity"] = norm(w) > 0 and outside(re, 0.1, 1000, es, 0.1, 0.5, is_ar4(shape))
    if degenerate:
        out[key] = [0.0, 0.0, 0.0]
        return out
    coeffs = p.get("coefficients") or {}
    if family == "lift" and model == "zastawny":
        b = [coeffs.get("b%d" % (i + 1), TABLE3_LIFT[i]) for i in range(10)]
        mag = 0.5 * zastawny(re, sin_a, cos_a, b) * rho * math.pi / 4 * dv ** 2 * norm(w) ** 2
        out[key] = scale(mag, lift_direction(u, w))
    elif family == "torque" and model == "zastawny":
        c = [coeffs.get("c%d" % (i + 1), TABLE3_TORQUE[i]) for i in range(10)]
        mag = 0.5 * zastawny(re, sin_a, cos_a, c) * rho * math.pi / 8 * dv ** 3 * norm(w) ** 2
        out[key] = scale(mag, torque_direction(u, w))
    elif family == "lift":
        t = merged_table2(coeffs)
        fl = (f_mp(re, es, t["phi90"]) - f_mp(re, es, t["phi0"])) * sin_a * cos_a
        mag = 3 * math.pi * mu * dv * fl * s * norm(w)
        out[key] = scale(mag, lift_direction(u, w))
    else:
        k = dict(TABLE4)
        k.update(coeffs)
        tp = t_p_mag(re, es, k) * sin_a * cos_a
        mag = 2 * math.pi * mu * dv ** 2 * tp * s * norm(w)
        out[key] = scale(mag, torque_direction(u, w))
    return out


def voidage_row(model, row):
    re, eps_f = row["re"], row["fluid_fraction"]
    if model == "none":
        return {"factor": 1.0, "outside_validity": False}
    return {"factor": di_felice_factor(re, eps_f), "chi": di_felice_chi(re),
            "outside_validity": re > 0 and outside(re, 1e-2, 1e4)}


# ---------------------------------------------------------------------------------------------
# Input grids

def unit(v):
    n = norm(v)
    return [x / n for x in v]


def random_frame(rng):
    """A random unit slip direction e_w and a unit vector e_p normal to it."""
    e_w = unit([rng.gauss(0, 1) for _ in range(3)])
    t = [rng.gauss(0, 1) for _ in range(3)]
    e_p = unit([t[i] - dot(t, e_w) * e_w[i] for i in range(3)])
    return e_w, e_p


def make_row(shape, fluid, re_target, phi_deg, eps_f, params, basis, frame=None, phi_rad=None):
    """Slip magnitude from a target Re (the stored Re is recomputed from the stored slip)."""
    rho, mu = fluid
    s = eps_f if basis == "superficial" else 1.0
    speed = re_target * mu / (rho * d_v(shape) * s) if re_target > 0 else 0.0
    e_w, e_p = frame if frame is not None else ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    phi = math.radians(phi_deg) if phi_rad is None else phi_rad
    axis = [math.cos(phi) * e_w[i] + math.sin(phi) * e_p[i] for i in range(3)]
    return {"shape": dict(shape), "rho_f": rho, "mu_f": mu, "slip": scale(speed, e_w),
            "axis": None if is_sphere(shape) else axis, "fluid_fraction": eps_f, "params": dict(params)}


RE_EDGE = [0.01, 0.1, 1.0, 10.0, 31.6, 100.0, 1000.0, 1e4]
PHI_EDGE = [0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0, 120.0, 180.0]
NEAR_DEGENERATE = [1e-8, math.pi / 2 - 1e-8]  # radians, axis-aligned so that no cancellation enters


def rows_for(model_rows, rng, shapes, params_list, basis_of, n_random, phi_list=PHI_EDGE, eps_list=(1.0, 0.7, 0.45),
             re_list=RE_EDGE, eps_range=(0.4, 1.0)):
    rows = []
    # structured edges: every Re and angle for the first shape and parameter set, axis-aligned frame
    shape0, params0 = shapes[0], params_list[0]
    for re in re_list:
        for phi in phi_list:
            for eps in eps_list:
                rows.append(make_row(shape0, AIR, re, phi, eps, params0, basis_of(params0)))
    for phi_rad in NEAR_DEGENERATE:
        for re in (0.1, 10.0, 1000.0):
            rows.append(make_row(shape0, AIR, re, 0.0, 0.6, params0, basis_of(params0), phi_rad=phi_rad))
    for phi_rad in (1e-7, 1e-5, math.pi / 2 - 1e-5, math.pi / 2 - 1e-7):  # any orientation, close to 0 and 90 deg
        for re in (0.1, 10.0, 1000.0):
            rows.append(make_row(shape0, AIR, re, 0.0, 0.6, params0, basis_of(params0), frame=random_frame(rng),
                                 phi_rad=phi_rad))
    rows.append(make_row(shape0, AIR, 0.0, 30.0, 0.6, params0, basis_of(params0)))  # zero slip
    # random states: every shape and parameter set, log-uniform Re, any angle (folded), random frame
    for _ in range(n_random):
        shape = rng.choice(shapes)
        params = rng.choice(params_list)
        fluid = AIR if rng.random() < 0.8 else WATER
        re = 10 ** rng.uniform(-2, 4)
        phi = rng.uniform(0, 180)
        eps = rng.uniform(*eps_range)
        rows.append(make_row(shape, fluid, re, phi, eps, params, basis_of(params), frame=random_frame(rng)))
    return [dict(r, expected=model_rows(r)) for r in rows]


# ---------------------------------------------------------------------------------------------

def write_table(family, name, source, rows, note=""):
    doc = {
        "family": family,
        "model": name,
        "generator": GENERATOR,
        "generated": datetime.date.today().isoformat(),
        "python": sys.version.split()[0],
        "source": source,
        "tolerance": {"rtol": RTOL, "atol": ATOL,
                      "rule": "|actual - expected| <= atol + rtol * |expected|; vector components use the norm of "
                              "the expected vector; outside_validity null: within 1e-9 of a range bound, not compared"},
        "note": note,
        "rows": rows,
    }
    path = os.path.join(OUT_DIR, "%s-%s.json" % (family, name))
    with open(path, "w") as f:
        json.dump(doc, f, indent=None, separators=(",", ":"))
        f.write("\n")
    print("%s: %d rows, %d bytes" % (os.path.relpath(path), len(rows), os.path.getsize(path)))


def basis_param(default):
    return lambda p: p.get("reynolds", default)


def main():
    os.makedirs(OUT_DIR, exist_ok=True)
    rng = random.Random(20200411)

    # drag / hoelzer_sommerfeld
    hs_params = [{"voidage": "di_felice"}, {"voidage": "none"}, {"voidage": "di_felice", "reynolds": "interstitial"},
                 {"voidage": "none", "reynolds": "interstitial"}, {"voidage": "di_felice", "newton_term_log": "natural"},
                 {"voidage": "none", "lengthwise_area": "exact_mean"}]
    rows = rows_for(lambda r: drag_isolated("hoelzer_sommerfeld", r), rng, [AR4, AR4_SMALL, AR2, SPHERE, SPHERE_SMALL],
                    hs_params, basis_param("superficial"), 160, phi_list=[0.0, 30.0, 60.0, 90.0, 135.0], eps_list=(1.0, 0.45))
    for lw in ("cosine", "exact_mean"):
        for phi in (0.0, 30.0, 60.0, 89.0, 90.0):
            r = make_row(AR4, AIR, 100.0, phi, 0.5, {"voidage": "none", "lengthwise_area": lw}, "superficial")
            rows.append(dict(r, expected=drag_isolated("hoelzer_sommerfeld", r)))
    write_table("drag", "hoelzer_sommerfeld", "docs/closures.md §1 (C_D), §2 (Di Felice voidage, composed), §9", rows,
                "beta = beta_isolated * voidage_factor, the voidage model named by params.voidage evaluated at the "
                "drag model's Re; force = beta * slip")

    # drag / sanjeevi_padding_sp
    sp_params = [{"voidage": "di_felice"}, {"voidage": "none"}, {"voidage": "none", "reynolds": "interstitial"},
                 {"voidage": "di_felice", "reynolds": "interstitial"},
                 {"voidage": "none", "coefficients": {"phi90": {"a1": 30.0, "a5": 1.2}, "phi0": {"a3": 0.5}}}]
    rows = rows_for(lambda r: drag_isolated("sanjeevi_padding_sp", r), rng, [AR4, AR4_SMALL], sp_params,
                    basis_param("superficial"), 140, phi_list=[0.0, 30.0, 45.0, 60.0, 90.0, 150.0], eps_list=(1.0, 0.45))
    for r in [make_row(AR2, AIR, 50.0, 40.0, 0.7, {"voidage": "none", "allow_any_shape": True}, "superficial"),
              make_row(AR2, WATER, 5.0, 70.0, 0.9, {"voidage": "di_felice", "allow_any_shape": True}, "superficial")]:
        rows.append(dict(r, expected=drag_isolated("sanjeevi_padding_sp", r)))
    write_table("drag", "sanjeevi_padding_sp", "docs/closures.md §3 (Sanjeevi et al. 2018, Table 2 a1..a5), §2, §9", rows,
                "beta = beta_isolated * voidage_factor as for hoelzer_sommerfeld")

    # drag / sanjeevi_padding_mp
    mp_params = [{}, {"reynolds": "interstitial"}, {"coefficients": {"phi90": {"e": 1.5, "f": 8.0}}},
                 {"coefficients": {"phi0": {"a": 2.5, "a1": 25.0}, "phi90": {"d": 2.0, "g": 0.3}}, "reynolds": "superficial"}]
    rows = rows_for(drag_mp, rng, [AR4, AR4_SMALL], mp_params, basis_param("superficial"), 150,
                    phi_list=[0.0, 30.0, 60.0, 90.0, 120.0], eps_list=(1.0, 0.9, 0.7, 0.5, 0.4), eps_range=(0.4, 1.0))
    r = make_row(AR2, AIR, 50.0, 40.0, 0.7, {"allow_any_shape": True}, "superficial")
    rows.append(dict(r, expected=drag_mp(r)))
    write_table("drag", "sanjeevi_padding_mp", "docs/closures.md §4 (Eqs. 15-21, Table 2), §9", rows,
                "beta = 3 pi mu_f d_v Fbar_D,phi s with s = eps_f (superficial) or 1; no voidage model")

    # drag / gidaspow
    rows = []
    for shape in (SPHERE, SPHERE_SMALL):
        for re in (0.01, 1.0, 100.0, 999.0, 1001.0, 1e4):
            for eps in (0.35, 0.5, 0.7, 0.79999, 0.8, 0.9, 1.0):
                rows.append(make_row(shape, AIR, re, 0.0, eps, {}, "superficial"))
    for _ in range(100):
        shape = rng.choice([SPHERE, SPHERE_SMALL])
        p = rng.choice([{}, {"switch_fluid_fraction": 0.7}, {"switch_fluid_fraction": 0.9}])
        rows.append(make_row(shape, rng.choice([AIR, WATER]), 10 ** rng.uniform(-2, 4), 0.0, rng.uniform(0.35, 1.0), p,
                             "superficial", frame=random_frame(rng)))
    rows.append(make_row(AR4, AIR, 100.0, 0.0, 0.6, {}, "superficial"))
    rows.append(make_row(SPHERE, AIR, 0.0, 0.0, 0.6, {}, "superficial"))
    rows = [dict(r, expected=drag_gidaspow(r)) for r in rows]
    write_table("drag", "gidaspow", "docs/closures.md §10 (Gidaspow 1994: Ergun / Wen-Yu)", rows,
                "beta = beta_cell V_p / eps_s; Re = eps_f rho_f d_v |w| / mu_f always")

    # voidage
    for name in ("di_felice", "none"):
        rows = []
        for re in (0.0, 1e-12, 1e-3, 1e-2, 0.1, 1.0, 10.0, 31.6227766016838, 100.0, 1e3, 1e4, 1e5, 1e7):
            for eps in (0.3, 0.4, 0.45, 0.6, 0.8, 0.95, 1.0):
                rows.append({"re": re, "fluid_fraction": eps, "params": {}})
        for _ in range(60):
            rows.append({"re": 10 ** rng.uniform(-3, 5), "fluid_fraction": rng.uniform(0.3, 1.0), "params": {}})
        rows = [dict(r, expected=voidage_row(name, r)) for r in rows]
        write_table("voidage", name, "docs/closures.md §2 (Di Felice 1994), §9" if name == "di_felice" else "docs/closures.md §9",
                    rows, "inputs: Re as the drag model computed it and eps_f; output the factor f")

    # lift and torque
    for family in ("lift", "torque"):
        for model in ("zastawny", "sanjeevi_padding_mp"):
            if model == "zastawny":
                override = {"coefficients": {"b1": 1.5, "b5": 0.9, "b8": -0.2}} if family == "lift" else \
                           {"coefficients": {"c1": -1.9, "c3": 3.5, "c9": 0.4}}
                params = [{}, {"reynolds": "superficial"}, override]
                basis = basis_param("interstitial")
                eps_list, eps_range = (1.0, 0.5), (0.4, 1.0)
            else:
                override = {"coefficients": {"phi90": {"e": 1.5, "f": 8.0}}} if family == "lift" else \
                           {"coefficients": {"a": 0.9, "e": 0.3}}
                params = [{}, {"reynolds": "interstitial"}, override]
                basis = basis_param("superficial")
                eps_list, eps_range = (1.0, 0.8, 0.6, 0.45), (0.4, 1.0)
            rows = rows_for(lambda r, f=family, m=model: lift_or_torque(f, m, r), rng, [AR4, AR4_SMALL], params, basis,
                            140, phi_list=[0.0, 10.0, 30.0, 45.0, 60.0, 80.0, 90.0, 135.0], eps_list=eps_list,
                            re_list=[0.01, 0.1, 1.0, 10.0, 100.0, 1000.0, 1e4], eps_range=eps_range)
            r = make_row(AR2, AIR, 50.0, 40.0, 0.7, {"allow_any_shape": True}, basis({}), frame=random_frame(rng))
            rows.append(dict(r, expected=lift_or_torque(family, model, r)))
            source = {"zastawny": "docs/closures.md §5 (Zastawny form, Table 3), §6, §9",
                      "sanjeevi_padding_mp": "docs/closures.md §4 (Eqs. 25-26 lift / 30-33 torque, T_p,isol decision), §6, §9"}
            write_table(family, model, source[model], rows, "vector output; zero in the degenerate cases of §6")


def samples():
    """The documented sample values of docs/closures.md, recomputed here."""
    def sph(theta, area="cosine"):
        return hs_sphericities(AR4, math.sin(theta), math.cos(theta), area)
    print("AR-4: d_v = %.5g m, V = %.6g, A = %.6g, Phi = %.5f" % (d_v(AR4), volume(AR4), surface(AR4), sph(0.0)[0]))
    print("AR-4 H&S C_D at Re 100:", ["%.3f" % hs_cd(100.0, *sph(math.radians(t))) for t in (0, 30, 60, 90)])
    print("sphere H&S C_D at Re 100: %.4f" % hs_cd(100.0, 1, 1, 1))
    print("Phi_perp(0) = %.4f; Phi_par(90) cosine %.3f, exact mean %.3f" % (
        sph(0.0)[2], sph(math.pi / 2)[1], sph(math.pi / 2, "exact_mean")[1]))
    phi = sph(0.0)[0]
    print("Newton term natural/decadic at Phi = %.5f: %.4f" % (phi, hs_newton(phi, "natural") / hs_newton(phi)))
    print("Newton term at Phi = 1 - 4e-16: %.6f (x 0.42)" % (0.42 * 10 ** (0.4 * (-math.log10(1 - 4e-16)) ** 0.2) / 0.42))
    chis = [(di_felice_chi(10 ** (x / 100)), 10 ** (x / 100)) for x in range(-200, 400)]
    print("Di Felice chi minimum %.4f at Re %.1f" % min(chis))
    for re in (300.0, 1000.0):
        print("C_d,isol Re %g: phi0 %.4f phi90 %.4f" % (re, cd_isol(re, TABLE2["phi0"]), cd_isol(re, TABLE2["phi90"])))
    print("Stokes limit F_d,isol: %.3f %.3f" % (f_d_isol(1e-9, TABLE2["phi0"]), f_d_isol(1e-9, TABLE2["phi90"])))
    print("T_p,isol:", ["%g: %.4g" % (re, t_p_isol(re)) for re in (0.1, 1, 10, 100, 500, 1000, 2000)])
    print("MP Re 100 eps_s 0.3: F90 %.1f F0 %.1f ratio %.2f" % (f_mp(100, 0.3, TABLE2["phi90"]), f_mp(100, 0.3, TABLE2["phi0"]),
                                                             f_mp(100, 0.3, TABLE2["phi90"]) / f_mp(100, 0.3, TABLE2["phi0"])))
    for re in (300.0, 1000.0):
        cl = (cd_isol(re, TABLE2["phi90"]) - cd_isol(re, TABLE2["phi0"])) * 0.5
        print("MP lift C_L at eps_s 0, 45 deg, Re %g: %.3f; Zastawny C_T %.3f C_L %.3f" % (
            re, cl, zastawny(re, SIN45, COS45, TABLE3_TORQUE), zastawny(re, SIN45, COS45, TABLE3_LIFT)))
    print("Re 1, 45 deg: Zastawny C_L %.2f vs (C_d90 - C_d0)/2 %.2f" % (
        zastawny(1.0, SIN45, COS45, TABLE3_LIFT), (cd_isol(1.0, TABLE2["phi90"]) - cd_isol(1.0, TABLE2["phi0"])) / 2))


if __name__ == "__main__":
    if "--samples" in sys.argv[1:]:
        samples()
    else:
        main()
