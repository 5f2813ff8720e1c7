//! Naive surface nets: a closed triangle mesh of the zero level set of a signed distance function
//! sampled on a regular grid. One vertex per grid cell that the surface crosses (the mean of the
//! cell's edge crossings), one quad per crossed grid edge, split into two triangles and
//! wound so that its normal points from negative to positive values (outward).

use nalgebra::{Point3, Vector3};

use crate::geometry::{Aabb, Mesh};

/// Meshes the set `sdf < 0` inside `bounds` with cubic cells of edge `cell` (m). The grid starts
/// `2 + offset` cells below the bounds and ends at least as far above them, so a shape inside the
/// bounds comes out closed. `offset` in [0, 1) moves the grid against the shape: an odd fraction
/// keeps faces at round coordinates off grid planes, where vertices of neighbouring cells would
/// coincide.
pub fn surface_nets(
    sdf: impl Fn(&Point3<f64>) -> f64,
    bounds: &Aabb,
    cell: f64,
    offset: f64,
) -> Mesh {
    let shift = 2.0 + offset;
    let origin = bounds.min - Vector3::repeat(shift * cell);
    let dims = ((bounds.size() + Vector3::repeat(2.0 * shift * cell)) / cell)
        .map(|d| d.ceil() as usize + 1);
    let (nx, ny, nz) = (dims.x, dims.y, dims.z);
    let at =
        |i: usize, j: usize, k: usize| origin + Vector3::new(i as f64, j as f64, k as f64) * cell;
    let index = |i: usize, j: usize, k: usize| (k * ny + j) * nx + i;
    let mut values = vec![0.0; nx * ny * nz];
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                values[index(i, j, k)] = sdf(&at(i, j, k));
            }
        }
    }

    // One vertex per crossed cell (cell (i, j, k) spans grid points i..=i+1 etc.).
    let mut cell_vertex = vec![u32::MAX; nx * ny * nz];
    let mut vertices = Vec::new();
    const CORNERS: [[usize; 3]; 8] =
        [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0, 0, 1], [1, 0, 1], [0, 1, 1], [1, 1, 1]];
    const EDGES: [[usize; 2]; 12] = [
        [0, 1],
        [2, 3],
        [4, 5],
        [6, 7],
        [0, 2],
        [1, 3],
        [4, 6],
        [5, 7],
        [0, 4],
        [1, 5],
        [2, 6],
        [3, 7],
    ];
    for k in 0..nz - 1 {
        for j in 0..ny - 1 {
            for i in 0..nx - 1 {
                let f = CORNERS.map(|[a, b, c]| values[index(i + a, j + b, k + c)]);
                if f.iter().all(|&v| v < 0.0) || f.iter().all(|&v| v >= 0.0) {
                    continue;
                }
                let mut sum = Vector3::zeros();
                let mut count = 0.0;
                for [a, b] in EDGES {
                    if (f[a] < 0.0) != (f[b] < 0.0) {
                        let t = f[a] / (f[a] - f[b]);
                        let pa = Vector3::from(CORNERS[a].map(|c| c as f64));
                        let pb = Vector3::from(CORNERS[b].map(|c| c as f64));
                        sum += pa + (pb - pa) * t;
                        count += 1.0;
                    }
                }
                cell_vertex[index(i, j, k)] = vertices.len() as u32;
                vertices.push(at(i, j, k) + sum / count * cell);
            }
        }
    }

    // One quad per crossed grid edge, from the four cells around it.
    let mut triangles = Vec::new();
    let mut quad = |q: [u32; 4], outward_positive: bool, vertices: &[Point3<f64>]| {
        let [a, b, c, d] = if outward_positive { q } else { [q[3], q[2], q[1], q[0]] };
        // Split along the diagonal whose smaller triangle is larger: on flat, grid-aligned
        // faces one split can be degenerate (three corners in a line) while the other is not.
        let p = |v: u32| vertices[v as usize];
        let area = |x: u32, y: u32, z: u32| (p(y) - p(x)).cross(&(p(z) - p(x))).norm();
        if area(a, b, c).min(area(a, c, d)) >= area(a, b, d).min(area(b, c, d)) {
            triangles.extend([[a, b, c], [a, c, d]]);
        } else {
            triangles.extend([[a, b, d], [b, c, d]]);
        }
    };
    for k in 1..nz - 1 {
        for j in 1..ny - 1 {
            for i in 1..nx - 1 {
                let inside = values[index(i, j, k)] < 0.0;
                let cv = |a: usize, b: usize, c: usize| cell_vertex[index(a, b, c)];
                // Edge along +x from (i, j, k): cells around it in the (y, z) plane.
                if inside != (values[index(i + 1, j, k)] < 0.0) {
                    let q = [cv(i, j - 1, k - 1), cv(i, j, k - 1), cv(i, j, k), cv(i, j - 1, k)];
                    quad(q, inside, &vertices);
                }
                if inside != (values[index(i, j + 1, k)] < 0.0) {
                    let q = [cv(i - 1, j, k - 1), cv(i - 1, j, k), cv(i, j, k), cv(i, j, k - 1)];
                    quad(q, inside, &vertices);
                }
                if inside != (values[index(i, j, k + 1)] < 0.0) {
                    let q = [cv(i - 1, j - 1, k), cv(i, j - 1, k), cv(i, j, k), cv(i - 1, j, k)];
                    quad(q, inside, &vertices);
                }
            }
        }
    }
    Mesh::new(vertices, triangles).expect("a non-empty level set gives a valid mesh")
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;

    #[test]
    fn a_sphere_comes_out_closed_outward_and_close_to_exact() {
        let r = 0.05;
        let bounds = Aabb { min: Point3::new(-r, -r, -r), max: Point3::new(r, r, r) };
        let mesh = surface_nets(|p| p.coords.norm() - r, &bounds, 0.004, 0.3718);
        assert!(mesh.topology().is_watertight(), "{:?}", mesh.topology());
        assert_eq!(mesh.repairs().degenerate_faces, 0);
        let m = mesh.mass_properties();
        assert!((m.volume / (4.0 / 3.0 * PI * r.powi(3)) - 1.0).abs() < 0.03, "{}", m.volume);
        for v in mesh.vertices() {
            assert!((v.coords.norm() - r).abs() < 0.001, "{v}");
        }
    }
}
