//! Blocks of numbers: the fields of what a model takes and gives, listed and
//! rebuilt in field order, each with its `eval.md` key, shape and meaning.
//!
//! The state types (`crate::state`) are declared once with [`numbers!`]:
//! that one declaration gives the Rust struct (generic over the number
//! type, `f64` by default, with serde's derives), the list of its
//! [`Block`]s, and the flattening that every engine shares. From the blocks
//! follow the graph's inputs and outputs (`expand`), the emitted structs and
//! destructuring (`emit`), the interpreter's layout and `eval`'s keys and
//! shapes; nothing else lists the fields of a model.

/// One field of a model's input or output: one key of `eval.md`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Block {
    /// The field's name and `eval.md` key (`"angular_velocity"`).
    pub key: &'static str,
    /// The symbol its numbers are written with in the equations and in
    /// generated code (`"omega"` for `ω`); the key itself when none is given.
    pub symbol: &'static str,
    /// Its array dimensions, outermost first: `[3]`, `[3, 3]`, `[6, 3]`;
    /// empty for a single number.
    pub shape: Vec<usize>,
    /// What it is, in the doc comment's words (one line per `///` line).
    pub doc: &'static str,
}

impl Block {
    /// How many numbers it holds.
    pub fn len(&self) -> usize {
        self.shape.iter().product()
    }

    /// Whether it holds no number (an array of length zero).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The path of each of its numbers, in order: `position[2]`,
    /// `rotation[1][0]`, or the key alone for a single number.
    pub fn paths(&self) -> Vec<String> {
        let mut paths = vec![self.key.to_string()];
        for &n in &self.shape {
            paths = paths
                .iter()
                .flat_map(|path| (0..n).map(move |k| format!("{path}[{k}]")))
                .collect();
        }
        paths
    }
}

/// A field as [`numbers!`] declares it, before its type says its shape.
#[derive(Clone, Copy, Debug)]
pub struct Field {
    pub key: &'static str,
    pub symbol: &'static str,
    pub doc: &'static str,
}

/// A struct of numbers of type `T` (or one number, or an array of them)
/// that can be listed and rebuilt in field order.
pub trait Numbers<T>: Sized {
    /// What the struct is, in its doc comment's words (empty for a number
    /// or an array).
    fn doc() -> &'static str {
        ""
    }
    /// Appends the blocks of a field of this type: one block for a number or
    /// an array; a struct's own fields' blocks (it is flattened).
    fn blocks(field: Field, blocks: &mut Vec<Block>);
    /// Appends its numbers, in field order.
    fn push(&self, numbers: &mut Vec<T>);
    /// Rebuilds it from numbers in field order; `None` if too few.
    fn pull(numbers: &mut dyn Iterator<Item = T>) -> Option<Self>;

    /// Every block, in field order.
    fn block_list() -> Vec<Block> {
        let mut blocks = Vec::new();
        let whole = Field {
            key: "",
            symbol: "",
            doc: "",
        };
        Self::blocks(whole, &mut blocks);
        blocks
    }

    /// Its numbers, in field order.
    fn to_numbers(&self) -> Vec<T> {
        let mut numbers = Vec::new();
        self.push(&mut numbers);
        numbers
    }

    /// Rebuilds it from exactly its numbers; `None` if too few or too many.
    fn from_numbers(numbers: impl IntoIterator<Item = T>) -> Option<Self> {
        let mut numbers = numbers.into_iter();
        let value = Self::pull(&mut numbers)?;
        numbers.next().is_none().then_some(value)
    }

    /// The struct whose every number is its own position in field order:
    /// where each number of a graph's inputs or outputs sits.
    fn layout() -> Self
    where
        Self: Numbers<usize>,
    {
        <Self as Numbers<usize>>::pull(&mut (0..))
            .unwrap_or_else(|| unreachable!("an endless iterator never runs out"))
    }
}

/// A type whose one value is one number of a block.
pub trait Number: Copy {}

impl Number for f64 {}
impl Number for f32 {}
impl Number for usize {}
impl Number for crate::symbolic::Expr<'_> {}

impl<T: Number> Numbers<T> for T {
    fn blocks(field: Field, blocks: &mut Vec<Block>) {
        blocks.push(Block {
            key: field.key,
            symbol: field.symbol,
            shape: Vec::new(),
            doc: field.doc,
        });
    }
    fn push(&self, numbers: &mut Vec<T>) {
        numbers.push(*self);
    }
    fn pull(numbers: &mut dyn Iterator<Item = T>) -> Option<Self> {
        numbers.next()
    }
}

impl<T, U: Numbers<T>, const N: usize> Numbers<T> for [U; N] {
    fn blocks(field: Field, blocks: &mut Vec<Block>) {
        let mut inner = Vec::new();
        U::blocks(field, &mut inner);
        let [element] = <[Block; 1]>::try_from(inner)
            .unwrap_or_else(|_| unreachable!("an array holds numbers or arrays, one block"));
        blocks.push(Block {
            shape: [N].into_iter().chain(element.shape).collect(),
            ..element
        });
    }
    fn push(&self, numbers: &mut Vec<T>) {
        for item in self {
            item.push(numbers);
        }
    }
    fn pull(numbers: &mut dyn Iterator<Item = T>) -> Option<Self> {
        let items: Vec<U> = (0..N).map(|_| U::pull(numbers)).collect::<Option<_>>()?;
        items.try_into().ok()
    }
}

/// Declares a struct of numbers, generic over the number type `T` (`f64`
/// by default), with its [`Numbers`] implementation and serde's derives.
///
/// The struct's `///` lines are its [`Numbers::doc`]; each field's are its
/// block's doc, and `as "omega"` after its
/// type names its numbers in equations and generated code (the key by
/// default). A field marked `#[serde(flatten)]` holds another such struct,
/// whose fields become blocks of this one.
#[macro_export]
macro_rules! numbers {
    (
        $(#[doc = $doc:literal])*
        pub struct $name:ident { $($fields:tt)* }
    ) => {
        $crate::numbers!(@fields [$($doc)* ; $name] [] $($fields)*);
    };
    // A flattened field.
    (@fields $head:tt [$($done:tt)*]
        $(#[doc = $doc:literal])* #[serde(flatten)] pub $field:ident : $ty:ty
        $(, $($rest:tt)*)?
    ) => {
        $crate::numbers!(@fields $head
            [$($done)* { [$($doc)*] [#[serde(flatten)]] $field $ty, stringify!($field) }]
            $($($rest)*)?);
    };
    // A block.
    (@fields $head:tt [$($done:tt)*]
        $(#[doc = $doc:literal])* pub $field:ident : $ty:ty $(as $symbol:literal)?
        $(, $($rest:tt)*)?
    ) => {
        $crate::numbers!(@fields $head
            [$($done)* { [$($doc)*] [] $field $ty, $crate::numbers!(@symbol $field $($symbol)?) }]
            $($($rest)*)?);
    };
    (@fields [$($sdoc:literal)* ; $name:ident]
        [$({ [$($doc:literal)*] [$($attr:tt)*] $field:ident $ty:ty, $symbol:expr })*]
    ) => {
        $(#[doc = $sdoc])*
        #[derive(Clone, Copy, Debug, PartialEq, ::serde::Serialize, ::serde::Deserialize)]
        pub struct $name<T = f64> {
            $(
                $(#[doc = $doc])*
                $($attr)*
                pub $field: $ty,
            )*
        }

        impl<T> $crate::numbers::Numbers<T> for $name<T>
        where
            $($ty: $crate::numbers::Numbers<T>,)*
        {
            fn doc() -> &'static str {
                concat!($($sdoc, "\n"),*)
            }
            fn blocks(_: $crate::numbers::Field, blocks: &mut Vec<$crate::numbers::Block>) {
                $(
                    <$ty as $crate::numbers::Numbers<T>>::blocks(
                        $crate::numbers::Field {
                            key: stringify!($field),
                            symbol: $symbol,
                            doc: concat!($($doc, "\n"),*),
                        },
                        blocks,
                    );
                )*
            }
            fn push(&self, numbers: &mut Vec<T>) {
                $( $crate::numbers::Numbers::<T>::push(&self.$field, numbers); )*
            }
            fn pull(numbers: &mut dyn Iterator<Item = T>) -> Option<Self> {
                Some($name {
                    $( $field: <$ty as $crate::numbers::Numbers<T>>::pull(numbers)?, )*
                })
            }
        }
    };
    (@symbol $field:ident $symbol:literal) => { $symbol };
    (@symbol $field:ident) => { stringify!($field) };
}

#[cfg(test)]
mod tests {
    use super::*;

    crate::numbers! {
        /// A test struct.
        pub struct Inner {
            /// Two numbers.
            pub pair: [T; 2] as "a",
        }
    }

    crate::numbers! {
        /// A test struct holding another.
        pub struct Outer {
            #[serde(flatten)]
            pub inner: Inner<T>,
            /// Rows.
            pub rows: [[T; 3]; 2],
            /// One.
            pub one: T,
        }
    }

    #[test]
    fn blocks_flatten_nested_structs_and_keep_shapes_and_docs() {
        let blocks = Outer::<f64>::block_list();
        let summary: Vec<_> = blocks
            .iter()
            .map(|b| (b.key, b.symbol, b.shape.clone(), b.doc))
            .collect();
        assert_eq!(
            summary,
            [
                ("pair", "a", vec![2], " Two numbers.\n"),
                ("rows", "rows", vec![2, 3], " Rows.\n"),
                ("one", "one", vec![], " One.\n"),
            ]
        );
        assert_eq!(blocks[1].paths()[4], "rows[1][1]");
        assert_eq!(blocks[2].paths(), ["one"]);
        assert_eq!(blocks.iter().map(Block::len).sum::<usize>(), 9);
    }

    #[test]
    fn numbers_round_trip_in_field_order_and_the_layout_counts_them() {
        let outer = Outer {
            inner: Inner { pair: [1.0, 2.0] },
            rows: [[3.0, 4.0, 5.0], [6.0, 7.0, 8.0]],
            one: 9.0,
        };
        let numbers = outer.to_numbers();
        assert_eq!(numbers, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
        assert_eq!(Outer::from_numbers(numbers.clone()), Some(outer));
        assert_eq!(Outer::<f64>::from_numbers(numbers[..8].to_vec()), None);
        assert_eq!(
            Outer::<f64>::from_numbers([numbers, vec![0.0]].concat()),
            None
        );
        let layout = Outer::<usize>::layout();
        assert_eq!(layout.rows[1], [5, 6, 7]);
        assert_eq!(layout.one, 8);
    }

    #[test]
    fn serde_sees_the_same_keys() {
        let outer = Outer {
            inner: Inner { pair: [1.0, 2.0] },
            rows: [[0.0; 3]; 2],
            one: 9.0,
        };
        let json = serde_json::to_value(outer).unwrap();
        let keys: Vec<&str> = json
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        let blocks: Vec<&str> = Outer::<f64>::block_list().iter().map(|b| b.key).collect();
        let (mut keys, mut blocks) = (keys, blocks);
        keys.sort_unstable();
        blocks.sort_unstable();
        assert_eq!(keys, blocks);
    }
}
