//! One walk toward a singularity: its states, the exact answers there, and
//! what every engine said, measured against them.

use std::fmt::Write as _;

use hexgen::Geometry;
use hexgen::model::{Checks, Kind};
use hexgen::state::{DdmInput, DdmOutput, IdmInput, IdmOutput};

use hexgen_tests::{maximum, minimum, relative_deviation};

use crate::double_double::DoubleDouble;
use crate::subjects::{Status, Subject};
use crate::truth;

/// Machine epsilon of f64, the unit of every bound below.
pub const EPSILON: f64 = f64::EPSILON;

/// The constant of the bounds `relative error ≤ C ε κ`. A backward-stable
/// 6x6 solve is good to about `n² u = 18 ε` times its conditioning, and
/// each leg adds a few roundings; the walks measure at most 1.9 (IDM), 17
/// (DDM, where `κ = 1/pivot` leaves out the cancellation in `Jᵀ τ − h`) and
/// 5.4 (round trip), printed atop each table (docs/guarantees.md).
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
        let (idm_answer, idm_checks) = truth::idm::<DoubleDouble>(geometry, idm);
        let (ddm, ddm_checks) = truth::ddm::<DoubleDouble>(geometry, &ddm_input(idm, forces));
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
            .fold(f64::INFINITY, |m, &x| minimum(m, x))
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

/// `max |actual − expected| / max |expected|` (a NaN or an infinity is
/// infinitely far).
pub fn relative(actual: &[f64], expected: &[f64]) -> f64 {
    relative_deviation(actual, expected)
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
    .fold(0.0, maximum)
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
    .fold(0.0, maximum)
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
    /// The round trip's DDM status (the state's, whatever the forces).
    pub round_trip_status: Status,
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
    let mut round_trip_status = Status::Answered;
    if let Ok(out) = &idm {
        finite &= idm_finite(out);
        match subject.ddm(&ddm_input(input, out.forces)) {
            Ok(back) => {
                finite &= ddm_finite(&back);
                round_trip_error = Some(maximum(
                    relative(&back.accel.acceleration, &input.accel.acceleration),
                    relative(
                        &back.accel.angular_acceleration,
                        &input.accel.angular_acceleration,
                    ),
                ));
            }
            Err(status) => round_trip_status = status,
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
        round_trip_status,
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

/// One state of a walk, on its geometry.
pub struct Step {
    /// How far from the singularity (the walk says in what).
    pub distance: f64,
    pub geometry: Geometry,
    pub input: IdmInput,
}

/// A walk: states at decreasing distances from a singularity.
pub struct Walk {
    pub steps: Vec<Step>,
    /// The DDM's forces: moderate ones, the exact IDM's at the first step.
    pub forces: [f64; 6],
}

/// What [`Walk::check`] measured: the worst relative errors of the shipped
/// engines (the second formulation aside) where they answered, and the table.
#[derive(Default)]
pub struct Report {
    pub idm: f64,
    pub ddm: f64,
    pub round_trip: f64,
    /// The largest `error / (ε κ)` of any engine: IDM, DDM, round trip.
    pub ratios: [f64; 3],
    pub table: String,
}

/// What the f64 model, run without its checks, gives at one step: how bad
/// the numbers are where the engines refuse.
pub struct Unchecked {
    pub idm_error: f64,
    pub ddm_error: f64,
    pub round_trip_error: f64,
}

impl Walk {
    /// A walk on one geometry, its DDM forces the exact IDM's at the first step.
    pub fn new(geometry: &Geometry, steps: impl IntoIterator<Item = (f64, IdmInput)>) -> Self {
        let steps: Vec<Step> = steps
            .into_iter()
            .map(|(distance, input)| Step {
                distance,
                geometry: geometry.clone(),
                input,
            })
            .collect();
        let first = &steps[0];
        let forces = Exact::at(&first.geometry, &first.input, [0.0; 6])
            .idm
            .forces;
        Walk { steps, forces }
    }

    /// The exact answers at each step.
    pub fn exact(&self) -> Vec<Exact> {
        self.steps
            .iter()
            .map(|step| Exact::at(&step.geometry, &step.input, self.forces))
            .collect()
    }

    /// What `subject` says at each step.
    pub fn observe(&self, subject: &dyn Subject, exact: &[Exact]) -> Vec<Seen> {
        self.steps
            .iter()
            .zip(exact)
            .map(|(step, exact)| observe(subject, &step.input, self.forces, exact))
            .collect()
    }

    /// The f64 model without its checks, against the exact answers.
    pub fn unchecked(&self, exact: &[Exact]) -> Vec<Unchecked> {
        self.steps
            .iter()
            .zip(exact)
            .map(|(step, exact)| {
                let (idm, _) = truth::idm::<f64>(&step.geometry, &step.input);
                let (ddm, _) =
                    truth::ddm::<f64>(&step.geometry, &ddm_input(&step.input, self.forces));
                let (back, _) =
                    truth::ddm::<f64>(&step.geometry, &ddm_input(&step.input, idm.forces));
                let accel = &step.input.accel;
                Unchecked {
                    idm_error: idm_error(&idm, &exact.idm),
                    ddm_error: ddm_error(&ddm, &exact.ddm),
                    round_trip_error: maximum(
                        relative(&back.accel.acceleration, &accel.acceleration),
                        relative(
                            &back.accel.angular_acceleration,
                            &accel.angular_acceleration,
                        ),
                    ),
                }
            })
            .collect()
    }

    /// Checks the engines `engines(geometry)` at every step against the
    /// exact answers, and returns the table of what was measured.
    ///
    /// (i) Answered numbers are within `C ε κ` of the exact ones (IDM, DDM
    /// and the IDM→DDM round trip, `κ_idm κ_ddm` for the last); (ii) the
    /// status is the exact checks' verdict, so an engine refuses exactly
    /// where the measure crosses its threshold; (iii) nothing is NaN or
    /// infinite; (iv) hence all engines switch at the same step.
    pub fn check(&self, engines: &dyn Fn(&Geometry) -> Vec<Engine>) -> Report {
        let exact = self.exact();
        let mut worst = Report::default();
        let mut names = Vec::new();
        let mut seen: Vec<Vec<Seen>> = Vec::new();
        let mut built: Option<(&Geometry, Vec<Engine>)> = None;
        for (step, exact) in self.steps.iter().zip(&exact) {
            if built.as_ref().is_none_or(|(g, _)| **g != step.geometry) {
                built = Some((&step.geometry, engines(&step.geometry)));
            }
            let (_, engines) = built.as_ref().expect("built");
            names = engines.iter().map(|e| e.name).collect();
            seen.resize_with(engines.len(), Vec::new);
            let (idm_expected, ddm_expected) = exact.expected(&step.geometry);
            for (engine, record) in engines.iter().zip(&mut seen) {
                let at = format!("{} at distance {:e}", engine.name, step.distance);
                let seen = observe(engine.subject.as_ref(), &step.input, self.forces, exact);
                assert!(seen.finite, "{at}: a non-finite number");
                assert_eq!(seen.idm, idm_expected, "{at}: IDM status");
                assert_eq!(seen.ddm, ddm_expected, "{at}: DDM status");
                if seen.idm == Status::Answered {
                    assert_eq!(
                        seen.round_trip_status, ddm_expected,
                        "{at}: round trip status"
                    );
                }
                let k_idm = exact.idm_conditioning(engine.u_joint_power);
                let k_ddm = exact.ddm_conditioning(engine.u_joint_power);
                for (what, error, kappa) in [
                    ("IDM", seen.idm_error, k_idm),
                    ("DDM", seen.ddm_error, k_ddm),
                    ("round trip", seen.round_trip_error, k_idm * k_ddm),
                ] {
                    let bound = C * EPSILON * kappa;
                    if let Some(error) = error {
                        let ratio = error / (EPSILON * kappa);
                        let slot = match what {
                            "IDM" => &mut worst.ratios[0],
                            "DDM" => &mut worst.ratios[1],
                            _ => &mut worst.ratios[2],
                        };
                        *slot = maximum(*slot, ratio);
                        assert!(
                            error <= bound,
                            "{at}: {what} relative error {error:e} > C ε κ = {bound:e}"
                        );
                    }
                }
                if engine.u_joint_power == 1 {
                    let worse = |worst: &mut f64, error: Option<f64>| {
                        *worst = maximum(*worst, error.unwrap_or(0.0));
                    };
                    worse(&mut worst.idm, seen.idm_error);
                    worse(&mut worst.ddm, seen.ddm_error);
                    worse(&mut worst.round_trip, seen.round_trip_error);
                }
                record.push(seen);
            }
        }
        worst.table = format!(
            "largest error / (ε κ): IDM {:.2}, DDM {:.2}, round trip {:.2}\n{}",
            worst.ratios[0],
            worst.ratios[1],
            worst.ratios[2],
            self.table(&exact, &names, &seen)
        );
        worst
    }

    /// One row per step: the exact measures and status, the f64 model's
    /// errors without its checks, then per engine its IDM, round-trip and
    /// DDM relative errors (`-` where it refused).
    pub fn table(&self, exact: &[Exact], names: &[&str], seen: &[Vec<Seen>]) -> String {
        let mut table = String::from(
            "distance |    rcond |     sine |    pivot | exact IDM / DDM status | unchecked f64 model: idm, trip, ddm",
        );
        for name in names {
            let _ = write!(table, " | {name}: idm, trip, ddm");
        }
        let unchecked = self.unchecked(exact);
        let show = |e: Option<f64>| e.map_or("-".to_string(), |e| format!("{e:.1e}"));
        for (k, (step, exact)) in self.steps.iter().zip(exact).enumerate() {
            let (idm, ddm) = exact.expected(&step.geometry);
            let model = &unchecked[k];
            let _ = write!(
                table,
                "\n{:8.0e} | {:8.2e} | {:8.2e} | {:8.2e} | {idm:?} / {ddm:?} | {}, {}, {}",
                step.distance,
                exact.idm_checks.conditioning,
                exact.sine(),
                exact.ddm_checks.conditioning,
                show(Some(model.idm_error)),
                show(Some(model.round_trip_error)),
                show(Some(model.ddm_error)),
            );
            for seen in seen {
                let seen = &seen[k];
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
