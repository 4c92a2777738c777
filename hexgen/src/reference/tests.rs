//! Unit tests of the reference.
