//! Per-object and per-pair work computed once and shared by every unit that needs it: meshes,
//! surflet clouds and colliders, alignments, and source grasps' contacts. Each is computed
//! lazily by whichever thread asks first, and dropped when the last unit that needs it is done
//! ([`Shared`]); a failure is kept as its [`Error`], shared by every unit that asks.

use crate::io::load_labelled_mesh;
use crate::judge::PartMap;
use crate::profile::{Operation, measure};
use std::sync::Arc;

use nalgebra::{Isometry3, Rotation3};

use crate::align::{Alignment, align};
use crate::datasets::GroundTruth;
use crate::error::{Error, Result};
use crate::geometry::{Mesh, PAPER_DENSITY, SamplingConfig, SurfletCloud, sample_surface};
use crate::hand::{Hand, HandShapes, ObjectCollider};
use crate::io::load_mesh;
use crate::judge::{CanonicalContact, KeyContact, canonical_source_contacts};
use crate::quality::{Contact, QualityEvaluator, WrenchFrame};
use crate::replan::load_source_grasp;
use crate::validate::SimObject;
use crate::warp::SourceContact;

use super::configs::StageConfigs;
use super::plan::{Plan, Unit};
use super::shared::Shared;

/// An object ready for every stage.
pub(crate) struct Prepared {
    pub(crate) mesh: Mesh,
    pub(crate) cloud: SurfletCloud,
    pub(crate) collider: ObjectCollider,
    /// The ground truth, where the mesh is a dataset instance.
    pub(crate) truth: Option<GroundTruth>,
    /// Part labels (a sidecar's or the mesh's `part` attribute), where there is no ground truth.
    pub(crate) labels: Option<PartMap>,
}

/// A source grasp's pose, closed joints and contacts on its source object.
pub(crate) struct PreparedGrasp {
    pub(crate) pose: Isometry3<f64>,
    pub(crate) q: Vec<f64>,
    pub(crate) contacts: Vec<SourceContact>,
    /// Epsilon of the contacts on the source object (manifest friction and cone edges).
    pub(crate) epsilon: Option<f64>,
    /// The contacts in the canonical frame, for the judge, where the source has ground truth
    /// (and the category knows every key contact's part).
    pub(crate) reference: Option<Vec<CanonicalContact>>,
    /// The grasp's key contacts.
    pub(crate) keys: Vec<KeyContact>,
    /// The source category's symmetry, for the judge (the identity alone without one).
    pub(crate) symmetries: Vec<Rotation3<f64>>,
}

/// The shared caches of a run.
pub(crate) struct Caches<'a> {
    plan: &'a Plan,
    hand: &'a Hand,
    shapes: &'a HandShapes,
    sources: Vec<Shared<Prepared>>,
    targets: Vec<Shared<Prepared>>,
    alignments: Vec<Vec<Shared<Alignment>>>,
    sim_objects: Vec<Shared<SimObject>>,
    grasps: Vec<Vec<Shared<PreparedGrasp>>>,
}

impl<'a> Caches<'a> {
    /// Empty caches for the run of the plan's units: each entry is dropped once the last of the
    /// units that need it is [released](Self::release).
    pub(crate) fn new(plan: &'a Plan, hand: &'a Hand, shapes: &'a HandShapes) -> Self {
        // How many of the units need each entry, in one pass.
        let mut sources = vec![0; plan.sources.len()];
        let mut targets = vec![0; plan.targets.len()];
        let mut alignments = vec![vec![0; plan.targets.len()]; plan.sources.len()];
        let mut grasps: Vec<Vec<usize>> =
            plan.sources.iter().map(|s| vec![0; s.grasps.len()]).collect();
        for u in plan.units.iter().map(Unit::slots) {
            sources[u.source] += 1;
            targets[u.target] += 1;
            alignments[u.source][u.target] += 1;
            grasps[u.source][u.grasp] += 1;
        }
        Self {
            plan,
            hand,
            shapes,
            sources: slots(&sources),
            // The simulated body serves the same units as its target.
            sim_objects: slots(&targets),
            targets: slots(&targets),
            alignments: alignments.iter().map(|users| slots(users)).collect(),
            grasps: grasps.iter().map(|users| slots(users)).collect(),
        }
    }

    /// `unit` is done (or resumed from its checkpoint): what only it still needed is dropped.
    pub(crate) fn release(&self, unit: &Unit) {
        let unit = unit.slots();
        self.sources[unit.source].release();
        self.targets[unit.target].release();
        self.alignments[unit.source][unit.target].release();
        self.sim_objects[unit.target].release();
        self.grasps[unit.source][unit.grasp].release();
    }

    pub(crate) fn shapes(&self) -> &'a HandShapes {
        self.shapes
    }

    fn configs(&self) -> &'a StageConfigs {
        &self.plan.configs
    }

    pub(crate) fn source(&self, s: usize) -> Result<Arc<Prepared>> {
        let (path, seed) = (&self.plan.sources[s].mesh, self.configs().seeds.source);
        self.sources[s].get(|| prepare(path, None, seed, self.configs()))
    }

    pub(crate) fn target(&self, t: usize) -> Result<Arc<Prepared>> {
        let target = &self.plan.targets[t];
        self.targets[t].get(|| {
            let parts = target.parts.as_deref().map(|file| (file, target.category.as_str()));
            prepare(&target.mesh, parts, self.configs().seeds.target, self.configs())
        })
    }

    /// The target's body for the physics validation (its exact mesh, with `[parameters.physics]`'s
    /// density).
    pub(crate) fn sim_object(&self, t: usize) -> Result<Arc<SimObject>> {
        self.sim_objects[t].get(|| SimObject::new(&self.target(t)?.mesh, &self.configs().validate))
    }

    pub(crate) fn alignment(&self, s: usize, t: usize) -> Result<Arc<Alignment>> {
        self.alignments[s][t].get(|| {
            let (source, target) = (self.source(s)?, self.target(t)?);
            let config = self.configs().align();
            measure(Operation::Alignment, || align(&source.cloud, &target.cloud, &config))
        })
    }

    pub(crate) fn grasp(&self, s: usize, g: usize) -> Result<Arc<PreparedGrasp>> {
        self.grasps[s][g].get(|| {
            let source = self.source(s)?;
            let object = &self.plan.sources[s];
            prepare_grasp(&object.grasps[g].1, &object.category, &source, self)
        })
    }
}

/// Closes a source grasp's hand onto its prepared source object and measures what the judge
/// and the quality ratios need of it.
fn prepare_grasp(
    file: &std::path::Path,
    category: &str,
    source: &Prepared,
    caches: &Caches<'_>,
) -> Result<PreparedGrasp> {
    let configs = caches.configs();
    let grasp = load_source_grasp(file)?;
    let (q, contacts) = grasp
        .contacts(caches.hand, caches.shapes, &source.collider, &configs.source_closing)
        .map_err(|e| Error::in_file(file, e))?;
    if contacts.is_empty() {
        return Err(Error::input(file, "the closed hand touches the source object nowhere"));
    }
    let frame = WrenchFrame::of(&source.mesh.mass_properties());
    let points: Vec<Contact> = contacts.iter().map(|c| Contact::new(c.point, c.normal)).collect();
    let epsilon = QualityEvaluator::new(frame, configs.source_quality).evaluate(&points).epsilon;
    let category = crate::datasets::category(category).ok();
    // Key parts resolve through the category; a source outside the dataset categories is not
    // judged.
    let keys: Vec<KeyContact> = match category {
        Some(category) => grasp
            .key
            .iter()
            .map(|(link, part)| {
                let part = category.part(part).ok_or_else(|| {
                    Error::input(
                        file,
                        format!(
                            "key {link} = {part:?}: {} has no such part (its parts: {:?})",
                            category.name, category.parts
                        ),
                    )
                })?;
                Ok(KeyContact { link: link.clone(), part })
            })
            .collect::<Result<_>>()?,
        None => Vec::new(),
    };
    let reference = source
        .truth
        .as_ref()
        .filter(|_| category.is_some())
        .map(|truth| canonical_source_contacts(truth, &contacts));
    Ok(PreparedGrasp {
        pose: grasp.pose,
        q,
        contacts,
        epsilon,
        reference,
        keys,
        symmetries: category.map_or_else(Vec::new, |c| c.symmetry.rotations()),
    })
}

/// Empty entries, one per count of the units that need it.
fn slots<T>(users: &[usize]) -> Vec<Shared<T>> {
    users.iter().map(|&n| Shared::new(n)).collect()
}

/// Fewer surflets than this cannot be aligned meaningfully (a patch alone holds 100).
const MIN_SURFLETS: f64 = 100.0;

/// Loads and indexes one object; `parts` (a label sidecar and the object's category) gives it
/// part labels as indices into the category's parts.
fn prepare(
    path: &std::path::Path,
    parts: Option<(&std::path::Path, &str)>,
    seed: u64,
    configs: &StageConfigs,
) -> Result<Prepared> {
    let mesh = match parts {
        None => load_mesh(path, &configs.load)?,
        Some((file, category)) => {
            let (mut mesh, labels) = load_labelled_mesh(path, file, &configs.load)?;
            let category = crate::datasets::category(category)?;
            let index: Vec<f64> = labels
                .parts
                .iter()
                .map(|name| {
                    category.part(name).map(|p| p as f64).ok_or_else(|| {
                        Error::input(
                            file,
                            format!(
                                "part {name:?} is not a part of {} (its parts: {:?})",
                                category.name, category.parts
                            ),
                        )
                    })
                })
                .collect::<Result<_>>()?;
            let part: Vec<f64> = mesh
                .attribute("part")
                .expect("labelled")
                .iter()
                .map(|&p| index[p as usize])
                .collect();
            mesh.set_attribute("part", part);
            mesh
        }
    };
    let area = mesh.area();
    let extent = mesh.bounds().size().max();
    let needed = PAPER_DENSITY * area;
    if needed > configs.max_surflets as f64 {
        return Err(Error::input(
            path,
            format!(
                "its surface of {area:.1} m^2 ({extent:.2} m across) needs {needed:.0} surflets, \
                 over parameters.max_surflets = {}; a hand-sized object is under 1 m across (is \
                 the mesh in millimetres?), else raise the limit",
                configs.max_surflets
            ),
        ));
    }
    if needed < MIN_SURFLETS {
        return Err(Error::input(
            path,
            format!(
                "its surface of {:.1} mm^2 ({:.1} mm across) gives only {needed:.0} surflets at \
                 the paper's density, fewer than the {MIN_SURFLETS} needed to align it: too small \
                 for a hand, or its units are wrong",
                area * 1e6,
                extent * 1e3,
            ),
        ));
    }
    let samples = sample_surface(&mesh, &SamplingConfig { seed, ..Default::default() })
        .map_err(|e| Error::in_file(path, e))?;
    let collider = ObjectCollider::new(&mesh).map_err(|e| Error::in_file(path, e))?;
    let truth = GroundTruth::new(&mesh).ok();
    // Part labels without ground truth: the key-contact judge.
    let labels = if truth.is_none() { PartMap::new(&mesh) } else { None };
    Ok(Prepared { cloud: SurfletCloud::new(samples.surflets), mesh, collider, truth, labels })
}
