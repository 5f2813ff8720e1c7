//! The rapier world of one validation run (the only module that uses rapier): the object as a
//! free rigid body, the hand links as kinematic bodies that follow a joint trajectory, a
//! constant acceleration on the object.

use nalgebra::{Isometry3, Vector3};
use rapier3d_f64::dynamics::{
    CCDSolver, FrictionModel, ImpulseJointSet, IntegrationParameters, IslandManager,
    MultibodyJointSet, RigidBodyBuilder, RigidBodyHandle, RigidBodySet, SoftBodySet,
};
use rapier3d_f64::geometry::{
    BroadPhaseBvh, ColliderBuilder, ColliderSet, Group, InteractionGroups, InteractionTestMode,
    NarrowPhase, SharedShape,
};
use rapier3d_f64::math::{Pose, Vector};
use rapier3d_f64::parry::transformation::vhacd::VHACDParameters;
use rapier3d_f64::pipeline::PhysicsPipeline;

use super::config::ValidateConfig;
use crate::error::{Error, Result};
use crate::geometry::Mesh;
use crate::hand::{HandShapes, Kinematics};

/// The object as the simulation sees it, built once per object and shared.
pub struct SimObject {
    shape: SharedShape,
    mass: f64,
}

impl std::fmt::Debug for SimObject {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SimObject").field("mass", &self.mass).finish()
    }
}

impl SimObject {
    /// The object of `mesh` (object frame, outward faces) with `config.density`.
    pub fn new(mesh: &Mesh, config: &ValidateConfig) -> Result<Self> {
        let vertices: Vec<Vector> =
            mesh.vertices().iter().map(|p| Vector::new(p.x, p.y, p.z)).collect();
        // A convex decomposition, not the triangle mesh: a mesh has no inside, so fingers
        // pressed a millimetre into it catch on its triangles instead of pushing it.
        let parameters = VHACDParameters {
            resolution: config.decomposition_resolution,
            max_convex_hulls: config.max_convex_hulls,
            ..VHACDParameters::default()
        };
        let triangles = mesh.triangles();
        let shape = std::panic::catch_unwind(|| {
            SharedShape::convex_decomposition_with_params(&vertices, triangles, &parameters)
        })
        .map_err(|_| Error::InvalidParameter {
            name: "object mesh",
            detail: "its convex decomposition came out empty; is the mesh closed?".into(),
        })?;
        let mass = config.density * mesh.mass_properties().volume.abs();
        Ok(Self { shape, mass })
    }

    /// The object's mass (kg).
    pub fn mass(&self) -> f64 {
        self.mass
    }
}

/// Where the object went, relative to the (fixed) hand, by the end of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// Displacement of the object's centre of mass (m).
    pub displacement: f64,
    /// Rotation of the object (rad).
    pub rotation: f64,
}

/// Runs one validation: the hand links follow `trajectory(s)` (joint vectors for s from 0 to 1
/// over the squeeze time, then held), with `hand_pose` fixed; from the squeezed state the
/// object is accelerated by each of `accelerations` in turn (object frame, m/s^2), and where it
/// went is measured from where it started.
pub fn simulate(
    object: &SimObject,
    shapes: &HandShapes,
    model: &crate::hand::HandModel,
    hand_pose: &Isometry3<f64>,
    trajectory: &dyn Fn(f64) -> Vec<f64>,
    accelerations: &[Vector3<f64>],
    config: &ValidateConfig,
) -> Vec<Motion> {
    let mut bodies = RigidBodySet::new();
    let mut colliders = ColliderSet::new();
    let object_groups =
        InteractionGroups::new(Group::GROUP_1, Group::ALL, InteractionTestMode::And);
    let hand_groups =
        InteractionGroups::new(Group::GROUP_2, Group::GROUP_1, InteractionTestMode::And);
    let body = bodies.insert(RigidBodyBuilder::dynamic().can_sleep(false));
    colliders.insert_with_parent(
        ColliderBuilder::new(object.shape.clone())
            .mass(object.mass)
            .friction(config.friction)
            .collision_groups(object_groups),
        body,
        &mut bodies,
    );
    let start_centre = bodies[body].center_of_mass();
    let start_rotation = *bodies[body].rotation();

    let mut kinematics = Kinematics::new(model);
    kinematics.update(model, hand_pose, &trajectory(0.0));
    let mut links: Vec<(usize, RigidBodyHandle)> = Vec::new();
    for (link, range) in shapes.by_link.iter().enumerate() {
        if range.is_empty() {
            continue;
        }
        let handle = bodies.insert(
            RigidBodyBuilder::kinematic_position_based()
                .pose(Pose::from(*kinematics.link_pose(link))),
        );
        for shape in &shapes.shapes[range.clone()] {
            colliders.insert_with_parent(
                ColliderBuilder::new(shape.shape.clone())
                    .position(Pose::from(shape.origin))
                    .friction(config.friction)
                    .collision_groups(hand_groups),
                handle,
                &mut bodies,
            );
        }
        links.push((link, handle));
    }

    // Coulomb friction cones as in the quality model; no contact recycling and tolerances at
    // the 10 cm scale of hand-held objects.
    let parameters = IntegrationParameters {
        dt: config.dt,
        num_solver_iterations: config.substeps.max(1),
        friction_model: FrictionModel::Coulomb,
        contact_recycling: false,
        length_unit: 0.1,
        ..IntegrationParameters::default()
    };
    let mut world = World {
        islands: IslandManager::new(),
        broad_phase: BroadPhaseBvh::new(),
        narrow_phase: NarrowPhase::new(),
        bodies,
        colliders,
        impulse_joints: ImpulseJointSet::new(),
        multibody_joints: MultibodyJointSet::new(),
        soft_bodies: SoftBodySet::new(),
        ccd: CCDSolver::new(),
    };
    let mut pipeline = PhysicsPipeline::new();
    let squeeze_steps = (config.squeeze_time / config.dt).ceil().max(1.0) as usize;
    let load_steps = (config.load_time / config.dt).ceil() as usize;
    for step in 0..squeeze_steps {
        let s = (step + 1) as f64 / squeeze_steps as f64;
        kinematics.update(model, hand_pose, &trajectory(s));
        for &(link, handle) in &links {
            world.bodies[handle]
                .set_next_kinematic_position(Pose::from(*kinematics.link_pose(link)));
        }
        world.step(&mut pipeline, Vector3::zeros(), &parameters);
    }
    // Each load starts from the same squeezed state.
    accelerations
        .iter()
        .map(|acceleration| {
            let mut loaded = world.clone();
            for _ in 0..load_steps {
                loaded.step(&mut pipeline, *acceleration, &parameters);
            }
            let end = &loaded.bodies[body];
            let displacement = (end.center_of_mass() - start_centre).length();
            let rotation = end.rotation().angle_between(start_rotation);
            Motion {
                displacement: if displacement.is_finite() { displacement } else { f64::INFINITY },
                rotation: if rotation.is_finite() { rotation } else { f64::INFINITY },
            }
        })
        .collect()
}

/// Everything a rapier step needs besides the pipeline, cloneable to branch a simulation.
#[derive(Clone)]
struct World {
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
}

impl World {
    fn step(
        &mut self,
        pipeline: &mut PhysicsPipeline,
        gravity: Vector3<f64>,
        parameters: &IntegrationParameters,
    ) {
        pipeline.step(
            Vector::new(gravity.x, gravity.y, gravity.z),
            parameters,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
    }
}
