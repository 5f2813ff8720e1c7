//! Grasp quality against analytic cases, invariances and degenerate input.

use std::f64::consts::TAU;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use warpgrasp::geometry::primitives;
use warpgrasp::quality::{Contact, QualityConfig, QualityEvaluator, QualityStatus, WrenchFrame};

/// An evaluator for a sphere of radius `r` centred at `c` (centre of mass c, max radius r).
fn sphere_evaluator(c: Point3<f64>, r: f64) -> QualityEvaluator {
    QualityEvaluator::new(
        WrenchFrame { centre: c, torque_scale: 1.0 / r },
        QualityConfig::default(),
    )
}

/// A contact on the unit sphere at the origin, at direction `d`.
fn on_sphere(d: Vector3<f64>) -> Contact {
    let n = d.normalize();
    Contact::new(Point3::from(n), n)
}

#[test]
fn two_antipodal_point_contacts_on_a_sphere_are_not_force_closure() {
    // Both friction cones pass through the centre: no torque about the contact axis can be
    // resisted without torsional friction.
    let q = sphere_evaluator(Point3::origin(), 1.0)
        .evaluate(&[on_sphere(Vector3::x()), on_sphere(-Vector3::x())]);
    assert!(!q.fc);
    assert_eq!(q.status, QualityStatus::NotForceClosure);
    assert!(q.epsilon.is_none());
}

#[test]
fn three_on_the_equator_and_one_on_each_pole_is_force_closure() {
    let mut contacts: Vec<Contact> = (0..3)
        .map(|k| {
            let a = TAU * k as f64 / 3.0;
            on_sphere(Vector3::new(a.cos(), a.sin(), 0.0))
        })
        .collect();
    contacts.push(on_sphere(Vector3::z()));
    contacts.push(on_sphere(-Vector3::z()));
    let q = sphere_evaluator(Point3::origin(), 1.0).evaluate(&contacts);
    assert!(q.fc, "{q:?}");
    assert_eq!(q.status, QualityStatus::Ok);
    assert!(q.epsilon.unwrap() > 0.0 && q.volume.unwrap() > 0.0);
    // Every wrench lies in the unit ball of force x unit torque arm, so the inscribed ball's
    // radius is below 1.
    assert!(q.epsilon.unwrap() < 1.0);
}

#[test]
fn contacts_all_on_one_face_of_a_box_are_not_force_closure() {
    let cube = primitives::cuboid([0.1, 0.1, 0.1]);
    let frame = WrenchFrame::of(&cube.mass_properties());
    let face: Vec<Contact> =
        [(-0.04, -0.04), (0.04, -0.04), (0.04, 0.04), (-0.04, 0.04), (0.0, 0.0)]
            .iter()
            .map(|&(x, y)| Contact::new(Point3::new(x, y, 0.05), Vector3::z()))
            .collect();
    let q = QualityEvaluator::new(frame, QualityConfig::default()).evaluate(&face);
    assert!(!q.fc, "{q:?}");
}

#[test]
fn epsilon_is_invariant_to_rigid_motion_and_uniform_scale() {
    // A 0.2 x 0.1 x 0.3 box, centre of mass at the origin, one contact on each face, off centre
    // so that every lever arm has a tangential part (which orients the friction pyramids).
    let cube = primitives::cuboid([0.2, 0.1, 0.3]);
    let mass = cube.mass_properties();
    let contacts = [
        ([0.1, 0.02, 0.05], [1.0, 0.0, 0.0]),
        ([-0.1, -0.03, 0.1], [-1.0, 0.0, 0.0]),
        ([0.04, 0.05, -0.07], [0.0, 1.0, 0.0]),
        ([-0.05, -0.05, 0.02], [0.0, -1.0, 0.0]),
        ([0.03, -0.02, 0.15], [0.0, 0.0, 1.0]),
        ([-0.06, 0.03, -0.15], [0.0, 0.0, -1.0]),
    ]
    .map(|(p, n)| Contact::new(Point3::from(p), Vector3::from(n)));
    let frame = WrenchFrame::of(&mass);
    let base = QualityEvaluator::new(frame, QualityConfig::default()).evaluate(&contacts);
    assert!(base.fc, "{base:?}");
    let motion = Isometry3::from_parts(
        Translation3::new(3.0, -7.0, 11.0),
        UnitQuaternion::from_euler_angles(0.3, -1.1, 2.0),
    );
    for scale in [0.001, 1.0, 40.0] {
        let moved: Vec<Contact> = contacts
            .iter()
            .map(|c| Contact::new(motion * (c.point * scale), motion * c.normal))
            .collect();
        let frame = WrenchFrame {
            centre: motion * (mass.centre_of_mass * scale),
            torque_scale: 1.0 / (mass.max_radius * scale),
        };
        let q = QualityEvaluator::new(frame, QualityConfig::default()).evaluate(&moved);
        assert!(q.fc);
        let (e, e0) = (q.epsilon.unwrap(), base.epsilon.unwrap());
        assert!((e / e0 - 1.0).abs() < 1e-9, "scale {scale}: {e} vs {e0}");
        assert!((q.volume.unwrap() / base.volume.unwrap() - 1.0).abs() < 1e-9);
        assert_eq!(q.epsilon_ratio(&base).map(|r| (r - 1.0).abs() < 1e-9), Some(true));
    }
}

#[test]
fn degenerate_contact_sets_get_a_status_never_a_panic_or_nan() {
    let mut evaluator = sphere_evaluator(Point3::origin(), 1.0);
    let one = [on_sphere(Vector3::x())];
    let coincident = [on_sphere(Vector3::x()); 6];
    let zero_normal = [on_sphere(Vector3::x()), Contact::new(Point3::origin(), Vector3::zeros())];
    let nan_point =
        [on_sphere(Vector3::x()), Contact::new(Point3::new(f64::NAN, 0.0, 0.0), Vector3::x())];
    let sets: [&[Contact]; 5] = [&[], &one, &coincident, &zero_normal, &nan_point];
    let results = evaluator.evaluate_batch(sets);
    let statuses: Vec<_> = results.iter().map(|q| q.status).collect();
    assert_eq!(
        statuses,
        [
            QualityStatus::TooFewContacts,
            QualityStatus::TooFewContacts,
            QualityStatus::NotForceClosure,
            QualityStatus::InvalidContact,
            QualityStatus::InvalidContact,
        ]
    );
    for q in &results {
        assert!(!q.fc && q.epsilon.is_none() && q.volume.is_none() && q.fc_margin.is_finite());
    }
}

#[test]
fn the_fast_epsilon_equals_the_full_hull_epsilon_on_sampled_grasps() {
    use warpgrasp::geometry::{SampleSize, SamplingConfig, sample_surface};
    use warpgrasp::quality::QualityMeasures;
    let mesh = primitives::cuboid([0.05, 0.08, 0.2]);
    let frame = WrenchFrame::of(&mesh.mass_properties());
    let fast_config = QualityConfig { measures: QualityMeasures::Epsilon, ..Default::default() };
    let mut full = QualityEvaluator::new(frame, QualityConfig::default());
    let mut fast = QualityEvaluator::new(frame, fast_config);
    let mut compared = 0;
    for seed in 0..40 {
        let config = SamplingConfig { size: SampleSize::Count(4 + seed as usize % 12), seed };
        let contacts: Vec<Contact> = sample_surface(&mesh, &config)
            .unwrap()
            .surflets
            .into_iter()
            .map(Contact::from)
            .collect();
        let (a, b) = (full.evaluate(&contacts), fast.evaluate(&contacts));
        assert_eq!(a.fc, b.fc);
        assert!(b.volume.is_none());
        if let (Some(ea), Some(eb)) = (a.epsilon, b.epsilon) {
            assert!((ea / eb - 1.0).abs() < 1e-9, "seed {seed}: {ea} vs {eb}");
            compared += 1;
        }
    }
    assert!(compared > 10, "only {compared} force-closure sets");
}
