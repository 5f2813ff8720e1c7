//! Settings of the physics validation, with the values the anchors' tests use where they apply
//! (see the README's physics section for how they compare with DexGraspNet's and BODex's).

use serde::Serialize;

/// Settings of [`validate_grasp`](super::validate_grasp).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ValidateConfig {
    /// The object's density (kg/m^3); its mass is this times its volume. Default 500 (a
    /// hollow plastic tool or a wooden handle: 0.2 to 0.6 kg for the default dataset;
    /// DexGraspNet's value).
    pub density: f64,
    /// How far the simulation's object mesh may depart from the exact mesh (m): contacts are
    /// computed against the mesh simplified within this (meshoptimizer's edge collapse); the
    /// start penetration and the mass use the exact mesh. 0 (the default) simulates the exact
    /// mesh. 0.0005 (0.5 mm) makes a validation about 7 times faster and agrees with the exact
    /// mesh's verdicts on 97 % of `datasets/generate.toml`'s candidates, but failed the README's
    /// acceptance rule on `datasets/eval.toml` (selected warped grasps that hold: 38 against
    /// 40 over seeds 0 to 2), so it is not the default.
    pub mesh_tolerance: f64,
    /// Coulomb friction between hand and object. Default 0.5 (the quality model's mu).
    pub friction: f64,
    /// The share of its effort each closing joint squeezes with: its motor's target lies past
    /// the grasp, along the closing direction, by this times its compliance, so that at the
    /// grasp it pushes with this share of its torque limit and, as a position controller, pushes
    /// harder when the object moves away and less when it pushes back (a finger follows the
    /// object). Default 0.5. What decides is mostly `squeeze * compliance`, how far past the
    /// grasp the motors aim, given a squeeze of at least half the effort: on
    /// `datasets/generate.toml` 0.1 to 0.2 rad holds the most, 0.05 and the default 0.25
    /// fewer, 0.3 and more far fewer; weaker squeezes hold fewer at any aim (the README's
    /// table; a manifest sets both under `[parameters.physics]`). Joints that do not close hold
    /// the grasp's value.
    pub squeeze: f64,
    /// How the motors squeeze: [`Squeeze::Uniform`] (the default) or [`Squeeze::Balanced`].
    /// Measured on every valid candidate of `datasets/generate.toml` (620): 92 hold with the
    /// uniform squeeze, 76 with the balanced one, although the balanced squeeze alone moves far
    /// fewer objects (26 of 30 sampled evaluation candidates stay within 2 cm under no load,
    /// against 7 of 30): the uniform squeeze's wrap settles objects into a cage that resists
    /// loads better than balanced internal forces on few contacts do.
    pub squeeze_rule: Squeeze,
    /// How far past its contact point, into the object along the normal, each touching link
    /// aims in the contact-following squeeze ([`Squeeze::Contacts`]) (m). Default 0.01
    /// (BODex's 1 cm).
    pub squeeze_depth: f64,
    /// The balanced and contact-following squeezes' contacts: every link within this distance
    /// of the object at the grasp (m). Default 0.001 (twice the closing's contact distance;
    /// DexGraspNet's 1 mm).
    pub touch_distance: f64,
    /// The balanced squeeze's friction cones, as a share of `friction`, so that its forces lie
    /// well inside the simulated cones. Default 0.8.
    pub squeeze_cone: f64,
    /// The balanced squeeze's largest normal force at one contact (N), which bounds what the
    /// fixed palm may push with. Default 10 (the DLR/HIT hand II's fingertip force).
    pub max_touch_force: f64,
    /// How far a revolute joint's motor is from its target when it exerts its full effort
    /// (rad): each motor's stiffness is its effort over this. Default 0.5.
    pub compliance: f64,
    /// The same for prismatic joints (m). Default 0.01.
    pub linear_compliance: f64,
    /// The motors' damping, as seconds times their stiffness (N m s/rad per N m/rad). Default
    /// 0.02.
    pub damping_time: f64,
    /// The torque limit (N m) of a joint whose URDF gives no `effort`. Default 1.
    pub default_effort: f64,
    /// The density of the hand's collision shapes (kg/m^3), for the links' masses. Default
    /// 1000.
    pub link_density: f64,
    /// Mass (kg) added to every link, so that links without shapes (knuckles) have some.
    /// Default 0.005.
    pub link_mass: f64,
    /// The load, as a multiple of the object's weight (m g, g = 9.81 m/s^2; of `load_mass`'s
    /// if that is set), applied to the object in each of the six axis directions of the hand
    /// frame in turn. Default 1.
    pub load_factor: f64,
    /// The mass (kg) whose weight, times `load_factor`, the load is, instead of the object's own:
    /// `Some(0.1)` is DexGraspBench's fixed load (its `obj_mass: 0.1`, 0.98 N here, 1 N there
    /// with g = 10) whatever the object weighs. Default `None`: the object's weight.
    pub load_mass: Option<f64>,
    /// The simulation step (s). Default 1/60, with `substeps` solver substeps (halving it
    /// changes no verdict of the calibration grasps; see the tests).
    pub dt: f64,
    /// Solver substeps per step. Default 4.
    pub substeps: usize,
    /// Time the motors squeeze before any load (s): their targets move from the grasp to the
    /// squeeze over the first half, then hold; each load starts from this squeezed state.
    /// Default 0.2.
    pub squeeze_time: f64,
    /// Time each load acts (s), at most. Default 1 (an object that is not held falls 4.9 m).
    pub load_time: f64,
    /// A load's run ends early once the object has come to rest: after this long (s), when it
    /// moved less than `settled_motion` over the last `settle_window`. Default 0.4.
    pub settle_after: f64,
    /// See `settle_after` (s). Default 0.2.
    pub settle_window: f64,
    /// See `settle_after` (m). Default 0.0005: creeping slower than 2.5 mm/s would not leave
    /// the 2 cm bound within the rest of the load time.
    pub settled_motion: f64,
    /// The largest displacement of the object's centre of mass relative to the hand for a pass
    /// (m). Default 0.02.
    pub max_displacement: f64,
    /// The largest rotation of the object relative to the hand for a pass (rad). Default 15
    /// degrees.
    pub max_rotation: f64,
    /// A load's run stops once the object moved this far (m), so stored displacements are
    /// exact up to it: re-judging at any bound up to DexGraspBench's 5 cm works. Default 0.05
    /// (at 0.1 a validation took 264 ms on average on `datasets/generate.toml`, at 0.05 163 ms,
    /// every verdict the same).
    pub stop_displacement: f64,
    /// A load's run stops once the object turned this far (rad). Default 30 degrees (twice
    /// the pass bound).
    pub stop_rotation: f64,
    /// The deepest start penetration of the hand into the object for a grasp to be simulated
    /// (m); deeper ones fail without simulation. Default 0.001.
    pub max_penetration: f64,
}

/// DexGraspBench's fixed load: the weight of this mass (kg), 0.98 N here (its `obj_mass: 0.1`,
/// 1 N with its g = 10), whatever the object weighs.
pub const FIXED_LOAD_MASS: f64 = 0.1;

impl ValidateConfig {
    /// The same protocol with DexGraspBench's fixed load ([`FIXED_LOAD_MASS`]'s weight, once)
    /// instead of this one's.
    pub fn fixed_load(&self) -> Self {
        Self { load_mass: Some(FIXED_LOAD_MASS), load_factor: 1.0, ..*self }
    }

    /// The compliance of a joint of `kind` (rad or m).
    pub fn compliance_of(&self, kind: crate::hand::JointKind) -> f64 {
        match kind {
            crate::hand::JointKind::Prismatic => self.linear_compliance,
            _ => self.compliance,
        }
    }
}

impl Default for ValidateConfig {
    fn default() -> Self {
        Self {
            density: 500.0,
            mesh_tolerance: 0.0,
            friction: 0.5,
            squeeze: 0.5,
            squeeze_rule: Squeeze::Uniform,
            squeeze_depth: 0.01,
            touch_distance: 0.001,
            squeeze_cone: 0.8,
            max_touch_force: 10.0,
            compliance: 0.5,
            linear_compliance: 0.01,
            damping_time: 0.02,
            default_effort: 1.0,
            link_density: 1000.0,
            link_mass: 0.005,
            load_factor: 1.0,
            load_mass: None,
            dt: 1.0 / 60.0,
            substeps: 4,
            squeeze_time: 0.2,
            load_time: 1.0,
            settle_after: 0.4,
            settle_window: 0.2,
            settled_motion: 0.0005,
            max_displacement: 0.02,
            max_rotation: 15f64.to_radians(),
            stop_displacement: 0.05,
            stop_rotation: 30f64.to_radians(),
            max_penetration: 0.001,
        }
    }
}

/// How the motors squeeze once the grasp is reached (see `squeeze.rs`'s docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Squeeze {
    /// Every closing joint past the grasp by `squeeze` times its compliance.
    Uniform,
    /// The joint torques of internal contact forces in equilibrium, each within `squeeze`
    /// times its effort.
    Balanced,
    /// Every touching link aims `squeeze_depth` past its contact along the normal (the
    /// DexGraspNet and BODex squeeze); joints that move no touching link hold.
    Contacts,
}

impl Squeeze {
    /// Every rule.
    pub const ALL: [Self; 3] = [Self::Uniform, Self::Balanced, Self::Contacts];

    /// The name the manifest and the command line use.
    pub fn name(self) -> &'static str {
        match self {
            Self::Uniform => "uniform",
            Self::Balanced => "balanced",
            Self::Contacts => "contacts",
        }
    }
}

impl std::str::FromStr for Squeeze {
    type Err = crate::named::UnknownName;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        crate::named::parse_named(s, &Self::ALL, Self::name)
    }
}
