//! Ready-made observers (feature `std`).
