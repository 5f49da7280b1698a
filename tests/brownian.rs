//! Brownian ensembles against exact results: Stokes–Einstein for the
//! sphere, Perrin's closed forms for a prolate spheroid, a rigid body's
//! short-time diffusion against its own mobility, the long-time effective
//! diffusion of a swimmer (active Brownian motion) and of run-and-tumble
//! (Lovely & Dahlquist 1975), reproducibility over thread counts, and the
//! refusals of bad input.
//!
//! Sample counts: each tolerance is about 3× the estimator's spread,
//! measured over 8 seeds when the test was written (given per test).

use heliswim::app::brownian::{BrownianPart, BrownianReport, BrownianRequest, brownian};
use heliswim::app::{self, Loaded, Overrides, Silent, Source};
use heliswim::config::Config;
use std::f64::consts::PI;

/// A dimensionless config: `μ = 1`, the given body, the base case's tail,
/// `f = 1`, `kT` and optional extra TOML.
fn loaded(body: &str, kt: f64, extra: &str) -> Loaded {
    let text = format!(
        r#"units = "dimensionless"
[fluid]
viscosity = 1.0
[body]
{body}
[tail]
amplitude = 0.1
wavelength = 0.6666666666666666
length = 2.0
radius = 0.05
gap = 0.05
[actuation]
frequency = 1.0
[model]
dofs = "6"
[thermal]
kT = {kt:e}
{extra}
"#
    );
    let c = Config::from_toml(&text, "test").unwrap();
    app::load(
        &Source::Config(Box::new(c), "test".into()),
        &Overrides::default(),
    )
    .unwrap()
}

fn run(l: &Loaded, req: BrownianRequest) -> BrownianReport {
    brownian(l, &req, &Silent).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// 16,000 trajectories × 200 samples over 20 reorientation times (the
/// default duration): over 8 seeds with 4,000 trajectories the fitted `D_t`
/// spread by 1.1 % (sd) and `D_r` by 0.9 %, so 0.55 % and 0.45 % here; the
/// 3 % tolerance is more than 5 standard deviations. The step's bias is
/// `D_r Δt / 6 = 1.7e-3` relative for `D_r` (module docs), `Δt` by the
/// default rule `0.01/(kT tr M_ΩΩ)`.
fn passive(body: &str) -> BrownianReport {
    let l = loaded(body, 1.0, "");
    run(
        &l,
        BrownianRequest {
            part: BrownianPart::Body,
            trajectories: 16_000,
            seed: Some(11),
            ..Default::default()
        },
    )
}

#[test]
fn sphere_obeys_stokes_einstein() {
    // a = 1, μ = 1, kT = 1: D_t = kT/(6πμa), D_r = kT/(8πμa³).
    let r = passive("shape = \"sphere\"\ndiameter = 2.0");
    let s = r.statistics.as_ref().unwrap();
    let (dt, dr) = (1.0 / (6.0 * PI), 1.0 / (8.0 * PI));
    let (ft, fr) = (
        s.translational_diffusion.unwrap(),
        s.rotational_diffusion.unwrap(),
    );
    eprintln!(
        "sphere: D_t {ft:.5e} vs {dt:.5e} ({:.2} %), D_r {fr:.5e} vs {dr:.5e} ({:.2} %)",
        100.0 * rel(ft, dt),
        100.0 * rel(fr, dr)
    );
    assert!(rel(ft, dt) < 0.03, "D_t {ft} vs {dt}");
    assert!(rel(fr, dr) < 0.03, "D_r {fr} vs {dr}");
    // The model's own prediction is the closed form (no sampling).
    assert!(rel(r.prediction.translational_diffusion, dt) < 1e-12);
    assert!(rel(r.prediction.rotational_diffusion, dr) < 1e-12);
}

#[test]
fn prolate_spheroid_obeys_perrin() {
    // Semi-axes a = 1.5, b = 0.5 (aspect 3). Perrin (1934) in Koenig's
    // form (Biopolymers 14, 2421, 1975): S = 2 ln((a + √(a²−b²))/b)/√(a²−b²),
    // orientation-averaged D = kT S/(12πμ), tumbling
    // D_r⊥ = 3kT [(2a² − b²) S − 2a] / (32πμ (a⁴ − b⁴)).
    let r = passive("shape = \"spheroid\"\nlength = 3.0\ndiameter = 1.0");
    let (a, b) = (1.5f64, 0.5f64);
    let c = (a * a - b * b).sqrt();
    let s_ = 2.0 * ((a + c) / b).ln() / c;
    let d_avg = s_ / (12.0 * PI);
    let d_perp =
        3.0 * ((2.0 * a * a - b * b) * s_ - 2.0 * a) / (32.0 * PI * (a.powi(4) - b.powi(4)));
    let s = r.statistics.as_ref().unwrap();
    let (ft, fr) = (
        s.translational_diffusion.unwrap(),
        s.rotational_diffusion.unwrap(),
    );
    eprintln!(
        "spheroid: D {ft:.5e} vs Perrin {d_avg:.5e} ({:.2} %), D_r⊥ {fr:.5e} vs {d_perp:.5e} ({:.2} %)",
        100.0 * rel(ft, d_avg),
        100.0 * rel(fr, d_perp)
    );
    assert!(rel(ft, d_avg) < 0.03, "D {ft} vs Perrin {d_avg}");
    assert!(rel(fr, d_perp) < 0.03, "D_r⊥ {fr} vs Perrin {d_perp}");
}

/// The mobility of a part, computed here from the `resistance` command's
/// matrix (an independent path to `R`): `M = R_rig⁻¹` with `R_rig = Pᵀ R P`
/// for the swimmer's 12×12.
fn mobility_of(l: &Loaded, part: app::bem::Part, model: &str) -> nalgebra::DMatrix<f64> {
    let req = app::model::ResistanceRequest {
        part,
        model: model.into(),
        ..Default::default()
    };
    let m = app::model::resistance(l, &req, &Silent).unwrap().matrix;
    let n = m.len();
    let r = nalgebra::DMatrix::from_fn(n, n, |i, j| m[i][j]);
    let r6 = if n == 12 {
        nalgebra::DMatrix::from_fn(6, 6, |i, j| {
            r[(i, j)] + r[(i, j + 6)] + r[(i + 6, j)] + r[(i + 6, j + 6)]
        })
    } else {
        r
    };
    let sym = 0.5 * (&r6 + r6.transpose());
    sym.try_inverse().unwrap()
}

/// Short-time diffusion of a rigid body against `kT M`: `MSD(τ₁)/τ₁ →
/// 2 kT tr M_UU` and `(1 − C(τ₁))/τ₁ → kT (M_ΩΩ,yy + M_ΩΩ,zz)` (the axis is
/// `x`: `d⟨e·e₀⟩/dt = −(D_yy + D_zz)` at 0). `τ₁ = 0.005/D_⊥`, so the
/// curvature terms are ~0.5 % of the slopes; 20,000 trajectories × 10
/// intervals give 2·10⁵ independent first-lag increments, a sampling
/// spread of ~0.2 % (MSD) and ~0.3 % (correlation). Tolerance 3 %.
fn check_short_time(l: &Loaded, part: BrownianPart, res_part: app::bem::Part, model: &str) {
    let kt = 1.0;
    let m = mobility_of(l, res_part, model);
    let d_perp = kt * 0.5 * (m[(4, 4)] + m[(5, 5)]);
    let r = run(
        l,
        BrownianRequest {
            part,
            model: model.into(),
            trajectories: 20_000,
            samples: 10,
            duration: Some(0.05 / d_perp),
            seed: Some(3),
            ..Default::default()
        },
    );
    let s = r.statistics.as_ref().unwrap();
    let tau = s.lag[0];
    let msd_rate = s.msd[0] / tau;
    let decay = (1.0 - s.orientation_correlation[0]) / tau;
    let want_msd = 2.0 * kt * (m[(0, 0)] + m[(1, 1)] + m[(2, 2)]);
    let want_decay = kt * (m[(4, 4)] + m[(5, 5)]);
    eprintln!(
        "{part:?} {model}: MSD/τ {msd_rate:.5e} vs {want_msd:.5e} ({:.2} %), decay {decay:.5e} vs {want_decay:.5e} ({:.2} %)",
        100.0 * rel(msd_rate, want_msd),
        100.0 * rel(decay, want_decay)
    );
    assert!(
        rel(msd_rate, want_msd) < 0.03,
        "{part:?} {model}: MSD/τ {msd_rate} vs 2kT tr M_UU {want_msd}"
    );
    assert!(
        rel(decay, want_decay) < 0.03,
        "{part:?} {model}: (1−C)/τ {decay} vs kT(M_yy+M_zz) {want_decay}"
    );
}

#[test]
fn helix_short_time_diffusion_is_its_mobility() {
    let l = loaded("shape = \"sphere\"\ndiameter = 1.0", 1.0, "");
    check_short_time(&l, BrownianPart::Tail, app::bem::Part::Tail, "rft");
}

#[test]
fn locked_swimmer_short_time_diffusion_is_its_mobility() {
    let l = loaded("shape = \"sphere\"\ndiameter = 1.0", 1.0, "");
    check_short_time(&l, BrownianPart::Locked, app::bem::Part::Swimmer, "rft");
    check_short_time(&l, BrownianPart::Locked, app::bem::Part::Swimmer, "bem");
}

/// kT such that the swimmer (sphere D = 1 + the base case's tail, f = 1)
/// has the lateral rotational diffusion `d_r` (per period).
fn swimmer_with(d_r: f64, extra: &str) -> Loaded {
    let body = "shape = \"sphere\"\ndiameter = 1.0";
    let m = mobility_of(&loaded(body, 1.0, ""), app::bem::Part::Swimmer, "rft");
    loaded(body, d_r / (0.5 * (m[(4, 4)] + m[(5, 5)])), extra)
}

#[test]
fn passive_helix_diffuses_like_its_centre_of_mobility_at_long_times() {
    // The body centre is far from the tail's centre of mobility: its
    // short-time D (kT tr M_UU/3 there) is larger than the long-time one,
    // which every tracking point shares (the centre-of-mobility value).
    // 4,000 trajectories over 20 reorientation times; spread of the fitted
    // slope ~1.3 % (the sphere's 1.1 % at 4,000, ~0.9 % at 8,000 here),
    // tolerance 4 % (3 spreads; the two predictions differ by > 10 %).
    let l = loaded("shape = \"sphere\"\ndiameter = 1.0", 1.0, "");
    let r = run(
        &l,
        BrownianRequest {
            part: BrownianPart::Tail,
            trajectories: 4000,
            seed: Some(5),
            ..Default::default()
        },
    );
    let p = &r.prediction;
    let d = r
        .statistics
        .as_ref()
        .unwrap()
        .translational_diffusion
        .unwrap();
    eprintln!(
        "helix: long-time D {d:.5e} vs centre of mobility {:.5e} ({:.2} %); short-time at the body centre {:.5e}",
        p.long_time_translational_diffusion,
        100.0 * rel(d, p.long_time_translational_diffusion),
        p.translational_diffusion
    );
    assert!(rel(d, p.long_time_translational_diffusion) < 0.04);
    // The two predictions differ by more than the tolerance, so the test
    // tells them apart.
    assert!(
        rel(
            p.translational_diffusion,
            p.long_time_translational_diffusion
        ) > 0.1
    );
}

#[test]
fn swimmer_long_time_diffusion_is_active_brownian() {
    // D_r = 0.025 per period: 20 reorientation times over 400 periods,
    // 4,000 trajectories (39M steps). Over seeds the fitted D_eff spread by
    // ~1 % (sd); tolerance 5 % (the issue's).
    let l = swimmer_with(0.025, "");
    let r = run(
        &l,
        BrownianRequest {
            trajectories: 4000,
            seed: Some(2),
            ..Default::default()
        },
    );
    let p = &r.prediction;
    let s = r.statistics.as_ref().unwrap();
    let (d, want) = (
        s.translational_diffusion.unwrap(),
        p.effective_diffusion.unwrap(),
    );
    eprintln!(
        "swimmer: D_eff {d:.5e} vs D_∞ + v²/(6 D_r) = {want:.5e} ({:.2} %); D_r {:.5e} vs {:.5e}; v {:.5e} vs {:.5e}",
        100.0 * rel(d, want),
        s.rotational_diffusion.unwrap(),
        p.rotational_diffusion,
        s.mean_speed,
        p.speed
    );
    assert!(s.long_time_reached);
    assert!(rel(d, want) < 0.05);
    assert!(rel(s.rotational_diffusion.unwrap(), p.rotational_diffusion) < 0.03);
    assert!(rel(s.mean_speed, p.speed) < 0.03);
    // The active part dominates: the test is not passed by D_∞ alone.
    assert!(p.long_time_translational_diffusion < 0.5 * want);
}

#[test]
fn run_and_tumble_without_noise() {
    // kT = 0, tumbles at rate λ with ⟨cos θ⟩ = 1/3: the axis decorrelates
    // as e^{−λ(1 − ⟨cos θ⟩)τ}, so the fitted "D_r" is λ/3, and the
    // long-time diffusion is v²/(3λ(1 − ⟨cos θ⟩)) = v²/(2λ) (Lovely &
    // Dahlquist 1975, J. Theor. Biol. 50, 477). λ = 0.05 per period,
    // 4,000 trajectories over 20 decorrelation times (spread ~1 %, as the
    // active Brownian case); tolerance 5 %.
    let lambda = 0.05;
    let l = loaded(
        "shape = \"sphere\"\ndiameter = 1.0",
        0.0,
        &format!("tumble_rate = {lambda}"),
    );
    let r = run(
        &l,
        BrownianRequest {
            trajectories: 4000,
            seed: Some(9),
            ..Default::default()
        },
    );
    let s = r.statistics.as_ref().unwrap();
    let v = r.prediction.speed;
    let (d, dr) = (
        s.translational_diffusion.unwrap(),
        s.rotational_diffusion.unwrap(),
    );
    eprintln!(
        "run-and-tumble: D {d:.5e} vs v²/(2λ) {:.5e} ({:.2} %); decay/2 {dr:.5e} vs λ/3 {:.5e}; {} tumbles",
        v * v / (2.0 * lambda),
        100.0 * rel(d, v * v / (2.0 * lambda)),
        lambda / 3.0,
        r.tumbles
    );
    assert!(rel(dr, lambda / 3.0) < 0.03);
    assert!(rel(d, v * v / (2.0 * lambda)) < 0.05);
    // Poisson count: λ N T = 0.05 × 4000 × 600 = 120,000 ± 350.
    let expect = lambda * 4000.0 * r.duration;
    assert!(
        (r.tumbles as f64 - expect).abs() < 5.0 * expect.sqrt(),
        "{} tumbles",
        r.tumbles
    );
}

#[test]
fn ensembles_do_not_depend_on_the_thread_count() {
    let l = swimmer_with(0.025, "tumble_rate = 0.02");
    let req = BrownianRequest {
        trajectories: 37,
        samples: 20,
        duration: Some(30.0),
        seed: Some(123),
        ..Default::default()
    };
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| run(&l, req.clone()))
    };
    let (a, b, c) = (on(1), on(2), on(5));
    assert_eq!(a.ensemble, b.ensemble);
    assert_eq!(a.ensemble, c.ensemble);
    assert_eq!(a.statistics, c.statistics);
    assert!(a.tumbles > 0);
    // Another seed gives another ensemble.
    let other = run(
        &l,
        BrownianRequest {
            seed: Some(124),
            ..req.clone()
        },
    );
    assert_ne!(a.ensemble.position, other.ensemble.position);
}

fn error_of(l: &Loaded, req: BrownianRequest) -> String {
    brownian(l, &req, &Silent).unwrap_err().to_string()
}

#[test]
fn bad_inputs_name_their_field() {
    let body = "shape = \"sphere\"\ndiameter = 1.0";
    let ok = loaded(body, 1.0, "");
    // Config keys: validated when the problem is built.
    let e = Config::from_toml(
        "units = \"si\"\n[fluid]\nviscosity = 1e-3\n[body]\nshape = \"sphere\"\ndiameter = 1e-6\n[tail]\namplitude = 1e-7\nwavelength = 2e-6\nlength = 6e-6\nradius = 1e-8\n[actuation]\nfrequency = 50.0\n[thermal]\ntemperature = -3.0\n",
        "t",
    )
    .unwrap();
    let l = app::load(
        &Source::Config(Box::new(e), "t".into()),
        &Overrides::default(),
    )
    .unwrap();
    let msg = error_of(&l, BrownianRequest::default());
    assert!(
        msg.contains("thermal.temperature") && msg.contains("-3"),
        "{msg}"
    );
    let both = Config::from_toml(
        &format!("units = \"dimensionless\"\n[fluid]\nviscosity = 1.0\n[body]\n{body}\n[tail]\namplitude = 0.1\nwavelength = 0.7\nlength = 2.0\nradius = 0.05\n[actuation]\nfrequency = 1.0\n[thermal]\nkT = 1.0\ntemperature = 300.0\n"),
        "t",
    )
    .unwrap();
    let l = app::load(
        &Source::Config(Box::new(both), "t".into()),
        &Overrides::default(),
    )
    .unwrap();
    assert!(error_of(&l, BrownianRequest::default()).contains("not both"));
    // Request options.
    let msg = error_of(
        &ok,
        BrownianRequest {
            trajectories: 0,
            ..Default::default()
        },
    );
    assert!(
        msg.contains("trajectories") && msg.contains("at least 1"),
        "{msg}"
    );
    let msg = error_of(
        &ok,
        BrownianRequest {
            duration: Some(2.0),
            dt: Some(2.0),
            ..Default::default()
        },
    );
    assert!(
        msg.contains("`dt`") && msg.contains("shorter than the duration"),
        "{msg}"
    );
    let msg = error_of(
        &ok,
        BrownianRequest {
            duration: Some(-1.0),
            ..Default::default()
        },
    );
    assert!(msg.contains("duration"), "{msg}");
    // A memory plan beyond any machine: refused before anything is allocated.
    let msg = error_of(
        &ok,
        BrownianRequest {
            trajectories: 50_000_000,
            samples: 5_000_000,
            duration: Some(1.0),
            ..Default::default()
        },
    );
    assert!(
        msg.contains("trajectories") && msg.contains("samples") && msg.contains("above the limit"),
        "{msg}"
    );
    // No [thermal] table.
    let none = presets_without_thermal();
    let msg = error_of(&none, BrownianRequest::default());
    assert!(
        msg.contains("`thermal`") && msg.contains("temperature"),
        "{msg}"
    );
    // A wall with a model that has none (RFT): the wall table is named.
    let wall = loaded(
        body,
        1.0,
        "[wall]\nnormal = [0.0, 0.0, 1.0]\ndistance = 2.0",
    );
    let msg = error_of(&wall, BrownianRequest::default());
    assert!(
        msg.contains("`model`") && msg.contains("wall-table"),
        "{msg}"
    );
}

fn presets_without_thermal() -> Loaded {
    app::load(&Source::Preset("base-case".into()), &Overrides::default()).unwrap()
}

#[test]
fn sweeps_vary_thermal_keys() {
    // Two temperatures: D_r ∝ kT exactly in the model's prediction; the
    // ensembles (1,000 trajectories each, the command's default; D_r spread
    // ~1.8 %) within 6 %.
    let l = swimmer_with(0.025, "");
    let kt = l.config.thermal.unwrap().kt.unwrap();
    let axis = heliswim::analysis::sweep::Axis::parse(&format!("thermal.kT={kt:e},{:e}", 2.0 * kt))
        .unwrap();
    let req = app::sweep::SweepRequest {
        axes: vec![axis],
        model: app::sweep::SweepModel::Brownian,
        ..Default::default()
    };
    let r = app::sweep::sweep(&l.config, &req, &Silent).unwrap();
    let col = |name: &str| r.columns.iter().find(|(n, _)| n == name).unwrap().1.clone();
    let (pred, fit) = (
        col("predicted_rotational_diffusion"),
        col("rotational_diffusion"),
    );
    assert!((pred[1] / pred[0] - 2.0).abs() < 1e-12, "{pred:?}");
    for i in 0..2 {
        assert!(
            rel(fit[i], pred[i]) < 0.06,
            "case {i}: {} vs {}",
            fit[i],
            pred[i]
        );
    }
    assert_eq!(r.status, ["ok", "ok"]);
}

mod fuzz {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]
        /// Any kT, tumble rate, counts, duration and step: an answer with
        /// finite statistics or one error, never a panic.
        #[test]
        fn never_panics(
            kt in prop_oneof![Just(f64::NAN), Just(-1.0), Just(0.0), Just(1e300), 1e-6..10.0f64],
            tumble in prop_oneof![Just(None), Just(Some(f64::INFINITY)), Just(Some(-1.0)), (0.0..1.0f64).prop_map(Some)],
            trajectories in 0usize..4,
            samples in 0usize..8,
            duration in prop_oneof![Just(None), Just(Some(f64::NAN)), Just(Some(-2.0)), (0.1..5.0f64).prop_map(Some)],
            dt_fraction in prop_oneof![Just(None), Just(Some(0.0)), Just(Some(2.0)), (1e-3..1.0f64).prop_map(Some)],
            part in prop_oneof![Just(BrownianPart::Swimmer), Just(BrownianPart::Locked), Just(BrownianPart::Body), Just(BrownianPart::Tail)],
        ) {
            let extra = tumble.map_or(String::new(), |t| format!("tumble_rate = {t:e}"));
            let text = format!(
                "units = \"dimensionless\"\n[fluid]\nviscosity = 1.0\n[body]\nshape = \"sphere\"\ndiameter = 1.0\n[tail]\namplitude = 0.1\nwavelength = 0.6666666666666666\nlength = 2.0\nradius = 0.05\n[actuation]\nfrequency = 1.0\n[thermal]\nkT = {kt:e}\n{extra}\n"
            );
            let Ok(c) = Config::from_toml(&text, "fuzz") else { return Ok(()); };
            let l = app::load(&Source::Config(Box::new(c), "fuzz".into()), &Overrides::default()).unwrap();
            let req = BrownianRequest {
                part,
                trajectories,
                samples,
                duration,
                dt: dt_fraction.map(|f| f * duration.unwrap_or(1.0)),
                ..Default::default()
            };
            if let Ok(r) = brownian(&l, &req, &Silent) {
                prop_assert!(r.statistics.as_ref().unwrap().msd.iter().all(|v| v.is_finite()));
                prop_assert!(r.ensemble.position.iter().all(|v| v.is_finite()));
            }
        }
    }
}
