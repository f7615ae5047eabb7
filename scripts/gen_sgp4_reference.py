#!/usr/bin/env python3
"""SGP4 reference states from python-sgp4, for tests/tests/models_val_sgp4.rs.

Writes tests/data/sgp4_tles.txt (the TLEs, two lines each) and tests/data/sgp4_python.csv (TEME position
km and velocity km/s every 10 min over one day after each TLE epoch), with python-sgp4's default model:
Satrec.twoline2rv (WGS-72, opsmode 'i').

TLEs: (0) an ISS-like element set; (1) a seed-B-like orbit constructed here: perigee 546.8 km, apogee
575.2 km above the WGS-72 equatorial radius, inclination 64.87 deg; (2) a 700 km sun-synchronous orbit.

Requirements: pip install sgp4   (tested with sgp4 2.27)
Usage: python3 scripts/gen_sgp4_reference.py   (deterministic: rewrites the files identically)
"""
import math
import os

from sgp4.api import Satrec, WGS72
from sgp4.earth_gravity import wgs72

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TLE_OUT = os.path.join(ROOT, "tests", "data", "sgp4_tles.txt")
CSV_OUT = os.path.join(ROOT, "tests", "data", "sgp4_python.csv")


def checksum(line68):
    return str(sum(int(c) if c.isdigit() else (1 if c == "-" else 0) for c in line68) % 10)


def tle(norad, epoch_yy, epoch_day, bstar_field, inc, raan, ecc, argp, ma, n_rev_day, rev=1):
    l1 = "1 %05dU 24001A   %02d%012.8f  .00001000  00000-0 %8s 0  999" % (
        norad, epoch_yy, epoch_day, bstar_field)
    l2 = "2 %05d %8.4f %8.4f %07d %8.4f %8.4f %11.8f%5d" % (
        norad, inc, raan, round(ecc * 1e7), argp, ma, n_rev_day, rev)
    assert len(l1) == 68 and len(l2) == 68, (len(l1), len(l2))
    return l1 + checksum(l1), l2 + checksum(l2)


def mean_motion_rev_day(perigee_km, apogee_km):
    re, mu = wgs72.radiusearthkm, wgs72.mu
    a = re + 0.5 * (perigee_km + apogee_km)
    ecc = (apogee_km - perigee_km) / (2.0 * a)
    n = math.sqrt(mu / a ** 3) * 86400.0 / (2.0 * math.pi)
    return n, ecc


def tles():
    out = [(
        "1 25544U 98067A   24001.50000000  .00016717  00000-0  30306-3 0  9999",
        "2 25544  51.6416 247.4627 0006703 130.5360 325.0288 15.49815361432607",
    )]
    n, ecc = mean_motion_rev_day(546.8, 575.2)
    out.append(tle(90001, 25, 100.25, " 15000-3", 64.87, 120.0, ecc, 90.0, 10.0, n))
    n, ecc = mean_motion_rev_day(695.0, 705.0)
    out.append(tle(90002, 30, 200.75, " 50000-4", 98.19, 300.0, ecc, 45.0, 200.0, n))
    return out


def main():
    rows = []
    with open(TLE_OUT, "w", newline="\n") as f:
        for k, (l1, l2) in enumerate(tles()):
            f.write(l1 + "\n" + l2 + "\n")
            sat = Satrec.twoline2rv(l1, l2, WGS72)
            assert sat.error == 0
            for i in range(0, 145):
                t = 10.0 * i
                e, r, v = sat.sgp4_tsince(t)
                assert e == 0, (k, t, e)
                rows.append("%d,%.1f,%.9f,%.9f,%.9f,%.12f,%.12f,%.12f" % ((k, t) + tuple(r) + tuple(v)))
    with open(CSV_OUT, "w", newline="\n") as f:
        f.write("# python-sgp4 Satrec.twoline2rv(WGS72), sgp4_tsince; TEME; TLEs in sgp4_tles.txt\n")
        f.write("tle,tsince_min,x_km,y_km,z_km,vx_kmps,vy_kmps,vz_kmps\n")
        f.write("\n".join(rows) + "\n")


if __name__ == "__main__":
    main()
