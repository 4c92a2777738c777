// A refused key in a per-leg override: the error names file, line and key.
hexgen_macros::hexapod!("ui/unknown_key.toml");

fn main() {}
