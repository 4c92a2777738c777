//! The items around the model functions: the thresholds, the input and
//! output structs, the error, and the `sign` helper.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::float::Float;
use crate::limits;

/// The thresholds of [`crate::limits`], as public constants of the module:
/// the f64 ones, and (`*_F32`, as `f32`) those of the f32 functions.
pub(super) fn thresholds() -> TokenStream {
    let f64 = |x: f64| Float::F64.literal(x, false).0;
    let f32 = |x: f64| Float::F32.literal(x, false).0;
    let (u_joint, platform, pivot) = (
        f64(limits::U_JOINT_MIN_SINE),
        f64(limits::PLATFORM_MIN_RCOND),
        f64(limits::DDM_MIN_PIVOT),
    );
    let (u_joint_f32, platform_f32, pivot_f32) = (
        f32(limits::f32::U_JOINT_MIN_SINE),
        f32(limits::f32::PLATFORM_MIN_RCOND),
        f32(limits::f32::DDM_MIN_PIVOT),
    );
    quote! {
        /// A leg's U joint is singular when `|s × u|`, the sine of the angle
        /// between its first axis and the leg, is below this
        /// (`hexgen::limits::U_JOINT_MIN_SINE`).
        pub const U_JOINT_MIN_SINE: f64 = #u_joint;
        /// The platform is singular for the IDM when the QR factorisation of
        /// the 6x6 matrix of leg directions and moments (over the platform's
        /// radius) has `min |R_kk| / max |R_kk|` below this
        /// (`hexgen::limits::PLATFORM_MIN_RCOND`).
        pub const PLATFORM_MIN_RCOND: f64 = #platform;
        /// The DDM's platform mass matrix is singular when a pivot of its
        /// `LDLᵀ` factorisation over its own diagonal entry is below this
        /// (`hexgen::limits::DDM_MIN_PIVOT`).
        pub const DDM_MIN_PIVOT: f64 = #pivot;
        /// [`U_JOINT_MIN_SINE`] for the f32 functions, which cannot resolve
        /// the f64 threshold (`hexgen::limits::f32::U_JOINT_MIN_SINE`).
        pub const U_JOINT_MIN_SINE_F32: f32 = #u_joint_f32;
        /// [`PLATFORM_MIN_RCOND`] for the f32 functions
        /// (`hexgen::limits::f32::PLATFORM_MIN_RCOND`).
        pub const PLATFORM_MIN_RCOND_F32: f32 = #platform_f32;
        /// [`DDM_MIN_PIVOT`] for the f32 functions
        /// (`hexgen::limits::f32::DDM_MIN_PIVOT`).
        pub const DDM_MIN_PIVOT_F32: f32 = #pivot_f32;
    }
}

/// The four plain structs, generic over the float type.
pub(super) fn structs() -> TokenStream {
    let derive = quote!(#[derive(Clone, Copy, Debug, Default, PartialEq)]);
    let motion = quote! {
        /// `p`: the origin of the platform frame Fp in the base frame F0 (m).
        pub position: [T; 3],
        /// `R`, row by row: its columns are Fp's axes in F0.
        pub rotation: [[T; 3]; 3],
        /// `v = dp/dt`, in F0 (m/s).
        pub velocity: [T; 3],
        /// `ω`, the platform's angular velocity, in F0 (rad/s).
        pub angular_velocity: [T; 3],
    };
    let joint_accelerations = quote! {
        /// Per leg, `[q1dd, q2dd, q3dd]` (rad/s², rad/s², m/s²).
        pub joint_accelerations: [[T; 3]; 6],
    };
    quote! {
        /// What the inverse dynamic model takes: the platform's motion.
        #derive
        pub struct IdmInput<T> {
            #motion
            /// `a = dv/dt`, in F0 (m/s²).
            pub acceleration: [T; 3],
            /// `α = dω/dt`, in F0 (rad/s²).
            pub angular_acceleration: [T; 3],
        }

        /// What the direct dynamic model takes: the platform's pose and
        /// twist, and the actuator forces.
        #derive
        pub struct DdmInput<T> {
            #motion
            /// The six actuator forces `τ` (N), in leg order; positive
            /// pushes the leg longer.
            pub forces: [T; 6],
        }

        /// What the inverse dynamic model gives.
        #derive
        pub struct IdmOutput<T> {
            /// The six actuator forces `τ` (N), in leg order; positive
            /// pushes the leg longer.
            pub forces: [T; 6],
            /// Per leg, `[q1, q2, q3]`: the U joint's angles `q1`, `q2`
            /// (rad) and the leg length `q3` between joint centres (m).
            pub joint_positions: [[T; 3]; 6],
            /// Per leg, `[q1d, q2d, q3d]` (rad/s, rad/s, m/s).
            pub joint_velocities: [[T; 3]; 6],
            #joint_accelerations
            /// Per leg, the force it applies to the platform at its S
            /// joint, in F0 (N).
            pub spherical_forces: [[T; 3]; 6],
        }

        /// What the direct dynamic model gives.
        #derive
        pub struct DdmOutput<T> {
            /// `a = dv/dt`, in F0 (m/s²).
            pub acceleration: [T; 3],
            /// `α = dω/dt`, in F0 (rad/s²).
            pub angular_acceleration: [T; 3],
            #joint_accelerations
        }
    }
}

/// The error enum and its `Display` (legs counted from 1 there, as in the
/// geometry file; `leg` itself is 0-based).
pub(super) fn error() -> TokenStream {
    quote! {
        /// Why a model refused to answer. The checks run in this order and
        /// the first failure is reported: the input, then each leg in turn
        /// (its stroke, then its U joint), then the platform (IDM) or the
        /// mass matrix (DDM), then the result.
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Error {
            /// An input number is NaN or infinite.
            NonFiniteInput,
            /// Leg `leg` (0-based) is shorter or longer than its stroke allows.
            OutOfStroke { leg: usize },
            /// Leg `leg`'s (0-based) U joint is at or near its singularity
            /// (`|s × u| <` [`U_JOINT_MIN_SINE`]).
            UJointSingular { leg: usize },
            /// The platform is at or near a singular configuration
            /// (conditioning below [`PLATFORM_MIN_RCOND`]).
            PlatformSingular,
            /// The platform mass matrix is not positive definite
            /// (a pivot below [`DDM_MIN_PIVOT`]).
            MassMatrixSingular,
            /// The result overflowed to a non-finite number.
            NonFiniteResult,
        }

        /// Legs are counted from 1 here, as a person counts them in the
        /// geometry file.
        impl core::fmt::Display for Error {
            fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                match self {
                    Error::NonFiniteInput => f.write_str("non-finite number in the input"),
                    Error::OutOfStroke { leg } => write!(f, "leg {} outside its stroke", leg + 1),
                    Error::UJointSingular { leg } => write!(f, "leg {} U joint singular", leg + 1),
                    Error::PlatformSingular => f.write_str("singular platform configuration"),
                    Error::MassMatrixSingular => f.write_str("the platform mass matrix is not positive definite"),
                    Error::NonFiniteResult => f.write_str("the result is not finite (overflow)"),
                }
            }
        }

        impl core::error::Error for Error {}
    }
}

/// `sign` over `float`: −1, 0 or +1, with `sign(0) = 0` and `sign(NaN) = 0`
/// (as `hexgen`'s model over `f64`; `signum` differs on both).
pub(super) fn sign(float: Float) -> TokenStream {
    let name = format_ident!("sign{}", float.fn_suffix());
    let ty = float.ty();
    quote! {
        /// −1, 0 or +1, with `sign(0) = 0` and `sign(NaN) = 0` (Coulomb friction).
        fn #name(x: #ty) -> #ty {
            if x > 0.0 {
                1.0
            } else if x < 0.0 {
                -1.0
            } else {
                0.0
            }
        }
    }
}
