//! Typed look-ups in the parsed TOML tree that name each key and its line.
//!
//! The file is parsed once into toml's spanned tree ([`DeTable`]); every
//! value read through a [`Table`] comes back as an [`At`], which remembers
//! the dotted key (`legs[3].rod.mass`, legs counted from 1) and the line it
//! was written on, so that a check made long after parsing (a negative mass,
//! a home pose out of stroke) still points at the right place in the file.

use toml::Spanned;
use toml::de::{DeTable, DeValue};

use super::{GeometryError, validate};

/// The text being read: its name in messages, and where its lines start.
pub(super) struct Source<'s> {
    origin: &'s str,
    line_starts: Vec<usize>,
}

impl<'s> Source<'s> {
    pub(super) fn new(src: &str, origin: &'s str) -> Self {
        let newlines = src.match_indices('\n').map(|(at, _)| at + 1);
        Source {
            origin,
            line_starts: std::iter::once(0).chain(newlines).collect(),
        }
    }

    /// The 1-based line holding byte `offset`.
    pub(super) fn line(&self, offset: usize) -> usize {
        self.line_starts.partition_point(|&start| start <= offset)
    }

    /// A refusal at `place`.
    pub(super) fn refuse(&self, place: &Place, message: impl Into<String>) -> GeometryError {
        GeometryError::new(self.origin, Some(place.key.clone()), place.line, message)
    }

    /// A refusal that belongs to no key (a syntax error, an empty file).
    pub(super) fn refuse_file(
        &self,
        line: Option<usize>,
        message: impl Into<String>,
    ) -> GeometryError {
        GeometryError::new(self.origin, None, line, message)
    }

    /// Applies a physical `rule` to a value, refusing it where it was written.
    pub(super) fn check<T>(
        &self,
        at: Option<At<T>>,
        rule: impl Fn(&T) -> Result<(), String>,
    ) -> Result<Option<At<T>>, GeometryError> {
        if let Some(at) = &at {
            rule(&at.value).map_err(|message| self.refuse(&at.place, message))?;
        }
        Ok(at)
    }
}

/// Where something was written: its dotted key and, when known, its line.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Place {
    pub key: String,
    pub line: Option<usize>,
}

/// A value and the place it was written.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct At<T> {
    pub value: T,
    pub place: Place,
}

/// One TOML table (a `[header]` table, an inline `{ .. }` table, an entry of
/// an array of tables, or the whole file) with the path that leads to it.
pub(super) struct Table<'a, 'i> {
    source: &'a Source<'a>,
    /// Dotted path of the table itself; empty for the top level.
    path: String,
    /// Line of its header (or opening brace); `None` for the top level.
    line: Option<usize>,
    entries: &'a DeTable<'i>,
}

impl<'a, 'i> Table<'a, 'i> {
    /// The top level of the file.
    pub(super) fn root(source: &'a Source<'a>, entries: &'a DeTable<'i>) -> Self {
        Table {
            source,
            path: String::new(),
            line: None,
            entries,
        }
    }

    pub(super) fn source(&self) -> &'a Source<'a> {
        self.source
    }

    pub(super) fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The table itself as a place (for refusals about the table as a whole).
    pub(super) fn place(&self) -> Place {
        Place {
            key: self.path.clone(),
            line: self.line,
        }
    }

    /// The place of `key` in this table, whether or not it is written: a
    /// missing key is reported at the table's own line.
    pub(super) fn place_of(&self, key: &str) -> Place {
        Place {
            key: self.key_path(key),
            line: self.get(key).map_or(self.line, |v| Some(self.line_of(v))),
        }
    }

    /// Refuses the first key (in file order) that is not in `known`.
    pub(super) fn allow(&self, known: &[&str]) -> Result<(), GeometryError> {
        let unknown = self
            .entries
            .keys()
            .filter(|key| !known.contains(&key.get_ref().as_ref()))
            .min_by_key(|key| key.span().start);
        match unknown {
            None => Ok(()),
            Some(key) => {
                // The file's own key, quoted where TOML would quote it.
                let name = toml_key(key.get_ref());
                let place = Place {
                    key: self.key_path(&name),
                    line: Some(self.source.line(key.span().start)),
                };
                let expected = known
                    .iter()
                    .map(|k| format!("`{k}`"))
                    .collect::<Vec<_>>()
                    .join(", ");
                Err(self.source.refuse(
                    &place,
                    format!(
                        "unknown key `{name}` {} (expected one of {expected})",
                        self.describe()
                    ),
                ))
            }
        }
    }

    /// The refusal for a required `key` that this table does not give.
    pub(super) fn missing(&self, key: &str) -> GeometryError {
        self.source.refuse(
            &self.place_of(key),
            format!("missing key `{key}` {}", self.describe()),
        )
    }

    /// `value`, or the refusal for a missing `key`.
    pub(super) fn required<T>(&self, key: &str, value: Option<T>) -> Result<T, GeometryError> {
        value.ok_or_else(|| self.missing(key))
    }

    /// A number (TOML float or integer), refused if not finite or out of
    /// the range the models compute in ([`validate::magnitude`]).
    pub(super) fn number(&self, key: &str) -> Result<Option<At<f64>>, GeometryError> {
        let Some(value) = self.get(key) else {
            return Ok(None);
        };
        let place = self.place_of(key);
        let number = to_number(value.get_ref())
            .and_then(|x| validate::magnitude(x).map(|()| x))
            .map_err(|problem| self.source.refuse(&place, problem))?;
        Ok(Some(At {
            value: number,
            place,
        }))
    }

    /// A TOML integer (not a float), refused if out of range.
    pub(super) fn integer(&self, key: &str) -> Result<Option<At<i64>>, GeometryError> {
        let Some(value) = self.get(key) else {
            return Ok(None);
        };
        let place = self.place_of(key);
        match value.get_ref() {
            DeValue::Integer(integer) => {
                let parsed =
                    i64::from_str_radix(integer.as_str(), integer.radix()).map_err(|_| {
                        self.source.refuse(
                            &place,
                            format!(
                                "`{}` is not a valid integer",
                                printable(&integer.to_string())
                            ),
                        )
                    })?;
                Ok(Some(At {
                    value: parsed,
                    place,
                }))
            }
            other => Err(self.source.refuse(
                &place,
                format!("wrong type: expected an integer, found {}", a_type(other)),
            )),
        }
    }

    /// An array of exactly `N` numbers, each refused as [`Table::number`] refuses.
    pub(super) fn vector<const N: usize>(
        &self,
        key: &str,
    ) -> Result<Option<At<[f64; N]>>, GeometryError> {
        self.array(key, validate::magnitude)
    }

    /// An array of exactly `N` numbers that gives a direction: only its
    /// non-finite numbers are refused, since its length does not matter.
    pub(super) fn direction<const N: usize>(
        &self,
        key: &str,
    ) -> Result<Option<At<[f64; N]>>, GeometryError> {
        self.array(key, |_| Ok(()))
    }

    /// An array of exactly `N` finite numbers, each passing `rule`.
    fn array<const N: usize>(
        &self,
        key: &str,
        rule: fn(f64) -> Result<(), String>,
    ) -> Result<Option<At<[f64; N]>>, GeometryError> {
        let Some(value) = self.get(key) else {
            return Ok(None);
        };
        let place = self.place_of(key);
        let refuse = |message: String| self.source.refuse(&place, message);
        let DeValue::Array(items) = value.get_ref() else {
            return Err(refuse(format!(
                "wrong type: expected an array of {N} numbers, found {}",
                a_type(value.get_ref())
            )));
        };
        if items.len() != N {
            return Err(refuse(format!(
                "wrong length: expected an array of {N} numbers, found {} element{}",
                items.len(),
                if items.len() == 1 { "" } else { "s" }
            )));
        }
        let numbers = items
            .iter()
            .enumerate()
            .map(|(n, item)| {
                to_number(item.get_ref())
                    .and_then(|x| rule(x).map(|()| x))
                    .map_err(|problem| refuse(format!("element {}: {problem}", n + 1)))
            })
            .collect::<Result<Vec<f64>, _>>()?;
        let value = <[f64; N]>::try_from(numbers).map_err(|_| refuse("wrong length".into()))?;
        Ok(Some(At { value, place }))
    }

    /// A string.
    pub(super) fn string(&self, key: &str) -> Result<Option<At<String>>, GeometryError> {
        let Some(value) = self.get(key) else {
            return Ok(None);
        };
        let place = self.place_of(key);
        match value.get_ref() {
            DeValue::String(text) => Ok(Some(At {
                value: text.to_string(),
                place,
            })),
            other => Err(self.source.refuse(
                &place,
                format!("wrong type: expected a string, found {}", a_type(other)),
            )),
        }
    }

    /// A sub-table (`[path.key]` or `key = { .. }`).
    pub(super) fn table(&self, key: &str) -> Result<Option<Table<'a, 'i>>, GeometryError> {
        let Some(value) = self.get(key) else {
            return Ok(None);
        };
        match value.get_ref() {
            DeValue::Table(entries) => Ok(Some(Table {
                source: self.source,
                path: self.key_path(key),
                line: Some(self.line_of(value)),
                entries,
            })),
            other => Err(self.source.refuse(
                &self.place_of(key),
                format!("wrong type: expected a table, found {}", a_type(other)),
            )),
        }
    }

    /// An array of tables (`[[path.key]]` entries, or an array of inline
    /// tables); entry n is the table `key[n]`, counted from 1.
    pub(super) fn tables(&self, key: &str) -> Result<Option<Vec<Table<'a, 'i>>>, GeometryError> {
        let Some(value) = self.get(key) else {
            return Ok(None);
        };
        let wrong = |found: String| {
            self.source.refuse(
                &self.place_of(key),
                format!("wrong type: expected an array of tables (`[[{key}]]`), found {found}"),
            )
        };
        let DeValue::Array(items) = value.get_ref() else {
            return Err(wrong(a_type(value.get_ref()).into()));
        };
        items
            .iter()
            .enumerate()
            .map(|(n, item)| match item.get_ref() {
                DeValue::Table(entries) => Ok(Table {
                    source: self.source,
                    path: format!("{}[{}]", self.key_path(key), n + 1),
                    line: Some(self.line_of(item)),
                    entries,
                }),
                other => Err(wrong(format!("{} as element {}", a_type(other), n + 1))),
            })
            .collect::<Result<Vec<_>, _>>()
            .map(Some)
    }

    /// Whether the table gives `key`.
    pub(super) fn has(&self, key: &str) -> bool {
        self.get(key).is_some()
    }

    fn get(&self, key: &str) -> Option<&'a Spanned<DeValue<'i>>> {
        self.entries.get(key)
    }

    fn line_of(&self, value: &Spanned<DeValue<'_>>) -> usize {
        self.source.line(value.span().start)
    }

    fn key_path(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    /// How messages name this table.
    fn describe(&self) -> String {
        if self.path.is_empty() {
            "at the top level of the file".into()
        } else {
            format!("in table `{}`", self.path)
        }
    }
}

/// A key as TOML writes it: bare where it may be, else quoted with its
/// control characters escaped, so that a message names `""`, `"a.b"` or
/// `"x\u001B"` unambiguously (and prints no raw control character).
fn toml_key(key: &str) -> String {
    let bare = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-';
    if !key.is_empty() && key.chars().all(bare) {
        return key.to_string();
    }
    let escaped = key.replace('\\', "\\\\").replace('"', "\\\"");
    format!("\"{}\"", printable(&escaped))
}

/// `text` with its control characters written as `\uXXXX`: what a message
/// quotes of the file stays one clean line.
fn printable(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_control() {
            out.push_str(&format!("\\u{:04X}", u32::from(c)));
        } else {
            out.push(c);
        }
    }
    out
}

/// A TOML float or integer as a finite `f64`, or what is wrong with it.
fn to_number(value: &DeValue<'_>) -> Result<f64, String> {
    let number = match value {
        DeValue::Float(float) => float
            .as_str()
            .parse::<f64>()
            .map_err(|_| format!("`{}` is not a number", printable(float.as_str())))?,
        DeValue::Integer(integer) => {
            let text = integer.as_str();
            i64::from_str_radix(text, integer.radix()).map_err(|_| {
                // toml lets through some malformed decimals (`1_0r` reads
                // as the integer "10r"): only digits can be out of range.
                let digits = text.strip_prefix(['+', '-']).unwrap_or(text);
                if !digits.is_empty() && digits.chars().all(|c| c.is_digit(integer.radix())) {
                    format!("integer `{integer}` is out of range")
                } else {
                    format!(
                        "`{}` is not a valid integer",
                        printable(&integer.to_string())
                    )
                }
            })? as f64
        }
        other => {
            return Err(format!(
                "wrong type: expected a number, found {}",
                a_type(other)
            ));
        }
    };
    if number.is_finite() {
        Ok(number)
    } else {
        let written = match value {
            DeValue::Float(float) => float.as_str().to_string(),
            _ => number.to_string(),
        };
        Err(format!("not a finite number: `{written}`"))
    }
}

/// "a string", "an array", ... for messages.
fn a_type(value: &DeValue<'_>) -> &'static str {
    match value {
        DeValue::String(..) => "a string",
        DeValue::Integer(..) => "an integer",
        DeValue::Float(..) => "a float",
        DeValue::Boolean(..) => "a boolean",
        DeValue::Datetime(..) => "a date-time",
        DeValue::Array(..) => "an array",
        DeValue::Table(..) => "a table",
    }
}
