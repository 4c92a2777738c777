//! The expression graph: hash-consed nodes, simplification as they are built.
