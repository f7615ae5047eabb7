//! The seeds' analysis tools (std, built on the simulator's truth models): seed B's periodic solutions,
//! seed A's equilibria, design tools, optimal programs and identification.
//!
//! Seed B's analysis method (DIGEST B.4 and B.7): the reduced gyrostat model, the frozen-frame system (2′)
//! on one revolution, its periodic solutions with the boundary conditions (11) by shooting, their
//! multipliers and degree of stability `σ = −ln ρ / T` (B-u17), the approximation of the six-day run
//! revolution by revolution, and families of periodic solutions over the node longitude (Figs. 13–16).
//!
//! * [`gyrostat_reduced`]: eqs. (3), (4), (B-u7)–(B-u11), the periodic solution of (4).
//! * [`frozen_system`]: (2′) with everything that must be frozen for exact periodicity.
//! * [`monodromy`]: the variational equations (B-u13)–(B-u15), the monodromy matrix, σ.
//! * [`shooting`]: the 7×6 system (B-u16) solved by SVD.
//! * [`run_nodes`]: the six-day run's states at its ascending nodes, and the periodic solution of each
//!   revolution against the run.
//! * [`families`]: continuation over the ascending-node longitude.
//!
//! Seed A's passive-motion analysis (DIGEST A.5–A.6):
//!
//! * [`equilibria`]: the closed-form relative equilibria of Tables 3 and 4, (A-u5)–(A-u9).
//! * [`equilibria_model`]: the relative motion under gravity gradient + box aerodynamics (+ gyrostat).
//! * [`equilibria_stability`]: the 6×6 linearisation, eigenvalues, stable / marginal / unstable.
//! * [`equilibria_solver`]: every relative equilibrium by multi-start Newton on the rotation group.
//! * [`dominance`]: aerodynamic against gravity-gradient torque over altitude and static margin (Fig. 2).
//!
//! Seed A's design tools (DIGEST A.7–A.9):
//!
//! * [`probabilistic`]: Monte Carlo of the maximum axis deviation after separation, the required margin.
//! * [`resonance`]: the resonance relations of Table 5 and the critical spin (A-u10).
//! * [`resonance_detect`]: resonance passages found in a passive run.
//! * [`tle_history`]: the attitude regime from a TLE history's ballistic coefficients.
//! * [`tle_history_synth`]: a synthetic decaying element history to test it on.
//!
//! Seed A's optimisation tools (DIGEST A.12, A.13):
//!
//! * [`differential_evolution`]: seeded, thread-count-independent differential evolution on a box.
//! * [`fourier_optimal`]: energy-optimal Fourier programs (18) minimising (17), the m ladder of Table 6.
//! * [`fourier_optimal_polish`]: bounded Nelder–Mead refinement after the DE.
//! * [`least_squares`]: bounded Levenberg–Marquardt with a central-difference Jacobian and covariance.
//! * [`identification`]: the on-board model `b = [W, U, P, K, Q]` from logged telemetry (A.13, (19)).
//! * [`identification_study`]: the SamSat-QB50-like study scored against truth.
//! * [`flight_model`]: the identified model into the flight configuration, the program re-planned.

pub mod differential_evolution;
pub mod dominance;
pub mod equilibria;
pub mod equilibria_model;
pub mod equilibria_solver;
pub mod equilibria_stability;
pub mod families;
pub mod flight_model;
pub mod fourier_optimal;
pub mod fourier_optimal_polish;
pub mod frozen_system;
pub mod gyrostat_reduced;
pub mod identification;
pub mod identification_study;
pub mod least_squares;
pub mod monodromy;
pub mod probabilistic;
pub mod resonance;
pub mod resonance_detect;
pub mod run_nodes;
pub mod shooting;
pub mod tle_history;
pub mod tle_history_synth;
