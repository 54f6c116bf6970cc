//! `cargo bench --bench tradeoff [-- --quick]`: the speed/accuracy bench of issue 7 (the same
//! cases as `cuff bench`), printed as Markdown tables. Progress on stderr. The finite-element
//! reference is the one embedded in `cuff-verify`; the scenes are this repository's `designs/`,
//! embedded, and so are the design space `h3-shank-space.ron` on its base scene and the OpenLimbTT
//! limb with its scene.

use cuff::optimise::{config, DesignSpace};
use cuff::verify::bench::{markdown, run, Config, MemoryProbe};
use cuff::verify::validate::{BUILTIN_FE_SOURCE, FE_THIN_LAYER_JSON};
use std::path::PathBuf;

/// The shipped design space on its base scene, both embedded.
fn space() -> DesignSpace {
    let text = include_str!("../designs/h3-shank-space.ron");
    let raw = config::parse(text, "h3-shank-space.ron").expect("the shipped space parses");
    let base = include_str!("../designs/h3-shank.ron");
    config::validate(
        &raw,
        "h3-shank-space.ron",
        base,
        PathBuf::from("designs/h3-shank.ron"),
    )
    .expect("the shipped space validates")
}

fn main() {
    let quick = std::env::args().any(|a| a == "--quick");
    let scenes = [
        ("h3-shank.ron", include_str!("../designs/h3-shank.ron")),
        (
            "custom-shank.ron",
            include_str!("../designs/custom-shank.ron"),
        ),
    ];
    let cfg = Config {
        quick,
        scenes: scenes
            .iter()
            .map(|(name, text)| ((*name).to_owned(), (*text).to_owned()))
            .collect(),
        space: space(),
        fe_reference_json: FE_THIN_LAYER_JSON.to_string(),
        fe_reference_name: BUILTIN_FE_SOURCE.to_string(),
        memory: Some(MemoryProbe {
            reset_peak: || std::fs::write("/proc/self/clear_refs", "5").is_ok(),
            peak_mib: peak_rss_mib,
        }),
        sweep_threads: 2,
        openlimb_stl: include_bytes!(
            "../designs/scans/openlimb-tt-2025-04/mean-limb-full-size.stl"
        )
        .to_vec(),
        openlimb_scene: Some((
            "openlimb-generic.ron".to_owned(),
            include_str!("../designs/openlimb-generic.ron").to_owned(),
        )),
        tissue_scene: Some((
            "h3-shank-tissue.ron".to_owned(),
            include_str!("../designs/h3-shank-tissue.ron").to_owned(),
        )),
        gait_scene: Some((
            "h3-shank.ron".to_owned(),
            include_str!("../designs/h3-shank.ron").to_owned(),
            include_str!("../designs/gait/h3-cycle.csv").to_owned(),
        )),
        // the optimise row of the tissue study needs a validated space: `cuff bench` has it
        tissue_space: None,
    };
    match run(&cfg, &|msg| eprintln!("bench: {msg}")) {
        Ok(report) => println!("{}", markdown(&report)),
        Err(e) => {
            eprintln!("bench failed: {e}");
            std::process::exit(1);
        }
    }
}

/// Peak resident memory (`VmHWM`) of this process in MiB, where Linux reports it (as `cuff
/// bench` reads it).
fn peak_rss_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}
