//! Software rendering of meshes to images, without a display or GPU: a fixed three-quarter
//! orthographic camera fit to a bounding box, a z-buffered triangle rasteriser with Lambert
//! shading, and PNG output; grasp scenes (object, hand, contact markers) as pictures or glTF
//! binary files. For pictures of datasets and grasps (`warpgrasp show`).

mod camera;
mod gltf;
mod image;
mod raster;
mod scene;
mod sheet;

pub use camera::Camera;
pub use gltf::{glb, write_glb};
pub use image::{Image, Rgb};
pub use raster::draw_mesh;
pub use scene::{Marker, RenderScene, SceneMesh, frame, grasp_scene};
pub use sheet::contact_sheet;

/// A palette of distinct colours for part labels or contact indices, cycling.
pub fn palette(index: usize) -> Rgb {
    const COLOURS: [Rgb; 8] = [
        [0x4e, 0x79, 0xa7],
        [0xf2, 0x8e, 0x2b],
        [0xe1, 0x57, 0x59],
        [0x76, 0xb7, 0xb2],
        [0x59, 0xa1, 0x4f],
        [0xed, 0xc9, 0x48],
        [0xb0, 0x7a, 0xa1],
        [0xff, 0x9d, 0xa7],
    ];
    COLOURS[index % COLOURS.len()]
}
