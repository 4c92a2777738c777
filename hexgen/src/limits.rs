//! Where a configuration stops being computable: the thresholds, and the
//! typed errors that every engine (reference, symbolic, generated) reports.
//!
//! One source of truth: the reference reads these constants, the symbolic
//! model emits them into the generated code, and the geometry validator uses
//! them to refuse a singular home pose.
//!
//! Every threshold compares a dimensionless number, one that a change of
//! units (or a robot scaled by any factor, its masses and inertias with it)
//! leaves unchanged: a robot of 5 cm and one of 10 m are the same problem.
//! Each measure below says why it is invariant; `tests/tests/scaled.rs`
//! checks every engine's verdicts and answers on the sample scaled by 1e-4
//! and 1e3.

use std::fmt;

use crate::geometry::{Geometry, LegKind};

/// A U joint is singular when `|s × u|` (the sine of the angle between the
/// first U-joint axis and the leg) falls below this. The passive joint rates
/// scale as `1/|s × u|`.
///
/// Invariant: `s` and `u` are unit vectors, so the sine is a pure number.
pub const U_JOINT_MIN_SINE: f64 = 1e-6;

/// A PUS leg is singular when `|n·s|`, the cosine of the angle between its
/// rod and its rail, falls below this (`legs.md`): the slider cannot push
/// the rod. The slider's rate grows as `1/|n·s|`, its reflected inertia at
/// the platform as `1/|n·s|²`, and the DDM's error (IDM then DDM, walking
/// leg 1 of the hexaglide into the singularity at 0.37 m/s and 2.3 rad/s,
/// `tests/tests/leg_singularities.rs`) as `1/|n·s|⁴`: 2e-12 at 3e-2, 5e-8
/// at 3e-3, 5e-4 at 3e-4. This threshold keeps it under 1e-9, a rod
/// within 0.57° of square to its rail refused (a transmission of 1:100).
///
/// Invariant: `n` and `s` are unit vectors, so the cosine is a pure number.
pub const RAIL_MIN_COSINE: f64 = 1e-2;

/// A RUS leg is singular when `|n·(s × e_c)|`, the cosine of the angle
/// between its rod and the direction its crank's tip moves, falls below
/// this (`legs.md`): the rod lies in the plane of its crank and motor axis,
/// where the closure's two roots meet, and the motor cannot push the rod.
/// The same growth as [`RAIL_MIN_COSINE`]'s (the rotary walk: 5e-11 at
/// 3e-2, 3e-7 at 3e-3, 2e-3 at 3e-4), so the same threshold.
///
/// Invariant: `n`, `s` and `e_c` are unit vectors, so the cosine is a pure
/// number.
pub const CRANK_MIN_COSINE: f64 = 1e-2;

/// The platform is singular when the 6x6 matrix whose column i is
/// `[u_i; (r_i × u_i) / ρ]` (leg directions and their moments about the
/// platform origin `p`, `r_i = R b_i`, over the platform's radius
/// `ρ =` [`platform_radius`]) has `min_k |R_kk| / max_k |R_kk| <` this,
/// where `R_kk` are the diagonal entries of its QR factorization (unique up
/// to sign, so every engine measures the same number).
///
/// Invariant: the moment rows `r × u` are lengths and the direction rows are
/// not; divided by a length of the robot itself, every entry is a pure
/// number, and the matrix (hence its rcond) is the same for the robot scaled
/// by any factor. Without `ρ` the rcond of a robot scaled by `s` would
/// change as its moment rows do, as `s`, however regular the robot.
pub const PLATFORM_MIN_RCOND: f64 = 1e-9;

/// The direct model's 6x6 platform inertia matrix `A_R` is treated as not
/// positive definite when a pivot `d_k` of its `LDLᵀ` factorization (`L_kk²`
/// of its Cholesky factor) falls below this times its own diagonal entry
/// `|A_kk|`: `min_k d_k / |A_kk| <` this (a massless platform and legs, or a
/// degenerate mass model).
///
/// Invariant: `A_R` mixes kg (translation rows) and kg·m² (rotation rows); a
/// change of units is a diagonal scaling `D A_R D`, which multiplies `d_k`
/// and `A_kk` alike by `D_k²`. (A ratio to the largest diagonal entry
/// would fall with the square of the robot's size, and refuse every state
/// of a well-conditioned micro-hexapod.) The ratio is that of the
/// unit-diagonal matrix `diag(A)^-½ A diag(A)^-½`, whose pivots are all 1
/// when the six directions are decoupled; `|A_kk|` (not `A_kk`) so that a
/// negative diagonal entry, with its negative pivot, fails.
///
/// The DDM's error grows as about `ε / pivot` (measured along a walk to a
/// degenerate mass matrix, `tests/tests/singularities.rs`,
/// `docs/guarantees.md`): 1e-9 keeps it under 1e-6.
pub const DDM_MIN_PIVOT: f64 = 1e-9;

/// The same thresholds for the generated `f32` functions: f32 cannot
/// resolve the f64 ones (its measures round to noise long before them), and
/// its answers stay within 1e-3 relative only above these (measured along
/// the same walks, the legs' by moving the platform; `docs/guarantees.md`).
/// The same measures, so invariant for the same reasons.
pub mod f32 {
    /// [`super::U_JOINT_MIN_SINE`] for f32.
    pub const U_JOINT_MIN_SINE: f64 = 1e-3;
    /// [`super::PLATFORM_MIN_RCOND`] for f32.
    pub const PLATFORM_MIN_RCOND: f64 = 1e-4;
    /// [`super::DDM_MIN_PIVOT`] for f32.
    pub const DDM_MIN_PIVOT: f64 = 1e-3;
    /// [`super::RAIL_MIN_COSINE`] for f32. Measured by moving the platform
    /// of a hexaglide (its stroke opened) until leg 1's rod is square to
    /// its rail, at 0.37 m/s and 2.3 rad/s, the f32 functions' checks off
    /// (`tests/tests/leg_singularities/pose_walk.rs`): against the f64
    /// model, the IDM's and the DDM's errors grow as `K u / |n·s|²`
    /// (`u = 2⁻²⁴`, K up to 12): 2e-5 at 0.13, 8e-5 at 5e-2, 3e-4 at 2e-2,
    /// 3e-3 at 8e-3. This threshold keeps them under 1e-4 (the worst
    /// answered, 5e-5, on the rotary below), as the other f32 thresholds
    /// do, and under 1e-3 for a robot whose K is up to 170: a rod within
    /// 5.7° of square to its rail refused (a transmission of 1:10).
    pub const RAIL_MIN_COSINE: f64 = 1e-1;
    /// [`super::CRANK_MIN_COSINE`] for f32. The same growth on the rotary
    /// (K up to 36, the same walk): 5e-5 at 0.13, 1.3e-4 at 7.9e-2, 8e-4
    /// at 2e-2, 4e-3 at 8e-3, so the same threshold.
    pub const CRANK_MIN_COSINE: f64 = 1e-1;
    /// [`super::ROTATION_TOLERANCE`] for f32: a rotation computed in f32
    /// (from roll, pitch and yaw, say) is orthonormal to about 1e-7.
    pub const ROTATION_TOLERANCE: f64 = 1e-5;
    /// [`super::FK_TOLERANCE`] for the generated `fk_f32`: f32 computes a
    /// leg's coordinate to a few roundings of it (`2⁻²⁴ ≈ 6e-8`), so its
    /// search stops at this, relative to the stroke's magnitude as the f64
    /// one (`docs/fk.md`).
    pub const FK_TOLERANCE: f64 = 1e-6;

    /// [`FK_TOLERANCE`] for a leg of this stroke.
    pub fn fk_tolerance(stroke: [f64; 2]) -> f64 {
        FK_TOLERANCE * stroke[0].abs().max(stroke[1].abs())
    }
}

/// A rotation is refused when `max |RᵀR − I| >` this, or when `det R < 0`
/// (`eval.md`). The generated model functions trust their caller on this;
/// the generated `check_rotation` is there for the caller to run.
///
/// Invariant: a rotation matrix is a pure number; no unit enters it.
pub const ROTATION_TOLERANCE: f64 = 1e-9;

/// The forward kinematics has converged when every leg's actuated
/// coordinate at the answer is within this, relative to the coordinate's
/// magnitude, of the measured one: `|q_i(X) − q_i| ≤ FK_TOLERANCE ·
/// max(|stroke_min|, |stroke_max|)` ([`fk_tolerance`]). For a U-P-S leg that
/// magnitude is its longest length, the robot's size, so the test does not
/// depend on the unit or the scale; and it stays 10⁴ roundings above the
/// floor that `q_i`'s own rounding sets (`docs/fk.md`).
pub const FK_TOLERANCE: f64 = 1e-12;

/// The most Newton steps the forward kinematics takes before it gives up.
/// From home, a state of the workspace box takes 3 or 4, one of the box
/// three times as large at most 13; a search still going after 16 is
/// wandering far from its guess (`docs/fk.md`, the basin).
pub const FK_MAX_ITERATIONS: usize = 16;

/// [`FK_TOLERANCE`] for a leg whose actuated coordinate has this stroke (or
/// range), in the coordinate's unit.
pub fn fk_tolerance(stroke: [f64; 2]) -> f64 {
    FK_TOLERANCE * stroke[0].abs().max(stroke[1].abs())
}

/// A threshold as the generated code names it: its constant, its values
/// for the f64 and the f32 functions, and what it bounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Threshold {
    /// The constant's name in generated code (`_F32` appended for f32).
    pub name: &'static str,
    pub f64: f64,
    pub f32: f64,
    pub doc: &'static str,
}

/// Every threshold, in the order generated code declares them (the first
/// [`UPS_THRESHOLDS`] are those of a U-P-S leg and the platform).
pub const THRESHOLDS: [Threshold; 5] = [
    Threshold {
        name: "U_JOINT_MIN_SINE",
        f64: U_JOINT_MIN_SINE,
        f32: f32::U_JOINT_MIN_SINE,
        doc: "A leg's U joint is singular when `|s × u|`, the sine of the angle between its \
              first axis and the leg, is below this.",
    },
    Threshold {
        name: "PLATFORM_MIN_RCOND",
        f64: PLATFORM_MIN_RCOND,
        f32: f32::PLATFORM_MIN_RCOND,
        doc: "The platform is singular for the IDM when the QR factorisation of the 6x6 \
              matrix of leg lines and their moments over the platform's radius has \
              `min |R_kk| / max |R_kk|` below this.",
    },
    Threshold {
        name: "DDM_MIN_PIVOT",
        f64: DDM_MIN_PIVOT,
        f32: f32::DDM_MIN_PIVOT,
        doc: "The DDM's platform mass matrix is singular when a pivot of its `LDLᵀ` \
              factorisation over its own diagonal entry is below this.",
    },
    Threshold {
        name: "RAIL_MIN_COSINE",
        f64: RAIL_MIN_COSINE,
        f32: f32::RAIL_MIN_COSINE,
        doc: "A PUS leg is singular when `|n·s|`, the cosine of the angle between its rod \
              and its rail, is below this.",
    },
    Threshold {
        name: "CRANK_MIN_COSINE",
        f64: CRANK_MIN_COSINE,
        f32: f32::CRANK_MIN_COSINE,
        doc: "A RUS leg is singular when `|n·(s × e_c)|`, the cosine of the angle between \
              its rod and the direction its crank's tip moves, is below this.",
    },
];

/// How many of [`THRESHOLDS`] (the first) a model of U-P-S legs uses; the
/// others belong to the leg kinds of `legs.md`.
pub const UPS_THRESHOLDS: usize = 3;

/// The unit of a leg's actuated coordinate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coordinate {
    /// A prismatic actuator: metres.
    Length,
    /// A revolute actuator: radians (shown in degrees).
    Angle,
}

impl Coordinate {
    /// The actuated coordinate of a leg of `kind` (`legs.md`): a U-P-S
    /// leg's length, a slider's position, a crank's angle.
    pub const fn of(kind: &LegKind) -> Coordinate {
        match kind {
            LegKind::Ups | LegKind::Pus(_) => Coordinate::Length,
            LegKind::Rus(_) => Coordinate::Angle,
        }
    }

    /// Its SI unit.
    pub const fn unit(self) -> &'static str {
        match self {
            Coordinate::Length => "m",
            Coordinate::Angle => "rad",
        }
    }

    /// The actuator's generalized force on it: a `"force"` or a `"torque"`.
    pub const fn force_name(self) -> &'static str {
        match self {
            Coordinate::Length => "force",
            Coordinate::Angle => "torque",
        }
    }

    /// The unit of the actuator's generalized force on it.
    pub const fn force_unit(self) -> &'static str {
        match self {
            Coordinate::Length => "N",
            Coordinate::Angle => "N·m",
        }
    }
}

/// One check a model makes before it answers: what is measured, the limit
/// it must respect, the error its failure is. The models list their checks
/// with the measured values; [`verdict`] (every engine) and the emitter
/// (generated code) turn the list into the same answer, in the same order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Check {
    /// Leg `leg`'s actuated coordinate (a U-P-S leg's length) lies in `stroke`.
    Stroke {
        leg: usize,
        stroke: [f64; 2],
        coordinate: Coordinate,
    },
    /// Leg `leg`'s U joint: `|s × u|` at least [`U_JOINT_MIN_SINE`].
    UJoint { leg: usize },
    /// The IDM's 6x6 of leg lines: its rcond at least [`PLATFORM_MIN_RCOND`].
    Platform,
    /// The DDM's mass matrix: its pivot ratio at least [`DDM_MIN_PIVOT`].
    MassMatrix,
    /// Leg `leg` (RUS, PUS) reaches its S joint: the closure's radicand over
    /// `ℓ²` (the square of the leg's rail or crank cosine where it reaches)
    /// is at least 0. Checked before every stroke: where it fails, the
    /// actuated coordinate does not exist.
    Reach { leg: usize },
    /// Leg `leg`'s (PUS) rail: `|n·s|` at least [`RAIL_MIN_COSINE`].
    Rail { leg: usize },
    /// Leg `leg`'s (RUS) crank: `|n·(s × e_c)|` at least [`CRANK_MIN_COSINE`].
    Crank { leg: usize },
}

impl Check {
    /// The threshold a measure must reach, if the check is one.
    pub fn threshold(&self) -> Option<&'static Threshold> {
        match self {
            Check::Stroke { .. } | Check::Reach { .. } => None,
            Check::UJoint { .. } => Some(&THRESHOLDS[0]),
            Check::Platform => Some(&THRESHOLDS[1]),
            Check::MassMatrix => Some(&THRESHOLDS[2]),
            Check::Rail { .. } => Some(&THRESHOLDS[3]),
            Check::Crank { .. } => Some(&THRESHOLDS[4]),
        }
    }

    /// The leg it is about, if any.
    pub fn leg(&self) -> Option<usize> {
        match *self {
            Check::Stroke { leg, .. }
            | Check::UJoint { leg }
            | Check::Reach { leg }
            | Check::Rail { leg }
            | Check::Crank { leg } => Some(leg),
            Check::Platform | Check::MassMatrix => None,
        }
    }

    /// Whether `value` passes, against the f64 thresholds. A NaN fails.
    pub fn passes(&self, value: f64) -> bool {
        match (self, self.threshold()) {
            (Check::Stroke { stroke, .. }, _) => stroke[0] <= value && value <= stroke[1],
            (Check::Reach { .. }, _) => value >= 0.0,
            (_, Some(threshold)) => value >= threshold.f64,
            (_, None) => unreachable!("every other check has a threshold"),
        }
    }

    /// The error of a failed check (not a stroke: see [`verdict`]).
    pub(crate) fn error(&self, value: f64) -> ModelError {
        match *self {
            Check::Stroke {
                leg,
                stroke,
                coordinate,
            } => ModelError::OutOfStroke {
                legs: vec![StrokeMiss {
                    leg,
                    value,
                    stroke,
                    coordinate,
                }],
            },
            Check::UJoint { leg } => ModelError::UJointSingular { leg, sine: value },
            Check::Platform => ModelError::PlatformSingular { rcond: value },
            Check::MassMatrix => ModelError::MassMatrixSingular,
            Check::Reach { leg } => ModelError::Unreachable { leg },
            Check::Rail { leg } => ModelError::RailSingular { leg, cosine: value },
            Check::Crank { leg } => ModelError::CrankSingular { leg, cosine: value },
        }
    }
}

/// How generated code reports a refusal: one variant of its `Error`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Refusal {
    pub variant: &'static str,
    pub doc: &'static str,
    /// What its `Display` says, after `leg N ` when it has a leg.
    pub message: &'static str,
    /// The same after `legs N, M ` when it names several.
    pub plural: &'static str,
    pub fields: RefusalFields,
}

/// What a [`Refusal`] variant carries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RefusalFields {
    None,
    /// `{ leg: usize }`, 0-based.
    Leg,
    /// `{ legs: [bool; 6] }`: which legs, in leg order.
    Legs,
}

/// Every refusal, in the order generated code declares (and checks) them.
/// A model of U-P-S legs declares those [`ups_refusal`] keeps only (the
/// others belong to the leg kinds of `legs.md`), in this order.
pub const REFUSALS: [Refusal; 11] = [
    Refusal {
        variant: "NonFiniteInput",
        doc: "An input number is NaN or infinite.",
        message: "non-finite number in the input",
        plural: "",
        fields: RefusalFields::None,
    },
    Refusal {
        variant: "NotARotation",
        doc: "The rotation is not a proper rotation (`max |RᵀR − I|` above [`ROTATION_TOLERANCE`], or `det R < 0`). Only `check_rotation` reports it: the models trust their caller.",
        message: "the rotation is not a rotation",
        plural: "",
        fields: RefusalFields::None,
    },
    Refusal {
        variant: "Unreachable",
        doc: "Leg `leg`'s (0-based) rod cannot reach its S joint: no position of its actuator closes the leg (RUS, PUS).",
        message: "cannot reach the platform",
        plural: "",
        fields: RefusalFields::Leg,
    },
    Refusal {
        variant: "OutOfStroke",
        doc: "These legs' actuated coordinates are outside their strokes (for a U-P-S leg, its length).",
        message: "outside its stroke",
        plural: "outside their strokes",
        fields: RefusalFields::Legs,
    },
    Refusal {
        variant: "UJointSingular",
        doc: "Leg `leg`'s (0-based) U joint is at or near its singularity (`|s × u|` below [`U_JOINT_MIN_SINE`]).",
        message: "U joint singular",
        plural: "",
        fields: RefusalFields::Leg,
    },
    Refusal {
        variant: "RailSingular",
        doc: "Leg `leg`'s (0-based, PUS) rod is at or near orthogonal to its rail (`|n·s|` below [`RAIL_MIN_COSINE`]).",
        message: "rod orthogonal to its rail",
        plural: "",
        fields: RefusalFields::Leg,
    },
    Refusal {
        variant: "CrankSingular",
        doc: "Leg `leg`'s (0-based, RUS) rod is at or near the plane of its crank and motor axis (`|n·(s × e_c)|` below [`CRANK_MIN_COSINE`]).",
        message: "rod in the plane of its crank",
        plural: "",
        fields: RefusalFields::Leg,
    },
    Refusal {
        variant: "PlatformSingular",
        doc: "The platform is at or near a singular configuration (conditioning below [`PLATFORM_MIN_RCOND`]).",
        message: "singular platform configuration",
        plural: "",
        fields: RefusalFields::None,
    },
    Refusal {
        variant: "MassMatrixSingular",
        doc: "The platform mass matrix is not positive definite (a pivot below [`DDM_MIN_PIVOT`]).",
        message: "the platform mass matrix is not positive definite",
        plural: "",
        fields: RefusalFields::None,
    },
    Refusal {
        variant: "FkNotConverged",
        doc: "The forward kinematics did not reach [`FK_TOLERANCE`] within [`FK_MAX_ITERATIONS`] steps (positions no pose has, or a guess too far). A singular Jacobian on the way is [`Error::PlatformSingular`].",
        message: "the forward kinematics did not converge",
        plural: "",
        fields: RefusalFields::None,
    },
    Refusal {
        variant: "NonFiniteResult",
        doc: "The result overflowed to a non-finite number.",
        message: "the result is not finite (overflow)",
        plural: "",
        fields: RefusalFields::None,
    },
];

impl Check {
    /// The refusal a failure of this check is.
    pub fn refusal(&self) -> &'static Refusal {
        match self {
            Check::Reach { .. } => &REFUSALS[2],
            Check::Stroke { .. } => &REFUSALS[3],
            Check::UJoint { .. } => &REFUSALS[4],
            Check::Rail { .. } => &REFUSALS[5],
            Check::Crank { .. } => &REFUSALS[6],
            Check::Platform => &REFUSALS[7],
            Check::MassMatrix => &REFUSALS[8],
        }
    }
}

/// Whether a refusal is one a model of U-P-S legs can give (declared in
/// every generated module); the others only where a leg of another kind is.
pub fn ups_refusal(refusal: &Refusal) -> bool {
    !matches!(
        refusal.variant,
        "Unreachable" | "RailSingular" | "CrankSingular"
    )
}

/// Checks with their measures, in the order they are made.
pub type Ordered<'a, T> = Vec<&'a (Check, T)>;

/// The order every engine checks in: every stroke first (one error names
/// every leg out of its stroke), then the other checks in the order the
/// model listed them. Generated code runs the same two groups.
pub fn in_order<T>(checks: &[(Check, T)]) -> (Ordered<'_, T>, Ordered<'_, T>) {
    checks
        .iter()
        .partition(|(check, _)| matches!(check, Check::Stroke { .. }))
}

/// The first failure of `checks` in [`in_order`]'s order, or `Ok`; before
/// them, the first leg that cannot reach its S joint ([`Check::Reach`]:
/// its actuated coordinate, hence its stroke check, does not exist).
pub fn verdict(checks: &[(Check, f64)]) -> Result<(), ModelError> {
    if let Some(&(check, value)) = checks
        .iter()
        .find(|(check, value)| matches!(check, Check::Reach { .. }) && !check.passes(*value))
    {
        return Err(check.error(value));
    }
    let (strokes, others) = in_order(checks);
    let out: Vec<StrokeMiss> = strokes
        .into_iter()
        .filter(|(check, value)| !check.passes(*value))
        .map(|&(check, value)| match check {
            Check::Stroke {
                leg,
                stroke,
                coordinate,
            } => StrokeMiss {
                leg,
                value,
                stroke,
                coordinate,
            },
            _ => unreachable!("partitioned"),
        })
        .collect();
    if !out.is_empty() {
        return Err(ModelError::OutOfStroke { legs: out });
    }
    match others
        .into_iter()
        .find(|(check, value)| !check.passes(*value))
    {
        Some(&(check, value)) => Err(check.error(value)),
        None => Ok(()),
    }
}

/// One leg outside its stroke: which, where, and the stroke it left.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrokeMiss {
    /// 0-based.
    pub leg: usize,
    pub value: f64,
    pub stroke: [f64; 2],
    pub coordinate: Coordinate,
}

/// `at 0.95 m, not in [0.5, 0.9] m` (an angle in degrees).
impl fmt::Display for StrokeMiss {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let [min, max] = self.stroke;
        match self.coordinate {
            Coordinate::Length => write!(f, "at {} m, not in [{min}, {max}] m", self.value),
            Coordinate::Angle => write!(
                f,
                "at {:.4}°, not in [{:.4}, {:.4}]°",
                self.value.to_degrees(),
                min.to_degrees(),
                max.to_degrees()
            ),
        }
    }
}

/// Why a model refused to answer for a state.
///
/// Every engine checks in the same order and reports the first failure:
/// non-finite input, then (reference and eval only) the rotation, then
/// every leg's stroke (all legs out of stroke are named), then each leg's
/// other checks in order, then the platform (IDM) or the mass matrix
/// (DDM), then a non-finite result ([`verdict`]).
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    /// An input number is NaN or infinite (`what` names it, e.g. `"velocity"`).
    NonFinite { what: &'static str },
    /// `rotation` is not a rotation: `max |RᵀR − I|` is `deviation`, or `det R < 0`.
    NotARotation { deviation: f64, determinant: f64 },
    /// Legs outside their strokes, in leg order (at least one).
    OutOfStroke { legs: Vec<StrokeMiss> },
    /// Leg `leg`'s U joint is at (or within [`U_JOINT_MIN_SINE`] of) its singularity.
    UJointSingular { leg: usize, sine: f64 },
    /// The platform is at (or near, per [`PLATFORM_MIN_RCOND`]) a singularity.
    PlatformSingular { rcond: f64 },
    /// Leg `leg`'s (RUS, PUS) rod cannot reach its S joint.
    Unreachable { leg: usize },
    /// Leg `leg`'s (PUS) rod is (within [`RAIL_MIN_COSINE`]) orthogonal to its rail.
    RailSingular { leg: usize, cosine: f64 },
    /// Leg `leg`'s (RUS) rod lies (within [`CRANK_MIN_COSINE`]) in the plane of
    /// its crank and motor axis.
    CrankSingular { leg: usize, cosine: f64 },

    /// The direct model's mass matrix is not positive definite.
    MassMatrixSingular,
    /// The result overflowed to a non-finite number.
    NonFiniteResult,
    /// `actuator_accelerations` were given without `actuator_rates`.
    AccelerationsWithoutRates,
    /// The forward kinematics met a singular configuration (per
    /// [`PLATFORM_MIN_RCOND`], the IDM's measure) at this step of its search
    /// (0: the guess; the last: the answer).
    FkSingular { iteration: usize, rcond: f64 },
    /// The forward kinematics did not reach [`FK_TOLERANCE`] within
    /// [`FK_MAX_ITERATIONS`] steps (or its residual overflowed).
    FkNotConverged { iterations: usize, residual: f64 },
    /// This engine does not compute that model yet.
    NotSupported { model: &'static str },
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::NonFinite { what } => write!(f, "non-finite number in {what}"),
            ModelError::NotARotation {
                deviation,
                determinant,
            } => write!(
                f,
                "rotation is not a rotation: max |R^T R - I| = {deviation:e} (limit {ROTATION_TOLERANCE:e}), det R = {determinant}"
            ),
            ModelError::OutOfStroke { legs } => match legs.as_slice() {
                [miss] => write!(f, "leg {} outside its stroke: {miss}", miss.leg + 1),
                _ => {
                    let numbers: Vec<String> =
                        legs.iter().map(|m| (m.leg + 1).to_string()).collect();
                    let misses: Vec<String> = legs
                        .iter()
                        .map(|m| format!("leg {} {m}", m.leg + 1))
                        .collect();
                    write!(
                        f,
                        "legs {} outside their strokes: {}",
                        numbers.join(", "),
                        misses.join("; ")
                    )
                }
            },
            ModelError::UJointSingular { leg, sine } => write!(
                f,
                "leg {} U joint singular: |s x u| = {sine:e} < {U_JOINT_MIN_SINE:e}",
                leg + 1
            ),
            ModelError::PlatformSingular { rcond } => write!(
                f,
                "singular platform configuration: rcond = {rcond:e} < {PLATFORM_MIN_RCOND:e}"
            ),
            ModelError::Unreachable { leg } => write!(
                f,
                "leg {} cannot reach the platform: no position of its actuator puts its rod's end at the S joint",
                leg + 1
            ),
            ModelError::RailSingular { leg, cosine } => write!(
                f,
                "leg {} rod orthogonal to its rail: |n . s| = {cosine:e} < {RAIL_MIN_COSINE:e}",
                leg + 1
            ),
            ModelError::CrankSingular { leg, cosine } => write!(
                f,
                "leg {} rod in the plane of its crank and motor axis: |n . (s x e_c)| = {cosine:e} < {CRANK_MIN_COSINE:e}",
                leg + 1
            ),
            ModelError::MassMatrixSingular => {
                write!(
                    f,
                    "singular configuration: the platform mass matrix is not positive definite"
                )
            }
            ModelError::NonFiniteResult => write!(f, "the result is not finite (overflow)"),
            ModelError::AccelerationsWithoutRates => {
                write!(f, "\"actuator_accelerations\" need \"actuator_rates\"")
            }
            ModelError::FkSingular { iteration, rcond } => write!(
                f,
                "singular platform configuration at step {iteration} of the forward kinematics: rcond = {rcond:e} < {PLATFORM_MIN_RCOND:e}"
            ),
            ModelError::FkNotConverged {
                iterations,
                residual,
            } => write!(
                f,
                "the forward kinematics did not converge: residual {residual:e} after {iterations} steps (tolerance {FK_TOLERANCE:e} of each stroke's magnitude)"
            ),
            ModelError::NotSupported { model } => {
                write!(f, "this engine does not compute {model} yet")
            }
        }
    }
}

impl std::error::Error for ModelError {}

/// Checks that `rotation` (row by row) is a proper rotation, per
/// [`ROTATION_TOLERANCE`].
pub fn check_rotation(rotation: &[[f64; 3]; 3]) -> Result<(), ModelError> {
    let r = rotation;
    let mut deviation: f64 = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            let rtr: f64 = (0..3).map(|k| r[k][i] * r[k][j]).sum();
            let identity = if i == j { 1.0 } else { 0.0 };
            let d = (rtr - identity).abs();
            // Not `f64::max`, which would drop a NaN.
            if d.is_nan() || d > deviation {
                deviation = if deviation.is_nan() { deviation } else { d };
            }
        }
    }
    let determinant = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
        - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
        + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
    // Written so that a NaN fails.
    let proper = deviation <= ROTATION_TOLERANCE && determinant >= 0.0;
    if !proper {
        return Err(ModelError::NotARotation {
            deviation,
            determinant,
        });
    }
    Ok(())
}

/// `ρ`, the length [`PLATFORM_MIN_RCOND`] divides the moments by: the
/// root mean square distance of the six platform anchors `b_i` from the
/// platform origin, `sqrt(Σ |b_i|² / 6)`, the radius of the platform as
/// the moments about `p` see it. Positive for every valid geometry (its
/// platform anchors are distinct), and the robot's own size: scaled with
/// the robot.
pub fn platform_radius(geometry: &Geometry) -> f64 {
    let anchors = geometry.legs.each_ref().map(|leg| leg.platform);
    // Scaled by the largest coordinate, so that squaring cannot overflow.
    let scale = anchors.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    if scale == 0.0 {
        return 0.0;
    }
    let squares: f64 = anchors.iter().flatten().map(|x| (x / scale).powi(2)).sum();
    scale * (squares / 6.0).sqrt()
}

/// The platform's conditioning as [`PLATFORM_MIN_RCOND`] defines it:
/// `min_k |R_kk| / max_k |R_kk|` of the QR factorization of the 6x6 matrix
/// whose column i is `[u_i; m_i / radius]`, for `columns[i] = [u_i; m_i]`
/// with `m_i = r_i × u_i` and `radius` the robot's [`platform_radius`].
/// Zero for a singular matrix, NaN for a non-finite one.
pub fn platform_rcond(columns: &[[f64; 6]; 6], radius: f64) -> f64 {
    let m = nalgebra::Matrix6::from_fn(|row, col| {
        let x = columns[col][row];
        if row < 3 { x } else { x / radius }
    });
    let r = m.qr().r();
    let diagonal = r.diagonal().map(f64::abs);
    let (min, max) = (diagonal.min(), diagonal.max());
    if max > 0.0 { min / max } else { 0.0 }
}

/// `|R_kk| / |R_00|` of the column-scaled stacked regressor under which a
/// column is a combination of the others (`parameters::Base`): a true
/// combination leaves rounding (seen 8e-16 for the examples), the least
/// excited independent column of random workspace motion is far above
/// (seen 1.8e-3).
pub const BASE_RANK_TOLERANCE: f64 = 1e-9;

/// The largest condition number of the column-scaled observation matrix
/// that identification accepts (`parameters::identify`): past it some
/// combination of base parameters is barely excited and its estimate is
/// noise. Random workspace motion gives a few thousand for the examples.
pub const IDENTIFY_MAX_CONDITION: f64 = 1e6;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rcond_is_one_for_orthonormal_columns_and_zero_for_repeated_ones() {
        let mut columns = [[0.0; 6]; 6];
        for (i, column) in columns.iter_mut().enumerate() {
            column[i] = 2.0;
        }
        assert!((platform_rcond(&columns, 1.0) - 1.0).abs() < 1e-15);
        // The moment rows divided by the radius: 2/0.5 against 2.
        assert!((platform_rcond(&columns, 0.5) - 0.5).abs() < 1e-15);
        columns[5] = columns[4];
        assert!(platform_rcond(&columns, 1.0) < 1e-15);
    }

    #[test]
    fn rotation_check_refuses_a_reflection_and_a_stretch() {
        let identity = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        assert!(check_rotation(&identity).is_ok());
        let reflection = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]];
        assert!(matches!(
            check_rotation(&reflection),
            Err(ModelError::NotARotation { .. })
        ));
        let stretch = [[1.0 + 1e-8, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        assert!(matches!(
            check_rotation(&stretch),
            Err(ModelError::NotARotation { .. })
        ));
        // A NaN anywhere is refused, wherever it sits among the entries.
        for k in 0..9 {
            let mut nan = identity;
            nan[k / 3][k % 3] = f64::NAN;
            assert!(
                matches!(check_rotation(&nan), Err(ModelError::NotARotation { .. })),
                "NaN at {k}"
            );
        }
    }
}
