#!/usr/bin/env python3
"""SGP4 reference states from python-sgp4 (Vallado's C++ SGP4, WGS-72), for adcs-sim.

Writes tests/data/sim_sgp4_python.csv (TEME, km and km/s), read by tests/tests/sim_env_orbit.rs.
Run:  python3 scripts/gen_sim_sgp4.py   (sgp4 2.27)
"""
import os
from sgp4.api import Satrec, WGS72

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
L1 = "1 25544U 98067A   20194.88612269 -.00002218  00000-0 -31515-4 0  9992"
L2 = "2 25544  51.6461 221.2784 0001413  89.1723 280.4612 15.49507896236008"
sat = Satrec.twoline2rv(L1, L2, WGS72)
with open(os.path.join(root, "tests/data/sim_sgp4_python.csv"), "w") as f:
    f.write("# python sgp4 %s (WGS72, improved mode) TEME states for the TLE below\n" % __import__("sgp4").__version__)
    f.write("# " + L1 + "\n# " + L2 + "\n")
    f.write("# minutes,x_km,y_km,z_km,vx_km_s,vy_km_s,vz_km_s\n")
    for minutes in [0.0, 10.0, 45.5, 92.0, 360.0, 720.0, 1440.0, 2880.0, 4320.0]:
        e, r, v = sat.sgp4_tsince(minutes)
        assert e == 0
        f.write(f"{minutes},{r[0]:.9f},{r[1]:.9f},{r[2]:.9f},{v[0]:.12f},{v[1]:.12f},{v[2]:.12f}\n")
print("ok")
