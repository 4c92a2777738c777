//! The models' exact answers (to f64 precision) near a singularity: the
//! symbolic model of `hexgen::model` run over [`DoubleDouble`].

use hexgen::Geometry;
use hexgen::model::{self, Checks, DdmIn, IdmIn, Motion};
use hexgen::state::{
    DdmInput, DdmOutput, IdmInput, IdmOutput, PlatformAcceleration, PlatformState,
};

use crate::double_double::DoubleDouble;

type Dd = DoubleDouble;

fn dd<const N: usize>(x: [f64; N]) -> [Dd; N] {
    x.map(Dd::from)
}

fn back<const N: usize>(x: [Dd; N]) -> [f64; N] {
    x.map(Dd::to_f64)
}

fn back_rows<const N: usize>(x: [[Dd; 3]; N]) -> [[f64; 3]; N] {
    x.map(back)
}

fn motion(state: &PlatformState) -> Motion<Dd> {
    Motion {
        position: dd(state.position),
        rotation: state.rotation.map(dd),
        velocity: dd(state.velocity),
        angular_velocity: dd(state.angular_velocity),
    }
}

fn checks(checks: Checks<Dd>) -> Checks<f64> {
    Checks {
        leg_lengths: back(checks.leg_lengths),
        u_joint_sines: back(checks.u_joint_sines),
        conditioning: checks.conditioning.to_f64(),
    }
}

/// The IDM's exact answer and checks (`conditioning` is the platform's rcond).
pub fn idm(geometry: &Geometry, input: &IdmInput) -> (IdmOutput, Checks<f64>) {
    let out = model::idm(
        geometry,
        &IdmIn {
            motion: motion(&input.state),
            acceleration: dd(input.accel.acceleration),
            angular_acceleration: dd(input.accel.angular_acceleration),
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

/// The DDM's exact answer and checks (`conditioning` is its pivot ratio).
pub fn ddm(geometry: &Geometry, input: &DdmInput) -> (DdmOutput, Checks<f64>) {
    let out = model::ddm(
        geometry,
        &DdmIn {
            motion: motion(&input.state),
            forces: dd(input.forces),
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
