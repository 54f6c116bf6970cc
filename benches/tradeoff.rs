//! `cargo bench --bench tradeoff [-- --quick]`: the speed/accuracy bench of issue 7 (the same
//! cases as `cuff bench`), printed as Markdown tables. Progress on stderr.

use cuff::bench::{markdown, run, Config};
use std::path::Path;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let quick = std::env::args().any(|a| a == "--quick");
    let fe_reference = [
        root.join("../shared/reference/fe_thin_layer.json"),
        root.join("../../shared/reference/fe_thin_layer.json"),
        Path::new("/work/shared/reference/fe_thin_layer.json").to_path_buf(),
    ]
    .into_iter()
    .find(|p| p.exists())
    .unwrap_or_else(|| root.join("../shared/reference/fe_thin_layer.json"));
    let cfg = Config {
        quick,
        designs_dir: root.join("designs"),
        fe_reference,
        sweep_threads: 2,
    };
    match run(&cfg, &|msg| eprintln!("bench: {msg}")) {
        Ok(report) => println!("{}", markdown(&report)),
        Err(e) => {
            eprintln!("bench failed: {e}");
            std::process::exit(1);
        }
    }
}
