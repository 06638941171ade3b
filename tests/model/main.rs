//! The model crate's integration tests, one binary: each file is one
//! feature's tests (as Clarabel keeps one test file per feature), compiled
//! and linked once instead of once per file, which cost CI minutes on two
//! cores. Run one feature's with `cargo test --release -p formation_drag
//! --test model trefftz::`.

mod common;

mod advice;
mod advice_gradient;
mod advice_warm;
mod appendix_a;
mod avl_rectangular;
mod clearance;
mod convergence;
mod elliptic;
mod errors;
mod flight_tests;
mod ground_effect;
mod no_panic;
mod panel_floor;
mod paper;
mod paper_fig11;
mod roll_trim;
mod rollup;
mod scene_limits;
mod self_block_cache;
mod sweep;
mod sweet_spot;
mod symmetry_and_munk;
mod trefftz;
mod trim_rotation;
mod wake_plane_trap;
