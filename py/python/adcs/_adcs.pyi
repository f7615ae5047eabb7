# Type stubs of the Rust extension `adcs._adcs` (py/src/). Checked against the built module by
# py/tests/test_stubs.py (mypy.stubtest): every public name there must be declared here, with the same
# parameters.
#
# Shapes: a quaternion is (..., 4) scalar first (w, x, y, z); a vector (..., 3); a matrix (..., 3, 3);
# leading axes broadcast with numpy's rules. Units SI, angles in radians.

from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

from typing_extensions import final

import numpy as np
from numpy.typing import ArrayLike, NDArray

from adcs.types import (
    FourierRun,
    FourierStep,
    GyroMonitorOutput,
    InverseDynamicsOutput,
    MagMonitorOutput,
    MekfOutput,
    OrbitStates,
    Precision,
    ProgramPoints,
    QuestResult,
    ReplanOutput,
    RodDriveOutput,
    RodMonitorOutput,
    TleElements,
    TrackingOutput,
    TriadResult,
)
from adcs.time import EpochLike

__all__ = [
    "ParamTable",
    "analysis_ballistic_history",
    "analysis_critical_spin",
    "analysis_deviation_distribution",
    "analysis_find_resonance_passages",
    "analysis_required_margin",
    "analysis_resonance_relations",
    "analysis_spin_decay_run",
    "params_info",
    "__version__",
    "AdcsError",
    "ConfigError",
    "InputError",
    "ScenarioError",
    "SimulationError",
    "quat_from_wxyz",
    "quat_multiply",
    "quat_conjugate",
    "quat_rotate",
    "quat_elementary_x",
    "quat_elementary_y",
    "quat_elementary_z",
    "quat_shortest",
    "quat_error_quat",
    "quat_angle",
    "quat_phi",
    "quat_phi_from_dcm",
    "quat_qdot",
    "quat_rate_from_qdot",
    "quat_is_valid",
    "propagate_exp_rotation",
    "propagate_propagate",
    "propagate_propagate_rotating_frame",
    "propagate_integrate",
    "dcm_from_quat",
    "dcm_seed_a_b",
    "dcm_to_quat",
    "seed_a_to_quat",
    "seed_a_from_quat",
    "seed_a_b_matrix",
    "wrap_pi",
    "seed_b_to_quat",
    "seed_b_from_quat",
    "seed_b_a_matrix",
    "vector_saturate_box",
    "vector_saturate_norm",
    "AttitudePropagator",
    "DipoleCommand",
    "Bdot",
    "sim_run",
    "analysis_periodic_orbit",
    "analysis_families",
    "analysis_equilibria",
    "analysis_dominance_map",
    "CAMPAIGN_MAX_RUNS",
    "MAX_DURATION_S",
    "campaign_columns",
    "campaign_header",
    "campaign_check",
    "campaign_rows",
    "campaign_local",
    "campaign_verify",
    "campaign_stats",
    "sim_scenario_names",
    "sim_scenario_text",
    "sim_mode_names",
    "frames_ecef_from_geodetic",
    "frames_geodetic_from_ecef",
    "frames_dcm_ecef_from_eci",
    "frames_q_i_lvlh",
    "frames_q_i_cz",
    "analysis_optimize_fourier",
    "analysis_identify",
    "analysis_flight_model",
    "analysis_replan_fourier",
    "sim_monte_carlo",
    "control_status_bits",
    "control_avanzini_giulietti_gain",
    "actuation_allocate",
    "Mekf",
    "estimation_triad",
    "estimation_quest",
    "QuaternionFeedback",
    "Bcross",
    "SunPointingSeedB",
    "SafeSunSpin",
    "control_pd_gains",
    "control_sun_perp_b",
    "models_igrf_field_ecef",
    "models_sun_j2000",
    "models_sun_distance_m",
    "BdotBangBang",
    "Phase",
    "TimeSharing",
    "control_time_sharing_gate",
    "MomentumManagement",
    "RodDrive",
    "RodMonitor",
    "MagMonitor",
    "GyroMonitor",
    "Quintic",
    "GgAeroModel",
    "InverseDynamics",
    "Replan",
    "FourierProgram",
    "guidance_orbit_rate_b",
    "models_exponential_density",
    "models_us1976_density",
    "models_nrlmsise00_density",
    "models_atmosphere_density_ecef",
    "models_gravity_gradient_torque_b",
    "models_magnetic_torque_b",
    "Sgp4",
    "BoxAero",
    "FlightInput",
    "sim_run_fsw",
]

__version__: str

_FloatArray = NDArray[np.float64]

class AdcsError(Exception): ...
class ConfigError(AdcsError, ValueError):
    field: str
    allowed: Optional[str]
    kind: str

class InputError(AdcsError, ValueError): ...
class ScenarioError(AdcsError, ValueError):
    field: Optional[str]

class SimulationError(AdcsError, RuntimeError): ...

# quat
def quat_from_wxyz(q: ArrayLike) -> _FloatArray: ...
def quat_multiply(q_ab: ArrayLike, q_bc: ArrayLike) -> _FloatArray: ...
def quat_conjugate(q: ArrayLike) -> _FloatArray: ...
def quat_rotate(q_ab: ArrayLike, v_b: ArrayLike) -> _FloatArray: ...
def quat_elementary_x(angle: ArrayLike) -> _FloatArray: ...
def quat_elementary_y(angle: ArrayLike) -> _FloatArray: ...
def quat_elementary_z(angle: ArrayLike) -> _FloatArray: ...
def quat_shortest(q: ArrayLike) -> _FloatArray: ...
def quat_error_quat(q_ref: ArrayLike, q: ArrayLike) -> _FloatArray: ...
def quat_angle(q: ArrayLike) -> Union[float, _FloatArray]: ...
def quat_phi(q_required: ArrayLike, q_actual: ArrayLike) -> Union[float, _FloatArray]: ...
def quat_phi_from_dcm(a_out: ArrayLike) -> Union[float, _FloatArray]: ...
def quat_qdot(q: ArrayLike, omega_b: ArrayLike) -> _FloatArray: ...
def quat_rate_from_qdot(q: ArrayLike, qdot: ArrayLike) -> _FloatArray: ...
def quat_is_valid(q: ArrayLike) -> Union[bool, NDArray[np.bool_]]: ...

# propagate
def propagate_exp_rotation(theta: ArrayLike) -> _FloatArray: ...
def propagate_propagate(q: ArrayLike, omega_b: ArrayLike, dt_s: ArrayLike) -> _FloatArray: ...
def propagate_propagate_rotating_frame(
    q: ArrayLike, omega_b: ArrayLike, omega_f_f: ArrayLike, dt_s: ArrayLike
) -> _FloatArray: ...
def propagate_integrate(q0: ArrayLike, omega_b: ArrayLike, dt_s: float) -> _FloatArray: ...

# dcm
def dcm_from_quat(q: ArrayLike) -> _FloatArray: ...
def dcm_seed_a_b(q_ob: ArrayLike) -> _FloatArray: ...
def dcm_to_quat(m: ArrayLike) -> _FloatArray: ...

# angles_seed_a
def seed_a_to_quat(psi: ArrayLike, alpha_n: ArrayLike, phi: ArrayLike) -> _FloatArray: ...
def seed_a_from_quat(q_ob: ArrayLike) -> Tuple[_FloatArray, Union[int, NDArray[np.int64]]]: ...
def seed_a_b_matrix(psi: ArrayLike, alpha_n: ArrayLike, phi: ArrayLike) -> _FloatArray: ...
def wrap_pi(x: ArrayLike) -> Union[float, _FloatArray]: ...

# angles_seed_b
def seed_b_to_quat(gamma: ArrayLike, delta: ArrayLike, beta: ArrayLike) -> _FloatArray: ...
def seed_b_from_quat(q_zb: ArrayLike) -> Tuple[_FloatArray, Union[bool, NDArray[np.bool_]]]: ...
def seed_b_a_matrix(gamma: ArrayLike, delta: ArrayLike, beta: ArrayLike) -> _FloatArray: ...

# vector
def vector_saturate_box(v: ArrayLike, limit: ArrayLike) -> _FloatArray: ...
def vector_saturate_norm(v: ArrayLike, limit: ArrayLike) -> _FloatArray: ...

@final
class AttitudePropagator:
    def __new__(
        cls, dt_s: float, q0: Optional[ArrayLike] = None, *, precision: Precision = "f64"
    ) -> AttitudePropagator: ...
    def step(self, omega_b: ArrayLike) -> bool: ...
    def reset(self) -> None: ...
    @property
    def q(self) -> _FloatArray: ...
    @property
    def dt_s(self) -> float: ...
    @property
    def precision(self) -> Precision: ...
    @property
    def steps(self) -> int: ...

# control / actuation (adcs_core::control, adcs_core::actuation)
def control_status_bits() -> dict[str, int]: ...
def control_avanzini_giulietti_gain(
    orbit_rate_rad_s: float, geomag_inclination_rad: float, j_min_kgm2: float
) -> float: ...
def actuation_allocate(
    torque_b_nm: ArrayLike,
    b_field_b_t: Optional[ArrayLike],
    max_dipole_b_am2: ArrayLike,
    min_field_t: float,
) -> DipoleCommand: ...
@final
class DipoleCommand:
    def __new__(cls, dipole_b_am2: ArrayLike, status: int = 0) -> DipoleCommand: ...
    @property
    def dipole_b_am2(self) -> _FloatArray: ...
    @property
    def status(self) -> int: ...

@final
class Bdot:
    def __new__(
        cls,
        gain_nms: float,
        max_dipole_b_am2: ArrayLike,
        min_field_t: float,
        dt_s: float,
        filter_tau_s: float = 0.0,
        max_gap_samples: int = 0,
        *,
        precision: Precision = "f64",
    ) -> Bdot: ...
    def step(self, b_field_b_t: Optional[ArrayLike]) -> DipoleCommand: ...
    def reset(self) -> None: ...
    @property
    def bdot_b_t_s(self) -> _FloatArray: ...
    @property
    def gain_nms(self) -> float: ...
    @property
    def precision(self) -> Precision: ...

def sim_run(
    kind: str,
    text: str,
    out: Optional[str] = None,
    duration_s: Optional[float] = None,
    seed: Optional[int] = None,
    keep_series: bool = True,
    mc_run: Optional[Tuple[int, int]] = None,
) -> Tuple[str, Dict[str, NDArray[Any]], Optional[str]]: ...
CAMPAIGN_MAX_RUNS: int
MAX_DURATION_S: float

def campaign_columns() -> List[Tuple[str, str]]: ...
def campaign_header() -> str: ...
def campaign_check(kind: str, text: str, seed: Optional[int] = None, duration_s: Optional[float] = None) -> int: ...
def campaign_rows(
    kind: str,
    text: str,
    indices: Sequence[int],
    seed: Optional[int] = None,
    duration_s: Optional[float] = None,
) -> List[Tuple[int, str]]: ...
def campaign_local(
    kind: str,
    text: str,
    indices: Sequence[int],
    on_row: Callable[[int, str], object],
    seed: Optional[int] = None,
    duration_s: Optional[float] = None,
    threads: Optional[int] = None,
) -> int: ...
def campaign_verify(
    kind: str,
    text: str,
    lines: Sequence[str],
    runs: int,
    seed: Optional[int] = None,
    duration_s: Optional[float] = None,
) -> List[int]: ...
def campaign_stats(
    time_to_1deg_s: Sequence[float],
    simulated_s: Sequence[float],
    final_rate_deg_s: Sequence[float],
    requested: int,
) -> str: ...

def sim_scenario_names() -> list[str]: ...
def sim_scenario_text(name: str) -> Tuple[str, str]: ...
def sim_mode_names() -> list[Tuple[int, str]]: ...

# frames (py/src/frames.rs)
def frames_ecef_from_geodetic(lat_rad: ArrayLike, lon_rad: ArrayLike, alt_m: ArrayLike) -> _FloatArray: ...
def frames_geodetic_from_ecef(r_ecef_m: ArrayLike) -> _FloatArray: ...
def frames_dcm_ecef_from_eci(epoch_utc_s: ArrayLike, gmst_only: bool = False) -> _FloatArray: ...
def frames_q_i_lvlh(r_i_m: ArrayLike, v_i_m_s: ArrayLike) -> _FloatArray: ...
def frames_q_i_cz(r_i_m: ArrayLike, v_i_m_s: ArrayLike) -> _FloatArray: ...

# analysis (seed B periodic solutions, py/src/analysis.rs)
def analysis_periodic_orbit(
    law: str,
    epoch_utc: Tuple[int, int, int, int, int, float],
    r_i_m: Optional[ArrayLike] = None,
    v_i_m_s: Optional[ArrayLike] = None,
    q_guess_wxyz: Optional[Sequence[float]] = None,
    omega_guess_b: Optional[ArrayLike] = None,
    xi_per_s: float = 1e-3,
    node_longitude_deg: Optional[float] = None,
) -> Dict[str, Any]: ...
def analysis_families(
    law: str,
    epoch_utc: Tuple[int, int, int, int, int, float],
    longitudes_deg: Sequence[float],
    xi_per_s: float = 1e-3,
) -> Dict[str, Any]: ...
def analysis_optimize_fourier(
    duration_s: float = 300.0,
    max_torque_nm: float = 1e-05,
    dt_s: float = 0.5,
    m_start: int = 2,
    m_step: int = 2,
    m_max: int = 8,
    delta_e: float = 0.03,
    phi_tol_deg: float = 1.0,
    omega_tol_deg_s: float = 0.01,
    width_factor: float = 1.5,
    generations: int = 400,
    population_per_dim: int = 3,
    population_min: int = 40,
    seed: int = 14,
    parallel: bool = True,
    polish_evaluations: int = 60000,
) -> Dict[str, Any]: ...
def analysis_identify(
    mcap_path: str,
    scenario_kind: str,
    scenario_text: str,
    observables: str = "magnetometer",
    t_max_s: Optional[float] = None,
    de_window_s: Optional[float] = None,
    seed: Optional[int] = None,
) -> Dict[str, Any]: ...
def analysis_flight_model(
    scenario_kind: str,
    scenario_text: str,
    estimate: Sequence[float],
) -> Dict[str, Any]: ...
def analysis_replan_fourier(
    scenario_kind: str,
    scenario_text: str,
    max_iterations: int = 12,
) -> Dict[str, Any]: ...

# analysis (seed A resonances, probabilistic design, TLE history, py/src/analysis_seed_a_design.rs)
def analysis_critical_spin(
    k_res: float,
    precession: str,
    jx_kgm2: float,
    jn_kgm2: float,
    s_x_m2: float,
    dx_m: float,
    altitude_m: Optional[float] = None,
    q_pa: Optional[float] = None,
    c0: float = 2.2,
    m_nk: float = ...,
) -> Optional[float]: ...
def analysis_resonance_relations(
    asymmetries: Sequence[str], sat_class: str = "square"
) -> Dict[str, Any]: ...
def analysis_find_resonance_passages(
    t_s: Sequence[float],
    alpha_rad: Sequence[float],
    phi_rad: Sequence[float],
    spin_rad_s: Sequence[float],
    window_s: float,
    jump_ratio: float = 2.0,
    lookback: int = 3,
    amplitude_floor_rad: float = ...,
) -> Dict[str, Any]: ...
def analysis_deviation_distribution(
    stabilisation: str,
    inertia_kgm2: Sequence[float],
    edges_m: Sequence[float],
    cp_offset_b_m: Sequence[float],
    density_kg_m3: float,
    altitude_m: float,
    rates: Sequence[Tuple[str, float]],
    window_s: float,
    dt_s: float,
    runs: int,
    seed: int,
    x_rad: Sequence[float],
    confidence: float = 0.95,
    c0: float = 2.2,
) -> Dict[str, Any]: ...
def analysis_required_margin(
    stabilisation: str,
    inertia_kgm2: Sequence[float],
    edges_m: Sequence[float],
    cp_offset_b_m: Sequence[float],
    density_kg_m3: float,
    altitude_m: float,
    rates: Sequence[Tuple[str, float]],
    window_s: float,
    dt_s: float,
    runs: int,
    seed: int,
    parameter: str,
    values: Sequence[float],
    probability: float,
    admissible_rad: float,
    levels: Sequence[float],
    c0: float = 2.2,
) -> Dict[str, Any]: ...
def analysis_ballistic_history(
    text: str,
    mass_kg: float,
    edges_m: Sequence[float],
    c_d: float = 2.2,
    min_interval_s: float = 43200.0,
    points_per_rev: int = 72,
    atmosphere: str = "us1976",
) -> Dict[str, Any]: ...
def analysis_spin_decay_run(
    inertia_kgm2: Sequence[float],
    edges_m: Sequence[float],
    cp_offset_b_m: Sequence[float],
    density_kg_m3: float,
    altitude_m: float,
    spin0_rad_s: float,
    spin_decay_s: float,
    duration_s: float,
    alpha0_rad: float = 0.0,
    dt_s: float = 1.0,
    sample_s: float = 2.0,
    c0: float = 2.2,
) -> Dict[str, Any]: ...

# analysis (seed A equilibria and dominance map, py/src/analysis_seed_a.rs)
def analysis_equilibria(
    inertia_kgm2: ArrayLike,
    dims_m: ArrayLike,
    cp_offset_b_m: ArrayLike,
    altitude_m: float,
    density_kg_m3: Optional[float] = None,
    c0: float = 2.2,
    h_internal_b_nms: Optional[ArrayLike] = None,
    starts: int = 4096,
) -> Dict[str, Any]: ...
def analysis_dominance_map(
    mass_kg: float,
    dims_m: ArrayLike,
    altitudes_m: Sequence[float],
    margins: Sequence[float],
    atmosphere: str = "us1976",
    factor: float = 10.0,
    c0: float = 2.2,
) -> Dict[str, Any]: ...

# estimation
_Observation = Tuple[ArrayLike, ArrayLike, float]

def estimation_triad(
    first: _Observation,
    second: _Observation,
    min_separation_rad: float = 0.01,
    min_norm: float = 1e-12,
    *,
    precision: Precision = "f64",
) -> TriadResult: ...
def estimation_quest(
    vectors: Sequence[Optional[_Observation]],
    max_iterations: int = 5,
    min_separation_rad: float = 0.01,
    min_norm: float = 1e-12,
    *,
    precision: Precision = "f64",
) -> QuestResult: ...

@final
class Mekf:
    def __new__(
        cls,
        *,
        dt_s: float,
        arw_rad_sqrt_s: float,
        rrw_rad_s_sqrt_s: float,
        p0_att_rad: float,
        p0_bias_rad_s: float,
        gate_nis: float,
        max_cov_trace: float,
        max_bias_rad_s: float,
        gyro_range_rad_s: float,
        max_consecutive_rejections: int,
        precision: Precision = "f64",
    ) -> Mekf: ...
    def step(
        self,
        gyro_b: Optional[ArrayLike],
        vectors: Optional[Sequence[Optional[_Observation]]] = None,
        fallback_q_ib: Optional[ArrayLike] = None,
    ) -> MekfOutput: ...
    def reset(self) -> None: ...
    @property
    def initialized(self) -> bool: ...
    @property
    def covariance(self) -> _FloatArray: ...
    @property
    def precision(self) -> Precision: ...

# laws
@final
class QuaternionFeedback:
    def __new__(
        cls,
        inertia_b_kgm2: ArrayLike,
        kp: ArrayLike,
        kd: ArrayLike,
        max_torque_b_nm: ArrayLike,
        dt_s: float,
        ki: Optional[ArrayLike] = None,
        integral_limit_s: Optional[ArrayLike] = None,
        *,
        gyroscopic: bool = True,
        feedforward: bool = True,
        precision: Precision = "f64",
    ) -> QuaternionFeedback: ...
    def step(
        self,
        q_ib: Optional[ArrayLike],
        omega_ib_b: Optional[ArrayLike],
        q_ir: Optional[ArrayLike] = None,
        omega_ir_r: Optional[ArrayLike] = None,
        omega_dot_ir_r: Optional[ArrayLike] = None,
    ) -> TrackingOutput: ...
    def reset(self) -> None: ...
    @property
    def integral_s(self) -> _FloatArray: ...
    @property
    def precision(self) -> Precision: ...

def control_pd_gains(
    inertia_diag_kgm2: ArrayLike, omega_n_rad_s: ArrayLike, zeta: ArrayLike
) -> Tuple[_FloatArray, _FloatArray]: ...

@final
class Bcross:
    def __new__(
        cls,
        gain_nms: float,
        max_dipole_b_am2: ArrayLike,
        min_field_t: float,
        *,
        precision: Precision = "f64",
    ) -> Bcross: ...
    def step(
        self, omega_ib_b: Optional[ArrayLike], b_field_b_t: Optional[ArrayLike]
    ) -> DipoleCommand: ...
    @property
    def precision(self) -> Precision: ...

@final
class SunPointingSeedB:
    def __new__(
        cls,
        lambda_: float,
        mu: float,
        xi_per_s: float,
        i1_kgm2: float,
        law: int,
        max_dipole_b_am2: ArrayLike,
        min_field_t: float,
        *,
        precision: Precision = "f64",
    ) -> SunPointingSeedB: ...
    def step(
        self,
        sun_b: Optional[ArrayLike],
        omega_ib_b: Optional[ArrayLike],
        b_field_b_t: Optional[ArrayLike],
        sun_perp_b: Optional[ArrayLike] = None,
    ) -> Tuple[DipoleCommand, _FloatArray]: ...
    @property
    def law(self) -> int: ...
    @property
    def precision(self) -> Precision: ...

def control_sun_perp_b(
    orbit_normal_b: ArrayLike, sun_b: ArrayLike, min_sin2: float = 1e-4
) -> Optional[_FloatArray]: ...

@final
class SafeSunSpin:
    def __new__(
        cls,
        inertia_diag_kgm2: ArrayLike,
        spin_axis: str,
        spin_rate_rad_s: float,
        k_n_per_s: float,
        k_p_per_s: float,
        max_dipole_b_am2: ArrayLike,
        min_field_t: float,
        *,
        precision: Precision = "f64",
    ) -> SafeSunSpin: ...
    def step(
        self,
        omega_ib_b: Optional[ArrayLike],
        sun_b: Optional[ArrayLike],
        b_field_b_t: Optional[ArrayLike],
    ) -> DipoleCommand: ...
    @property
    def h_ref_b_nms(self) -> _FloatArray: ...
    @property
    def precision(self) -> Precision: ...

# models
def models_igrf_field_ecef(
    epoch_utc_s: ArrayLike, r_ecef_m: ArrayLike, degree: int = 13
) -> _FloatArray: ...
def models_sun_j2000(epoch_utc_s: ArrayLike) -> _FloatArray: ...
def models_sun_distance_m(epoch_utc_s: ArrayLike) -> Union[float, _FloatArray]: ...

# more control laws (py/src/control.rs)
@final
class BdotBangBang:
    def __new__(
        cls,
        max_dipole_b_am2: ArrayLike,
        min_field_t: float,
        on_threshold_t_s: float,
        off_threshold_t_s: float,
        dt_s: float,
        filter_tau_s: float = 0.0,
        max_gap_samples: int = 0,
        *,
        precision: Precision = "f64",
    ) -> BdotBangBang: ...
    def step(self, b_field_b_t: Optional[ArrayLike]) -> DipoleCommand: ...
    def reset(self) -> None: ...
    @property
    def switch(self) -> Tuple[int, int, int]: ...
    @property
    def bdot_b_t_s(self) -> _FloatArray: ...
    @property
    def precision(self) -> Precision: ...

@final
class Phase:
    def __new__(cls, torquers_enabled: bool, sample_clean: bool) -> Phase: ...
    @property
    def torquers_enabled(self) -> bool: ...
    @property
    def sample_clean(self) -> bool: ...

@final
class TimeSharing:
    def __new__(
        cls, period_steps: int, off_steps: int, fsw_dt_s: float, *, precision: Precision = "f64"
    ) -> TimeSharing: ...
    def step(self) -> Phase: ...
    def steps(self, n: int) -> Tuple[NDArray[np.bool_], NDArray[np.bool_]]: ...
    def reset(self) -> None: ...
    @property
    def step_in_cycle(self) -> int: ...
    @property
    def sample_interval_s(self) -> float: ...
    @property
    def precision(self) -> Precision: ...

def control_time_sharing_gate(phase: Phase, command: DipoleCommand) -> DipoleCommand: ...

@final
class MomentumManagement:
    def __new__(
        cls,
        gain_per_s: float,
        h_ref_b_nms: ArrayLike,
        max_dipole_b_am2: ArrayLike,
        min_field_t: float,
        *,
        precision: Precision = "f64",
    ) -> MomentumManagement: ...
    def step(
        self, h_wheels_b_nms: Optional[ArrayLike], b_field_b_t: Optional[ArrayLike]
    ) -> Tuple[DipoleCommand, _FloatArray]: ...
    @property
    def precision(self) -> Precision: ...

@final
class RodDrive:
    def __new__(
        cls, gain_am2_per_a: ArrayLike, max_current_a: ArrayLike, *, precision: Precision = "f64"
    ) -> RodDrive: ...
    def step(
        self, dipole_b_am2: ArrayLike, failed: Tuple[bool, bool, bool] = ...
    ) -> RodDriveOutput: ...
    @property
    def max_dipole_b_am2(self) -> _FloatArray: ...
    @property
    def max_current_a(self) -> _FloatArray: ...
    @property
    def precision(self) -> Precision: ...

@final
class RodMonitor:
    def __new__(
        cls,
        gain_am2_per_a: ArrayLike,
        abs_tol_a: float,
        rel_tol: float,
        persistence_cycles: int,
        *,
        precision: Precision = "f64",
    ) -> RodMonitor: ...
    def step(
        self, driven_dipole_b_am2: ArrayLike, sensed_current_a: Optional[ArrayLike] = None
    ) -> RodMonitorOutput: ...
    @property
    def failed(self) -> Tuple[bool, bool, bool]: ...
    def clear(self) -> None: ...
    @property
    def precision(self) -> Precision: ...

@final
class MagMonitor:
    def __new__(
        cls,
        abs_tol_t: float,
        rel_tol: float,
        persistence_cycles: int,
        frozen_cycles: int,
        *,
        precision: Precision = "f64",
    ) -> MagMonitor: ...
    def step(
        self, mag_b_t: Optional[ArrayLike] = None, b_ref_norm_t: Optional[float] = None
    ) -> MagMonitorOutput: ...
    @property
    def failed(self) -> bool: ...
    @property
    def fault(self) -> str: ...
    def clear(self) -> None: ...
    @property
    def precision(self) -> Precision: ...

@final
class GyroMonitor:
    def __new__(
        cls,
        dt_s: float,
        min_field_t: float,
        smoothing: float,
        abs_tol_rad_s: float,
        rel_tol: float,
        persistence_cycles: int,
        frozen_cycles: int,
        *,
        precision: Precision = "f64",
    ) -> GyroMonitor: ...
    def step(
        self,
        gyro_b_rad_s: Optional[ArrayLike] = None,
        mag_b_t: Optional[ArrayLike] = None,
        mag_pending: bool = False,
        over_range: bool = False,
    ) -> GyroMonitorOutput: ...
    @property
    def failed(self) -> bool: ...
    @property
    def fault(self) -> str: ...
    def clear(self) -> None: ...
    @property
    def precision(self) -> Precision: ...

# guidance (py/src/guidance.rs)
@final
class Quintic:
    @staticmethod
    def plan(
        q_start_ob: ArrayLike,
        q_end_ob: ArrayLike,
        t_start_s: float,
        duration_s: float,
        omega_rel_start_b: Optional[ArrayLike] = None,
        omega_dot_rel_start_b: Optional[ArrayLike] = None,
        omega_rel_end_b: Optional[ArrayLike] = None,
        omega_dot_rel_end_b: Optional[ArrayLike] = None,
        *,
        precision: Precision = "f64",
    ) -> Optional[Quintic]: ...
    @staticmethod
    def plan_from_derivatives(
        start: ArrayLike, end: ArrayLike, t_start_s: float, duration_s: float, *, precision: Precision = "f64"
    ) -> Optional[Quintic]: ...
    def evaluate(self, t_s: ArrayLike) -> Optional[ProgramPoints]: ...
    def evaluate_raw(self, t_s: ArrayLike) -> _FloatArray: ...
    def to_absolute_time(self) -> Quintic: ...
    @property
    def coeff(self) -> _FloatArray: ...
    @property
    def t_origin_s(self) -> float: ...
    @property
    def t_start_s(self) -> float: ...
    @property
    def t_end_s(self) -> float: ...
    @property
    def duration_s(self) -> float: ...
    @property
    def precision(self) -> Precision: ...

@final
class GgAeroModel:
    def __new__(
        cls,
        inertia_kgm2: ArrayLike,
        orbit_rate_rad_s: float,
        drag_force_n: float,
        lx_over_ly: float,
        lx_over_lz: float,
        cop_offset_b_m: ArrayLike,
        *,
        precision: Precision = "f64",
    ) -> GgAeroModel: ...
    def gravity_gradient_b(self, q_ob: ArrayLike) -> _FloatArray: ...
    def aero_b(self, q_ob: ArrayLike) -> _FloatArray: ...
    def torque_b(self, q_ob: ArrayLike) -> _FloatArray: ...
    @property
    def precision(self) -> Precision: ...

@final
class InverseDynamics:
    def __new__(
        cls,
        inertia_kgm2: ArrayLike,
        orbit_rate_rad_s: float,
        model: Optional[GgAeroModel] = None,
        *,
        precision: Precision = "f64",
    ) -> InverseDynamics: ...
    def torque(
        self,
        q_ob: ArrayLike,
        omega_rel_b: ArrayLike,
        omega_dot_rel_b: ArrayLike,
        t_s: Optional[ArrayLike] = None,
    ) -> Optional[InverseDynamicsOutput]: ...
    def torque_along(
        self, program: Quintic, t_s: ArrayLike
    ) -> Optional[InverseDynamicsOutput]: ...
    @property
    def precision(self) -> Precision: ...

def guidance_orbit_rate_b(q_ob: ArrayLike, orbit_rate_rad_s: ArrayLike) -> _FloatArray: ...

@final
class Replan:
    def __new__(
        cls,
        variant: int,
        n_skv: int,
        duration_s: float,
        dt_s: float,
        q_target_ob: ArrayLike,
        inertia_kgm2: ArrayLike,
        orbit_rate_rad_s: float,
        hold_kp: ArrayLike,
        hold_kd: ArrayLike,
        max_torque_b_nm: ArrayLike,
        *,
        start_acceleration: str = "previous",
        omega_rel_target_b: Optional[ArrayLike] = None,
        omega_dot_rel_target_b: Optional[ArrayLike] = None,
        handover_remaining_s: float = 0.0,
        hold_ki: Optional[ArrayLike] = None,
        hold_integral_limit_s: Optional[ArrayLike] = None,
        model: Optional[GgAeroModel] = None,
        precision: Precision = "f64",
    ) -> Replan: ...
    def step(self, q_ob: Optional[ArrayLike], omega_ib_b: Optional[ArrayLike]) -> ReplanOutput: ...
    def reset(self) -> None: ...
    @property
    def program(self) -> Optional[Quintic]: ...
    @property
    def steps(self) -> int: ...
    @property
    def segment(self) -> int: ...
    @property
    def segment_s(self) -> float: ...
    @property
    def precision(self) -> Precision: ...

@final
class FourierProgram:
    def __new__(
        cls,
        a0_b_nm: ArrayLike,
        amplitude_b_nm: ArrayLike,
        phase_b_rad: ArrayLike,
        duration_s: float,
        dt_s: float,
        max_torque_b_nm: Optional[ArrayLike] = None,
        *,
        precision: Precision = "f64",
    ) -> FourierProgram: ...
    def step(self) -> FourierStep: ...
    def run(self) -> FourierRun: ...
    def series(self, t_s: ArrayLike) -> _FloatArray: ...
    def reset(self) -> None: ...
    @property
    def energy_nms(self) -> float: ...
    @property
    def steps(self) -> int: ...
    @property
    def duration_s(self) -> float: ...
    @property
    def dt_s(self) -> float: ...
    @property
    def harmonics(self) -> int: ...
    @property
    def precision(self) -> Precision: ...

# simulator truth models (py/src/sim_models.rs); Sgp4 is the flight SGP4 (py/src/models.rs)
def models_exponential_density(alt_m: ArrayLike) -> Union[float, _FloatArray]: ...
def models_us1976_density(alt_m: ArrayLike) -> Union[float, _FloatArray]: ...
def models_nrlmsise00_density(
    day_of_year: ArrayLike,
    ut_s: ArrayLike,
    lat_rad: ArrayLike,
    lon_rad: ArrayLike,
    alt_m: ArrayLike,
    f107_sfu: float = 150.0,
    f107a_sfu: float = 150.0,
    ap: float = 4.0,
) -> Union[float, _FloatArray]: ...
def models_atmosphere_density_ecef(
    model: str,
    epoch_utc_s: ArrayLike,
    r_ecef_m: ArrayLike,
    f107_sfu: float = 150.0,
    f107a_sfu: float = 150.0,
    ap: float = 4.0,
) -> Union[float, _FloatArray]: ...
def models_gravity_gradient_torque_b(
    r_b_m: ArrayLike, inertia_b_kgm2: ArrayLike, mu_m3_s2: float = ...
) -> _FloatArray: ...
def models_magnetic_torque_b(dipole_b_am2: ArrayLike, b_field_b_t: ArrayLike) -> _FloatArray: ...

@final
class Sgp4:
    def __new__(cls, line1: str, line2: str) -> Sgp4: ...
    def state_teme_minutes(self, minutes: ArrayLike) -> Optional[OrbitStates]: ...
    def state_teme(self, epoch_utc_s: EpochLike) -> Optional[OrbitStates]: ...
    def state_j2000(self, epoch_utc_s: EpochLike) -> Optional[OrbitStates]: ...
    def state_ecef(self, epoch_utc_s: EpochLike) -> Optional[OrbitStates]: ...
    @property
    def epoch_utc_s(self) -> float: ...
    @property
    def elements(self) -> TleElements: ...

@final
class BoxAero:
    def __new__(
        cls, lx_m: float, ly_m: float, lz_m: float, c0: float = ..., r_cp_b_m: Optional[ArrayLike] = None
    ) -> BoxAero: ...
    @staticmethod
    def square(
        s_x_m2: float, k_s: float, c0: float = ..., r_cp_b_m: Optional[ArrayLike] = None
    ) -> BoxAero: ...
    def area_ratio(self, v_hat_b: ArrayLike) -> Union[float, _FloatArray]: ...
    def force_b(self, rho_kg_m3: ArrayLike, v_rel_b_m_s: ArrayLike) -> _FloatArray: ...
    def torque_b(self, rho_kg_m3: ArrayLike, v_rel_b_m_s: ArrayLike) -> _FloatArray: ...
    @property
    def c0(self) -> float: ...
    @property
    def s_x_m2(self) -> float: ...
    @property
    def lx_over_ly(self) -> float: ...
    @property
    def lx_over_lz(self) -> float: ...
    @property
    def r_cp_b_m(self) -> _FloatArray: ...

@final
class ParamTable:
    def __new__(cls) -> ParamTable: ...
    def __getitem__(self, key: Union[int, str], /) -> float: ...
    def set(self, key: Union[int, str], value: float) -> None: ...
    @property
    def values(self) -> _FloatArray: ...
    def to_bytes(self) -> bytes: ...
    @staticmethod
    def from_bytes(data: bytes) -> ParamTable: ...
    def validate(self, precision: Precision = "f32") -> None: ...
    def __eq__(self, value: object, /) -> bool: ...
    def __len__(self) -> int: ...

def params_info() -> list[Dict[str, Any]]: ...

# fsw_py (py/src/fsw_py.rs)
@final
class FlightInput:
    @property
    def t_s(self) -> float: ...
    @property
    def mag_b_t(self) -> _FloatArray: ...
    @property
    def gyro_b_rad_s(self) -> _FloatArray: ...
    @property
    def css_currents(self) -> _FloatArray: ...
    @property
    def r_i_m(self) -> _FloatArray: ...
    @property
    def v_i_m_s(self) -> _FloatArray: ...
    @property
    def rods_failed(self) -> NDArray[np.bool_]: ...
    @property
    def q_ib_true(self) -> Optional[_FloatArray]: ...
    @property
    def omega_ib_b_true_rad_s(self) -> Optional[_FloatArray]: ...
    @property
    def mode(self) -> Optional[str]: ...
    @property
    def q_est_ib(self) -> Optional[_FloatArray]: ...
    @property
    def omega_est_b_rad_s(self) -> Optional[_FloatArray]: ...
    @property
    def bias_est_b_rad_s(self) -> Optional[_FloatArray]: ...
    @property
    def attitude_valid(self) -> Optional[bool]: ...
    @property
    def builtin_dipole_b_am2(self) -> Optional[_FloatArray]: ...
    @property
    def builtin_torque_b_nm(self) -> Optional[_FloatArray]: ...

def sim_run_fsw(
    kind: str,
    text: str,
    fsw: Callable[[FlightInput], Any],
    mixed: bool,
    out: Optional[str] = None,
    duration_s: Optional[float] = None,
    seed: Optional[int] = None,
    keep_series: bool = True,
) -> Tuple[str, Dict[str, NDArray[Any]], Optional[str]]: ...
