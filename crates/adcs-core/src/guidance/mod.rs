//! Guidance: seed A's quintic quaternion programs, inverse dynamics, re-planning and Fourier programs.
