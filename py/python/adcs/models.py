"""Environment models, vectorised over epochs and points (f64).

Epochs are UTC seconds since 2000-01-01 12:00:00 UTC (J2000), a scalar or an array broadcast against the
points.

Flight models (``adcs_core::models``):

* :func:`igrf_field_ecef`: IGRF-14 main field (tesla) in ECEF at ECEF positions (m), degree 1–13.
* :func:`sun_j2000`: apparent Sun direction (unit vector) in the J2000 frame; :func:`sun_distance_m`.
* :class:`Sgp4`: the flight SGP4 (``models::sgp4_near_earth``, near-Earth: period below 225 min) from a
  TLE parsed by ``models::orbit_source::Tle``: TEME, J2000 and ECEF states over times.

Truth models of the simulator (``adcs_sim``):

* :func:`exponential_density` (Vallado Table 8-4), :func:`us1976_density` (US Standard Atmosphere 1976) by
  altitude; :func:`nrlmsise00_density` by day, UT, geodetic position and space weather;
  :func:`atmosphere_density_ecef` any of the three at ECEF positions.
* :func:`gravity_gradient_torque_b` (``3μ/r³ r̂ × J r̂``), :class:`BoxAero` (seed A's box drag and torque),
  :func:`magnetic_torque_b` (``L × B``).
"""

from adcs._adcs import BoxAero, Sgp4
from adcs._adcs import models_atmosphere_density_ecef as atmosphere_density_ecef
from adcs._adcs import models_exponential_density as exponential_density
from adcs._adcs import models_gravity_gradient_torque_b as gravity_gradient_torque_b
from adcs._adcs import models_igrf_field_ecef as igrf_field_ecef
from adcs._adcs import models_magnetic_torque_b as magnetic_torque_b
from adcs._adcs import models_nrlmsise00_density as nrlmsise00_density
from adcs._adcs import models_sun_distance_m as sun_distance_m
from adcs._adcs import models_sun_j2000 as sun_j2000
from adcs._adcs import models_us1976_density as us1976_density

__all__ = [
    "BoxAero",
    "Sgp4",
    "atmosphere_density_ecef",
    "exponential_density",
    "gravity_gradient_torque_b",
    "igrf_field_ecef",
    "magnetic_torque_b",
    "nrlmsise00_density",
    "sun_distance_m",
    "sun_j2000",
    "us1976_density",
]
