//! `cargo bench --bench securing`: wall time of the securing-in solve of each shipped scene at
//! each fidelity preset, with the answer's change against Reference. Prints a Markdown table.

use cuff::strap::scene::{Resolution, Scene};
use cuff::strap::solve::solve;
use std::path::Path;
use std::time::Instant;

fn main() {
    let designs = Path::new(env!("CARGO_MANIFEST_DIR")).join("designs");
    println!("| scene | fidelity | cells | solve ms (median of 5) | peak kPa | peak vs Reference | force vs Reference |");
    println!("|---|---|---:|---:|---:|---:|---:|");
    for file in ["h3-shank.ron", "custom-shank.ron"] {
        let text = std::fs::read_to_string(designs.join(file)).expect("shipped scene");
        let mut rows = Vec::new();
        for (label, fid) in [
            ("Fast", Resolution::Fast),
            ("Balanced", Resolution::Balanced),
            ("Reference", Resolution::Reference),
        ] {
            let mut raw = cuff::strap::scene::parse_scene(&text, file).expect("parses");
            raw.fidelity = fid;
            let scene: Scene = cuff::strap::scene::validate(&raw, file).expect("validates");
            let mut times = Vec::new();
            let mut sol = None;
            for _ in 0..5 {
                let t = Instant::now();
                let s = solve(&scene);
                times.push(t.elapsed().as_secs_f64() * 1e3);
                sol = Some(s);
            }
            times.sort_by(f64::total_cmp);
            let sol = sol.expect("ran");
            let peak = sol
                .cuffs
                .iter()
                .map(|c| c.metrics.peak_pa)
                .fold(0.0, f64::max);
            let force: f64 = sol.cuffs.iter().map(|c| c.metrics.normal_force_sum_n).sum();
            rows.push((label, scene.total_cells(), times[2], peak, force));
        }
        let (_, _, _, p_ref, f_ref) = rows[2];
        for (label, cells, ms, peak, force) in rows {
            println!(
                "| {file} | {label} | {cells} | {ms:.2} | {:.2} | {:+.2} % | {:+.2} % |",
                peak * 1e-3,
                100.0 * (peak / p_ref - 1.0),
                100.0 * (force / f_ref - 1.0)
            );
        }
    }
}
