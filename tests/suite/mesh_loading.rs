//! Mesh loaders against the committed fixtures, whose geometry is known by construction
//! (scripts/make_fixtures.py).

use std::path::{Path, PathBuf};

use nalgebra::Point3;
use warpgrasp::geometry::{MassModel, Mesh};
use warpgrasp::io::{LoadOptions, Orientation, Units, load_mesh};
use warpgrasp::{Error, MeshError};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(name)
}

fn load(name: &str) -> Mesh {
    load_mesh(fixture(name), &LoadOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn load_err(name: &str) -> Error {
    match load_mesh(fixture(name), &LoadOptions::default()) {
        Ok(_) => panic!("{name} loaded, but it is broken"),
        Err(e) => {
            assert!(e.to_string().contains(name), "message does not name the file: {e}");
            e
        }
    }
}

#[test]
fn the_unit_cube_has_area_6_volume_1_and_centre_half_in_every_format() {
    for name in ["cube.obj", "cube_ascii.stl", "cube_binary.stl", "cube_inside_out.obj"] {
        let mesh = load(name);
        let m = mesh.mass_properties();
        assert_eq!(mesh.triangles().len(), 12, "{name}");
        assert!((m.area - 6.0).abs() < 1e-12, "{name}: area {}", m.area);
        assert!((m.volume - 1.0).abs() < 1e-12, "{name}: volume {}", m.volume);
        assert_eq!(m.model, MassModel::Solid);
        assert!((m.centre_of_mass - Point3::new(0.5, 0.5, 0.5)).norm() < 1e-12, "{name}");
        assert!((m.max_radius - 0.75f64.sqrt()).abs() < 1e-12);
        assert!(mesh.topology().is_watertight(), "{name}");
    }
}

#[test]
fn an_inside_out_cube_is_turned_outward_unless_asked_not_to() {
    assert_eq!(load("cube_inside_out.obj").repairs().flipped_faces, 12);
    let as_is = LoadOptions { orientation: Orientation::AsIs, ..Default::default() };
    let mesh = load_mesh(fixture("cube_inside_out.obj"), &as_is).unwrap();
    assert!((mesh.mass_properties().volume + 1.0).abs() < 1e-12);
}

#[test]
fn units_scale_coordinates_to_metres() {
    let mm = LoadOptions { units: Units::Millimetres, ..Default::default() };
    let m = load_mesh(fixture("cube.obj"), &mm).unwrap().mass_properties();
    assert!((m.area - 6e-6).abs() < 1e-18);
    assert!((m.volume - 1e-9).abs() < 1e-21);
    assert!((m.bounds.max - Point3::new(0.001, 0.001, 0.001)).norm() < 1e-15);
}

#[test]
fn ply_ascii_and_binary_give_the_same_mesh_and_extra_properties() {
    let ascii = load("sphere_ascii.ply");
    let binary = load("sphere_binary.ply");
    assert_eq!(ascii.triangles(), binary.triangles());
    assert_eq!(ascii.triangles().len(), 320);
    for (a, b) in ascii.vertices().iter().zip(binary.vertices()) {
        assert!((a - b).norm() < 1e-8); // ASCII keeps 9 significant digits
    }
    for mesh in [&ascii, &binary] {
        let names: Vec<_> = mesh.attributes().keys().map(String::as_str).collect();
        assert_eq!(names, ["canonical_u", "nx", "ny", "nz", "part"]);
        // The fixture stores canonical_u = x / r, part = (z >= 0), n = p / r, with r = 0.05 m.
        let (u, part, nz) = (
            mesh.attribute("canonical_u").unwrap(),
            mesh.attribute("part").unwrap(),
            mesh.attribute("nz").unwrap(),
        );
        for (i, p) in mesh.vertices().iter().enumerate() {
            assert!((u[i] - p.x / 0.05).abs() < 1e-6, "vertex {i}");
            assert_eq!(part[i], if p.z >= 0.0 { 1.0 } else { 0.0 });
            assert!((nz[i] - p.z / 0.05).abs() < 1e-6);
        }
    }
    let m = ascii.mass_properties();
    assert!((m.max_radius - 0.05).abs() < 1e-8);
    assert!(m.centre_of_mass.coords.norm() < 1e-9);
}

#[test]
fn degenerate_faces_are_dropped_and_counted_not_an_error() {
    let mesh = load("degenerate.obj");
    assert_eq!(mesh.triangles().len(), 12);
    assert_eq!(mesh.repairs().degenerate_faces, 2);
}

#[test]
fn a_missing_file_is_an_io_error_naming_it() {
    let err = load_err("no_such_mesh.obj");
    assert!(matches!(err, Error::Io { .. }), "{err}");
}

#[test]
fn an_unknown_extension_is_refused_before_reading() {
    let err = load_err("cube.off");
    assert!(
        matches!(err, Error::UnknownFormat { ref extension, .. } if extension == "off"),
        "{err}"
    );
}

#[test]
fn malformed_and_truncated_files_are_malformed_errors() {
    for name in ["malformed.obj", "truncated_binary.stl", "truncated.ply", "broken_faces.obj"] {
        let err = load_err(name);
        assert!(matches!(err, Error::Malformed { .. }), "{name}: {err}");
    }
    let err = load_err("truncated_binary.stl").to_string();
    assert!(err.contains("ends early"), "{err}");
}

#[test]
fn non_finite_coordinates_are_reported_with_the_vertex() {
    let err = load_err("nan_vertex.obj");
    assert!(
        matches!(
            err,
            Error::InvalidMesh { problem: MeshError::NonFiniteVertex { index: 2, .. }, .. }
        ),
        "{err}"
    );
    // stl_io refuses infinite coordinates itself.
    assert!(load_err("inf_vertex.stl").to_string().contains("inf"));
}

#[test]
fn a_file_without_faces_has_no_triangles() {
    let err = load_err("no_triangles.obj");
    assert!(
        matches!(err, Error::InvalidMesh { problem: MeshError::NoTriangles { .. }, .. }),
        "{err}"
    );
}

#[test]
fn a_ply_face_index_out_of_range_is_reported_with_the_face() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad_index.ply");
    std::fs::write(
        &path,
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
         property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n\
         0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 7\n",
    )
    .unwrap();
    let err = load_mesh(&path, &LoadOptions::default()).unwrap_err();
    assert!(
        matches!(
            err,
            Error::InvalidMesh {
                problem: MeshError::FaceIndexOutOfRange { face: 1, vertex: 7, vertex_count: 3 },
                ..
            }
        ),
        "{err}"
    );
}
