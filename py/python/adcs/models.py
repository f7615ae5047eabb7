"""Environment models (``adcs_core::models``), vectorised over epochs and points (f64).

Epochs are UTC seconds since 2000-01-01 12:00:00 UTC (J2000), a scalar or an array broadcast against the
points.

* :func:`igrf_field_ecef`: IGRF-14 main field (tesla) in ECEF at ECEF positions (m), degree 1–13.
* :func:`sun_j2000`: apparent Sun direction (unit vector) in the J2000 frame.
* :func:`sun_distance_m`: Earth–Sun distance (m).
"""

from adcs._adcs import models_igrf_field_ecef as igrf_field_ecef
from adcs._adcs import models_sun_distance_m as sun_distance_m
from adcs._adcs import models_sun_j2000 as sun_j2000

__all__ = ["igrf_field_ecef", "sun_distance_m", "sun_j2000"]
