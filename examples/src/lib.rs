//! Shared pieces of the example simulations.
