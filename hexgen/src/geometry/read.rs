//! From TOML text to a [`Geometry`]: the file's layout walked table by table,
//! then the `[leg.*]` defaults merged key by key under each `[[legs]]` entry.
//!
//! Every value is read through [`Table`], which refuses unknown keys (before
//! missing ones, since a misspelt key is the likelier mistake), wrong types
//! and non-finite numbers, and keeps each value's key and line for later
//! refusals. An inline `inertia = { .. }` is one value: given in a leg, it
//! replaces the default tensor whole.

use toml::de::DeTable;

use super::spanned::{At, Place, Source, Table};
use super::validate;
use super::vector::{cross, normalize};
use super::{Actuator, Body, Geometry, GeometryError, Home, Leg, Workspace};

/// Where the values that [`validate::at_home`] judges were written.
pub(super) struct Places {
    /// The `[home]` table.
    pub home: Place,
    pub legs: [LegPlaces; 6],
}

pub(super) struct LegPlaces {
    pub base: Place,
    pub platform: Place,
    /// The given `u_axis`, or the leg's own line when it is the default.
    pub u_axis: Place,
    pub u_axis_given: bool,
    /// The stroke in effect: the leg's own, or the `[leg.actuator]` default.
    pub stroke: Place,
}

const TOP_LEVEL: [&str; 7] = [
    "name",
    "gravity",
    "platform",
    "leg",
    "legs",
    "home",
    "workspace",
];
const LEG_TABLES: [&str; 4] = ["cylinder", "rod", "actuator", "u_joint"];
const DEFAULT_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// A body as one table gives it; a missing key may come from a default.
#[derive(Default)]
struct BodyRaw {
    mass: Option<At<f64>>,
    com: Option<At<[f64; 3]>>,
    inertia: Option<At<[[f64; 3]; 3]>>,
}

#[derive(Default)]
struct ActuatorRaw {
    inertia: Option<At<f64>>,
    viscous: Option<At<f64>>,
    coulomb: Option<At<f64>>,
    stroke: Option<At<[f64; 2]>>,
}

/// The tables a leg may have: `[leg.*]` defaults or one leg's overrides.
#[derive(Default)]
struct LegTables {
    cylinder: BodyRaw,
    rod: BodyRaw,
    actuator: ActuatorRaw,
    u_joint_viscous: Option<At<[f64; 2]>>,
}

pub(super) fn read(src: &str, source: &Source) -> Result<(Geometry, Places), GeometryError> {
    let document = DeTable::parse(src).map_err(|e| {
        let line = e.span().map(|span| source.line(span.start));
        let message = e.message().lines().next().unwrap_or("invalid TOML");
        source.refuse_file(line, format!("not valid TOML: {message}"))
    })?;
    let root = Table::root(source, document.get_ref());
    if root.is_empty() {
        return Err(source.refuse_file(
            None,
            "the file is empty: a geometry needs `name`, `[platform]`, `[[legs]]`, `[home]` and `[workspace]`",
        ));
    }
    root.allow(&TOP_LEVEL)?;

    let name = root.required(
        "name",
        source.check(root.string("name")?, |n| validate::name(n))?,
    )?;
    let gravity = root
        .vector::<3>("gravity")?
        .map_or(DEFAULT_GRAVITY, |g| g.value);
    let platform = platform(&root)?;
    let defaults = match root.table("leg")? {
        Some(table) => {
            table.allow(&LEG_TABLES)?;
            leg_tables(&table)?
        }
        None => LegTables::default(),
    };
    let (legs, leg_places) = legs(&root, &defaults)?;
    let (home, home_place) = home(&root)?;
    let workspace = workspace(&root)?;

    let geometry = Geometry {
        name: name.value,
        gravity,
        platform,
        legs,
        home,
        workspace,
    };
    let places = Places {
        home: home_place,
        legs: leg_places,
    };
    Ok((geometry, places))
}

fn platform(root: &Table) -> Result<Body, GeometryError> {
    let table = root.required("platform", root.table("platform")?)?;
    let raw = body(&table)?;
    Ok(Body {
        mass: table.required("mass", raw.mass)?.value,
        com: table.required("com", raw.com)?.value,
        inertia: table.required("inertia", raw.inertia)?.value,
    })
}

/// Exactly six `[[legs]]` entries, merged with the defaults, in file order.
fn legs(root: &Table, defaults: &LegTables) -> Result<([Leg; 6], [LegPlaces; 6]), GeometryError> {
    let entries = root.required("legs", root.tables("legs")?)?;
    let entries: [Table; 6] = entries.try_into().map_err(|entries: Vec<Table>| {
        // Too many: point at the seventh entry; too few: at the first.
        let line = match entries.get(6) {
            Some(seventh) => seventh.place().line,
            None => root.place_of("legs").line,
        };
        let place = Place {
            key: "legs".into(),
            line,
        };
        root.source().refuse(
            &place,
            format!(
                "a hexapod has exactly six `[[legs]]` entries, this file has {}",
                entries.len()
            ),
        )
    })?;
    let [e1, e2, e3, e4, e5, e6] = &entries;
    let merged = [
        leg(e1, defaults)?,
        leg(e2, defaults)?,
        leg(e3, defaults)?,
        leg(e4, defaults)?,
        leg(e5, defaults)?,
        leg(e6, defaults)?,
    ];
    let legs = merged.each_ref().map(|(leg, _)| *leg);
    Ok((legs, merged.map(|(_, place)| place)))
}

fn home(root: &Table) -> Result<(Home, Place), GeometryError> {
    let table = root.required("home", root.table("home")?)?;
    table.allow(&["position", "rpy_deg"])?;
    let home = Home {
        position: table.required("position", table.vector("position")?)?.value,
        rpy_deg: table.required("rpy_deg", table.vector("rpy_deg")?)?.value,
    };
    Ok((home, table.place()))
}

fn workspace(root: &Table) -> Result<Workspace, GeometryError> {
    let table = root.required("workspace", root.table("workspace")?)?;
    table.allow(&["translation", "rotation_deg"])?;
    let half_width = |key: &str| {
        let value = table.source().check(
            table.vector::<3>(key)?,
            validate::each_non_negative("workspace half-width"),
        )?;
        table.required(key, value).map(|at| at.value)
    };
    Ok(Workspace {
        translation: half_width("translation")?,
        rotation_deg: half_width("rotation_deg")?,
    })
}

/// One `[[legs]]` entry with the defaults merged in.
fn leg(entry: &Table, defaults: &LegTables) -> Result<(Leg, LegPlaces), GeometryError> {
    let source = entry.source();
    let mut known = vec!["base", "platform", "u_axis"];
    known.extend(LEG_TABLES);
    entry.allow(&known)?;
    let base = entry.required("base", entry.vector::<3>("base")?)?;
    let platform = entry.required("platform", entry.vector::<3>("platform")?)?;
    let (u_axis, u_axis_place, u_axis_given) = match entry.direction::<3>("u_axis")? {
        Some(given) => {
            let axis =
                validate::unit_axis(given.value).map_err(|m| source.refuse(&given.place, m))?;
            (axis, given.place, true)
        }
        None => {
            let place = entry.place_of("u_axis");
            let axis =
                validate::default_u_axis(base.value).map_err(|m| source.refuse(&place, m))?;
            (axis, place, false)
        }
    };
    let own = leg_tables(entry)?;

    // A key missing from both the leg and the defaults is reported at the leg.
    let missing = |table: &str, key: &str| {
        source.refuse(
            &entry.place_of(&format!("{table}.{key}")),
            format!(
                "missing key `{key}`: neither `{}.{table}` nor the default `leg.{table}` gives it",
                entry.place().key
            ),
        )
    };
    let merged_body = |table: &str, own: &BodyRaw, default: &BodyRaw| {
        Ok::<_, GeometryError>(Body {
            mass: merge(&own.mass, &default.mass).ok_or_else(|| missing(table, "mass"))?,
            com: merge(&own.com, &default.com).ok_or_else(|| missing(table, "com"))?,
            inertia: merge(&own.inertia, &default.inertia)
                .ok_or_else(|| missing(table, "inertia"))?,
        })
    };
    let cylinder = merged_body("cylinder", &own.cylinder, &defaults.cylinder)?;
    let rod = merged_body("rod", &own.rod, &defaults.rod)?;
    let (mine, theirs) = (&own.actuator, &defaults.actuator);
    let or_zero = |a, b| merge(a, b).unwrap_or(0.0);
    let stroke = mine
        .stroke
        .as_ref()
        .or(theirs.stroke.as_ref())
        .ok_or_else(|| missing("actuator", "stroke"))?;
    let actuator = Actuator {
        inertia: or_zero(&mine.inertia, &theirs.inertia),
        viscous: or_zero(&mine.viscous, &theirs.viscous),
        coulomb: or_zero(&mine.coulomb, &theirs.coulomb),
        stroke: stroke.value,
    };
    let u_joint_viscous =
        merge(&own.u_joint_viscous, &defaults.u_joint_viscous).unwrap_or([0.0; 2]);

    let leg = Leg {
        base: base.value,
        platform: platform.value,
        u_axis,
        zero_direction: zero_direction(u_axis),
        cylinder,
        rod,
        actuator,
        u_joint_viscous,
    };
    let places = LegPlaces {
        base: base.place,
        platform: platform.place,
        u_axis: u_axis_place,
        u_axis_given,
        stroke: stroke.place.clone(),
    };
    Ok((leg, places))
}

/// One key merged: the leg's own value, else the default.
fn merge<T: Copy>(own: &Option<At<T>>, default: &Option<At<T>>) -> Option<T> {
    own.as_ref().or(default.as_ref()).map(|at| at.value)
}

/// The `cylinder`, `rod`, `actuator` and `u_joint` tables under `table`.
fn leg_tables(table: &Table) -> Result<LegTables, GeometryError> {
    let source = table.source();
    let body_at = |key| -> Result<BodyRaw, GeometryError> {
        match table.table(key)? {
            Some(t) => body(&t),
            None => Ok(BodyRaw::default()),
        }
    };
    let mut tables = LegTables {
        cylinder: body_at("cylinder")?,
        rod: body_at("rod")?,
        ..LegTables::default()
    };
    if let Some(t) = table.table("actuator")? {
        t.allow(&["inertia", "viscous", "coulomb", "stroke"])?;
        let number = |key, what| source.check(t.number(key)?, validate::non_negative(what));
        tables.actuator = ActuatorRaw {
            inertia: number("inertia", "actuator inertia")?,
            viscous: number("viscous", "viscous friction")?,
            coulomb: number("coulomb", "Coulomb friction")?,
            stroke: source.check(t.vector("stroke")?, validate::stroke)?,
        };
    }
    if let Some(t) = table.table("u_joint")? {
        t.allow(&["viscous"])?;
        tables.u_joint_viscous = source.check(
            t.vector("viscous")?,
            validate::each_non_negative("viscous friction"),
        )?;
    }
    Ok(tables)
}

/// One body table; each value checked where it is written.
fn body(table: &Table) -> Result<BodyRaw, GeometryError> {
    let source = table.source();
    table.allow(&["mass", "com", "inertia"])?;
    let inertia = match table.table("inertia")? {
        Some(t) => Some(inertia(&t)?),
        None => None,
    };
    Ok(BodyRaw {
        mass: source.check(table.number("mass")?, validate::mass)?,
        com: table.vector("com")?,
        inertia: source.check(inertia, validate::inertia)?,
    })
}

/// An `inertia = { xx, yy, zz, xy, xz, yz }` table as the full tensor.
fn inertia(table: &Table) -> Result<At<[[f64; 3]; 3]>, GeometryError> {
    table.allow(&["xx", "yy", "zz", "xy", "xz", "yz"])?;
    let moment = |key| table.required(key, table.number(key)?).map(|at| at.value);
    let product = |key| table.number(key).map(|at| at.map_or(0.0, |at| at.value));
    let (xx, yy, zz) = (moment("xx")?, moment("yy")?, moment("zz")?);
    let (xy, xz, yz) = (product("xy")?, product("xz")?, product("yz")?);
    Ok(At {
        value: [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]],
        place: table.place(),
    })
}

/// `u0`: the unit vector of `ez − (ez·s) s`, or of `ex − (ex·s) s` where `s`
/// is within 1e-6 of ±ez (`|s × ez| < 1e-6`, geometry.md).
pub(super) fn zero_direction(s: [f64; 3]) -> [f64; 3] {
    let ez = [0.0, 0.0, 1.0];
    let up = if normalize(cross(s, ez), 1e-6).is_none() {
        [1.0, 0.0, 0.0]
    } else {
        ez
    };
    // `up − (up·s) s` written as `s × (up × s)` (s is unit): the same vector
    // without the cancellation in `1 − s_z²` that left it 1e-11 off
    // orthogonal to `s` for an `s` a few 1e-6 from ez.
    let v = cross(s, cross(up, s));
    // |v| = |s × up| ≥ 1e-6 on either branch, so this never falls back.
    normalize(v, 0.0).unwrap_or(up)
}
