#!/usr/bin/env python3
"""Reference IGRF-14 field values from ppigrf, for tests/tests/models_val_igrf.rs.

Writes tests/data/igrf_ppigrf.csv: 60 points spanning latitudes (±89.5°), longitudes, geodetic heights
0–1000 km and dates 2000-01-01 .. 2030-01-01 (UTC), with the field in geodetic NED (ppigrf.igrf) and in
geocentric spherical components (ppigrf.igrf_gc at the geocentric point ppigrf itself converted to).

Requirements: pip install ppigrf==2.1.0   (pulls numpy, pandas)
Usage: python3 scripts/gen_igrf_reference.py   (deterministic: rewrites the file identically)
"""
import datetime as dt
import os
import random

import numpy as np
import ppigrf

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "tests", "data", "igrf_ppigrf.csv")


def points():
    rng = random.Random(20240414)
    t0 = dt.datetime(2000, 1, 1)
    span = int((dt.datetime(2030, 1, 1) - t0).total_seconds())
    pts = [
        # Fixed corners: table endpoints, poles (near), equator, surface and 1000 km.
        (dt.datetime(2000, 1, 1), 0.0, 0.0, 0.0),
        (dt.datetime(2030, 1, 1), 45.0, 90.0, 1000.0),
        (dt.datetime(2025, 1, 1), 89.5, -120.0, 500.0),
        (dt.datetime(2012, 7, 1, 6), -89.5, 30.0, 0.0),
        (dt.datetime(2020, 1, 1), -30.0, -60.0, 550.0),
        (dt.datetime(2029, 12, 31, 23, 59, 59), 10.0, 179.9, 200.0),
    ]
    while len(pts) < 60:
        t = t0 + dt.timedelta(seconds=rng.randrange(span))
        lat = round(rng.uniform(-89.5, 89.5), 4)
        lon = round(rng.uniform(-180.0, 180.0), 4)
        h = round(rng.uniform(0.0, 1000.0), 3)
        pts.append((t, lat, lon, h))
    return pts


def main():
    rows = []
    for t, lat, lon, h in points():
        be, bn, bu = (float(np.ravel(x)[0]) for x in ppigrf.igrf(lon, lat, h, t))
        theta, r, _, _ = ppigrf.ppigrf.geod2geoc(np.array([lat]), np.array([h]), np.array([0.0]), np.array([0.0]))
        theta, r = float(theta[0]), float(r[0])
        br, bt, bp = (float(np.ravel(x)[0]) for x in ppigrf.igrf_gc(r, theta, lon, t))
        rows.append(
            "%04d,%02d,%02d,%02d,%02d,%02d,%.4f,%.4f,%.3f,%.6f,%.6f,%.6f,%.9f,%.12f,%.6f,%.6f,%.6f"
            % (t.year, t.month, t.day, t.hour, t.minute, t.second, lat, lon, h, bn, be, -bu,
               r, theta, br, bt, bp)
        )
    header = ("year,month,day,hour,minute,second,lat_gd_deg,lon_deg,h_km,b_north_nt,b_east_nt,b_down_nt,"
              "r_km,colat_deg,b_r_nt,b_theta_nt,b_phi_nt")
    with open(OUT, "w", newline="\n") as f:
        f.write("# IGRF-14 reference from ppigrf 2.1.0 (scripts/gen_igrf_reference.py); geodetic NED and\n")
        f.write("# geocentric (r, theta, phi) components in nT; dates UTC; heights above WGS-84.\n")
        f.write(header + "\n")
        f.write("\n".join(rows) + "\n")


if __name__ == "__main__":
    main()
