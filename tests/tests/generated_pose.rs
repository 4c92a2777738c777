//! The helpers around the generated models: the home pose, roll-pitch-yaw
//! to a rotation, and the rotation check, against hexgen's own.

use hexgen::limits;
use hexgen::state::rpy_to_rotation;
use hexgen_generated::sample;
use hexgen_tests::example;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[test]
fn the_home_pose_is_the_geometry_files() {
    let geometry = example("sample");
    assert_eq!(sample::HOME_POSITION, geometry.home.position);
    let rotation = rpy_to_rotation(geometry.home.rpy_deg.map(f64::to_radians));
    assert_eq!(sample::HOME_ROTATION, rotation);
    let forces = sample::idm(&sample::IdmInput {
        position: sample::HOME_POSITION,
        rotation: sample::HOME_ROTATION,
        ..sample::IdmInput::default()
    });
    assert!(
        forces.is_ok(),
        "the home pose is in the workspace: {forces:?}"
    );
}

#[test]
fn rotation_from_rpy_is_the_geometry_files_convention() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..1000 {
        let rpy: [f64; 3] = std::array::from_fn(|_| rng.random_range(-3.2..3.2));
        let want = rpy_to_rotation(rpy);
        let got = sample::rotation_from_rpy(rpy);
        for (g, w) in got.iter().flatten().zip(want.iter().flatten()) {
            assert!(
                (g - w).abs() <= 4.0 * f64::EPSILON,
                "{rpy:?}: {got:?} vs {want:?}"
            );
        }
        assert_eq!(sample::check_rotation(&got), Ok(()));
        let narrow = rpy.map(|x| x as f32);
        assert_eq!(
            sample::check_rotation_f32(&sample::rotation_from_rpy_f32(narrow)),
            Ok(())
        );
    }
}

/// Whether hexgen's check (what `eval` runs) accepts `r`.
fn hexgen_accepts(r: &[[f64; 3]; 3]) -> bool {
    limits::check_rotation(r).is_ok()
}

#[test]
fn check_rotation_refuses_what_eval_refuses() {
    let identity = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let scaled = identity.map(|row| row.map(|x| 1.01 * x));
    let reflection = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]];
    let mut nan = identity;
    nan[1][2] = f64::NAN;
    for bad in [[[0.0; 3]; 3], scaled, reflection, nan] {
        assert_eq!(
            sample::check_rotation(&bad),
            Err(sample::Error::NotARotation),
            "{bad:?}"
        );
        assert!(!hexgen_accepts(&bad));
    }
    // Perturbed rotations either side of the tolerance: the same verdict.
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let (mut accepted, mut refused) = (0, 0);
    for _ in 0..2000 {
        let rpy: [f64; 3] = std::array::from_fn(|_| rng.random_range(-3.2..3.2));
        let size = 10f64.powf(rng.random_range(-11.0..-7.0));
        let r = rpy_to_rotation(rpy).map(|row| row.map(|x| x + size * rng.random_range(-1.0..1.0)));
        let ours = sample::check_rotation(&r).is_ok();
        assert_eq!(ours, hexgen_accepts(&r), "{r:?}");
        if ours {
            accepted += 1;
        } else {
            refused += 1;
        }
    }
    assert!(
        accepted > 100 && refused > 100,
        "{accepted} accepted, {refused} refused"
    );
}
