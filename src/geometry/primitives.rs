//! Simple closed meshes with known geometry, outward wound: for tests, benchmarks and examples.

use std::collections::HashMap;

use nalgebra::Point3;

use super::mesh::Mesh;

/// An axis-aligned box centred at the origin with edge lengths `size` (m): 8 vertices,
/// 12 triangles.
pub fn cuboid(size: [f64; 3]) -> Mesh {
    let h = size.map(|s| 0.5 * s);
    let vertices = (0..8)
        .map(|i| {
            let sign = |bit: usize| if i & bit != 0 { 1.0 } else { -1.0 };
            Point3::new(sign(1) * h[0], sign(2) * h[1], sign(4) * h[2])
        })
        .collect();
    // Vertex i has x from bit 0, y from bit 1, z from bit 2; each quad is listed
    // counter-clockwise seen from outside.
    let quads = [
        [0, 2, 3, 1], // z-
        [4, 5, 7, 6], // z+
        [0, 1, 5, 4], // y-
        [2, 6, 7, 3], // y+
        [0, 4, 6, 2], // x-
        [1, 3, 7, 5], // x+
    ];
    let triangles = quads.iter().flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]]).collect();
    Mesh::new(vertices, triangles).expect("the cuboid is valid")
}

/// A sphere of `radius` (m) centred at the origin: an icosahedron whose faces are split in four
/// `subdivisions` times, vertices pushed onto the sphere (`20 * 4^subdivisions` triangles).
pub fn icosphere(radius: f64, subdivisions: u32) -> Mesh {
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    let mut vertices: Vec<Point3<f64>> = [
        [-1.0, phi, 0.0],
        [1.0, phi, 0.0],
        [-1.0, -phi, 0.0],
        [1.0, -phi, 0.0],
        [0.0, -1.0, phi],
        [0.0, 1.0, phi],
        [0.0, -1.0, -phi],
        [0.0, 1.0, -phi],
        [phi, 0.0, -1.0],
        [phi, 0.0, 1.0],
        [-phi, 0.0, -1.0],
        [-phi, 0.0, 1.0],
    ]
    .iter()
    .map(|&p| Point3::from(nalgebra::Vector3::from(p).normalize()))
    .collect();
    let mut triangles: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        let mut midpoints: HashMap<(u32, u32), u32> = HashMap::new();
        let mut midpoint = |a: u32, b: u32, vertices: &mut Vec<Point3<f64>>| {
            *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                let m = nalgebra::center(&vertices[a as usize], &vertices[b as usize]);
                vertices.push(Point3::from(m.coords.normalize()));
                vertices.len() as u32 - 1
            })
        };
        triangles = triangles
            .iter()
            .flat_map(|&[a, b, c]| {
                let ab = midpoint(a, b, &mut vertices);
                let bc = midpoint(b, c, &mut vertices);
                let ca = midpoint(c, a, &mut vertices);
                [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
            })
            .collect();
    }
    let vertices = vertices.iter().map(|p| p * radius).collect();
    Mesh::new(vertices, triangles).expect("the icosphere is valid")
}

/// A closed cylinder of `radius` and `length` (m) along z, centred at the origin, its round side
/// made of `segments` flat quads (`4 * segments` triangles; the side's inscribed radius is
/// `radius * cos(pi / segments)`).
pub fn cylinder(radius: f64, length: f64, segments: u32) -> Mesh {
    let n = segments.max(3);
    let h = 0.5 * length;
    let mut vertices = Vec::with_capacity(2 * n as usize + 2);
    for i in 0..n {
        let a = std::f64::consts::TAU * f64::from(i) / f64::from(n);
        vertices.push(Point3::new(radius * a.cos(), radius * a.sin(), -h));
        vertices.push(Point3::new(radius * a.cos(), radius * a.sin(), h));
    }
    let (bottom, top) = (2 * n, 2 * n + 1);
    vertices.push(Point3::new(0.0, 0.0, -h));
    vertices.push(Point3::new(0.0, 0.0, h));
    let mut triangles = Vec::with_capacity(4 * n as usize);
    for i in 0..n {
        let j = (i + 1) % n;
        let (b0, t0, b1, t1) = (2 * i, 2 * i + 1, 2 * j, 2 * j + 1);
        triangles.extend([[b0, b1, t1], [b0, t1, t0], [bottom, b1, b0], [top, t0, t1]]);
    }
    Mesh::new(vertices, triangles).expect("the cylinder is valid")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn primitives_are_closed_and_outward() {
        for mesh in [cuboid([1.0, 2.0, 3.0]), icosphere(0.5, 3)] {
            assert!(mesh.topology().is_watertight());
            for f in 0..mesh.triangles().len() {
                let [a, b, c] = mesh.corners(f);
                let centre = (a.coords + b.coords + c.coords) / 3.0;
                assert!(mesh.scaled_normal(f).dot(&centre) > 0.0, "face {f} points inward");
            }
        }
        assert_eq!(icosphere(1.0, 3).triangles().len(), 20 * 64);
    }
}
