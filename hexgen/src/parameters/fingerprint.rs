//! The fingerprint of a geometry's kinematics: what base parameters belong to.

use crate::geometry::Geometry;

/// A hash (FNV-1a, 64 bits, as 16 hex digits) of every number that `W`
/// depends on but the parameters: gravity, and per leg its anchors `A` and
/// `b`, its U axis and its zero direction, bit for bit. Two files with the
/// same kinematics and other masses or friction share it; a robot one
/// micrometre larger does not.
pub fn fingerprint(geometry: &Geometry) -> String {
    let mut numbers: Vec<f64> = geometry.gravity.to_vec();
    for leg in &geometry.legs {
        for v in [leg.base, leg.platform, leg.u_axis, leg.zero_direction] {
            numbers.extend(v);
        }
    }
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for x in numbers {
        // +0 and −0 are the same length.
        let bits = if x == 0.0 { 0 } else { x.to_bits() };
        for byte in bits.to_le_bytes() {
            hash ^= u64::from(byte);
            hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    format!("{hash:016x}")
}
