//! The paper's parametric studies (Figs. 8–10) with the boundary-integral
//! solver: which of its qualitative findings hold.

use heliswim::analysis::study::{StudyParameter, paper_grid, run};
use heliswim::config::presets;

#[test]
#[ignore = "slow tier (scripts/test-all runs it): heavy boundary-integral work"]
fn qualitative_findings_of_figs_8_to_10() {
    let base = presets::get("base-case").unwrap().config;
    let waves = run(
        &base,
        StudyParameter::Waves,
        &paper_grid(StudyParameter::Waves),
        32,
        &|| {},
    )
    .unwrap();
    let amp = run(
        &base,
        StudyParameter::Amplitude,
        &paper_grid(StudyParameter::Amplitude),
        32,
        &|| {},
    )
    .unwrap();
    let at = |v: f64| {
        waves
            .iter()
            .position(|r| (r.value - v).abs() < 1e-12)
            .unwrap()
    };
    let lat = |i: usize| waves[i].hi.upsilon_t_lateral;
    let phi = |i: usize| waves[i].hi.phase_angle;
    // Fig. 8(b): local maxima of the lateral amplitude correction at N_λ = 1.25, 2.25, 3.25.
    for n in [1.25, 2.25, 3.25] {
        let i = at(n);
        assert!(
            lat(i) > lat(i - 1) && lat(i) > lat(i + 1),
            "Υ_T,yz max at {n}"
        );
    }
    // ... and local minima at whole waves N_λ = 2, 3 (at N_λ = 1 the minimum sits at 0.75).
    for n in [2.0, 3.0] {
        let i = at(n);
        assert!(
            lat(i) < lat(i - 1) && lat(i) < lat(i + 1),
            "Υ_T,yz min at {n}"
        );
    }
    // Fig. 10(a): phase-angle minima at N_λ = 1.25, 2.25, 3.25 (φ in [0, 2π)),
    // maxima at the half waves 1.5, 2.5, 3.5.
    for n in [1.25, 2.25, 3.25] {
        let i = at(n);
        assert!(phi(i) < phi(i - 1) && phi(i) < phi(i + 1), "φ min at {n}");
    }
    for n in [1.5, 2.5, 3.5] {
        let i = at(n);
        assert!(phi(i) > phi(i - 1) && phi(i) > phi(i + 1), "φ max at {n}");
    }
    // Fig. 8(c): Υ_R,x falls with N_λ.
    assert!(
        waves
            .windows(2)
            .all(|w| w[1].hi.upsilon_r_x < w[0].hi.upsilon_r_x)
    );
    // Fig. 9(a): Υ_T,x grows with B₀, close to linearly (R² of a line fit).
    let x: Vec<f64> = amp.iter().map(|r| r.value).collect();
    let y: Vec<f64> = amp.iter().map(|r| r.hi.upsilon_t_x).collect();
    assert!(y.windows(2).all(|w| w[1] > w[0]));
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let syy: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
    let r2 = sxy * sxy / (sxx * syy);
    assert!(r2 > 0.97, "R² = {r2}");
    // Fig. 9(c): Υ_R,x decreases toward 1 as B₀ grows.
    assert!(
        amp.windows(2)
            .all(|w| w[1].hi.upsilon_r_x < w[0].hi.upsilon_r_x && w[1].hi.upsilon_r_x > 1.0)
    );
}
