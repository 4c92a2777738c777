//! One walk toward a singularity: its states, the exact answers there, and
//! what every engine said, measured against them.

use std::fmt::Write as _;

use hexgen::Geometry;
use hexgen::model::{Checks, Kind};
use hexgen::state::{DdmInput, DdmOutput, IdmInput, IdmOutput};

use crate::subjects::{Status, Subject};
use crate::truth;

/// Machine epsilon of f64, the unit of every bound below.
pub const EPSILON: f64 = f64::EPSILON;

/// The constant of the bounds `relative error ≤ C ε κ`. A backward-stable
/// 6x6 solve is good to about `n² u = 18 ε` times its conditioning, and
/// each leg adds a few roundings; the walks measure at most 0.9 (IDM),
/// 18 (DDM, where κ leaves out the cancellation in `Jᵀ τ − h`) and 6
/// (round trip) (docs/guarantees.md).
pub const C: f64 = 64.0;

/// The exact answers at one step of a walk.
pub struct Exact {
    pub idm: IdmOutput,
    pub idm_checks: Checks<f64>,
    /// The DDM's answer for the walk's moderate forces.
    pub ddm: DdmOutput,
    pub ddm_checks: Checks<f64>,
}

impl Exact {
    pub fn at(geometry: &Geometry, idm: &IdmInput, forces: [f64; 6]) -> Self {
        let (idm_answer, idm_checks) = truth::idm(geometry, idm);
        let (ddm, ddm_checks) = truth::ddm(geometry, &ddm_input(idm, forces));
        Exact {
            idm: idm_answer,
            idm_checks,
            ddm,
            ddm_checks,
        }
    }

    /// The smallest `|s × u|` of the six legs.
    pub fn sine(&self) -> f64 {
        self.idm_checks
            .u_joint_sines
            .iter()
            .fold(f64::INFINITY, |m, &x| m.min(x))
    }

    /// What every engine must say, from the exact checks.
    pub fn expected(&self, geometry: &Geometry) -> (Status, Status) {
        let status = |r: Result<(), hexgen::ModelError>| match r {
            Ok(()) => Status::Answered,
            Err(e) => Status::from(&e),
        };
        (
            status(self.idm_checks.verdict(geometry, Kind::Idm)),
            status(self.ddm_checks.verdict(geometry, Kind::Ddm)),
        )
    }

    /// The IDM's conditioning for an engine whose U-joint error grows as
    /// `(1/|s × u|)^power`: `1/rcond + (1/|s × u|)^power`.
    pub fn idm_conditioning(&self, power: i32) -> f64 {
        1.0 / self.idm_checks.conditioning + self.sine().recip().powi(power)
    }

    /// The DDM's: `1/pivot`, times `(1/|s × u|)^(power − 1)`.
    pub fn ddm_conditioning(&self, power: i32) -> f64 {
        self.sine().recip().powi(power - 1) / self.ddm_checks.conditioning
    }
}

fn ddm_input(idm: &IdmInput, forces: [f64; 6]) -> DdmInput {
    DdmInput {
        state: idm.state,
        forces,
    }
}

/// `max |actual − expected| / max |expected|` (NaN is infinitely far).
pub fn relative(actual: &[f64], expected: &[f64]) -> f64 {
    let scale = expected.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let worst = actual
        .iter()
        .zip(expected)
        .fold(0.0f64, |m, (a, e)| m.max((a - e).abs()));
    if worst.is_nan() {
        f64::INFINITY
    } else {
        worst / scale
    }
}

fn flat<const N: usize>(rows: &[[f64; 3]; N]) -> Vec<f64> {
    rows.iter().flatten().copied().collect()
}

/// Every IDM output, each array relative to its own scale: the worst.
pub fn idm_error(actual: &IdmOutput, exact: &IdmOutput) -> f64 {
    [
        relative(&actual.forces, &exact.forces),
        relative(
            &flat(&actual.spherical_forces),
            &flat(&exact.spherical_forces),
        ),
        relative(
            &flat(&actual.joint_positions),
            &flat(&exact.joint_positions),
        ),
        relative(
            &flat(&actual.joint_velocities),
            &flat(&exact.joint_velocities),
        ),
        relative(
            &flat(&actual.joint_accelerations),
            &flat(&exact.joint_accelerations),
        ),
    ]
    .into_iter()
    .fold(0.0, f64::max)
}

/// Every DDM output, each array relative to its own scale: the worst.
pub fn ddm_error(actual: &DdmOutput, exact: &DdmOutput) -> f64 {
    [
        relative(&actual.accel.acceleration, &exact.accel.acceleration),
        relative(
            &actual.accel.angular_acceleration,
            &exact.accel.angular_acceleration,
        ),
        relative(
            &flat(&actual.joint_accelerations),
            &flat(&exact.joint_accelerations),
        ),
    ]
    .into_iter()
    .fold(0.0, f64::max)
}

fn idm_finite(out: &IdmOutput) -> bool {
    out.forces
        .iter()
        .chain(out.joint_positions.as_flattened())
        .chain(out.joint_velocities.as_flattened())
        .chain(out.joint_accelerations.as_flattened())
        .chain(out.spherical_forces.as_flattened())
        .all(|x| x.is_finite())
}

fn ddm_finite(out: &DdmOutput) -> bool {
    out.accel
        .acceleration
        .iter()
        .chain(&out.accel.angular_acceleration)
        .chain(out.joint_accelerations.as_flattened())
        .all(|x| x.is_finite())
}

/// What one engine said at one step, and how far from the exact answers.
pub struct Seen {
    pub idm: Status,
    pub ddm: Status,
    /// IDM, DDM and round-trip relative errors, where answered.
    pub idm_error: Option<f64>,
    pub ddm_error: Option<f64>,
    pub round_trip_error: Option<f64>,
    /// Whether every number it answered was finite.
    pub finite: bool,
}

/// Runs `subject` at `input`: the IDM, the DDM with `forces`, and the DDM
/// with the IDM's own forces, which must give back `input`'s acceleration.
pub fn observe(subject: &dyn Subject, input: &IdmInput, forces: [f64; 6], exact: &Exact) -> Seen {
    let idm = subject.idm(input);
    let ddm = subject.ddm(&ddm_input(input, forces));
    let mut finite = true;
    let mut round_trip_error = None;
    if let Ok(out) = &idm {
        finite &= idm_finite(out);
        if let Ok(back) = subject.ddm(&ddm_input(input, out.forces)) {
            finite &= ddm_finite(&back);
            round_trip_error = Some(f64::max(
                relative(&back.accel.acceleration, &input.accel.acceleration),
                relative(
                    &back.accel.angular_acceleration,
                    &input.accel.angular_acceleration,
                ),
            ));
        } else {
            round_trip_error = Some(f64::INFINITY);
        }
    }
    if let Ok(out) = &ddm {
        finite &= ddm_finite(out);
    }
    Seen {
        idm: idm.as_ref().err().copied().unwrap_or(Status::Answered),
        ddm: ddm.as_ref().err().copied().unwrap_or(Status::Answered),
        idm_error: idm.as_ref().ok().map(|out| idm_error(out, &exact.idm)),
        ddm_error: ddm.as_ref().ok().map(|out| ddm_error(out, &exact.ddm)),
        round_trip_error,
        finite,
    }
}

/// One engine of a walk: its name, and how its U-joint error grows.
pub struct Engine {
    pub name: &'static str,
    pub subject: Box<dyn Subject>,
    /// 1 for the shipped engines; 2 for the second formulation, whose
    /// leg-chain solve (`J_Bᵀ f`) squares the U joint's conditioning.
    pub u_joint_power: i32,
}

/// A walk: states at decreasing distances from a singularity.
pub struct Walk<'a> {
    pub geometry: &'a Geometry,
    /// `(distance, state)`, the distance decreasing to 0.
    pub steps: Vec<(f64, IdmInput)>,
    /// The DDM's forces: moderate ones, the exact IDM's at the first step.
    pub forces: [f64; 6],
}

impl Walk<'_> {
    /// The exact answers at each step.
    pub fn exact(&self) -> Vec<Exact> {
        self.steps
            .iter()
            .map(|(_, input)| Exact::at(self.geometry, input, self.forces))
            .collect()
    }

    /// What `subject` says at each step.
    pub fn observe(&self, subject: &dyn Subject, exact: &[Exact]) -> Vec<Seen> {
        self.steps
            .iter()
            .zip(exact)
            .map(|((_, input), exact)| observe(subject, input, self.forces, exact))
            .collect()
    }

    /// Checks every engine at every step against the exact answers, and
    /// returns the table of what was measured.
    ///
    /// (i) Answered numbers are within `C ε κ` of the exact ones (IDM, DDM
    /// and the IDM→DDM round trip, `κ_idm κ_ddm` for the last); (ii) the
    /// status is the exact checks' verdict, so an engine refuses exactly
    /// where the measure crosses its threshold; (iii) nothing is NaN or
    /// infinite; (iv) hence all engines switch at the same step.
    pub fn check(&self, engines: &[Engine]) -> String {
        let exact = self.exact();
        let seen: Vec<Vec<Seen>> = engines
            .iter()
            .map(|engine| self.observe(engine.subject.as_ref(), &exact))
            .collect();
        for (step, ((distance, _), exact)) in self.steps.iter().zip(&exact).enumerate() {
            let (idm_expected, ddm_expected) = exact.expected(self.geometry);
            for (engine, seen) in engines.iter().zip(&seen) {
                let seen = &seen[step];
                let at = format!("{} at distance {distance:e}", engine.name);
                assert!(seen.finite, "{at}: a non-finite number");
                assert_eq!(seen.idm, idm_expected, "{at}: IDM status");
                assert_eq!(seen.ddm, ddm_expected, "{at}: DDM status");
                let k_idm = exact.idm_conditioning(engine.u_joint_power);
                let k_ddm = exact.ddm_conditioning(engine.u_joint_power);
                for (what, error, kappa) in [
                    ("IDM", seen.idm_error, k_idm),
                    ("DDM", seen.ddm_error, k_ddm),
                    ("round trip", seen.round_trip_error, k_idm * k_ddm),
                ] {
                    let bound = C * EPSILON * kappa;
                    if let Some(error) = error {
                        assert!(
                            error <= bound,
                            "{at}: {what} relative error {error:e} > C ε κ = {bound:e}"
                        );
                    }
                }
            }
        }
        let names: Vec<&str> = engines.iter().map(|e| e.name).collect();
        self.table(&exact, &names, &seen)
    }

    /// One row per step: the exact measures and status, then per engine
    /// its IDM, round-trip and DDM relative errors (`-` where it refused).
    pub fn table(&self, exact: &[Exact], names: &[&str], seen: &[Vec<Seen>]) -> String {
        let mut table =
            String::from("distance |    rcond |     sine |    pivot | exact IDM / DDM status");
        for name in names {
            let _ = write!(table, " | {name}: idm, trip, ddm");
        }
        for (step, ((distance, _), exact)) in self.steps.iter().zip(exact).enumerate() {
            let (idm, ddm) = exact.expected(self.geometry);
            let _ = write!(
                table,
                "\n{distance:8.0e} | {:8.2e} | {:8.2e} | {:8.2e} | {idm:?} / {ddm:?}",
                exact.idm_checks.conditioning,
                exact.sine(),
                exact.ddm_checks.conditioning,
            );
            for seen in seen {
                let seen = &seen[step];
                let show = |e: Option<f64>| e.map_or("-".to_string(), |e| format!("{e:.1e}"));
                let _ = write!(
                    table,
                    " | {}, {}, {}",
                    show(seen.idm_error),
                    show(seen.round_trip_error),
                    show(seen.ddm_error)
                );
            }
        }
        table
    }
}
