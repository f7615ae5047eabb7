#!/usr/bin/env python3
"""Independent reference for seed B's six-day Sun-pointing run (Ignatov & Sazonov 2017, DIGEST B.2-B.6).

Integrates the paper's own printed equations (2) -- the Euler equations in lambda, mu, nu, p, h, l_i and
the quaternion kinematics of Q (body relative to the Greenwich frame) with omega_E -- under the dipole law
(5) (whose torque is (6)) with the Sun-pointing laws (9) and (10), from the DIGEST alone, not from the
adcs-sim code (which was read only for the scenario's assumed inputs: the start at the ascending node, the
initial attitude Ox2 = s, Ox1 = n x s / |n x s|, and, for the css* rows only, its coarse-Sun-sensor geometry:
a cube of six cosine diodes with 85 deg half-angle fields of view, whose vector adcs-sim feeds the law).

Models (all independent of adcs-sim):
  * time: UT1 = UTC, GMST by the IAU 1982 formula, Greenwich angle linear in time with omega_E (below);
  * inertial frame: mean equator and equinox of the epoch date (the paper's node longitude is "measured from
    the vernal equinox of the epoch of date"); precession over six days (0.0008 deg) and nutation ignored;
    option --node-frame gcrf puts the elements in J2000/GCRF instead (IAU 1976 precession), as adcs-sim does;
  * orbit: osculating Keplerian elements at the epoch (altitudes above R_E = 6378.137 km, as our scenario),
    propagated with J2 (default), J2..J4 zonals or Kepler; DOP853, rtol 1e-12; no drag (ballistic
    coefficient not given by the paper);
  * Sun: the Astronomical Almanac's low-precision formula (about 0.01 deg), Earth->Sun unit vector, of date;
  * field: IGRF-14 degree 13 from ppigrf (geocentric), linear in time between the epoch and epoch + 6 d;
  * density: NRLMSISE-00 from pymsis (version=0), F10.7 = 137, F10.7a = 117.09, Ap = 9 (our scenario);
  * shadow: "sunlit" = no overlap of the Earth's disc (R_E) with the Sun's disc seen from the satellite.
The environment (r, v relative to Greenwich, B, S, orbit normal n, all in Greenwich axes, and density) is
tabulated every 10 s and interpolated by cubic splines.

Integration: scipy solve_ivp DOP853, rtol 1e-10, atol 1e-13, the law continuous in time (as the paper);
or (--zoh) fixed-step RK4 at 1 s with the dipole L computed at each whole second and held for that second,
as the flight code runs it at 1 Hz.

Outputs tests/data/seed_b_eq2_reference.csv: one row per case and window (run, after_orbit_1 = t > one
Keplerian period, day1..day6) with max |omega_i| per axis (deg/s) and phi = angle(Ox2, s) mean and max,
sunlit and all samples (1 s samples).

Run: python3 scripts/gen_seed_b_reference.py            (all 42 cases, about 15 min on one core)
     python3 scripts/gen_seed_b_reference.py --cases base9,base10 --out /tmp/x.csv
Versions used: Python 3.11.7, numpy 2.4.6, scipy 1.17.1, ppigrf 2.1.0 (IGRF14.shc), pymsis 0.13.0.
"""
import argparse
import importlib.metadata
import math
import os
import sys
import time
from datetime import datetime, timedelta

import numpy as np
import ppigrf
import pymsis
import scipy
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# ---------------------------------------------------------------- constants (standard values)
MU_E = 3.986004418e14  # m^3/s^2 (EGM96 / WGS84)
R_E = 6378137.0  # m, WGS84 equatorial radius
J2, J3, J4 = 1.08262668e-3, -2.53265649e-6, -1.61962159e-6  # EGM96 unnormalised zonals
OMEGA_E = 7.2921158553e-5  # rad/s, d(GMST)/dt (Earth rate w.r.t. the mean equinox of date)
F_WGS84 = 1.0 / 298.257223563
R_SUN = 6.957e8  # m
AU = 1.495978707e11  # m
DEG = math.pi / 180.0

# ---------------------------------------------------------------- seed B parameters (DIGEST B.3)
LAM, MU_I = 0.25, 0.1
I1 = 2600.0
H_GYRO = 100.0 / I1  # I1 h = 100 N m s
R_CYL, L_CYL, S_B, Z_B, Z_C = 1.3, 5.0, 33.0, -1.0, 0.3
EPOCH = datetime(2013, 5, 5, 7, 13, 7)  # 10:13:07 Moscow decree time = UTC + 3 h
DURATION = 6 * 86400.0
HP, HA = 546.8e3, 575.2e3
INC, RAAN, ARGP = 64.87, -16.73, -124.65  # deg (ARGP = argument of latitude of the perigee)
F107, F107A, AP = 137.0, 117.09, 9.0
W0_DEG = 0.01  # omega_i(0), deg/s


def jd_of(dt):
    """Julian date of a naive UTC datetime."""
    a = (14 - dt.month) // 12
    y = dt.year + 4800 - a
    m = dt.month + 12 * a - 3
    jdn = dt.day + (153 * m + 2) // 5 + 365 * y + y // 4 - y // 100 + y // 400 - 32045
    return jdn - 0.5 + (dt.hour * 3600 + dt.minute * 60 + dt.second + dt.microsecond * 1e-6) / 86400.0


def gmst_rad(jd_ut1):
    """GMST, IAU 1982 (Aoki et al.), rad."""
    t = (jd_ut1 - 2451545.0) / 36525.0
    s = 67310.54841 + (876600.0 * 3600.0 + 8640184.812866) * t + 0.093104 * t * t - 6.2e-6 * t ** 3
    return (s % 86400.0) / 86400.0 * 2.0 * math.pi


def sun_almanac(jd):
    """Astronomical Almanac low-precision Sun: Earth->Sun unit vectors (equator/equinox of date), dist m."""
    n = jd - 2451545.0
    L = np.radians((280.460 + 0.9856474 * n) % 360.0)
    g = np.radians((357.528 + 0.9856003 * n) % 360.0)
    lam = L + np.radians(1.915) * np.sin(g) + np.radians(0.020) * np.sin(2 * g)
    eps = np.radians(23.439 - 4.0e-7 * n)
    dist = (1.00014 - 0.01671 * np.cos(g) - 0.00014 * np.cos(2 * g)) * AU
    u = np.stack([np.cos(lam), np.cos(eps) * np.sin(lam), np.sin(eps) * np.sin(lam)], axis=-1)
    return u, dist


def precession_j2000_to_mod(jd_tt):
    """IAU 1976 precession matrix, J2000 mean -> mean of date (Lieske 1977)."""
    t = (jd_tt - 2451545.0) / 36525.0
    asec = DEG / 3600.0
    zeta = (2306.2181 * t + 0.30188 * t * t + 0.017998 * t ** 3) * asec
    z = (2306.2181 * t + 1.09468 * t * t + 0.018203 * t ** 3) * asec
    th = (2004.3109 * t - 0.42665 * t * t - 0.041833 * t ** 3) * asec

    def r3(a):
        c, s = math.cos(a), math.sin(a)
        return np.array([[c, s, 0], [-s, c, 0], [0, 0, 1.0]])

    def r2(a):
        c, s = math.cos(a), math.sin(a)
        return np.array([[c, 0, -s], [0, 1.0, 0], [s, 0, c]])

    return r3(-z) @ r2(th) @ r3(-zeta)


def kepler_to_rv(a, e, i, raan, argp, nu):
    p = a * (1 - e * e)
    r = p / (1 + e * math.cos(nu))
    u = argp + nu
    cO, sO, ci, si = math.cos(raan), math.sin(raan), math.cos(i), math.sin(i)
    cu, su = math.cos(u), math.sin(u)
    rhat = np.array([cO * cu - sO * su * ci, sO * cu + cO * su * ci, su * si])
    # perpendicular in-plane unit vector (direction of increasing u)
    that = np.array([-cO * su - sO * cu * ci, -sO * su + cO * cu * ci, cu * si])
    vr = math.sqrt(MU_E / p) * e * math.sin(nu)
    vt = math.sqrt(MU_E / p) * (1 + e * math.cos(nu))
    return r * rhat, vr * rhat + vt * that


def grav_accel(r, model):
    x, y, z = r
    r2 = x * x + y * y + z * z
    rn = math.sqrt(r2)
    a = -MU_E / (r2 * rn) * np.array([x, y, z])
    if model == "kepler":
        return a
    zr = z / rn
    # J2
    k = -1.5 * J2 * MU_E * R_E ** 2 / rn ** 5
    a += k * np.array([x * (1 - 5 * zr ** 2), y * (1 - 5 * zr ** 2), z * (3 - 5 * zr ** 2)])
    if model == "j4":
        # J3
        k3 = -2.5 * J3 * MU_E * R_E ** 3 / rn ** 7
        a += k3 * np.array([x * (3 * z - 7 * z ** 3 / r2), y * (3 * z - 7 * z ** 3 / r2),
                            6 * z * z - 7 * z ** 4 / r2 - 0.6 * r2])
        # J4
        k4 = 15.0 / 8.0 * J4 * MU_E * R_E ** 4 / rn ** 7
        f = 1 - 14 * zr ** 2 + 21 * zr ** 4
        g = 5 - 70.0 / 3.0 * zr ** 2 + 21 * zr ** 4
        a += k4 * np.array([x * f, y * f, z * g])
    return a


class Env:
    """Attitude-independent environment on a 10 s grid, Greenwich axes, with cubic-spline coefficients."""

    CH = 16  # r(3) v_rel(3) B(3) S(3) n(3) rho(1)

    def __init__(self, orbit="j2", node_frame="tod", u0_deg=0.0, dt=10.0, igrf_degree=13):
        self.dt = dt
        jd0 = jd_of(EPOCH)
        self.jd0 = jd0
        self.gmst0 = gmst_rad(jd0)
        a = R_E + 0.5 * (HP + HA)
        e = (HA - HP) / (2 * R_E + HP + HA)
        nu0 = (u0_deg - ARGP) * DEG
        r0, v0 = kepler_to_rv(a, e, INC * DEG, RAAN * DEG, ARGP * DEG, nu0)
        if node_frame == "gcrf":
            p = precession_j2000_to_mod(jd0 + 67.184 / 86400.0)
            r0, v0 = p @ r0, p @ v0
        self.r0_i, self.v0_i = r0, v0
        en = v0 @ v0 / 2 - MU_E / np.linalg.norm(r0)
        self.a0 = -MU_E / (2 * en)
        self.period = 2 * math.pi * math.sqrt(self.a0 ** 3 / MU_E)
        tg = np.arange(0.0, DURATION + 2 * dt, dt)
        self.t = tg

        def f(t, y):
            return np.concatenate([y[3:], grav_accel(y[:3], orbit)])

        sol = solve_ivp(f, (0, tg[-1]), np.concatenate([r0, v0]), method="DOP853", rtol=1e-12,
                        atol=1e-6, t_eval=tg)
        ri, vi = sol.y[:3].T, sol.y[3:].T
        th = self.gmst0 + OMEGA_E * tg
        c, s = np.cos(th), np.sin(th)

        def to_g(v):  # inertial (of date) -> Greenwich components
            return np.stack([c * v[:, 0] + s * v[:, 1], -s * v[:, 0] + c * v[:, 1], v[:, 2]], axis=1)

        rg = to_g(ri)
        wxr = np.stack([-OMEGA_E * ri[:, 1], OMEGA_E * ri[:, 0], np.zeros(len(tg))], axis=1)
        vg = to_g(vi - wxr)  # velocity relative to the Greenwich frame (co-rotating atmosphere)
        hn = np.cross(ri, vi)
        ng = to_g(hn / np.linalg.norm(hn, axis=1)[:, None])
        su, sd = sun_almanac(jd0 + tg / 86400.0)
        sg = to_g(su)
        self.sun_dist = sd
        # IGRF: geocentric spherical
        rn = np.linalg.norm(rg, axis=1)
        colat = np.degrees(np.arccos(rg[:, 2] / rn))
        lon = np.degrees(np.arctan2(rg[:, 1], rg[:, 0]))
        d1 = EPOCH + timedelta(seconds=float(tg[-1]))
        br, bt, bp = ppigrf.igrf_gc(rn / 1e3, colat, lon, [EPOCH, d1], max_degree=igrf_degree)
        w = (tg / tg[-1])
        br = br[0] + (br[1] - br[0]) * w
        bt = bt[0] + (bt[1] - bt[0]) * w
        bp = bp[0] + (bp[1] - bp[0]) * w
        thr, phr = np.radians(colat), np.radians(lon)
        er = rg / rn[:, None]
        et = np.stack([np.cos(thr) * np.cos(phr), np.cos(thr) * np.sin(phr), -np.sin(thr)], axis=1)
        ep = np.stack([-np.sin(phr), np.cos(phr), np.zeros(len(tg))], axis=1)
        bg = (br[:, None] * er + bt[:, None] * et + bp[:, None] * ep) * 1e-9
        # density: geodetic latitude/altitude (Bowring's iteration)
        lat_gd, alt = geodetic(rg)
        dates = np.array([np.datetime64(EPOCH) + np.timedelta64(int(round(x * 1000)), "ms") for x in tg])
        rho = pymsis.calculate(dates, lon, np.degrees(lat_gd), alt / 1e3, f107s=np.full(len(tg), F107),
                               f107as=np.full(len(tg), F107A), aps=np.full((len(tg), 7), AP),
                               version=0)[:, 0]
        self.tab = np.concatenate([rg, vg, bg, sg, ng, rho[:, None]], axis=1)
        cs = CubicSpline(tg, self.tab, axis=0)
        self.coef = np.ascontiguousarray(np.transpose(cs.c, (1, 0, 2)))  # (n-1, 4, CH)
        self.spl = cs
        self.nseg = self.coef.shape[0]
        self.psi0 = math.degrees(math.acos(float(np.dot(sg[0], ng[0]))))

    def at(self, t):
        k = int(t / self.dt)
        if k < 0:
            k = 0
        elif k >= self.nseg:
            k = self.nseg - 1
        x = t - k * self.dt
        c = self.coef[k]
        return (((c[0] * x + c[1]) * x + c[2]) * x + c[3]).tolist()

    def sunlit(self, t):
        """True where the Sun's disc is fully visible (no overlap with the Earth's disc)."""
        y = self.spl(t)
        r, s = y[:, 0:3], y[:, 9:12]
        sd = np.interp(t, self.t, self.sun_dist)
        rn = np.linalg.norm(r, axis=1)
        to_sun = s * sd[:, None] - r
        dsun = np.linalg.norm(to_sun, axis=1)
        cosang = np.einsum("ij,ij->i", -r / rn[:, None], to_sun / dsun[:, None])
        ang = np.arccos(np.clip(cosang, -1, 1))
        return ang > np.arcsin(R_E / rn) + np.arcsin(R_SUN / dsun)


def geodetic(rg):
    x, y, z = rg.T
    a = R_E
    b = a * (1 - F_WGS84)
    e2 = 1 - (b / a) ** 2
    p = np.hypot(x, y)
    lat = np.arctan2(z, p * (1 - e2))
    for _ in range(5):
        n = a / np.sqrt(1 - e2 * np.sin(lat) ** 2)
        h = p / np.cos(lat) - n
        lat = np.arctan2(z, p * (1 - e2 * n / (n + h)))
    n = a / np.sqrt(1 - e2 * np.sin(lat) ** 2)
    h = p / np.cos(lat) - n
    return lat, h


def bmat(q0, q1, q2, q3):
    """Seed B (B-u2): b_ij = cos(Sy_i, Ox_j), as printed."""
    return (q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3, 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2),
            2 * (q2 * q1 + q0 * q3), q0 * q0 + q2 * q2 - q1 * q1 - q3 * q3, 2 * (q2 * q3 - q0 * q1),
            2 * (q3 * q1 - q0 * q2), 2 * (q3 * q2 + q0 * q1), q0 * q0 + q3 * q3 - q1 * q1 - q2 * q2)


def to_body(b, v0, v1, v2):
    """Body components x_i = sum_j v_j b_ji (B-u6)."""
    return (b[0] * v0 + b[3] * v1 + b[6] * v2, b[1] * v0 + b[4] * v1 + b[7] * v2,
            b[2] * v0 + b[5] * v1 + b[8] * v2)


class Case:
    def __init__(self, name, law=9, xi=1e-3, torque="6", rate_in_law="abs", x1_sign=1.0, u0_deg=0.0,
                 gg=True, aero=True, orbit="j2", node_frame="tod", zoh=False, h_sign=1.0, w0=(W0_DEG,) * 3,
                 w0_frame="abs", splus=False, sun="exact", kd=1.0, kp=1.0, gg_scale=1.0, note=""):
        self.__dict__.update(locals())
        del self.__dict__["self"]


COS85 = math.cos(85.0 * DEG)


def env_sun_visible(e):
    """The Sun's centre above the Earth's limb (cylinder-free geometric test, Greenwich axes)."""
    r0, r1, r2 = e[0], e[1], e[2]
    rn = math.sqrt(r0 * r0 + r1 * r1 + r2 * r2)
    sn = math.sqrt(e[9] * e[9] + e[10] * e[10] + e[11] * e[11])
    cosang = -(r0 * e[9] + r1 * e[10] + r2 * e[11]) / (rn * sn)  # angle(nadir, Sun)
    return cosang < math.cos(math.asin(R_E / rn))


def law_l(case, t, y, env_vals):
    """Dipole l = L / I1 of (5) with m from (9) or (10), body components, from the state at t."""
    w1, w2, w3, q0, q1, q2, q3 = y
    e = env_vals
    b = bmat(q0, q1, q2, q3)
    B1, B2, B3 = to_body(b, e[6], e[7], e[8])
    s1, s2, s3 = to_body(b, e[9], e[10], e[11])
    if case.sun == "css85" and env_sun_visible(e):
        # adcs-sim's Sun vector in sunlight: a cube of six cosine diodes with 85 deg half-angle fields of
        # view, s = normalised (I+x - I-x, I+y - I-y, I+z - I-z): a component reads 0 when |s_i| < cos 85 deg
        c85 = COS85
        s1 = s1 if abs(s1) >= c85 else 0.0
        s2 = s2 if abs(s2) >= c85 else 0.0
        s3 = s3 if abs(s3) >= c85 else 0.0
        sn = math.sqrt(s1 * s1 + s2 * s2 + s3 * s3)
        s1, s2, s3 = s1 / sn, s2 / sn, s3 / sn
    xi = case.xi
    if case.rate_in_law == "greenwich":  # rate relative to the Greenwich frame
        w1 -= OMEGA_E * b[6]
        w2 -= OMEGA_E * b[7]
        w3 -= OMEGA_E * b[8]
    elif case.rate_in_law == "deg":  # omega fed to the law numerically in deg/s
        w1, w2, w3 = w1 / DEG, w2 / DEG, w3 / DEG
    k = (1 + LAM * MU_I) / LAM
    xd, xp = xi * case.kd, xi * xi * case.kp  # 2 xi -> 2 xi kd (damping), xi^2 -> xi^2 kp (stiffness)
    m1 = -2 * xd * w1 + xp * s3
    if case.law == 9:
        m2 = -2 * xd * k * w2
        m3 = -(2 * xd * w3 + xp * s1) / LAM
    else:
        n1, n2, n3 = to_body(b, e[12], e[13], e[14])
        c1, c2, c3 = n2 * s3 - n3 * s2, n3 * s1 - n1 * s3, n1 * s2 - n2 * s1  # n x s
        cn = math.sqrt(c1 * c1 + c2 * c2 + c3 * c3)
        sg = 1.0 if case.splus else -1.0
        sgn = sg * (1.0 if c1 >= 0 else -1.0)  # s_perp = -sign(e1 . c) c (DIGEST B.5)
        sp2, sp3 = sgn * c2 / cn, sgn * c3 / cn
        m2 = -k * (2 * xd * w2 - xp * sp3)
        m3 = -(2 * xd * w3 + xp * (s1 + sp2)) / LAM
    if case.torque == "7":
        return ("ideal", m1, m2, m3)
    bb = B1 * B1 + B2 * B2 + B3 * B3
    # l = B x m / |B|^2   (u = I1 m, L = B x u / |B|^2)
    return (B2 * m3 - B3 * m2) / bb, (B3 * m1 - B1 * m3) / bb, (B1 * m2 - B2 * m1) / bb


def rhs_eq2(case, t, y, e, l):
    """The printed equations (2)."""
    w1, w2, w3, q0, q1, q2, q3 = y
    b = bmat(q0, q1, q2, q3)
    x1, x2, x3 = to_body(b, e[0], e[1], e[2])
    v1, v2, v3 = to_body(b, e[3], e[4], e[5])
    B1, B2, B3 = to_body(b, e[6], e[7], e[8])
    r2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2]
    nu = 3 * MU_E / (r2 * r2 * math.sqrt(r2)) * case.gg_scale if case.gg else 0.0
    if case.aero:
        rho = e[15]
        p = rho * (math.pi * R_CYL ** 2 * Z_C / I1 * abs(v1) + S_B * Z_B / I1 * abs(v2)
                   + 2 * R_CYL * L_CYL * Z_C / I1 * math.sqrt(v2 * v2 + v3 * v3))
    else:
        p = 0.0
    h = H_GYRO * case.h_sign
    if l[0] == "ideal":  # (7): M_c = u, i.e. l x B replaced by m
        _, c1, c2, c3 = l
    else:
        l1, l2, l3 = l
        c1, c2, c3 = l2 * B3 - l3 * B2, l3 * B1 - l1 * B3, l1 * B2 - l2 * B1
    lm = LAM * MU_I
    dw1 = MU_I * (w2 * w3 - nu * x2 * x3) + c1
    dw2 = (1 - LAM) / (1 + lm) * (w1 * w3 - nu * x1 * x3) + LAM / (1 + lm) * (c2 + p * v3 - h * w3)
    dw3 = -(1 - LAM + lm) * (w1 * w2 - nu * x1 * x2) + LAM * (c3 - p * v2 + h * w2)
    we = OMEGA_E
    dq0 = 0.5 * (-q1 * w1 - q2 * w2 - q3 * (w3 - we))
    dq1 = 0.5 * (q0 * w1 + q2 * (w3 + we) - q3 * w2)
    dq2 = 0.5 * (q0 * w2 + q3 * w1 - q1 * (w3 + we))
    dq3 = 0.5 * (q0 * (w3 - we) + q1 * w2 - q2 * w1)
    return [dw1, dw2, dw3, dq0, dq1, dq2, dq3]


def initial_state(case, env):
    e = env.at(0.0)
    s = np.array(e[9:12])
    n = np.array(e[12:15])
    x1 = np.cross(n, s)
    x1 = case.x1_sign * x1 / np.linalg.norm(x1)
    x2 = s / np.linalg.norm(s)
    x3 = np.cross(x1, x2)
    b = np.column_stack([x1, x2, x3])  # body -> Greenwich, columns = body axes
    # Shepperd
    tr = np.trace(b)
    q0 = 0.5 * math.sqrt(max(0.0, 1 + tr))
    q1 = math.copysign(0.5 * math.sqrt(max(0.0, 1 + b[0, 0] - b[1, 1] - b[2, 2])), b[2, 1] - b[1, 2])
    q2 = math.copysign(0.5 * math.sqrt(max(0.0, 1 - b[0, 0] + b[1, 1] - b[2, 2])), b[0, 2] - b[2, 0])
    q3 = math.copysign(0.5 * math.sqrt(max(0.0, 1 - b[0, 0] - b[1, 1] + b[2, 2])), b[1, 0] - b[0, 1])
    q = np.array([q0, q1, q2, q3])
    q /= np.linalg.norm(q)
    assert np.allclose(np.array(bmat(*q)).reshape(3, 3), b, atol=1e-12)
    w = np.radians(np.array(case.w0, dtype=float))
    if case.w0_frame == "greenwich":  # given relative to Greenwich: add omega_E y3 in body axes
        w = w + OMEGA_E * b[2, :]
    return np.concatenate([w, q])


def simulate(case, env):
    y0 = initial_state(case, env)
    tg = np.arange(0.0, DURATION + 0.5, 1.0)
    t0 = time.time()
    if not case.zoh:
        def f(t, y):
            e = env.at(t)
            return rhs_eq2(case, t, y, e, law_l(case, t, y, e))

        sol = solve_ivp(f, (0.0, DURATION), y0, method="DOP853", rtol=1e-10, atol=1e-13, t_eval=tg)
        if not sol.success:
            raise RuntimeError(sol.message)
        y = sol.y.T
        nfev = sol.nfev
    else:
        # RK4 at 1 s, the dipole L (or ideal torque) of the whole second held from its start
        y = np.empty((len(tg), 7))
        yk = list(y0)
        y[0] = yk
        nfev = 0
        for k in range(len(tg) - 1):
            t = float(k)
            ek = env.at(t)
            lk = law_l(case, t, yk, ek)
            k1 = rhs_eq2(case, t, yk, ek, lk)
            ya = [a + 0.5 * d for a, d in zip(yk, k1)]
            em = env.at(t + 0.5)
            k2 = rhs_eq2(case, t + 0.5, ya, em, lk)
            ya = [a + 0.5 * d for a, d in zip(yk, k2)]
            k3 = rhs_eq2(case, t + 0.5, ya, em, lk)
            ya = [a + d for a, d in zip(yk, k3)]
            k4 = rhs_eq2(case, t + 1.0, ya, env.at(t + 1.0), lk)
            yk = [a + (d1 + 2 * d2 + 2 * d3 + d4) / 6.0 for a, d1, d2, d3, d4 in zip(yk, k1, k2, k3, k4)]
            y[k + 1] = yk
            nfev += 4
    cpu = time.time() - t0
    return tg, y, nfev, cpu


def stats(case, env, tg, y):
    w = np.degrees(np.abs(y[:, 0:3]))
    q = y[:, 3:7]
    qn = np.linalg.norm(q, axis=1)
    b = np.array(bmat(q[:, 0], q[:, 1], q[:, 2], q[:, 3]))  # (9, N)
    e2 = b[[1, 4, 7]].T / (qn ** 2)[:, None]
    s = env.spl(tg)[:, 9:12]
    s = s / np.linalg.norm(s, axis=1)[:, None]
    phi = np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", e2, s), -1, 1)))
    lit = env.sunlit(tg)
    # (B-u12): alpha1 positive east, alpha2 positive north, from the Greenwich components S of s
    sh = np.hypot(s[:, 0], s[:, 1])
    a1 = np.degrees(np.arcsin(np.clip((e2[:, 1] * s[:, 0] - e2[:, 0] * s[:, 1]) / sh, -1, 1)))
    a2 = np.degrees(np.arcsin(np.clip(e2[:, 2] * sh - s[:, 2] * (e2[:, 0] * s[:, 0] + e2[:, 1] * s[:, 1]) / sh,
                                      -1, 1)))
    wins = [("run", tg >= 0), ("after_orbit_1", tg > env.period)]
    for d in range(6):
        wins.append((f"day{d + 1}", (tg >= 86400 * d) & (tg < 86400 * (d + 1) + (1 if d == 5 else 0))))
    rows = []
    for name, m in wins:
        ml = m & lit
        rows.append(dict(window=name, w1=w[m, 0].max(), w2=w[m, 1].max(), w3=w[m, 2].max(),
                         wmax=w[m].max(), phi_mean_lit=phi[ml].mean(), phi_max_lit=phi[ml].max(),
                         phi_mean_all=phi[m].mean(), phi_max_all=phi[m].max(), a1_mean=a1[m].mean(),
                         a1_std=a1[m].std(), a2_mean=a2[m].mean(), a2_std=a2[m].std(),
                         loss_mean=100 * (1 - np.cos(np.radians(phi[ml]))).mean()))
    return rows, float(np.abs(qn - 1).max())


CASES = [
    Case("base9", law=9, note="paper's printed (2),(5),(6),(9); xi = 1e-3"),
    Case("base10", law=10, note="paper's printed (2),(5),(6),(10); xi = 1e-3"),
    Case("zoh9", law=9, zoh=True, note="as base9, law at 1 Hz with a zero-order hold (RK4 1 s)"),
    Case("zoh10", law=10, zoh=True, note="as base10, law at 1 Hz with a zero-order hold (RK4 1 s)"),
    Case("xi5e-4_9", law=9, xi=5e-4, note="sensitivity: xi = 5e-4"),
    Case("xi5e-4_10", law=10, xi=5e-4, note="sensitivity: xi = 5e-4"),
    Case("gcrf9", law=9, node_frame="gcrf", note="node in J2000/GCRF (as adcs-sim) instead of of-date"),
    Case("gcrf10", law=10, node_frame="gcrf", note="node in J2000/GCRF (as adcs-sim) instead of of-date"),
    Case("j4_9", law=9, orbit="j4", note="orbit with J2+J3+J4 (bounds the geopotential beyond J2)"),
    Case("kepler9", law=9, orbit="kepler", note="Keplerian orbit (no J2)"),
    Case("ideal7_9", law=9, torque="7", note="ideal torque (7) M_c = u with law (9)"),
    Case("ideal7_10", law=10, torque="7", note="ideal torque (7) M_c = u with law (10)"),
    Case("nogg9", law=9, gg=False, note="no gravity-gradient torque (nu = 0)"),
    Case("noaero9", law=9, aero=False, note="no aerodynamic torque (p = 0)"),
    Case("x1neg9", law=9, x1_sign=-1.0, note="initial Ox1 = -(n x s) (the other x1 sign)"),
    Case("x1neg10", law=10, x1_sign=-1.0, note="initial Ox1 = -(n x s) (the other x1 sign)"),
    Case("relgw9", law=9, rate_in_law="greenwich", note="law fed the rate relative to Greenwich"),
    Case("degw9", law=9, rate_in_law="deg", note="law fed omega in deg/s (unit slip)"),
    Case("degw10", law=10, rate_in_law="deg", note="law fed omega in deg/s (unit slip)"),
    Case("w0zero9", law=9, w0=(0.0, 0.0, 0.0), note="omega(0) = 0"),
    Case("w0grw9", law=9, w0_frame="greenwich", note="omega(0) = 0.01 deg/s relative to Greenwich"),
    Case("u90_9", law=9, u0_deg=90.0, note="start at argument of latitude 90 deg"),
    Case("uperi9", law=9, u0_deg=ARGP, note="start at the perigee (u = -124.65 deg)"),
    Case("xi7e-4_9", law=9, xi=7e-4, note="sensitivity: xi = 7e-4"),
    Case("xi7e-4_10", law=10, xi=7e-4, note="sensitivity: xi = 7e-4"),
    Case("xi2e-3_9", law=9, xi=2e-3, note="sensitivity: xi = 2e-3"),
    Case("hneg9", law=9, h_sign=-1.0, note="gyrostatic moment along -x1 (h < 0)"),
    Case("xi6e-4_9", law=9, xi=6e-4, note="sensitivity: xi = 6e-4"),
    Case("xi6e-4_10", law=10, xi=6e-4, note="sensitivity: xi = 6e-4"),
    Case("xi5.5e-4_9", law=9, xi=5.5e-4, note="sensitivity: xi = 5.5e-4"),
    Case("xi5.5e-4_10", law=10, xi=5.5e-4, note="sensitivity: xi = 5.5e-4"),
    Case("kd05_9", law=9, kd=0.5, note="damping 2 xi -> xi only (stiffness xi^2 kept)"),
    Case("kp025_9", law=9, kp=0.25, note="stiffness xi^2 -> xi^2/4 only (damping 2 xi kept)"),
    Case("ideal7_xi5e-4_9", law=9, torque="7", xi=5e-4, note="ideal torque (7), xi = 5e-4"),
    Case("ideal7_xi5e-4_10", law=10, torque="7", xi=5e-4, note="ideal torque (7), xi = 5e-4"),
    Case("splus10", law=10, splus=True, note="s_perp with the other sign (s_perp ~ +e1 at the target)"),
    Case("gg1of3_9", law=9, gg_scale=1.0 / 3.0, note="gravity term nu = mu_E/r^5 (the factor 3 dropped)"),
    Case("cssxi5e-4_9", law=9, sun="css85", node_frame="gcrf", xi=5e-4,
         note="as css9 with xi = 5e-4 (adcs-sim's ξ-halved run)"),
    Case("css9", law=9, sun="css85", node_frame="gcrf",
         note="as adcs-sim: law fed adcs-sim's coarse-Sun-sensor vector in sunlight (85 deg FOV), node GCRF"),
    Case("css10", law=10, sun="css85", node_frame="gcrf",
         note="as adcs-sim: law fed adcs-sim's coarse-Sun-sensor vector in sunlight (85 deg FOV), node GCRF"),
    Case("gcrfzoh9", law=9, node_frame="gcrf", zoh=True,
         note="as adcs-sim with perfect knowledge: exact Sun, node GCRF, law at 1 Hz with a zero-order hold"),
    Case("gcrfzoh10", law=10, node_frame="gcrf", zoh=True,
         note="as adcs-sim with perfect knowledge: exact Sun, node GCRF, law at 1 Hz with a zero-order hold"),
    Case("csszoh9", law=9, sun="css85", node_frame="gcrf", zoh=True, note="as css9 with the 1 Hz hold"),
    Case("csszoh10", law=10, sun="css85", node_frame="gcrf", zoh=True, note="as css10 with the 1 Hz hold"),
]

COLS = ["case", "law", "xi_per_s", "window", "max_w1_deg_s", "max_w2_deg_s", "max_w3_deg_s",
        "max_axis_deg_s", "phi_mean_sunlit_deg", "phi_max_sunlit_deg", "phi_mean_all_deg", "phi_max_all_deg",
        "alpha1_mean_deg", "alpha1_std_deg", "alpha2_mean_deg", "alpha2_std_deg", "power_loss_mean_sunlit_pct"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", default="all")
    ap.add_argument("--out", default=os.path.join(ROOT, "tests/data/seed_b_eq2_reference.csv"))
    args = ap.parse_args()
    sel = CASES if args.cases == "all" else [c for c in CASES if c.name in args.cases.split(",")]
    envs = {}
    out_rows, notes = [], []
    for c in sel:
        key = (c.orbit, c.node_frame, c.u0_deg)
        if key not in envs:
            t0 = time.time()
            envs[key] = Env(orbit=c.orbit, node_frame=c.node_frame, u0_deg=c.u0_deg)
            print(f"env {key}: {time.time() - t0:.1f} s, psi0 = {envs[key].psi0:.3f} deg, "
                  f"T = {envs[key].period:.1f} s", file=sys.stderr)
        env = envs[key]
        tg, y, nfev, cpu = simulate(c, env)
        rows, qerr = stats(c, env, tg, y)
        r = rows[1]
        print(f"{c.name:12s} nfev {nfev:8d} {cpu:6.1f} s |q|-1 {qerr:.1e}  after orbit 1: w "
              f"{r['w1']:.4f} {r['w2']:.4f} {r['w3']:.4f}  phi lit mean {rows[0]['phi_mean_lit']:.2f} "
              f"max {rows[0]['phi_max_lit']:.2f}", file=sys.stderr)
        notes.append(f"# {c.name}: {c.note}; |Q|-1 max {qerr:.1e}")
        for r in rows:
            out_rows.append([c.name, c.law, f"{c.xi:g}", r["window"]] +
                            [f"{r[k]:.5f}" for k in ["w1", "w2", "w3", "wmax"]] +
                            [f"{r[k]:.3f}" for k in ["phi_mean_lit", "phi_max_lit", "phi_mean_all",
                                                     "phi_max_all", "a1_mean", "a1_std", "a2_mean", "a2_std",
                                                     "loss_mean"]])
    env0 = next(iter(envs.values()))
    with open(args.out, "w") as f:
        f.write("# Seed B six-day Sun-pointing run: independent integration of the paper's printed eqs. (2)\n")
        f.write("# generated by scripts/gen_seed_b_reference.py (Python %s, numpy %s, scipy %s, ppigrf %s, "
                "pymsis %s)\n" % (sys.version.split()[0], np.__version__, scipy.__version__,
                                  importlib.metadata.version("ppigrf"),
                                  pymsis.__version__))
        f.write("# epoch 2013-05-05T07:13:07 UTC, 6 d; lambda 0.25, mu 0.1, I1 2600, I1 h 100 N m s; "
                "hp/ha 546.8/575.2 km (R_E 6378.137), i 64.87, node -16.73 (of date), argp -124.65 deg;\n")
        f.write("# start at the ascending node unless stated; IGRF-14 deg 13 (ppigrf); NRLMSISE-00 (pymsis) "
                "F10.7 137, F10.7a 117.09, Ap 9; AA low-precision Sun; GMST IAU 1982, UT1 = UTC;\n")
        f.write("# Ox2 = s, Ox1 = n x s/|n x s|, omega_i(0) = 0.01 deg/s absolute; law continuous, DOP853 "
                "rtol 1e-10 unless zoh (RK4 1 s, dipole held 1 s); s_perp = -sign(e1.c) c, c = n x s/|n x s|\n")
        f.write(f"# psi(s, orbit normal) at the epoch = {env0.psi0:.3f} deg (paper 128.95); Keplerian "
                f"period {env0.period:.1f} s; windows: run, after_orbit_1 (t > one period), day1..day6;\n")
        f.write("# rates = max |omega_i| (absolute, body axes); phi = angle(Ox2, Earth->Sun), 1 s samples, "
                "sunlit = Sun disc fully visible\n")
        for n in notes:
            f.write(n + "\n")
        f.write(",".join(COLS) + "\n")
        for r in out_rows:
            f.write(",".join(str(x) for x in r) + "\n")
    print("wrote", args.out, file=sys.stderr)


if __name__ == "__main__":
    main()
