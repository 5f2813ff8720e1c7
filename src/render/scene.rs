//! A grasp as a scene of named, coloured meshes (object, hand links, contact markers), drawn to
//! an image or written as glTF: what `warpgrasp show` pictures.

use nalgebra::{Isometry3, Point3, Rotation3, Translation3, UnitVector3, Vector3};

use super::camera::Camera;
use super::image::{Image, Rgb};
use super::palette;
use super::raster::draw_mesh;
use crate::geometry::primitives::{cuboid, icosphere};
use crate::geometry::{Aabb, Mesh};
use crate::hand::{Hand, HandShapes, Kinematics, link_meshes};

/// The object's colour.
const OBJECT: Rgb = [190, 190, 190];
/// The hand's colour.
const HAND: Rgb = [120, 130, 150];
/// Marker sizes (m): warped contacts as balls, actual contacts as cubes, normals as sticks.
const WARPED_RADIUS: f64 = 0.004;
const CONTACT_SIZE: f64 = 0.006;
const NORMAL_LENGTH: f64 = 0.015;

/// One mesh of a scene.
#[derive(Debug, Clone)]
pub struct SceneMesh {
    /// What it is: `object`, a link name, `warped 2 (index_distal)`, `contact 0 (thumb_distal)`.
    pub name: String,
    /// The mesh, in the object frame (m).
    pub mesh: Mesh,
    /// Its colour.
    pub colour: Rgb,
}

/// Meshes to draw together.
#[derive(Debug, Clone, Default)]
pub struct RenderScene {
    /// The meshes, drawn in order.
    pub meshes: Vec<SceneMesh>,
}

/// A contact to mark: its hand link, the object point (m) and the outward normal.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// The hand link.
    pub link: String,
    /// The object point (m).
    pub point: Point3<f64>,
    /// The outward normal, where known.
    pub normal: Option<UnitVector3<f64>>,
}

impl Marker {
    /// Markers from parallel lists, as a database row stores them: per contact its link, point
    /// (m) and outward normal (missing or zero normals give none).
    pub fn list(links: &[String], points: &[[f64; 3]], normals: &[[f64; 3]]) -> Vec<Marker> {
        links
            .iter()
            .zip(points)
            .enumerate()
            .map(|(i, (link, p))| Marker {
                link: link.clone(),
                point: Point3::from(*p),
                normal: normals.get(i).and_then(|n| UnitVector3::try_new(Vector3::from(*n), 1e-9)),
            })
            .collect()
    }
}

impl RenderScene {
    /// The box around every mesh.
    pub fn bounds(&self) -> Aabb {
        let mut points = self.meshes.iter().flat_map(|m| m.mesh.vertices().iter());
        let first = points.next().copied().unwrap_or_else(Point3::origin);
        points.fold(Aabb { min: first, max: first }, |b, p| Aabb {
            min: b.min.inf(p),
            max: b.max.sup(p),
        })
    }

    /// The scene drawn into a `width x height` image through the fixed three-quarter camera fit
    /// to its bounds.
    pub fn render(&self, width: usize, height: usize, background: Rgb) -> Image {
        let mut image = Image::new(width, height, background);
        self.draw(&mut image, (0, 0), (width, height));
        image
    }

    /// Draws the scene into the `size` viewport of `image` at `corner`.
    pub fn draw(&self, image: &mut Image, corner: (usize, usize), size: (usize, usize)) {
        let camera = Camera::fit(&self.bounds(), corner, size);
        for part in &self.meshes {
            draw_mesh(image, &part.mesh, &camera, |_| part.colour);
        }
    }
}

/// The scene of a grasp: `object`, the hand at `pose` (hand frame to object frame) and `q` as
/// its collision shapes (or no hand for `None`), the `warped` contacts it reached for as balls
/// and its actual `contacts` as cubes, both with normal sticks, coloured per link so that a
/// warped contact and the contact its link made share a colour (as the paper's Fig. 1).
pub fn grasp_scene(
    object: &Mesh,
    hand: Option<(&Hand, &HandShapes, &Isometry3<f64>, &[f64])>,
    warped: &[Marker],
    contacts: &[Marker],
) -> RenderScene {
    let mut scene = RenderScene::default();
    scene.meshes.push(SceneMesh { name: "object".into(), mesh: object.clone(), colour: OBJECT });
    if let Some((hand, shapes, pose, q)) = hand {
        let mut kinematics = Kinematics::new(&hand.model);
        kinematics.update(&hand.model, pose, q);
        for (link, mesh) in link_meshes(shapes, &kinematics) {
            scene.meshes.push(SceneMesh {
                name: hand.model.links[link].clone(),
                mesh,
                colour: HAND,
            });
        }
    }
    let mut links: Vec<&str> = warped.iter().chain(contacts).map(|m| m.link.as_str()).collect();
    links.sort_unstable();
    links.dedup();
    let colour = |link: &str| palette(links.iter().position(|l| *l == link).unwrap_or(0));
    let ball = icosphere(WARPED_RADIUS, 1);
    let cube = cuboid([CONTACT_SIZE; 3]);
    for (kind, markers, shape) in [("warped", warped, &ball), ("contact", contacts, &cube)] {
        for (i, m) in markers.iter().enumerate() {
            let name = format!("{kind} {i} ({})", m.link);
            let at = Isometry3::from_parts(Translation3::from(m.point.coords), Default::default());
            scene.meshes.push(SceneMesh {
                name: name.clone(),
                mesh: shape.transformed(&at),
                colour: colour(&m.link),
            });
            if let Some(n) = m.normal {
                scene.meshes.push(SceneMesh {
                    name: format!("{name} normal"),
                    mesh: stick(&m.point, &n),
                    colour: colour(&m.link),
                });
            }
        }
    }
    scene
}

/// A thin box from `from` along `direction`, NORMAL_LENGTH long.
fn stick(from: &Point3<f64>, direction: &UnitVector3<f64>) -> Mesh {
    let rotation = Rotation3::rotation_between(&Vector3::z(), direction)
        .unwrap_or_else(|| Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
    let centre = from + direction.into_inner() * (0.5 * NORMAL_LENGTH);
    let motion = Isometry3::from_parts(Translation3::from(centre.coords), rotation.into());
    cuboid([0.0012, 0.0012, NORMAL_LENGTH]).transformed(&motion)
}

/// Draws a frame `width` pixels wide just inside the viewport.
pub fn frame(
    image: &mut Image,
    corner: (usize, usize),
    size: (usize, usize),
    colour: Rgb,
    width: usize,
) {
    let (x0, y0) = corner;
    let (w, h) = size;
    for y in y0..(y0 + h).min(image.height) {
        for x in x0..(x0 + w).min(image.width) {
            let edge =
                x < x0 + width || y < y0 + width || x + width >= x0 + w || y + width >= y0 + h;
            if edge {
                image.set(x, y, colour);
            }
        }
    }
}
