//! Link arguments of `firmware-host`: no C start files, no C library.

fn main() {
    let os = std::env::var("CARGO_CFG_TARGET_OS").unwrap_or_default();
    let arch = std::env::var("CARGO_CFG_TARGET_ARCH").unwrap_or_default();
    // `firmware-host` is x86_64 Linux only; a Cortex-M build links the
    // library with the application's own runtime instead.
    if os == "linux" && arch == "x86_64" {
        for arg in ["-nostartfiles", "-nostdlib", "-static"] {
            println!("cargo::rustc-link-arg-bin=firmware-host={arg}");
        }
    }
}
