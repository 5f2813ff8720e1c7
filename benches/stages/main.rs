//! The benchmarks of every stage, one module per stage, in one binary: one build and one link
//! instead of eight. `cargo bench --bench stages` runs them all; `cargo bench --bench stages --
//! warp/` runs one stage's (criterion filters by a regular expression on the benchmark names,
//! which start with the stage). `cargo test --release --benches` runs each once, as a test.

mod align;
mod fixtures;
mod geometry;
mod hand;
mod quality;
mod render;
mod replan;
mod validate;
mod warp;

criterion::criterion_main!(
    align::benches,
    geometry::benches,
    hand::benches,
    quality::benches,
    render::benches,
    replan::benches,
    validate::benches,
    warp::benches,
);
