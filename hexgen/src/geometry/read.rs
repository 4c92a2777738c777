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
use super::{Actuator, Body, Geometry, GeometryError, Home, Leg, LegKind, Pus, Rus, Workspace};

/// Where the values that [`validate::at_home`] judges were written.
pub(super) struct Places {
    /// The `[home]` table.
    pub home: Place,
    pub legs: [LegPlaces; 6],
}

pub(super) struct LegPlaces {
    /// The `[[legs]]` entry itself.
    pub entry: Place,
    pub base: Place,
    pub platform: Place,
    /// The given `u_axis` (a RUS leg's `crank_axis`), or the leg's own line
    /// when it is the default.
    pub u_axis: Place,
    pub u_axis_given: bool,
    /// The stroke in effect (a RUS leg's `range_deg`): the leg's own, or
    /// the `[leg.actuator]` default.
    pub stroke: Place,
    /// The `rod_length` in effect (RUS, PUS), else the entry.
    pub rod_length: Place,
}

/// A kind as the file names it, before its keys are read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Ups,
    Rus,
    Pus,
}

impl Kind {
    const ALL: [Kind; 3] = [Kind::Ups, Kind::Rus, Kind::Pus];

    fn name(self) -> &'static str {
        match self {
            Kind::Ups => "UPS",
            Kind::Rus => "RUS",
            Kind::Pus => "PUS",
        }
    }

    /// The kinds a kind-specific key belongs to (`actuator.stroke` and
    /// `actuator.range_deg` for the actuator's table).
    fn owners(key: &str) -> &'static [Kind] {
        match key {
            "u_axis" | "actuator.stroke" => &[Kind::Ups, Kind::Pus],
            "cylinder" => &[Kind::Ups],
            "crank_axis" | "crank_zero" | "crank_length" | "crank" | "actuator.range_deg" => {
                &[Kind::Rus]
            }
            "slide_axis" | "slider" => &[Kind::Pus],
            "rod_length" | "branch" => &[Kind::Rus, Kind::Pus],
            _ => &Kind::ALL,
        }
    }
}

/// `"RUS and PUS"` for a list of kinds.
fn kind_names(kinds: &[Kind]) -> String {
    let names: Vec<&str> = kinds.iter().map(|k| k.name()).collect();
    names.join(" and ")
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
const LEG_TABLES: [&str; 6] = ["cylinder", "crank", "slider", "rod", "actuator", "u_joint"];
/// The keys of `[leg]` that are not tables.
const LEG_DEFAULT_KEYS: [&str; 3] = ["kind", "rod_length", "crank_length"];
/// The keys of one `[[legs]]` entry that are not tables.
const LEG_KEYS: [&str; 10] = [
    "kind",
    "base",
    "platform",
    "u_axis",
    "crank_axis",
    "crank_zero",
    "slide_axis",
    "crank_length",
    "rod_length",
    "branch",
];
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
    range_deg: Option<At<[f64; 2]>>,
}

/// The tables a leg may have: `[leg.*]` defaults or one leg's overrides.
#[derive(Default)]
struct LegTables {
    kind: Option<At<Kind>>,
    rod_length: Option<At<f64>>,
    crank_length: Option<At<f64>>,
    cylinder: BodyRaw,
    crank: BodyRaw,
    slider: BodyRaw,
    rod: BodyRaw,
    actuator: ActuatorRaw,
    u_joint_viscous: Option<At<[f64; 2]>>,
    /// The kind-specific keys and tables given here ([`Kind::owners`]).
    kind_keys: Vec<(&'static str, Place)>,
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
            let mut known = LEG_DEFAULT_KEYS.to_vec();
            known.extend(LEG_TABLES);
            table.allow(&known)?;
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
    // A kind-specific default that no leg's kind has is a mistake.
    for (key, place) in &defaults.kind_keys {
        let owners = Kind::owners(key);
        let used = legs.iter().any(|leg| owners.contains(&kind_of(&leg.kind)));
        if !used {
            return Err(root.source().refuse(
                place,
                format!(
                    "`{key}` is a key of {} legs, and no leg of this file is one",
                    kind_names(owners)
                ),
            ));
        }
    }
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
    let mut known = LEG_KEYS.to_vec();
    known.extend(LEG_TABLES);
    entry.allow(&known)?;
    let own = leg_tables(entry)?;
    let kind = match (&own.kind, &defaults.kind) {
        (Some(at), _) | (None, Some(at)) => at.value,
        (None, None) => Kind::Ups,
    };
    let name = &entry.place().key;
    for (key, place) in &own.kind_keys {
        let owners = Kind::owners(key);
        if !owners.contains(&kind) {
            return Err(source.refuse(
                place,
                format!(
                    "`{key}` is a key of {} legs; `{name}` is a {} leg",
                    kind_names(owners),
                    kind.name()
                ),
            ));
        }
    }
    let base = entry.required("base", entry.vector::<3>("base")?)?;
    let platform = entry.required("platform", entry.vector::<3>("platform")?)?;

    // A key missing from both the leg and the defaults is reported at the leg.
    let missing = |table: &str, key: &str| {
        let (path, default) = if table.is_empty() {
            (key.to_string(), "leg".to_string())
        } else {
            (format!("{table}.{key}"), format!("leg.{table}"))
        };
        let own = if table.is_empty() {
            name.clone()
        } else {
            format!("{name}.{table}")
        };
        source.refuse(
            &entry.place_of(&path),
            format!(
                "missing key `{key}` of a {} leg: neither `{own}` nor the default `{default}` gives it",
                kind.name()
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
    let rod = merged_body("rod", &own.rod, &defaults.rod)?;
    let (mine, theirs) = (&own.actuator, &defaults.actuator);
    let or_zero = |a, b| merge(a, b).unwrap_or(0.0);
    let (stroke_key, stroke) = if kind == Kind::Rus {
        (
            "range_deg",
            mine.range_deg.as_ref().or(theirs.range_deg.as_ref()),
        )
    } else {
        ("stroke", mine.stroke.as_ref().or(theirs.stroke.as_ref()))
    };
    let stroke = stroke.ok_or_else(|| missing("actuator", stroke_key))?;
    let actuator = Actuator {
        inertia: or_zero(&mine.inertia, &theirs.inertia),
        viscous: or_zero(&mine.viscous, &theirs.viscous),
        coulomb: or_zero(&mine.coulomb, &theirs.coulomb),
        stroke: if kind == Kind::Rus {
            stroke.value.map(f64::to_radians)
        } else {
            stroke.value
        },
    };
    let u_joint_viscous =
        merge(&own.u_joint_viscous, &defaults.u_joint_viscous).unwrap_or([0.0; 2]);
    let merged_length = |key: &str, mine: &Option<At<f64>>, theirs: &Option<At<f64>>| {
        mine.as_ref()
            .or(theirs.as_ref())
            .cloned()
            .ok_or_else(|| missing("", key))
    };
    let axis = |key: &str| -> Result<Option<At<[f64; 3]>>, GeometryError> {
        match entry.direction::<3>(key)? {
            Some(given) => {
                let value =
                    validate::unit_axis(given.value).map_err(|m| source.refuse(&given.place, m))?;
                Ok(Some(At {
                    value,
                    place: given.place,
                }))
            }
            None => Ok(None),
        }
    };
    let required_axis = |key: &str| {
        axis(key)?.ok_or_else(|| {
            source.refuse(
                &entry.place_of(key),
                format!(
                    "missing key `{key}` in table `{name}` (a {} leg)",
                    kind.name()
                ),
            )
        })
    };
    let branch = match entry.integer("branch")? {
        Some(at) => match at.value {
            1 => Some(1.0),
            -1 => Some(-1.0),
            other => {
                return Err(source.refuse(&at.place, format!("`branch` is 1 or -1, not {other}")));
            }
        },
        None => None,
    };
    let none = Body {
        mass: 0.0,
        com: [0.0; 3],
        inertia: [[0.0; 3]; 3],
    };

    let mut places = LegPlaces {
        entry: entry.place(),
        base: base.place.clone(),
        platform: platform.place.clone(),
        u_axis: entry.place_of("u_axis"),
        u_axis_given: false,
        stroke: stroke.place.clone(),
        rod_length: entry.place(),
    };
    let (u_axis, zero, cylinder, leg_kind) = match kind {
        Kind::Ups => {
            let u_axis = match axis("u_axis")? {
                Some(given) => {
                    (places.u_axis, places.u_axis_given) = (given.place, true);
                    given.value
                }
                None => validate::default_u_axis(base.value)
                    .map_err(|m| source.refuse(&places.u_axis, m))?,
            };
            let cylinder = merged_body("cylinder", &own.cylinder, &defaults.cylinder)?;
            (u_axis, zero_direction(u_axis), cylinder, LegKind::Ups)
        }
        Kind::Rus => {
            let crank_axis = required_axis("crank_axis")?;
            let crank_zero = required_axis("crank_zero")?;
            let crank_zero_value = validate::crank_zero(crank_axis.value, crank_zero.value)
                .map_err(|m| source.refuse(&crank_zero.place, m))?;
            (places.u_axis, places.u_axis_given) = (crank_axis.place.clone(), true);
            let crank_length =
                merged_length("crank_length", &own.crank_length, &defaults.crank_length)?;
            let rod_length = merged_length("rod_length", &own.rod_length, &defaults.rod_length)?;
            places.rod_length = rod_length.place;
            let rus = Rus {
                crank_axis: crank_axis.value,
                crank_zero: crank_zero_value,
                crank_length: crank_length.value,
                rod_length: rod_length.value,
                crank: merged_body("crank", &own.crank, &defaults.crank)?,
                branch: branch.unwrap_or(0.0),
            };
            (crank_axis.value, crank_zero_value, none, LegKind::Rus(rus))
        }
        Kind::Pus => {
            let slide_axis = required_axis("slide_axis")?;
            let u_axis = match axis("u_axis")? {
                Some(given) => {
                    (places.u_axis, places.u_axis_given) = (given.place, true);
                    given.value
                }
                None => validate::default_slider_u_axis(slide_axis.value)
                    .map_err(|m| source.refuse(&places.u_axis, m))?,
            };
            let rod_length = merged_length("rod_length", &own.rod_length, &defaults.rod_length)?;
            places.rod_length = rod_length.place;
            let pus = Pus {
                slide_axis: slide_axis.value,
                rod_length: rod_length.value,
                slider: merged_body("slider", &own.slider, &defaults.slider)?,
                branch: branch.unwrap_or(0.0),
            };
            (u_axis, zero_direction(u_axis), none, LegKind::Pus(pus))
        }
    };

    let leg = Leg {
        base: base.value,
        platform: platform.value,
        u_axis,
        zero_direction: zero,
        cylinder,
        rod,
        actuator,
        u_joint_viscous,
        kind: leg_kind,
    };
    Ok((leg, places))
}

/// The reader's kind of a resolved leg.
fn kind_of(kind: &LegKind) -> Kind {
    match kind {
        LegKind::Ups => Kind::Ups,
        LegKind::Rus(_) => Kind::Rus,
        LegKind::Pus(_) => Kind::Pus,
    }
}

/// One key merged: the leg's own value, else the default.
fn merge<T: Copy>(own: &Option<At<T>>, default: &Option<At<T>>) -> Option<T> {
    own.as_ref().or(default.as_ref()).map(|at| at.value)
}

/// The `kind`, the lengths and the `cylinder`, `crank`, `slider`, `rod`,
/// `actuator` and `u_joint` tables under `table` (`[leg]` or one leg).
fn leg_tables(table: &Table) -> Result<LegTables, GeometryError> {
    let source = table.source();
    let mut kind_keys = Vec::new();
    let mut body_at = |key: &'static str| -> Result<BodyRaw, GeometryError> {
        match table.table(key)? {
            Some(t) => {
                kind_keys.push((key, table.place_of(key)));
                body(&t)
            }
            None => Ok(BodyRaw::default()),
        }
    };
    let (cylinder, crank, slider) = (body_at("cylinder")?, body_at("crank")?, body_at("slider")?);
    let mut tables = LegTables {
        cylinder,
        crank,
        slider,
        rod: body_at("rod")?,
        ..LegTables::default()
    };
    if let Some(at) = table.string("kind")? {
        let kind = Kind::ALL
            .into_iter()
            .find(|k| k.name() == at.value)
            .ok_or_else(|| {
                source.refuse(
                    &at.place,
                    format!(
                        "unknown leg kind `{}`: expected \"UPS\", \"RUS\" or \"PUS\"",
                        at.value.escape_debug()
                    ),
                )
            })?;
        tables.kind = Some(At {
            value: kind,
            place: at.place,
        });
    }
    for (key, slot) in [
        ("rod_length", &mut tables.rod_length),
        ("crank_length", &mut tables.crank_length),
    ] {
        *slot = source.check(table.number(key)?, validate::positive_length)?;
    }
    for key in ["u_axis", "crank_axis", "crank_zero", "slide_axis", "branch"] {
        if table.has(key) {
            kind_keys.push((key, table.place_of(key)));
        }
    }
    for (key, given) in [
        ("rod_length", &tables.rod_length),
        ("crank_length", &tables.crank_length),
    ] {
        if let Some(at) = given {
            kind_keys.push((key, at.place.clone()));
        }
    }
    if let Some(t) = table.table("actuator")? {
        t.allow(&["inertia", "viscous", "coulomb", "stroke", "range_deg"])?;
        let number = |key, what| source.check(t.number(key)?, validate::non_negative(what));
        tables.actuator = ActuatorRaw {
            inertia: number("inertia", "actuator inertia")?,
            viscous: number("viscous", "viscous friction")?,
            coulomb: number("coulomb", "Coulomb friction")?,
            stroke: source.check(t.vector("stroke")?, validate::stroke)?,
            range_deg: source.check(t.vector("range_deg")?, validate::range_deg)?,
        };
        for (key, given) in [
            ("actuator.stroke", &tables.actuator.stroke),
            ("actuator.range_deg", &tables.actuator.range_deg),
        ] {
            if let Some(at) = given {
                kind_keys.push((key, at.place.clone()));
            }
        }
    }
    if let Some(t) = table.table("u_joint")? {
        t.allow(&["viscous"])?;
        tables.u_joint_viscous = source.check(
            t.vector("viscous")?,
            validate::each_non_negative("viscous friction"),
        )?;
    }
    tables.kind_keys = kind_keys;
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
