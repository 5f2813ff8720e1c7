//! Names for target objects that tell them apart. Scanned object sets keep one file name per
//! object in a folder of its own (YCB's `006_mustard_bottle/google_16k/nontextured.ply`), so the
//! file stem alone would give every such object the same name, and with it the same ids, seeds
//! and checkpoints.

use std::collections::BTreeMap;
use std::path::{Component, Path, PathBuf};

/// The name of each mesh in the database: the given name where there is one; else the file stem
/// where no other unnamed mesh has the same stem; else, for each group of meshes that share a
/// stem, the folder names at the depths (counted from the file) where the group's paths differ,
/// joined by `/` (the stem where it has none: `m.ply` beside `x/m.ply` become `m` and `x`):
/// `006_mustard_bottle/nontextured.ply` and `021_bleach_cleanser/nontextured.ply` become
/// `006_mustard_bottle` and `021_bleach_cleanser`; `a/x/m.ply`, `b/x/m.ply` and `b/y/m.ply`
/// become `a/x`, `b/x` and `b/y`.
///
/// The result can still repeat a name (a given name equal to a derived one, one file listed
/// twice, `m.ply` beside `m.obj`): the caller refuses such manifests.
pub fn unique_names(meshes: &[(PathBuf, Option<String>)]) -> Vec<String> {
    let stem = |p: &Path| p.file_stem().map_or(String::new(), |s| s.to_string_lossy().into_owned());
    let mut names: Vec<String> =
        meshes.iter().map(|(path, name)| name.clone().unwrap_or_else(|| stem(path))).collect();
    // The unnamed meshes grouped by stem, in one pass (manifests may list thousands).
    let mut groups: BTreeMap<String, Vec<usize>> = BTreeMap::new();
    for (i, (path, name)) in meshes.iter().enumerate() {
        if name.is_none() {
            groups.entry(stem(path)).or_default().push(i);
        }
    }
    for group in groups.values().filter(|g| g.len() > 1) {
        // The folders of each path, innermost first.
        let folders: Vec<Vec<String>> = group.iter().map(|&j| folders(&meshes[j].0)).collect();
        let depth = folders.iter().map(Vec::len).max().unwrap_or(0);
        let differs = |d: usize| folders.iter().any(|f| f.get(d) != folders[0].get(d));
        let depths: Vec<usize> = (0..depth).filter(|&d| differs(d)).collect();
        for (&j, folders) in group.iter().zip(&folders) {
            let parts: Vec<&str> =
                depths.iter().rev().filter_map(|&d| folders.get(d).map(String::as_str)).collect();
            if !parts.is_empty() {
                names[j] = parts.join("/");
            }
        }
    }
    names
}

/// The folder names of `path`, innermost first (the file name excluded).
fn folders(path: &Path) -> Vec<String> {
    let mut names: Vec<String> = path
        .parent()
        .into_iter()
        .flat_map(Path::components)
        .filter_map(|c| match c {
            Component::Normal(name) => Some(name.to_string_lossy().into_owned()),
            _ => None,
        })
        .collect();
    names.reverse();
    names
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(paths: &[&str]) -> Vec<String> {
        let meshes: Vec<_> = paths.iter().map(|p| (PathBuf::from(p), None)).collect();
        unique_names(&meshes)
    }

    #[test]
    fn distinct_stems_keep_their_stems() {
        assert_eq!(names(&["d/bottle_00.ply", "d/bottle_01.ply"]), ["bottle_00", "bottle_01"]);
    }

    #[test]
    fn shared_stems_take_the_folders_that_differ() {
        let ycb = [
            "/data/ycb/006_mustard_bottle/google_16k/nontextured.ply",
            "/data/ycb/021_bleach_cleanser/google_16k/nontextured.ply",
            "/data/ycb/other.ply",
        ];
        assert_eq!(names(&ycb), ["006_mustard_bottle", "021_bleach_cleanser", "other"]);
        assert_eq!(names(&["a/x/m.ply", "b/x/m.ply", "b/y/m.ply"]), ["a/x", "b/x", "b/y"]);
    }

    #[test]
    fn given_names_stay_and_do_not_count_as_clashes() {
        let meshes = [
            (PathBuf::from("a/m.ply"), Some("mustard".to_string())),
            (PathBuf::from("b/m.ply"), None),
        ];
        assert_eq!(unique_names(&meshes), ["mustard", "m"]);
    }

    #[test]
    fn a_path_without_a_differing_folder_keeps_its_stem() {
        assert_eq!(names(&["m.ply", "x/m.ply"]), ["m", "x"]);
        assert_eq!(names(&["d/m.ply", "d/m.obj"]), ["m", "m"], "the caller refuses these");
    }
}
