//! Mean shift over rigid poses, with the rotation handled on the unit-quaternion sphere.
//!
//! A pose is represented by the rotation `q` and the image `c` of a fixed source point (the
//! source centroid), so translation and rotation are decoupled. Poses are embedded in R^7 as
//! `(c / sigma_t, 2 q / sigma_r)`, whose Euclidean distance is `sqrt(|dc|^2 / sigma_t^2 +
//! (theta / sigma_r)^2)` up to O(theta^3) for a rotation difference theta, with both `q` and `-q`
//! inserted so the double cover does not split a cluster. The kernel is Gaussian with unit
//! bandwidth in that embedding, cut off at 2. The rotation mean is the normalised sum of the
//! neighbours' quaternions, each sign-aligned with the current estimate (the chordal L2 mean).

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// Kernel cut-off radius in bandwidths.
const CUTOFF: f64 = 2.0;
/// Iterations stop when a step is shorter than this (bandwidths).
const CONVERGED: f64 = 1e-4;
/// Iteration cap per seed.
const MAX_ITERATIONS: usize = 50;
/// Converged seeds closer than this (bandwidths) are one mode.
const MERGE: f64 = 0.5;

/// A pose sample: rotation and the image of the source reference point (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct PoseSample {
    pub rotation: UnitQuaternion<f64>,
    pub centre: Vector3<f64>,
}

/// A density mode: the pose and the kernel density there (a weighted count of samples).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct PoseMode {
    pub pose: PoseSample,
    pub density: f64,
}

/// Finds the density modes of `samples`, starting from the samples at `seeds`, strongest first.
pub(super) fn mean_shift(
    samples: &[PoseSample],
    seeds: impl IntoIterator<Item = usize>,
    translation_bandwidth: f64,
    rotation_bandwidth: f64,
) -> Vec<PoseMode> {
    let embed = |p: &PoseSample, sign: f64| -> [f64; 7] {
        let (c, q) = (
            p.centre / translation_bandwidth,
            p.rotation.coords * (2.0 * sign / rotation_bandwidth),
        );
        [c.x, c.y, c.z, q.x, q.y, q.z, q.w]
    };
    let points: Vec<[f64; 7]> =
        samples.iter().flat_map(|p| [embed(p, 1.0), embed(p, -1.0)]).collect();
    if points.is_empty() {
        return Vec::new();
    }
    let tree = ImmutableKdTree::<f64, 7>::new_from_slice(&points).expect("finite pose samples");
    let mut modes: Vec<PoseMode> = Vec::new();
    for seed in seeds {
        let mut current = samples[seed];
        let mut density = 0.0;
        for _ in 0..MAX_ITERATIONS {
            let query = embed(&current, 1.0);
            let (mut weight, mut centre, mut rotation) =
                (0.0, Vector3::zeros(), Quaternion::new(0.0, 0.0, 0.0, 0.0));
            tree.query(&query).within::<SquaredEuclidean<f64>>(CUTOFF * CUTOFF).unsorted().visit(
                |r| {
                    let sample = &samples[r.item as usize / 2];
                    let w = (-0.5 * r.distance).exp();
                    weight += w;
                    centre += sample.centre * w;
                    let q = sample.rotation.into_inner();
                    let aligned = if q.coords.dot(&current.rotation.coords) < 0.0 { -q } else { q };
                    rotation += aligned * w;
                },
            );
            if weight == 0.0 {
                break;
            }
            density = weight;
            let next = PoseSample {
                rotation: UnitQuaternion::new_normalize(rotation),
                centre: centre / weight,
            };
            let step =
                embedded_distance(&current, &next, translation_bandwidth, rotation_bandwidth);
            current = next;
            if step < CONVERGED {
                break;
            }
        }
        let duplicate = modes.iter_mut().find(|m| {
            embedded_distance(&m.pose, &current, translation_bandwidth, rotation_bandwidth) < MERGE
        });
        match duplicate {
            Some(m) if m.density >= density => {}
            Some(m) => *m = PoseMode { pose: current, density },
            None => modes.push(PoseMode { pose: current, density }),
        }
    }
    modes.sort_by(|a, b| b.density.total_cmp(&a.density));
    modes
}

/// The embedded distance between two poses, in bandwidths.
fn embedded_distance(a: &PoseSample, b: &PoseSample, sigma_t: f64, sigma_r: f64) -> f64 {
    let dc = (a.centre - b.centre).norm() / sigma_t;
    let dq = a.rotation.angle_to(&b.rotation) / sigma_r;
    (dc * dc + dq * dq).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_noisy_clusters_give_two_modes_at_their_centres_strongest_first() {
        let truth = [
            PoseSample {
                rotation: UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
                centre: Vector3::new(0.0, 0.0, 0.0),
            },
            PoseSample {
                rotation: UnitQuaternion::from_euler_angles(-1.0, 2.0, 0.5),
                centre: Vector3::new(0.3, 0.1, 0.0),
            },
        ];
        let mut samples = Vec::new();
        for (k, t) in truth.iter().enumerate() {
            for i in 0..(200 - 120 * k) {
                // A deterministic spread: 5 mm and 0.03 rad around the truth, symmetric.
                let s = (i as f64 * 0.7).sin();
                let c = (i as f64 * 1.3).cos();
                let rotation = t.rotation
                    * UnitQuaternion::from_scaled_axis(Vector3::new(
                        0.03 * s,
                        -0.03 * c,
                        0.02 * s * c,
                    ));
                samples.push(PoseSample {
                    rotation,
                    centre: t.centre + Vector3::new(0.005 * s, 0.005 * c, -0.004 * s * c),
                });
            }
        }
        let modes = mean_shift(&samples, 0..samples.len(), 0.02, 0.1);
        assert_eq!(modes.len(), 2, "{modes:?}");
        for (mode, t) in modes.iter().zip(&truth) {
            assert!((mode.pose.centre - t.centre).norm() < 0.002, "{mode:?}");
            assert!(mode.pose.rotation.angle_to(&t.rotation) < 0.01);
        }
        assert!(modes[0].density > modes[1].density);
    }
}
