//! cargo-fuzz target: any bytes, read as UTF-8 text (invalid sequences
//! replaced), into the geometry reader, held to the proptest oracle.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../oracle.rs"]
mod oracle;

fuzz_target!(|data: &[u8]| {
    let _ = oracle::read(&String::from_utf8_lossy(data));
});
