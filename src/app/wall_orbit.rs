//! `heliswim wall-orbit`: the swimmer's long-time fate above a plane wall
//! with the wall table model ([`crate::analysis::wall_orbit`]).

use super::{Loaded, Progress};
use crate::analysis::wall::{WallMotion, wall_motion};
use crate::analysis::wall_orbit::{
    Fate, FixedPoint, OrbitOptions, OrbitProblem, follow, settled_motion,
};
use crate::config::ModelKind;
use crate::error::{Error, Result};
use serde::Serialize;
use std::path::PathBuf;

/// Options of `wall-orbit`.
#[derive(Debug, Clone, Serialize)]
pub struct OrbitRequest {
    /// The wall table (default: the config's `model.table`).
    #[serde(skip)]
    pub table: Option<PathBuf>,
    /// Most periods to integrate.
    pub max_periods: usize,
    /// Output samples per period.
    pub samples_per_period: usize,
    /// Relative tolerance of the integrator.
    pub rtol: f64,
    /// Settled when successive section points differ by less than this
    /// (height in body lengths, pitch in rad).
    pub settle: f64,
    /// Plot: height and pitch against time, the path seen from the fluid side.
    #[serde(skip)]
    pub plot: Option<PathBuf>,
    /// CSV of the whole run.
    #[serde(skip)]
    pub out: Option<PathBuf>,
}

impl Default for OrbitRequest {
    fn default() -> Self {
        let o = OrbitOptions::default();
        OrbitRequest {
            table: None,
            max_periods: o.max_periods,
            samples_per_period: o.samples_per_period,
            rtol: o.rtol,
            settle: o.settle,
            plot: None,
            out: None,
        }
    }
}

/// The settled orbit's motion along the wall.
#[derive(Debug, Clone, Serialize)]
pub struct Settled {
    /// Height of the body centre at the section (length).
    pub height: f64,
    /// Pitch at the section (rad; > 0: the `+x` (tail) end toward the wall).
    pub pitch: f64,
    /// Radius of the circle on the wall (length), `null` if straight.
    pub radius_of_curvature: Option<f64>,
    /// Speed along the wall.
    pub speed_along_wall: f64,
    /// Turning rate about the normal (rad per time; > 0 counter-clockwise seen from the fluid).
    pub turning_rate: Option<f64>,
    /// `clockwise` / `counter-clockwise` / `straight`, seen from the fluid side.
    pub circling: &'static str,
}

/// What `wall-orbit` found.
#[derive(Debug, Clone, Serialize)]
pub struct OrbitReport {
    /// Config source.
    pub source: String,
    /// Table file.
    pub table: String,
    /// `settles`, `reaches-wall`, `escapes`, `pitch-out-of-range` or `undecided`.
    pub fate: Fate,
    /// Why the integration stopped, if it did.
    pub stopped: Option<String>,
    /// Whole periods integrated (of the relative rotation at the start; before the stop, if the run stopped).
    pub periods: usize,
    /// Period (time).
    pub period: f64,
    /// Section points `χ ≡ 0`: times.
    pub section_time: Vec<f64>,
    /// Section heights.
    pub section_height: Vec<f64>,
    /// Section pitches (rad).
    pub section_pitch: Vec<f64>,
    /// The section map's fixed point: height, pitch, eigenvalues of `DP`, stability.
    pub fixed_point: Option<FixedPoint>,
    /// The settled orbit (20 returns from the fixed point), when it settles.
    pub settled: Option<Settled>,
    /// The wall block of the whole run.
    pub wall: Option<WallMotion>,
    /// Wall-clock seconds.
    pub seconds: f64,
    /// Milliseconds per period of integration.
    pub ms_per_period: f64,
    /// Written files (CSV, plot).
    pub written: Vec<PathBuf>,
}

impl OrbitReport {
    /// Human-readable summary (lengths and times in the config's units).
    pub fn human(&self) -> String {
        let mut s = format!(
            "heliswim wall-orbit — {} (table {})\n  fate: {} after {} ({:.2} s, {:.3} ms per period)\n",
            self.source,
            self.table,
            serde_json::to_value(&self.fate)
                .ok()
                .and_then(|v| v.as_str().map(String::from))
                .unwrap_or_default(),
            crate::output::units::count(self.periods, "period", "periods"),
            self.seconds,
            self.ms_per_period
        );
        if let Some(m) = &self.stopped {
            s.push_str(&format!("  stopped: {m}\n"));
        }
        if let (Some(t), Some(h), Some(p)) = (
            self.section_time.last(),
            self.section_height.last(),
            self.section_pitch.last(),
        ) {
            s.push_str(&format!(
                "  last section point (once per tail turn, {} in all): t = {t:.4e}, height {h:.5e}, pitch {p:+.4e} rad ({:+.3}°)\n",
                self.section_time.len(),
                p.to_degrees()
            ));
        }
        if let Some(w) = &self.wall {
            s.push_str(&format!(
                "  whole run: circling {}, radius of curvature {}, speed along the wall {:.4e}, drift {:+.4e}\n",
                w.circling,
                w.radius_of_curvature.map(|r| format!("{r:.4e}")).unwrap_or("—".into()),
                w.speed_along_wall,
                w.drift_velocity
            ));
        }
        if let Some(f) = &self.fixed_point {
            s.push_str(&format!(
                "  orbit: height {:.5}, pitch {:+.5} rad ({:+.3}°); eigenvalues of the section map {:.4}{:+.4}i, {:.4}{:+.4}i → {}\n",
                f.height,
                f.pitch,
                f.pitch.to_degrees(),
                f.eigenvalues[0][0],
                f.eigenvalues[0][1],
                f.eigenvalues[1][0],
                f.eigenvalues[1][1],
                if f.stable { "stable" } else { "unstable" }
            ));
        }
        if let Some(o) = &self.settled {
            s.push_str(&format!(
                "  circling {} at radius {}, speed along the wall {:.5}, turning rate {}\n",
                o.circling,
                o.radius_of_curvature
                    .map(|r| format!("{r:.4}"))
                    .unwrap_or("—".into()),
                o.speed_along_wall,
                o.turning_rate
                    .map(|r| format!("{r:.4e}"))
                    .unwrap_or("—".into())
            ));
        }
        for w in &self.written {
            s.push_str(&format!("  wrote {}\n", w.display()));
        }
        s
    }
}

/// `heliswim wall-orbit`: follow the swimmer with the wall table from the
/// config's placement until it settles, reaches the wall or escapes.
pub fn wall_orbit(
    input: &Loaded,
    req: &OrbitRequest,
    progress: &dyn Progress,
) -> Result<OrbitReport> {
    let t = std::time::Instant::now();
    super::count(
        "--max-periods",
        req.max_periods,
        1,
        1_000_000,
        "at most 10⁶ periods",
    )?;
    super::count(
        "--samples-per-period",
        req.samples_per_period,
        8,
        1024,
        "8 to 1024 samples",
    )?;
    crate::error::positive("--rtol", req.rtol)?;
    crate::error::positive("--settle", req.settle)?;
    if let Some(p) = &req.plot {
        crate::output::plot::check_format(p)?;
    }
    if let Some(p) = &req.out {
        crate::output::check_writable(p, "--out")?;
    }
    let mut c = input.config.clone();
    if let Some(tb) = &req.table {
        c.model.kind = ModelKind::WallTable;
        c.model.table = Some(tb.display().to_string());
        c.model.phase_angle_pi = None;
        c.model.hi_table = None;
    }
    if c.model.kind != ModelKind::WallTable {
        return Err(Error::input(
            "--table",
            "give the wall table (--table T.npz, or [model] kind = \"wall-table\" with table = …)",
        ));
    }
    let p = super::problem(&c)?;
    let model = p.wall_table_model()?;
    let period = crate::analysis::period_average(&model, &p.actuation, &p.dofs, 64)?.period;
    let length = p.swimmer.body.axial_length();
    let o = OrbitOptions {
        max_periods: req.max_periods,
        chunk: 50,
        samples_per_period: req.samples_per_period,
        rtol: req.rtol,
        settle: req.settle,
    };
    progress.begin((req.max_periods * req.samples_per_period) as u64, "samples");
    let q = OrbitProblem {
        model: &model,
        wall: &model.wall,
        act: &p.actuation,
        dofs: &p.dofs,
        period,
        length,
    };
    let orbit = follow(&q, &o, &mut |i, _| progress.set(i as u64));
    progress.finish();
    let orbit = orbit?;
    let integrate = t.elapsed().as_secs_f64();
    let settled = match (&orbit.fate, &orbit.fixed_point) {
        (Fate::Settles, Some(f)) => settled_motion(&q, f, &o)?.map(|m| Settled {
            height: f.height,
            pitch: f.pitch,
            radius_of_curvature: m.radius_of_curvature,
            speed_along_wall: m.speed_along_wall,
            turning_rate: m.turning_rate,
            circling: m.circling,
        }),
        _ => None,
    };
    let wall = wall_motion(&orbit.trajectory, &model.wall, req.samples_per_period);
    let mut written = Vec::new();
    if let Some(path) = &req.out {
        crate::output::csv::write_csv_file(&orbit.trajectory, path)?;
        written.push(path.clone());
    }
    if let Some(path) = &req.plot {
        let w = &model.wall;
        let (e1, e2) = crate::analysis::wall::in_plane_axes(w);
        let on_wall: Vec<(f64, f64)> = orbit
            .trajectory
            .samples
            .iter()
            .map(|s| (s.position.dot(&e1), s.position.dot(&e2)))
            .collect();
        let height: Vec<(f64, f64)> = orbit.section.iter().map(|s| (s.time, s.height)).collect();
        let pitch: Vec<(f64, f64)> = orbit
            .section
            .iter()
            .map(|s| (s.time, s.pitch.to_degrees()))
            .collect();
        crate::output::plot::plot_wall_orbit(
            path,
            &format!(
                "{} — long-time motion above a plane wall (wall table)",
                input.source
            ),
            crate::output::units::System::from_label(&input.units),
            [&on_wall, &height, &pitch],
        )?;
        written.push(path.clone());
    }
    Ok(OrbitReport {
        source: input.source.clone(),
        table: c.model.table.clone().unwrap_or_default(),
        fate: orbit.fate,
        stopped: orbit.stopped,
        periods: orbit.periods,
        period,
        section_time: orbit.section.iter().map(|s| s.time).collect(),
        section_height: orbit.section.iter().map(|s| s.height).collect(),
        section_pitch: orbit.section.iter().map(|s| s.pitch).collect(),
        fixed_point: orbit.fixed_point,
        settled,
        wall,
        seconds: t.elapsed().as_secs_f64(),
        ms_per_period: 1e3 * integrate / orbit.periods.max(1) as f64,
        written,
    })
}
