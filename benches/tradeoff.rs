//! `cargo bench --bench tradeoff [-- --quick]`: the speed/accuracy bench of issue 7 (the same
//! cases as `cuff bench`), printed as Markdown tables. Progress on stderr. The finite-element
//! reference is the one embedded in `cuff-verify`; the scenes are this repository's `designs/`.

use cuff::verify::bench::{markdown, run, Config};
use cuff::verify::validate::{BUILTIN_FE_SOURCE, FE_THIN_LAYER_JSON};
use std::path::Path;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let quick = std::env::args().any(|a| a == "--quick");
    let cfg = Config {
        quick,
        designs_dir: root.join("designs"),
        fe_reference_json: FE_THIN_LAYER_JSON.to_string(),
        fe_reference_name: BUILTIN_FE_SOURCE.to_string(),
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
