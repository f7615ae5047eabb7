"""Environment models, vectorised over epochs and points (f64).

Epochs are UTC seconds since 2000-01-01 12:00:00 UTC (J2000), a scalar or an array broadcast against the
points; :func:`igrf_field_ecef`, :func:`sun_j2000` and :func:`sun_distance_m` also take a ``datetime``,
``date``, ``np.datetime64`` (scalar or array) or ISO string, converted by :func:`adcs.time.epoch_utc_s`
(a datetime64 is never read as its raw count).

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

Sources: seed A is Barinova et al., *Features of dynamics and some problems of attitude control of
nanosatellites in low orbits*, Giroskopiya i Navigatsiya 31(3), 2023 (sections and equations as numbered in
the project's DIGEST).
"""

from adcs._adcs import BoxAero, Sgp4
from adcs._adcs import models_atmosphere_density_ecef as atmosphere_density_ecef
from adcs._adcs import models_exponential_density as exponential_density
from adcs._adcs import models_gravity_gradient_torque_b as gravity_gradient_torque_b
from adcs._adcs import models_magnetic_torque_b as magnetic_torque_b
from adcs._adcs import models_nrlmsise00_density as nrlmsise00_density
from adcs._adcs import models_us1976_density as us1976_density

from typing import Any

from adcs import _adcs
from adcs.time import epoch_utc_s as _epoch


def igrf_field_ecef(epoch_utc_s: Any, r_ecef_m: Any, degree: int = 13) -> Any:
    """IGRF-14 main field (T, ECEF, (..., 3)) at ECEF positions ``r_ecef_m`` (m) and ``epoch_utc_s`` (see
    the module doc), to ``degree`` 1–13; errors name the argument (a position in km names ``r_ecef_m``)."""
    return _adcs.models_igrf_field_ecef(_epoch(epoch_utc_s, name="epoch_utc_s"), r_ecef_m, degree)


def sun_j2000(epoch_utc_s: Any) -> Any:
    """Apparent Sun direction (unit, J2000) at ``epoch_utc_s``: (3,) or (N, 3)."""
    return _adcs.models_sun_j2000(_epoch(epoch_utc_s, name="epoch_utc_s"))


def sun_distance_m(epoch_utc_s: Any) -> Any:
    """Earth–Sun distance (m) at ``epoch_utc_s``: a float or an array."""
    return _adcs.models_sun_distance_m(_epoch(epoch_utc_s, name="epoch_utc_s"))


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
