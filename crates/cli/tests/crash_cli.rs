//! Crash safety (issue 27 item 3): `cuff run`, `cuff sweep` and `cuff population --shard`
//! killed by SIGKILL (`Child::kill`) at fixed-seed random moments, into a folder that holds a
//! previous run's complete outputs, leave either those outputs or an incomplete folder that no
//! later command trusts — never a half-written file:
//!
//! - every file in the folder reads completely: JSON parses, a CSV's rows all have the header's
//!   columns and end in a newline, a PNG ends in its `IEND` chunk, a binary STL's length matches
//!   its count, no NaN or infinity (`common/check.rs`); hidden `.NAME.PID.tmp` files (what a
//!   killed write leaves) are allowed, since nothing reads them;
//! - `run`, `population`: `summary.json`, written last, is either absent or the previous run's
//!   with every other file the previous run's byte for byte, or the new run's with every other
//!   file the new run's (the old summary is removed before the first new file lands);
//! - `sweep`: the CSV is the previous run's or the new run's, byte for byte;
//! - `population --shard`: `cuff merge` of the killed shard with its complete sibling either
//!   gives the unsharded run's table and summary byte for byte, or is refused (exit 2, nothing
//!   written).
//!
//! Half of the kills fall anywhere in the run (uniform over 1.2 × its unkilled time); half land
//! in its writing phase (a random 0–40 ms after the folder first changes), where a non-atomic
//! write would be caught.

mod common;

#[path = "common/check.rs"]
mod check;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant, SystemTime};

/// Kills per command.
const KILLS: usize = 10;
/// The campaign's seed.
const SEED: u64 = 27;

/// SplitMix64 (as `common/mutate.rs`): the kill delays.
struct Rng(u64);

impl Rng {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn tempdir() -> tempfile::TempDir {
    tempfile::tempdir().expect("a temporary folder")
}

fn spawn(args: &[String]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_cuff"))
        .args(args)
        .env("RAYON_NUM_THREADS", "1")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("cuff starts")
}

/// Run to the end; the wall time (s).
fn run_to_end(args: &[String]) -> f64 {
    let t0 = Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_cuff"))
        .args(args)
        .env("RAYON_NUM_THREADS", "1")
        .output()
        .expect("cuff runs");
    assert!(
        matches!(o.status.code(), Some(0 | 1)),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    t0.elapsed().as_secs_f64()
}

/// Names and modification times of the files in `dir` (nothing when it is missing).
fn snapshot(dir: &Path) -> Vec<(String, Option<SystemTime>)> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(Result::ok)
                .map(|e| {
                    let t = e.metadata().ok().and_then(|m| m.modified().ok());
                    (e.file_name().to_string_lossy().into_owned(), t)
                })
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// Kill `child` after `delay`, or (when `after_change`) a `delay` after `watch` first changes.
/// Whether the child had already ended by itself.
fn kill_at(mut child: Child, watch: &Path, delay: Duration, after_change: bool) -> bool {
    let t0 = Instant::now();
    if after_change {
        let before = snapshot(watch);
        while snapshot(watch) == before {
            if child.try_wait().ok().flatten().is_some() || t0.elapsed() > Duration::from_secs(60) {
                return true;
            }
            std::thread::sleep(Duration::from_micros(300));
        }
    }
    std::thread::sleep(delay);
    let ended = child.try_wait().ok().flatten().is_some();
    let _ = child.kill();
    let _ = child.wait();
    ended
}

fn is_temporary(name: &str) -> bool {
    name.starts_with('.') && name.contains(".tmp")
}

/// What is wrong with one output file as a reader would see it (empty: complete and clean).
fn incomplete(path: &Path) -> Vec<String> {
    let name = path
        .file_name()
        .map_or(String::new(), |n| n.to_string_lossy().into_owned());
    let bytes = std::fs::read(path).unwrap_or_default();
    let text = String::from_utf8_lossy(&bytes);
    let ext = path
        .extension()
        .map_or(String::new(), |e| e.to_string_lossy().into_owned());
    match ext.as_str() {
        "json" => match serde_json::from_str::<serde_json::Value>(&text) {
            Ok(_) => check::json(&name, &text),
            Err(e) => vec![format!("{name} does not parse: {e}")],
        },
        "csv" => {
            let mut p = check::csv(&name, &text);
            let width = text.lines().next().map_or(0, |h| h.split(',').count());
            if !text.ends_with('\n') {
                p.push(format!("{name} does not end in a newline (cut short?)"));
            }
            if let Some((i, _)) = text
                .lines()
                .enumerate()
                .find(|(_, l)| l.split(',').count() != width)
            {
                p.push(format!("{name} line {}: not {width} columns", i + 1));
            }
            p
        }
        "png" => {
            let iend = [0, 0, 0, 0, b'I', b'E', b'N', b'D', 0xAE, 0x42, 0x60, 0x82];
            if bytes.starts_with(b"\x89PNG\r\n\x1a\n") && bytes.ends_with(&iend) {
                vec![]
            } else {
                vec![format!("{name} is not a whole PNG ({} bytes)", bytes.len())]
            }
        }
        "stl" => {
            let n = bytes
                .get(80..84)
                .map_or(0, |c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]) as usize);
            if bytes.len() == 84 + 50 * n && n > 0 {
                vec![]
            } else {
                vec![format!("{name}: {} bytes for {n} triangles", bytes.len())]
            }
        }
        "asf" => check::tekscan(&name, &text),
        "ron" => check::ron(&name, &text),
        _ => vec![],
    }
}

/// Every file of `dir` (recursively), relative to it, without the temporary ones.
fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = e.path();
            let name = e.file_name().to_string_lossy().into_owned();
            if p.is_dir() {
                stack.push(p);
            } else if !is_temporary(&name) {
                out.push(p.strip_prefix(dir).map(Path::to_path_buf).unwrap_or(p));
            }
        }
    }
    out.sort();
    out
}

/// `summary.json` without the keys that hold a wall time.
fn summary_without_times(path: &Path) -> Option<serde_json::Value> {
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()?;
    strip_times(&mut v);
    Some(v)
}

fn strip_times(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Object(m) => {
            m.retain(|k, _| !(k.ends_with("seconds") || k.ends_with("_s_per_limb")));
            m.values_mut().for_each(strip_times);
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(strip_times),
        _ => {}
    }
}

/// Whether `dir` is exactly the complete folder `reference`: its summary (times aside) and
/// every other file byte for byte (pictures too).
fn same_folder(dir: &Path, reference: &Path) -> Result<(), String> {
    let (a, b) = (files(dir), files(reference));
    if a != b {
        return Err(format!("files {a:?}, the complete run has {b:?}"));
    }
    for f in &a {
        let same = if f.as_os_str() == "summary.json" {
            summary_without_times(&dir.join(f)) == summary_without_times(&reference.join(f))
        } else {
            std::fs::read(dir.join(f)).ok() == std::fs::read(reference.join(f)).ok()
        };
        if !same {
            return Err(format!("{} differs from the complete run's", f.display()));
        }
    }
    Ok(())
}

fn copy_folder(from: &Path, to: &Path) {
    let _ = std::fs::remove_dir_all(to);
    for f in files(from) {
        let dest = to.join(&f);
        std::fs::create_dir_all(dest.parent().expect("a parent")).expect("mkdir");
        std::fs::copy(from.join(&f), dest).expect("copy");
    }
}

/// How the kills of one command landed.
#[derive(Default, Debug)]
struct Tally {
    /// The folder left as the previous run's.
    previous: usize,
    /// The folder left incomplete, without a summary (or a sweep CSV) to trust.
    untrusted: usize,
    /// The new run finished before the kill.
    finished: usize,
}

/// One killed `run` or `population` into a folder holding `previous`: every file complete,
/// and the folder the previous run's, the new run's, or without a summary.
fn judge_folder(dir: &Path, previous: &Path, new: &Path, tally: &mut Tally) -> Vec<String> {
    let mut p: Vec<String> = files(dir)
        .iter()
        .flat_map(|f| incomplete(&dir.join(f)))
        .collect();
    if dir.join("summary.json").exists() {
        match (same_folder(dir, previous), same_folder(dir, new)) {
            (Ok(()), _) => tally.previous += 1,
            (_, Ok(())) => tally.finished += 1,
            (Err(a), Err(b)) => p.push(format!(
                "a summary.json over a mixed folder: not the previous run ({a}), nor the new ({b})"
            )),
        }
    } else {
        tally.untrusted += 1;
    }
    p
}

/// The delay of kill `k` (s), and whether it counts from the folder's first change.
fn delay(rng: &mut Rng, k: usize, whole_s: f64) -> (Duration, bool) {
    if k % 2 == 0 {
        (
            Duration::from_secs_f64(1.2 * whole_s * rng.next_f64()),
            false,
        )
    } else {
        (Duration::from_secs_f64(0.040 * rng.next_f64()), true)
    }
}

/// A shipped scene at `fidelity: Fast`, one gait cycle, its strap tension `tension_n`.
fn scene(tension_n: &str) -> String {
    let t = std::fs::read_to_string(common::designs("h3-shank.ron")).expect("h3-shank.ron");
    t.replace("fidelity: Balanced", "fidelity: Fast")
        .replace("cycles: 10,", "cycles: 1,")
        .replace("tension_n: 39.2", &format!("tension_n: {tension_n}"))
}

#[test]
fn a_killed_run_leaves_the_previous_outputs_or_an_untrusted_folder() {
    let root = tempdir();
    let r = root.path();
    common::copy_gait_cycle(r);
    std::fs::write(r.join("a.ron"), scene("39.2")).expect("write");
    std::fs::write(r.join("b.ron"), scene("45.0")).expect("write");
    let run = |scene: &str, out: &Path| -> Vec<String> {
        [
            "run",
            common::s(&r.join(scene)),
            "--stl",
            "--out",
            common::s(out),
        ]
        .map(str::to_owned)
        .to_vec()
    };
    let (ref_a, ref_b) = (r.join("ref-a"), r.join("ref-b"));
    run_to_end(&(&run("a.ron", &ref_a)));
    let whole_s = run_to_end(&(&run("b.ron", &ref_b)));
    assert!(files(&ref_a)
        .iter()
        .any(|f| f.extension().is_some_and(|e| e == "stl")));
    let (mut rng, mut tally, mut problems) = (Rng(SEED), Tally::default(), Vec::new());
    for k in 0..KILLS {
        let dir = r.join(format!("killed-{k}"));
        copy_folder(&ref_a, &dir);
        let (d, after_change) = delay(&mut rng, k, whole_s);
        kill_at(spawn(&(&run("b.ron", &dir))), &dir, d, after_change);
        for q in judge_folder(&dir, &ref_a, &ref_b, &mut tally) {
            problems.push(format!(
                "kill {k} ({d:?}, after change {after_change}): {q}"
            ));
        }
    }
    println!("run ({whole_s:.2} s unkilled), {KILLS} kills: {tally:?}");
    assert!(problems.is_empty(), "{problems:#?}");
    assert!(
        tally.untrusted > 0,
        "no kill landed while writing: {tally:?}"
    );
}

#[test]
fn a_killed_sweep_leaves_the_previous_csv_or_the_new_one() {
    let root = tempdir();
    let r = root.path();
    common::copy_gait_cycle(r);
    std::fs::write(r.join("h3-shank.ron"), scene("39.2")).expect("write");
    let space = std::fs::read_to_string(common::designs("h3-shank-space.ron")).expect("space");
    std::fs::write(r.join("space.ron"), space).expect("write");
    let sweep = |seed: &str, out: &Path| -> Vec<String> {
        let s = common::s(&r.join("space.ron")).to_owned();
        let o = common::s(out).to_owned();
        [
            s.as_str(),
            "--lhs",
            "6",
            "--seed",
            seed,
            "--threads",
            "1",
            "--out",
            o.as_str(),
        ]
        .iter()
        .fold(vec!["sweep".to_owned()], |mut v, a| {
            v.push((*a).to_owned());
            v
        })
    };
    let (ref_a, ref_b) = (r.join("a.csv"), r.join("b.csv"));
    run_to_end(&(&sweep("1", &ref_a)));
    let whole_s = run_to_end(&(&sweep("2", &ref_b)));
    let (a, b) = (
        std::fs::read(&ref_a).expect("a"),
        std::fs::read(&ref_b).expect("b"),
    );
    assert_ne!(
        a, b,
        "the two sweeps must differ for the test to see which one is left"
    );
    let (mut rng, mut problems) = (Rng(SEED + 1), Vec::new());
    let mut left = [0usize; 2];
    for k in 0..KILLS {
        let dir = r.join(format!("killed-{k}"));
        std::fs::create_dir_all(&dir).expect("mkdir");
        let out = dir.join("sweep.csv");
        std::fs::write(&out, &a).expect("write");
        let (d, after_change) = delay(&mut rng, k, whole_s);
        kill_at(spawn(&(&sweep("2", &out))), &dir, d, after_change);
        let now = std::fs::read(&out).unwrap_or_default();
        if now == a {
            left[0] += 1;
        } else if now == b {
            left[1] += 1;
        } else {
            problems.push(format!(
                "kill {k} ({d:?}): sweep.csv is neither run's ({} bytes)",
                now.len()
            ));
        }
        for f in files(&dir) {
            if f.as_os_str() != "sweep.csv" {
                problems.push(format!("kill {k}: an extra file {}", f.display()));
            }
        }
    }
    println!(
        "sweep ({whole_s:.2} s unkilled), {KILLS} kills: previous {}, new {}",
        left[0], left[1]
    );
    assert!(problems.is_empty(), "{problems:#?}");
}

#[test]
fn a_killed_population_shard_merges_completely_or_is_refused() {
    let root = tempdir();
    let r = root.path();
    common::copy_gait_cycle(r);
    std::fs::write(r.join("h3-shank.ron"), scene("39.2")).expect("write");
    let pop = std::fs::read_to_string(common::designs("shank-population.ron")).expect("pop");
    let pop = pop
        .replace("limbs: 100,", "limbs: 6,")
        .replace("robust_limbs: 64,", "robust_limbs: 6,");
    std::fs::write(r.join("pop.ron"), &pop).expect("write");
    // the previous outputs of shard 2: another population's (seed 2) at the same path
    std::fs::write(r.join("pop-seed2.ron"), pop.replace("seed: 1,", "seed: 2,")).expect("write");
    let population = |file: &str, shard: Option<&str>, out: &Path| -> Vec<String> {
        let mut v: Vec<String> = [
            "population",
            common::s(&r.join("h3-shank.ron")),
            common::s(&r.join(file)),
        ]
        .map(str::to_owned)
        .to_vec();
        if let Some(s) = shard {
            v.extend(["--shard".to_owned(), s.to_owned()]);
        }
        v.extend(
            [
                "--threads",
                "1",
                "--fidelity",
                "Fast",
                "--out",
                common::s(out),
            ]
            .map(str::to_owned),
        );
        v
    };
    let (whole, s1, s2_prev, s2_new) = (
        r.join("whole"),
        r.join("s1"),
        r.join("s2-prev"),
        r.join("s2-new"),
    );
    run_to_end(&(&population("pop.ron", None, &whole)));
    run_to_end(&(&population("pop.ron", Some("1/2"), &s1)));
    run_to_end(&(&population("pop-seed2.ron", Some("2/2"), &s2_prev)));
    let whole_s = run_to_end(&(&population("pop.ron", Some("2/2"), &s2_new)));
    let (mut rng, mut tally, mut problems) = (Rng(SEED + 2), Tally::default(), Vec::new());
    let (mut merged, mut refused) = (0, 0);
    for k in 0..KILLS {
        let dir = r.join(format!("killed-{k}"));
        copy_folder(&s2_prev, &dir);
        let (d, after_change) = delay(&mut rng, k, whole_s);
        kill_at(
            spawn(&(&population("pop.ron", Some("2/2"), &dir))),
            &dir,
            d,
            after_change,
        );
        for q in judge_folder(&dir, &s2_prev, &s2_new, &mut tally) {
            problems.push(format!("kill {k} ({d:?}): {q}"));
        }
        let out = r.join(format!("merged-{k}"));
        let o = common::cuff(&[
            "merge",
            common::s(&s1),
            common::s(&dir),
            "--out",
            common::s(&out),
        ]);
        match o.status.code() {
            Some(0) => {
                merged += 1;
                for f in ["limbs.csv", "summary.json"] {
                    let same = if f == "summary.json" {
                        summary_without_times(&out.join(f)) == summary_without_times(&whole.join(f))
                    } else {
                        std::fs::read(out.join(f)).ok() == std::fs::read(whole.join(f)).ok()
                    };
                    if !same {
                        problems.push(format!(
                            "kill {k}: the merged {f} is not the unsharded run's"
                        ));
                    }
                }
            }
            Some(2) if !out.exists() => refused += 1,
            c => problems.push(format!(
                "kill {k}: merge exit {c:?} (wrote {}): {}",
                out.exists(),
                String::from_utf8_lossy(&o.stderr)
            )),
        }
    }
    println!("population shard ({whole_s:.2} s unkilled), {KILLS} kills: {tally:?}; merge accepted {merged}, refused {refused}");
    assert!(problems.is_empty(), "{problems:#?}");
    assert_eq!(
        merged, tally.finished,
        "a merge must accept exactly the finished shards"
    );
}
