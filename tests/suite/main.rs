//! The integration tests: one test crate, so that it builds and links once and its tests run in
//! parallel across the cores (`cargo test --release --test suite`; a module's tests alone with,
//! e.g., `cargo test --release --test suite warp::`). Each module tests one part of warpgrasp
//! through its public API or its command line, against independent truth.

mod common;

mod align;
mod analyze;
mod approach;
mod architecture;
mod bench_generate;
mod category_transfer;
mod cli;
mod collision;
mod datasets;
mod diff;
mod eval;
mod hand;
mod joint_names;
mod mesh_loading;
mod nasty_geometry;
mod nightly;
mod object_names;
mod output;
mod pipeline;
mod profile;
mod quality;
mod quality_scipy;
mod reliability;
mod replan;
mod roles;
mod sampling;
mod self_collision;
mod show;
mod simulation_mesh;
mod slurm;
mod source_grasps;
mod surflet_nearest;
mod validate;
mod warp;
mod ycb_meshes;
