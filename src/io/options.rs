//! How a mesh file is interpreted: its length unit and face orientation.

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

/// The length unit of a mesh file's coordinates. warpgrasp works in metres; coordinates are
/// multiplied by [`Units::metres_per_unit`] on load.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Units {
    /// Metres (`m`), the default: no scaling.
    #[default]
    #[serde(rename = "m")]
    Metres,
    /// Centimetres (`cm`).
    #[serde(rename = "cm")]
    Centimetres,
    /// Millimetres (`mm`), common in CAD exports.
    #[serde(rename = "mm")]
    Millimetres,
    /// Inches (`in`).
    #[serde(rename = "in")]
    Inches,
}

impl Units {
    /// Metres per file unit: the factor applied to every coordinate.
    pub fn metres_per_unit(self) -> f64 {
        match self {
            Self::Metres => 1.0,
            Self::Centimetres => 0.01,
            Self::Millimetres => 0.001,
            Self::Inches => 0.0254,
        }
    }

    /// The unit's short symbol, as accepted by [`FromStr`].
    pub fn symbol(self) -> &'static str {
        match self {
            Self::Metres => "m",
            Self::Centimetres => "cm",
            Self::Millimetres => "mm",
            Self::Inches => "in",
        }
    }
}

/// A word that names no length unit.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown length unit {0:?}; use m, cm, mm or in")]
pub struct UnknownUnit(pub String);

impl FromStr for Units {
    type Err = UnknownUnit;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "m" | "metre" | "metres" | "meter" | "meters" => Ok(Self::Metres),
            "cm" | "centimetres" | "centimeters" => Ok(Self::Centimetres),
            "mm" | "millimetres" | "millimeters" => Ok(Self::Millimetres),
            "in" | "inch" | "inches" => Ok(Self::Inches),
            other => Err(UnknownUnit(other.into())),
        }
    }
}

impl fmt::Display for Units {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.symbol())
    }
}

/// What the loader does with the faces' winding.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Orientation {
    /// Make the winding consistent across shared edges and counter-clockwise seen from outside
    /// (see [`crate::geometry::Mesh::orient_outward`]). The default: surflet normals depend on it.
    #[default]
    Outward,
    /// Keep the faces exactly as in the file.
    AsIs,
}

/// Options for [`crate::io::load_mesh`]. `LoadOptions::default()` reads metres and orients faces
/// outward.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct LoadOptions {
    /// The unit of the file's coordinates. Default: metres.
    pub units: Units,
    /// Face orientation handling. Default: [`Orientation::Outward`].
    pub orientation: Orientation,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_symbols_round_trip_and_scale() {
        for unit in [Units::Metres, Units::Centimetres, Units::Millimetres, Units::Inches] {
            assert_eq!(unit.symbol().parse::<Units>().unwrap(), unit);
        }
        assert_eq!(Units::Millimetres.metres_per_unit(), 0.001);
        assert!("furlong".parse::<Units>().unwrap_err().to_string().contains("m, cm, mm or in"));
    }
}
