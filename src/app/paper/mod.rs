//! `heliswim report`: every table and figure of the paper the project
//! covers, the paper's values beside heliswim's, into one folder:
//! `index.html` (sections "Table III" … "Fig. 10"), the PNG figures it
//! links and `report.json` with every number.
//!
//! Sources per section: Table III [`super::table3`]; Table IV and Fig. 3
//! [`crate::analysis::validation`]; Table VI [`super::hi::hi`] with the
//! joint table; Figs. 4 and 7 one period of the base case in its channel
//! (boundary-integral series, [`crate::analysis::hi::series`]); Figs. 5–6
//! [`super::flow`] on the xy plane in free space at the instant the lateral
//! velocity `V_y` crosses zero (the paper: "t = 1.275 while instantaneous
//! y-velocity of the swimmer is zero"); Figs. 8–10 [`super::hi::hi_study`].
//! `quick` drops the mesh refinements, the joint table and the robot tails'
//! channel (≈ 1 minute instead of ≈ 4).

mod html;

use super::flow::{FlowFrame, FlowRequest, Plane, flow};
use super::hi::{HiReport, HiStudyReport, HiStudyRequest};
use super::table3::Table3Report;
use super::{BemOverrides, Overrides, Progress, Source, check_cancel, load};
use crate::analysis::hi::{HiCoefficients, extract, series};
use crate::analysis::validation::{ValidationRow, run_cases};
use crate::error::{Error, Result};
use crate::geometry::Body;
use crate::output::plot::{Panel, axis, plot_grid};
use crate::output::units::{Quantity, System};
use nalgebra::Vector3;
use serde::Serialize;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// What to reproduce.
#[derive(Debug, Clone, Serialize)]
pub struct PaperRequest {
    /// Output folder (created).
    pub out_dir: PathBuf,
    /// Skip refinements, the joint table and the robots' channel.
    pub quick: bool,
}

impl Default for PaperRequest {
    fn default() -> Self {
        PaperRequest {
            out_dir: PathBuf::from("heliswim-report"),
            quick: false,
        }
    }
}

/// Figs. 4 and 7: one period of the base case in its channel.
#[derive(Debug, Clone, Serialize)]
pub struct BaseCaseSeries {
    /// Samples per period.
    pub samples: usize,
    /// Tail phase ψ (rad) at which `V_y` crosses zero upward (Figs. 5–6).
    pub phase_of_zero_vy: f64,
    /// Period-mean swimmer-frame velocity (D f).
    pub mean_velocity: [f64; 3],
    /// Period-mean body rotation `Ω_x` (rad f).
    pub mean_rotation: f64,
    /// Lateral velocity amplitude `max |V_⊥|` (D f).
    pub lateral_amplitude: f64,
    /// HI fit of the lateral body force.
    pub hi: HiCoefficients,
    /// Fig. 4 file.
    pub fig4: String,
    /// Fig. 7 file.
    pub fig7: String,
}

/// One picture of Figs. 5–6 and its number.
#[derive(Debug, Clone, Serialize)]
pub struct FlowCase {
    /// `sphere` or `streamlined`.
    pub body: String,
    /// Whether the tail spins.
    pub tail_rotating: bool,
    /// Plot file.
    pub plot: String,
    /// Mean `|u − u_body|/δ` at `δ = D/20` off the body's back (tail side,
    /// polar angles 20°–60° from `+x`): the velocity gradient there (1/time).
    pub back_gradient: f64,
    /// The same on the front (polar angles 120°–160°).
    pub front_gradient: f64,
    /// Net force on the swimmer (dragged: nonzero).
    pub net_force: [f64; 3],
}

/// Figs. 5–6.
#[derive(Debug, Clone, Serialize)]
pub struct FlowFigures {
    /// Tail phase of the pictures (rad).
    pub phase: f64,
    /// The four cases.
    pub cases: Vec<FlowCase>,
    /// Back gradient with the tail rotating over that with it dragged: the
    /// paper's "streamline compression behind the body" as a number
    /// (sphere, streamlined).
    pub compression: [f64; 2],
}

/// Figs. 8–10.
#[derive(Debug, Clone, Serialize)]
pub struct Studies {
    /// Against `N_λ` (Fig. 8; Fig. 10(a): its φ panel).
    pub waves_plot: String,
    /// Against `B₀` (Fig. 9; Fig. 10(b)).
    pub amplitude_plot: String,
    /// The rows.
    pub study: HiStudyReport,
}

/// Everything `report.json` holds.
#[derive(Debug, Clone, Serialize)]
pub struct PaperReport {
    /// Output folder.
    pub out_dir: PathBuf,
    /// Whether `--quick`.
    pub quick: bool,
    /// Table III (and issue #13's columns).
    pub table3: Table3Report,
    /// Table IV: the minicell in its channel (and in free space unless quick).
    pub table4: Vec<ValidationRow>,
    /// Table VI with the joint table (not in quick).
    pub table6: HiReport,
    /// Fig. 3: the robot tails (in their sealed tube; free space in quick).
    pub fig3: Vec<ValidationRow>,
    /// Fig. 3 plot.
    pub fig3_plot: String,
    /// Figs. 4 and 7.
    pub base_case: BaseCaseSeries,
    /// Figs. 5–6.
    pub flow: FlowFigures,
    /// Figs. 8–10.
    pub studies: Studies,
    /// Seconds.
    pub seconds: f64,
}

/// The paper's stated Fig. 3 errors of its CFD against the experiments.
pub const FIG3_PAPER_ERRORS: &str = "paper (section III.B): CFD vs experiments, forward velocity errors 8.8 % to 13.6 %, body rotation 12.5 % to 25 %; the experimental values are shown only graphically";

fn save_json(path: &Path, r: &PaperReport) -> Result<()> {
    let v = serde_json::to_value(r).map_err(|e| Error::Output(e.to_string()))?;
    crate::output::csv::check_json_finite(&v)?;
    let s = serde_json::to_string_pretty(&v).map_err(|e| Error::Output(e.to_string()))?;
    std::fs::write(path, s).map_err(|e| Error::Output(format!("{}: {e}", path.display())))
}

/// Points `δ = D/20` off the body along its outward normal at polar angles
/// `θ` (from `+x`) and 8 azimuths, with the surface points they sit above.
fn shell(body: &Body, thetas: &[f64]) -> Vec<(Vector3<f64>, Vector3<f64>)> {
    let delta = 0.05 * body.equatorial_diameter();
    let mut out = Vec::new();
    for &th in thetas {
        let (x, r) = body.profile(th);
        let h = 1e-6;
        let (x2, r2) = body.profile(th + h);
        // Meridian tangent (dx, dr) with θ increasing toward −x; the
        // outward normal is its rotation by −90° in the (x, r) plane.
        let (tx, tr) = (x2 - x, r2 - r);
        let n = (tx * tx + tr * tr).sqrt();
        let (nx, nr) = (tr / n, -tx / n);
        for k in 0..8 {
            let phi = 2.0 * PI * k as f64 / 8.0;
            let (c, s) = (phi.cos(), phi.sin());
            let xs = Vector3::new(x, r * c, r * s);
            let nn = Vector3::new(nx, nr * c, nr * s);
            out.push((xs, xs + nn * delta));
        }
    }
    out
}

/// Mean `|u(p) − (U + Ω × x_s)| / δ` over a shell.
fn gradient(r: &super::flow::FlowReport, pts: &[(Vector3<f64>, Vector3<f64>)], delta: f64) -> f64 {
    let u = Vector3::from(r.body_velocity);
    let w = Vector3::from(r.body_angular_velocity);
    let mut sum = 0.0;
    let mut n = 0;
    for ((xs, _), v) in pts.iter().zip(&r.velocity) {
        if let Some(v) = v {
            sum += (Vector3::from(*v) - (u + w.cross(xs))).norm() / delta;
            n += 1;
        }
    }
    sum / n.max(1) as f64
}

fn base_case_series(dir: &Path, progress: &dyn Progress) -> Result<BaseCaseSeries> {
    let input = load(&Source::Preset("base-case".into()), &Overrides::default())?;
    let p = super::problem(&input.config)?;
    progress.begin(1, "Figs. 4 and 7: one period of the base case");
    let m = p.bem_model()?;
    let n = 64;
    let s = series(&m, &p.actuation, &p.dofs, n)?;
    progress.finish();
    let iso = crate::hydro::body::body_resistance(&p.swimmer.body, p.viscosity)?;
    let hi = extract(&s, &iso)?;
    let t: Vec<f64> = (0..=n).map(|k| k as f64 / n as f64).collect();
    let per = |f: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
        (0..=n).map(|k| (t[k], f(k % n))).collect()
    };
    let tt = axis("t / T (one period)", Quantity::Number);
    let sys = System::Dimensionless;
    let fig4 = "fig4.png";
    let panels: Vec<Panel<'_>> = vec![
        (
            "(a) forward velocity",
            tt,
            axis("V_x", Quantity::Speed),
            vec![("V_x", per(&|k| s.velocity[k].x))],
        ),
        (
            "(b) lateral velocities",
            tt,
            axis("V_y, V_z", Quantity::Speed),
            vec![
                ("V_y", per(&|k| s.velocity[k].y)),
                ("V_z", per(&|k| s.velocity[k].z)),
            ],
        ),
        (
            "(c) body rotation rate",
            tt,
            axis("Ω_x", Quantity::AngularVelocity),
            vec![("Ω_x", per(&|k| s.angular_velocity[k].x))],
        ),
    ];
    plot_grid(
        &dir.join(fig4),
        "Fig. 4 — base case in its channel: swimmer-frame velocities (boundary integral)",
        sys,
        &panels,
    )?;
    // Fig. 7: lateral force on the body, BEM vs classic −D V and improved
    // −Υ D e^{−iφ} V (eq. 19).
    let d = iso.translation.y;
    let (c, sn) = (hi.phase_angle.cos(), hi.phase_angle.sin());
    let ups = hi.upsilon_t_lateral * d;
    let improved = |v: &Vector3<f64>| {
        // −F⊥ = Υ D e^{−iφ} (V_y + i V_z).
        let (re, im) = (ups * (c * v.y + sn * v.z), ups * (c * v.z - sn * v.y));
        (-re, -im)
    };
    let fig7 = "fig7.png";
    let force = axis("F", Quantity::Force);
    let panels: Vec<Panel<'_>> = vec![
        (
            "(a) y-force on the body",
            tt,
            force,
            vec![
                ("boundary integral", per(&|k| s.body_force[k].y)),
                ("classic RFT −D V_y", per(&|k| -d * s.velocity[k].y)),
                ("improved (eq. 19)", per(&|k| improved(&s.velocity[k]).0)),
            ],
        ),
        (
            "(b) z-force on the body",
            tt,
            force,
            vec![
                ("boundary integral", per(&|k| s.body_force[k].z)),
                ("classic RFT −D V_z", per(&|k| -d * s.velocity[k].z)),
                ("improved (eq. 19)", per(&|k| improved(&s.velocity[k]).1)),
            ],
        ),
    ];
    plot_grid(
        &dir.join(fig7),
        "Fig. 7 — lateral force of the fluid on the body: classic drag is out of phase, eq. (19) is not",
        sys,
        &panels,
    )?;
    // The upward zero crossing of V_y.
    let mut phase = None;
    for k in 0..n {
        let (a, b) = (s.velocity[k].y, s.velocity[(k + 1) % n].y);
        if a < 0.0 && b >= 0.0 {
            let f = a / (a - b);
            phase = Some(2.0 * PI * (k as f64 + f) / n as f64);
            break;
        }
    }
    let phase = phase.ok_or_else(|| Error::NonFinite("V_y never crosses zero".into()))?;
    let mean = s.velocity.iter().sum::<Vector3<f64>>() / n as f64;
    Ok(BaseCaseSeries {
        samples: n,
        phase_of_zero_vy: phase,
        mean_velocity: [mean.x, mean.y, mean.z],
        mean_rotation: s.angular_velocity.iter().map(|w| w.x).sum::<f64>() / n as f64,
        lateral_amplitude: s
            .velocity
            .iter()
            .map(|v| v.y.hypot(v.z))
            .fold(0.0, f64::max),
        hi,
        fig4: fig4.into(),
        fig7: fig7.into(),
    })
}

fn flow_figures(dir: &Path, phase: f64, progress: &dyn Progress) -> Result<FlowFigures> {
    let mut cases = Vec::new();
    let deg = |d: f64| d.to_radians();
    let back: Vec<f64> = [20.0, 30.0, 40.0, 50.0, 60.0].map(deg).to_vec();
    let front: Vec<f64> = [120.0, 130.0, 140.0, 150.0, 160.0].map(deg).to_vec();
    for (preset, name) in [
        ("base-case", "sphere"),
        ("base-case-streamlined", "streamlined"),
    ] {
        let input = load(&Source::Preset(preset.into()), &Overrides::default())?;
        let body = super::problem(&input.config)?.swimmer.body;
        let delta = 0.05 * body.equatorial_diameter();
        let (sb, sf) = (shell(&body, &back), shell(&body, &front));
        let pts: Vec<[f64; 3]> = sb.iter().chain(&sf).map(|(_, p)| [p.x, p.y, p.z]).collect();
        for rotating in [false, true] {
            check_cancel(progress)?;
            let base = FlowRequest {
                tail_rotating: rotating,
                phase,
                flow_frame: FlowFrame::Lab,
                overrides: BemOverrides {
                    free_space: true,
                    ..Default::default()
                },
                ..Default::default()
            };
            let plot = format!(
                "fig{}{}_{name}_{}.png",
                if name == "sphere" { 5 } else { 6 },
                if rotating { "b" } else { "a" },
                if rotating { "rotating" } else { "dragged" }
            );
            let pic = FlowRequest {
                plane: Some(Plane::Xy),
                resolution: 140,
                plot: Some(dir.join(&plot)),
                ..base.clone()
            };
            flow(&input, &pic, progress)?;
            let at = FlowRequest {
                points: pts.clone(),
                ..base
            };
            let r = flow(&input, &at, progress)?;
            let (nb, _) = (sb.len(), sf.len());
            let (rb, rf) = split(&r, nb);
            cases.push(FlowCase {
                body: name.into(),
                tail_rotating: rotating,
                plot,
                back_gradient: gradient(&rb, &sb, delta),
                front_gradient: gradient(&rf, &sf, delta),
                net_force: r.net_force,
            });
        }
    }
    let ratio = |i: usize| cases[i + 1].back_gradient / cases[i].back_gradient;
    let compression = [ratio(0), ratio(2)];
    Ok(FlowFigures {
        phase,
        cases,
        compression,
    })
}

/// The report's points split into the first `n` and the rest.
fn split(
    r: &super::flow::FlowReport,
    n: usize,
) -> (super::flow::FlowReport, super::flow::FlowReport) {
    let mut a = r.clone();
    let mut b = r.clone();
    a.velocity.truncate(n);
    b.velocity.drain(..n);
    (a, b)
}

/// Run everything and write the folder.
pub fn report(req: &PaperRequest, progress: &dyn Progress) -> Result<PaperReport> {
    let t = std::time::Instant::now();
    let dir = &req.out_dir;
    std::fs::create_dir_all(dir).map_err(|e| Error::Output(format!("{}: {e}", dir.display())))?;
    let table3 = super::table3::table3(&super::table3::SPECIES, !req.quick, progress)?;
    let val: Vec<(&str, bool)> = if req.quick {
        vec![
            ("e-coli-minicell-cfd", true),
            ("robot-tail-1", false),
            ("robot-tail-2", false),
            ("robot-tail-3", false),
            ("robot-tail-4", false),
        ]
    } else {
        crate::analysis::validation::CASES
            .iter()
            .copied()
            .filter(|(n, _)| n.starts_with("e-coli") || n.starts_with("robot"))
            .collect()
    };
    progress.begin(val.len() as u64, "Table IV and Fig. 3: validation cases");
    let mut stop = Ok(());
    let rows = run_cases(&val, 1.0, &mut |i, _, _| {
        progress.set(i as u64);
        if stop.is_ok() {
            stop = check_cancel(progress);
        }
    });
    progress.finish();
    stop?;
    let rows = rows?;
    let (table4, robots): (Vec<_>, Vec<_>) =
        rows.into_iter().partition(|r| r.case.starts_with("e-coli"));
    // Fig. 3 uses each tail once: in its channel (full) or free (quick).
    let fig3: Vec<ValidationRow> = robots
        .into_iter()
        .filter(|r| req.quick || r.domain.starts_with("channel"))
        .collect();
    let fig3_plot = "fig3.png";
    let idx = |f: &dyn Fn(&ValidationRow) -> f64| -> Vec<(f64, f64)> {
        fig3.iter()
            .enumerate()
            .map(|(i, r)| ((i + 1) as f64, f(r)))
            .collect()
    };
    let tail = axis("robot tail", Quantity::Number);
    plot_grid(
        &dir.join(fig3_plot),
        &format!(
            "Fig. 3 — robot tails 1–4 ({}): boundary integral and RFT",
            if req.quick {
                "free space"
            } else {
                "in their 35 mm channel"
            }
        ),
        System::Unstated,
        &[
            (
                "(a) forward velocity V_x / λf",
                tail,
                axis("V_x / λf", Quantity::Number),
                vec![
                    ("boundary integral", idx(&|r| r.bem_velocity)),
                    ("RFT (free space)", idx(&|r| r.rft_velocity)),
                ],
            ),
            (
                "(b) body rotation Ω_x / ω",
                tail,
                axis("Ω_x / ω", Quantity::Number),
                vec![
                    ("boundary integral", idx(&|r| r.bem_rotation)),
                    ("RFT (free space)", idx(&|r| r.rft_rotation)),
                ],
            ),
        ],
    )?;
    let base = load(&Source::Preset("base-case".into()), &Overrides::default())?;
    let table6 = super::hi::hi(
        &base,
        &super::hi::HiRequest {
            quick: req.quick,
            ..Default::default()
        },
        progress,
    )?;
    let base_case = base_case_series(dir, progress)?;
    let flow = flow_figures(dir, base_case.phase_of_zero_vy, progress)?;
    let study = super::hi::hi_study(
        &base,
        &HiStudyRequest {
            overrides: BemOverrides::default(),
            out_dir: dir.clone(),
            format: "png".into(),
            samples: 64,
        },
        progress,
    )?;
    let studies = Studies {
        waves_plot: "hi_waves.png".into(),
        amplitude_plot: "hi_amplitude.png".into(),
        study,
    };
    let r = PaperReport {
        out_dir: dir.clone(),
        quick: req.quick,
        table3,
        table4,
        table6,
        fig3,
        fig3_plot: fig3_plot.into(),
        base_case,
        flow,
        studies,
        seconds: t.elapsed().as_secs_f64(),
    };
    save_json(&dir.join("report.json"), &r)?;
    let html = html::page(&r);
    let index = dir.join("index.html");
    std::fs::write(&index, html).map_err(|e| Error::Output(format!("{}: {e}", index.display())))?;
    Ok(r)
}

impl PaperReport {
    /// Terminal summary.
    pub fn human(&self) -> String {
        format!(
            "heliswim report{} — {} ({:.0} s)\n  index.html, report.json and {} figures; open {}/index.html\n  Fig. 5/6 compression behind the body (back velocity gradient, rotating / dragged): sphere {:.2}, streamlined {:.2}\n",
            if self.quick { " --quick" } else { "" },
            self.out_dir.display(),
            self.seconds,
            3 + self.flow.cases.len() + 2,
            self.out_dir.display(),
            self.flow.compression[0],
            self.flow.compression[1]
        )
    }
}
