//! The two Linux system calls the image uses: `write` and `exit_group`.

use core::arch::asm;

/// Standard output, as a `core::fmt` sink (a UART on a board).
pub struct Stdout;

impl core::fmt::Write for Stdout {
    fn write_str(&mut self, text: &str) -> core::fmt::Result {
        let mut bytes = text.as_bytes();
        while !bytes.is_empty() {
            let written = write(1, bytes);
            if written <= 0 {
                return Err(core::fmt::Error);
            }
            bytes = bytes.get(written.unsigned_abs()..).unwrap_or_default();
        }
        Ok(())
    }
}

/// `write(fd, bytes)`: the count written, or a negated `errno`.
fn write(fd: i32, bytes: &[u8]) -> isize {
    let ret: isize;
    // SAFETY: `write` reads `len` bytes from `ptr`, which `bytes` owns.
    unsafe {
        asm!(
            "syscall",
            inlateout("rax") 1_isize => ret,
            in("rdi") fd,
            in("rsi") bytes.as_ptr(),
            in("rdx") bytes.len(),
            lateout("rcx") _,
            lateout("r11") _,
            options(nostack, readonly),
        );
    }
    ret
}

/// Ends the process with `code`.
pub fn exit(code: i32) -> ! {
    // SAFETY: `exit_group` takes an integer and does not return.
    unsafe {
        asm!(
            "syscall",
            in("rax") 231,
            in("rdi") code,
            options(noreturn, nostack),
        );
    }
}
