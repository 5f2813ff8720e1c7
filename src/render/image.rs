//! An RGB image with a depth buffer, written as PNG.

use std::path::Path;

use crate::error::{Error, Result};
use crate::io::write_atomically;

/// An 8-bit RGB colour.
pub type Rgb = [u8; 3];

/// An RGB image with a depth buffer for rasterising.
#[derive(Debug, Clone)]
pub struct Image {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    pixels: Vec<Rgb>,
    depth: Vec<f64>,
}

impl Image {
    /// An image filled with `background`, depth at minus infinity.
    pub fn new(width: usize, height: usize, background: Rgb) -> Self {
        Self {
            width,
            height,
            pixels: vec![background; width * height],
            depth: vec![f64::NEG_INFINITY; width * height],
        }
    }

    /// Writes the pixel if `depth` is nearer than what is there.
    #[inline]
    pub fn plot(&mut self, x: usize, y: usize, depth: f64, colour: Rgb) {
        let i = y * self.width + x;
        if depth > self.depth[i] {
            self.depth[i] = depth;
            self.pixels[i] = colour;
        }
    }

    /// Sets a pixel regardless of depth (for frames and overlays).
    pub fn set(&mut self, x: usize, y: usize, colour: Rgb) {
        if x < self.width && y < self.height {
            self.pixels[y * self.width + x] = colour;
        }
    }

    /// The colour at a pixel.
    pub fn get(&self, x: usize, y: usize) -> Rgb {
        self.pixels[y * self.width + x]
    }

    /// Encodes the image as PNG and writes it atomically.
    pub fn write_png(&self, path: &Path) -> Result<()> {
        let mut bytes = Vec::new();
        {
            let mut encoder = png::Encoder::new(&mut bytes, self.width as u32, self.height as u32);
            encoder.set_color(png::ColorType::Rgb);
            encoder.set_depth(png::BitDepth::Eight);
            let io = |e: png::EncodingError| Error::Io {
                path: path.to_path_buf(),
                source: std::io::Error::other(e.to_string()),
            };
            let mut writer = encoder.write_header().map_err(io)?;
            writer.write_image_data(self.pixels.as_flattened()).map_err(io)?;
        }
        write_atomically(path, &bytes)
    }
}
