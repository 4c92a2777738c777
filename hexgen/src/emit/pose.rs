//! What a caller needs around the models: the home pose, roll-pitch-yaw to
//! a rotation, and the rotation check the models leave to their caller.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::Math;
use super::float::Float;
use crate::geometry::Geometry;
use crate::state::rpy_to_rotation;

/// `HOME_POSITION` and `HOME_ROTATION`: the geometry's `[home]` pose.
pub(super) fn home(geometry: &Geometry) -> TokenStream {
    let literal = |x: f64| Float::F64.literal(x, false).0;
    let position = geometry.home.position.map(literal);
    let rotation = rpy_to_rotation(geometry.home.rpy_deg.map(f64::to_radians)).map(|row| {
        let row = row.map(literal);
        quote!([#(#row),*])
    });
    quote! {
        /// The home position `p` of the geometry file's `[home]` (m).
        pub const HOME_POSITION: [f64; 3] = [#(#position),*];
        /// The home rotation `R` (row by row) of the geometry file's `[home]`.
        pub const HOME_ROTATION: [[f64; 3]; 3] = [#(#rotation),*];
    }
}

/// `rotation_from_rpy` and `check_rotation` over `float` (`_f32` appended).
pub(super) fn helpers(float: Float, math: Math) -> TokenStream {
    let ty = float.ty();
    let suffix = float.fn_suffix();
    let rpy = format_ident!("rotation_from_rpy{suffix}");
    let check = format_ident!("check_rotation{suffix}");
    let tolerance = match float {
        Float::F64 => quote!(ROTATION_TOLERANCE),
        Float::F32 => quote!(ROTATION_TOLERANCE_F32),
    };
    let trig = |function: &str, angle: TokenStream| match math {
        Math::Std => {
            let method = format_ident!("{function}");
            quote!(#angle.#method())
        }
        Math::Libm => {
            let function = format_ident!("{}", float.libm(function));
            quote!(::libm::#function(#angle))
        }
    };
    let (sin_roll, cos_roll) = (trig("sin", quote!(roll)), trig("cos", quote!(roll)));
    let (sin_pitch, cos_pitch) = (trig("sin", quote!(pitch)), trig("cos", quote!(pitch)));
    let (sin_yaw, cos_yaw) = (trig("sin", quote!(yaw)), trig("cos", quote!(yaw)));
    quote! {
        /// `R = Rz(yaw) · Ry(pitch) · Rx(roll)` (angles in radians, `R` row
        /// by row), the convention of the geometry file's `rpy_deg`.
        pub fn #rpy(rpy: [#ty; 3]) -> [[#ty; 3]; 3] {
            let [roll, pitch, yaw] = rpy;
            let (sr, cr) = (#sin_roll, #cos_roll);
            let (sp, cp) = (#sin_pitch, #cos_pitch);
            let (sy, cy) = (#sin_yaw, #cos_yaw);
            [
                [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                [-sp, cp * sr, cp * cr],
            ]
        }

        /// Whether `rotation` (row by row) is a proper rotation: every entry
        /// of `RᵀR − I` within the tolerance and `det R ≥ 0`, as `hexgen
        /// eval` checks. The models trust their caller on this (a matrix
        /// that is not a rotation gives finite but meaningless numbers):
        /// run it where a rotation comes from outside.
        ///
        /// # Errors
        ///
        /// [`Error::NotARotation`], for a NaN too.
        pub fn #check(rotation: &[[#ty; 3]; 3]) -> Result<(), Error> {
            let [[r00, r01, r02], [r10, r11, r12], [r20, r21, r22]] = *rotation;
            let gram = [
                r00 * r00 + r10 * r10 + r20 * r20 - 1.0,
                r01 * r01 + r11 * r11 + r21 * r21 - 1.0,
                r02 * r02 + r12 * r12 + r22 * r22 - 1.0,
                r00 * r01 + r10 * r11 + r20 * r21,
                r00 * r02 + r10 * r12 + r20 * r22,
                r01 * r02 + r11 * r12 + r21 * r22,
            ];
            let determinant = r00 * (r11 * r22 - r12 * r21) - r01 * (r10 * r22 - r12 * r20)
                + r02 * (r10 * r21 - r11 * r20);
            // Written so that a NaN fails.
            let orthonormal = gram.iter().all(|d| d.abs() <= #tolerance);
            if orthonormal && determinant >= 0.0 {
                Ok(())
            } else {
                Err(Error::NotARotation)
            }
        }
    }
}
