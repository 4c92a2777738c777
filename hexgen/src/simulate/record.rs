//! The run as CSV: one row per sample, a header naming each leg's actuator, fixed number formats.
//!
//! Time is written with nine decimals (`{:.9}`), every other number with ten
//! significant digits (`{:.9e}`): the same run always gives the same bytes,
//! and an error of 1e-12 is as readable as a force of 1e2.

use std::io::{self, Write};

use super::{Actuator, Run, rotation};

/// The columns: time; the plant's pose (position, roll-pitch-yaw of
/// `R = Rz Ry Rx`); the tracking error (`p − p_ref`, `log(R R_refᵀ)`); the
/// six commanded forces; the six actuators' positions. The last two are
/// named by each leg's kind ([`Actuator::columns`]): for a U-P-S robot
///
/// ```text
/// time_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,
/// error_x_m,error_y_m,error_z_m,error_rx_rad,error_ry_rad,error_rz_rad,
/// force_1_N,…,force_6_N,length_1_m,…,length_6_m
/// ```
///
/// (one line), and `torque_i_Nm`, `crank_i_rad` for a rotary leg,
/// `slider_i_m` for a slider's.
pub fn csv_header(actuators: &[Actuator; 6]) -> String {
    let mut columns: Vec<String> = [
        "time_s",
        "x_m",
        "y_m",
        "z_m",
        "roll_rad",
        "pitch_rad",
        "yaw_rad",
        "error_x_m",
        "error_y_m",
        "error_z_m",
        "error_rx_rad",
        "error_ry_rad",
        "error_rz_rad",
    ]
    .map(String::from)
    .to_vec();
    let named: Vec<[String; 2]> = (0..6).map(|i| actuators[i].columns(i + 1)).collect();
    columns.extend(named.iter().map(|[_, force]| force.clone()));
    columns.extend(named.into_iter().map(|[position, _]| position));
    columns.join(",")
}

/// The columns a run on encoders adds: the forward kinematics' iterations,
/// residual (the actuated coordinates' unit; NaN on a fault) and fault
/// (0 or 1), and the error of the pose it gave (`p̂ − p`, `log(R̂ Rᵀ)`).
pub const CSV_FK_COLUMNS: &str = "fk_iterations,fk_residual,fk_fault,\
estimate_error_x_m,estimate_error_y_m,estimate_error_z_m,\
estimate_error_rx_rad,estimate_error_ry_rad,estimate_error_rz_rad";

/// Writes [`csv_header`] (and [`CSV_FK_COLUMNS`] for a run on encoders) and
/// one line per sample.
pub fn write_csv(run: &Run, mut out: impl Write) -> io::Result<()> {
    let encoders = run.samples.iter().any(|s| s.fk.is_some());
    let header = csv_header(&run.actuators);
    if encoders {
        writeln!(out, "{header},{CSV_FK_COLUMNS}")?;
    } else {
        writeln!(out, "{header}")?;
    }
    for sample in &run.samples {
        let rpy = rotation::rpy(&rotation::matrix(&sample.state.rotation));
        write!(out, "{:.9}", sample.time)?;
        let numbers = sample
            .state
            .position
            .iter()
            .chain(&rpy)
            .chain(&sample.error)
            .chain(&sample.forces)
            .chain(&sample.actuators);
        for x in numbers {
            write!(out, ",{x:.9e}")?;
        }
        if let Some(fk) = &sample.fk {
            write!(
                out,
                ",{},{:.9e},{}",
                fk.iterations,
                fk.residual,
                u8::from(fk.fault)
            )?;
            for x in &fk.estimate_error {
                write!(out, ",{x:.9e}")?;
            }
        }
        writeln!(out)?;
    }
    out.flush()
}
