//! The exact surflet-distance nearest neighbour equals brute force on random clouds.

use nalgebra::{Point3, UnitVector3, Vector3};
use proptest::prelude::*;
use warpgrasp::geometry::{
    Surflet, SurfletCloud, k_nearest_surflets_brute_force, nearest_surflet_brute_force,
};

fn surflet((p, n): ([f64; 3], [f64; 3])) -> Surflet {
    let n = Vector3::from(n);
    let normal = if n.norm() > 1e-3 { UnitVector3::new_normalize(n) } else { Vector3::z_axis() };
    Surflet::new(Point3::from(p), normal)
}

fn arb_surflet(extent: f64) -> impl Strategy<Value = Surflet> {
    (prop::array::uniform3(-extent..extent), prop::array::uniform3(-1.0..1.0f64)).prop_map(surflet)
}

/// Surflets on the plane z = 0 whose normals are +z or -z at random: a thin two-sided wall, where
/// the nearest point by position is often the wrong side.
fn arb_wall_surflet() -> impl Strategy<Value = Surflet> {
    (prop::array::uniform2(-0.05..0.05f64), any::<bool>())
        .prop_map(|([x, y], up)| surflet(([x, y, 0.0], [0.0, 0.0, if up { 1.0 } else { -1.0 }])))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn random_clouds(cloud in prop::collection::vec(arb_surflet(0.1), 1..400),
                     queries in prop::collection::vec(arb_surflet(0.15), 1..20)) {
        let index = SurfletCloud::new(cloud.clone());
        for q in &queries {
            prop_assert_eq!(index.nearest_surflet(q), nearest_surflet_brute_force(&cloud, q));
        }
    }

    #[test]
    fn two_sided_walls(cloud in prop::collection::vec(arb_wall_surflet(), 1..400),
                       queries in prop::collection::vec(arb_surflet(0.06), 1..20)) {
        let index = SurfletCloud::new(cloud.clone());
        for q in &queries {
            prop_assert_eq!(index.nearest_surflet(q), nearest_surflet_brute_force(&cloud, q));
        }
    }

    #[test]
    fn k_nearest_equals_sorted_brute_force(cloud in prop::collection::vec(arb_surflet(0.1), 1..400),
                                           q in arb_surflet(0.15), k in 1usize..120) {
        let index = SurfletCloud::new(cloud.clone());
        prop_assert_eq!(index.k_nearest_surflets(&q, k), k_nearest_surflets_brute_force(&cloud, &q, k));
    }

    #[test]
    fn duplicated_points_tie_to_the_lower_index(cloud in prop::collection::vec(arb_surflet(0.01), 1..50),
                                                 q in arb_surflet(0.01)) {
        // Every surflet twice: the answer must be the first copy, as brute force says.
        let doubled: Vec<_> = cloud.iter().chain(&cloud).copied().collect();
        let index = SurfletCloud::new(doubled.clone());
        let found = index.nearest_surflet(&q).unwrap();
        prop_assert_eq!(Some(found), nearest_surflet_brute_force(&doubled, &q));
        prop_assert!(found.index < cloud.len());
    }
}

#[test]
fn queries_from_many_threads_at_once_agree() {
    let cloud: Vec<_> = (0..2000)
        .map(|i| {
            let t = i as f64 * 0.618;
            surflet(([t.sin() * 0.1, t.cos() * 0.1, (i as f64) * 1e-4], [t.cos(), t.sin(), 0.3]))
        })
        .collect();
    let index = SurfletCloud::new(cloud.clone());
    std::thread::scope(|scope| {
        for thread in 0..4 {
            let (index, cloud) = (&index, &cloud);
            scope.spawn(move || {
                for i in (thread..cloud.len()).step_by(4) {
                    let q = Surflet::new(
                        cloud[i].point + Vector3::new(0.001, 0.0, 0.0),
                        -cloud[i].normal,
                    );
                    assert_eq!(index.nearest_surflet(&q), nearest_surflet_brute_force(cloud, &q));
                }
            });
        }
    });
}
