//! The files a search's `best.ron` names, made to resolve from the output folder: the gait cycle
//! copied beside it, a scan's mesh path rebased onto it.

use crate::common::output::{ensure_dir, write_atomic};
use anyhow::{Context, Result};
use cuff_optimise::DesignSpace;
use cuff_strap::scene::SceneFile;
use std::path::{Path, PathBuf};

/// The gait cycle file `best` names, copied from beside the base scene to the same relative
/// path in `dir`, so `cuff run DIR/best.ron` finds it. A path that leaves its folder (`..`, or
/// absolute) is not copied: it resolves from `dir` only if it did from the base scene's folder.
pub(crate) fn copy_gait_cycle(dir: &Path, space: &DesignSpace, best: &SceneFile) -> Result<()> {
    use std::path::Component;
    let Some(rel) = best
        .gait
        .as_ref()
        .and_then(cuff_strap::scene::gait_csv_path)
    else {
        return Ok(());
    };
    let rel_path = Path::new(rel);
    if !rel_path
        .components()
        .all(|c| matches!(c, Component::Normal(_)))
    {
        return Ok(());
    }
    let from = space
        .base_path
        .parent()
        .unwrap_or(Path::new("."))
        .join(rel_path);
    let bytes = std::fs::read(&from)
        .with_context(|| format!("cannot read the gait cycle {}", from.display()))?;
    let to = dir.join(rel_path);
    if let Some(parent) = to.parent() {
        ensure_dir(parent)?;
    }
    write_atomic(&to, &bytes)
}

/// A scanned limb's mesh path in `best` (relative to the base scene's folder) made relative to
/// `dir` instead, so `cuff run DIR/best.ron` reads the same mesh (the mesh is not copied: a
/// scan is megabytes). Left as written when either folder cannot be resolved.
pub(crate) fn rebase_scan(dir: &Path, space: &DesignSpace, best: &mut SceneFile) {
    let cuff_strap::scene::LimbFile::Scan { file, .. } = &mut best.limb else {
        return;
    };
    let base_dir = space.base_path.parent().unwrap_or(Path::new("."));
    let (Ok(mesh), Ok(out)) = (base_dir.join(&*file).canonicalize(), dir.canonicalize()) else {
        return;
    };
    *file = relative_path(&mesh, &out).display().to_string();
}

/// The path of `target` seen from the folder `from` (both absolute, or both from one folder): `..` up to their common
/// ancestor, then down to `target`.
fn relative_path(target: &Path, from: &Path) -> PathBuf {
    let (t, f): (Vec<_>, Vec<_>) = (target.components().collect(), from.components().collect());
    let common = t.iter().zip(&f).take_while(|(a, b)| a == b).count();
    let mut out = PathBuf::new();
    for _ in common..f.len() {
        out.push("..");
    }
    for c in &t[common..] {
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::relative_path;
    use std::path::Path;

    #[test]
    fn a_relative_path_climbs_to_the_common_folder_then_down() {
        let p = |s: &str| Path::new(s).to_path_buf();
        assert_eq!(
            relative_path(Path::new("r/designs/scans/a.stl"), Path::new("r/out/x")),
            p("../../designs/scans/a.stl")
        );
        assert_eq!(
            relative_path(Path::new("r/out/a.stl"), Path::new("r/out")),
            p("a.stl")
        );
    }
}
