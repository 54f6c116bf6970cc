//! One browser tab's state in the studio: the design as last accepted, the solve under way,
//! the current view and the one before the last change. A change re-solves on a thread of its
//! own, at Fast first and then at the scene's fidelity; a result of a change that a newer one
//! replaced is dropped.

use cuff_strap::scene::scan::LoadedScan;
use cuff_strap::scene::{Resolution, SceneFile};
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// What the design every session starts from is read from.
pub(crate) struct Base {
    /// The scene file (named in errors; its folder holds the files the scene names).
    pub path: PathBuf,
    pub raw: SceneFile,
    pub scan: Option<LoadedScan>,
}

/// Where a session's solve is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stage {
    Fast,
    Full,
    Done,
    Failed,
}

impl Stage {
    pub(crate) fn word(self) -> &'static str {
        match self {
            Stage::Fast => "fast",
            Stage::Full => "full",
            Stage::Done => "done",
            Stage::Failed => "failed",
        }
    }
}

/// A tab's state.
pub(crate) struct Session {
    /// The design as last accepted by the validator.
    pub raw: SceneFile,
    /// Counts accepted changes; a solve whose generation is not the latest is dropped.
    pub generation: u64,
    /// Counts changes of `current` or `previous`, so a poll sends views only when new.
    pub version: u64,
    pub stage: Stage,
    pub started: Instant,
    pub failure: Option<String>,
    /// The latest view (JSON) and the fidelity it was solved at.
    pub current: Option<(Arc<String>, &'static str)>,
    /// The last complete view before the latest change.
    pub previous: Option<Arc<String>>,
    /// The complete view of the accepted design, once solved at the scene's fidelity.
    pub last_full: Option<Arc<String>>,
    pub last_seen: Instant,
}

impl Session {
    pub(crate) fn new(raw: SceneFile) -> Session {
        Session {
            raw,
            generation: 0,
            version: 0,
            stage: Stage::Done,
            started: Instant::now(),
            failure: None,
            current: None,
            previous: None,
            last_full: None,
            last_seen: Instant::now(),
        }
    }

    /// The progress as a line for the page.
    pub(crate) fn progress(&self) -> String {
        let t = self.started.elapsed().as_secs_f64();
        match self.stage {
            Stage::Fast => format!("solving a Fast preview… {t:.1} s"),
            Stage::Full => format!("Fast preview shown; solving at the scene's fidelity… {t:.1} s"),
            Stage::Done => "solved at the scene's fidelity".to_string(),
            Stage::Failed => self.failure.clone().unwrap_or_default(),
        }
    }

    /// Accept `raw` (already validated): the next generation, its solve starting at Fast.
    pub(crate) fn accept(&mut self, raw: SceneFile) -> u64 {
        self.raw = raw;
        self.generation += 1;
        if self.last_full.is_some() {
            self.previous = self.last_full.clone();
            self.version += 1;
        }
        self.stage = Stage::Fast;
        self.started = Instant::now();
        self.failure = None;
        self.generation
    }
}

/// Validate `raw` as `cuff run` would (its scan and gait cycle beside the scene file).
pub(crate) fn validate(base: &Base, raw: &SceneFile) -> Result<cuff_strap::scene::Scene, String> {
    let file = base.path.display().to_string();
    crate::common::scan::validate_read(raw, &file, &base.path, base.scan.as_ref()).map_err(|e| {
        match e {
            crate::Failure::Input(m) => m,
            crate::Failure::Output(e) => format!("{e:#}"),
        }
    })
}

/// Solve `raw` (its gait left out: the page shows the secured state, its load cases and spring
/// curves) and return its view as JSON.
fn solve_view(base: &Base, raw: &SceneFile) -> Result<String, String> {
    let mut scene = validate(base, raw)?;
    scene.gait = None;
    let sol = cuff_strap::solve::solve(&scene);
    let view = crate::run::summary::design_view(&scene, &sol);
    serde_json::to_string(&view).map_err(|e| format!("cannot serialise the view: {e}"))
}

/// `raw` for the Fast preview: Fast cells, and no load cases or spring curves.
fn fast_version(raw: &SceneFile) -> SceneFile {
    let mut fast = raw.clone();
    fast.fidelity = Resolution::Fast;
    fast.load_cases.clear();
    fast.spring_curves = None;
    fast
}

/// Store a solve's outcome if its generation is still the session's; `true` when stored.
fn store(
    session: &Mutex<Session>,
    generation: u64,
    result: Result<String, String>,
    fidelity: &'static str,
    next: Stage,
) -> bool {
    let Ok(mut s) = session.lock() else {
        return false;
    };
    if s.generation != generation {
        return false;
    }
    match result {
        Ok(json) => {
            let json = Arc::new(json);
            if next == Stage::Done {
                s.last_full = Some(json.clone());
            }
            s.current = Some((json, fidelity));
            s.stage = next;
        }
        Err(e) => {
            s.failure = Some(e);
            s.stage = Stage::Failed;
        }
    }
    s.version += 1;
    s.stage != Stage::Failed
}

/// Solve generation `generation` of `raw` off the request thread: Fast at once, then the
/// scene's own fidelity (unless that is Fast).
pub(crate) fn spawn_solve(
    base: Arc<Base>,
    session: Arc<Mutex<Session>>,
    generation: u64,
    raw: SceneFile,
) {
    std::thread::spawn(move || {
        let own_fast = raw.fidelity == Resolution::Fast;
        if !own_fast {
            let fast = solve_view(&base, &fast_version(&raw));
            if !store(&session, generation, fast, "Fast preview", Stage::Full) {
                return;
            }
        }
        let full = solve_view(&base, &raw);
        store(&session, generation, full, "scene fidelity", Stage::Done);
    });
}
