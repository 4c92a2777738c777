//! The oracle of the geometry fuzzers: what any answer of the reader must be.
//!
//! Shared by `tests/tests/geometry_fuzz.rs` (proptest) and the cargo-fuzz
//! target `fuzz_targets/geometry.rs`, each including it with `#[path]`, so
//! that both hold the reader to the same promises. It fails by panicking.

use hexgen::Geometry;
use hexgen::geometry::{Body, GeometryError};
use hexgen::limits::{PLATFORM_MIN_RCOND, U_JOINT_MIN_SINE, platform_radius, platform_rcond};
use hexgen::state::rpy_to_rotation;
use nalgebra::{Matrix3, SymmetricEigen};

/// The origin the fuzzers give the reader; every refusal must name it.
pub const ORIGIN: &str = "fuzzed.toml";

/// Reads `text` and checks the answer: a refusal is a message that names
/// the file (and a key and line that exist), an acceptance keeps every
/// promise of the validator, and the same text always gets the same answer.
pub fn read(text: &str) -> Result<Geometry, GeometryError> {
    let answer = Geometry::from_toml_str(text, ORIGIN);
    match &answer {
        Ok(geometry) => check_promises(geometry),
        Err(e) => check_refusal(text, e),
    }
    assert_eq!(
        answer,
        Geometry::from_toml_str(text, ORIGIN),
        "same text, same answer"
    );
    answer
}

fn check_refusal(text: &str, e: &GeometryError) {
    assert!(!e.message.trim().is_empty(), "empty message: {e:?}");
    assert_eq!(e.origin, ORIGIN);
    let shown = e.to_string();
    assert!(shown.starts_with(ORIGIN), "no origin: {shown}");
    assert!(shown.ends_with(&e.message), "no message: {shown}");
    assert!(
        !shown.contains(char::is_control),
        "not one clean line: {shown:?}"
    );
    if let Some(key) = &e.key {
        assert!(!key.is_empty(), "empty key: {e:?}");
        assert!(
            !key.contains(char::is_control),
            "raw control character: {e:?}"
        );
        assert!(shown.contains(&format!("`{key}`")), "no key: {shown}");
    }
    if let Some(line) = e.line {
        let lines = text.matches('\n').count() + 1;
        assert!((1..=lines).contains(&line), "line {line} of {lines}: {e:?}");
    }
}

/// What `validate.rs` promises of every geometry it lets through.
fn check_promises(g: &Geometry) {
    assert!(!g.name.trim().is_empty(), "empty name");
    computable("gravity", &g.gravity);
    body("platform", &g.platform);
    computable("home.position", &g.home.position);
    computable("home.rpy_deg", &g.home.rpy_deg);
    for (what, half) in [
        ("translation", g.workspace.translation),
        ("rotation_deg", g.workspace.rotation_deg),
    ] {
        computable(what, &half);
        assert!(half.iter().all(|h| *h >= 0.0), "{what} {half:?}");
    }
    let rotation = rpy_to_rotation(g.home.rpy_deg.map(f64::to_radians));
    let mut columns = [[0.0; 6]; 6];
    for (i, leg) in g.legs.iter().enumerate() {
        let n = i + 1;
        computable("base", &leg.base);
        computable("platform", &leg.platform);
        body("cylinder", &leg.cylinder);
        body("rod", &leg.rod);
        let (s, u0) = (leg.u_axis, leg.zero_direction);
        assert!(
            (norm(s) - 1.0).abs() < 1e-12,
            "leg {n}: |u_axis| = {}",
            norm(s)
        );
        assert!(
            (norm(u0) - 1.0).abs() < 1e-12,
            "leg {n}: |u0| = {}",
            norm(u0)
        );
        assert!(
            dot(s, u0).abs() < 1e-12,
            "leg {n}: u_axis . u0 = {}",
            dot(s, u0)
        );
        // u0 is "up" (ez, or ex near vertical axes) made orthogonal to s.
        let up = if norm(cross(s, [0.0, 0.0, 1.0])) < 1e-6 {
            0
        } else {
            2
        };
        assert!(u0[up] > 0.0, "leg {n}: u0 = {u0:?} does not point up");
        let a = leg.actuator;
        for (what, x) in [
            ("inertia", a.inertia),
            ("viscous", a.viscous),
            ("coulomb", a.coulomb),
            ("u_joint.viscous", leg.u_joint_viscous[0]),
            ("u_joint.viscous", leg.u_joint_viscous[1]),
        ] {
            assert!(x >= 0.0, "leg {n}: {what} = {x}");
            computable(what, &[x]);
        }
        let [min, max] = a.stroke;
        computable("stroke", &a.stroke);
        assert!(0.0 < min && min < max);

        let r = rotate(&rotation, leg.platform);
        let l: [f64; 3] = std::array::from_fn(|k| g.home.position[k] + r[k] - leg.base[k]);
        let length = norm(l);
        let slack = 1e-12 * max;
        assert!(
            min - slack <= length && length <= max + slack,
            "leg {n}: {length} m at home, stroke [{min}, {max}]"
        );
        let u = l.map(|x| x / length);
        let sine = norm(cross(s, u));
        assert!(
            sine >= U_JOINT_MIN_SINE * (1.0 - 1e-9),
            "leg {n}: |s x u| = {sine}"
        );
        let moment = cross(r, u);
        columns[i] = [u[0], u[1], u[2], moment[0], moment[1], moment[2]];

        for (j, other) in g.legs.iter().enumerate().take(i) {
            let spread = |anchor: fn(&hexgen::geometry::Leg) -> [f64; 3]| {
                let points = g.legs.each_ref().map(anchor);
                let pairs = points
                    .iter()
                    .flat_map(|a| points.iter().map(|b| distance(*a, *b)));
                pairs.fold(0.0f64, f64::max)
            };
            assert!(
                distance(leg.base, other.base) > 1e-9 * spread(|l| l.base),
                "bases {j}, {i}"
            );
            assert!(
                distance(leg.platform, other.platform) > 1e-9 * spread(|l| l.platform),
                "platforms {j}, {i}"
            );
        }
    }
    let rcond = platform_rcond(&columns, platform_radius(g));
    // rcond moves by about 1e-16 for each ulp of the columns.
    assert!(rcond >= PLATFORM_MIN_RCOND - 1e-12, "rcond {rcond}");
}

/// Mass >= 0; the inertia symmetric and each principal moment at most the
/// sum of the other two (hence all >= 0), with the validator's slack: what
/// rounding each entry by 5e-6 of itself can move `λ3 − λ1 − λ2`.
fn body(what: &str, b: &Body) {
    assert!(
        b.mass.is_finite() && b.mass >= 0.0,
        "{what}: mass {}",
        b.mass
    );
    computable(what, &b.com);
    let i = b.inertia;
    computable(what, &[b.mass]);
    computable(what, i.as_flattened());
    for (r, c) in [(0, 1), (0, 2), (1, 2)] {
        assert_eq!(i[r][c], i[c][r], "{what}: inertia not symmetric");
    }
    let scale = i.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    if scale == 0.0 {
        return;
    }
    let unit = Matrix3::from_fn(|r, c| i[r][c] / scale);
    let mut m: Vec<f64> = SymmetricEigen::new(unit)
        .eigenvalues
        .iter()
        .copied()
        .collect();
    m.sort_by(f64::total_cmp);
    let diagonal = unit.diagonal().abs().sum();
    let products = (0..3)
        .map(|r| {
            (0..3)
                .filter(|&c| c != r)
                .map(|c| unit[(r, c)].abs())
                .sum::<f64>()
        })
        .fold(0.0, f64::max);
    let slack = 5e-6 * (diagonal + 2.0 * products) + 1e-12;
    assert!(
        m[2] <= m[0] + m[1] + slack,
        "{what}: principal moments {m:?} (x {scale})"
    );
}

/// Finite, and 0 or of magnitude within [1e-50, 1e50]: what the models
/// compute with.
fn computable(what: &str, v: &[f64]) {
    let computable = |x: &f64| *x == 0.0 || (1e-50..=1e50).contains(&x.abs());
    assert!(v.iter().all(computable), "{what}: {v:?}");
}

pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `|a|`, without overflow: a file may give anchors 1e300 m apart.
pub fn norm(a: [f64; 3]) -> f64 {
    a[0].hypot(a[1]).hypot(a[2])
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    norm([a[0] - b[0], a[1] - b[1], a[2] - b[2]])
}

fn rotate(r: &[[f64; 3]; 3], b: [f64; 3]) -> [f64; 3] {
    r.map(|row| dot(row, b))
}
