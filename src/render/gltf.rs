//! glTF 2.0 binary (.glb) output of a [`RenderScene`] (the only module that uses gltf-json): one node
//! per mesh, named after what it is, with flat per-face normals and a colour material each.

use std::path::Path;

use gltf_json as json;
use json::validation::{Checked, USize64};

use super::scene::RenderScene;
use crate::error::{Error, Result};
use crate::io::write_atomically;

/// Writes `scene` as a binary glTF file at `path` (atomically).
pub fn write_glb(scene: &RenderScene, path: &Path) -> Result<()> {
    let bytes = glb(scene).map_err(|e| match e {
        Error::Encoding { detail, .. } => {
            Error::InvalidFile { path: path.into(), kind: "glTF output", detail }
        }
        other => other,
    })?;
    write_atomically(path, &bytes)
}

/// The scene as .glb bytes.
pub fn glb(scene: &RenderScene) -> Result<Vec<u8>> {
    let mut root = json::Root {
        asset: json::Asset {
            copyright: None,
            extensions: None,
            extras: Default::default(),
            generator: Some(format!("warpgrasp {}", env!("CARGO_PKG_VERSION"))),
            min_version: None,
            version: "2.0".into(),
        },
        ..Default::default()
    };
    let mut bin: Vec<u8> = Vec::new();
    let buffer = root.push(json::Buffer {
        byte_length: USize64(0),
        name: None,
        uri: None,
        extensions: None,
        extras: Default::default(),
    });
    let mut nodes = Vec::new();
    for part in &scene.meshes {
        // Flat shading: every triangle gets its own three vertices and its face normal.
        let (mut positions, mut normals) = (Vec::new(), Vec::new());
        for (f, t) in part.mesh.triangles().iter().enumerate() {
            let n = part.mesh.scaled_normal(f);
            let n = if n.norm() > 0.0 { n.normalize() } else { n };
            for &v in t {
                let p = part.mesh.vertices()[v as usize];
                positions.push([p.x as f32, p.y as f32, p.z as f32]);
                normals.push([n.x as f32, n.y as f32, n.z as f32]);
            }
        }
        let (min, max) =
            positions.iter().fold(([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]), |(lo, hi), p| {
                (std::array::from_fn(|i| lo[i].min(p[i])), std::array::from_fn(|i| hi[i].max(p[i])))
            });
        let mut view_of = |data: &[[f32; 3]], root: &mut json::Root| {
            let offset = bin.len();
            for v in data.iter().flatten() {
                bin.extend_from_slice(&v.to_le_bytes());
            }
            root.push(json::buffer::View {
                buffer,
                byte_length: USize64::from(bin.len() - offset),
                byte_offset: Some(USize64::from(offset)),
                byte_stride: None,
                name: None,
                target: Some(Checked::Valid(json::buffer::Target::ArrayBuffer)),
                extensions: None,
                extras: Default::default(),
            })
        };
        let accessor = |view, count: usize, bounds: Option<([f32; 3], [f32; 3])>| json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(count),
            component_type: Checked::Valid(json::accessor::GenericComponentType(
                json::accessor::ComponentType::F32,
            )),
            extensions: None,
            extras: Default::default(),
            type_: Checked::Valid(json::accessor::Type::Vec3),
            min: bounds.map(|b| json::Value::from(b.0.to_vec())),
            max: bounds.map(|b| json::Value::from(b.1.to_vec())),
            name: None,
            normalized: false,
            sparse: None,
        };
        let position_view = view_of(&positions, &mut root);
        let normal_view = view_of(&normals, &mut root);
        let position = root.push(accessor(position_view, positions.len(), Some((min, max))));
        let normal = root.push(accessor(normal_view, normals.len(), None));
        let [r, g, b] = part.colour.map(|c| f32::from(c) / 255.0);
        let material = root.push(json::Material {
            name: Some(part.name.clone()),
            pbr_metallic_roughness: json::material::PbrMetallicRoughness {
                base_color_factor: json::material::PbrBaseColorFactor([r, g, b, 1.0]),
                metallic_factor: json::material::StrengthFactor(0.0),
                roughness_factor: json::material::StrengthFactor(0.8),
                ..Default::default()
            },
            ..Default::default()
        });
        let mesh = root.push(json::Mesh {
            extensions: None,
            extras: Default::default(),
            name: Some(part.name.clone()),
            primitives: vec![json::mesh::Primitive {
                attributes: [
                    (Checked::Valid(json::mesh::Semantic::Positions), position),
                    (Checked::Valid(json::mesh::Semantic::Normals), normal),
                ]
                .into_iter()
                .collect(),
                extensions: None,
                extras: Default::default(),
                indices: None,
                material: Some(material),
                mode: Checked::Valid(json::mesh::Mode::Triangles),
                targets: None,
            }],
            weights: None,
        });
        nodes.push(root.push(json::Node {
            mesh: Some(mesh),
            name: Some(part.name.clone()),
            ..Default::default()
        }));
    }
    root.buffers[0].byte_length = USize64::from(bin.len());
    let scene_index = root.push(json::Scene {
        extensions: None,
        extras: Default::default(),
        name: Some("grasp".into()),
        nodes,
    });
    root.scene = Some(scene_index);
    let mut text = root
        .to_vec()
        .map_err(|e| Error::Encoding { what: "a glTF scene", detail: e.to_string() })?;
    while !text.len().is_multiple_of(4) {
        text.push(b' ');
    }
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + text.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(text.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&text);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    Ok(out)
}
