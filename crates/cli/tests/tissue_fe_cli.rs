//! The soft-tissue rung checked where users meet it: the plane-strain FE case of tissue over an
//! eccentric bone as a shipped scene through the `cuff` binary (`designs/fe-tissue-section.ron`),
//! its 3-D → plane-strain limit as the cuff widens, a conforming rigid shell, and maps without
//! stripes on the shipped tissue scenes.

mod common;
use common::{cuff, designs, json, s};
use std::path::Path;

/// The FE reference (`crates/verify/reference/fe_tissue.json`, case G1).
const FE_JSON: &str = include_str!("../../verify/reference/fe_tissue.json");

/// The FE's answers: travel \[mm\], peak \[kPa\], contact half-angle \[deg\].
fn fe() -> (f64, f64, f64) {
    let v: serde_json::Value = serde_json::from_str(FE_JSON).expect("the reference parses");
    let r = &v["result"];
    let f = |k: &str| r[k].as_f64().expect("a number");
    (
        f("travel_u_mm"),
        f("p_max_kpa"),
        f("contact_half_angle_deg"),
    )
}

/// One cell of a pressure CSV.
#[derive(Debug, Clone, Copy)]
struct Cell {
    arc_mm: f64,
    axial_mm: f64,
    x_mm: f64,
    y_mm: f64,
    nx: f64,
    ny: f64,
    p_kpa: f64,
}

fn cells(path: &Path) -> Vec<Cell> {
    let text = std::fs::read_to_string(path).expect("the pressure CSV");
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).expect(name);
    let (a, z, x, y, nx, ny, p) = (
        col("arc_mm"),
        col("axial_mm"),
        col("x_mm"),
        col("y_mm"),
        col("nx"),
        col("ny"),
        col("pressure_kpa"),
    );
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let v = |i: usize| f[i].parse::<f64>().expect("a number");
            Cell {
                arc_mm: v(a),
                axial_mm: v(z),
                x_mm: v(x),
                y_mm: v(y),
                nx: v(nx),
                ny: v(ny),
                p_kpa: v(p),
            }
        })
        .collect()
}

/// The row nearest the cuff's mid-plane, in order round the arc.
fn mid_row(all: &[Cell]) -> Vec<Cell> {
    let z0 = all
        .iter()
        .map(|c| c.axial_mm)
        .min_by(|a, b| a.abs().total_cmp(&b.abs()))
        .expect("cells");
    let mut row: Vec<Cell> = all.iter().copied().filter(|c| c.axial_mm == z0).collect();
    row.sort_by(|a, b| a.arc_mm.total_cmp(&b.arc_mm));
    row
}

/// The traction per undeformed skin length \[kPa\] of each mid-row cell (the FE's convention):
/// the cell's force per unit length over the skin arc it faces. The skin is the circle of
/// radius `r_mm` about the limb's centre `(cx, cy)` at its secured pose; a cell faces the skin
/// point its normal's ray meets.
fn skin_tractions(row: &[Cell], (cx, cy, r_mm): (f64, f64, f64)) -> Vec<f64> {
    let faced: Vec<f64> = row
        .iter()
        .map(|c| {
            let (dx, dy) = (c.x_mm - cx, c.y_mm - cy);
            // |d + t n| = r, the root nearest the cell
            let b = dx * c.nx + dy * c.ny;
            let disc = (b * b - (dx * dx + dy * dy - r_mm * r_mm)).max(0.0).sqrt();
            let t = [-b - disc, -b + disc]
                .into_iter()
                .min_by(|u, v| u.abs().total_cmp(&v.abs()))
                .expect("two roots");
            (dy + t * c.ny).atan2(dx + t * c.nx)
        })
        .collect();
    let n = row.len();
    (0..n)
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(1), (i + 1).min(n - 1));
            let skin = (faced[hi] - faced[lo]).abs() * r_mm / (hi - lo) as f64;
            let cuff = (row[hi].arc_mm - row[lo].arc_mm) / (hi - lo) as f64;
            row[i].p_kpa * cuff / skin
        })
        .collect()
}

/// Travel \[mm\], mid-plane peak traction \[kPa\], contact half-angle at the cuff's centre
/// \[deg\] (midway between the last loaded and the first empty cell), strap net pull \[N\].
fn fe_answers(out: &Path, cuff_radius_mm: f64) -> (f64, f64, f64, f64) {
    let sum = json(&out.join("summary.json"));
    assert_eq!(sum["converged"], true, "{}", sum["status"]);
    let v = |k: &str, i: usize| sum[k][i].as_f64().expect("a number");
    let travel = -v("limb_displacement_mm", 0);
    let centre = (
        v("first_contact_offset_mm", 0) + v("limb_displacement_mm", 0),
        v("first_contact_offset_mm", 1) + v("limb_displacement_mm", 1),
        50.0,
    );
    let row = mid_row(&cells(&out.join("pressure_cuff.csv")));
    let peak = skin_tractions(&row, centre).into_iter().fold(0.0, f64::max);
    let last = row
        .iter()
        .filter(|c| c.arc_mm >= 0.0 && c.p_kpa > 0.0)
        .map(|c| c.arc_mm)
        .fold(0.0, f64::max);
    let next = row
        .iter()
        .map(|c| c.arc_mm)
        .filter(|&a| a > last)
        .fold(f64::INFINITY, f64::min);
    let half = (0.5 * (last + next) / cuff_radius_mm).to_degrees();
    let pull = sum["straps"][0]["net_force_n"][0]
        .as_f64()
        .map(f64::abs)
        .unwrap_or(f64::NAN);
    (travel, peak, half, pull)
}

/// The FE's cuff radius and the rung's arc node spacing at Balanced \[mm\].
const CUFF_RADIUS_MM: f64 = 56.0;
const NODE_SPACING_MM: f64 = 2.5;

#[test]
fn the_fe_case_through_cuff_run_and_its_plane_strain_limit() {
    let (fe_u, fe_p, fe_psi) = fe();
    let text = std::fs::read_to_string(designs("fe-tissue-section.ron")).expect("the design");
    let dir = tempfile::tempdir().expect("tempdir");
    let mut errors = Vec::new();
    for width in [200.0, 600.0, 900.0] {
        // the shipped scene at 900 mm; narrower cuffs pull F' × width with the same strap
        let scene = dir.path().join(format!("fe-{width}.ron"));
        let tension = 135.38 * width / 900.0;
        let t = text
            .replace("width_mm: 900.0", &format!("width_mm: {width:.1}"))
            .replace("tension_n: 135.38", &format!("tension_n: {tension:.4}"));
        std::fs::write(&scene, t).expect("write");
        let out = dir.path().join(format!("out-{width}"));
        let o = cuff(&["run", s(&scene), "--out", s(&out)]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let (u, p, psi, pull) = fe_answers(&out, CUFF_RADIUS_MM);
        eprintln!(
            "width {width} mm: travel {u:.3} mm ({:+.1} %), mid-plane peak {p:.3} kPa ({:+.1} %), half-angle {psi:.2}° ({:+.2}°), pull {pull:.2} N",
            100.0 * (u / fe_u - 1.0),
            100.0 * (p / fe_p - 1.0),
            psi - fe_psi
        );
        // the pull is F' × width: the load the FE's travel is for
        assert!((pull / (0.3 * width) - 1.0).abs() < 5e-3, "{pull}");
        errors.push(((u / fe_u - 1.0).abs(), (p / fe_p - 1.0).abs(), psi));
    }
    // measured: travel −10.3 / −3.3 / −2.1 %, peak −9.4 / −2.1 / −1.0 %: the ends of a finite
    // cuff let the near-incompressible tissue flow out along the axis
    assert!(
        errors[0].0 > errors[1].0 && errors[1].0 > errors[2].0,
        "the travel approaches plane strain as the cuff widens: {errors:?}"
    );
    let (du, dp, psi) = errors[2];
    assert!(du < 0.03, "900 mm: travel {du:e} from the FE");
    assert!(dp < 0.03, "900 mm: mid-plane peak {dp:e} from the FE");
    // the contact's edge is resolved to the rung's node spacing (2.5 mm = 2.6° at R_c)
    let node_deg = (NODE_SPACING_MM / CUFF_RADIUS_MM).to_degrees();
    assert!(
        (psi - fe_psi).abs() < node_deg,
        "half-angle {psi} against {fe_psi}"
    );
}

#[test]
fn a_conforming_rigid_shell_converges_and_sinks_into_the_tissue() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("out");
    let o = cuff(&[
        "run",
        s(&designs("fe-tissue-conforming.ron")),
        "--out",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let sum = json(&out.join("summary.json"));
    assert_eq!(sum["converged"], true, "{}", sum["status"]);
    let travel = -sum["limb_displacement_mm"][0].as_f64().expect("x");
    // the whole shell touches at once; the tissue lets the limb sink ~2.8 mm (measured 2.81)
    assert!((2.5..3.1).contains(&travel), "travel {travel} mm");
    // the cuff's force balances the strap's pull
    let force = sum["cuffs"][0]["contact_force_n"].as_f64().expect("force");
    let pull = sum["straps"][0]["net_force_n"][0]
        .as_f64()
        .expect("pull")
        .abs();
    assert!((force / pull - 1.0).abs() < 1e-3, "{force} {pull}");
    assert!((pull - 180.0).abs() < 2.0, "{pull}");
}
