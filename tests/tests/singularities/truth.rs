//! The symbolic model of `hexgen::model` run directly, without its checks:
//! over [`DoubleDouble`] it gives the exact answers (to f64 precision) near
//! a singularity, over `f64` what an engine would answer if it did not
//! refuse.

use hexgen::Geometry;
use hexgen::model::{self, Checks, DdmIn, IdmIn, Motion, Scalar};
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

fn back_rows<N: Number, const K: usize>(x: [[N; 3]; K]) -> [[f64; 3]; K] {
    x.map(back)
}

fn motion<N: Number>(state: &PlatformState) -> Motion<N> {
    Motion {
        position: into(state.position),
        rotation: state.rotation.map(into),
        velocity: into(state.velocity),
        angular_velocity: into(state.angular_velocity),
    }
}

fn checks<N: Number>(checks: Checks<N>) -> Checks<f64> {
    Checks {
        leg_lengths: back(checks.leg_lengths),
        u_joint_sines: back(checks.u_joint_sines),
        conditioning: checks.conditioning.to_f64(),
    }
}

/// The IDM's answer and checks (`conditioning` is the platform's rcond).
pub fn idm<N: Number>(geometry: &Geometry, input: &IdmInput) -> (IdmOutput, Checks<f64>) {
    let out = model::idm(
        geometry,
        &IdmIn::<N> {
            motion: motion(&input.state),
            acceleration: into(input.accel.acceleration),
            angular_acceleration: into(input.accel.angular_acceleration),
        },
    );
    let answer = IdmOutput {
        forces: back(out.forces),
        joint_positions: back_rows(out.joint_positions),
        joint_velocities: back_rows(out.joint_velocities),
        joint_accelerations: back_rows(out.joint_accelerations),
        spherical_forces: back_rows(out.spherical_forces),
    };
    (answer, checks(out.checks))
}

/// The DDM's answer and checks (`conditioning` is its pivot ratio).
pub fn ddm<N: Number>(geometry: &Geometry, input: &DdmInput) -> (DdmOutput, Checks<f64>) {
    let out = model::ddm(
        geometry,
        &DdmIn::<N> {
            motion: motion(&input.state),
            forces: into(input.forces),
        },
    );
    let answer = DdmOutput {
        accel: PlatformAcceleration {
            acceleration: back(out.acceleration),
            angular_acceleration: back(out.angular_acceleration),
        },
        joint_accelerations: back_rows(out.joint_accelerations),
    };
    (answer, checks(out.checks))
}
