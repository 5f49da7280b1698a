//! Output writers: CSV time series and the finite-number check of JSON reports.

use crate::error::{Error, Result, all_finite};
use crate::kinematics::Trajectory;

/// Reject any non-finite number in a JSON tree (serde_json writes them as `null`).
pub fn check_json_finite(v: &serde_json::Value) -> Result<()> {
    fn walk(v: &serde_json::Value, path: &str) -> Result<()> {
        match v {
            serde_json::Value::Null => {
                Err(Error::NonFinite(format!("`{path}` is NaN or infinite")))
            }
            serde_json::Value::Array(a) => a
                .iter()
                .enumerate()
                .try_for_each(|(i, x)| walk(x, &format!("{path}[{i}]"))),
            serde_json::Value::Object(o) => o
                .iter()
                .try_for_each(|(k, x)| walk(x, &format!("{path}.{k}"))),
            _ => Ok(()),
        }
    }
    walk(v, "result")
}

/// CSV header of a trajectory time series.
pub const CSV_HEADER: [&str; 35] = [
    "t",
    "x",
    "y",
    "z",
    "qw",
    "qx",
    "qy",
    "qz",
    "tail_phase",
    "u_x",
    "u_y",
    "u_z",
    "omega_x",
    "omega_y",
    "omega_z",
    "v_lab_x",
    "v_lab_y",
    "v_lab_z",
    "omega_lab_x",
    "omega_lab_y",
    "omega_lab_z",
    "f_body_x",
    "f_body_y",
    "f_body_z",
    "t_body_x",
    "t_body_y",
    "t_body_z",
    "f_tail_x",
    "f_tail_y",
    "f_tail_z",
    "t_tail_x",
    "t_tail_y",
    "t_tail_z",
    "motor_torque",
    "motor_power",
];

/// One sample as the row of [`CSV_HEADER`] (lab-frame position and
/// orientation, swimmer-frame velocities, forces and torques, lab-frame
/// velocities).
pub fn sample_row(s: &crate::kinematics::Sample) -> [f64; 35] {
    let q = s.orientation.quaternion();
    let st = &s.state;
    let mut row = [0.0; 35];
    row[..9].copy_from_slice(&[
        s.time,
        s.position.x,
        s.position.y,
        s.position.z,
        q.w,
        q.i,
        q.j,
        q.k,
        s.tail_phase,
    ]);
    for (k, v) in [
        st.velocity,
        st.angular_velocity,
        s.velocity_lab,
        s.angular_velocity_lab,
        st.body_force,
        st.body_torque,
        st.tail_force,
        st.tail_torque,
    ]
    .iter()
    .enumerate()
    {
        row[9 + 3 * k..12 + 3 * k].copy_from_slice(&[v.x, v.y, v.z]);
    }
    row[33] = st.motor_torque;
    row[34] = st.motor_power;
    row
}

/// The time series as named columns (the CSV's header and values), checked finite.
pub fn columns(traj: &Trajectory) -> Result<Vec<(&'static str, Vec<f64>)>> {
    let mut cols: Vec<(&'static str, Vec<f64>)> = CSV_HEADER
        .iter()
        .map(|h| (*h, Vec::with_capacity(traj.samples.len())))
        .collect();
    for s in &traj.samples {
        let row = sample_row(s);
        all_finite("trajectory sample", &row)?;
        for (c, x) in cols.iter_mut().zip(row) {
            c.1.push(x);
        }
    }
    Ok(cols)
}

/// Write a trajectory as CSV (one row per sample; columns of [`CSV_HEADER`]).
pub fn write_csv<W: std::io::Write>(traj: &Trajectory, w: W) -> Result<()> {
    let mut wr = csv::Writer::from_writer(w);
    let err = |e: csv::Error| Error::Output(e.to_string());
    wr.write_record(CSV_HEADER).map_err(err)?;
    for s in &traj.samples {
        let row = sample_row(s);
        all_finite("trajectory sample", &row)?;
        wr.write_record(row.iter().map(|x| format!("{x:.12e}")))
            .map_err(err)?;
    }
    wr.flush().map_err(|e| Error::Output(e.to_string()))?;
    Ok(())
}

/// Write a trajectory time series to a CSV file at `path`.
pub fn write_csv_file(traj: &Trajectory, path: &std::path::Path) -> Result<()> {
    let f = std::fs::File::create(path)
        .map_err(|e| Error::Output(format!("{}: {e}", path.display())))?;
    write_csv(traj, std::io::BufWriter::new(f))
}
