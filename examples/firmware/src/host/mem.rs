//! What the link asks for beyond the crate graph: the memory routines
//! `core` requires of its platform, and a personality routine nothing calls.
//!
//! A C library or, on bare-metal targets, `compiler_builtins` usually
//! provides `memcpy` and `memset`; here they are byte loops through
//! volatile accesses, since the optimiser would turn a plain loop back into
//! a call to the very routine being defined. Slow, and only for this check.

/// `memcpy`: `n` bytes from `src` to `dest`, which do not overlap.
///
/// # Safety
///
/// Both ranges are valid for `n` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn memcpy(dest: *mut u8, src: *const u8, n: usize) -> *mut u8 {
    for i in 0..n {
        // SAFETY: `i < n`, within both ranges.
        unsafe { dest.add(i).write_volatile(src.add(i).read_volatile()) };
    }
    dest
}

/// `memset`: `n` bytes of `dest` set to the low byte of `c`.
///
/// # Safety
///
/// `dest` is valid for `n` bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn memset(dest: *mut u8, c: i32, n: usize) -> *mut u8 {
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // C's contract
    let byte = c as u8;
    for i in 0..n {
        // SAFETY: `i < n`, within the range.
        unsafe { dest.add(i).write_volatile(byte) };
    }
    dest
}

/// The unwinder's personality routine, named by the unwind tables of the
/// prebuilt `core` (compiled for `panic = "unwind"`). With `panic =
/// "abort"` nothing unwinds, so nothing calls it; on a Cortex-M target
/// `core` is prebuilt for `abort` and has no such tables.
#[unsafe(no_mangle)]
pub extern "C" fn rust_eh_personality() -> ! {
    crate::sys::exit(102)
}
