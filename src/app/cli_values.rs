//! Command-line values whose help states numbers kept elsewhere in the
//! library (clap's derive would copy the doc comment, rustdoc links and all,
//! and the config module cannot name the solver's constants).

use crate::config::mesh::Solver;
use crate::hydro::bem::{fast, mixed};

/// What `--solver NAME` does, with the thresholds and tolerance the solver
/// uses (one source: the constants in `hydro::bem`).
pub fn solver_help(s: Solver) -> String {
    match s {
        Solver::Auto => format!(
            "The fast solve (hmatrix) above {} unknowns when a channel wall holds at most {:.0} % \
             of the panels; the mixed-precision dense solve otherwise",
            fast::AUTO_THRESHOLD,
            100.0 * fast::AUTO_WALL_SHARE
        ),
        Solver::Dense => "Dense LU in double precision (the reference)".into(),
        Solver::Hmatrix => "H-matrix, GMRES and overlapping Schwarz".into(),
        Solver::Mixed => format!(
            "Dense LU in single precision preconditioning GMRES on the double-precision matrix, \
             to a relative residual of {:.0e}; the double-precision LU when that fails",
            mixed::DENSE_TOL
        ),
    }
}

#[cfg(feature = "cli")]
impl clap::ValueEnum for Solver {
    fn value_variants<'a>() -> &'a [Self] {
        &Solver::ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(clap::builder::PossibleValue::new(self.name()).help(solver_help(*self)))
    }
}

#[cfg(all(test, feature = "cli"))]
mod tests {
    use super::*;

    #[test]
    fn every_solver_parses_by_its_config_name() {
        for s in Solver::ALL {
            let v = <Solver as clap::ValueEnum>::from_str(s.name(), false).unwrap();
            assert_eq!(v, s);
            assert_eq!(Solver::parse("mesh.solver", s.name()).unwrap(), s);
        }
        assert!(solver_help(Solver::Auto).contains(&fast::AUTO_THRESHOLD.to_string()));
    }
}
