//! The mutation campaign (issue 12 item 3): the real `cuff` binary on many slightly wrong copies
//! of the shipped inputs, each of which must end in bounded time with an answer or a clear error.
//!
//! ## Inputs and commands
//!
//! | input | command |
//! |---|---|
//! | `h3-shank.ron`, `custom-shank.ron`, `custom-clamp-shank.ron` (the gait cycle `gait/h3-cycle.csv` the first and last name unmutated beside them) | `cuff run SCENE --out DIR` (pictures on) |
//! | `h3-shank-space.ron` (its base scene and its gait cycle unmutated beside it) | `cuff sweep SPACE --lhs 4 --seed 1 --threads 1 --out DIR/sweep.csv` |
//! | `indent-cylinder-layer.ron`, `indent-thesis-sphere.ron` | `cuff indent CASE --json --out DIR` |
//! | `sample-9811e.asf`, and the same recording as a CSV export (`KEY,value` header, `Frame N,t,sec` lines, padded rows, CRLF) | `cuff metrics FILE --json --out DIR` (pictures on) |
//! | `openlimb-generic.ron` (a scanned limb; its binary STL unmutated beside it at the path it names, `scans/openlimb-tt-2025-04/mean-limb-full-size.stl`) | `cuff run SCENE --out DIR` (pictures on) |
//! | `openlimb-mesh.stl`: that binary STL (38 910 facets) mutated, `openlimb-generic.ron` unmutated | `cuff run openlimb-generic.ron --out DIR` |
//! | `synthetic-limb.stl`, `.obj`, `.ply`: a small tapered shank from `closed_mesh` (2 376 triangles, mm) as ASCII STL, OBJ and ASCII PLY, mutated, each under its own unmutated `scene.ron` (`fidelity: Fast`, `Landmarks` axis, crop inside the limb, one cuff) | `cuff run scene.ron --out DIR` |
//! | `synthetic-limb-binary.ply`: the same limb as a binary little-endian PLY (`common/mutate_ply.rs`) | `cuff run scene.ron --out DIR` |
//! | `h3-shank-tissue.ron`, `h3-shank-tissue-custom.ron` (bones under soft tissue), `openlimb-custom.ron` (a conforming cuff on the scan, its mesh unmutated beside it) | `cuff run SCENE --out DIR` (3 ramp steps) |
//! | `h3-cycle.csv`: the gait cycle, mutated under the unmutated `h3-shank.ron` | `cuff run h3-shank.ron --out DIR` |
//! | `shank-population.ron` (4 limbs; `h3-shank.ron` beside it), `openlimb-population.ron` (2 limbs; `openlimb-generic.ron` and the five shape-model meshes beside it) | `cuff population DESIGN POP --threads 1 --fidelity Fast --out DIR` |
//! | `h3-shank-space-robust.ron`: the design space under a robust search over the 4-limb shank population | `cuff optimise SPACE --population POP --max-evals 28 --threads 1 --no-pictures --out DIR` |
//!
//! The scenes run at `fidelity: Fast` (the base text's `fidelity: Balanced` is rewritten before
//! mutating, a gait's `cycles: 10` becomes 1, and the OpenLimb scene's `ramp_steps: 10` becomes
//! 3: it is the slowest input) so
//! that the campaign fits in CI; `CUFF_MUTATION_FIDELITY=shipped` keeps the shipped text. The
//! text mutations are those of `common/mutate.rs`; the meshes' own (a face dropped, an index
//! out of range, `nan` in a coordinate, every coordinate × 1000 or × 0.001; for the binary STL
//! byte flips, truncations, an overstated count, NaN/∞/huge coordinates, duplicated, reversed
//! or collapsed facets, a run of facets deleted) are those of `common/mutate_mesh.rs` (a text
//! mesh also gets a face duplicated, two corners swapped, a zero-area face, a face added on an
//! existing edge — non-manifold — and a PLY header count that lies), a binary PLY's those of
//! `common/mutate_ply.rs`, and the scan inputs are built in `common/scan_inputs.rs`. The gait
//! CSV takes the text mutations with `#` comments and its header's columns as names.
//!
//! ## What every mutation must do
//!
//! - not panic (exit 101 or `panicked` on stderr), not be killed by a signal (e.g. an abort on a
//!   failed allocation: each child has 2 GiB of address space);
//! - finish within the time bound: 10 × the slower of the unmutated input itself and the
//!   slowest unmutated rigid or scanned scene at the campaign's fidelity (each run twice at the
//!   start of the test, in the same conditions as the mutations), and at least
//!   [`BOUND_FLOOR_S`]; past it the child is killed and the mutation fails;
//! - either be rejected: exit 2, a message on stderr, nothing in the output folder (it is not
//!   even created);
//! - or be accepted: `run` exits 0 (`converged` in `summary.json`) or 1 (another status);
//!   `sweep` exits 0 with one row and a status per design; `indent` exits 0, or 1 with status
//!   `MaxIterations` or a solver error; `metrics` exits 0; `population` exits 0 with a
//!   `limbs.csv` row per limb; a robust `optimise` exits 0 or 1 with `best.ron` and a
//!   `population` block. No NaN or infinity in any JSON, CSV,
//!   Tekscan or RON output, nor in the JSON on stdout (`common/check.rs` says how each is read).
//! - Exit 3 (an output could not be written) fails: the output folder is a fresh, writable
//!   temporary folder, so no output failure is genuine here.
//!
//! The table's columns: *converged* is a `run` that converged, a sweep whose designs all solved,
//! an indentation that converged, a recording read without warnings; *status* is an accepted
//! input that ended with another status (not converged, a design invalid or failed, no contact,
//! reader warnings).
//!
//! ## Size
//!
//! By default [`DEFAULT_COUNTS`] per input on 2 threads: 2 696 mutations of 21 inputs, 710 s
//! of the children's time and 428 s of wall time on 2 cores shared with two other builds
//! (`custom-shank.ron` unmutated in 2.69 s against 0.37 s on an idle machine); the inputs added for issue 27 are
//! ~14 % of the children's time, the two soft-tissue scenes (3 mutations each, their unmutated
//! run once: 5–8 s each at `Fast`) another 2 %. `CUFF_MUTATIONS=1000` runs that many per
//! input; `CUFF_MUTATION_SEED` changes the seed; `CUFF_MUTATION_ONLY=clamp` runs the inputs
//! whose name contains `clamp` (several, comma-separated: `tissue,population`; `limb`: the
//! scan inputs, `synthetic`: the four small meshes); `CUFF_MUTATION_KEEP=DIR` copies every
//! failing mutated file into `DIR`.
//!
//! Run it with `cargo test --release -p cuff-cli --test mutation -- --nocapture`.

#[path = "common/check.rs"]
mod check;
mod common;
#[path = "common/mutate.rs"]
mod mutate;
#[path = "common/mutate_mesh.rs"]
mod mutate_mesh;
#[path = "common/mutate_ply.rs"]
mod mutate_ply;
#[path = "common/scan_inputs.rs"]
mod scan_inputs;

use mutate::{Kind, MeshText, Mutation, Rng, Syntax};
use std::ffi::OsString;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Mutations per input by default: scenes and the space, indent cases, Tekscan files, the
/// scanned limb's scene and meshes.
const DEFAULT_COUNTS: [(&str, usize); 21] = [
    ("h3-shank.ron", 300),
    ("custom-shank.ron", 300),
    ("custom-clamp-shank.ron", 300),
    ("h3-shank-space.ron", 300),
    ("indent-cylinder-layer.ron", 150),
    ("indent-thesis-sphere.ron", 150),
    ("sample-9811e.asf", 250),
    ("sample-9811e.csv", 250),
    ("openlimb-generic.ron", 60),
    ("openlimb-mesh.stl", 60),
    ("synthetic-limb.stl", 80),
    ("synthetic-limb.obj", 80),
    ("synthetic-limb.ply", 80),
    ("synthetic-limb-binary.ply", 80),
    ("h3-shank-tissue.ron", 3),
    ("h3-shank-tissue-custom.ron", 3),
    ("openlimb-custom.ron", 20),
    ("h3-cycle.csv", 120),
    ("shank-population.ron", 60),
    ("openlimb-population.ron", 20),
    ("h3-shank-space-robust.ron", 30),
];

/// The campaign's seed unless `CUFF_MUTATION_SEED` gives another.
const DEFAULT_SEED: u64 = 12;

/// Children run at once (CI has 2 cores); each child is single-threaded.
const WORKERS: usize = 2;

/// The time bound is 10 × the slowest unmutated scene ...
const BOUND_FACTOR: f64 = 10.0;
/// ... and never below this (s): a Fast scene takes a fraction of a second, and a loaded CI
/// machine must not turn a normal run into a failure.
const BOUND_FLOOR_S: f64 = 5.0;
/// Each unmutated input runs this many times; the slowest run counts.
const BASELINE_RUNS: usize = 2;
/// An unmutated input slower than this (s) runs once (the soft-tissue scenes).
const SLOW_BASELINE_S: f64 = 2.0;
/// The unmutated inputs themselves are given this long (s).
const BASELINE_BOUND_S: f64 = 120.0;

/// Address space of each child (KiB): a shipped scene needs ~30 MB; an input that asks for
/// terabytes must fail its allocation instead of taking the machine.
#[cfg(unix)]
const CHILD_MEMORY_KIB: u64 = 2 * 1024 * 1024;

/// Designs per sweep.
const SWEEP_DESIGNS: usize = 4;

/// Evaluations of a robust search (`--max-evals`): the fewest the search starts with.
const ROBUST_EVALS: usize = 28;

/// Limbs of the shank population in the campaign (shipped: 100, 64 of them for a robust
/// search), and of the OpenLimb shape-model population (shipped: 40): each limb is a solve.
const SHANK_LIMBS: usize = 4;
const OPENLIMB_LIMBS: usize = 2;

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Cmd {
    Run,
    Sweep,
    Indent,
    Metrics,
    /// `cuff population DESIGN TARGET`: the design scene named here, beside the population.
    Population {
        design: &'static str,
    },
    /// `cuff optimise TARGET --population POP`: a robust search over the population named here.
    Robust {
        population: &'static str,
    },
}

/// One input: its name, the file its mutations are drawn from, and the command run on it.
struct Input {
    /// Its name in the table and for `CUFF_MUTATION_ONLY`; it seeds its mutations.
    file: &'static str,
    /// Where the (mutated) file is written in the case's folder: `file`, or a scan's mesh at the
    /// path its scene names.
    path: &'static str,
    /// The file the command is given: the mutated one, or the scene naming a mutated mesh.
    target: &'static str,
    base: Base,
    cmd: Cmd,
    /// Files written unmutated beside it (a design space's base scene, a scan scene's mesh, a
    /// mesh's scene), at paths relative to the case's folder.
    companions: Vec<(&'static str, Arc<[u8]>)>,
    count: usize,
}

/// What an input's mutations start from.
enum Base {
    /// A text file and how it is written.
    Text(String, Syntax),
    /// A binary STL's bytes.
    BinaryStl(Arc<[u8]>),
    /// A mesh written as a binary PLY.
    BinaryPly(mutate_ply::PlyMesh, Arc<[u8]>),
}

impl Input {
    /// The unmutated file.
    fn bytes(&self) -> &[u8] {
        match &self.base {
            Base::Text(t, _) => t.as_bytes(),
            Base::BinaryStl(b) | Base::BinaryPly(_, b) => b,
        }
    }

    /// Mutation `k` under the campaign seed `seed`.
    fn mutation(&self, seed: u64, k: usize) -> Mutation {
        let rng = &mut Rng::for_case(seed, self.file, k);
        match &self.base {
            Base::Text(t, Syntax::Mesh(f)) => mutate_mesh::mutate_text(t, *f, rng),
            Base::Text(t, syntax) => mutate::mutate(t, *syntax, rng),
            Base::BinaryStl(b) => mutate_mesh::mutate_binary_stl(b, rng),
            Base::BinaryPly(m, _) => mutate_ply::mutate(m, rng),
        }
    }

    /// Every kind its mutations draw.
    fn kinds(&self) -> usize {
        match &self.base {
            Base::Text(_, Syntax::Mesh(f)) => 7 + mutate_mesh::text_kinds(*f).len(),
            Base::Text(..) => 7,
            Base::BinaryStl(_) => mutate_mesh::BINARY_KINDS.len(),
            Base::BinaryPly(..) => mutate_ply::KINDS.len(),
        }
    }
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Outcome {
    Converged,
    Status,
    Rejected,
    Failed,
}

struct CaseResult {
    input: usize,
    /// Mutation `index` of the input (its generator's index).
    index: usize,
    kind: Kind,
    /// The field the mutation hit (see [`Mutation::field`]).
    field: String,
    description: String,
    outcome: Outcome,
    seconds: f64,
    problems: Vec<String>,
    stderr: String,
}

fn designs_text(name: &str) -> String {
    match std::fs::read_to_string(common::designs(name)) {
        Ok(t) => t,
        Err(e) => panic!("cannot read designs/{name}: {e}"),
    }
}

/// The shipped recording as a Tekscan CSV export: `KEY,value` header lines, `Frame N,t,sec`
/// frame lines with the elapsed time, data rows padded with a trailing comma, CRLF endings.
fn tekscan_csv(asf: &str) -> String {
    let mut out = String::new();
    let mut in_data = false;
    let mut spf = 0.01;
    for line in asf.lines() {
        let t = line.trim_end();
        let converted = if !in_data {
            if t.starts_with("ASCII_DATA") {
                in_data = true;
                "ASCII_DATA,@@".to_string()
            } else {
                if let Some(v) = t.strip_prefix("SECONDS_PER_FRAME ") {
                    spf = v.trim().parse().unwrap_or(spf);
                }
                t.replacen(' ', ",", 1)
            }
        } else if let Some(n) = t.strip_prefix("Frame ") {
            let n: f64 = n.trim().parse().unwrap_or(1.0);
            format!("Frame {},{:.5},sec", n, (n - 1.0) * spf)
        } else if t.is_empty() || t == "@@" {
            t.to_string()
        } else {
            format!("{t},")
        };
        out.push_str(&converted);
        out.push_str("\r\n");
    }
    out
}

fn env_usize(key: &str) -> Option<usize> {
    std::env::var(key).ok().and_then(|v| v.trim().parse().ok())
}

fn inputs() -> Vec<Input> {
    let shipped = std::env::var("CUFF_MUTATION_FIDELITY").is_ok_and(|v| v == "shipped");
    let scene = |name: &str| {
        let t = designs_text(name);
        if shipped {
            t
        } else {
            assert!(
                t.contains("fidelity: Balanced"),
                "{name} no longer says `fidelity: Balanced`"
            );
            // and one gait cycle of the ten: the sequence's fields are all there to mutate
            t.replace("fidelity: Balanced", "fidelity: Fast")
                .replace("cycles: 10,", "cycles: 1,")
        }
    };
    let gait_cycle = || vec![(common::GAIT_CYCLE, designs_text(common::GAIT_CYCLE))];
    let count = |file: &str| {
        env_usize("CUFF_MUTATIONS").unwrap_or_else(|| {
            DEFAULT_COUNTS
                .iter()
                .find(|(f, _)| *f == file)
                .map_or(100, |(_, n)| *n)
        })
    };
    let asf = designs_text("sample-9811e.asf");
    let mk = |file: &'static str, text: String, syntax, cmd, companions: Vec<_>| Input {
        file,
        path: file,
        target: file,
        base: Base::Text(text, syntax),
        cmd,
        companions: companions
            .into_iter()
            .map(|(name, text): (&'static str, String)| (name, Arc::from(text.into_bytes())))
            .collect(),
        count: count(file),
    };
    let only = std::env::var("CUFF_MUTATION_ONLY").unwrap_or_default();
    let mut all = vec![
        mk(
            "h3-shank.ron",
            scene("h3-shank.ron"),
            Syntax::Ron,
            Cmd::Run,
            gait_cycle(),
        ),
        mk(
            "custom-shank.ron",
            scene("custom-shank.ron"),
            Syntax::Ron,
            Cmd::Run,
            vec![],
        ),
        mk(
            "custom-clamp-shank.ron",
            scene("custom-clamp-shank.ron"),
            Syntax::Ron,
            Cmd::Run,
            gait_cycle(),
        ),
        mk(
            "h3-shank-space.ron",
            designs_text("h3-shank-space.ron"),
            Syntax::Ron,
            Cmd::Sweep,
            vec![
                ("h3-shank.ron", designs_text("h3-shank.ron")),
                (common::GAIT_CYCLE, designs_text(common::GAIT_CYCLE)),
            ],
        ),
        mk(
            "indent-cylinder-layer.ron",
            designs_text("indent-cylinder-layer.ron"),
            Syntax::Ron,
            Cmd::Indent,
            vec![],
        ),
        mk(
            "indent-thesis-sphere.ron",
            designs_text("indent-thesis-sphere.ron"),
            Syntax::Ron,
            Cmd::Indent,
            vec![],
        ),
        mk(
            "sample-9811e.csv",
            tekscan_csv(&asf),
            Syntax::Tekscan,
            Cmd::Metrics,
            vec![],
        ),
        mk(
            "sample-9811e.asf",
            asf,
            Syntax::Tekscan,
            Cmd::Metrics,
            vec![],
        ),
    ];
    all.extend(scan_inputs(shipped, &count));
    all.extend(tissue_and_custom_scan_inputs(shipped, &count));
    all.extend(gait_and_population_inputs(shipped, &count));
    all.into_iter()
        .filter(|i| only.split(',').any(|o| i.file.contains(o)))
        .collect()
}

/// The scanned limb's inputs: the OpenLimb scene mutated (its mesh unmutated beside it), its
/// mesh mutated (the scene unmutated), and the synthetic limb as ASCII STL, OBJ and PLY, each
/// mutated under its own unmutated scene.
fn scan_inputs(shipped: bool, count: &dyn Fn(&str) -> usize) -> Vec<Input> {
    let mesh: Arc<[u8]> = match std::fs::read(common::designs(scan_inputs::OPENLIMB_MESH)) {
        Ok(b) => b.into(),
        Err(e) => panic!("cannot read designs/{}: {e}", scan_inputs::OPENLIMB_MESH),
    };
    let scene = scan_inputs::openlimb_scene(&designs_text(scan_inputs::OPENLIMB_SCENE), shipped);
    let scene_bytes: Arc<[u8]> = Arc::from(scene.clone().into_bytes());
    let mut v = vec![
        Input {
            file: scan_inputs::OPENLIMB_SCENE,
            path: scan_inputs::OPENLIMB_SCENE,
            target: scan_inputs::OPENLIMB_SCENE,
            base: Base::Text(scene, Syntax::Ron),
            cmd: Cmd::Run,
            companions: vec![(scan_inputs::OPENLIMB_MESH, mesh.clone())],
            count: count(scan_inputs::OPENLIMB_SCENE),
        },
        Input {
            file: "openlimb-mesh.stl",
            path: scan_inputs::OPENLIMB_MESH,
            target: scan_inputs::OPENLIMB_SCENE,
            base: Base::BinaryStl(mesh),
            cmd: Cmd::Run,
            companions: vec![(scan_inputs::OPENLIMB_SCENE, scene_bytes)],
            count: count("openlimb-mesh.stl"),
        },
    ];
    let limb = scan_inputs::synthetic_limb();
    for (file, format) in [
        ("synthetic-limb.stl", MeshText::Stl),
        ("synthetic-limb.obj", MeshText::Obj),
        ("synthetic-limb.ply", MeshText::Ply),
    ] {
        let scene = scan_inputs::synthetic_scene(file);
        v.push(Input {
            file,
            path: file,
            target: "scene.ron",
            base: Base::Text(scan_inputs::mesh_text(&limb, format), Syntax::Mesh(format)),
            cmd: Cmd::Run,
            companions: vec![("scene.ron", Arc::from(scene.into_bytes()))],
            count: count(file),
        });
    }
    v
}

/// A shipped scene at the campaign's fidelity: `Fast`, one gait cycle of ten, and (for the slow
/// tissue and scan scenes, `short_ramp`) 3 ramp steps of 10; as shipped when `shipped`.
fn campaign_scene(name: &str, shipped: bool, short_ramp: bool) -> String {
    let t = designs_text(name);
    if shipped {
        return t;
    }
    let mut needles = vec![("fidelity: Balanced", "fidelity: Fast")];
    if short_ramp {
        needles.push(("ramp_steps: 10,", "ramp_steps: 3,"));
    }
    let mut out = t;
    for (from, to) in needles {
        assert!(out.contains(from), "{name} no longer says `{from}`");
        out = out.replace(from, to);
    }
    out.replace("cycles: 10,", "cycles: 1,")
}

/// A soft-tissue scene with its first load case only and no spring curves: its finite-element
/// rung makes every solve ~3 s at `Fast` (the shipped text's 7 load cases and 81 curve points
/// take 70–90 s), and the fields those lines hold are mutated in the rigid scenes already.
fn trim_tissue(text: &str) -> String {
    let mut first = true;
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let t = line.trim_start();
        let extra_case = t.starts_with("LoadCase(") && !std::mem::take(&mut first);
        if !(extra_case || t.starts_with("spring_curves:")) {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// The soft-tissue scenes (`h3-shank-tissue*.ron`: bones under the skin) and the custom cuff on
/// the scanned limb (`openlimb-custom.ron`, its mesh unmutated beside it).
fn tissue_and_custom_scan_inputs(shipped: bool, count: &dyn Fn(&str) -> usize) -> Vec<Input> {
    let mesh: Arc<[u8]> = match std::fs::read(common::designs(scan_inputs::OPENLIMB_MESH)) {
        Ok(b) => b.into(),
        Err(e) => panic!("cannot read designs/{}: {e}", scan_inputs::OPENLIMB_MESH),
    };
    let text_input = |file: &'static str, companions: Vec<(&'static str, Arc<[u8]>)>| Input {
        file,
        path: file,
        target: file,
        base: Base::Text(
            if file.contains("tissue") && !shipped {
                trim_tissue(&campaign_scene(file, shipped, true))
            } else {
                campaign_scene(file, shipped, true)
            },
            Syntax::Ron,
        ),
        cmd: Cmd::Run,
        companions,
        count: count(file),
    };
    vec![
        text_input("h3-shank-tissue.ron", vec![]),
        text_input("h3-shank-tissue-custom.ron", vec![]),
        text_input(
            "openlimb-custom.ron",
            vec![(scan_inputs::OPENLIMB_MESH, mesh)],
        ),
    ]
}

/// The gait cycle CSV (mutated under `h3-shank.ron`), the synthetic limb as a binary PLY, both
/// population files (`cuff population`, each under its design) and the design space under a
/// robust search over the shank population (`cuff optimise --population`).
fn gait_and_population_inputs(shipped: bool, count: &dyn Fn(&str) -> usize) -> Vec<Input> {
    let bytes = |t: String| -> Arc<[u8]> { Arc::from(t.into_bytes()) };
    let file_bytes = |name: &str| -> Arc<[u8]> {
        match std::fs::read(common::designs(name)) {
            Ok(b) => b.into(),
            Err(e) => panic!("cannot read designs/{name}: {e}"),
        }
    };
    let h3 = bytes(campaign_scene("h3-shank.ron", shipped, false));
    let gait = file_bytes(common::GAIT_CYCLE);
    let shank_pop = population_text("shank-population.ron", shipped);
    let ply = ply_of(&scan_inputs::synthetic_limb());
    let ply_bytes: Arc<[u8]> = ply.bytes().into();
    let mut openlimb_companions = vec![(
        scan_inputs::OPENLIMB_SCENE,
        bytes(scan_inputs::openlimb_scene(
            &designs_text(scan_inputs::OPENLIMB_SCENE),
            shipped,
        )),
    )];
    for f in OPENLIMB_MODEL_FILES {
        openlimb_companions.push((f, file_bytes(f)));
    }
    vec![
        Input {
            file: "h3-cycle.csv",
            path: common::GAIT_CYCLE,
            target: "h3-shank.ron",
            base: Base::Text(designs_text(common::GAIT_CYCLE), Syntax::Csv),
            cmd: Cmd::Run,
            companions: vec![("h3-shank.ron", h3.clone())],
            count: count("h3-cycle.csv"),
        },
        Input {
            file: "synthetic-limb-binary.ply",
            path: "synthetic-limb-binary.ply",
            target: "scene.ron",
            base: Base::BinaryPly(ply, ply_bytes),
            cmd: Cmd::Run,
            companions: vec![(
                "scene.ron",
                bytes(scan_inputs::synthetic_scene("synthetic-limb-binary.ply")),
            )],
            count: count("synthetic-limb-binary.ply"),
        },
        Input {
            file: "shank-population.ron",
            path: "shank-population.ron",
            target: "shank-population.ron",
            base: Base::Text(shank_pop.clone(), Syntax::Ron),
            cmd: Cmd::Population {
                design: "h3-shank.ron",
            },
            companions: vec![
                ("h3-shank.ron", h3.clone()),
                (common::GAIT_CYCLE, gait.clone()),
            ],
            count: count("shank-population.ron"),
        },
        Input {
            file: "openlimb-population.ron",
            path: "openlimb-population.ron",
            target: "openlimb-population.ron",
            base: Base::Text(
                population_text("openlimb-population.ron", shipped),
                Syntax::Ron,
            ),
            cmd: Cmd::Population {
                design: scan_inputs::OPENLIMB_SCENE,
            },
            companions: openlimb_companions,
            count: count("openlimb-population.ron"),
        },
        Input {
            file: "h3-shank-space-robust.ron",
            path: "h3-shank-space-robust.ron",
            target: "h3-shank-space-robust.ron",
            base: Base::Text(designs_text("h3-shank-space.ron"), Syntax::Ron),
            cmd: Cmd::Robust {
                population: "shank-population.ron",
            },
            companions: vec![
                ("h3-shank.ron", h3),
                (common::GAIT_CYCLE, gait),
                ("shank-population.ron", bytes(shank_pop)),
            ],
            count: count("h3-shank-space-robust.ron"),
        },
    ]
}

/// The OpenLimb shape model's files the population names (relative to `designs/`).
const OPENLIMB_MODEL_FILES: [&str; 5] = [
    "scans/openlimb-tt-2025-04/normalised-mean-limb-shape.stl",
    "scans/openlimb-tt-2025-04/normalised-1p20.stl",
    "scans/openlimb-tt-2025-04/normalised-1m20.stl",
    "scans/openlimb-tt-2025-04/normalised-102p.stl",
    "scans/openlimb-tt-2025-04/normalised-102m.stl",
];

/// A shipped population with fewer limbs ([`SHANK_LIMBS`], [`OPENLIMB_LIMBS`]), or as shipped.
fn population_text(name: &str, shipped: bool) -> String {
    let t = designs_text(name);
    if shipped {
        return t;
    }
    let swaps: &[(&str, String)] = if name == "shank-population.ron" {
        &[
            ("limbs: 100,", format!("limbs: {SHANK_LIMBS},")),
            ("robust_limbs: 64,", format!("robust_limbs: {SHANK_LIMBS},")),
        ]
    } else {
        &[("limbs: 40,", format!("limbs: {OPENLIMB_LIMBS},"))]
    };
    let mut out = t;
    for (from, to) in swaps {
        assert!(out.contains(from), "{name} no longer says `{from}`");
        out = out.replace(from, to);
    }
    out
}

/// A scan mesh as a binary PLY's vertices (mm, `f32`) and faces.
fn ply_of(m: &cuff_geometry::mesh::ScanMesh) -> mutate_ply::PlyMesh {
    mutate_ply::PlyMesh {
        vertices: m
            .vertices
            .iter()
            .map(|v| [v.x, v.y, v.z].map(|c| (c * 1e3) as f32))
            .collect(),
        faces: m
            .triangles
            .iter()
            .map(|t| t.map(|i| i32::try_from(i).unwrap_or(i32::MAX)))
            .collect(),
    }
}

/// The command line of `cmd` on `file`, writing into `out`.
fn args(cmd: Cmd, dir: &Path, file: &Path, out: &Path) -> Vec<OsString> {
    let mut a: Vec<OsString> = Vec::new();
    let mut push = |s: &str| a.push(s.into());
    match cmd {
        Cmd::Run => push("run"),
        Cmd::Sweep => push("sweep"),
        Cmd::Indent => push("indent"),
        Cmd::Metrics => push("metrics"),
        Cmd::Population { .. } => push("population"),
        Cmd::Robust { .. } => push("optimise"),
    }
    if let Cmd::Population { design } = cmd {
        a.push(dir.join(design).into());
    }
    a.push(file.into());
    match cmd {
        Cmd::Run => {}
        Cmd::Population { .. } => {
            for s in ["--threads", "1", "--fidelity", "Fast"] {
                a.push(s.into());
            }
        }
        Cmd::Robust { population } => {
            a.push("--population".into());
            a.push(dir.join(population).into());
            let n = ROBUST_EVALS.to_string();
            for s in ["--max-evals", n.as_str(), "--threads", "1", "--no-pictures"] {
                a.push(s.into());
            }
        }
        Cmd::Sweep => {
            let n = SWEEP_DESIGNS.to_string();
            for s in ["--lhs", n.as_str(), "--seed", "1", "--threads", "1"] {
                a.push(s.into());
            }
        }
        Cmd::Indent | Cmd::Metrics => a.push("--json".into()),
    }
    a.push("--out".into());
    a.push(if cmd == Cmd::Sweep {
        out.join("sweep.csv").into()
    } else {
        out.into()
    });
    a
}

/// The child process: the real binary, single-threaded, no backtraces, bounded memory.
fn command(args: &[OsString]) -> Command {
    let bin = env!("CARGO_BIN_EXE_cuff");
    #[cfg(unix)]
    let mut c = {
        let mut c = Command::new("sh");
        c.arg("-c")
            .arg(format!(
                "ulimit -v {CHILD_MEMORY_KIB} 2>/dev/null; exec \"$0\" \"$@\""
            ))
            .arg(bin);
        c
    };
    #[cfg(not(unix))]
    let mut c = Command::new(bin);
    c.args(args)
        .env("RUST_BACKTRACE", "0")
        .env("RAYON_NUM_THREADS", "1")
        .stdin(Stdio::null());
    c
}

/// Wait for the child until `bound`; kill it past that. `None` when it was killed.
fn wait_bounded(child: &mut Child, bound: Duration) -> (Option<ExitStatus>, f64) {
    let t0 = Instant::now();
    let mut nap = Duration::from_millis(1);
    loop {
        match child.try_wait() {
            Ok(Some(status)) => return (Some(status), t0.elapsed().as_secs_f64()),
            Ok(None) => {}
            Err(e) => panic!("cannot wait for cuff: {e}"),
        }
        if t0.elapsed() > bound {
            let _ = child.kill();
            let _ = child.wait();
            return (None, t0.elapsed().as_secs_f64());
        }
        std::thread::sleep(nap);
        nap = (nap * 2).min(Duration::from_millis(10));
    }
}

fn read_lossy(p: &Path) -> String {
    std::fs::read(p)
        .map(|b| String::from_utf8_lossy(&b).into_owned())
        .unwrap_or_default()
}

/// The first lines of stderr worth showing: a panic's location and message, or the error.
fn stderr_excerpt(stderr: &str) -> String {
    let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    let start = lines
        .iter()
        .position(|l| l.contains("panicked"))
        .unwrap_or(0);
    let mut s = lines[start.min(lines.len())..]
        .iter()
        .take(3)
        .copied()
        .collect::<Vec<_>>()
        .join(" | ");
    if s.chars().count() > 300 {
        s = s.chars().take(297).collect::<String>() + "...";
    }
    s
}

/// Run one input (mutated or not) in `dir` and judge what happened.
fn run_case(
    input: &Input,
    bytes: &[u8],
    dir: &Path,
    bound: Duration,
) -> (Outcome, f64, Vec<String>, String) {
    let write = |name: &str, b: &[u8]| {
        let path = dir.join(name);
        if let Some(parent) = path.parent() {
            let _ = std::fs::create_dir_all(parent);
        }
        if let Err(e) = std::fs::write(&path, b) {
            panic!("cannot write {name} into {}: {e}", dir.display());
        }
    };
    for (name, bytes) in &input.companions {
        write(name, bytes);
    }
    write(input.path, bytes);
    let out = dir.join("out");
    let (stdout_path, stderr_path) = (dir.join("stdout.txt"), dir.join("stderr.txt"));
    let file_for = |p: &Path| match std::fs::File::create(p) {
        Ok(f) => f,
        Err(e) => panic!("cannot create {}: {e}", p.display()),
    };
    let mut child = match command(&args(input.cmd, dir, &dir.join(input.target), &out))
        .stdout(file_for(&stdout_path))
        .stderr(file_for(&stderr_path))
        .spawn()
    {
        Ok(c) => c,
        Err(e) => panic!("cannot run cuff: {e}"),
    };
    let (status, seconds) = wait_bounded(&mut child, bound);
    let (stdout, stderr) = (read_lossy(&stdout_path), read_lossy(&stderr_path));
    let (outcome, problems) = judge(input.cmd, status, &stdout, &stderr, &out, bound);
    (outcome, seconds, problems, stderr_excerpt(&stderr))
}

fn failed(problems: Vec<String>) -> (Outcome, Vec<String>) {
    (Outcome::Failed, problems)
}

/// The outcome of a finished (or killed) child, from its exit, its streams and its outputs.
fn judge(
    cmd: Cmd,
    status: Option<ExitStatus>,
    stdout: &str,
    stderr: &str,
    out: &Path,
    bound: Duration,
) -> (Outcome, Vec<String>) {
    let Some(status) = status else {
        return failed(vec![format!(
            "still running after the {:.1} s bound: killed",
            bound.as_secs_f64()
        )]);
    };
    let code = status.code();
    if code == Some(101) || stderr.contains("panicked") {
        return failed(vec!["panicked".into()]);
    }
    let Some(code) = code else {
        #[cfg(unix)]
        let signal = std::os::unix::process::ExitStatusExt::signal(&status).unwrap_or(0);
        #[cfg(not(unix))]
        let signal = 0;
        return failed(vec![format!(
            "killed by signal {signal} (an abort: a failed allocation?)"
        )]);
    };
    match (code, cmd) {
        (2, _) => {
            let mut p = Vec::new();
            if out.exists() {
                let written = list_files(out);
                p.push(format!(
                    "rejected (exit 2) but wrote into --out: {}",
                    written.join(", ")
                ));
            }
            if !stderr.contains("error") {
                p.push("rejected (exit 2) without an error message on stderr".into());
            }
            if p.is_empty() {
                (Outcome::Rejected, p)
            } else {
                failed(p)
            }
        }
        (3, _) => failed(vec![
            "exit 3 (an output could not be written) into a writable temporary folder".into(),
        ]),
        (0 | 1, Cmd::Run) => accepted_run(code, out),
        (0, Cmd::Sweep) => accepted_sweep(out),
        (0 | 1, Cmd::Indent) => accepted_indent(code, stdout, stderr, out),
        (0, Cmd::Metrics) => accepted_metrics(stdout, out),
        (0, Cmd::Population { .. }) => accepted_population(out),
        (0 | 1, Cmd::Robust { .. }) => accepted_robust(code, out),
        (c, _) => failed(vec![format!("exit {c}, which this command never gives")]),
    }
}

fn list_files(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(Result::ok)
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

/// Every output file in `out`, checked by its extension; temporary files left behind fail.
fn check_outputs(out: &Path) -> Vec<String> {
    let mut p = Vec::new();
    for name in list_files(out) {
        let text = read_lossy(&out.join(&name));
        if name.ends_with(".tmp") || name.contains(".tmp.") {
            p.push(format!("temporary file {name} left behind"));
        } else if name.ends_with(".json") {
            p.extend(check::json(&name, &text));
        } else if name.ends_with(".csv") {
            p.extend(check::csv(&name, &text));
        } else if name.ends_with(".asf") {
            p.extend(check::tekscan(&name, &text));
        } else if name.ends_with(".ron") {
            p.extend(check::ron(&name, &text));
        }
    }
    p
}

fn read_json(path: &Path) -> Option<serde_json::Value> {
    serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()
}

fn accepted_run(code: i32, out: &Path) -> (Outcome, Vec<String>) {
    let mut p = check_outputs(out);
    let Some(summary) = read_json(&out.join("summary.json")) else {
        p.push(format!("exit {code} without a readable summary.json"));
        return failed(p);
    };
    // a gait sequence that stopped early is a non-converged run too (exit 1), its reason in the
    // gait block
    let gait_stopped = summary
        .get("gait")
        .and_then(|g| g.get("converged"))
        .and_then(serde_json::Value::as_bool)
        == Some(false);
    let converged = summary
        .get("converged")
        .and_then(serde_json::Value::as_bool)
        .map(|c| c && !gait_stopped);
    let status = summary
        .get("status")
        .and_then(serde_json::Value::as_str)
        .unwrap_or("");
    if status.is_empty() {
        p.push("summary.json has no status".into());
    }
    match (code, converged) {
        (0, Some(true)) | (1, Some(false)) => {}
        _ => p.push(format!(
            "exit {code} but summary.json says converged = {converged:?} ({status})"
        )),
    }
    if !p.is_empty() {
        return failed(p);
    }
    (
        if code == 0 {
            Outcome::Converged
        } else {
            Outcome::Status
        },
        p,
    )
}

/// A population run: its table has a row per limb, its summary counts each outcome;
/// *converged* when no limb's solve failed (fitted, loose, not held or not fitting are answers).
fn accepted_population(out: &Path) -> (Outcome, Vec<String>) {
    let mut p = check_outputs(out);
    let Some(summary) = read_json(&out.join("summary.json")) else {
        p.push("exit 0 without a readable summary.json".into());
        return failed(p);
    };
    let limbs = summary
        .get("run")
        .and_then(|r| r.get("limbs"))
        .and_then(serde_json::Value::as_u64);
    let rows = std::fs::read_to_string(out.join("limbs.csv"))
        .map(|t| t.lines().count().saturating_sub(1) as u64)
        .ok();
    if limbs.is_none() || rows != limbs {
        p.push(format!(
            "limbs.csv has {rows:?} rows for the summary's {limbs:?} limbs"
        ));
    }
    let failed_limbs = summary
        .get("outcomes")
        .and_then(|o| o.get("failed"))
        .and_then(serde_json::Value::as_u64)
        .unwrap_or(0);
    if !p.is_empty() {
        return failed(p);
    }
    (
        if failed_limbs == 0 {
            Outcome::Converged
        } else {
            Outcome::Status
        },
        p,
    )
}

/// A robust search: exit 0 (its constraints met) or 1, `summary.json` with a `population`
/// block, `best.ron`.
fn accepted_robust(code: i32, out: &Path) -> (Outcome, Vec<String>) {
    let mut p = check_outputs(out);
    match read_json(&out.join("summary.json")) {
        Some(s) if s.get("population").is_some_and(|b| !b.is_null()) => {}
        Some(_) => p.push("summary.json has no population block".into()),
        None => p.push(format!("exit {code} without a readable summary.json")),
    }
    if !out.join("best.ron").exists() {
        p.push(format!("exit {code} without best.ron"));
    }
    if !p.is_empty() {
        return failed(p);
    }
    let o = if code == 0 {
        Outcome::Converged
    } else {
        Outcome::Status
    };
    (o, p)
}

fn accepted_sweep(out: &Path) -> (Outcome, Vec<String>) {
    let path = out.join("sweep.csv");
    let Ok(text) = std::fs::read_to_string(&path) else {
        return failed(vec!["exit 0 without sweep.csv".into()]);
    };
    let mut p = check_outputs(out);
    let header: Vec<&str> = text.lines().next().unwrap_or_default().split(',').collect();
    let column = header.iter().position(|h| *h == "status");
    let rows: Vec<&str> = text.lines().skip(1).collect();
    if rows.len() != SWEEP_DESIGNS {
        p.push(format!(
            "sweep.csv has {} rows for {SWEEP_DESIGNS} designs",
            rows.len()
        ));
    }
    let statuses: Vec<&str> = rows
        .iter()
        .map(|r| column.and_then(|c| r.split(',').nth(c)).unwrap_or(""))
        .collect();
    if let Some(s) = statuses
        .iter()
        .find(|s| !matches!(**s, "solved" | "invalid" | "failed"))
    {
        p.push(format!("sweep.csv: a design's status is `{s}`"));
    }
    if !p.is_empty() {
        return failed(p);
    }
    let all_solved = statuses.iter().all(|s| *s == "solved");
    (
        if all_solved {
            Outcome::Converged
        } else {
            Outcome::Status
        },
        p,
    )
}

fn accepted_indent(code: i32, stdout: &str, stderr: &str, out: &Path) -> (Outcome, Vec<String>) {
    if code == 1 && stdout.trim().is_empty() {
        // the solver gave up: a message, no outputs
        return if stderr.contains("error") && !out.exists() {
            (Outcome::Status, vec![])
        } else {
            failed(vec![
                "exit 1 without a result or a message, or with outputs".into(),
            ])
        };
    }
    let mut p = check::json("stdout", stdout);
    p.extend(check_outputs(out));
    let status = serde_json::from_str::<serde_json::Value>(stdout)
        .ok()
        .and_then(|v| v.get("status").and_then(|s| s.as_str()).map(str::to_owned))
        .unwrap_or_default();
    match (code, status.as_str()) {
        (0, "Converged" | "NoContact") | (1, "MaxIterations") => {}
        _ => p.push(format!("exit {code} with status `{status}`")),
    }
    if !out.join("indent.json").exists() {
        p.push("no indent.json".into());
    }
    if !p.is_empty() {
        return failed(p);
    }
    (
        if status == "Converged" {
            Outcome::Converged
        } else {
            Outcome::Status
        },
        p,
    )
}

fn accepted_metrics(stdout: &str, out: &Path) -> (Outcome, Vec<String>) {
    let mut p = check::json("stdout", stdout);
    p.extend(check_outputs(out));
    let names = list_files(out);
    let Some(json) = names
        .iter()
        .find(|n| n.starts_with("metrics_") && n.ends_with(".json"))
    else {
        p.push("exit 0 without metrics_<name>.json".into());
        return failed(p);
    };
    if !names.iter().any(|n| n.ends_with(".png")) {
        p.push("exit 0 without the picture".into());
    }
    let warned = read_json(&out.join(json))
        .and_then(|v| {
            v.get("warnings")
                .and_then(|w| w.as_array())
                .map(|w| !w.is_empty())
        })
        .unwrap_or(false);
    if !p.is_empty() {
        return failed(p);
    }
    (
        if warned {
            Outcome::Status
        } else {
            Outcome::Converged
        },
        p,
    )
}

fn tempdir() -> tempfile::TempDir {
    match tempfile::tempdir() {
        Ok(d) => d,
        Err(e) => panic!("cannot make a temporary folder: {e}"),
    }
}

fn case_dir(root: &Path, input: &Input, index: Option<usize>) -> PathBuf {
    let stem = input.file.replace('.', "_");
    let dir = root.join(match index {
        Some(i) => format!("{stem}-{i}"),
        None => format!("{stem}-base"),
    });
    if let Err(e) = std::fs::create_dir_all(&dir) {
        panic!("cannot create {}: {e}", dir.display());
    }
    dir
}

/// Run every unmutated input [`BASELINE_RUNS`] times; each must be accepted cleanly. Returns
/// each input's time bound (10 × the slower of its own slowest run and the slowest rigid or
/// scanned scene's, at least [`BOUND_FLOOR_S`]) and its slowest run (s).
fn baselines(inputs: &[Input], root: &Path) -> (Vec<Duration>, Vec<(usize, f64)>) {
    let mut slowest_scene: f64 = 0.0;
    let mut times = Vec::new();
    for (i, input) in inputs.iter().enumerate() {
        let bound = Duration::from_secs_f64(BASELINE_BOUND_S);
        let mut seconds: f64 = 0.0;
        for run in 0..BASELINE_RUNS {
            if run > 0 && seconds > SLOW_BASELINE_S {
                break;
            }
            let dir = case_dir(root, input, None);
            let (outcome, t, problems, stderr) = run_case(input, input.bytes(), &dir, bound);
            // a robust search of 28 evaluations may end with its constraints unmet (exit 1)
            assert!(
                outcome == Outcome::Converged
                    || outcome == Outcome::Status && matches!(input.cmd, Cmd::Robust { .. }),
                "the unmutated {} is not accepted cleanly ({outcome:?}): {problems:?} {stderr}",
                input.file
            );
            seconds = seconds.max(t);
            let _ = std::fs::remove_dir_all(&dir);
        }
        if input.cmd == Cmd::Run && !input.file.contains("tissue") {
            slowest_scene = slowest_scene.max(seconds);
        }
        times.push((i, seconds));
    }
    let shared = (BOUND_FACTOR * slowest_scene).max(BOUND_FLOOR_S);
    let bounds = times
        .iter()
        .map(|(_, t)| Duration::from_secs_f64(shared.max(BOUND_FACTOR * t)))
        .collect();
    (bounds, times)
}

/// Run every mutation of every input on [`WORKERS`] threads; results in input, index order.
fn campaign(inputs: &[Input], root: &Path, seed: u64, bounds: &[Duration]) -> Vec<CaseResult> {
    let jobs: Vec<(usize, usize)> = inputs
        .iter()
        .enumerate()
        .flat_map(|(i, input)| (0..input.count).map(move |k| (i, k)))
        .collect();
    let next = AtomicUsize::new(0);
    let results = Mutex::new(Vec::with_capacity(jobs.len()));
    let keep = std::env::var_os("CUFF_MUTATION_KEEP").map(PathBuf::from);
    std::thread::scope(|s| {
        for _ in 0..WORKERS {
            s.spawn(|| loop {
                let j = next.fetch_add(1, Ordering::Relaxed);
                let Some(&(i, k)) = jobs.get(j) else { break };
                let input = &inputs[i];
                let m: Mutation = input.mutation(seed, k);
                let dir = case_dir(root, input, Some(k));
                let (outcome, seconds, problems, stderr) =
                    run_case(input, &m.bytes, &dir, bounds[i]);
                if outcome == Outcome::Failed {
                    if let Some(keep) = &keep {
                        let _ = std::fs::create_dir_all(keep);
                        let _ = std::fs::write(keep.join(format!("{k}-{}", input.file)), &m.bytes);
                    }
                }
                let _ = std::fs::remove_dir_all(&dir);
                let r = CaseResult {
                    input: i,
                    index: k,
                    kind: m.kind,
                    field: m.field.clone(),
                    description: m.to_string(),
                    outcome,
                    seconds,
                    problems,
                    stderr,
                };
                match results.lock() {
                    Ok(mut v) => v.push(r),
                    Err(e) => panic!("a worker panicked: {e}"),
                }
            });
        }
    });
    let mut v = match results.into_inner() {
        Ok(v) => v,
        Err(e) => panic!("a worker panicked: {e}"),
    };
    v.sort_by_key(|r| (r.input, r.index));
    v
}

/// What a failure is about, for grouping: the panic's location, the time bound, or the first
/// problem with its numbers blanked (so `load_cases[3]` and `load_cases[5]` group together).
fn cause(r: &CaseResult) -> String {
    let first = r.problems.first().map_or("", String::as_str);
    if first == "panicked" {
        let at = r.stderr.split("panicked at ").nth(1).unwrap_or("");
        let location = at.split(": |").next().unwrap_or(at);
        let message: String = at
            .split(" | ")
            .nth(1)
            .unwrap_or("")
            .chars()
            .take(70)
            .collect();
        format!("panic at {location}: {}", blank_numbers(&message))
    } else if first.starts_with("still running") {
        "over the time bound".to_string()
    } else {
        blank_numbers(first.split(", where").next().unwrap_or(first))
    }
}

/// Every run of digits as `#`.
fn blank_numbers(text: &str) -> String {
    let mut out = String::new();
    let mut in_number = false;
    for ch in text.chars() {
        if ch.is_ascii_digit() {
            if !in_number {
                out.push('#');
            }
            in_number = true;
        } else {
            out.push(ch);
            in_number = false;
        }
    }
    out
}

fn slowest_accepted<'a>(rs: &[&'a CaseResult]) -> Option<&'a CaseResult> {
    rs.iter()
        .copied()
        .filter(|r| matches!(r.outcome, Outcome::Converged | Outcome::Status))
        .max_by(|a, b| a.seconds.total_cmp(&b.seconds))
}

/// One line per kind of mutation: how many ran, were accepted, rejected, or failed.
fn by_kind(all: &[&CaseResult]) -> String {
    let mut kinds: Vec<Kind> = all.iter().map(|r| r.kind).collect();
    kinds.sort();
    kinds.dedup();
    let mut s = String::from("by kind (run: accepted / rejected / failed):");
    for (i, k) in kinds.iter().enumerate() {
        let rs: Vec<&&CaseResult> = all.iter().filter(|r| r.kind == *k).collect();
        let n = |o: &[Outcome]| rs.iter().filter(|r| o.contains(&r.outcome)).count();
        let sep = if i % 3 == 0 { "\n  " } else { "; " };
        s += &format!(
            "{sep}{} {}: {} / {} / {}",
            k.name(),
            rs.len(),
            n(&[Outcome::Converged, Outcome::Status]),
            n(&[Outcome::Rejected]),
            n(&[Outcome::Failed])
        );
    }
    s + "\n"
}

/// The summary table, the slowest accepted case, and every failure with its reproducer.
fn report(
    inputs: &[Input],
    results: &[CaseResult],
    bounds: &[Duration],
    base: &[(usize, f64)],
    wall: f64,
) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\nmutation campaign (unmutated input's time, and the mutations' bound): {}",
        base.iter()
            .map(|(i, t)| format!(
                "{} {t:.2} s ≤ {:.1} s",
                inputs[*i].file,
                bounds[*i].as_secs_f64()
            ))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        s,
        "{:<27} {:>6} {:>10} {:>7} {:>9} {:>9} {:>9}  slowest accepted",
        "input", "run", "converged", "status", "rejected", "failures", "child s"
    );
    let busy = |rs: &[&CaseResult]| rs.iter().map(|r| r.seconds).sum::<f64>();
    let count = |rs: &[&CaseResult], o: Outcome| rs.iter().filter(|r| r.outcome == o).count();
    let mut all: Vec<&CaseResult> = Vec::new();
    for (i, input) in inputs.iter().enumerate() {
        let rs: Vec<&CaseResult> = results.iter().filter(|r| r.input == i).collect();
        let slow = slowest_accepted(&rs);
        let _ = writeln!(
            s,
            "{:<27} {:>6} {:>10} {:>7} {:>9} {:>9} {:>9.1}  {}",
            input.file,
            rs.len(),
            count(&rs, Outcome::Converged),
            count(&rs, Outcome::Status),
            count(&rs, Outcome::Rejected),
            count(&rs, Outcome::Failed),
            busy(&rs),
            slow.map_or("-".into(), |r| format!("{:.2} s (#{})", r.seconds, r.index))
        );
        all.extend(rs);
    }
    let _ = writeln!(
        s,
        "{:<27} {:>6} {:>10} {:>7} {:>9} {:>9} {:>9.1}  (wall {wall:.1} s)",
        "total",
        all.len(),
        count(&all, Outcome::Converged),
        count(&all, Outcome::Status),
        count(&all, Outcome::Rejected),
        count(&all, Outcome::Failed),
        busy(&all)
    );
    let _ = writeln!(
        s,
        "(child s: the children's wall time, killed ones at the bound; converged: see the test's doc)"
    );
    s += &by_kind(&all);
    if let Some(r) = slowest_accepted(&all) {
        let _ = writeln!(
            s,
            "slowest accepted: {} #{} in {:.2} s: {}",
            inputs[r.input].file, r.index, r.seconds, r.description
        );
    }
    let failures: Vec<&&CaseResult> = all
        .iter()
        .filter(|r| r.outcome == Outcome::Failed)
        .collect();
    if !failures.is_empty() {
        let mut causes: Vec<((String, String), Vec<&CaseResult>)> = Vec::new();
        for r in &failures {
            let c = (cause(r), r.field.clone());
            match causes.iter_mut().find(|(k, _)| *k == c) {
                Some((_, v)) => v.push(r),
                None => causes.push((c, vec![r])),
            }
        }
        causes.sort_by(|a, b| b.1.len().cmp(&a.1.len()).then(a.0.cmp(&b.0)));
        let _ = writeln!(
            s,
            "\nfailures by cause (count, cause, field hit, one reproducer):"
        );
        for ((c, field), rs) in &causes {
            let r = rs[0];
            let _ = writeln!(
                s,
                "{:>4} × {c} [{field}]\n       e.g. {} #{}: {}",
                rs.len(),
                inputs[r.input].file,
                r.index,
                r.description
            );
        }
        let _ = writeln!(s, "\n{} failing mutations:", failures.len());
        for r in failures {
            let _ = writeln!(
                s,
                "- {} #{} ({}, {:.2} s): {}\n    what went wrong: {}\n    stderr: {}",
                inputs[r.input].file,
                r.index,
                r.kind.name(),
                r.seconds,
                r.description,
                r.problems.join("; "),
                r.stderr
            );
        }
    }
    s
}

#[test]
fn every_mutation_ends_in_bounded_time_with_an_answer_or_a_clear_error() {
    let t0 = Instant::now();
    let inputs = inputs();
    let seed = std::env::var("CUFF_MUTATION_SEED")
        .ok()
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or(DEFAULT_SEED);
    let root = tempdir();
    let (bounds, base) = baselines(&inputs, root.path());
    let results = campaign(&inputs, root.path(), seed, &bounds);
    let text = report(
        &inputs,
        &results,
        &bounds,
        &base,
        t0.elapsed().as_secs_f64(),
    );
    println!("{text}");
    let failures = results
        .iter()
        .filter(|r| r.outcome == Outcome::Failed)
        .count();
    assert!(
        failures == 0,
        "{failures} of {} mutations failed (seed {seed}); the list is above",
        results.len()
    );
}

// ---------------------------------------------------------------------------------------------
// The campaign's own machinery

#[test]
fn mutations_are_deterministic_change_the_file_and_cover_every_kind() {
    for input in inputs() {
        let mut kinds = std::collections::BTreeSet::new();
        for k in 0..200 {
            let a = input.mutation(DEFAULT_SEED, k);
            let b = input.mutation(DEFAULT_SEED, k);
            assert_eq!(
                (&a.bytes, a.to_string()),
                (&b.bytes, b.to_string()),
                "{} #{k}",
                input.file
            );
            assert_ne!(
                a.bytes,
                input.bytes(),
                "{} #{k} changes nothing: {a}",
                input.file
            );
            kinds.insert(a.kind);
        }
        assert_eq!(kinds.len(), input.kinds(), "{}: only {kinds:?}", input.file);
    }
    // another seed, other mutations
    let t = designs_text("h3-shank.ron");
    let draw =
        |seed| mutate::mutate(&t, Syntax::Ron, &mut Rng::for_case(seed, "h3-shank.ron", 0)).bytes;
    assert_ne!(draw(1), draw(2));
}

#[test]
fn mesh_mutations_find_every_vertex_and_face_and_do_what_they_say() {
    let limb = scan_inputs::synthetic_limb();
    let (nv, nf) = (limb.vertices.len(), limb.triangles.len());
    for format in [MeshText::Stl, MeshText::Obj, MeshText::Ply] {
        let text = scan_inputs::mesh_text(&limb, format);
        // an STL repeats each corner per facet
        let vertices = if format == MeshText::Stl { 3 * nf } else { nv };
        assert_eq!(
            mutate_mesh::counts(&text, format),
            (vertices, nf),
            "{format:?}"
        );
        for k in 0..120 {
            let m = mutate_mesh::mutate_text(&text, format, &mut Rng::for_case(1, "t", k));
            let after = String::from_utf8_lossy(&m.bytes).into_owned();
            let (v, f) = mutate_mesh::counts(&after, format);
            match m.kind {
                Kind::DropFace => assert_eq!(
                    (v, f),
                    (vertices - 3 * usize::from(format == MeshText::Stl), nf - 1),
                    "{m}"
                ),
                Kind::ScaleAll | Kind::NanCoordinate | Kind::IndexOutOfRange => {
                    assert_eq!((v, f), (vertices, nf), "{m}");
                }
                _ => {}
            }
        }
    }
    let stl = match std::fs::read(common::designs(scan_inputs::OPENLIMB_MESH)) {
        Ok(b) => b,
        Err(e) => panic!("{e}"),
    };
    let (n, whole) = mutate_mesh::binary_stl_shape(&stl);
    assert!(whole && n == 38_910, "{n}");
    for k in 0..60 {
        let m = mutate_mesh::mutate_binary_stl(&stl, &mut Rng::for_case(1, "b", k));
        let (count, whole) = mutate_mesh::binary_stl_shape(&m.bytes);
        match m.kind {
            Kind::Truncate | Kind::CountOverstated => assert!(!whole, "{m}"),
            Kind::Hole => assert!(whole && count < n, "{m}"),
            Kind::DuplicateFacets => assert!(whole && count > n, "{m}"),
            Kind::NonFiniteFacet | Kind::ReverseWinding | Kind::CollapseFacet => {
                assert!(whole && count == n, "{m}");
            }
            _ => {}
        }
    }
}

#[test]
fn rng_below_stays_in_range_and_spreads() {
    let mut rng = Rng::new(7);
    let mut seen = [0usize; 10];
    for _ in 0..10_000 {
        seen[rng.below(10)] += 1;
    }
    assert!(seen.iter().all(|&n| (800..1200).contains(&n)), "{seen:?}");
}

#[test]
fn numbers_and_names_skip_comments_strings_and_words() {
    let ron = "Scene(name: \"a 12 b\", // 34 and \"q\"\n  x: -5.0, y: 1e-3, z: (2, +7), s: \"9811E\" /* 8 */)\n";
    assert_eq!(
        mutate::number_tokens(ron, Syntax::Ron),
        ["-5.0", "1e-3", "2", "+7"]
    );
    assert_eq!(mutate::name_tokens(ron, Syntax::Ron), ["a 12 b", "9811E"]);
    let variants = "Case(\n  indenter: Sphere(radius_mm: 1.0), // note: Not\n  model: Auto,\n)\n";
    assert_eq!(
        mutate::name_tokens(variants, Syntax::Ron),
        ["Sphere", "Auto"]
    );
    let asf =
        "SENSOR_TYPE 9811E\nROWS 16\nCOMMENTS: 16 x 6 array\nASCII_DATA @@\nFrame 1\n0,1.5,B\n";
    assert_eq!(
        mutate::number_tokens(asf, Syntax::Tekscan),
        ["16", "1", "0", "1.5"]
    );
    assert_eq!(
        mutate::name_tokens(asf, Syntax::Tekscan),
        [
            "SENSOR_TYPE",
            "ROWS",
            "COMMENTS",
            "ASCII_DATA",
            "Frame",
            "B"
        ]
    );
}

#[test]
fn checks_flag_non_finite_numbers_but_not_names() {
    let clean = |p: Vec<String>| assert!(p.is_empty(), "{p:?}");
    let flagged = |p: Vec<String>| assert!(!p.is_empty());
    clean(check::json(
        "j",
        r#"{"name": "NaN inf", "x": 1.5e-7, "cop_mm": null, "ok": true}"#,
    ));
    clean(check::json(
        "j",
        r#"{"series": [{"peak_pressure_kpa": null, "time_s": null}]}"#,
    ));
    flagged(check::json("j", r#"{"x": NaN}"#));
    flagged(check::json("j", r#"{"x": -Infinity}"#));
    flagged(check::json("j", r#"{"peak_pressure_kpa": null}"#));
    flagged(check::json("j", r#"{"x": [1.0, null]}"#));
    clean(check::csv(
        "c",
        "axis,NaN strap tension_n,d.foam0.material\nx,1.5,NaN\nrx,,EVA\n",
    ));
    flagged(check::csv("c", "a,b\n1.0,inf\n"));
    flagged(check::csv("c", "a,b\n1.0,NaN\n"));
    clean(check::tekscan(
        "t",
        "SENSOR_TYPE NaN\nROWS 1\nCOLS 2\nASCII_DATA @@\nFrame 1\n0.5,B\n@@\n",
    ));
    flagged(check::tekscan(
        "t",
        "ROWS 1\nCOLS 2\nASCII_DATA @@\nFrame 1\n0.5,NaN\n@@\n",
    ));
    flagged(check::tekscan("t", "ROW_SPACING inf mm\nASCII_DATA @@\n"));
    clean(check::ron(
        "r",
        "Curves(name: \"NaN\", x: [1.0, -2e-3]) // inf\n",
    ));
    flagged(check::ron("r", "Curves(x: [1.0, NaN])\n"));
    flagged(check::ron("r", "Curves(x: -inf)\n"));
}

#[test]
fn the_csv_export_reads_as_the_asf_does() {
    let asf = designs_text("sample-9811e.asf");
    let csv = tekscan_csv(&asf);
    assert!(
        csv.contains("ROWS,16\r\n") && csv.contains("Frame 2,0.01000,sec\r\n"),
        "{csv}"
    );
    let dir = tempdir();
    let mut metrics = Vec::new();
    for (name, text) in [("a.asf", &asf), ("a.csv", &csv)] {
        let file = dir.path().join(name);
        let out = dir.path().join(format!("out-{name}"));
        if let Err(e) = std::fs::write(&file, text) {
            panic!("{e}");
        }
        let o = common::cuff(&[
            "metrics",
            common::s(&file),
            "--json",
            "--no-pictures",
            "--out",
            common::s(&out),
        ]);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        metrics.push(String::from_utf8_lossy(&o.stdout).into_owned());
    }
    assert_eq!(metrics[0], metrics[1]);
}
