//! The paper's numbers in the fast tier, on coarse meshes (the slow tier
//! repeats them at the default and refined meshes): Table IV's minicell in
//! its channel and Table VI's HI coefficients of the base case.

use heliswim::app::{self, BemOverrides, Overrides, Silent, Source};
use std::f64::consts::PI;

fn load(name: &str) -> app::Loaded {
    app::load(&Source::Preset(name.into()), &Overrides::default()).unwrap()
}

fn coarse() -> BemOverrides {
    BemOverrides {
        mesh: Some(0.75),
        ..Default::default()
    }
}

#[test]
fn table_iv_minicell_on_a_coarse_mesh() {
    // The dimensionless E. coli minicell in its 10 × 10 channel at mesh ×0.75
    // (7,185 unknowns, ~1.6 s): the paper's CFD gives V_x = 0.194 D f and
    // Ω_x = 0.3647 f. Measured 0.19226 (−0.9 %) and 0.36906 (+1.2 %); the
    // bar is 2 %, the size of the differences at the default mesh (0.1921,
    // 0.3692) plus the coarse mesh's own change (< 0.1 %).
    let input = load("e-coli-minicell-cfd");
    let cfd = input.preset.as_ref().unwrap().cfd.unwrap();
    let req = app::bem::BemRequest {
        overrides: coarse(),
        ..Default::default()
    };
    let r = app::bem::bem(&input, &req, &Silent).unwrap();
    let v = r.mean_velocity[0].abs();
    let w = r.mean_angular_velocity[0].abs() / (2.0 * PI);
    assert!((v / cfd.velocity - 1.0).abs() < 0.02, "V_x = {v}");
    assert!((w / cfd.rotation - 1.0).abs() < 0.02, "Ω_x = {w}");
}

#[test]
fn table_vi_coefficients_on_a_coarse_mesh() {
    // The base case in its channel at mesh ×0.75 (1,731 unknowns): the paper
    // gives Υ_T,x = 2.24 and Υ_R,x = 1.09. Measured 2.092 (−6.6 %: the
    // difference the default and refined meshes show too, 2.091 and 2.09,
    // so the paper's CFD and this solver differ, not the mesh) and 1.073
    // (−1.5 %); bars 10 % and 3 %, as the slow tier's.
    let input = load("base-case");
    let t6 = input.preset.as_ref().unwrap().table6.unwrap();
    let req = app::hi::HiRequest {
        overrides: coarse(),
        quick: true,
        ..Default::default()
    };
    let h = app::hi::hi(&input, &req, &Silent).unwrap().main.hi;
    assert!((h.upsilon_t_x / t6.upsilon_t_x - 1.0).abs() < 0.10, "{h:?}");
    assert!((h.upsilon_r_x / t6.upsilon_r_x - 1.0).abs() < 0.03, "{h:?}");
}
