#!/usr/bin/env python3
"""Reference apparent Sun directions from astropy (offline), for tests/tests/models_val_sun.rs.

Writes tests/data/sun_astropy.csv: 120 UTC instants over 2000-2050 with the unit vector of the apparent
geocentric Sun (astropy.coordinates.get_sun: light time, aberration, light deflection) in two frames:
* GCRS, compared with adcs_core::models::sun::sun_j2000 (J2000 mean equator/equinox; GCRS differs from
  it by the 23 mas frame bias);
* TETE (true equator, true equinox of date, IAU 2006/2000A), compared with sun::sun_tod.

Offline: IERS auto-download is disabled; GCRS and TETE of a geocentric object need no UT1 or polar
motion, and UTC->TT uses astropy's bundled leap-second table (37 s after 2017).

Requirements: pip install astropy   (tested with astropy 8.0.3, pyerfa 2.0.1.5)
Usage: python3 scripts/gen_sun_reference.py   (deterministic: rewrites the file identically)
"""
import os
import random
import warnings

from astropy.utils import iers

iers.conf.auto_download = False
iers.conf.auto_max_age = None

import astropy.units as u  # noqa: E402
from astropy.coordinates import TETE, get_sun  # noqa: E402
from astropy.time import Time  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "tests", "data", "sun_astropy.csv")


def instants():
    rng = random.Random(2050)
    out = []
    for k in range(120):
        year = 2000 + (50 * k) // 120
        month = rng.randint(1, 12)
        day = rng.randint(1, 28)
        out.append((year, month, day, rng.randint(0, 23), rng.randint(0, 59), rng.randint(0, 59)))
    out[-1] = (2050, 12, 31, 12, 0, 0)
    return out


def unit(c):
    x, y, z = c.cartesian.xyz.value
    n = (x * x + y * y + z * z) ** 0.5
    return x / n, y / n, z / n


def main():
    warnings.simplefilter("ignore")
    rows = []
    for (y, mo, d, h, mi, s) in instants():
        t = Time("%04d-%02d-%02dT%02d:%02d:%02d" % (y, mo, d, h, mi, s), scale="utc")
        sun = get_sun(t)
        gx, gy, gz = unit(sun)
        tx, ty, tz = unit(sun.transform_to(TETE(obstime=t)))
        rows.append("%04d,%02d,%02d,%02d,%02d,%02d,%.15f,%.15f,%.15f,%.15f,%.15f,%.15f,%.3f" % (
            y, mo, d, h, mi, s, gx, gy, gz, tx, ty, tz, sun.distance.to_value(u.m)))
    with open(OUT, "w", newline="\n") as f:
        f.write("# astropy get_sun (apparent, geocentric), offline; unit vectors in GCRS and TETE; UTC\n")
        f.write("year,month,day,hour,minute,second,gcrs_x,gcrs_y,gcrs_z,tete_x,tete_y,tete_z,distance_m\n")
        f.write("\n".join(rows) + "\n")


if __name__ == "__main__":
    main()
