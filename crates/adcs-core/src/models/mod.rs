//! Onboard reference models: IGRF-14 geomagnetic field, Sun direction and eclipse, orbit source.
