//! The symbolic model of `hexgen::model` run directly, without its checks:
//! over [`DoubleDouble`] it gives the exact answers (to f64 precision) near
//! a singularity, over `f64` what an engine would answer if it did not
//! refuse.

use hexgen::Geometry;
use hexgen::limits::{self, Check};
use hexgen::model::{self, Scalar};
use hexgen::state::{
    DdmInput, DdmOutput, IdmInput, IdmOutput, PlatformAcceleration, PlatformState,
};

use crate::double_double::DoubleDouble;

/// A [`Scalar`] that f64 numbers go in and out of.
pub trait Number: Scalar {
    fn from_f64(x: f64) -> Self;
    fn to_f64(self) -> f64;
}

impl Number for f64 {
    fn from_f64(x: f64) -> Self {
        x
    }
    fn to_f64(self) -> f64 {
        self
    }
}

impl Number for DoubleDouble {
    fn from_f64(x: f64) -> Self {
        x.into()
    }
    fn to_f64(self) -> f64 {
        DoubleDouble::to_f64(self)
    }
}

fn into<N: Number, const K: usize>(x: [f64; K]) -> [N; K] {
    x.map(N::from_f64)
}

fn back<N: Number, const K: usize>(x: [N; K]) -> [f64; K] {
    x.map(N::to_f64)
}

/// An input struct over `N`, from one over f64.
fn lift<N: Number + Copy, I>(input: &I) -> I::Over<N>
where
    I: Lift,
{
    I::lift(input)
}

/// The models' checks with their measures, and the ones the walks watch.
#[derive(Clone, Debug)]
pub struct Checks {
    pub list: Vec<(Check, f64)>,
    /// The platform's rcond (IDM) or the mass matrix's pivot ratio (DDM).
    pub conditioning: f64,
    /// `|s × u|` per leg.
    pub u_joint_sines: [f64; 6],
}

impl Checks {
    fn new<N: Number>(list: Vec<(Check, N)>) -> Self {
        let list: Vec<(Check, f64)> = list.into_iter().map(|(c, x)| (c, x.to_f64())).collect();
        let conditioning = list
            .iter()
            .find(|(c, _)| matches!(c, Check::Platform | Check::MassMatrix))
            .map(|&(_, x)| x)
            .expect("a platform or mass matrix check");
        let mut u_joint_sines = [f64::NAN; 6];
        for &(check, x) in &list {
            if let Check::UJoint { leg } = check {
                u_joint_sines[leg] = x;
            }
        }
        Checks {
            list,
            conditioning,
            u_joint_sines,
        }
    }

    /// What every engine must answer, from these measures.
    pub fn verdict(&self) -> Result<(), hexgen::ModelError> {
        limits::verdict(&self.list)
    }
}

/// The state types over another number type.
trait Lift {
    type Over<N: Copy>;
    fn lift<N: Number + Copy>(&self) -> Self::Over<N>;
}

impl Lift for IdmInput {
    type Over<N: Copy> = IdmInput<N>;
    fn lift<N: Number + Copy>(&self) -> IdmInput<N> {
        IdmInput {
            state: state(&self.state),
            accel: PlatformAcceleration {
                acceleration: into(self.accel.acceleration),
                angular_acceleration: into(self.accel.angular_acceleration),
            },
        }
    }
}

impl Lift for DdmInput {
    type Over<N: Copy> = DdmInput<N>;
    fn lift<N: Number + Copy>(&self) -> DdmInput<N> {
        DdmInput {
            state: state(&self.state),
            forces: into(self.forces),
        }
    }
}

fn state<N: Number>(state: &PlatformState) -> PlatformState<N> {
    PlatformState {
        position: into(state.position),
        rotation: state.rotation.map(into),
        velocity: into(state.velocity),
        angular_velocity: into(state.angular_velocity),
    }
}

/// The IDM's answer and checks (`conditioning` is the platform's rcond).
pub fn idm<N: Number + Copy>(geometry: &Geometry, input: &IdmInput) -> (IdmOutput, Checks) {
    let answer = model::idm(geometry, &lift::<N, _>(input));
    let out = answer.output;
    let output = IdmOutput {
        forces: back(out.forces),
        joint_positions: out.joint_positions.map(back),
        joint_velocities: out.joint_velocities.map(back),
        joint_accelerations: out.joint_accelerations.map(back),
        spherical_forces: out.spherical_forces.map(back),
    };
    (output, Checks::new(answer.checks))
}

/// The DDM's answer and checks (`conditioning` is its pivot ratio).
pub fn ddm<N: Number + Copy>(geometry: &Geometry, input: &DdmInput) -> (DdmOutput, Checks) {
    let answer = model::ddm(geometry, &lift::<N, _>(input));
    let out = answer.output;
    let output = DdmOutput {
        accel: PlatformAcceleration {
            acceleration: back(out.accel.acceleration),
            angular_acceleration: back(out.accel.angular_acceleration),
        },
        joint_accelerations: out.joint_accelerations.map(back),
    };
    (output, Checks::new(answer.checks))
}
