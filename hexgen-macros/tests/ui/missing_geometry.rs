// A geometry file that does not exist: a compile error naming the file.
hexgen_macros::hexapod!("ui/no_such_geometry.toml");

fn main() {}
