//! # heliswim
//!
//! Kinematics of two-link helical micro/nano-swimmers (a rigid axisymmetric
//! body joined by a rotary motor to a rigid helical tail), after
//! A. F. Tabak & S. Yesilyurt, *Improved kinematic models for two-link helical
//! micro/nano-swimmers* (IEEE T-RO, 2014; "the paper" below).
//!
//! ## Data flow
//! ```text
//! config (schema, presets) ─► problem::Problem ─► geometry::Swimmer ─► hydro::Hydrodynamics
//!         (RFT, improved RFT, boundary integral: one solve per period, or time stepping in a channel)
//!     ─► swim::solve (force-free, DOF mask, actuation) ─► kinematics::simulate (DP5(4)),
//!        kinematics::brownian (thermal noise on the rigid mobility, ensembles)
//!     ─► analysis (period averages, net motion, calibration, HI coefficients, studies, sweeps,
//!        surrogate, diffusion statistics) ─► app (one report per command) ─► output (CSV, plots, VTK, HTML)
//! ```
//!
//! Every model yields the 12×12 grand resistance of body and tail at a
//! configuration (tail phase, position, orientation); one force-free solver
//! and one integrator serve all models.
//!
//! ## The seam and the layers
//! The seam is [`hydro::Hydrodynamics::resistance`]: a model (classic RFT,
//! improved RFT, the boundary integral in free space, a channel or above a
//! wall, the wall table) answers only "what is the grand resistance at this
//! configuration?" (a body of revolution's resistance, [`hydro::revolution`],
//! feeds the RFT models' body block; [`hydro::Hydrodynamics::force_free`] is
//! an optional faster route to the same motion). Everything else is built on
//! it, in layers that only look down:
//!
//! * [`config`] — the input schema (one struct per TOML table, a doc per key;
//!   [`config::schema`] is its JSON Schema) and the presets;
//! * [`problem`] — a validated [`problem::Problem`] and the model factory;
//! * [`geometry`], [`hydro`] — the swimmer's shape and the models;
//! * [`swim`], [`external`] — the force balance: fluid wrench plus external
//!   loads (magnets, fields, gravity) equal zero, the motor law between body
//!   and tail;
//! * [`kinematics`] — the integrators (DP5(4), Euler–Maruyama ensembles);
//! * [`analysis`] — period averages, calibration, HI coefficients, sweeps,
//!   step-out, steering, design searches (no I/O);
//! * [`app`] — one function per command, returning a typed report
//!   (`Serialize`) — and [`output`] (CSV, plots, VTK, HTML), which takes plain
//!   series;
//! * the fronts — the `heliswim` binary and the Python package — parse, call
//!   one [`app`] function, print or convert.
//!
//! ## Example
//! ```
//! use heliswim::analysis::period_average;
//! use heliswim::config::presets;
//! use heliswim::problem::Problem;
//!
//! let problem = Problem::from_config(&presets::get("e-coli-minicell")?.config, None)?;
//! let model = problem.rft_model()?;
//! let avg = period_average(&model, &problem.actuation, &problem.dofs, 64)?;
//! // Body-first swimming toward −x at roughly 15 µm/s (SI units).
//! assert!(avg.velocity.x < -1.0e-5 && avg.velocity.x > -2.0e-5);
//! # Ok::<(), heliswim::Error>(())
//! ```
//!
//! ## Conventions (used everywhere)
//! * **Swimmer frame**: origin at the body centre, `x` along the body's
//!   symmetry axis, the tail on the `+x` side; its centerline starts on the
//!   axis at `x₀ = D_x/2 + gap + r_t` (round tube ends; `D_x/2 + gap` for
//!   flat ends, [`geometry::TubeEnd`]). All swimmer-frame velocities, forces and
//!   torques are expressed in this frame; torques and angular velocities are
//!   about its origin.
//! * **Lab frame**: coincides with the swimmer frame at `t = 0`; the
//!   orientation is a unit quaternion mapping swimmer to lab components.
//! * **Handedness**: eq. (4), `P = [x, B cos(ψ + h k s), B sin(ψ + h k s)]`,
//!   `h = −1` left-handed (the paper's), `+1` right-handed.
//! * **Actuation**: the tail turns about `+x` at `ω = 2πf` (positive `f` =
//!   counter-clockwise seen from the tail end looking toward the body).
//!   `frame = "lab"` prescribes the tail's spin in the lab (the paper's CFD,
//!   eq. 12; default), `"body"` prescribes the motor rate relative to the body
//!   (the paper's RFT, eq. 8). See [`swim`].
//!   With a left-handed tail and `f > 0` the swimmer moves body-first, toward `−x`
//!   (`U_x < 0`), and the body counter-rotates (`Ω_x < 0`).
//! * **Signs**: "force on the body" is the force the fluid exerts on the body;
//!   a resistance `R` gives `F = −R·U`. The motor torque is the torque the
//!   motor exerts on the tail about `+x`; the motor power is that torque times
//!   the motor rate, and equals the power dissipated in the fluid.
//! * **Walls**: a `[wall]` is fixed in the lab frame; its normal points from
//!   the wall into the fluid, its distance is from the body centre at
//!   `t = 0`. Turning about the normal is positive counter-clockwise seen
//!   from the fluid side; a drift `> 0` moves away from the wall
//!   ([`analysis::wall`]).
//! * **Flow fields**: `flow` velocities are the fluid's (lab frame) unless
//!   the swimmer frame is asked for; a single-layer density is the force per
//!   area the surface exerts on the fluid (the traction on it is minus that).
//! * **Thermal noise**: `[thermal]` gives `kT` (or a temperature in K for SI
//!   numbers); the noise moves the six rigid degrees of freedom with the
//!   motor rate held, body-frame covariance `2 kT M Δt`
//!   ([`kinematics::brownian`]). Diffusion coefficients are length²/time and
//!   rad²/time; the swimmer axis `e` is the swimmer frame's `+x` in the lab.
//! * **Units**: any consistent system (SI or dimensionless). Angular
//!   velocities are rad/s (rad per time unit) internally; values in Hz are
//!   labelled so. Plots scale axes to readable units ([`output::units`]).

#![warn(missing_docs)]

pub mod alloc;
pub mod analysis;
pub mod app;
pub mod config;
pub mod control;
pub mod error;
pub mod external;
pub mod geometry;
pub mod hydro;
pub mod kinematics;
pub mod output;
pub mod parallel;
pub mod problem;
pub mod quadrature;
pub mod swim;

pub use error::{Error, Result};

/// Clear the upper halves of the vector registers (`vzeroupper`) if the
/// CPU has AVX. heliswim is compiled for baseline x86-64 (SSE); on a thread
/// where faer's AVX-512 kernels left the upper register state dirty, SSE
/// code runs several times slower (measured: meshing the E. coli minicell
/// after a solve took 1.4 s instead of 0.2 s). Called at the start of the
/// parallel tasks of meshing, assembly and the fast solve.
#[doc(hidden)]
#[inline]
pub fn zeroupper() {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the instruction exists (AVX detected) and only clears
            // register state that no live value occupies here.
            unsafe { std::arch::x86_64::_mm256_zeroupper() }
        }
    }
}
