//! What the reference's checks measure at a pose, before comparing with the
//! [`limits`](crate::limits): the margins `hexgen check` scans a workspace for.

use nalgebra::Matrix3;

use super::placed::Placed;
use super::platform::PlacedPlatform;
use super::{Pose, Reference, ddm, idm, lift, lift3, lower};
use crate::limits::{self, Check};

/// The numbers the checks compare with their limits at one pose. Each is
/// computed even where an earlier check would refuse (NaN where it cannot
/// be: a U joint exactly singular leaves its frame undefined).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measures {
    /// Each leg's actuated coordinate, against its stroke: a U-P-S leg's
    /// length `|p + R b − A|` (m), a RUS leg's crank angle (rad), a PUS
    /// leg's slider position (m).
    pub lengths: [f64; 6],
    /// Each leg's `|s × u|`, against [`U_JOINT_MIN_SINE`](crate::limits::U_JOINT_MIN_SINE).
    pub sines: [f64; 6],
    /// A RUS or PUS leg's transmission, its own singularity's measure: a
    /// PUS leg's `|n·s|` against [`RAIL_MIN_COSINE`](crate::limits::RAIL_MIN_COSINE),
    /// a RUS leg's `|n·(s × e_c)|` against
    /// [`CRANK_MIN_COSINE`](crate::limits::CRANK_MIN_COSINE) (NaN where
    /// the rod cannot reach); `None` for a U-P-S leg, which has none.
    pub transmissions: [Option<f64>; 6],
    /// A RUS or PUS leg's reach, the closure's radicand over `ℓ²`, against
    /// 0 (negative: the rod cannot reach its S joint, and the leg's other
    /// measures are NaN); `None` for a U-P-S leg.
    pub reaches: [Option<f64>; 6],
    /// The platform's conditioning, against
    /// [`PLATFORM_MIN_RCOND`](crate::limits::PLATFORM_MIN_RCOND).
    pub rcond: f64,
    /// The DDM mass matrix's smallest pivot over its own diagonal entry,
    /// against [`DDM_MIN_PIVOT`](crate::limits::DDM_MIN_PIVOT); zero when it
    /// is not positive definite.
    pub mass_pivot: f64,
}

impl Reference {
    /// The [`Measures`] at the pose `(position, rotation)`, which is not
    /// checked (the rotation is taken as given).
    pub fn measures(&self, position: [f64; 3], rotation: &[[f64; 3]; 3]) -> Measures {
        let geometry = self.geometry();
        let p = lift3::<f64>(position);
        let r = Matrix3::from_fn(|i, j| lift(rotation[i][j]));
        let legs: [Placed<f64>; 6] =
            std::array::from_fn(|i| Placed::new(&geometry.legs[i], &p, &r));
        let radius = limits::platform_radius(geometry);
        let rcond = lower(idm::platform_rcond(&idm::axial_wrenches(&legs, radius)));
        let lengths = std::array::from_fn(|i| legs[i].coordinate());
        let sines = std::array::from_fn(|i| legs[i].sine());
        let measure = |i: usize, which: fn(&Check) -> bool| {
            let checks = legs[i].checks(i, &geometry.legs[i]);
            checks
                .into_iter()
                .find(|(check, _)| which(check))
                .map(|(_, x)| x)
        };
        let transmissions = std::array::from_fn(|i| {
            measure(i, |c| matches!(c, Check::Rail { .. } | Check::Crank { .. }))
        });
        let reaches = std::array::from_fn(|i| measure(i, |c| matches!(c, Check::Reach { .. })));
        let pose = Pose { rotation: r, legs };
        let platform = PlacedPlatform::new(&geometry.platform, &pose.rotation);
        let mass = ddm::mass_matrix(geometry, &platform, &pose).mass;
        let mass_pivot = ddm::pivots(mass).map_or(0.0, |(_, ratio)| ratio);
        Measures {
            lengths,
            sines,
            transmissions,
            reaches,
            rcond,
            mass_pivot,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::Engine;
    use crate::geometry::{Body, Geometry};
    use crate::limits::{self, ModelError};
    use crate::state::{DdmInput, IdmInput, PlatformAcceleration, PlatformState, rpy_to_rotation};

    fn sample() -> Geometry {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../geometries/sample.toml");
        Geometry::from_path(path).unwrap_or_else(|e| panic!("{e}"))
    }

    fn at_rest(position: [f64; 3], rpy: [f64; 3]) -> PlatformState {
        PlatformState {
            position,
            rotation: rpy_to_rotation(rpy),
            velocity: [0.0; 3],
            angular_velocity: [0.0; 3],
        }
    }

    /// On poses from well inside to far outside the strokes, the engine
    /// refuses exactly where a measure leaves its limit, and names the
    /// measured number.
    #[test]
    fn the_models_refuse_where_a_measure_leaves_its_limit() {
        let reference = Reference::new(sample());
        let (mut refused, mut answered) = (0, 0);
        for step in -6..=6 {
            let t = f64::from(step);
            let position = [0.04 * t, -0.03 * t, 0.6 + 0.05 * t];
            let state = at_rest(position, [0.08 * t, 0.05 * t, -0.1 * t]);
            let m = reference.measures(state.position, &state.rotation);
            let idm = reference.idm(&IdmInput {
                state,
                accel: PlatformAcceleration {
                    acceleration: [0.0; 3],
                    angular_acceleration: [0.0; 3],
                },
            });
            let outside = (0..6).find(|&i| {
                let [low, high] = reference.geometry().legs[i].actuator.stroke;
                !(low..=high).contains(&m.lengths[i])
            });
            match (outside, idm) {
                (Some(leg), Err(ModelError::OutOfStroke { legs })) => {
                    let first = legs[0];
                    assert_eq!((first.leg, first.value), (leg, m.lengths[leg]));
                    refused += 1;
                }
                (None, Ok(_)) => {
                    assert!(m.sines.iter().all(|&s| s >= limits::U_JOINT_MIN_SINE));
                    assert!(m.rcond >= limits::PLATFORM_MIN_RCOND, "{m:?}");
                    assert!(m.mass_pivot >= limits::DDM_MIN_PIVOT, "{m:?}");
                    answered += 1;
                }
                (outside, idm) => panic!("step {step}: {outside:?} but {idm:?}"),
            }
        }
        assert!(
            refused > 0 && answered > 0,
            "{refused} refused, {answered} answered"
        );
    }

    /// A U-P-S leg has no transmission measure; a RUS or PUS leg's is the
    /// cosine its model refuses on: a hexaglide whose leg 1 cannot reach
    /// has none there (NaN), and its IDM says so.
    #[test]
    fn a_chain_leg_s_transmission_is_its_own_check_s_measure() {
        let sample = Reference::new(sample());
        let home = at_rest(sample.geometry().home.position, [0.0; 3]);
        let m = sample.measures(home.position, &home.rotation);
        assert_eq!(m.transmissions, [None; 6]);
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../geometries/hexaglide.toml");
        let hexaglide = Reference::new(Geometry::from_path(path).expect("the example reads"));
        let home = hexaglide.geometry().home.position;
        let m = hexaglide.measures(home, &rpy_to_rotation([0.0; 3]));
        for cosine in m.transmissions {
            let cosine = cosine.expect("a PUS leg's");
            assert!(
                limits::RAIL_MIN_COSINE < cosine && cosine <= 1.0,
                "{cosine}"
            );
        }
        let far = [home[0] + 2.0, home[1], home[2]];
        let m = hexaglide.measures(far, &rpy_to_rotation([0.0; 3]));
        let idm = hexaglide.idm(&IdmInput {
            state: at_rest(far, [0.0; 3]),
            accel: PlatformAcceleration {
                acceleration: [0.0; 3],
                angular_acceleration: [0.0; 3],
            },
        });
        let Err(ModelError::Unreachable { leg }) = idm else {
            panic!("{idm:?}")
        };
        assert!(m.transmissions[leg].expect("a PUS leg's").is_nan(), "{m:?}");
        assert!(m.reaches[leg].expect("a PUS leg's") < 0.0, "{m:?}");
    }

    /// A robot without mass: the DDM refuses, the pivot measure is zero;
    /// the pose measures do not depend on the masses.
    #[test]
    fn a_massless_robot_has_a_zero_mass_pivot() {
        let mut geometry = sample();
        let home = at_rest(geometry.home.position, [0.0; 3]);
        let with_mass = Reference::new(geometry.clone()).measures(home.position, &home.rotation);
        let none = Body {
            mass: 0.0,
            com: [0.0; 3],
            inertia: [[0.0; 3]; 3],
        };
        geometry.platform = none;
        for leg in &mut geometry.legs {
            (leg.cylinder, leg.rod) = (none, none);
            leg.actuator.inertia = 0.0;
        }
        let reference = Reference::new(geometry);
        let m = reference.measures(home.position, &home.rotation);
        assert_eq!(m.mass_pivot, 0.0);
        assert!(with_mass.mass_pivot > limits::DDM_MIN_PIVOT);
        assert_eq!(
            (m.lengths, m.sines, m.rcond),
            (with_mass.lengths, with_mass.sines, with_mass.rcond)
        );
        let ddm = reference.ddm(&DdmInput {
            state: home,
            forces: [0.0; 6],
        });
        assert_eq!(ddm, Err(ModelError::MassMatrixSingular));
    }
}
