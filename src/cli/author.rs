//! `warpgrasp author`: a source grasp from a recipe in canonical part terms, replanned to force
//! closure on the recipe's object and written in the source grasp format; or, with `--survey`,
//! a power grasp's recipe read off the holding grasps near a recipe.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use anyhow::Context as _;
use serde::Serialize;
use warpgrasp::datasets::InstanceInfo;
use warpgrasp::eval::{
    AuthorConfig, Survey, author_grasp, load_recipe, recipe_toml, survey_recipe,
};
use warpgrasp::hand::{Hand, HandShapes, load_hand_description};
use warpgrasp::io::load_mesh;
use warpgrasp::replan::ReplanConfig;
use warpgrasp::validate::ValidateConfig;

use super::Output;

/// Arguments of `warpgrasp author`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The recipe (RECIPE.toml: hand, object, contacts by role or link, part and canonical
    /// point).
    recipe: PathBuf,
    /// The source object (a dataset instance's PLY); overrides the recipe's `object`.
    #[arg(long)]
    object: Option<PathBuf>,
    /// The hand description (HAND.toml); overrides the recipe's `hand`. A recipe whose
    /// contacts name roles (finger and segment) authors a grasp for any hand.
    #[arg(long)]
    hand: Option<PathBuf>,
    /// Where to write the grasp (GRASP.toml), or with `--survey` the recipe (RECIPE.toml).
    #[arg(long)]
    out: PathBuf,
    /// Hand orientations tried as starts of the reach optimisation.
    #[arg(long, default_value_t = AuthorConfig::default().starts)]
    starts: usize,
    /// Of the starts, the ones with the lowest f_c that are replanned in full.
    #[arg(long, default_value_t = AuthorConfig::default().replans)]
    replans: usize,
    /// Seed of the starts and the replanner.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The physics test the grasp must pass loads it with the weight of this mass (kg; 0.1 is
    /// DexGraspBench's fixed load) instead of the object's own weight.
    #[arg(long, value_parser = positive_mass)]
    load_mass: Option<f64>,
    /// Survey instead of authoring: simulate the first COUNT candidates that put the recipe's key
    /// contacts on their parts and stay force closure closed again from their files (lowest f_g
    /// first, whatever their share of the recipe), list them, and write to `--out` a recipe of
    /// the contacts of the one that holds and makes the best power grasp (the palm touching, a
    /// wrap of proximal links, then the recipe's share); fails, writing nothing, where none
    /// holds. For reading a power grasp's recipe off grasps that hold: give the palm a contact
    /// in RECIPE.
    #[arg(long, value_name = "COUNT", value_parser = clap::value_parser!(u64).range(1..))]
    survey: Option<u64>,
}

/// The search-size options of a command line that differ from the defaults (so that a grasp
/// file's header says how to author it again).
fn search(starts: usize, replans: usize, defaults: &AuthorConfig) -> String {
    let mut options = String::new();
    if starts != defaults.starts {
        options += &format!(" --starts {starts}");
    }
    if replans != defaults.replans {
        options += &format!(" --replans {replans}");
    }
    options
}

/// A positive mass (kg), as `--load-mass` takes it.
fn positive_mass(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(mass) if mass.is_finite() && mass > 0.0 => Ok(mass),
        _ => Err(format!("{text:?} is not a positive mass in kg")),
    }
}

#[derive(Serialize)]
struct Report {
    out: PathBuf,
    epsilon: Option<f64>,
    f_g: f64,
    share: f64,
    valid: usize,
    functional: usize,
    contacts: Vec<String>,
    dropped: Vec<String>,
    seconds: f64,
}

/// Authors the grasp, writes it and prints its quality and the judge's share.
pub fn run(args: Args, output: Output) -> anyhow::Result<ExitCode> {
    let clock = Instant::now();
    let recipe = load_recipe(&args.recipe)?;
    let hand_path = args.hand.clone().or_else(|| recipe.hand.clone()).with_context(|| {
        format!("{} names no hand; give one with --hand", args.recipe.display())
    })?;
    let hand = load_hand_description(&hand_path)?;
    let shapes = HandShapes::new(&hand)?;
    let object = args.object.clone().or_else(|| recipe.object.clone()).with_context(|| {
        format!("{} names no object; give one with --object", args.recipe.display())
    })?;
    let mesh = load_mesh(&object, &Default::default())?;
    let info = InstanceInfo::load(object.with_extension("json"))?;
    let defaults = AuthorConfig::default();
    let config = AuthorConfig {
        starts: args.starts,
        replans: args.replans,
        replan: ReplanConfig { seed: args.seed, ..defaults.replan.clone() },
        physics: match args.load_mass {
            Some(mass) => defaults.physics.map(|p| ValidateConfig { load_mass: Some(mass), ..p }),
            None => defaults.physics,
        },
        ..defaults
    };
    let folder = args.out.parent().unwrap_or(Path::new("."));
    let relative_hand = relative_path(&hand_path, folder)?;
    let option = |name: &str, value: &Option<PathBuf>| {
        value.as_ref().map(|v| format!(" --{name} {}", v.display())).unwrap_or_default()
    };
    let command = format!(
        "warpgrasp author {}{}{}{}{}{}",
        args.recipe.display(),
        option("hand", &args.hand),
        option("object", &args.object),
        search(args.starts, args.replans, &AuthorConfig::default()),
        args.load_mass.map(|m| format!(" --load-mass {m}")).unwrap_or_default(),
        args.survey.map(|n| format!(" --survey {n}")).unwrap_or_default(),
    );
    let object_name = object.file_name().unwrap_or_default().to_string_lossy().to_string();
    if let Some(count) = args.survey {
        let count = usize::try_from(count).unwrap_or(usize::MAX);
        let survey = survey_recipe(&hand, &shapes, &mesh, &recipe, &info, &config, count)?;
        return write_survey(
            &args,
            &hand,
            &info,
            &survey,
            &command,
            &object_name,
            &relative_hand,
            clock,
            output,
        );
    }
    let authored = author_grasp(&hand, &shapes, &mesh, &recipe, &info, &config)?;
    let mut comment = format!(
        "Authored by `{command}` (warpgrasp {}, seed {}) on {object_name}.\n\
         Force closure with epsilon {:.4}; the judge matches {:.0} % of the recipe's weight.",
        env!("CARGO_PKG_VERSION"),
        args.seed,
        authored.candidate.epsilon.unwrap_or(f64::NAN),
        100.0 * authored.judgement.share,
    );
    if !authored.dropped.is_empty() {
        comment +=
            &format!("\nLeft out (the hand has no such finger): {}.", authored.dropped.join(", "));
    }
    let text = authored.grasp.to_toml(Some(&relative_hand), &comment);
    warpgrasp::io::write_atomically(&args.out, text.as_bytes())?;
    let report = Report {
        out: args.out.clone(),
        epsilon: authored.candidate.epsilon,
        f_g: authored.candidate.f_g,
        share: authored.judgement.share,
        valid: authored.valid,
        functional: authored.functional,
        contacts: authored
            .candidate
            .contacts
            .iter()
            .map(|c| hand.model.links[c.link].clone())
            .collect(),
        dropped: authored.dropped.clone(),
        seconds: clock.elapsed().as_secs_f64(),
    };
    if output.json {
        outln!("{}", serde_json::to_string_pretty(&report)?);
    } else if !output.quiet {
        outln!("wrote {}", report.out.display());
        outln!(
            "epsilon {:.4}, f_g {:.4}, judge share {:.2}; {} valid candidates, {} functional; {:.1} s",
            report.epsilon.unwrap_or(f64::NAN),
            report.f_g,
            report.share,
            report.valid,
            report.functional,
            report.seconds
        );
        outln!("contacts: {}", report.contacts.join(", "));
        if !report.dropped.is_empty() {
            outln!("left out (the hand has no such finger): {}", report.dropped.join(", "));
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// What `author --survey` prints.
#[derive(Serialize)]
struct SurveyReport<'a> {
    out: Option<&'a Path>,
    survey: &'a Survey,
    best: Option<usize>,
    seconds: f64,
}

/// Writes the survey's best holding candidate as a recipe (if one holds) and reports the survey.
#[allow(clippy::too_many_arguments)]
fn write_survey(
    args: &Args,
    hand: &Hand,
    info: &InstanceInfo,
    survey: &Survey,
    command: &str,
    object: &str,
    relative_hand: &str,
    clock: Instant,
    output: Output,
) -> anyhow::Result<ExitCode> {
    let best = survey.best(hand);
    let index = best.and_then(|b| survey.candidates.iter().position(|c| std::ptr::eq(c, b)));
    if let Some(best) = best {
        let holding = survey.candidates.iter().filter(|c| c.holds).count();
        let comment = format!(
            "Surveyed by `{command}` (warpgrasp {}, seed {}) on {object}:\n\
             of {} candidates simulated, {holding} hold; these are the contacts of the one that\n\
             makes the best power grasp (f_g {:.4}, {:.0} % of the surveyed recipe's weight),\n\
             rounded to the millimetre.",
            env!("CARGO_PKG_VERSION"),
            args.seed,
            survey.candidates.len(),
            best.f_g,
            100.0 * best.share,
        );
        let text = recipe_toml(
            hand,
            info,
            &best.contacts,
            &survey.weights,
            &survey.keys,
            relative_hand,
            &comment,
        );
        warpgrasp::io::write_atomically(&args.out, text.as_bytes())?;
    }
    let report = SurveyReport {
        out: best.map(|_| args.out.as_path()),
        survey,
        best: index,
        seconds: clock.elapsed().as_secs_f64(),
    };
    if output.json {
        outln!("{}", serde_json::to_string_pretty(&report)?);
    } else if !output.quiet {
        outln!(
            "{} valid candidates, {} with the key contacts on their parts; {} simulated:",
            survey.valid,
            survey.accepted,
            survey.candidates.len()
        );
        for (i, c) in survey.candidates.iter().enumerate() {
            let links: Vec<&str> = c.contacts.iter().map(|c| c.link.as_str()).collect();
            outln!(
                "  {}{:>3} {} f_g {:.4}, share {:.2}: {}",
                if Some(i) == index { '*' } else { ' ' },
                i,
                if c.holds { "holds" } else { "drops" },
                c.f_g,
                c.share,
                links.join(", ")
            );
        }
        if best.is_some() {
            outln!("wrote {} (*); {:.1} s", args.out.display(), report.seconds);
        }
    }
    if best.is_none() {
        anyhow::bail!(
            "{}: none of the {} surveyed candidates holds with its key contacts on their parts \
             and the palm touching, so no recipe was written; survey more (--survey), search \
             wider (--starts, --replans) or move the recipe's contacts, the palm's first",
            args.recipe.display(),
            survey.candidates.len()
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// `path` relative to the folder `from`, with `/` separators (both made absolute first).
fn relative_path(path: &Path, from: &Path) -> anyhow::Result<String> {
    let absolute = |p: &Path| {
        std::path::absolute(p).with_context(|| format!("cannot resolve {}", p.display()))
    };
    let (path, from) = (absolute(path)?, absolute(from)?);
    let normal = |p: &Path| -> Vec<String> {
        let mut parts: Vec<String> = Vec::new();
        for c in p.components() {
            match c {
                std::path::Component::ParentDir => {
                    parts.pop();
                }
                std::path::Component::Normal(s) => parts.push(s.to_string_lossy().into()),
                _ => {}
            }
        }
        parts
    };
    let (path, from) = (normal(&path), normal(&from));
    let common = path.iter().zip(&from).take_while(|(a, b)| a == b).count();
    let mut parts: Vec<String> = vec!["..".into(); from.len() - common];
    parts.extend(path[common..].iter().cloned());
    Ok(parts.join("/"))
}
