// A geometry file that is not UTF-8 (the test writes it into trybuild's
// project: `name = "caf\xe9"`, Latin-1), so it cannot be read as TOML.
// An unreadable file would do too, but tests run as root, whom permission
// bits do not stop.
hexgen_macros::hexapod!("ui/not_utf8.toml");

fn main() {}
