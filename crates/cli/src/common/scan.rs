//! The files a scene names beside it, read relative to the scene file (the library reads no
//! files): a scanned limb's mesh, loaded by the scene library, with what loading found as a
//! summary block and text; and a gait cycle's CSV, whose text the validation parses.

use crate::Failure;
use cuff_strap::scene::scan::{load_scan, scan_path, LoadedScan, ScanReport};
use cuff_strap::scene::{gait_csv_path, parse_scene, validate_inputs, Scene, SceneFile};
use serde::Serialize;
use std::path::Path;

/// Read and validate a scene file, loading the scan its limb names and the gait cycle file its
/// gait names (the library reads no files).
pub(crate) fn read_scene(path: &Path) -> Result<(Scene, Option<LoadedScan>), Failure> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::Input(format!("cannot read scene file {shown}: {e}")))?;
    let raw = parse_scene(&text, &shown).map_err(|e| Failure::Input(e.to_string()))?;
    let loaded = load_raw(&raw, path)?;
    let scene = validate_read(&raw, &shown, path, loaded.as_ref())?;
    Ok((scene, loaded))
}

/// Validate `raw` (named `file` in errors), with its scan and the gait cycle file it names read
/// relative to the scene file at `path`.
pub(crate) fn validate_read(
    raw: &SceneFile,
    file: &str,
    path: &Path,
    scan: Option<&LoadedScan>,
) -> Result<Scene, Failure> {
    let csv = read_gait_csv(raw, path)?;
    validate_inputs(raw, file, scan, csv.as_deref()).map_err(|e| Failure::Input(e.to_string()))
}

/// The text of the gait cycle file `raw` names (`gait: Gait(cycle: File(..))`), relative to the
/// scene file at `path`; `None` when the scene has no gait or writes its cycle out.
fn read_gait_csv(raw: &SceneFile, path: &Path) -> Result<Option<String>, Failure> {
    let Some(rel) = raw.gait.as_ref().and_then(gait_csv_path) else {
        return Ok(None);
    };
    let csv = path.parent().unwrap_or(Path::new(".")).join(rel);
    std::fs::read_to_string(&csv).map(Some).map_err(|e| {
        Failure::Input(format!(
            "{}: gait.cycle = File({rel:?}): cannot read {} ({e}); the path is relative to the scene file",
            path.display(),
            csv.display()
        ))
    })
}

/// The scan of a scene's text read from `path` (for a design space's base scene), if its limb
/// is one.
pub(crate) fn load_for(text: &str, path: &Path) -> Result<Option<LoadedScan>, Failure> {
    let raw = parse_scene(text, &path.display().to_string())
        .map_err(|e| Failure::Input(e.to_string()))?;
    load_raw(&raw, path)
}

/// Read the mesh `raw`'s limb names, relative to the scene file at `path`, and load it.
fn load_raw(raw: &SceneFile, path: &Path) -> Result<Option<LoadedScan>, Failure> {
    let shown = path.display().to_string();
    let Some(rel) = scan_path(raw) else {
        return Ok(None);
    };
    let mesh = path.parent().unwrap_or(Path::new(".")).join(rel);
    check_scan_size(&mesh).map_err(|why| {
        Failure::Input(format!(
            "{shown}: limb.file = {rel:?}: {why}; decimate the scan"
        ))
    })?;
    let bytes = std::fs::read(&mesh).map_err(|e| {
        Failure::Input(format!(
            "{shown}: limb.file = {rel:?}: cannot read {} ({e}); the path is relative to the scene file",
            mesh.display()
        ))
    })?;
    load_scan(raw, &shown, &bytes)
        .map(Some)
        .map_err(|e| Failure::Input(e.to_string()))
}

/// Refuse a mesh file before reading it when it is larger than [`MAX_SCAN_FILE_BYTES`] or, for
/// a binary STL (its length `84 + 50 n`), when its header's `n` is above [`MAX_SCAN_TRIANGLES`]:
/// what it would take, and the limit. A file that cannot be opened passes (the read says why).
pub(crate) fn check_scan_size(mesh: &Path) -> Result<(), String> {
    use cuff_geometry::mesh::{scan_memory_estimate_mb, MAX_SCAN_FILE_BYTES, MAX_SCAN_TRIANGLES};
    use std::io::Read;
    let Ok(len) = std::fs::metadata(mesh).map(|m| m.len()) else {
        return Ok(());
    };
    let mut head = [0u8; 84];
    let count = std::fs::File::open(mesh)
        .and_then(|mut f| f.read_exact(&mut head))
        .ok()
        .map(|()| u64::from(u32::from_le_bytes([head[80], head[81], head[82], head[83]])))
        .filter(|n| len == 84 + 50 * n);
    if let Some(n) = count.filter(|&n| n > MAX_SCAN_TRIANGLES as u64) {
        let n = usize::try_from(n).unwrap_or(usize::MAX);
        return Err(format!(
            "{} is a binary STL of {n} triangles, which would need about {} MB to load; the limit is {MAX_SCAN_TRIANGLES} triangles (about {} MB)",
            mesh.display(),
            scan_memory_estimate_mb(n),
            scan_memory_estimate_mb(MAX_SCAN_TRIANGLES)
        ));
    }
    if len > MAX_SCAN_FILE_BYTES {
        return Err(format!(
            "{} is {} MB, more than the {} MB a scan file may be (the whole file is held while it is read)",
            mesh.display(),
            len / 1_000_000,
            MAX_SCAN_FILE_BYTES / 1_000_000
        ));
    }
    Ok(())
}

/// The scan's block in `summary.json` (absent for an analytic limb).
#[derive(Debug, Serialize)]
pub struct ScanSummary {
    pub file: String,
    pub input_triangles: usize,
    pub welded_vertices: usize,
    pub duplicate_triangles: usize,
    pub degenerate_triangles: usize,
    /// Triangles whose winding was reversed against the file.
    pub flipped_triangles: usize,
    /// Every body's triangle count and extent (mm), the skin first.
    pub bodies: Vec<BodySummary>,
    /// Segment frame in the file's coordinates: origin (mm) and unit axes.
    pub frame_origin_mm: [f64; 3],
    pub frame_x: [f64; 3],
    pub frame_z: [f64; 3],
    /// The crop as heights from the frame's origin (mm).
    pub crop_mm: [f64; 2],
    /// Holes bridged by interpolation, with their place and size.
    pub holes: Vec<HoleSummary>,
}

#[derive(Debug, Serialize)]
pub struct BodySummary {
    pub triangles: usize,
    pub extent_mm: [f64; 3],
}

#[derive(Debug, Serialize)]
pub struct HoleSummary {
    pub size_mm: f64,
    pub axial_mm: [f64; 2],
    pub angle_deg: [f64; 2],
    pub samples: usize,
}

fn v3(v: cuff_geometry::math::Vec3, k: f64) -> [f64; 3] {
    [v.x * k, v.y * k, v.z * k]
}

/// The block for `report`.
pub fn summary(report: &ScanReport) -> ScanSummary {
    let p = &report.prepare;
    ScanSummary {
        file: report.file.clone(),
        input_triangles: p.input_triangles,
        welded_vertices: p.welded_vertices,
        duplicate_triangles: p.duplicates,
        degenerate_triangles: p.degenerates,
        flipped_triangles: report.flipped,
        bodies: report
            .bodies
            .iter()
            .map(|(t, e)| BodySummary {
                triangles: *t,
                extent_mm: v3(*e, 1e3),
            })
            .collect(),
        frame_origin_mm: v3(report.frame.origin, 1e3),
        frame_x: v3(report.frame.x, 1.0),
        frame_z: v3(report.frame.z, 1.0),
        crop_mm: [report.heights_m.0 * 1e3, report.heights_m.1 * 1e3],
        holes: report
            .holes
            .iter()
            .map(|h| HoleSummary {
                size_mm: h.size_m * 1e3,
                axial_mm: [h.z_range_m.0 * 1e3, h.z_range_m.1 * 1e3],
                angle_deg: [
                    h.theta_range_rad.0.to_degrees(),
                    h.theta_range_rad.1.to_degrees(),
                ],
                samples: h.samples,
            })
            .collect(),
    }
}

/// The scan's lines of the text report.
pub fn render_text(s: &ScanSummary) -> String {
    let mut o = format!(
        "scan {}: {} triangles, {} duplicate, {} degenerate, {} re-wound; skin {} triangles",
        s.file,
        s.input_triangles,
        s.duplicate_triangles,
        s.degenerate_triangles,
        s.flipped_triangles,
        s.bodies.first().map_or(0, |b| b.triangles)
    );
    if s.bodies.len() > 1 {
        let others: Vec<String> = s.bodies[1..]
            .iter()
            .map(|b| b.triangles.to_string())
            .collect();
        o += &format!(", other bodies (bones?) {}", others.join(", "));
    }
    o += &format!(
        "\n  crop {:.1} to {:.1} mm along the axis",
        s.crop_mm[0], s.crop_mm[1]
    );
    for h in &s.holes {
        o += &format!(
            "\n  hole bridged: {:.1} mm at {:.1} to {:.1} mm, {:.0}° to {:.0}°",
            h.size_mm, h.axial_mm[0], h.axial_mm[1], h.angle_deg[0], h.angle_deg[1]
        );
    }
    o + "\n"
}
