//! Reference frames: J2000/GCRF ↔ ECEF, seed A trajectory frame, seed B CZ frame, LVLH.
