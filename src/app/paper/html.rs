//! The page of `heliswim report` ([`super`]): the paper's values
//! beside heliswim's, section by section.

use super::{FIG3_PAPER_ERRORS, PaperReport};
use crate::geometry::TubeEnd;
use crate::output::html::Page;

fn f(v: f64, d: usize) -> String {
    format!("{v:.d$}")
}

fn pct(v: f64) -> String {
    format!("{:+.1} %", 100.0 * v)
}

/// The whole `index.html`.
pub fn page(r: &PaperReport) -> String {
    let mut p = Page::default();
    table3(&mut p, r);
    table4(&mut p, r);
    table6(&mut p, r);
    fig3(&mut p, r);
    figs(&mut p, r);
    let intro = format!(
        "Tabak & Yesilyurt, \"Improved kinematic models for two-link helical micro/nano-swimmers\": every table and figure heliswim covers, the paper's values beside heliswim's ({}; {:.0} s on this machine). Every number is also in report.json. Conventions: swimmer frame, x along the body axis, tail on +x; speeds are magnitudes unless signed.",
        if r.quick {
            "--quick: no mesh refinements, no joint table, robot tails in free space"
        } else {
            "full run"
        },
        r.seconds
    );
    p.render("heliswim — the paper reproduced", &intro)
}

fn table3(p: &mut Page, r: &PaperReport) {
    p.heading("Table III");
    p.paragraph("Three bacteria (observations by Chattopadhyay & Wu 2006, via the paper's Table III): speed U_x (µm/s) and body rotation Ω_x (Hz). The boundary-integral prediction has no fitted factor; errors are signed against the observation.");
    let rows: Vec<Vec<String>> = r
        .table3
        .rows
        .iter()
        .map(|x| {
            let um = |v: f64| f(v * 1e6, 1);
            vec![
                x.species.clone(),
                format!("{}, {}", um(x.observed.speed), f(x.observed.rotation_hz, 1)),
                format!(
                    "{}, {}",
                    um(x.paper_rft.speed),
                    f(x.paper_rft.rotation_hz, 1)
                ),
                format!(
                    "{}, {}",
                    um(x.rft_lab_frame.speed),
                    f(x.rft_lab_frame.rotation_hz, 1)
                ),
                format!(
                    "{}, {}",
                    um(x.rft_body_frame.speed),
                    f(x.rft_body_frame.rotation_hz, 1)
                ),
                format!("{}, {}", um(x.bem.speed), f(x.bem.rotation_hz, 1)),
                format!("{}, {}", pct(x.bem_error[0]), pct(x.bem_error[1])),
                x.mesh_change.map_or("—".into(), |m| {
                    format!("{:.2} %, {:.2} %", 100.0 * m[0], 100.0 * m[1])
                }),
                format!(
                    "{}, {}",
                    f(x.paper_calibrated.upsilon_t_x, 2),
                    f(x.paper_calibrated.upsilon_r_x, 3)
                ),
                format!(
                    "{}, {}",
                    f(x.calibrated.upsilon_t_x, 2),
                    f(x.calibrated.upsilon_r_x, 3)
                ),
                format!(
                    "{}, {}",
                    f(x.bem_extracted.upsilon_t_x, 2),
                    f(x.bem_extracted.upsilon_r_x, 3)
                ),
            ]
        })
        .collect();
    p.table(
        &[
            "species",
            "observed",
            "paper RFT",
            "heliswim RFT (lab)",
            "heliswim RFT (body frame)",
            "boundary integral",
            "BEM error",
            "BEM mesh change ×1.5",
            "paper Υ_T,x, Υ_R,x",
            "heliswim calibrated",
            "BEM-extracted",
        ],
        &rows,
    );
}

fn table4(p: &mut Page, r: &PaperReport) {
    p.heading("Table IV");
    p.paragraph("E. coli minicell, dimensionless (D = 1, f = 1, μ = 21376): the paper's CFD in a channel of 10 body diameters against heliswim's boundary integral (V_x / D f, Ω_x / ω).");
    let rows: Vec<Vec<String>> = r
        .table4
        .iter()
        .map(|x| {
            vec![
                x.domain.clone(),
                x.paper.map_or("—".into(), |(v, w)| format!("{v}, {w}")),
                format!("{}, {}", f(x.bem_velocity, 4), f(x.bem_rotation, 4)),
                x.paper.map_or("—".into(), |(v, w)| {
                    format!(
                        "{}, {}",
                        pct((x.bem_velocity - v) / v),
                        pct((x.bem_rotation - w) / w)
                    )
                }),
                format!("{}, {}", f(x.rft_velocity, 4), f(x.rft_rotation, 4)),
                x.unknowns.to_string(),
            ]
        })
        .collect();
    p.table(
        &[
            "domain",
            "paper CFD",
            "boundary integral",
            "difference",
            "RFT (free space)",
            "unknowns",
        ],
        &rows,
    );
}

fn table6(p: &mut Page, r: &PaperReport) {
    p.heading("Table VI");
    let h = &r.table6;
    p.paragraph("HI coefficients of the base case (eqs. 15–19): the paper's CFD in its channel against heliswim's boundary integral.");
    let mut rows = Vec::new();
    if let Some(t) = h.paper {
        rows.push(vec![
            "paper (CFD, channel)".into(),
            f(t.upsilon_t_x, 2),
            f(t.upsilon_t_lateral, 2),
            f(t.upsilon_r_x, 2),
            f(t.phase_angle_over_pi, 2),
        ]);
    }
    let row = |name: &str, x: &crate::analysis::hi::HiCoefficients| {
        vec![
            name.to_string(),
            f(x.upsilon_t_x, 4),
            f(x.upsilon_t_lateral, 4),
            f(x.upsilon_r_x, 4),
            f(x.phase_angle_over_pi, 4),
        ]
    };
    rows.push(row("heliswim, channel", &h.main.hi));
    if let Some(x) = &h.refined {
        rows.push(row("heliswim, channel, mesh ×1.5", &x.hi));
    }
    if let Some(x) = &h.free_space {
        rows.push(row("heliswim, free space", &x.run.hi));
    }
    p.table(&["case", "Υ_T,x", "Υ_T,yz", "Υ_R,x", "φ/π"], &rows);
    match &h.joint {
        None => {
            p.paragraph("Joint-sensitivity table: not computed with --quick.");
        }
        Some(j) => {
            p.paragraph("Joint sensitivity: the lateral pair depends on how body and tail meet (the paper: \"apart from each other with the tail radius\"). Clearance × tube ends, mesh refined ×1.5 (change under that refinement in brackets).");
            let rows: Vec<Vec<String>> = j
                .rows
                .iter()
                .enumerate()
                .map(|(i, x)| {
                    let (hh, m) = (&x.refined.hi, &x.mesh_change);
                    vec![
                        format!("{} r_t", x.clearance_over_rt),
                        match x.end {
                            TubeEnd::Round => "round".into(),
                            TubeEnd::Flat => "flat".into(),
                        },
                        format!("{} ({:.1e})", f(hh.upsilon_t_x, 4), m.upsilon_t_x),
                        format!(
                            "{} ({:.1e})",
                            f(hh.upsilon_t_lateral, 4),
                            m.upsilon_t_lateral
                        ),
                        format!("{} ({:.1e})", f(hh.upsilon_r_x, 4), m.upsilon_r_x),
                        format!("{} ({:.1e})", f(hh.phase_angle_over_pi, 4), m.phase_angle),
                        format!(
                            "{}{}",
                            x.lateral_distance_to_paper.map_or("—".into(), |d| f(d, 3)),
                            if j.closest == Some(i) {
                                " (closest)"
                            } else {
                                ""
                            }
                        ),
                    ]
                })
                .collect();
            p.table(
                &[
                    "clearance",
                    "ends",
                    "Υ_T,x",
                    "Υ_T,yz",
                    "Υ_R,x",
                    "φ/π",
                    "distance to the paper's (Υ_T,yz, φ)",
                ],
                &rows,
            );
        }
    }
}

fn fig3(p: &mut Page, r: &PaperReport) {
    p.heading("Fig. 3");
    p.paragraph(&format!(
        "cm-scale robot tails 1–4 ({}): V_x / λf and Ω_x / ω. {FIG3_PAPER_ERRORS}.",
        if r.quick {
            "in free space: --quick"
        } else {
            "in their sealed 35 mm glass tube"
        }
    ));
    let rows: Vec<Vec<String>> = r
        .fig3
        .iter()
        .map(|x| {
            vec![
                x.case.clone(),
                x.domain.clone(),
                f(x.bem_velocity, 4),
                f(x.bem_rotation, 4),
                f(x.rft_velocity, 4),
                f(x.rft_rotation, 4),
                x.unknowns.to_string(),
            ]
        })
        .collect();
    p.table(
        &[
            "tail",
            "domain",
            "BEM V_x/λf",
            "BEM Ω_x/ω",
            "RFT V_x/λf",
            "RFT Ω_x/ω",
            "unknowns",
        ],
        &rows,
    );
    p.figure(
        &r.fig3_plot,
        "Fig. 3: boundary integral and RFT per robot tail",
    );
}

fn figs(p: &mut Page, r: &PaperReport) {
    let b = &r.base_case;
    p.heading("Fig. 4");
    p.paragraph(&format!(
        "One period of the base case in its channel ({} samples): mean V_x = {:.5} D f, mean Ω_x = {:.5} rad f, lateral amplitude {:.5} D f. The paper plots its CFD over several periods; the motion is periodic.",
        b.samples, b.mean_velocity[0], b.mean_rotation, b.lateral_amplitude
    ));
    p.figure(&b.fig4, "Fig. 4: V_x, V_y, V_z and Ω_x over one period");
    let fl = &r.flow;
    for (fig, body, k) in [("Fig. 5", "sphere", 0usize), ("Fig. 6", "streamlined", 1)] {
        p.heading(fig);
        p.paragraph(&format!(
            "{} body, xy plane, free space, lab frame, at the tail phase ψ = {:.3} rad where V_y crosses zero (the paper's instant). (a) dragged: the swimming velocities imposed with the tail not spinning; (b) tail rotating. Velocity gradient D/20 off the body: back (tail side) {:.3} → {:.3} 1/T when the tail rotates (×{:.2}); front {:.3} → {:.3}. The paper's observation — streamlines compressed behind the body when the tail rotates — is this increase.",
            if body == "sphere" { "Spherical" } else { "Least-drag (streamlined)" },
            fl.phase,
            fl.cases[2 * k].back_gradient,
            fl.cases[2 * k + 1].back_gradient,
            fl.compression[k],
            fl.cases[2 * k].front_gradient,
            fl.cases[2 * k + 1].front_gradient,
        ));
        for c in &fl.cases[2 * k..2 * k + 2] {
            p.figure(
                &c.plot,
                &format!(
                    "{fig}({}): {body} body, tail {}",
                    if c.tail_rotating { "b" } else { "a" },
                    if c.tail_rotating {
                        "rotating"
                    } else {
                        "not rotating (dragged)"
                    }
                ),
            );
        }
    }
    p.heading("Fig. 7");
    p.paragraph(&format!(
        "Lateral force of the fluid on the body over one period: relative L2 error of classic RFT (−D V) {:.3}, of the improved model (eq. 19, Υ_T,yz = {:.4}, φ/π = {:.4}) {:.1e}.",
        b.hi.lateral_force_error_classic,
        b.hi.upsilon_t_lateral,
        b.hi.phase_angle_over_pi,
        b.hi.lateral_force_error_improved
    ));
    p.figure(&b.fig7, "Fig. 7: y- and z-force on the body");
    let s = &r.studies.study;
    let tab = |rows: &[crate::analysis::study::StudyRow]| -> Vec<Vec<String>> {
        rows.iter()
            .map(|x| {
                vec![
                    f(x.value, 3),
                    f(x.hi.upsilon_t_x, 4),
                    f(x.hi.upsilon_t_lateral, 4),
                    f(x.hi.upsilon_r_x, 4),
                    f(x.hi.phase_angle_over_pi, 4),
                ]
            })
            .collect()
    };
    p.heading("Fig. 8");
    p.paragraph("Amplitude corrections against the number of waves N_λ (tail length fixed), boundary integral in the channel.");
    p.figure(
        &r.studies.waves_plot,
        "Fig. 8 (and Fig. 10(a), its φ/π panel)",
    );
    p.table(
        &["N_λ", "Υ_T,x", "Υ_T,yz", "Υ_R,x", "φ/π"],
        &tab(&s.waves.rows),
    );
    p.heading("Fig. 9");
    p.paragraph("Amplitude corrections against the wave amplitude B₀.");
    p.figure(
        &r.studies.amplitude_plot,
        "Fig. 9 (and Fig. 10(b), its φ/π panel)",
    );
    p.table(
        &["B₀", "Υ_T,x", "Υ_T,yz", "Υ_R,x", "φ/π"],
        &tab(&s.amplitude.rows),
    );
    p.heading("Fig. 10");
    p.paragraph("Phase-angle corrections φ/π: the φ/π panels of the Fig. 8 and Fig. 9 plots and the last columns of their tables.");
}
