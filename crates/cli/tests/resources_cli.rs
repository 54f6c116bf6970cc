//! Resources bounded (issue 27 item 2): a request larger than a machine can give is refused
//! before any work — exit 2, the field named, the estimate and the limit in the message,
//! nothing written — and a scan within the limit runs within the memory the limit's estimate
//! states ([`SCAN_PEAK_BYTES_PER_TRIANGLE`]), and a scene of explicit cells within the memory
//! its cell count states ([`SOLVE_PEAK_BYTES_PER_CELL`]).
//!
//! Peak memory is the child's `VmHWM` (its resident high-water mark) in `/proc/PID/status`,
//! read every millisecond while it runs (a high-water mark: any read after the peak shows it).
//! Each child runs under `ulimit -v` (address space) of [`CHILD_MEMORY_KIB`], so a refusal
//! that came only after an allocation failed would show as an abort, not as exit 2.

mod common;

use cuff_geometry::mesh::{MAX_SCAN_TRIANGLES, SCAN_PEAK_BYTES_PER_TRIANGLE};
use cuff_strap::scene::{MAX_CELLS_TOTAL, SOLVE_PEAK_BYTES_PER_CELL};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Address space of each child (KiB, 4 GiB).
const CHILD_MEMORY_KIB: u64 = 4 * 1024 * 1024;
/// A refusal comes before the work: this fast (s) ...
const REFUSAL_S: f64 = 5.0;
/// ... and within this much resident memory (MB): the program itself, no input's data.
const REFUSAL_PEAK_MB: f64 = 64.0;
/// What `cuff run` holds besides the scan (MB): the program, the cuffs' solve, the outputs.
const RUN_FIXED_MB: f64 = 80.0;

struct Measured {
    code: Option<i32>,
    stderr: String,
    peak_mb: f64,
    seconds: f64,
}

/// The resident high-water mark of process `pid` (MB), if it is still running.
fn vm_hwm_mb(pid: u32) -> Option<f64> {
    let s = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0 / 1e6)
}

/// Run `cuff args` under the memory limit, sampling its peak resident memory.
fn run_measured(args: &[&str], dir: &Path) -> Measured {
    let err = dir.join("stderr.txt");
    let t0 = Instant::now();
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v {CHILD_MEMORY_KIB} 2>/dev/null; exec \"$0\" \"$@\""
        ))
        .arg(env!("CARGO_BIN_EXE_cuff"))
        .args(args)
        .env("RAYON_NUM_THREADS", "1")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(&err).expect("stderr file"))
        .spawn()
        .expect("cuff starts");
    let mut peak_mb: f64 = 0.0;
    let status = loop {
        if let Some(mb) = vm_hwm_mb(child.id()) {
            peak_mb = peak_mb.max(mb);
        }
        if let Some(s) = child.try_wait().expect("wait") {
            break s;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(300),
            "{args:?} still running"
        );
        std::thread::sleep(Duration::from_millis(1));
    };
    Measured {
        code: status.code(),
        stderr: std::fs::read_to_string(&err).unwrap_or_default(),
        peak_mb,
        seconds: t0.elapsed().as_secs_f64(),
    }
}

/// Assert a refusal: exit 2, every `needle` in the message, no `--out`, fast and small.
fn assert_refused(what: &str, m: &Measured, out: &Path, needles: &[&str]) {
    println!(
        "{what}: exit {:?} in {:.2} s, peak {:.1} MB: {}",
        m.code,
        m.seconds,
        m.peak_mb,
        m.stderr.trim()
    );
    assert_eq!(m.code, Some(2), "{what}: {}", m.stderr);
    for n in needles {
        assert!(m.stderr.contains(n), "{what}: `{n}` not in: {}", m.stderr);
    }
    assert!(!out.exists(), "{what}: wrote {}", out.display());
    assert!(m.seconds < REFUSAL_S, "{what}: took {:.2} s", m.seconds);
    assert!(
        m.peak_mb < REFUSAL_PEAK_MB,
        "{what}: peak {:.1} MB before refusing",
        m.peak_mb
    );
}

/// A scene on the mesh `file` (mm, a shank along z from 0 to 300 mm), one cuff, `fidelity`.
fn scan_scene(file: &str, fidelity: &str) -> String {
    format!(
        r#"Scene(
    name: "scan",
    limb: Scan(
        file: "{file}",
        units: Mm,
        anterior: (1.0, 0.0, 0.0),
        axis: Landmarks(distal_mm: (0.0, 0.0, 0.0), proximal_mm: (0.0, 0.0, 300.0)),
        crop_mm: (10.0, 290.0),
    ),
    cuffs: [
        Cuff(name: "c0", axial_mm: 150.0, width_mm: 40.0, shell_radius_mm: 60.0,
             wrap_angle_deg: 120.0, facing_angle_deg: 180.0,
             foam: [(material: "EVA", thickness_mm: 5.0)]),
    ],
    straps: [Strap(cuff: "c0", width_mm: 40.0, tension_n: 39.2)],
    fidelity: {fidelity},
)
"#
    )
}

/// A sparse file of `len` bytes (zeros) whose first bytes are `head`.
fn sparse(path: &Path, head: &[u8], len: u64) {
    use std::io::Write;
    let mut f = std::fs::File::create(path).expect("create");
    f.write_all(head).expect("write");
    f.set_len(len).expect("set_len");
}

/// A binary STL header: 80 bytes, then the count.
fn stl_header(count: u32) -> Vec<u8> {
    let mut h = vec![0u8; 80];
    h.extend_from_slice(&count.to_le_bytes());
    h
}

#[test]
fn a_ten_million_triangle_scan_is_refused_before_it_is_read() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let n: u32 = 10_000_000;
    sparse(&d.join("huge.stl"), &stl_header(n), 84 + 50 * u64::from(n));
    std::fs::write(d.join("scene.ron"), scan_scene("huge.stl", "Fast")).expect("scene");
    let out = d.join("out");
    let scene = d.join("scene.ron");
    let m = run_measured(&["run", common::s(&scene), "--out", common::s(&out)], d);
    let limit = MAX_SCAN_TRIANGLES.to_string();
    assert_refused(
        "a 10⁷-triangle binary STL",
        &m,
        &out,
        &["limb.file", "10000000 triangles", &limit, "MB"],
    );
    // a text mesh past the file-size cap (1.5 GB) is refused by its size, unread
    sparse(&d.join("huge.obj"), b"v 0 0 0\n", 1_500_000_000);
    std::fs::write(d.join("obj.ron"), scan_scene("huge.obj", "Fast")).expect("scene");
    let scene = d.join("obj.ron");
    let m = run_measured(&["run", common::s(&scene), "--out", common::s(&out)], d);
    assert_refused(
        "a 1.5 GB OBJ",
        &m,
        &out,
        &["limb.file", "1500 MB", "1073 MB"],
    );
}

#[test]
fn a_million_limbs_and_a_hundred_million_cells_are_refused_up_front() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    common::copy_gait_cycle(d);
    let design = std::fs::read_to_string(common::designs("h3-shank.ron")).expect("design");
    std::fs::write(d.join("h3-shank.ron"), &design).expect("write");
    let pop = std::fs::read_to_string(common::designs("shank-population.ron")).expect("pop");
    std::fs::write(
        d.join("pop.ron"),
        pop.replace("limbs: 100,", "limbs: 1000000,"),
    )
    .expect("write");
    let out = d.join("out");
    let (scene, popf) = (d.join("h3-shank.ron"), d.join("pop.ron"));
    let m = run_measured(
        &[
            "population",
            common::s(&scene),
            common::s(&popf),
            "--out",
            common::s(&out),
        ],
        d,
    );
    assert_refused(
        "10⁶ limbs",
        &m,
        &out,
        &["limbs", "1000000", "100000", "h on one core"],
    );
    // 10⁴ × 10⁴ cells on each cuff
    let cells = design.replace(
        "fidelity: Balanced",
        "fidelity: Cells(arc: 10000, axial: 10000)",
    );
    assert_ne!(cells, design);
    std::fs::write(d.join("cells.ron"), cells).expect("write");
    let scene = d.join("cells.ron");
    let m = run_measured(&["run", common::s(&scene), "--out", common::s(&out)], d);
    let cap = MAX_CELLS_TOTAL.to_string();
    assert_refused(
        "10⁸ cells",
        &m,
        &out,
        &["fidelity", "200000000", &cap, "MB"],
    );
}

/// A closed tapered shank mesh (mm) of about `2 · columns · rows` triangles as a binary STL.
fn shank_stl(columns: usize, rows: usize) -> (Vec<u8>, usize) {
    use cuff_geometry::limb::tessellate::closed_mesh;
    use cuff_geometry::limb::{LimbSurface, Station};
    let st = |z: f64, r: f64| Station {
        z_m: z,
        a_m: r,
        b_m: r,
    };
    let limb = LimbSurface::new(0.3, vec![st(0.0, 0.040), st(0.3, 0.050)]).expect("limb");
    let zs: Vec<f64> = (0..=rows)
        .map(|j| -0.01 + 0.32 * j as f64 / rows as f64)
        .collect();
    let mesh = closed_mesh(&limb, columns, &zs);
    let n = mesh.triangles.len();
    let mut b = stl_header(u32::try_from(n).expect("count"));
    for t in &mesh.triangles {
        b.extend_from_slice(&[0u8; 12]);
        for &i in t {
            let v = mesh.vertices[i as usize] * 1e3;
            for c in [v.x, v.y, v.z] {
                b.extend_from_slice(&(c as f32).to_le_bytes());
            }
        }
        b.extend_from_slice(&[0, 0]);
    }
    (b, n)
}

#[test]
fn a_scan_runs_within_the_memory_its_triangle_count_states() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let mut rows = Vec::new();
    for (columns, z_rows) in [(200, 100), (1000, 500)] {
        let (stl, n) = shank_stl(columns, z_rows);
        let file = format!("shank-{n}.stl");
        std::fs::write(d.join(&file), stl).expect("stl");
        let scene = d.join(format!("scene-{n}.ron"));
        std::fs::write(&scene, scan_scene(&file, "Fast")).expect("scene");
        let out = d.join(format!("out-{n}"));
        let m = run_measured(&["run", common::s(&scene), "--out", common::s(&out)], d);
        assert!(matches!(m.code, Some(0 | 1)), "{n} triangles: {}", m.stderr);
        let bound_mb = RUN_FIXED_MB + (n as u64 * SCAN_PEAK_BYTES_PER_TRIANGLE) as f64 / 1e6;
        println!(
            "scan of {n} triangles: exit {:?} in {:.2} s, peak {:.1} MB (bound {bound_mb:.0} MB)",
            m.code, m.seconds, m.peak_mb
        );
        rows.push((n, m.peak_mb, bound_mb));
    }
    for (n, peak, bound) in &rows {
        assert!(
            peak <= bound,
            "{n} triangles: peak {peak:.1} MB over {bound:.0} MB"
        );
    }
    // the per-triangle slope measured between the two sizes is within the stated figure
    let (a, b) = (rows[0], rows[1]);
    let slope = (b.1 - a.1) * 1e6 / (b.0 - a.0) as f64;
    println!("measured: {slope:.0} bytes per triangle (stated {SCAN_PEAK_BYTES_PER_TRIANGLE})");
    assert!(
        slope <= SCAN_PEAK_BYTES_PER_TRIANGLE as f64,
        "{slope:.0} bytes per triangle"
    );
}

/// A one-cuff scene on a round limb with `arc × axial` explicit cells.
fn cells_scene(arc: usize, axial: usize) -> String {
    format!(
        r#"Scene(
    name: "cells",
    limb: Limb(length_mm: 400.0, sections: [(axial_mm: 0.0, radius_mm: 50.0), (axial_mm: 400.0, radius_mm: 50.0)]),
    cuffs: [
        Cuff(name: "c0", axial_mm: 200.0, width_mm: 40.0, shell_radius_mm: 60.0,
             wrap_angle_deg: 120.0, facing_angle_deg: 180.0,
             foam: [(material: "EVA", thickness_mm: 5.0)]),
    ],
    straps: [Strap(cuff: "c0", width_mm: 40.0, tension_n: 39.2)],
    fidelity: Cells(arc: {arc}, axial: {axial}),
)
"#
    )
}

#[test]
fn a_scene_of_explicit_cells_runs_within_the_memory_its_cell_count_states() {
    let dir = tempfile::tempdir().expect("tempdir");
    let d = dir.path();
    let mut rows = Vec::new();
    for (arc, axial) in [(200, 250), (400, 500)] {
        let n = arc * axial;
        let scene = d.join(format!("cells-{n}.ron"));
        std::fs::write(&scene, cells_scene(arc, axial)).expect("scene");
        let out = d.join(format!("out-{n}"));
        let m = run_measured(
            &[
                "run",
                common::s(&scene),
                "--no-pictures",
                "--out",
                common::s(&out),
            ],
            d,
        );
        assert!(matches!(m.code, Some(0 | 1)), "{n} cells: {}", m.stderr);
        let bound_mb = RUN_FIXED_MB + (n as u64 * SOLVE_PEAK_BYTES_PER_CELL) as f64 / 1e6;
        println!(
            "{n} cells: exit {:?} in {:.2} s, peak {:.1} MB (bound {bound_mb:.0} MB)",
            m.code, m.seconds, m.peak_mb
        );
        assert!(m.peak_mb <= bound_mb, "{n} cells: peak {:.1} MB", m.peak_mb);
        rows.push((n, m.peak_mb));
    }
    let slope = (rows[1].1 - rows[0].1) * 1e6 / (rows[1].0 - rows[0].0) as f64;
    println!("measured: {slope:.0} bytes per cell (stated {SOLVE_PEAK_BYTES_PER_CELL})");
    assert!(
        slope > 0.0 && slope <= SOLVE_PEAK_BYTES_PER_CELL as f64,
        "{slope:.0} bytes per cell"
    );
}
