//! Shared helpers of the cross-checks.
