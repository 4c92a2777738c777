//! The fingerprint of a geometry's kinematics: what base parameters belong to.

use crate::geometry::{Geometry, LegKind};

/// A hash (FNV-1a, 64 bits, as 16 hex digits) of every number that `W`
/// depends on but the parameters: gravity, and per leg its anchors `A` and
/// `b`, its U axis and its zero direction, bit for bit, then for each RUS
/// or PUS leg its kind's own (`legs.md`: a crank's axis, zero, length, the
/// rail, the rod's length, the branch). Two files with the same kinematics
/// and other masses or friction share it; a robot one micrometre larger
/// does not. A U-P-S leg adds nothing more, so a Gough-Stewart platform's
/// fingerprint is what it always was.
pub fn fingerprint(geometry: &Geometry) -> String {
    let mut numbers: Vec<f64> = geometry.gravity.to_vec();
    for leg in &geometry.legs {
        for v in [leg.base, leg.platform, leg.u_axis, leg.zero_direction] {
            numbers.extend(v);
        }
    }
    for (i, leg) in geometry.legs.iter().enumerate() {
        // The kind's tag and the leg's index keep two kinds' numbers apart.
        match &leg.kind {
            LegKind::Ups => {}
            LegKind::Rus(rus) => {
                numbers.extend([1.0, i as f64]);
                numbers.extend(rus.crank_axis);
                numbers.extend(rus.crank_zero);
                numbers.extend([rus.crank_length, rus.rod_length, rus.branch]);
            }
            LegKind::Pus(pus) => {
                numbers.extend([2.0, i as f64]);
                numbers.extend(pus.slide_axis);
                numbers.extend([pus.rod_length, pus.branch]);
            }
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

#[cfg(test)]
mod tests {
    use super::*;

    fn example(name: &str) -> Geometry {
        let path = format!("{}/../geometries/{name}.toml", env!("CARGO_MANIFEST_DIR"));
        Geometry::from_path(path).unwrap_or_else(|e| panic!("{e}"))
    }

    /// The sample's is what `docs/parameters.md` shows (a U-P-S leg adds
    /// nothing); a crank or a rod 1 µm longer, or a rail turned, is
    /// another kinematics; a heavier crank is not.
    #[test]
    fn a_chain_leg_s_own_numbers_are_in_it() {
        assert_eq!(fingerprint(&example("sample")), "8e7380a74b12e8f0");
        let rotary = example("rotary");
        let own = fingerprint(&rotary);
        let changed = |change: &dyn Fn(&mut Geometry)| {
            let mut other = rotary.clone();
            change(&mut other);
            fingerprint(&other)
        };
        let crank = |g: &mut Geometry| {
            if let LegKind::Rus(rus) = &mut g.legs[3].kind {
                rus.crank_length += 1e-6;
            }
        };
        let rod = |g: &mut Geometry| {
            if let LegKind::Rus(rus) = &mut g.legs[5].kind {
                rus.rod_length += 1e-6;
            }
        };
        let mass = |g: &mut Geometry| g.legs[0].first_body_mut().mass += 1.0;
        assert_ne!(changed(&crank), own);
        assert_ne!(changed(&rod), own);
        assert_eq!(changed(&mass), own);
        let hexaglide = example("hexaglide");
        let mut turned = hexaglide.clone();
        if let LegKind::Pus(pus) = &mut turned.legs[2].kind {
            pus.slide_axis = [pus.slide_axis[1], -pus.slide_axis[0], 0.0];
        }
        assert_ne!(fingerprint(&turned), fingerprint(&hexaglide));
    }
}
