//! Output: CSV tables, plots, VTK files and the report's HTML page. The top
//! of the crate's data flow (config → problem → model → solve → analyses →
//! output): writers take plain series and reports, compute no physics, and
//! never import the analyses (`scripts/check-modules` checks the graph).

pub mod csv;
pub mod html;
pub mod plot;
pub mod units;
pub mod vtk;
