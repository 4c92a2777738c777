//! The generated models of the example hexapods.
#![no_std]
