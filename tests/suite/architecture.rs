//! The library's import graph (`scripts/import-graph.py`): no circle between files, none between
//! top-level modules. The checker itself is checked on a small tree with a circle of each kind.

use std::process::Command;

use crate::common::repo;

fn import_graph(src: &std::path::Path) -> std::process::Output {
    Command::new("python3")
        .arg(repo("scripts/import-graph.py"))
        .arg(src)
        .output()
        .expect("python3 runs")
}

#[test]
fn the_library_imports_in_no_circle() {
    let output = import_graph(&repo("src"));
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{text}{}", String::from_utf8_lossy(&output.stderr));
    assert!(text.contains(" 0 problems"), "{text}");
}

/// A tree with a circle between two files of one module, and one between two modules through
/// a re-export, is refused with both named; the same tree without them passes.
#[test]
fn the_checker_finds_circles_between_files_and_modules() {
    let dir = tempfile::tempdir().unwrap();
    let write = |path: &str, text: &str| {
        let path = dir.path().join(path);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    };
    write("lib.rs", "pub mod a;\npub mod b;\n");
    write("a/mod.rs", "mod one;\nmod two;\npub use one::One;\npub use two::Two;\n");
    write("a/one.rs", "use super::two::Two;\npub struct One(Two);\n");
    write("a/two.rs", "pub struct Two;\n");
    write("b/mod.rs", "mod three;\npub use three::Three;\n");
    write("b/three.rs", "use crate::a::One;\npub struct Three(One);\n");
    let clean = import_graph(dir.path());
    assert!(clean.status.success(), "{}", String::from_utf8_lossy(&clean.stdout));
    // A circle inside `a`, and `a` back to `b` through `b`'s re-export.
    write(
        "a/two.rs",
        "use super::one::One;\nuse crate::b::Three;\npub struct Two(Box<One>, Box<Three>);\n",
    );
    let circular = import_graph(dir.path());
    let text = String::from_utf8_lossy(&circular.stdout);
    assert!(!circular.status.success(), "{text}");
    assert!(text.contains("circle: a/one.rs <-> a/two.rs"), "{text}");
    assert!(text.contains("module circle: a/two.rs (a) -> b/three.rs (b)"), "{text}");
}
