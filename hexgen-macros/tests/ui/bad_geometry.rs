// A refused geometry is a compile error naming its file, line and key.
hexgen_macros::hexapod!("ui/bad_geometry.toml");

fn main() {}
