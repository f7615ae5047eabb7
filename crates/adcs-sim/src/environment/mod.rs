//! Environment models: geomagnetic field, Sun and eclipse, atmosphere.
