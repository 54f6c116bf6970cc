//! Files the CLI writes: atomically (temporary file in the same folder, then rename), so a crash
//! never leaves a half-written output behind. A folder of outputs has one file that says the
//! rest is complete (`summary.json`, the file `merge` trusts): [`begin_outputs`] removes the old
//! one before the first new file lands and the command writes it last, so a run killed midway
//! leaves a folder without it (refused by `merge`) rather than an old summary over new tables.

use anyhow::{Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Create the output folder (after the inputs validated).
pub fn ensure_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create output folder {}", dir.display()))
}

/// Create the output folder and remove its old `trusted` file (the one written last), so that
/// until the new one lands the folder says it is incomplete.
pub fn begin_outputs(dir: &Path, trusted: &str) -> Result<()> {
    ensure_dir(dir)?;
    let path = dir.join(trusted);
    match std::fs::remove_file(&path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            Err(e).with_context(|| format!("cannot remove the old {}", path.display()))
        }
        _ => Ok(()),
    }
}

fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.tmp", std::process::id()))
}

/// Write `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = temp_path(path);
    {
        let mut f = std::fs::File::create(&tmp)
            .with_context(|| format!("cannot write {}", tmp.display()))?;
        f.write_all(bytes)
            .with_context(|| format!("cannot write {}", tmp.display()))?;
        f.sync_all().ok();
    }
    std::fs::rename(&tmp, path)
        .with_context(|| format!("cannot move {} into place", path.display()))
}

/// Render into a temporary file with `render(tmp_path)`, then move it into place.
pub fn write_atomic_with(path: &Path, render: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let tmp = temp_path(path).with_extension("tmp.png");
    match render(&tmp) {
        Ok(()) => std::fs::rename(&tmp, path)
            .with_context(|| format!("cannot move {} into place", path.display())),
        Err(e) => {
            std::fs::remove_file(&tmp).ok();
            Err(e)
        }
    }
}

/// A file-name-safe version of a cuff name.
pub fn slug(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.is_empty() {
        "cuff".into()
    } else {
        s
    }
}
