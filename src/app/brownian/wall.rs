//! `heliswim brownian` next to a wall: the wall table model's ensembles
//! ([`crate::kinematics::brownian_wall`] for the equations) and their
//! near-wall statistics — fates, escape probability, time in the table,
//! height and pitch histograms, the radii of the circles walkers swim.

use super::{BrownianPart, BrownianReport, BrownianRequest, Prediction};
use crate::app::{Loaded, Progress, check_cancel};
use crate::error::{Error, Result};
use crate::hydro::Configuration;
use crate::hydro::bem::PlaneWall;
use crate::hydro::wall_table::{Cell, WallPose};
use crate::kinematics::brownian::{Ensemble, centre_of_mobility};
use crate::kinematics::brownian_wall::{
    Fate, Floor, Motion, WallBrownian, WallEnsemble, WallEnsembleOptions, run,
};
use crate::problem::Thermal;
use nalgebra::{UnitQuaternion, Vector3};
use serde::Serialize;

/// A value and its standard error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Estimate {
    /// The value.
    pub value: f64,
    /// Its standard error.
    pub error: f64,
}

/// A histogram: `edges` (`bins + 1`) and the fraction of samples per bin.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Histogram {
    /// Bin edges.
    pub edges: Vec<f64>,
    /// Fraction of the samples in each bin (sums to 1).
    pub fraction: Vec<f64>,
}

/// The circles' radii over the first `walkers` walkers (a convergence row).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RadiusRow {
    /// Walkers used (the first of the ensemble).
    pub walkers: usize,
    /// Of which turned enough to have a radius.
    pub turning: usize,
    /// Median radius (length).
    pub median: f64,
    /// Mean radius and its standard error.
    pub mean: Estimate,
}

/// Near-wall statistics of an ensemble.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NearWall {
    /// Walkers still in the table at the end.
    pub running: usize,
    /// Walkers that rose above the table's top.
    pub escaped: usize,
    /// Walkers that came closer to the wall than the table resolves.
    pub reached_wall: usize,
    /// Walkers whose pitch left the table's range.
    pub pitch_range: usize,
    /// Fraction escaped by the end (binomial standard error).
    pub escape_probability: Estimate,
    /// Fraction that reached the wall by the end.
    pub wall_probability: Estimate,
    /// Mean time a walker stayed in the table (the run's end for the
    /// running ones: a lower bound when any are running).
    pub residence_time: Estimate,
    /// Mean time to reach the wall, over the walkers that did.
    pub time_to_wall: Option<Estimate>,
    /// Body-centre heights above the wall over every walker's samples
    /// while in the table.
    pub height: Histogram,
    /// Pitches (rad; `> 0`: the tail end toward the wall).
    pub pitch: Histogram,
    /// Radius of each walker's circle along the wall: the distance it
    /// swam along the wall over its net turn of heading (walkers that
    /// turned by more than 0.5 rad), quantiles 10/50/90 %.
    pub radius_quantiles: Option<[f64; 3]>,
    /// The radii over the first N/4, N/2 and N walkers (convergence in
    /// the ensemble size).
    pub radius_convergence: Vec<RadiusRow>,
    /// The radii of the walkers that turned (as in `radius_quantiles`),
    /// sorted ascending.
    pub radii: Vec<f64>,
    /// Each walker's fate.
    pub fates: Vec<Fate>,
    /// When each walker stopped (the run's end for the running ones).
    pub end_times: Vec<f64>,
}

/// Run `heliswim brownian` with a `[wall]` and the wall table model.
pub fn brownian(
    input: &Loaded,
    req: &BrownianRequest,
    progress: &dyn Progress,
) -> Result<BrownianReport> {
    if req.model != "wall-table" {
        return Err(Error::input(
            "model",
            format!(
                "near a wall the Brownian ensemble needs the wall table model (`--model wall-table` with [model] table = …): its derivatives give the drift kT ∇·M; `{}` has no wall (RFT) or would need a boundary-integral solve per step",
                req.model
            ),
        ));
    }
    let mut config = input.config.clone();
    config.model.kind = crate::config::ModelKind::WallTable;
    let problem = crate::app::problem_with_loads(&config)?;
    let thermal = problem.thermal.ok_or_else(|| {
        Error::input(
            "thermal",
            "the brownian command needs a [thermal] table: temperature = 293.15 (K, units = \"si\") or kT = … (the config's units)",
        )
    })?;
    let thermal = Thermal {
        seed: req.seed.unwrap_or(thermal.seed),
        ..thermal
    };
    if problem.channel.is_some() {
        return Err(Error::input(
            "channel",
            "the wall table is of a swimmer above a plane wall alone; a [channel] with it is not modelled (remove one of them)",
        ));
    }
    if req.mesh.is_some() {
        return Err(Error::input(
            "mesh",
            "the wall table fixes the mesh it was built on; build a table at another mesh instead",
        ));
    }
    let motion = match req.part {
        BrownianPart::Swimmer => Motion::Swimmer(problem.actuation),
        BrownianPart::Locked => Motion::Rigid,
        BrownianPart::Body | BrownianPart::Tail => {
            return Err(Error::input(
                "part",
                "near a wall a part alone needs a table of that part alone; use swimmer or locked with the swimmer's table",
            ));
        }
    };
    let table = problem.wall_table_model()?;
    let model = WallBrownian {
        table: table.table.clone(),
        wall: table.wall,
        mu: table.mu,
        motion,
        dofs: problem.dofs,
        loads: problem.loads.clone(),
        floor: Floor::Stop,
    };
    model.check()?;
    let start = Configuration::at_phase(0.0);
    let ev = model
        .evaluate(&mut Cell::default(), 0.0, &start)
        .map_err(|e| match e {
            Error::Contact(m) => Error::input(
                "wall.distance",
                format!("the start is outside the table: {m}"),
            ),
            e => e,
        })?;
    let kt = thermal.kt;
    // The start's mobility in the swimmer frame, for the defaults and the prediction.
    let q6 = {
        let mut b = crate::hydro::Matrix6::zeros();
        b.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&start.orientation.to_rotation_matrix().into_inner());
        b.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&start.orientation.to_rotation_matrix().into_inner());
        b
    };
    let m = q6.transpose() * ev.mobility * q6;
    let v = q6.transpose() * ev.velocity;
    let dr = kt * 0.5 * (m[(4, 4)] + m[(5, 5)]);
    let rate_hz = ev.motor_rate / std::f64::consts::TAU;
    let super::Schedule {
        duration,
        dt,
        steps_per_sample,
        memory,
    } = super::schedule(req, &thermal, &m, rate_hz, dr)?;
    let opts = WallEnsembleOptions {
        trajectories: req.trajectories,
        samples: req.samples,
        steps_per_sample,
        dt,
        kt,
        seed: thermal.seed,
        tumble_rate: thermal.tumble_rate,
        drift: true,
        start,
    };
    progress.begin(
        req.trajectories as u64,
        "Brownian trajectories near the wall",
    );
    let t0 = std::time::Instant::now();
    let ens = run(&model, &opts, &|| {
        progress.inc();
        !progress.cancelled()
    });
    progress.finish();
    check_cancel(progress)?;
    let ens = ens?;
    let seconds = t0.elapsed().as_secs_f64();
    let near = near_wall(&ens, &model.wall, &model)?;
    let mut notes = vec![format!(
        "near the wall: the mobility is the wall table's at each step, the drift kT ∇·M from its derivatives; the prediction is the mobility at the start (height {:.4e})",
        model.wall.height(&start.position)
    )];
    let statistics = if near.running == ens.trajectories {
        Some(crate::analysis::diffusion::statistics(
            &ens.time,
            &ens.position,
            &ens.quaternion,
            ens.trajectories,
        )?)
    } else {
        notes.push(format!(
            "{} of {} walkers left the table before the end (escaped {}, reached the wall {}, pitch out of range {}): no MSD statistics (they would be those of the survivors)",
            ens.trajectories - near.running,
            ens.trajectories,
            near.escaped,
            near.reached_wall,
            near.pitch_range
        ));
        None
    };
    let prediction = prediction_at(&m, &v, kt, rate_hz);
    let steps = ens.steps;
    let mut report = BrownianReport {
        source: input.source.clone(),
        units: input.units.clone(),
        part: req.part,
        model: "wall-table".into(),
        thermal,
        trajectories: req.trajectories,
        duration,
        dt,
        steps_per_sample,
        samples: req.samples,
        steps,
        tumbles: ens.tumbles,
        memory_bytes: memory,
        turned: false,
        prediction,
        statistics,
        near_wall: Some(near),
        seconds,
        steps_per_second: steps as f64 / seconds.max(1e-9),
        threads: rayon::current_num_threads(),
        notes,
        written: [None, None],
        ensemble: Ensemble {
            time: ens.time,
            position: ens.position,
            quaternion: ens.quaternion,
            trajectories: ens.trajectories,
            tumbles: ens.tumbles,
            steps,
        },
    };
    super::write_outputs(&mut report, req)?;
    Ok(report)
}

/// The model's prediction from the mobility `m` and velocity `v` at the
/// start (swimmer frame).
fn prediction_at(
    m: &crate::hydro::Matrix6,
    v: &nalgebra::Vector6<f64>,
    kt: f64,
    rate_hz: f64,
) -> Prediction {
    let dr = kt * 0.5 * (m[(4, 4)] + m[(5, 5)]);
    let (c, long) = centre_of_mobility(m);
    let speed = v[0];
    let long = kt * long / 3.0;
    Prediction {
        diffusion_tensor: (0..6)
            .map(|i| (0..6).map(|j| kt * m[(i, j)]).collect())
            .collect(),
        translational_diffusion: kt * (m[(0, 0)] + m[(1, 1)] + m[(2, 2)]) / 3.0,
        long_time_translational_diffusion: long,
        centre_of_mobility: [c.x, c.y, c.z],
        rotational_diffusion: dr,
        spin_diffusion: kt * m[(3, 3)],
        speed,
        effective_diffusion: (dr > 0.0).then(|| long + speed * speed / (6.0 * dr)),
        reorientation_time: (dr > 0.0).then(|| 0.5 / dr),
        motor_rate_hz: rate_hz,
        resistance_asymmetry: 0.0,
    }
}

fn estimate(v: &[f64]) -> Option<Estimate> {
    let n = v.len() as f64;
    if v.is_empty() {
        return None;
    }
    let m = v.iter().sum::<f64>() / n;
    let var = if v.len() > 1 {
        v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    Some(Estimate {
        value: m,
        error: (var / n).sqrt(),
    })
}

fn proportion(k: usize, n: usize) -> Estimate {
    let p = k as f64 / n as f64;
    Estimate {
        value: p,
        error: (p * (1.0 - p) / n as f64).sqrt(),
    }
}

fn histogram(values: &[f64], lo: f64, hi: f64, bins: usize) -> Histogram {
    let edges: Vec<f64> = (0..=bins)
        .map(|k| lo + (hi - lo) * k as f64 / bins as f64)
        .collect();
    let mut count = vec![0usize; bins];
    for &v in values {
        let k = (((v - lo) / (hi - lo)) * bins as f64).floor();
        if k >= 0.0 {
            count[(k as usize).min(bins - 1)] += 1;
        }
    }
    let n = values.len().max(1) as f64;
    Histogram {
        edges,
        fraction: count.iter().map(|&c| c as f64 / n).collect(),
    }
}

/// Quantile `q` of sorted values (linear between order statistics).
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let x = q * (sorted.len() - 1) as f64;
    let (i, f) = (x.floor() as usize, x - x.floor());
    let j = (i + 1).min(sorted.len() - 1);
    sorted[i] * (1.0 - f) + sorted[j] * f
}

/// The radius of a walker's circle along the wall: its path length
/// projected on the wall over the net turn of its heading (the axis
/// projected on the wall, unwrapped), `None` below 0.5 rad of turn.
fn radius(pos: &[f64], quat: &[f64], n_t: usize, wall: &PlaneWall) -> Option<f64> {
    let n = wall.normal;
    let ea = if n.x.abs() < 0.9 {
        Vector3::x().cross(&n).normalize()
    } else {
        Vector3::y().cross(&n).normalize()
    };
    let eb = n.cross(&ea);
    let (mut path, mut turn) = (0.0, 0.0);
    let mut last: Option<(Vector3<f64>, f64)> = None;
    for k in 0..n_t {
        let p = Vector3::from_column_slice(&pos[3 * k..3 * k + 3]);
        if !p.x.is_finite() {
            break;
        }
        let q = &quat[4 * k..4 * k + 4];
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]));
        let a = q * Vector3::x();
        let heading = a.dot(&eb).atan2(a.dot(&ea));
        if let Some((p0, h0)) = last {
            let d = p - p0;
            path += (d - n * d.dot(&n)).norm();
            let mut dh = heading - h0;
            dh -= std::f64::consts::TAU
                * ((dh + std::f64::consts::PI) / std::f64::consts::TAU).floor();
            turn += dh;
        }
        last = Some((p, heading));
    }
    (turn.abs() > 0.5).then(|| path / turn.abs())
}

fn near_wall(e: &WallEnsemble, wall: &PlaneWall, model: &WallBrownian) -> Result<NearWall> {
    let n = e.trajectories;
    let n_t = e.time.len();
    let count = |f: Fate| e.fates.iter().filter(|x| **x == f).count();
    let (mut heights, mut pitches) = (Vec::new(), Vec::new());
    for w in 0..n {
        for k in 1..n_t {
            let p = &e.position[(w * n_t + k) * 3..][..3];
            if !p[0].is_finite() {
                break;
            }
            let q = &e.quaternion[(w * n_t + k) * 4..][..4];
            let c = Configuration {
                tail_phase: 0.0,
                position: Vector3::from_column_slice(p),
                orientation: UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                    q[0], q[1], q[2], q[3],
                )),
            };
            let pose = WallPose::of(&c, wall);
            heights.push(pose.height);
            pitches.push(pose.pitch);
        }
    }
    let g = &model.table.grid;
    let (hlo, hhi) = (g.heights[0], g.heights[g.heights.len() - 1]);
    let (plo, phi) = (g.pitches[0], g.pitches[g.pitches.len() - 1]);
    let radii: Vec<Option<f64>> = (0..n)
        .map(|w| {
            radius(
                &e.position[w * n_t * 3..(w + 1) * n_t * 3],
                &e.quaternion[w * n_t * 4..(w + 1) * n_t * 4],
                n_t,
                wall,
            )
        })
        .collect();
    let row = |m: usize| -> Option<RadiusRow> {
        let mut r: Vec<f64> = radii[..m].iter().flatten().copied().collect();
        r.sort_by(|a, b| a.total_cmp(b));
        (!r.is_empty()).then(|| RadiusRow {
            walkers: m,
            turning: r.len(),
            median: quantile(&r, 0.5),
            mean: estimate(&r).expect("non-empty"),
        })
    };
    let mut all: Vec<f64> = radii.iter().flatten().copied().collect();
    all.sort_by(|a, b| a.total_cmp(b));
    let to_wall: Vec<f64> = (0..n)
        .filter(|&w| e.fates[w] == Fate::ReachedWall)
        .map(|w| e.end_times[w])
        .collect();
    let out = NearWall {
        running: count(Fate::Running),
        escaped: count(Fate::Escaped),
        reached_wall: count(Fate::ReachedWall),
        pitch_range: count(Fate::PitchRange),
        escape_probability: proportion(count(Fate::Escaped), n),
        wall_probability: proportion(count(Fate::ReachedWall), n),
        residence_time: estimate(&e.end_times).expect("at least one walker"),
        time_to_wall: estimate(&to_wall),
        height: histogram(&heights, hlo, hhi, 24),
        pitch: histogram(&pitches, plo, phi, 24),
        radius_quantiles: (!all.is_empty()).then(|| {
            [
                quantile(&all, 0.1),
                quantile(&all, 0.5),
                quantile(&all, 0.9),
            ]
        }),
        radius_convergence: [n.div_ceil(4), n.div_ceil(2), n]
            .into_iter()
            .filter_map(row)
            .collect(),
        radii: all,
        fates: e.fates.clone(),
        end_times: e.end_times.clone(),
    };
    crate::error::all_finite("near-wall end times", &out.end_times)?;
    Ok(out)
}

impl NearWall {
    /// Human-readable block of the report.
    pub fn human(&self, sys: crate::output::units::System, walkers: usize) -> String {
        use crate::output::units::{Quantity as Q, readable};
        use std::fmt::Write as _;
        let r = |q: Q, x: f64| readable(sys, q, x);
        let mut o = String::from("\n  near the wall:\n");
        let _ = writeln!(
            o,
            "  fates of {walkers} walkers: {} running, {} escaped (above the table), {} reached the wall (closest resolved gap), {} left the pitch range",
            self.running, self.escaped, self.reached_wall, self.pitch_range
        );
        let _ = writeln!(
            o,
            "  escape probability {:.4} ± {:.4}; reached the wall {:.4} ± {:.4}",
            self.escape_probability.value,
            self.escape_probability.error,
            self.wall_probability.value,
            self.wall_probability.error
        );
        let _ = writeln!(
            o,
            "  time in the table {} ± {}{}",
            r(Q::Time, self.residence_time.value),
            r(Q::Time, self.residence_time.error),
            if self.running > 0 {
                " (a lower bound: some walkers were still in it at the end)"
            } else {
                ""
            }
        );
        if let Some(t) = &self.time_to_wall {
            let _ = writeln!(
                o,
                "  time to reach the wall {} ± {}",
                r(Q::Time, t.value),
                r(Q::Time, t.error)
            );
        }
        if let Some(q) = &self.radius_quantiles {
            let _ = writeln!(
                o,
                "  circle radius along the wall: 10 % {}, median {}, 90 % {}",
                r(Q::Length, q[0]),
                r(Q::Length, q[1]),
                r(Q::Length, q[2])
            );
            for row in &self.radius_convergence {
                let _ = writeln!(
                    o,
                    "    first {:>7} walkers ({} turning): median {}, mean {} ± {}",
                    row.walkers,
                    row.turning,
                    r(Q::Length, row.median),
                    r(Q::Length, row.mean.value),
                    r(Q::Length, row.mean.error)
                );
            }
        }
        o
    }
}
