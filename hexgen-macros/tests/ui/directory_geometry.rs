// A path to a directory, not a file: a compile error naming it.
hexgen_macros::hexapod!("ui");

fn main() {}
