//! The model's structs as flat lists of numbers, each with its `eval.md`
//! path (`position[0]`, `rotation[1][2]`, `checks.leg_lengths[5]`, …).
//!
//! One field order for every engine: the expansion declares graph inputs and
//! outputs in it, the interpreter and the emitter read them back in it.

use super::{Checks, DdmIn, DdmOut, IdmIn, IdmOut, Motion};

/// A struct of numbers that can be listed and rebuilt in field order.
pub trait Numbers<T: Copy>: Sized {
    /// Every number with its path, in field order.
    fn numbers(&self) -> Vec<(String, T)>;
    /// Rebuilds the struct from numbers in field order; `None` if too few.
    fn from_numbers(numbers: &mut dyn Iterator<Item = T>) -> Option<Self>;
}

/// The struct whose every number is its own position in field order: the
/// layout of a graph's inputs or outputs.
pub fn layout<L: Numbers<usize>>() -> L {
    L::from_numbers(&mut (0..)).expect("an endless iterator never runs out")
}

struct List<T>(Vec<(String, T)>);

impl<T: Copy> List<T> {
    fn one(&mut self, name: &str, x: T) -> &mut Self {
        self.0.push((name.to_string(), x));
        self
    }
    fn array<const N: usize>(&mut self, name: &str, xs: &[T; N]) -> &mut Self {
        for (k, &x) in xs.iter().enumerate() {
            self.0.push((format!("{name}[{k}]"), x));
        }
        self
    }
    fn rows<const N: usize, const M: usize>(&mut self, name: &str, xs: &[[T; M]; N]) -> &mut Self {
        for (k, row) in xs.iter().enumerate() {
            self.array(&format!("{name}[{k}]"), row);
        }
        self
    }
    fn motion(&mut self, m: &Motion<T>) -> &mut Self {
        self.array("position", &m.position)
            .rows("rotation", &m.rotation)
            .array("velocity", &m.velocity)
            .array("angular_velocity", &m.angular_velocity)
    }
    fn checks(&mut self, c: &Checks<T>) -> &mut Self {
        self.array("checks.leg_lengths", &c.leg_lengths)
            .array("checks.u_joint_sines", &c.u_joint_sines)
            .one("checks.conditioning", c.conditioning)
    }
}

fn array<T, const N: usize>(it: &mut dyn Iterator<Item = T>) -> Option<[T; N]> {
    let items: Vec<T> = it.take(N).collect();
    items.try_into().ok()
}

fn rows<T, const N: usize, const M: usize>(it: &mut dyn Iterator<Item = T>) -> Option<[[T; M]; N]> {
    let rows: Vec<[T; M]> = (0..N).map(|_| array(it)).collect::<Option<_>>()?;
    rows.try_into().ok()
}

fn motion<T>(it: &mut dyn Iterator<Item = T>) -> Option<Motion<T>> {
    Some(Motion {
        position: array(it)?,
        rotation: rows(it)?,
        velocity: array(it)?,
        angular_velocity: array(it)?,
    })
}

fn checks<T>(it: &mut dyn Iterator<Item = T>) -> Option<Checks<T>> {
    Some(Checks {
        leg_lengths: array(it)?,
        u_joint_sines: array(it)?,
        conditioning: it.next()?,
    })
}

impl<T: Copy> Numbers<T> for IdmIn<T> {
    fn numbers(&self) -> Vec<(String, T)> {
        let mut list = List(Vec::new());
        list.motion(&self.motion)
            .array("acceleration", &self.acceleration)
            .array("angular_acceleration", &self.angular_acceleration);
        list.0
    }
    fn from_numbers(it: &mut dyn Iterator<Item = T>) -> Option<Self> {
        Some(IdmIn {
            motion: motion(it)?,
            acceleration: array(it)?,
            angular_acceleration: array(it)?,
        })
    }
}

impl<T: Copy> Numbers<T> for DdmIn<T> {
    fn numbers(&self) -> Vec<(String, T)> {
        let mut list = List(Vec::new());
        list.motion(&self.motion).array("forces", &self.forces);
        list.0
    }
    fn from_numbers(it: &mut dyn Iterator<Item = T>) -> Option<Self> {
        Some(DdmIn {
            motion: motion(it)?,
            forces: array(it)?,
        })
    }
}

impl<T: Copy> Numbers<T> for IdmOut<T> {
    fn numbers(&self) -> Vec<(String, T)> {
        let mut list = List(Vec::new());
        list.array("forces", &self.forces)
            .rows("joint_positions", &self.joint_positions)
            .rows("joint_velocities", &self.joint_velocities)
            .rows("joint_accelerations", &self.joint_accelerations)
            .rows("spherical_forces", &self.spherical_forces)
            .checks(&self.checks);
        list.0
    }
    fn from_numbers(it: &mut dyn Iterator<Item = T>) -> Option<Self> {
        Some(IdmOut {
            forces: array(it)?,
            joint_positions: rows(it)?,
            joint_velocities: rows(it)?,
            joint_accelerations: rows(it)?,
            spherical_forces: rows(it)?,
            checks: checks(it)?,
        })
    }
}

impl<T: Copy> Numbers<T> for DdmOut<T> {
    fn numbers(&self) -> Vec<(String, T)> {
        let mut list = List(Vec::new());
        list.array("acceleration", &self.acceleration)
            .array("angular_acceleration", &self.angular_acceleration)
            .rows("joint_accelerations", &self.joint_accelerations)
            .checks(&self.checks);
        list.0
    }
    fn from_numbers(it: &mut dyn Iterator<Item = T>) -> Option<Self> {
        Some(DdmOut {
            acceleration: array(it)?,
            angular_acceleration: array(it)?,
            joint_accelerations: rows(it)?,
            checks: checks(it)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layouts_number_every_field_once_in_order() {
        let idm_in = layout::<IdmIn<usize>>().numbers();
        assert_eq!(idm_in.len(), 24);
        assert_eq!(idm_in[3], ("rotation[0][0]".to_string(), 3));
        assert_eq!(idm_in[23], ("angular_acceleration[2]".to_string(), 23));
        let idm_out = layout::<IdmOut<usize>>().numbers();
        assert_eq!(idm_out.len(), 6 + 4 * 18 + 13);
        assert!(
            idm_out
                .iter()
                .enumerate()
                .all(|(k, (_, index))| k == *index)
        );
        assert_eq!(
            idm_out.last().map(|(name, _)| name.as_str()),
            Some("checks.conditioning")
        );
        let ddm_in = layout::<DdmIn<usize>>().numbers();
        assert_eq!(ddm_in[18], ("forces[0]".to_string(), 18));
        assert_eq!(layout::<DdmOut<usize>>().numbers().len(), 6 + 18 + 13);
    }

    #[test]
    fn rebuilding_from_too_few_numbers_fails() {
        assert!(IdmIn::<f64>::from_numbers(&mut std::iter::repeat_n(0.0, 23)).is_none());
        assert!(IdmIn::<f64>::from_numbers(&mut std::iter::repeat_n(0.0, 24)).is_some());
    }
}
