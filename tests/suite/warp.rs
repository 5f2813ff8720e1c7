//! Contact warping: identity cases, ground truth, pruned equals brute force, bad input.

use std::path::Path;

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use warpgrasp::Error;
use warpgrasp::align::{AlignConfig, align};
use warpgrasp::datasets::{CATEGORIES, GroundTruth, generate_instance};
use warpgrasp::geometry::{
    Mesh, SampleSize, SamplingConfig, Surflet, SurfletCloud, sample_surface,
};
use warpgrasp::io::{LoadOptions, load_mesh};
use warpgrasp::warp::{SourceContact, WarpConfig, WarpSearch, warp_contacts};

fn cloud(mesh: &Mesh, seed: u64) -> SurfletCloud {
    SurfletCloud::new(
        sample_surface(mesh, &SamplingConfig { seed, ..Default::default() }).unwrap().surflets,
    )
}

fn contacts_on(mesh: &Mesh, count: usize, seed: u64) -> Vec<SourceContact> {
    sample_surface(mesh, &SamplingConfig { size: SampleSize::Count(count), seed })
        .unwrap()
        .surflets
        .iter()
        .map(|s| SourceContact {
            point: s.point,
            normal: s.normal.into_inner(),
            link: Some("index_distal".into()),
            weight: 1.0,
        })
        .collect()
}

fn drill() -> Mesh {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    load_mesh(root.join("datasets/default/drill_00.ply"), &LoadOptions::default()).unwrap()
}

#[test]
fn warping_onto_the_same_object_and_onto_a_moved_copy_returns_the_contacts() {
    let mesh = drill();
    let contacts = contacts_on(&mesh, 8, 3);
    let source = cloud(&mesh, 1);
    let motion = Isometry3::from_parts(
        Translation3::new(0.1, 0.0, -0.05),
        UnitQuaternion::from_euler_angles(0.3, 1.2, -0.4),
    );
    for (target, transform) in
        [(cloud(&mesh, 2), Isometry3::identity()), (cloud(&mesh.transformed(&motion), 2), motion)]
    {
        let alignment = align(&source, &target, &AlignConfig::default()).unwrap().transform;
        let result =
            warp_contacts(&source, &target, &alignment, &contacts, &WarpConfig::default()).unwrap();
        for (c, w) in contacts.iter().zip(&result.contacts) {
            assert_eq!(w.link.as_deref(), Some("index_distal"));
            // The minimiser of the strongest position weight, alpha = 1/0.01, lies within the
            // sampling spacing (about 2.3 mm between neighbours at the paper's density).
            let alpha = WarpConfig::default().alphas[2];
            let best = w
                .alternatives
                .iter()
                .find(|a| a.alphas.contains(&alpha))
                .expect("every alpha has a minimiser");
            let error = (best.point - transform * c.point).norm();
            assert!(error < 0.004, "contact {}: {:.1} mm", w.source_index, error * 1e3);
        }
    }
}

#[test]
fn warped_contacts_land_near_their_true_correspondents() {
    let (mut all_warped, mut all_naive) = (Vec::new(), Vec::new());
    for category in &CATEGORIES {
        let (a, b) = (generate_instance(category, 3, 0), generate_instance(category, 3, 1));
        let (source, target) = (cloud(&a.mesh, 1), cloud(&b.mesh, 2));
        let alignment = align(&source, &target, &AlignConfig::default()).unwrap().transform;
        let probe =
            sample_surface(&a.mesh, &SamplingConfig { size: SampleSize::Count(12), seed: 8 })
                .unwrap();
        let contacts: Vec<SourceContact> = probe
            .surflets
            .iter()
            .map(|s| SourceContact {
                point: s.point,
                normal: s.normal.into_inner(),
                link: None,
                weight: 1.0,
            })
            .collect();
        let result =
            warp_contacts(&source, &target, &alignment, &contacts, &WarpConfig::default()).unwrap();
        let (ga, gb) = (GroundTruth::new(&a.mesh).unwrap(), GroundTruth::new(&b.mesh).unwrap());
        let (mut warped, mut naive) = (Vec::new(), Vec::new());
        for (k, (s, o)) in probe.surflets.iter().zip(&probe.origins).enumerate() {
            let Some(truth) = ga.correspond(o.face, o.barycentric, &gb) else { continue };
            let best = &result.contacts[k].alternatives[result.variants[0].choices[k]];
            warped.push((best.point - truth.point).norm());
            let moved = Surflet::new(alignment * s.point, alignment.rotation * s.normal);
            let nearest = &target.surflets()[target.k_nearest(&moved.point, 1)[0].index];
            naive.push((nearest.point - truth.point).norm());
        }
        let median = |v: &mut Vec<f64>| {
            v.sort_by(f64::total_cmp);
            (v[v.len() / 2], v[v.len() * 9 / 10])
        };
        let ((wm, w90), (nm, n90)) = (median(&mut warped.clone()), median(&mut naive.clone()));
        println!(
            "{}: warped median {:.1} mm, p90 {:.1} mm; naive median {:.1} mm, p90 {:.1} mm; {:.0} % assignments skipped",
            category.name,
            wm * 1e3,
            w90 * 1e3,
            nm * 1e3,
            n90 * 1e3,
            100.0 * result.stats.skipped_fraction
        );
        all_warped.extend(warped);
        all_naive.extend(naive);
    }
    let pooled = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (warped, naive) = (pooled(&mut all_warped), pooled(&mut all_naive));
    println!("pooled: warped median {:.2} mm, nearest point {:.2} mm", warped * 1e3, naive * 1e3);
    // Warping beats no warping: the pooled median error of the warped contacts is at most 0.8
    // times that of the aligned contacts' nearest target points (the same alignment, so the
    // warp's own gain; 4.9 against 6.6 mm when written), and under the stated bound, BOUND_MM,
    // which holds it should the alignment, and with it the baseline, get worse.
    const BOUND_MM: f64 = 6.0;
    assert!(warped <= 0.8 * naive, "warped {:.2} mm against {:.2} mm", warped * 1e3, naive * 1e3);
    assert!(warped < BOUND_MM * 1e-3, "median {:.2} mm", warped * 1e3);
}

#[test]
fn pruned_search_equals_brute_force_including_ties() {
    let mesh = drill();
    let sparse = |seed| {
        sample_surface(&mesh, &SamplingConfig { size: SampleSize::Count(4000), seed })
            .unwrap()
            .surflets
    };
    let source = SurfletCloud::new(sparse(1));
    // Every target surflet twice: equal D for two candidates, decided by the lower index.
    let doubled: Vec<Surflet> = sparse(2).iter().flat_map(|s| [*s, *s]).collect();
    for (name, target) in
        [("plain", SurfletCloud::new(sparse(2))), ("doubled", SurfletCloud::new(doubled))]
    {
        for seed in 0..6 {
            let contacts = contacts_on(&mesh, 3, 100 + seed);
            let motion = Isometry3::from_parts(
                Translation3::new(0.002 * seed as f64, 0.0, 0.001),
                UnitQuaternion::from_euler_angles(0.05 * seed as f64, 0.0, 0.02),
            );
            let pruned =
                WarpConfig { candidates: 25, max_contact_distance: 0.02, ..Default::default() };
            let brute = WarpConfig { search: WarpSearch::BruteForce, ..pruned.clone() };
            let a = warp_contacts(&source, &target, &motion, &contacts, &pruned).unwrap();
            let b = warp_contacts(&source, &target, &motion, &contacts, &brute).unwrap();
            assert_eq!(a.contacts, b.contacts, "{name}, seed {seed}");
            assert_eq!(a.variants, b.variants, "{name}, seed {seed}");
            assert!(a.stats.assignments <= b.stats.assignments);
        }
    }
}

#[test]
fn a_contact_off_the_surface_is_rejected_with_its_index() {
    let mesh = drill();
    let mut contacts = contacts_on(&mesh, 3, 1);
    contacts[2].point.x += 0.02;
    let (source, target) = (cloud(&mesh, 1), cloud(&mesh, 2));
    match warp_contacts(&source, &target, &Isometry3::identity(), &contacts, &WarpConfig::default())
    {
        Err(Error::InvalidContact { index: 2, detail }) => {
            assert!(detail.contains("mm from the source surface"), "{detail}")
        }
        other => panic!("expected contact 2 to be rejected, got {other:?}"),
    }
}
