//! The rapier world of one validation run (the only module that uses rapier): the object as a
//! free rigid body with its exact triangle mesh, the hand as multibodies rooted at the fixed
//! palm whose joints are driven by position motors with bounded torques, and a constant force
//! on the object.
//!
//! Every link of the hand is a dynamic body of a multibody (reduced coordinates), one per chain
//! hung from the palm (a finger), each on a fixed anchor at the palm. Each joint's
//! frames are chosen so that its coordinate is 0 at the grasp: the simulation starts exactly at
//! the planned configuration, and a motor's target is the joint's change from the grasp. A mimic
//! joint is coupled to its leader (a DoF coupling, as the tendons or linkages of a real hand
//! couple them), so only the leader's motor drives the pair.
//!
//! The hand touches the object with every link, and itself between the link pairs that
//! self-collision checks ([`HandShapes::self_pairs`]) on different fingers or a finger and the
//! palm, so a squeezing finger stops at another finger or at the palm as closing stops it
//! ([`ContactFilter`]); neighbouring links, which share a joint, pass through each other as
//! the joint turns. The checked pairs within one finger (its proximal and distal links) are not
//! simulated: a finger is one multibody, whose links rapier keeps from touching each other.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rapier3d_f64::dynamics::{
    CCDSolver, FrictionModel, GenericJointBuilder, ImpulseJointSet, IntegrationParameters,
    IslandManager, JointAxesMask, JointAxis, MassProperties, MotorModel, MultibodyDofCoupling,
    MultibodyJointSet, RigidBodyBuilder, RigidBodyHandle, RigidBodySet, SoftBodySet,
};
use rapier3d_f64::geometry::{
    BroadPhaseBvh, ColliderBuilder, ColliderSet, Group, InteractionGroups, InteractionTestMode,
    NarrowPhase, SharedShape, SolverFlags, TriMeshFlags,
};
use rapier3d_f64::math::{Pose, Vector};
use rapier3d_f64::pipeline::{ActiveHooks, PairFilterContext, PhysicsHooks, PhysicsPipeline};

use super::config::ValidateConfig;
use super::contact_mesh::contact_mesh;
use crate::error::{Error, Result};
use crate::geometry::Mesh;
use crate::hand::{Hand, HandShapes, JointKind, Kinematics};

/// The object as the simulation sees it, built once per object and shared: its triangle mesh
/// simplified within `config.mesh_tolerance` (the contact geometry; the start penetration is
/// measured against the exact mesh before a run) and the exact mesh's mass properties as a solid
/// of uniform density.
pub struct SimObject {
    shape: SharedShape,
    mass: MassProperties,
    triangles: usize,
}

impl std::fmt::Debug for SimObject {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SimObject")
            .field("mass", &self.mass.mass())
            .field("triangles", &self.triangles)
            .finish()
    }
}

impl SimObject {
    /// The object of `mesh` (object frame, outward faces) with `config.density`, its contact
    /// mesh simplified within `config.mesh_tolerance`.
    pub fn new(mesh: &Mesh, config: &ValidateConfig) -> Result<Self> {
        let points = |mesh: &Mesh| -> Vec<Vector> {
            mesh.vertices().iter().map(|p| Vector::new(p.x, p.y, p.z)).collect()
        };
        let mass = MassProperties::from_trimesh(config.density, &points(mesh), mesh.triangles());
        if !(mass.mass() > 0.0 && mass.mass().is_finite()) {
            return Err(Error::InvalidParameter {
                name: "object mesh",
                detail: "it encloses no volume, so it has no mass to simulate; is it closed and \
                         oriented outward?"
                    .into(),
            });
        }
        let contact = contact_mesh(mesh, config.mesh_tolerance);
        let triangles = contact.triangles().len();
        let shape = SharedShape::trimesh_with_flags(
            points(&contact),
            contact.triangles().to_vec(),
            TriMeshFlags::FIX_INTERNAL_EDGES,
        )
        .map_err(|e| Error::InvalidParameter {
            name: "object mesh",
            detail: format!("rapier refuses it as a triangle mesh: {e}"),
        })?;
        Ok(Self { shape, mass, triangles })
    }

    /// The number of triangles the simulation's contacts are computed against.
    pub fn triangles(&self) -> usize {
        self.triangles
    }

    /// The object's mass (kg).
    pub fn mass(&self) -> f64 {
        self.mass.mass()
    }
}

/// Where the object went, relative to the (fixed) hand, under one load.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// The largest displacement of the object's centre of mass from where it started (m), at
    /// most about `config.stop_displacement` (a run stops once the object is that far).
    pub displacement: f64,
    /// The largest rotation of the object from where it started (rad).
    pub rotation: f64,
}

/// What drives the hand: the joint vector the motors aim for (the grasp's joints pushed past
/// the grasp along the closing directions), in q order.
#[derive(Debug, Clone, PartialEq)]
pub struct Drive {
    /// The grasp's joints (rad), where the simulation starts.
    pub grasp: Vec<f64>,
    /// The motors' targets (rad).
    pub target: Vec<f64>,
}

/// The built world of one validation and the handles into it.
struct Sim {
    world: World,
    pipeline: PhysicsPipeline,
    parameters: IntegrationParameters,
    /// The object's body, if there is an object.
    object: Option<RigidBodyHandle>,
    /// One body per link of the hand model.
    links: Vec<RigidBodyHandle>,
    /// The motors: joint index, axis, stiffness.
    motors: Vec<(usize, JointAxis, f64)>,
    /// Which colliders touch.
    filter: ContactFilter,
}

/// The `user_data` of the object's collider; a link's collider carries its link index.
const OBJECT: u128 = u128::MAX;

/// Which pairs of colliders make contact: the object with every link, and two links of the hand
/// only if self-collision checks their pair (`allowed`, by link index pairs; rapier drops the
/// pairs within one finger's multibody before asking).
struct ContactFilter {
    links: usize,
    allowed: Vec<bool>,
}

impl ContactFilter {
    fn new(links: usize, shapes: &HandShapes) -> Self {
        let mut allowed = vec![false; links * links];
        for &(a, b) in &shapes.self_pairs {
            allowed[a * links + b] = true;
            allowed[b * links + a] = true;
        }
        Self { links, allowed }
    }
}

impl PhysicsHooks for ContactFilter {
    fn filter_contact_pair(&self, context: &PairFilterContext) -> Option<SolverFlags> {
        let data = |h| context.colliders.get(h).map_or(OBJECT, |c| c.user_data);
        let (a, b) = (data(context.collider1), data(context.collider2));
        if a == OBJECT || b == OBJECT {
            return Some(SolverFlags::default());
        }
        let (a, b) = (a as usize, b as usize);
        (a < self.links && b < self.links && self.allowed[a * self.links + b])
            .then(SolverFlags::default)
    }
}

impl Sim {
    /// The world with the hand at the grasp (`hand_pose`, `grasp` joints) and, if given, the
    /// object at rest in its own frame; the motors aim at the grasp.
    fn new(
        object: Option<&SimObject>,
        hand: &Hand,
        shapes: &HandShapes,
        hand_pose: &Isometry3<f64>,
        grasp: &[f64],
        config: &ValidateConfig,
    ) -> Self {
        let mut world = World::default();
        let object_groups =
            InteractionGroups::new(Group::GROUP_1, Group::ALL, InteractionTestMode::And);
        // Hand links meet the object and each other; `ContactFilter` keeps the link pairs that
        // self-collision checks.
        let hand_groups = InteractionGroups::new(
            Group::GROUP_2,
            Group::GROUP_1 | Group::GROUP_2,
            InteractionTestMode::And,
        );
        let object = object.map(|object| {
            let body = world.bodies.insert(
                RigidBodyBuilder::dynamic()
                    .can_sleep(false)
                    .additional_mass_properties(object.mass),
            );
            world.colliders.insert_with_parent(
                ColliderBuilder::new(object.shape.clone())
                    .density(0.0)
                    .friction(config.friction)
                    .collision_groups(object_groups)
                    .user_data(OBJECT),
                body,
                &mut world.bodies,
            );
            body
        });
        let model = &hand.model;
        let mut kinematics = Kinematics::new(model);
        kinematics.update(model, hand_pose, grasp);
        // One body per link, at the grasp; the root (the hand frame) fixed.
        let links: Vec<RigidBodyHandle> = (0..model.links.len())
            .map(|link| {
                let builder = if link == 0 {
                    RigidBodyBuilder::fixed()
                } else {
                    RigidBodyBuilder::dynamic().can_sleep(false)
                };
                // Links without shapes (knuckles, bases) still need a little mass in the chain.
                let builder = builder
                    .pose(Pose::from(*kinematics.link_pose(link)))
                    .additional_mass_properties(MassProperties::new(
                        Vector::ZERO,
                        config.link_mass,
                        Vector::splat(config.link_mass * 1e-4),
                    ));
                let handle = world.bodies.insert(builder);
                for shape in &shapes.shapes[shapes.by_link[link].clone()] {
                    world.colliders.insert_with_parent(
                        ColliderBuilder::new(shape.shape.clone())
                            .position(Pose::from(shape.origin))
                            .density(config.link_density)
                            .friction(config.friction)
                            .collision_groups(hand_groups)
                            .user_data(link as u128)
                            .active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS),
                        handle,
                        &mut world.bodies,
                    );
                }
                handle
            })
            .collect();
        // The joints, each with its coordinate 0 at the grasp.
        let mut motors = Vec::new();
        for (j, joint) in model.joints.iter().enumerate() {
            let g = joint.value(grasp);
            let axis_frame = UnitQuaternion::rotation_between(&Vector3::x(), &joint.axis)
                .unwrap_or_else(|| {
                    UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
                });
            let axis_frame = Isometry3::from_parts(Translation3::identity(), axis_frame);
            let frame1 = joint.origin * joint.motion(g) * axis_frame;
            let (mask, axis) = match joint.kind {
                JointKind::Revolute | JointKind::Continuous => {
                    (JointAxesMask::LOCKED_REVOLUTE_AXES, Some(JointAxis::AngX))
                }
                JointKind::Prismatic => {
                    (JointAxesMask::LOCKED_PRISMATIC_AXES, Some(JointAxis::LinX))
                }
                JointKind::Fixed => (JointAxesMask::LOCKED_FIXED_AXES, None),
            };
            let mut builder = GenericJointBuilder::new(mask)
                .local_frame1(Pose::from(frame1))
                .local_frame2(Pose::from(axis_frame))
                .contacts_enabled(false);
            if let Some(axis) = axis {
                let (lo, hi) = joint.limits;
                if lo.is_finite() && hi.is_finite() {
                    builder = builder.limits(axis, [lo - g, hi - g]);
                }
                if let (Some(_), None) = (joint.dof, joint.mimic) {
                    let effort = joint.effort.unwrap_or(config.default_effort);
                    let stiffness = effort / config.compliance_of(joint.kind);
                    builder = builder
                        .motor_model(axis, MotorModel::ForceBased)
                        .motor_position(axis, 0.0, stiffness, stiffness * config.damping_time)
                        .motor_max_force(axis, effort);
                    motors.push((j, axis, stiffness));
                }
            }
            // A chain hung from the palm gets a fixed anchor of its own at the palm: each
            // finger is then its own small multibody (a 4-DoF mass matrix instead of the whole
            // hand's), which changes nothing physically since the palm does not move.
            let parent = if joint.parent == 0 {
                world.bodies.insert(RigidBodyBuilder::fixed().pose(Pose::from(*hand_pose)))
            } else {
                links[joint.parent]
            };
            world.multibody_joints.insert(parent, links[joint.child], builder.build(), true);
        }
        // Mimic joints follow their leaders: q_child = m q_leader + o, in coordinates from the
        // grasp.
        for joint in &model.joints {
            let Some((leader, multiplier, offset)) = joint.mimic else { continue };
            let leader_joint = &model.joints[model.dofs[leader]];
            let link_id =
                |link: usize| world.multibody_joints.rigid_body_link(links[link]).copied();
            let (Some(follower), Some(driver)) =
                (link_id(joint.child), link_id(leader_joint.child))
            else {
                continue;
            };
            let axis = if joint.kind == JointKind::Prismatic { 0 } else { 3 };
            let coupling = MultibodyDofCoupling {
                link1: driver.id,
                dof1: 0,
                axis1: axis,
                link2: follower.id,
                dof2: 0,
                axis2: axis,
                coeff: multiplier,
                offset: multiplier * grasp[leader] + offset - joint.value(grasp),
            };
            if let Some(multibody) = world.multibody_joints.get_multibody_mut(driver.multibody) {
                multibody.add_dof_coupling(coupling);
            }
        }
        let parameters = IntegrationParameters {
            dt: config.dt,
            num_solver_iterations: config.substeps.max(1),
            friction_model: FrictionModel::Coulomb,
            length_unit: 0.1,
            ..IntegrationParameters::default()
        };
        let filter = ContactFilter::new(model.links.len(), shapes);
        Self { world, pipeline: PhysicsPipeline::new(), parameters, object, links, motors, filter }
    }

    /// Sets every motor's target to `target` (q order; the grasp's joints `grasp`).
    fn aim(&mut self, hand: &Hand, grasp: &[f64], target: &[f64], config: &ValidateConfig) {
        let model = &hand.model;
        for &(j, axis, stiffness) in &self.motors {
            let joint = &model.joints[j];
            let dof = joint.dof.expect("motors drive actuated joints");
            let Some(link) =
                self.world.multibody_joints.rigid_body_link(self.links[joint.child]).copied()
            else {
                continue;
            };
            if let Some(multibody) = self.world.multibody_joints.get_multibody_mut(link.multibody)
                && let Some(link) = multibody.link_mut(link.id)
            {
                let damping = stiffness * config.damping_time;
                link.joint.data.set_motor_position(
                    axis,
                    target[dof] - grasp[dof],
                    stiffness,
                    damping,
                );
            }
        }
    }

    fn step(&mut self) {
        self.world.step(&mut self.pipeline, &self.parameters, &self.filter);
    }
}

/// What a validation run measured: the squeeze's motion from the grasp, then each load's from
/// the squeezed state.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Where the squeeze alone took the object (a grasp whose squeeze pushes the object out,
    /// as a wedge outside the friction cone, fails on this).
    pub squeeze: Motion,
    /// Per load, in order, up to the first that took the object past
    /// `config.stop_displacement` or `config.stop_rotation` (none if the squeeze did): the
    /// grasp fails at every threshold below those, so later loads are not simulated.
    pub loads: Vec<Motion>,
}

/// Runs one validation: the hand (palm fixed at `hand_pose`, object frame) starts at the
/// grasp, its motors' targets move to `drive.target` over the first half of the squeeze time
/// and hold there; then from that squeezed state each of `loads` (forces on the object's centre
/// of mass, object frame, N) acts in turn for the load time; each gives where the object went.
pub fn simulate(
    object: &SimObject,
    hand: &Hand,
    shapes: &HandShapes,
    hand_pose: &Isometry3<f64>,
    drive: &Drive,
    loads: &[Vector3<f64>],
    config: &ValidateConfig,
) -> Outcome {
    let mut sim = Sim::new(Some(object), hand, shapes, hand_pose, &drive.grasp, config);
    let body = sim.object.expect("the object was added");
    // The body's world centre of mass is only set by a step: measure through the local one.
    let local = object.mass.local_com;
    let local = Point3::new(local.x, local.y, local.z);
    let grasped = Isometry3::from(*sim.world.bodies[body].position());
    let steps = |time: f64| (time / config.dt).ceil().max(1.0) as usize;
    let ramp = steps(config.squeeze_time / 2.0);
    for step in 0..steps(config.squeeze_time) {
        if step < ramp {
            let s = (step + 1) as f64 / ramp as f64;
            let target: Vec<f64> =
                drive.grasp.iter().zip(&drive.target).map(|(g, t)| g + s * (t - g)).collect();
            sim.aim(hand, &drive.grasp, &target, config);
        }
        sim.step();
    }
    let motion_from = |start: &Isometry3<f64>, world: &World| {
        let moved = Isometry3::from(*world.bodies[body].position());
        let displacement = (moved * local - start * local).norm();
        let rotation = moved.rotation.angle_to(&start.rotation);
        Motion {
            displacement: if displacement.is_finite() { displacement } else { f64::INFINITY },
            rotation: if rotation.is_finite() { rotation } else { f64::INFINITY },
        }
    };
    let squeeze = motion_from(&grasped, &sim.world);
    // Motion under a load is measured from the squeezed state: the squeeze may settle the
    // object into the grasp first (by `squeeze`).
    let start = Isometry3::from(*sim.world.bodies[body].position());
    let motion = |world: &World| motion_from(&start, world);
    // Each load starts from the same squeezed state. Once the object is past the stop bounds
    // (after the squeeze or under a load), the grasp fails at every threshold below them: the
    // later loads are not simulated.
    let lost =
        |m: &Motion| m.displacement > config.stop_displacement || m.rotation > config.stop_rotation;
    let mut motions = Vec::with_capacity(loads.len());
    for load in loads {
        if lost(&squeeze) || motions.last().is_some_and(lost) {
            break;
        }
        let mut world = sim.world.clone();
        world.bodies[body].add_force(Vector::new(load.x, load.y, load.z), true);
        let mut worst = Motion { displacement: 0.0, rotation: 0.0 };
        // Where the object was, step by step, to tell when it has come to rest.
        let mut path: Vec<Point3<f64>> = Vec::new();
        let (settle_after, window) = (steps(config.settle_after), steps(config.settle_window));
        for step in 0..steps(config.load_time) {
            world.step(&mut sim.pipeline, &sim.parameters, &sim.filter);
            let now = motion(&world);
            worst.displacement = worst.displacement.max(now.displacement);
            worst.rotation = worst.rotation.max(now.rotation);
            if lost(&worst) {
                break;
            }
            path.push(Isometry3::from(*world.bodies[body].position()) * local);
            let rested = step >= settle_after
                && (path[step] - path[step - window]).norm() < config.settled_motion;
            if rested {
                break;
            }
        }
        motions.push(worst);
    }
    Outcome { squeeze, loads: motions }
}

/// Everything a rapier step needs besides the pipeline, cloneable to branch a simulation.
#[derive(Clone, Default)]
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
        parameters: &IntegrationParameters,
        hooks: &dyn PhysicsHooks,
    ) {
        pipeline.step(
            Vector::ZERO,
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
            hooks,
            &(),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hand::load_hand_description;

    /// The deepest overlap (m) between the colliders of links `a` and `b` as simulated, by
    /// parry's contact query on the bodies' poses; 0 when apart.
    fn simulated_overlap(sim: &Sim, a: usize, b: usize) -> f64 {
        use rapier3d_f64::parry::query::contact;
        let colliders = |link: usize| sim.world.bodies[sim.links[link]].colliders().to_vec();
        let mut deepest = 0.0f64;
        for ca in colliders(a) {
            for cb in colliders(b) {
                let (ca, cb) = (&sim.world.colliders[ca], &sim.world.colliders[cb]);
                if let Ok(Some(c)) =
                    contact(ca.position(), ca.shape(), cb.position(), cb.shape(), 0.0)
                {
                    deepest = deepest.max(-c.dist);
                }
            }
        }
        deepest
    }

    /// The DLR/HIT thumb closed with no object (it stops at the straight index finger, short
    /// of the palm), then driven on towards its limits, inside the palm, with full effort for
    /// 0.5 s: the simulated hand stays out of itself (within rapier's contact tolerance); with
    /// its self-contacts filtered out the thumb swings through the index into the palm.
    #[test]
    fn a_thumb_squeezed_into_the_hand_stays_out_of_it() {
        use crate::hand::{ClosingConfig, ObjectCollider, close_fingers};
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let hand =
            load_hand_description(root.join("datasets/hands/dlr_hit2/dlr_hit2.toml")).unwrap();
        let shapes = HandShapes::new(&hand).unwrap();
        let far = crate::geometry::primitives::cuboid([0.01; 3])
            .transformed(&Isometry3::translation(1.0, 0.0, 0.0));
        let far = ObjectCollider::new(&far).unwrap();
        let pose = Isometry3::identity();
        let mut kinematics = Kinematics::new(&hand.model);
        let closed = close_fingers(
            &hand,
            &shapes,
            &far,
            &pose,
            &hand.open,
            &ClosingConfig::default(),
            &mut kinematics,
        );
        let mut target = closed.q.clone();
        for &j in &hand.fingers[0].joints {
            if let Some(dof) = hand.model.joints[j].dof {
                target[dof] = hand.model.joints[j].limits.1;
            }
        }
        let config = ValidateConfig::default();
        let run = |filtered_out: bool| {
            let mut sim = Sim::new(None, &hand, &shapes, &pose, &closed.q, &config);
            if filtered_out {
                sim.filter.allowed.iter_mut().for_each(|a| *a = false);
            }
            sim.aim(&hand, &closed.q, &target, &config);
            let mut deepest = 0.0f64;
            for _ in 0..30 {
                sim.step();
                for &(a, b) in &shapes.self_pairs {
                    deepest = deepest.max(simulated_overlap(&sim, a, b));
                }
            }
            deepest
        };
        let (kept, passed) = (run(false), run(true));
        eprintln!("deepest in the hand: {kept} m with self-contacts, {passed} m without");
        // Contacts are soft: under full torque a link sinks in by about a millimetre (0.9 mm
        // here), against 19 mm through the index finger and into the palm without them.
        assert!(kept < 2e-3, "the simulated hand went {kept} m into itself");
        assert!(passed > 5e-3, "without self-contacts the hand went only {passed} m in");
    }

    /// With nothing to touch and the motors aiming at the grasp, the simulated hand starts at
    /// the grasp and stays there: the joint frames and couplings reproduce the kinematics.
    #[test]
    fn the_simulated_hand_starts_and_stays_at_the_grasp() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let hand =
            load_hand_description(root.join("datasets/hands/dlr_hit2/dlr_hit2.toml")).unwrap();
        let shapes = HandShapes::new(&hand).unwrap();
        let pose = Isometry3::from_parts(
            Translation3::new(0.1, -0.05, 0.2),
            UnitQuaternion::from_euler_angles(0.3, -0.2, 0.9),
        );
        // A closed-ish configuration, mimics consistent.
        let q: Vec<f64> = (0..hand.model.dof()).map(|i| 0.1 + 0.05 * (i % 3) as f64).collect();
        let config = ValidateConfig::default();
        let mut sim = Sim::new(None, &hand, &shapes, &pose, &q, &config);
        let mut kinematics = Kinematics::new(&hand.model);
        kinematics.update(&hand.model, &pose, &q);
        for _ in 0..60 {
            sim.step();
        }
        for (link, &handle) in sim.links.iter().enumerate() {
            let simulated = Isometry3::from(*sim.world.bodies[handle].position());
            let planned = kinematics.link_pose(link);
            let offset = (simulated.translation.vector - planned.translation.vector).norm();
            let turn = simulated.rotation.angle_to(&planned.rotation);
            assert!(
                offset < 1e-4 && turn < 1e-3,
                "{}: {offset} m, {turn} rad",
                hand.model.links[link]
            );
        }
    }
}
