//! The standard dynamic parameters of `identify.md`: per body Khalil's ten, per leg the actuator's and the U joint's friction.
//!
//! A body's ten are `XX, XY, XZ, YY, YZ, ZZ` (its inertia tensor about the
//! body frame's origin, in the body's axes, products with their minus sign
//! as in the geometry file), `MX, MY, MZ` (its first moment `M c` about
//! that origin) and `M`. The body frames are `geometry.md`'s and
//! `legs.md`'s: the platform's Fp at `p`; a U-P-S leg's cylinder in its leg
//! frame at `A` and rod at `B`; a RUS leg's crank at `A` (x = `e_c`, z =
//! `s`) and a RUS or PUS leg's rod at `C` (x = `w`, z = `n`); a PUS leg's
//! slider in F0's axes at `C` (it only translates). Per leg five more: the
//! actuator's `inertia`, `viscous` and `coulomb` friction and the U joint's
//! two `viscous` (on `q1`, `q2` of a U-P-S leg, `q2`, `q3` of the others:
//! the file's keys). A leg's first body is named after its kind
//! ([`LegKind::body`](crate::geometry::LegKind::body): `leg1.cylinder.XX`, `leg1.crank.XX`,
//! `leg1.slider.XX`), so the names are the geometry's.
//!
//! The values come from the file, but which parameters there are does
//! not: a zero in the file is a parameter whose value is zero.

use nalgebra::{Matrix3, Vector3};

use crate::geometry::{Body, Geometry};

/// Khalil's ten of one body, in this order.
pub const BODY_PARAMETERS: [&str; 10] = ["XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M"];

/// A leg's five friction and actuator parameters, in this order.
pub const LEG_PARAMETERS: [&str; 5] = [
    "actuator.inertia",
    "actuator.viscous",
    "actuator.coulomb",
    "u_joint.viscous1",
    "u_joint.viscous2",
];

/// Parameters per leg: its first body (cylinder, crank or slider), its
/// rod, then [`LEG_PARAMETERS`].
pub const PER_LEG: usize = 2 * 10 + LEG_PARAMETERS.len();

/// How many standard parameters a hexapod has: the platform's ten, then
/// [`PER_LEG`] for each of the six legs.
pub const COUNT: usize = 10 + 6 * PER_LEG;

/// Khalil's ten of one body, about its frame's origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertial(pub [f64; 10]);

impl Inertial {
    /// The ten of a body given by its mass, centre of mass and inertia
    /// about the centre of mass (the file's form): `J_O = I_G + M (|c|² 1 −
    /// c cᵀ)`, `MS = M c`.
    pub fn of(body: &Body) -> Inertial {
        let m = body.mass;
        let c = Vector3::from(body.com);
        let i_g = Matrix3::from_fn(|i, j| body.inertia[i][j]);
        let j = i_g + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * m;
        Inertial([
            j[(0, 0)],
            j[(0, 1)],
            j[(0, 2)],
            j[(1, 1)],
            j[(1, 2)],
            j[(2, 2)],
            m * c.x,
            m * c.y,
            m * c.z,
            m,
        ])
    }

    /// `J_O`, the inertia tensor about the origin.
    pub fn tensor(&self) -> Matrix3<f64> {
        let [xx, xy, xz, yy, yz, zz, ..] = self.0;
        Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
    }

    /// `MS = M c`, the first moment about the origin.
    pub fn first_moment(&self) -> Vector3<f64> {
        Vector3::new(self.0[6], self.0[7], self.0[8])
    }

    /// `M`.
    pub fn mass(&self) -> f64 {
        self.0[9]
    }
}

/// One leg's standard parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegParameters {
    /// The body next to the base: cylinder, crank or slider
    /// ([`Leg::first_body`](crate::geometry::Leg::first_body)).
    pub first: Inertial,
    pub rod: Inertial,
    /// `[actuator.inertia, actuator.viscous, actuator.coulomb,
    /// u_joint.viscous1, u_joint.viscous2]`.
    pub friction: [f64; 5],
}

/// Every standard parameter of a hexapod.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Standard {
    pub platform: Inertial,
    pub legs: [LegParameters; 6],
}

impl Standard {
    /// The values the geometry file gives.
    pub fn of(geometry: &Geometry) -> Standard {
        Standard {
            platform: Inertial::of(&geometry.platform),
            legs: geometry.legs.each_ref().map(|leg| LegParameters {
                first: Inertial::of(leg.first_body()),
                rod: Inertial::of(&leg.rod),
                friction: [
                    leg.actuator.inertia,
                    leg.actuator.viscous,
                    leg.actuator.coulomb,
                    leg.u_joint_viscous[0],
                    leg.u_joint_viscous[1],
                ],
            }),
        }
    }

    /// All zero but parameter `index` (in [`names`]'s order), which is 1.
    pub fn unit(index: usize) -> Standard {
        let mut values = [0.0; COUNT];
        values[index] = 1.0;
        Standard::from_values(&values)
    }

    /// The values in [`names`]'s order.
    pub fn values(&self) -> [f64; COUNT] {
        let mut values = [0.0; COUNT];
        values[..10].copy_from_slice(&self.platform.0);
        for (i, leg) in self.legs.iter().enumerate() {
            let at = 10 + i * PER_LEG;
            values[at..at + 10].copy_from_slice(&leg.first.0);
            values[at + 10..at + 20].copy_from_slice(&leg.rod.0);
            values[at + 20..at + PER_LEG].copy_from_slice(&leg.friction);
        }
        values
    }

    /// The parameters from their values in [`names`]'s order.
    pub fn from_values(values: &[f64; COUNT]) -> Standard {
        let ten = |at: usize| Inertial(std::array::from_fn(|k| values[at + k]));
        Standard {
            platform: ten(0),
            legs: std::array::from_fn(|i| {
                let at = 10 + i * PER_LEG;
                LegParameters {
                    first: ten(at),
                    rod: ten(at + 10),
                    friction: std::array::from_fn(|k| values[at + 20 + k]),
                }
            }),
        }
    }
}

/// The standard parameters' names of `geometry`, in their order:
/// `platform.XX`, …, `platform.M`, `leg1.cylinder.XX` (or `crank`, or
/// `slider`: [`LegKind::body`](crate::geometry::LegKind::body)), …, `leg1.rod.M`, `leg1.actuator.inertia`,
/// …, `leg1.u_joint.viscous2`, `leg2.…` (legs numbered from 1, as every
/// message names them).
pub fn names(geometry: &Geometry) -> Vec<String> {
    let mut names = Vec::with_capacity(COUNT);
    names.extend(BODY_PARAMETERS.iter().map(|p| format!("platform.{p}")));
    for (i, leg) in geometry.legs.iter().enumerate() {
        let n = i + 1;
        for body in [leg.kind.body(), "rod"] {
            names.extend(BODY_PARAMETERS.iter().map(|p| format!("leg{n}.{body}.{p}")));
        }
        names.extend(LEG_PARAMETERS.iter().map(|p| format!("leg{n}.{p}")));
    }
    names
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Geometry;

    fn asymmetric() -> Geometry {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../geometries/asymmetric.toml");
        Geometry::from_path(path).expect("the example reads")
    }

    #[test]
    fn names_and_values_line_up() {
        let names = names(&asymmetric());
        assert_eq!(names.len(), COUNT);
        assert_eq!(names[9], "platform.M");
        assert_eq!(names[10], "leg1.cylinder.XX");
        assert_eq!(names[29], "leg1.rod.M");
        assert_eq!(names[34], "leg1.u_joint.viscous2");
        assert_eq!(names[COUNT - 1], "leg6.u_joint.viscous2");
        let standard = Standard::of(&asymmetric());
        assert_eq!(Standard::from_values(&standard.values()), standard);
        assert_eq!(Standard::unit(42).values().iter().sum::<f64>(), 1.0);
    }

    /// A leg's first body is named after its kind and holds its kind's body
    /// (the crank, the slider), not the unused `cylinder` field.
    #[test]
    fn a_leg_s_first_body_is_its_kind_s() {
        for (name, body) in [("rotary", "crank"), ("hexaglide", "slider")] {
            let path = format!("{}/../geometries/{name}.toml", env!("CARGO_MANIFEST_DIR"));
            let geometry = Geometry::from_path(path).expect("the example reads");
            let names = names(&geometry);
            assert_eq!(names[10], format!("leg1.{body}.XX"));
            assert_eq!(names[19], format!("leg1.{body}.M"));
            assert_eq!(names[29], "leg1.rod.M");
            let standard = Standard::of(&geometry);
            let first = geometry.legs[0].first_body();
            assert!(first.mass > 0.0 && geometry.legs[0].cylinder.mass == 0.0);
            assert_eq!(standard.legs[0].first, Inertial::of(first));
            assert_eq!(standard.legs[0].first.mass(), first.mass);
        }
    }

    /// The parallel-axis theorem, checked on a point mass: `J_O` of a mass
    /// m at c with no inertia of its own is `m (|c|² 1 − c cᵀ)`.
    #[test]
    fn a_point_mass_about_the_origin() {
        let body = Body {
            mass: 2.0,
            com: [1.0, 2.0, 3.0],
            inertia: [[0.0; 3]; 3],
        };
        let p = Inertial::of(&body);
        assert_eq!(
            p.0,
            [26.0, -4.0, -6.0, 20.0, -12.0, 10.0, 2.0, 4.0, 6.0, 2.0]
        );
    }
}
