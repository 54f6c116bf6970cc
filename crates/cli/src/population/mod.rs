//! `cuff population DESIGN POP --out DIR [--shard K/N] [--custom N] [--limb I]`: one design on
//! every limb of a population — the share it fits and holds, the spread of its worst peak, CoP
//! shift and displacement, the worst-served limbs — and, with `--custom N`, each of the first
//! N limbs' own conforming cuff against it (the cost of genericity); with `--rectify SPACE
//! [--rectify-evals M]`, each of those cuffs rectified on its limb by a search of at most M
//! evaluations over the design space SPACE (`cuff_population::rectify`). Shards are merged with
//! `cuff merge DIR1 DIR2 … --out DIR`, byte for byte the unsharded folder.
//!
//! With it: the files of a population run (`files`) and their pictures (`pictures`), and
//! `cuff merge` (`merge`), which joins sweep and population shards.

pub(crate) mod files;
pub(crate) mod merge;
pub(crate) mod pictures;

use crate::common::fidelity::FidelityArg;
use crate::common::output::{ensure_dir, write_atomic};
use crate::population::files::{write_population, Report};
use crate::Failure;
use cuff_optimise::Shard;
use cuff_population::config::{data_files, parse, validate};
use cuff_population::custom::custom_design;
use cuff_population::evaluate::{for_population, load};
use cuff_population::rectify::DEFAULT_RECTIFY_EVALS;
use cuff_population::{run, Draw, Meta, Population, Rectify, RectifyMeta, RunOptions};
use cuff_strap::scene::{parse_scene, to_ron, Resolution, SceneFile};
use indicatif::{ProgressBar, ProgressStyle};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct PopulationArgs {
    /// Design scene (RON), e.g. designs/h3-shank.ron
    pub design: PathBuf,
    /// Population (RON), e.g. designs/shank-population.ron
    pub population: PathBuf,
    /// Folder for limbs.csv, summary.json and the pictures
    #[arg(long, default_value = "out/population")]
    pub out: PathBuf,
    /// Evaluate only shard K of N (1-based): the limbs with limb_index mod N = K - 1
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Worker threads (default: all cores); the outputs do not depend on it
    #[arg(long)]
    pub threads: Option<usize>,
    /// Solve at this resolution instead of the design's
    #[arg(long, value_enum)]
    pub fidelity: Option<FidelityArg>,
    /// Also give each of the first N limbs its own conforming custom cuff (the cost of genericity)
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub custom: usize,
    /// Rectify each custom cuff on its limb: a search of the design space SPACE (a
    /// `DesignSpace(..)` RON whose parameters name the custom cuffs' controls, e.g.
    /// Reduction, ReliefDepth, WrapFlare, EndFlare, Standoff) from the limb's skin copy. The space's own
    /// base:, fidelity:, ramp_steps: and max_evals: are ignored: the base is each limb's custom
    /// cuff at the run's fidelity, the budget --rectify-evals. A limb keeps its skin copy when
    /// nothing the search tried scores better. Needs --custom N
    #[arg(long, value_name = "SPACE")]
    pub rectify: Option<PathBuf>,
    /// With --rectify: at most M evaluations (full solves) per limb's search (default 60,
    /// 1..=100000); the search starts from the skin copy, which it evaluates first
    #[arg(long, value_name = "M")]
    pub rectify_evals: Option<usize>,
    /// Write limb I's scene (and its mesh) into the folder for a plain `cuff run`, and stop;
    /// with --custom, also its own custom cuff's scene (limb-IIIII-custom.ron); with --rectify,
    /// also its rectified cuff's (limb-IIIII-rectified.ron), when the search beats the skin copy
    #[arg(long, value_name = "I")]
    pub limb: Option<usize>,
    /// Skip the PNG pictures
    #[arg(long)]
    pub no_pictures: bool,
    /// Skip report.html (the distributions and the worst-served limbs)
    #[arg(long)]
    pub no_report: bool,
}

fn input(e: impl std::fmt::Display) -> Failure {
    Failure::Input(e.to_string())
}

/// Read, parse and validate a population file and the data files it names (relative to it).
pub(crate) fn load_population(path: &Path) -> Result<Population, Failure> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| input(format!("cannot read population file {file}: {e}")))?;
    let raw = parse(&text, &file).map_err(input)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut data = BTreeMap::new();
    for name in data_files(&raw) {
        let p = dir.join(&name);
        crate::common::scan::check_scan_size(&p)
            .map_err(|why| input(format!("{file}: {name:?}: {why}; decimate the mesh")))?;
        let bytes = std::fs::read(&p).map_err(|e| {
            input(format!(
                "{file}: {name:?}: cannot read {} ({e}); paths are relative to the population file",
                p.display()
            ))
        })?;
        data.insert(name, bytes);
    }
    validate(&raw, &file, &data).map_err(input)
}

/// Read and parse a design scene (its limb is replaced by the population's, so a scan it names
/// is not read).
pub(crate) fn load_design(path: &Path) -> Result<SceneFile, Failure> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| input(format!("cannot read design scene {file}: {e}")))?;
    parse_scene(&text, &file).map_err(input)
}

/// What `summary.json` says was run (`rectify`: the rectification and its parameter names).
fn meta(
    pop: &Population,
    design: &SceneFile,
    args: &PopulationArgs,
    rectify: Option<(&Rectify, Vec<String>)>,
) -> Meta {
    let fidelity = args.fidelity.map_or(design.fidelity, Resolution::from);
    let mut m = pop.meta(
        design,
        &args.design.display().to_string(),
        fidelity,
        args.custom,
    );
    m.rectify = rectify.map(|(r, parameters)| RectifyMeta {
        space_file: r.space_file.clone(),
        max_evals: r.max_evals,
        seed: r.space.seed.unwrap_or(cuff_optimise::config::DEFAULT_SEED),
        parameters,
    });
    m
}

/// `--rectify SPACE [--rectify-evals M]`: the space read and parsed, the budget checked, and
/// both checked on limb 0's custom cuff; its parameter names.
fn load_rectify(
    pop: &Population,
    design: &SceneFile,
    file: &str,
    args: &PopulationArgs,
) -> Result<Option<(Rectify, Vec<String>)>, Failure> {
    let Some(path) = &args.rectify else {
        if args.rectify_evals.is_some() {
            return Err(input("--rectify-evals needs --rectify SPACE"));
        }
        return Ok(None);
    };
    if args.custom == 0 {
        return Err(input(
            "--rectify needs --custom N: it rectifies the custom cuffs of the first N limbs",
        ));
    }
    let space_file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| input(format!("cannot read design space {space_file}: {e}")))?;
    let space = cuff_optimise::config::parse(&text, &space_file).map_err(input)?;
    let evals = args.rectify_evals.unwrap_or(DEFAULT_RECTIFY_EVALS);
    let r = Rectify::new(space, &space_file, evals).map_err(input)?;
    let fidelity = args.fidelity.map(Resolution::from);
    let names = r.check(pop, design, file, fidelity).map_err(input)?;
    Ok(Some((r, names)))
}

pub fn run_cmd(args: &PopulationArgs) -> Result<i32, Failure> {
    let t0 = Instant::now();
    let design = load_design(&args.design)?;
    let pop = load_population(&args.population)?;
    let file = args.design.display().to_string();
    let rectify = load_rectify(&pop, &design, &file, args)?;
    if let Some(i) = args.limb {
        return write_limb(
            &pop,
            &design,
            &file,
            i,
            args,
            rectify.as_ref().map(|r| &r.0),
        );
    }
    // limb 0 on the design: a design the population cannot carry is refused before any work
    pop.prepare(&design, &file, &pop.draw(0)).map_err(input)?;
    let shard = match &args.shard {
        Some(s) => Shard::parse(s).map_err(input)?,
        None => Shard::ALL,
    };
    let pool = crate::common::threads::thread_pool(args.threads)?;
    let mine = (0..pop.limbs).filter(|&i| shard.contains(i)).count();
    let bar = ProgressBar::new(mine as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} limbs  {per_sec}  eta {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let progress = |done: usize, _: usize| bar.set_position(done as u64);
    let opts = RunOptions {
        shard,
        fidelity: args.fidelity.map(Resolution::from),
        custom_limbs: args.custom,
        rectify: rectify.as_ref().map(|r| &r.0),
    };
    let rows = crate::common::threads::in_pool(pool.as_ref(), || {
        run(&pop, &design, &file, opts, &progress)
    });
    bar.finish_and_clear();
    let rect_meta = rectify.as_ref().map(|(r, n)| (r, n.clone()));
    let report = Report::new(meta(&pop, &design, args, rect_meta), rows);
    write_population(&args.out, &report, !args.no_pictures, !args.no_report)
        .map_err(Failure::Output)?;
    print!("{}", report.text());
    let secs = t0.elapsed().as_secs_f64();
    println!(
        "{mine} of {} limbs (shard {}/{}) in {secs:.2} s ({:.2} s per limb); wrote {}",
        pop.limbs,
        shard.index,
        shard.count,
        secs / mine.max(1) as f64,
        args.out.display()
    );
    Ok(0)
}

/// `--limb I`: the design's scene on limb `i` (and its mesh) for a plain `cuff run`; with
/// `--custom N`, also that limb's own conforming custom cuff, to run beside it; with
/// `--rectify SPACE`, also its rectified cuff (the limb's search run once more).
fn write_limb(
    pop: &Population,
    design: &SceneFile,
    file: &str,
    i: usize,
    args: &PopulationArgs,
    rectify: Option<&Rectify>,
) -> Result<i32, Failure> {
    if i >= pop.limbs {
        return Err(input(format!(
            "--limb = {i}: the population has limbs 0..={}",
            pop.limbs - 1
        )));
    }
    let draw = pop.draw(i);
    let prepared = pop.prepare(design, file, &draw).map_err(input)?;
    ensure_dir(&args.out).map_err(Failure::Output)?;
    if let Some((name, bytes)) = &prepared.mesh {
        write_atomic(&args.out.join(name), bytes).map_err(Failure::Output)?;
    }
    let fidelity = args
        .fidelity
        .map(|f| format!(" --fidelity {f:?}"))
        .unwrap_or_default();
    let mut written = vec![write_limb_scene(
        pop,
        &draw,
        args,
        LimbScene {
            scene: prepared.apply(design),
            suffix: "",
            own: "",
            flags: fidelity.clone(),
            note: String::new(),
        },
    )?];
    if args.custom > 0 {
        let custom = custom_design(design);
        written.push(write_limb_scene(
            pop,
            &draw,
            args,
            LimbScene {
                scene: prepared.apply(&custom),
                suffix: "-custom",
                own: " (its own custom cuff)",
                flags: format!("{fidelity} --custom 1"),
                note: String::new(),
            },
        )?);
        if let Some(r) = rectify {
            let skin = for_population(prepared.apply(&custom), args.fidelity.map(Resolution::from));
            let scan = load(&prepared, &skin, file).map_err(input)?;
            let (e, rect, best) = r.search(&skin, file, scan.as_ref(), i);
            let flags = format!(
                "{fidelity} --custom 1 --rectify {} --rectify-evals {}",
                r.space_file, r.max_evals
            );
            let peak = |e: &cuff_population::Evaluation| {
                e.figures
                    .map_or("-".into(), |f| format!("{:.3} kPa", f.worst_peak_kpa))
            };
            match best {
                Some(scene) => written.push(write_limb_scene(
                    pop,
                    &draw,
                    args,
                    LimbScene {
                        scene,
                        suffix: "-rectified",
                        own: " (its own rectified cuff)",
                        flags,
                        note: format!(
                            "// {} evaluations; worst peak {}, its skin copy {}; the search's \
                             scene: no spring curves, sensors or gait\n",
                            rect.evaluations,
                            peak(&e),
                            peak(&rect.skin_copy)
                        ),
                    },
                )?),
                None => println!(
                    "limb {i}: no rectified cuff ({}; {} evaluations): {}",
                    rect.kind.word(),
                    rect.evaluations,
                    if e.reason.is_empty() {
                        "nothing the search tried scored better than the skin copy"
                    } else {
                        &e.reason
                    }
                ),
            }
        }
    }
    for path in written {
        println!(
            "limb {i} ({}): wrote {}; run it with `cuff run {}`",
            draw.group,
            path.display(),
            path.display()
        );
    }
    Ok(0)
}

/// A scene on one drawn limb to write, `limb-IIIII{suffix}.ron`: `own` says which cuff it is,
/// `flags` the `cuff population` flags that write it, `note` more comment lines.
struct LimbScene<'a> {
    scene: SceneFile,
    suffix: &'a str,
    own: &'a str,
    flags: String,
    note: String,
}

/// Write one scene on one drawn limb, at the run's fidelity when `--fidelity` is given.
fn write_limb_scene(
    pop: &Population,
    draw: &Draw,
    args: &PopulationArgs,
    w: LimbScene<'_>,
) -> Result<PathBuf, Failure> {
    let i = draw.index;
    let LimbScene {
        mut scene,
        suffix,
        own,
        flags,
        note,
    } = w;
    if let Some(f) = args.fidelity {
        scene.fidelity = Resolution::from(f);
    }
    let design = scene
        .name
        .clone()
        .unwrap_or_else(|| args.design.display().to_string());
    scene.name = Some(format!("{design}{own} on limb {i} of {}", pop.name));
    let mut text = format!(
        "// limb {i} of {} ({}), seed {}: {}\n// written by `cuff population {} {} --limb {i}{flags}`{own}\n{note}",
        pop.name,
        pop.file,
        pop.seed,
        draw.parameters
            .iter()
            .map(|(n, v)| format!("{n} = {v:.4}"))
            .collect::<Vec<_>>()
            .join(", "),
        args.design.display(),
        args.population.display(),
    );
    text.push_str(&to_ron(&scene).map_err(|e| Failure::Output(e.into()))?);
    text.push('\n');
    let path = args.out.join(format!("limb-{i:05}{suffix}.ron"));
    write_atomic(&path, text.as_bytes()).map_err(Failure::Output)?;
    Ok(path)
}
