// The macro with std's float methods: no libm needed; the module works.
hexgen_macros::hexapod!("ui/sample.toml", math = std);

fn main() {
    let input = sample::IdmInput {
        position: [0.0, 0.0, 0.6],
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        ..sample::IdmInput::default()
    };
    let out = sample::idm(&input).expect("the platform at rest at home");
    let total: f64 = out.forces.iter().sum();
    assert!(total > 0.0, "the legs hold the platform up");
    let outside = sample::IdmInput {
        position: [0.0, 0.0, 2.0],
        ..input
    };
    let every_leg = [true; 6];
    assert_eq!(sample::idm(&outside).err(), Some(sample::Error::OutOfStroke { legs: every_leg }));
    let ddm = sample::DdmInput {
        position: input.position,
        rotation: input.rotation,
        forces: out.forces,
        ..sample::DdmInput::default()
    };
    let still = sample::ddm(&ddm).expect("the same state");
    assert!(still.acceleration.iter().all(|a| a.abs() < 1e-9), "{still:?}");
}
