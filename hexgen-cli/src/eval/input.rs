//! One JSON Lines input line of `hexgen eval`: parsed, checked, or refused with a reason.

use std::fmt;

use hexgen::ModelError;
use hexgen::state::{DdmInput, IdmInput, PlatformAcceleration, PlatformState};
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
    DuplicateKey(&'static str),
    /// A key holds something other than its numbers (`expected`, `found`).
    WrongShape {
        key: &'static str,
        expected: &'static str,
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

/// What a key holds.
#[derive(Clone, Copy)]
enum Shape {
    /// An array of this many numbers.
    Numbers(usize),
    /// Three rows of three numbers.
    Rows3,
}

impl Shape {
    fn describe(self) -> &'static str {
        match self {
            Shape::Numbers(3) => "an array of 3 numbers",
            Shape::Numbers(6) => "an array of 6 numbers",
            Shape::Numbers(_) => "an array of numbers",
            Shape::Rows3 => "3 rows of 3 numbers",
        }
    }

    /// The numbers of `value` (row by row), if it has this shape.
    fn numbers(self, value: &Value) -> Option<Vec<f64>> {
        let numbers = |value: &Value, n: usize| -> Option<Vec<f64>> {
            let items = value.as_array().filter(|items| items.len() == n)?;
            items.iter().map(Value::as_f64).collect()
        };
        match self {
            Shape::Numbers(n) => numbers(value, n),
            Shape::Rows3 => {
                let rows = value.as_array().filter(|rows| rows.len() == 3)?;
                let mut all = Vec::with_capacity(9);
                for row in rows {
                    all.extend(numbers(row, 3)?);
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
fn found(value: &Value, shape: Shape) -> String {
    let Some(items) = value.as_array() else {
        return kind(value);
    };
    let (length, numbers) = match shape {
        Shape::Numbers(n) => (n, true),
        Shape::Rows3 => (3, false),
    };
    if items.len() != length {
        return kind(value);
    }
    let wrong = |item: &Value| {
        if numbers {
            !item.is_number()
        } else {
            Shape::Numbers(3).numbers(item).is_none()
        }
    };
    match items.iter().position(wrong) {
        Some(k) if numbers => format!("an array whose item {} is {}", k + 1, kind(&items[k])),
        Some(k) => format!(
            "3 rows, row {} being {}",
            k + 1,
            found(&items[k], Shape::Numbers(3))
        ),
        None => kind(value),
    }
}

const STATE_KEYS: [(&str, Shape); 4] = [
    ("position", Shape::Numbers(3)),
    ("rotation", Shape::Rows3),
    ("velocity", Shape::Numbers(3)),
    ("angular_velocity", Shape::Numbers(3)),
];
const ACCELERATION_KEYS: [(&str, Shape); 2] = [
    ("acceleration", Shape::Numbers(3)),
    ("angular_acceleration", Shape::Numbers(3)),
];
const FORCES_KEY: (&str, Shape) = ("forces", Shape::Numbers(6));

/// Parses an IDM input line (`eval.md`).
pub fn idm(line: &str) -> Result<IdmInput, LineError> {
    let keys = [STATE_KEYS.as_slice(), &ACCELERATION_KEYS].concat();
    let values = parse(line, &keys)?;
    Ok(IdmInput {
        state: state(&values),
        accel: PlatformAcceleration {
            acceleration: array(&values[4]),
            angular_acceleration: array(&values[5]),
        },
    })
}

/// Parses a DDM input line (`eval.md`).
pub fn ddm(line: &str) -> Result<DdmInput, LineError> {
    let keys = [STATE_KEYS.as_slice(), &[FORCES_KEY]].concat();
    let values = parse(line, &keys)?;
    Ok(DdmInput {
        state: state(&values),
        forces: array(&values[4]),
    })
}

/// The first `N` numbers (the shape was checked when parsing).
fn array<const N: usize>(numbers: &[f64]) -> [f64; N] {
    std::array::from_fn(|k| numbers[k])
}

fn state(values: &[Vec<f64>]) -> PlatformState {
    let r = &values[1];
    PlatformState {
        position: array(&values[0]),
        rotation: [array(&r[0..3]), array(&r[3..6]), array(&r[6..9])],
        velocity: array(&values[2]),
        angular_velocity: array(&values[3]),
    }
}

/// The numbers of each of `keys`, in their order. Other keys are ignored.
fn parse(line: &str, keys: &[(&'static str, Shape)]) -> Result<Vec<Vec<f64>>, LineError> {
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
        (Ok(values), _, None) => {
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
    keys: &'a [(&'static str, Shape)],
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
