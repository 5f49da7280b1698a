//! Rigid-body kinematics: lab-frame position and orientation of the swimmer,
//! integrated in time from the force-free velocities.
//!
//! State: lab position `r` of the body centre, unit quaternion `q` of the
//! swimmer frame in the lab frame (a swimmer-frame vector `v` has lab
//! components `q v q*`), and the tail phase `ψ` relative to the body:
//!
//! ```text
//! dr/dt = q U q*,   dq/dt = ½ q ⊗ (0, Ω_b),   dψ/dt = ω_m,
//! ```
//! with `U`, `Ω_b` (swimmer frame) and `ω_m` from the force-free solve.

pub mod brownian;
pub mod brownian_wall;
pub mod integrator;
pub mod trajectory;

pub use integrator::{DormandPrince, Stats, Tolerances};
pub use trajectory::{
    Sample, Sampling, State, Trajectory, TrajectoryOptions, simulate, simulate_from,
    simulate_loaded,
};
