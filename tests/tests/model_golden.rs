//! The model over `f64` against Pinocchio's golden answers, its checks, the
//! IDM → DDM round trip, and its operation count once zeros are folded.

use std::cell::RefCell;
use std::ops::{Add, Div, Mul, Neg, Sub};

use hexgen::model::{self, DdmIn, IdmIn, Kind, Motion, Scalar};
use hexgen::state::{DdmInput, DdmOutput, IdmInput, IdmOutput, PlatformState};
use hexgen_tests::{EXAMPLES, assert_close, example, flat, golden, maximum, relative_deviation};

const TOL: f64 = 1e-9;

fn motion(state: &PlatformState) -> Motion<f64> {
    Motion {
        position: state.position,
        rotation: state.rotation,
        velocity: state.velocity,
        angular_velocity: state.angular_velocity,
    }
}

fn idm_in(input: &IdmInput) -> IdmIn<f64> {
    IdmIn {
        motion: motion(&input.state),
        acceleration: input.accel.acceleration,
        angular_acceleration: input.accel.angular_acceleration,
    }
}

fn ddm_in(input: &DdmInput) -> DdmIn<f64> {
    DdmIn {
        motion: motion(&input.state),
        forces: input.forces,
    }
}

/// Asserts every output of a line and records its worst relative deviation.
struct Agreement {
    model: String,
    worst: Vec<(&'static str, f64)>,
}

impl Agreement {
    fn new(model: String) -> Self {
        Agreement {
            model,
            worst: Vec::new(),
        }
    }

    fn check(&mut self, line: usize, what: &'static str, actual: &[f64], expected: &[f64]) {
        assert_close(
            &format!("{} line {} {what}", self.model, line + 1),
            actual,
            expected,
            TOL,
        );
        let d = relative_deviation(actual, expected);
        match self.worst.iter_mut().find(|(name, _)| *name == what) {
            Some((_, worst)) => *worst = maximum(*worst, d),
            None => self.worst.push((what, d)),
        }
    }

    fn report(&self) {
        for (what, worst) in &self.worst {
            println!(
                "{}: {what}: worst relative deviation {worst:.2e}",
                self.model
            );
        }
    }
}

#[test]
fn idm_agrees_with_the_golden_files() {
    for name in EXAMPLES {
        let geometry = example(name);
        let mut agreement = Agreement::new(format!("{name}.idm"));
        for (line, (input, expected)) in golden::<IdmInput, IdmOutput>(name, "idm")
            .iter()
            .enumerate()
        {
            let out = model::idm(&geometry, &idm_in(input));
            agreement.check(line, "forces", &out.forces, &expected.forces);
            agreement.check(
                line,
                "joint_positions",
                &flat(&out.joint_positions),
                &flat(&expected.joint_positions),
            );
            agreement.check(
                line,
                "joint_velocities",
                &flat(&out.joint_velocities),
                &flat(&expected.joint_velocities),
            );
            agreement.check(
                line,
                "joint_accelerations",
                &flat(&out.joint_accelerations),
                &flat(&expected.joint_accelerations),
            );
            agreement.check(
                line,
                "spherical_forces",
                &flat(&out.spherical_forces),
                &flat(&expected.spherical_forces),
            );
        }
        agreement.report();
    }
}

#[test]
fn ddm_agrees_with_the_golden_files() {
    for name in EXAMPLES {
        let geometry = example(name);
        let mut agreement = Agreement::new(format!("{name}.ddm"));
        for (line, (input, expected)) in golden::<DdmInput, DdmOutput>(name, "ddm")
            .iter()
            .enumerate()
        {
            let out = model::ddm(&geometry, &ddm_in(input));
            agreement.check(
                line,
                "acceleration",
                &out.acceleration,
                &expected.accel.acceleration,
            );
            agreement.check(
                line,
                "angular_acceleration",
                &out.angular_acceleration,
                &expected.accel.angular_acceleration,
            );
            agreement.check(
                line,
                "joint_accelerations",
                &flat(&out.joint_accelerations),
                &flat(&expected.joint_accelerations),
            );
        }
        agreement.report();
    }
}

/// The columns `[u_i; r_i × u_i]` of the platform matrix, from first principles.
fn platform_columns(geometry: &hexgen::Geometry, state: &PlatformState) -> [[f64; 6]; 6] {
    std::array::from_fn(|i| {
        let leg = &geometry.legs[i];
        let r: [f64; 3] =
            std::array::from_fn(|k| (0..3).map(|j| state.rotation[k][j] * leg.platform[j]).sum());
        let l: [f64; 3] = std::array::from_fn(|k| state.position[k] + r[k] - leg.base[k]);
        let length = (l[0] * l[0] + l[1] * l[1] + l[2] * l[2]).sqrt();
        let u = l.map(|x| x / length);
        [
            u[0],
            u[1],
            u[2],
            r[1] * u[2] - r[2] * u[1],
            r[2] * u[0] - r[0] * u[2],
            r[0] * u[1] - r[1] * u[0],
        ]
    })
}

#[test]
fn checks_pass_on_every_golden_state_and_measure_what_limits_defines() {
    for name in EXAMPLES {
        let geometry = example(name);
        for (input, expected) in golden::<IdmInput, IdmOutput>(name, "idm") {
            let out = model::idm(&geometry, &idm_in(&input));
            assert_eq!(out.checks.verdict(&geometry, Kind::Idm), Ok(()));
            let rcond = hexgen::limits::platform_rcond(&platform_columns(&geometry, &input.state));
            assert!(
                (out.checks.conditioning - rcond).abs() <= 1e-10 * rcond,
                "{name}: conditioning {} vs {rcond}",
                out.checks.conditioning
            );
            for leg in 0..6 {
                let length = expected.joint_positions[leg][2];
                assert!((out.checks.leg_lengths[leg] - length).abs() <= 1e-12 * length);
                // |s × u| = cos q2.
                let sine = expected.joint_positions[leg][1].cos();
                assert!((out.checks.u_joint_sines[leg] - sine).abs() <= 1e-12);
            }
        }
        for (input, _) in golden::<DdmInput, DdmOutput>(name, "ddm") {
            let out = model::ddm(&geometry, &ddm_in(&input));
            assert_eq!(out.checks.verdict(&geometry, Kind::Ddm), Ok(()));
            assert!(out.checks.conditioning > 0.0 && out.checks.conditioning <= 1.0);
        }
    }
}

#[test]
fn ddm_inverts_idm() {
    for name in EXAMPLES {
        let geometry = example(name);
        for (line, (input, _)) in golden::<IdmInput, IdmOutput>(name, "idm")
            .iter()
            .enumerate()
        {
            let idm = model::idm(&geometry, &idm_in(input));
            let ddm = model::ddm(
                &geometry,
                &DdmIn {
                    motion: motion(&input.state),
                    forces: idm.forces,
                },
            );
            let what = |w: &str| format!("{name} line {}: round trip {w}", line + 1);
            assert_close(
                &what("acceleration"),
                &ddm.acceleration,
                &input.accel.acceleration,
                TOL,
            );
            assert_close(
                &what("angular acceleration"),
                &ddm.angular_acceleration,
                &input.accel.angular_acceleration,
                TOL,
            );
            assert_close(
                &what("joint accelerations"),
                &flat(&ddm.joint_accelerations),
                &flat(&idm.joint_accelerations),
                TOL,
            );
        }
    }
}

/// The operations of one model run, counted the way the graph builds them:
/// constants fold, and `x·0`, `x·1`, `x±0`, `x/1` cost nothing.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Ops {
    add: usize,
    mul: usize,
    div: usize,
    neg: usize,
    sqrt: usize,
    sign: usize,
    trig: usize,
    other: usize,
}

impl Ops {
    fn total(&self) -> usize {
        self.add + self.mul + self.div + self.neg + self.sqrt + self.sign + self.trig + self.other
    }
}

thread_local! {
    static OPS: RefCell<Ops> = RefCell::new(Ops::default());
}

/// The kinds of operation [`Ops`] tallies.
#[derive(Clone, Copy)]
enum Op {
    Add,
    Mul,
    Div,
    Neg,
    Sqrt,
    Sign,
    Trig,
    Other,
}

/// Tallies one operation; its result is unknown work.
fn count(op: Op) -> Counted {
    OPS.with(|ops| {
        let mut ops = ops.borrow_mut();
        let field = match op {
            Op::Add => &mut ops.add,
            Op::Mul => &mut ops.mul,
            Op::Div => &mut ops.div,
            Op::Neg => &mut ops.neg,
            Op::Sqrt => &mut ops.sqrt,
            Op::Sign => &mut ops.sign,
            Op::Trig => &mut ops.trig,
            Op::Other => &mut ops.other,
        };
        *field += 1;
    });
    Counted::Var
}

/// A value that is either a known constant or the result of counted work.
#[derive(Clone, Copy, Debug)]
enum Counted {
    Const(f64),
    Var,
}

use Counted::{Const, Var};

impl Add for Counted {
    type Output = Counted;
    fn add(self, other: Counted) -> Counted {
        match (self, other) {
            (Const(a), Const(b)) => Const(a + b),
            (Const(0.0), x) | (x, Const(0.0)) => x,
            _ => count(Op::Add),
        }
    }
}

impl Sub for Counted {
    type Output = Counted;
    fn sub(self, other: Counted) -> Counted {
        match (self, other) {
            (Const(a), Const(b)) => Const(a - b),
            (x, Const(0.0)) => x,
            (Const(0.0), x) => -x,
            _ => count(Op::Add),
        }
    }
}

impl Mul for Counted {
    type Output = Counted;
    fn mul(self, other: Counted) -> Counted {
        match (self, other) {
            (Const(a), Const(b)) => Const(a * b),
            (Const(0.0), _) | (_, Const(0.0)) => Const(0.0),
            (Const(1.0), x) | (x, Const(1.0)) => x,
            (Const(-1.0), x) | (x, Const(-1.0)) => -x,
            _ => count(Op::Mul),
        }
    }
}

impl Div for Counted {
    type Output = Counted;
    fn div(self, other: Counted) -> Counted {
        match (self, other) {
            (Const(a), Const(b)) => Const(a / b),
            (x, Const(1.0)) => x,
            (Const(0.0), _) => Const(0.0),
            _ => count(Op::Div),
        }
    }
}

impl Neg for Counted {
    type Output = Counted;
    fn neg(self) -> Counted {
        match self {
            Const(a) => Const(-a),
            Var => count(Op::Neg),
        }
    }
}

impl Counted {
    fn unary(self, f: fn(f64) -> f64, op: Op) -> Counted {
        match self {
            Const(a) => Const(f(a)),
            Var => count(op),
        }
    }

    fn binary(self, other: Counted, f: fn(f64, f64) -> f64) -> Counted {
        match (self, other) {
            (Const(a), Const(b)) => Const(f(a, b)),
            _ => count(Op::Other),
        }
    }
}

impl Scalar for Counted {
    fn constant(value: f64) -> Self {
        Const(value)
    }
    fn sqrt(self) -> Self {
        self.unary(f64::sqrt, Op::Sqrt)
    }
    fn sign(self) -> Self {
        self.unary(Scalar::sign, Op::Sign)
    }
    fn abs(self) -> Self {
        self.unary(f64::abs, Op::Other)
    }
    fn copysign(self, sign: Self) -> Self {
        self.binary(sign, f64::copysign)
    }
    fn min(self, other: Self) -> Self {
        self.binary(other, f64::min)
    }
    fn max(self, other: Self) -> Self {
        self.binary(other, f64::max)
    }
    fn atan2(self, x: Self) -> Self {
        match (self, x) {
            (Const(a), Const(b)) => Const(a.atan2(b)),
            _ => count(Op::Trig),
        }
    }
    fn asin(self) -> Self {
        self.unary(f64::asin, Op::Trig)
    }
}

fn counted<R>(f: impl FnOnce() -> R) -> Ops {
    OPS.with(|ops| *ops.borrow_mut() = Ops::default());
    f();
    OPS.with(|ops| *ops.borrow())
}

fn symbolic_motion() -> Motion<Counted> {
    Motion {
        position: [Var; 3],
        rotation: [[Var; 3]; 3],
        velocity: [Var; 3],
        angular_velocity: [Var; 3],
    }
}

#[test]
fn zero_terms_of_the_geometry_cost_nothing() {
    let mut totals = Vec::new();
    for name in EXAMPLES {
        let geometry = example(name);
        let idm = counted(|| {
            model::idm(
                &geometry,
                &IdmIn {
                    motion: symbolic_motion(),
                    acceleration: [Var; 3],
                    angular_acceleration: [Var; 3],
                },
            )
        });
        let ddm = counted(|| {
            model::ddm(
                &geometry,
                &DdmIn {
                    motion: symbolic_motion(),
                    forces: [Var; 6],
                },
            )
        });
        println!("{name}: idm {} ops {idm:?}", idm.total());
        println!("{name}: ddm {} ops {ddm:?}", ddm.total());
        // Joint angles only in the IDM; Coulomb friction only where it is not zero.
        assert_eq!((idm.trig, ddm.trig), (12, 0), "{name}");
        let coulomb = geometry
            .legs
            .iter()
            .filter(|leg| leg.actuator.coulomb != 0.0);
        assert_eq!(idm.sign, coulomb.clone().count(), "{name}");
        assert_eq!(ddm.sign, coulomb.count(), "{name}");
        // Two square roots per leg, and one per Householder reflection
        // (five) of the IDM's platform solve.
        assert_eq!((idm.sqrt, ddm.sqrt), (17, 12), "{name}");
        totals.push((idm.total(), ddm.total()));
    }
    // The symmetric sample (on-axis centres of mass, diagonal inertias, no
    // friction, gravity along −z) must cost less than the asymmetric robot.
    assert!(
        totals[0].0 < totals[1].0 && totals[0].1 < totals[1].1,
        "{totals:?}"
    );
}
