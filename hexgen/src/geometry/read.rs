//! From TOML text to a [`Geometry`]: serde over the file's layout, then the
//! `[leg.*]` defaults merged key by key under each `[[legs]]` entry.

use serde::Deserialize;

use super::{Actuator, Body, Geometry, GeometryError, Home, Leg, Workspace};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileRaw {
    name: String,
    gravity: Option<[f64; 3]>,
    platform: BodyRaw,
    #[serde(default)]
    leg: LegTablesRaw,
    legs: Vec<LegRaw>,
    home: HomeRaw,
    workspace: WorkspaceRaw,
}

#[derive(Deserialize, Default, Clone)]
#[serde(deny_unknown_fields)]
struct BodyRaw {
    mass: Option<f64>,
    com: Option<[f64; 3]>,
    inertia: Option<InertiaRaw>,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(deny_unknown_fields)]
struct InertiaRaw {
    xx: f64,
    yy: f64,
    zz: f64,
    #[serde(default)]
    xy: f64,
    #[serde(default)]
    xz: f64,
    #[serde(default)]
    yz: f64,
}

#[derive(Deserialize, Default, Clone)]
#[serde(deny_unknown_fields)]
struct ActuatorRaw {
    inertia: Option<f64>,
    viscous: Option<f64>,
    coulomb: Option<f64>,
    stroke: Option<[f64; 2]>,
}

#[derive(Deserialize, Default, Clone)]
#[serde(deny_unknown_fields)]
struct UJointRaw {
    viscous: Option<[f64; 2]>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct LegTablesRaw {
    #[serde(default)]
    cylinder: BodyRaw,
    #[serde(default)]
    rod: BodyRaw,
    #[serde(default)]
    actuator: ActuatorRaw,
    #[serde(default)]
    u_joint: UJointRaw,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LegRaw {
    base: [f64; 3],
    platform: [f64; 3],
    u_axis: Option<[f64; 3]>,
    #[serde(default)]
    cylinder: BodyRaw,
    #[serde(default)]
    rod: BodyRaw,
    #[serde(default)]
    actuator: ActuatorRaw,
    #[serde(default)]
    u_joint: UJointRaw,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct HomeRaw {
    position: [f64; 3],
    rpy_deg: [f64; 3],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WorkspaceRaw {
    translation: [f64; 3],
    rotation_deg: [f64; 3],
}

pub(super) fn read(src: &str, origin: &str) -> Result<Geometry, GeometryError> {
    let raw: FileRaw = toml::from_str(src).map_err(|e| {
        let line = e
            .span()
            .map(|span| src[..span.start.min(src.len())].lines().count().max(1));
        GeometryError::new(origin, None, line, e.message().to_string())
    })?;
    if raw.legs.len() != 6 {
        return Err(GeometryError::new(
            origin,
            Some("legs".into()),
            None,
            format!(
                "a hexapod has exactly six [[legs]] entries, this file has {}",
                raw.legs.len()
            ),
        ));
    }
    let missing = |key: String| GeometryError::new(origin, Some(key), None, "missing key");
    let body = |own: &BodyRaw, default: &BodyRaw, key: &str| -> Result<Body, GeometryError> {
        let mass = own
            .mass
            .or(default.mass)
            .ok_or_else(|| missing(format!("{key}.mass")))?;
        let com = own
            .com
            .or(default.com)
            .ok_or_else(|| missing(format!("{key}.com")))?;
        let i = own
            .inertia
            .or(default.inertia)
            .ok_or_else(|| missing(format!("{key}.inertia")))?;
        Ok(Body {
            mass,
            com,
            inertia: [[i.xx, i.xy, i.xz], [i.xy, i.yy, i.yz], [i.xz, i.yz, i.zz]],
        })
    };
    let platform = body(&raw.platform, &BodyRaw::default(), "platform")?;
    let mut legs = Vec::with_capacity(6);
    for (n, leg) in raw.legs.iter().enumerate() {
        let key = |table: &str| format!("legs[{}].{table}", n + 1);
        let cylinder = body(&leg.cylinder, &raw.leg.cylinder, &key("cylinder"))?;
        let rod = body(&leg.rod, &raw.leg.rod, &key("rod"))?;
        let (own, default) = (&leg.actuator, &raw.leg.actuator);
        let actuator = Actuator {
            inertia: own.inertia.or(default.inertia).unwrap_or(0.0),
            viscous: own.viscous.or(default.viscous).unwrap_or(0.0),
            coulomb: own.coulomb.or(default.coulomb).unwrap_or(0.0),
            stroke: own
                .stroke
                .or(default.stroke)
                .ok_or_else(|| missing(key("actuator.stroke")))?,
        };
        let u_joint_viscous = leg
            .u_joint
            .viscous
            .or(raw.leg.u_joint.viscous)
            .unwrap_or([0.0; 2]);
        let u_axis = match leg.u_axis {
            Some(axis) => normalize(axis),
            None => normalize(cross([0.0, 0.0, 1.0], leg.base)),
        }
        .ok_or_else(|| {
            GeometryError::new(
                origin,
                Some(key("u_axis")),
                None,
                "the U-joint axis has zero length (a base anchor on the z axis must give `u_axis`)",
            )
        })?;
        legs.push(Leg {
            base: leg.base,
            platform: leg.platform,
            u_axis,
            zero_direction: zero_direction(u_axis),
            cylinder,
            rod,
            actuator,
            u_joint_viscous,
        });
    }
    let legs: [Leg; 6] = legs.try_into().map_err(|_| missing("legs".into()))?;
    Ok(Geometry {
        name: raw.name,
        gravity: raw.gravity.unwrap_or([0.0, 0.0, -9.81]),
        platform,
        legs,
        home: Home {
            position: raw.home.position,
            rpy_deg: raw.home.rpy_deg,
        },
        workspace: Workspace {
            translation: raw.workspace.translation,
            rotation_deg: raw.workspace.rotation_deg,
        },
    })
}

/// `u0`: the unit vector of `ez − (ez·s) s`, or of `ex − (ex·s) s` where `s`
/// is within 1e-6 of ±ez (geometry.md).
pub(super) fn zero_direction(s: [f64; 3]) -> [f64; 3] {
    let up = if norm(cross(s, [0.0, 0.0, 1.0])) < 1e-6 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    let along = dot(up, s);
    let v = [
        up[0] - along * s[0],
        up[1] - along * s[1],
        up[2] - along * s[2],
    ];
    normalize(v).unwrap_or(up)
}

pub(super) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub(super) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(super) fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// `a / |a|`, or `None` when `a` is too short to give a direction.
pub(super) fn normalize(a: [f64; 3]) -> Option<[f64; 3]> {
    let n = norm(a);
    (n > 1e-12 && n.is_finite()).then(|| a.map(|x| x / n))
}
