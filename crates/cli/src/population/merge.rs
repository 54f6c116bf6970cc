//! `cuff merge FILES... --out ALL.csv`: join the shards of a sweep into the CSV an unsharded run
//! writes, byte for byte (headers must match; rows sorted by design_index; no gaps or repeats).
//! `cuff merge DIRS... --out DIR`: join the folders of a sharded `cuff population` run into the
//! folder the unsharded run writes (its table, summary and pictures), byte for byte.

use crate::common::output::{ensure_dir, write_atomic};
use crate::Failure;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Sweep CSV files, or `cuff population` folders (the shards, in any order)
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Merged CSV (or folder) to write
    #[arg(long)]
    pub out: PathBuf,
    /// Skip the PNG pictures of merged population folders
    #[arg(long)]
    pub no_pictures: bool,
    /// Skip report.html of merged population folders
    #[arg(long)]
    pub no_report: bool,
}

pub fn run(args: &MergeArgs) -> Result<i32, Failure> {
    if args.files.iter().all(|f| f.is_dir()) {
        let r = crate::population::files::merge_dirs(
            &args.files,
            &args.out,
            !args.no_pictures,
            !args.no_report,
        )?;
        print!("{}", r.text());
        println!(
            "{} limbs from {} folders; wrote {}",
            r.rows.len(),
            args.files.len(),
            args.out.display()
        );
        return Ok(0);
    }
    if let Some(d) = args.files.iter().find(|f| f.is_dir()) {
        return Err(Failure::Input(format!(
            "{} is a folder: give sweep CSV files or population folders, not both",
            d.display()
        )));
    }
    let mut files = Vec::with_capacity(args.files.len());
    for f in &args.files {
        let text = std::fs::read_to_string(f)
            .map_err(|e| Failure::Input(format!("cannot read {}: {e}", f.display())))?;
        files.push((f.display().to_string(), text));
    }
    let merged = cuff_optimise::merge(&files).map_err(|e| Failure::Input(e.to_string()))?;
    if let Some(dir) = args.out.parent() {
        if !dir.as_os_str().is_empty() {
            ensure_dir(dir).map_err(Failure::Output)?;
        }
    }
    write_atomic(&args.out, merged.as_bytes()).map_err(Failure::Output)?;
    let rows = merged.lines().count().saturating_sub(1);
    println!(
        "{rows} designs from {} files; wrote {}",
        files.len(),
        args.out.display()
    );
    Ok(0)
}
