//! The models' dynamics with the standard parameters as values of `S`: the symbolic regressor and run-time parameters.
//!
//! The folded models take each body's numbers from the file, combined
//! once at build (a U-P-S leg's cylinder and rod inertias summed, a rod's
//! centre of mass as a constant arm). Here each body is its ten of
//! `identify.md` (`J_O`, `MS`, `M` about its frame's origin), given as
//! values of `S`, so that the forces are linear in them: run over
//! [`Expr`](crate::symbolic::Expr) with graph inputs as parameters, the
//! IDM takes its parameters at run time; with a unit parameter vector, its
//! forces are a column of the regressor `W`. A body whose origin `O`
//! accelerates by `a_O` and turns with `ω`, `ω̇` needs, in its own axes,
//!
//! ```text
//! F   = M (a_O − g) + ω̇ × MS + ω × (ω × MS)
//! N_O = J_O ω̇ + ω × (J_O ω) + MS × (a_O − g)
//! ```
//!
//! The layout of the parameters is [`parameters::names`](crate::parameters::names)'s.

use super::Scalar;
use super::vector::{Vec3, add, cross, dot, zero};
use crate::parameters::{COUNT, LEG_PARAMETERS, PER_LEG};
use crate::state::PlatformState;

/// One leg's standard parameters: its first body's ten (cylinder, crank or
/// slider), its rod's, and `[inertia, viscous, coulomb, viscous1,
/// viscous2]` of its actuator and U joint.
#[derive(Clone, Copy, Debug)]
pub struct LegStandard<S> {
    pub first: [S; 10],
    pub rod: [S; 10],
    pub friction: [S; LEG_PARAMETERS.len()],
}

/// A robot's standard parameters: the platform's ten about `p` in Fp's
/// axes, then each leg's.
#[derive(Clone, Copy, Debug)]
pub struct StandardParameters<S> {
    pub platform: [S; 10],
    pub legs: [LegStandard<S>; 6],
}

impl<S: Scalar> StandardParameters<S> {
    /// The parameters from their values in [`names`](crate::parameters::names)'s order.
    pub fn from_values(values: &[S; COUNT]) -> Self {
        let ten = |at: usize| std::array::from_fn(|k| values[at + k]);
        StandardParameters {
            platform: ten(0),
            legs: std::array::from_fn(|i| {
                let at = 10 + i * PER_LEG;
                LegStandard {
                    first: ten(at),
                    rod: ten(at + 10),
                    friction: std::array::from_fn(|k| values[at + 20 + k]),
                }
            }),
        }
    }

    /// Parameter `index` one, the others zero: its forces are `W`'s column
    /// `index`.
    pub fn unit(index: usize) -> Self {
        let values = std::array::from_fn(|k| S::constant(if k == index { 1.0 } else { 0.0 }));
        Self::from_values(&values)
    }
}

/// `J v` for the symmetric `J` of a body's ten.
fn tensor_times<S: Scalar>(p: &[S; 10], v: Vec3<S>) -> Vec3<S> {
    let [xx, xy, xz, yy, yz, zz, ..] = *p;
    [
        xx * v[0] + xy * v[1] + xz * v[2],
        xy * v[0] + yy * v[1] + yz * v[2],
        xz * v[0] + yz * v[1] + zz * v[2],
    ]
}

/// `(F, N_O)` of a body with ten `p`, every vector in the body's axes:
/// `a` is its origin's acceleration less gravity, `ω`, `ω̇` its rates.
pub fn wrench_local<S: Scalar>(
    p: &[S; 10],
    a: Vec3<S>,
    omega: Vec3<S>,
    omega_dot: Vec3<S>,
) -> (Vec3<S>, Vec3<S>) {
    let ms = [p[6], p[7], p[8]];
    let force = add(
        a.map(|x| p[9] * x),
        add(cross(omega_dot, ms), cross(omega, cross(omega, ms))),
    );
    let moment = add(
        add(
            tensor_times(p, omega_dot),
            cross(omega, tensor_times(p, omega)),
        ),
        cross(ms, a),
    );
    (force, moment)
}

/// `(F, N_O)` of a body with ten `p` whose axes are `frame` (each in F0),
/// every vector in F0: `a_o` its origin's acceleration.
pub fn wrench<S: Scalar>(
    p: &[S; 10],
    frame: [Vec3<S>; 3],
    a_o: Vec3<S>,
    omega: Vec3<S>,
    omega_dot: Vec3<S>,
    gravity: [f64; 3],
) -> (Vec3<S>, Vec3<S>) {
    let local = |v: Vec3<S>| [dot(frame[0], v), dot(frame[1], v), dot(frame[2], v)];
    let a = std::array::from_fn(|i| a_o[i] - S::constant(gravity[i]));
    let (force, moment) = wrench_local(p, local(a), local(omega), local(omega_dot));
    let back = |x: Vec3<S>| -> Vec3<S> {
        std::array::from_fn(|i| x[0] * frame[0][i] + x[1] * frame[1][i] + x[2] * frame[2][i])
    };
    (back(force), back(moment))
}

/// A frame of constant axes, F0's.
pub fn base_axes<S: Scalar>() -> [Vec3<S>; 3] {
    let (one, o) = (S::constant(1.0), zero());
    [[one, o, o], [o, one, o], [o, o, one]]
}

/// The platform's `[F; M_p]` with its ten `p` about `p` in Fp's axes (the
/// columns of `R`), at the acceleration `(a, α)`.
pub fn platform_wrench<S: Scalar>(
    p: &[S; 10],
    state: &PlatformState<S>,
    (a, alpha): (Vec3<S>, Vec3<S>),
    gravity: [f64; 3],
) -> [S; 6] {
    let r = &state.rotation;
    let axes = std::array::from_fn(|k| [r[0][k], r[1][k], r[2][k]]);
    let (f, m) = wrench(p, axes, a, state.angular_velocity, alpha, gravity);
    [f[0], f[1], f[2], m[0], m[1], m[2]]
}

/// `A_p` of the platform with its ten `p`, upper triangle (`i ≤ j`; the
/// rest is zero), as `PlatformConstants::mass_matrix` gives the file's:
/// [`platform_wrench`] is affine in `[a, α]`, so column `k` is the wrench
/// at a unit acceleration `k`, at rest and without gravity.
pub fn platform_mass_matrix<S: Scalar>(p: &[S; 10], state: &PlatformState<S>) -> [[S; 6]; 6] {
    let rest = PlatformState {
        velocity: [zero(); 3],
        angular_velocity: [zero(); 3],
        ..*state
    };
    let columns: [[S; 6]; 6] = std::array::from_fn(|k| {
        let unit: [S; 6] = std::array::from_fn(|i| S::constant(if i == k { 1.0 } else { 0.0 }));
        let accel = ([unit[0], unit[1], unit[2]], [unit[3], unit[4], unit[5]]);
        platform_wrench(p, &rest, accel, [0.0; 3])
    });
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            if i <= j {
                columns[j][i]
            } else {
                S::constant(0.0)
            }
        })
    })
}
