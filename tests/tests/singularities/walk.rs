//! One walk toward a singularity: its states, the exact answers there, and
//! what every engine said, measured against them.

use std::fmt::Write as _;

use crate::truth::Checks;
use hexgen::Geometry;
use hexgen::state::{DdmInput, DdmOutput, IdmInput, IdmOutput};

use hexgen_tests::outputs;
use hexgen_tests::{flat, maximum, minimum, relative_deviation};

use crate::double_double::DoubleDouble;
use crate::subjects::{Status, Subject};
use crate::truth;
use hexgen_tests::scaling;

/// Machine epsilon of f64, the unit of every bound below.
pub const EPSILON: f64 = f64::EPSILON;

/// The constant of the bounds `relative error ≤ C ε κ`. A backward-stable
/// 6x6 solve is good to about `n² u = 18 ε` times its conditioning, and
/// each leg adds a few roundings. The largest ratios the walks measure are
/// printed atop each table (docs/guarantees.md): IDM 9.9, DDM 89 (the
/// reference near a U joint's singularity, where it forms `J⁻¹ J_v`
/// explicitly), round trip 8.9.
pub const C: f64 = 128.0;

/// The exact answers at one step of a walk.
pub struct Exact {
    pub idm: IdmOutput,
    pub idm_checks: Checks,
    /// The DDM's answer for the walk's moderate forces.
    pub ddm: DdmOutput,
    pub ddm_checks: Checks,
    /// How much the DDM's right-hand side cancels, for the walk's forces
    /// and for the exact IDM's ([`cancellation`]).
    pub ddm_cancellation: f64,
    pub round_trip_cancellation: f64,
}

impl Exact {
    pub fn at(geometry: &Geometry, idm: &IdmInput, forces: [f64; 6]) -> Self {
        let (idm_answer, idm_checks) = truth::idm::<DoubleDouble>(geometry, idm);
        let (ddm, ddm_checks) = truth::ddm::<DoubleDouble>(geometry, &ddm_input(idm, forces));
        let (free, _) = truth::ddm::<DoubleDouble>(geometry, &ddm_input(idm, [0.0; 6]));
        let accel = |out: &DdmOutput| {
            let a = &out.accel;
            [a.acceleration.to_vec(), a.angular_acceleration.to_vec()]
        };
        let [joints, free_joints] = [&ddm, &free].map(|out| flat(&out.joint_accelerations));
        let [a, alpha] = accel(&ddm);
        let [free_a, free_alpha] = accel(&free);
        let ddm_cancellation = cancellation(
            &[&a, &alpha, &joints],
            &[&free_a, &free_alpha, &free_joints],
        );
        let round_trip_cancellation = cancellation(
            &[&idm.accel.acceleration, &idm.accel.angular_acceleration],
            &[&free_a, &free_alpha],
        );
        Exact {
            idm: idm_answer,
            idm_checks,
            ddm,
            ddm_checks,
            ddm_cancellation,
            round_trip_cancellation,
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
    pub fn expected(&self) -> (Status, Status) {
        let status = |r: Result<(), hexgen::ModelError>| match r {
            Ok(()) => Status::Answered,
            Err(e) => Status::from(&e),
        };
        (
            status(self.idm_checks.verdict()),
            status(self.ddm_checks.verdict()),
        )
    }

    /// The IDM's conditioning for an engine whose U-joint error grows as
    /// `(1/|s × u|)^power`: `1/rcond + (1/|s × u|)^power`.
    pub fn idm_conditioning(&self, power: i32) -> f64 {
        1.0 / self.idm_checks.conditioning + self.sine().recip().powi(power)
    }

    /// The DDM's: `1/pivot` times the cancellation of its right-hand side,
    /// times `(1/|s × u|)^(power − 1)`.
    pub fn ddm_conditioning(&self, power: i32) -> f64 {
        self.ddm_cancellation * self.solve_conditioning(power)
    }

    /// The round trip's: the IDM's, times the DDM's for the IDM's forces.
    pub fn round_trip_conditioning(&self, power: i32) -> f64 {
        self.idm_conditioning(power) * self.round_trip_cancellation * self.solve_conditioning(power)
    }

    fn solve_conditioning(&self, power: i32) -> f64 {
        self.sine().recip().powi(power - 1) / self.ddm_checks.conditioning
    }
}

/// The DDM is affine in the forces, `ẍ(τ) = ẍ(0) + M τ`; rounding `τ` and
/// `ẍ(0)` moves the answer by about `ε (|M τ| + |ẍ(0)|)`, which is
/// `|ẍ(τ)|` times this: `(|ẍ(τ) − ẍ(0)| + |ẍ(0)|) / |ẍ(τ)|` (≥ 1), each array
/// by its largest element, the worst array. Large where forces that hold
/// the platform up leave it a small acceleration.
fn cancellation(answer: &[&[f64]], free: &[&[f64]]) -> f64 {
    let scale = |x: &[f64]| x.iter().fold(0.0, |m, v| maximum(m, v.abs()));
    answer
        .iter()
        .zip(free)
        .map(|(answer, free)| {
            let forced: Vec<f64> = answer.iter().zip(*free).map(|(a, f)| a - f).collect();
            (scale(&forced) + scale(free)) / scale(answer)
        })
        .fold(1.0, maximum)
}

fn ddm_input(idm: &IdmInput, forces: [f64; 6]) -> DdmInput {
    DdmInput {
        state: idm.state,
        forces,
    }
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
        finite &= outputs::finite(out);
        match subject.ddm(&ddm_input(input, out.forces)) {
            Ok(back) => {
                finite &= outputs::finite(&back);
                round_trip_error = Some(maximum(
                    relative_deviation(&back.accel.acceleration, &input.accel.acceleration),
                    relative_deviation(
                        &back.accel.angular_acceleration,
                        &input.accel.angular_acceleration,
                    ),
                ));
            }
            Err(status) => round_trip_status = status,
        }
    }
    if let Ok(out) = &ddm {
        finite &= outputs::finite(out);
    }
    Seen {
        idm: idm.as_ref().err().copied().unwrap_or(Status::Answered),
        ddm: ddm.as_ref().err().copied().unwrap_or(Status::Answered),
        idm_error: idm.as_ref().ok().map(|out| outputs::error(out, &exact.idm)),
        ddm_error: ddm.as_ref().ok().map(|out| outputs::error(out, &exact.ddm)),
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

    /// The same walk in units where lengths are `s` times larger
    /// (`hexgen_tests::scaling`): the same robot, the same states.
    pub fn scaled(&self, s: f64) -> Walk {
        let steps = self.steps.iter().map(|step| Step {
            distance: step.distance,
            geometry: scaling::geometry(&step.geometry, s),
            input: scaling::idm_input(&step.input, s),
        });
        Walk {
            steps: steps.collect(),
            forces: self.forces.map(|f| f * s.powi(4)),
        }
    }

    /// What the exact checks say at each step (IDM, DDM).
    pub fn statuses(&self) -> Vec<(Status, Status)> {
        self.exact().iter().map(Exact::expected).collect()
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
                    idm_error: outputs::error(&idm, &exact.idm),
                    ddm_error: outputs::error(&ddm, &exact.ddm),
                    round_trip_error: maximum(
                        relative_deviation(&back.accel.acceleration, &accel.acceleration),
                        relative_deviation(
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
            let (idm_expected, ddm_expected) = exact.expected();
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
                let power = engine.u_joint_power;
                for (what, error, kappa) in [
                    ("IDM", seen.idm_error, exact.idm_conditioning(power)),
                    ("DDM", seen.ddm_error, exact.ddm_conditioning(power)),
                    (
                        "round trip",
                        seen.round_trip_error,
                        exact.round_trip_conditioning(power),
                    ),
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
            let (idm, ddm) = exact.expected();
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
