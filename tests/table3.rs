//! Table III from the boundary-integral model: the numbers come from the
//! library, and the boundary-integral prediction is converged under mesh
//! refinement (the comparison with the observations is reported, not asserted).

use heliswim::app::{self, Overrides, Silent, Source};

#[test]
#[ignore = "slow tier (scripts/test-all runs it): a 21,594-unknown solve, 3.8 GB, ~2 minutes"]
fn v_alginolyticus_row_is_converged_and_consistent() {
    let t = app::table3::table3(&["v-alginolyticus"], true, &Silent).unwrap();
    let r = &t.rows[0];
    // Converged: speed and rotation change by less than 1 % under refinement ×1.5.
    let c = r.mesh_change.unwrap();
    assert!(c[0] < 0.01 && c[1] < 0.01, "mesh change {c:?}");
    assert!(r.unknowns[1] > 2 * r.unknowns[0]);
    // The row's numbers are the library's own: RFT as `heliswim rft` gives it,
    let input = app::load(
        &Source::Preset("v-alginolyticus".into()),
        &Overrides::default(),
    )
    .unwrap();
    let rft = app::rft::rft(&input, &app::rft::RftRequest { phases: 64 }, &Silent).unwrap();
    assert_eq!(r.rft_lab_frame.speed, rft.mean_velocity[0].abs());
    // the BEM factors as `heliswim hi --quick` extracts them,
    let hi = app::hi::hi(
        &input,
        &app::hi::HiRequest {
            quick: true,
            ..Default::default()
        },
        &Silent,
    )
    .unwrap();
    assert_eq!(r.bem_extracted.upsilon_t_x, hi.main.hi.upsilon_t_x);
    assert_eq!(r.bem_extracted.upsilon_r_x, hi.main.hi.upsilon_r_x);
    // and the calibrated factors reproduce the observation (to the 1e-10 tolerance).
    let cal = app::rft::calibrate(&input, &Default::default(), &Silent).unwrap();
    assert_eq!(r.calibrated.upsilon_t_x, cal.upsilon_t_x);
    assert!((cal.speed / r.observed.speed - 1.0).abs() < 1e-9);
    // Signed errors are (model − observed)/observed.
    let e = (r.bem.speed - r.observed.speed) / r.observed.speed;
    assert_eq!(r.bem_error[0], e);
}
