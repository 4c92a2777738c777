//! One JSON Lines input line of `hexgen eval`: parsed, checked, or refused with a reason.

use std::fmt;

use hexgen::ModelError;
use hexgen::model::Model;
use hexgen::numbers::{Block, Numbers};
use hexgen::state::{FkInput, Pose};
use serde::Deserialize;
use serde::de::{self, DeserializeSeed, IgnoredAny, MapAccess, Visitor};
use serde_json::Value;

/// Why a line got `{"error": …}` instead of an answer.
#[derive(Debug, PartialEq)]
pub enum LineError {
    Blank,
    NotUtf8,
    /// Not valid JSON (serde_json's message).
    InvalidJson(String),
    /// Valid JSON, but not an object.
    NotAnObject,
    MissingKeys(Vec<&'static str>),
    /// One key of a pair without the other.
    Unpaired {
        given: &'static str,
        missing: &'static str,
    },
    DuplicateKey(&'static str),
    /// A key holds something other than its numbers (`expected`, `found`).
    WrongShape {
        key: &'static str,
        expected: String,
        found: String,
    },
    /// The model refused the state (including `NonFinite`: a number such as
    /// `1e999` that overflows `f64`, which is how JSON spells infinity).
    Model(ModelError),
}

impl fmt::Display for LineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LineError::Blank => write!(f, "blank line"),
            LineError::NotUtf8 => write!(f, "the line is not UTF-8"),
            LineError::InvalidJson(message) => write!(f, "invalid JSON: {message}"),
            LineError::NotAnObject => write!(f, "the line is not a JSON object"),
            LineError::MissingKeys(keys) => {
                let s = if keys.len() > 1 { "s" } else { "" };
                let names: Vec<String> = keys.iter().map(|k| format!("\"{k}\"")).collect();
                write!(f, "missing key{s} {}", names.join(", "))
            }
            LineError::Unpaired { given, missing } => write!(
                f,
                "\"{given}\" without \"{missing}\": the guess is both or neither"
            ),
            LineError::DuplicateKey(key) => write!(f, "duplicate key \"{key}\""),
            LineError::WrongShape {
                key,
                expected,
                found,
            } => write!(f, "\"{key}\" must be {expected}, found {found}"),
            LineError::Model(error) => write!(f, "{error}"),
        }
    }
}

/// What a key holds: a block's shape (`eval.md`).
#[derive(Clone, Copy)]
struct Shape<'a>(&'a [usize]);

impl Shape<'_> {
    fn describe(self) -> String {
        match self.0 {
            [] => "a number".to_string(),
            [1] => "an array of 1 number".to_string(),
            [n] => format!("an array of {n} numbers"),
            [n, m] => format!("{n} rows of {m} numbers"),
            dims => format!("an array of shape {dims:?}"),
        }
    }

    /// The numbers of `value` (row by row), if it has this shape.
    fn numbers(self, value: &Value) -> Option<Vec<f64>> {
        match self.0.split_first() {
            None => value.as_f64().map(|x| vec![x]),
            Some((&n, inner)) => {
                let items = value.as_array().filter(|items| items.len() == n)?;
                let mut all = Vec::new();
                for item in items {
                    all.extend(Shape(inner).numbers(item)?);
                }
                Some(all)
            }
        }
    }
}

/// What `value` is, in a few words.
fn kind(value: &Value) -> String {
    match value {
        Value::Null => "null".into(),
        Value::Bool(_) => "a boolean".into(),
        Value::Number(_) => "a number".into(),
        Value::String(_) => "a string".into(),
        Value::Object(_) => "an object".into(),
        Value::Array(items) if items.len() == 1 => "an array of 1 item".into(),
        Value::Array(items) => format!("an array of {} items", items.len()),
    }
}

/// What was found instead of `shape`, for the message: the value, or the
/// first item (or row) that is wrong, counted from 1.
fn found(value: &Value, shape: Shape<'_>) -> String {
    let (Some(items), Some((&length, inner))) = (value.as_array(), shape.0.split_first()) else {
        return kind(value);
    };
    if items.len() != length {
        return kind(value);
    }
    let inner = Shape(inner);
    match items.iter().position(|item| inner.numbers(item).is_none()) {
        Some(k) if inner.0.is_empty() => {
            format!("an array whose item {} is {}", k + 1, kind(&items[k]))
        }
        Some(k) => format!(
            "{length} rows, row {} being {}",
            k + 1,
            found(&items[k], inner)
        ),
        None => kind(value),
    }
}

/// Parses an input line of model `M` (`eval.md`): its keys are the blocks
/// of `M`'s input struct, every one required.
pub fn parse<M: Model>(line: &str) -> Result<M::Input<f64>, LineError> {
    let blocks = M::Input::<f64>::block_list();
    let keys: Vec<(&'static str, Shape<'_>)> = blocks
        .iter()
        .map(|block: &Block| (block.key, Shape(&block.shape)))
        .collect();
    let values = numbers(line, &keys)?;
    Ok(M::Input::<f64>::from_numbers(values.into_iter().flatten())
        .unwrap_or_else(|| unreachable!("every key was read with its shape")))
}

/// `actuator_positions` (required), then the optional keys.
const FK_KEYS: [(&str, Shape<'static>); 5] = [
    ("actuator_positions", Shape(&[6])),
    ("actuator_rates", Shape(&[6])),
    ("actuator_accelerations", Shape(&[6])),
    ("guess_position", Shape(&[3])),
    ("guess_rotation", Shape(&[3, 3])),
];

/// Parses a forward kinematics input line (`eval.md`): `actuator_positions`
/// required, the rates and accelerations optional, the guess optional as a
/// pair. (Accelerations without rates are the engine's to refuse.)
pub fn fk(line: &str) -> Result<FkInput, LineError> {
    let values = present(line, &FK_KEYS)?;
    let [
        positions,
        rates,
        accelerations,
        guess_position,
        guess_rotation,
    ] = <[Option<Vec<f64>>; 5]>::try_from(values)
        .unwrap_or_else(|_| unreachable!("one value per key"));
    let positions = positions.ok_or(LineError::MissingKeys(vec![FK_KEYS[0].0]))?;
    let guess = match (guess_position, guess_rotation) {
        (Some(position), Some(r)) => Some(Pose {
            position: array(&position),
            rotation: [array(&r[0..3]), array(&r[3..6]), array(&r[6..9])],
        }),
        (None, None) => None,
        (Some(_), None) => return Err(unpaired(3, 4)),
        (None, Some(_)) => return Err(unpaired(4, 3)),
    };
    Ok(FkInput {
        actuator_positions: array(&positions),
        actuator_rates: rates.as_deref().map(array),
        actuator_accelerations: accelerations.as_deref().map(array),
        guess,
    })
}

fn unpaired(given: usize, missing: usize) -> LineError {
    LineError::Unpaired {
        given: FK_KEYS[given].0,
        missing: FK_KEYS[missing].0,
    }
}

/// The first `N` numbers (the shape was checked when parsing).
fn array<const N: usize>(numbers: &[f64]) -> [f64; N] {
    std::array::from_fn(|k| numbers[k])
}

/// The numbers of each of `keys`, in their order, every key required.
fn numbers(line: &str, keys: &[(&'static str, Shape<'_>)]) -> Result<Vec<Vec<f64>>, LineError> {
    let values = present(line, keys)?;
    let missing: Vec<&'static str> = keys
        .iter()
        .zip(&values)
        .filter(|(_, value)| value.is_none())
        .map(|((key, _), _)| *key)
        .collect();
    if missing.is_empty() {
        Ok(values.into_iter().flatten().collect())
    } else {
        Err(LineError::MissingKeys(missing))
    }
}

/// The numbers of each of `keys` that the line has, in their order. Other
/// keys are ignored.
fn present(
    line: &str,
    keys: &[(&'static str, Shape<'_>)],
) -> Result<Vec<Option<Vec<f64>>>, LineError> {
    if line.trim().is_empty() {
        return Err(LineError::Blank);
    }
    if !line.trim_start().starts_with('{') {
        return Err(not_an_object(line));
    }
    let (mut problem, mut stopped) = (None, None);
    let seed = LineSeed {
        keys,
        problem: &mut problem,
        stopped: &mut stopped,
    };
    let mut deserializer = serde_json::Deserializer::from_str(line);
    let parsed = seed
        .deserialize(&mut deserializer)
        .and_then(|values| deserializer.end().map(|()| values));
    match (parsed, stopped, problem) {
        // Where the visitor had to stop (an overflowing number), serde_json's
        // error only carries the way out; the reason is in `stopped`.
        (Err(_), Some(reason), _) => Err(reason),
        (Err(error), None, _) if error.classify() == serde_json::error::Category::Data => {
            Err(LineError::NotAnObject)
        }
        (Err(error), None, _) => Err(LineError::InvalidJson(error.to_string())),
        (Ok(_), _, Some(problem)) => Err(problem),
        (Ok(values), _, None) => Ok(values),
    }
}

/// Why a line that does not open an object is refused: valid JSON that is
/// not an object, or not JSON. Skimmed without reading its numbers, so
/// that a number too large for f64 (valid JSON, which serde_json's typed
/// parse calls a syntax error) is not mistaken for invalid JSON.
fn not_an_object(line: &str) -> LineError {
    let mut deserializer = serde_json::Deserializer::from_str(line);
    match IgnoredAny::deserialize(&mut deserializer).and_then(|_| deserializer.end()) {
        Ok(()) => LineError::NotAnObject,
        Err(error) => LineError::InvalidJson(error.to_string()),
    }
}

/// Reads the top-level object key by key, so that a problem is pinned to
/// its key: serde_json refuses a number that overflows `f64` while lexing,
/// before any typed value exists, and only the key being read can name it.
struct LineSeed<'a> {
    keys: &'a [(&'static str, Shape<'a>)],
    /// The first problem found in a line that parsed to its end.
    problem: &'a mut Option<LineError>,
    /// Why the visitor stopped parsing, if it did.
    stopped: &'a mut Option<LineError>,
}

impl<'de> DeserializeSeed<'de> for LineSeed<'_> {
    type Value = Vec<Option<Vec<f64>>>;

    fn deserialize<D: de::Deserializer<'de>>(
        self,
        deserializer: D,
    ) -> Result<Self::Value, D::Error> {
        deserializer.deserialize_map(self)
    }
}

impl<'de> Visitor<'de> for LineSeed<'_> {
    type Value = Vec<Option<Vec<f64>>>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "a JSON object")
    }

    fn visit_map<M: MapAccess<'de>>(self, mut map: M) -> Result<Self::Value, M::Error> {
        let mut values: Vec<Option<Vec<f64>>> = vec![None; self.keys.len()];
        while let Some(key) = map.next_key::<String>()? {
            let Some(index) = self.keys.iter().position(|(k, _)| *k == key) else {
                map.next_value::<IgnoredAny>()?; // extra keys are ignored, unparsed
                continue;
            };
            let (name, shape) = self.keys[index];
            let value = match map.next_value::<Value>() {
                Ok(value) => value,
                Err(error) => {
                    // serde_json reports an f64 overflow as "number out of
                    // range"; its error type exposes no finer code.
                    if error.to_string().starts_with("number out of range") {
                        *self.stopped =
                            Some(LineError::Model(ModelError::NonFinite { what: name }));
                    }
                    return Err(error);
                }
            };
            if values[index].is_some() {
                self.problem.get_or_insert(LineError::DuplicateKey(name));
                continue;
            }
            match shape.numbers(&value) {
                Some(numbers) => values[index] = Some(numbers),
                None => {
                    self.problem.get_or_insert(LineError::WrongShape {
                        key: name,
                        expected: shape.describe(),
                        found: found(&value, shape),
                    });
                    // Keep a placeholder so the key does not also count as missing.
                    values[index] = Some(Vec::new());
                }
            }
        }
        Ok(values)
    }
}
