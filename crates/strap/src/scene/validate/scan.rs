//! A scanned limb (`limb: Scan(..)`): the mesh bytes the caller read, prepared, framed, cropped
//! and sampled into the surface the solvers use, with what each step found.
//!
//! The library reads no files: the caller asks [`scan_path`] which file the scene names
//! (relative to the scene file), reads it, and hands the bytes to [`load_scan`]; the result goes
//! to [`validate_with`](super::validate_with). Loading is the slow part (reading, welding, the
//! frame fit and ~10⁵ ray casts: 0.1–1 s), so a caller that validates many variants of one
//! scene (the optimiser) loads once and passes the same [`LoadedScan`].
//!
//! Every defect of a real scan is an error naming the `limb` field it concerns:
//! an unknown extension or unreadable mesh (`limb.file`), a size that says the units are wrong
//! (`limb.units`, with the units that would fit), landmarks too close (`limb.axis`), an
//! anterior direction along the axis (`limb.anterior`), a crop that keeps no skin or a skin that
//! is not star-shaped about the axis in it (`limb.crop_mm`). Holes are bridged and reported;
//! one too large under a cuff is refused by the cuff's stage, naming the cuff.

use super::check::Check;
use super::POSITION_MM;
use crate::error::SceneError;
use crate::scene::file::{AxisFile, LimbFile, SceneFile, UnitsFile};
use cuff_geometry::limb::bones::{BoneMesh, BoneShape};
use cuff_geometry::limb::scan::{Resolution, ScanHole, ScanLimb, ZOrigin};
use cuff_geometry::math::Vec3;
use cuff_geometry::mesh::{
    self, Axis, LengthUnit, MeshFormat, PrepareReport, PreparedScan, SegmentFrame,
};
use cuff_geometry::GeometryError;
use std::sync::Arc;

/// Trimmed off each end of the skin when no crop is given (mm), before the rows of the cap or
/// cut that meet no skin or are not star-shaped are trimmed too.
const DEFAULT_CROP_MARGIN_MM: f64 = 1.0;

/// What loading found, for the report.
#[derive(Debug, Clone, PartialEq)]
pub struct ScanReport {
    /// The file as named in the scene.
    pub file: String,
    /// Welding and cleaning counts.
    pub prepare: PrepareReport,
    /// Every body's triangle count and bounding-box extent (m), largest (the skin) first.
    pub bodies: Vec<(usize, Vec3)>,
    /// The triangles whose winding was reversed against the file (flipped or mixed normals).
    pub flipped: usize,
    /// The segment frame in the file's coordinates (m).
    pub frame: SegmentFrame,
    /// The crop, as heights from the frame's origin (m).
    pub heights_m: (f64, f64),
    /// The holes bridged in the crop (limb `z`).
    pub holes: Vec<ScanHole>,
}

/// A scan loaded for one `limb: Scan(..)` entry.
#[derive(Debug, Clone)]
pub struct LoadedScan {
    /// The entry it was built from (its debug text), so it is never used for another one.
    pub(crate) key: String,
    /// The surface.
    pub limb: Arc<ScanLimb>,
    /// What loading found.
    pub report: ScanReport,
    /// The scan's other bodies of at least [`MIN_BONE_TRIANGLES`], as bones in the limb frame.
    pub bones: Vec<BoneShape>,
}

/// The fewest triangles a scan body needs to count as a bone (smaller ones are debris).
pub const MIN_BONE_TRIANGLES: usize = 100;

/// The scan's bodies after the skin, of at least [`MIN_BONE_TRIANGLES`], in the limb frame
/// (heights less `origin_height_m`), named `body k` in the prepared order.
fn bones_of(
    scan: &PreparedScan,
    frame: &SegmentFrame,
    origin_height_m: f64,
) -> Result<Vec<BoneShape>, GeometryError> {
    let mut out = Vec::new();
    for (k, body) in scan.bodies.iter().enumerate().skip(1) {
        if body.triangles.len() < MIN_BONE_TRIANGLES {
            continue;
        }
        let mut vertices = Vec::with_capacity(3 * body.triangles.len());
        for &t in &body.triangles {
            for v in scan.mesh.triangles[t as usize] {
                let p = frame.to_local(scan.mesh.vertices[v as usize]);
                vertices.push(Vec3::new(p.x, p.y, p.z - origin_height_m));
            }
        }
        let n = body.triangles.len() as u32;
        let triangles: Vec<[u32; 3]> = (0..n).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect();
        let name = format!("body {} ({} triangles)", k + 1, body.triangles.len());
        out.push(BoneShape::Mesh(BoneMesh::new(
            &name, &vertices, &triangles,
        )?));
    }
    Ok(out)
}

/// The mesh file a scene's limb names (relative to the scene file), if it is a scan.
pub fn scan_path(raw: &SceneFile) -> Option<&str> {
    match &raw.limb {
        LimbFile::Scan { file, .. } => Some(file),
        LimbFile::Limb { .. } => None,
    }
}

pub(crate) fn key_of(limb: &LimbFile) -> String {
    format!("{limb:?}")
}

fn format_of(ck: &Check<'_>, file: &str) -> Result<MeshFormat, SceneError> {
    let ext = file.rsplit('.').next().unwrap_or("").to_ascii_lowercase();
    match ext.as_str() {
        "stl" => Ok(MeshFormat::Stl),
        "obj" => Ok(MeshFormat::Obj),
        "ply" => Ok(MeshFormat::Ply),
        _ => Err(ck.err(
            "limb.file",
            format!("{file:?}"),
            "a mesh file ending in .stl, .obj or .ply",
        )),
    }
}

/// Largest `limb.scale` accepted: a normalised mesh of fractions of a metre-scale length.
const MAX_SCALE: f64 = 1.0e4;

/// The factor on the file's coordinates: `limb.scale`, default 1, in (0, [`MAX_SCALE`]].
fn scale_of(ck: &Check<'_>, scale: Option<f64>) -> Result<f64, SceneError> {
    let s = scale.unwrap_or(1.0);
    if s.is_finite() && s > 0.0 && s <= MAX_SCALE {
        Ok(s)
    } else {
        Err(ck.err(
            "limb.scale",
            s,
            format!("a factor on the file's coordinates in (0, {MAX_SCALE}]"),
        ))
    }
}

fn unit(u: UnitsFile) -> LengthUnit {
    match u {
        UnitsFile::Mm => LengthUnit::Mm,
        UnitsFile::M => LengthUnit::M,
        UnitsFile::In => LengthUnit::In,
    }
}

/// A point written in the file's unit, each coordinate in range, in metres.
fn point(
    ck: &Check<'_>,
    field: &str,
    p: (f64, f64, f64),
    u: LengthUnit,
) -> Result<Vec3, SceneError> {
    let mut out = [0.0; 3];
    for (k, v) in [p.0, p.1, p.2].into_iter().enumerate() {
        out[k] = ck.bounded(
            format!("{field}.{k}"),
            v,
            &POSITION_MM,
            "a coordinate in the file's units",
        )? * u.metres();
    }
    Ok(Vec3::new(out[0], out[1], out[2]))
}

/// The geometry error of a step, as the scene error of the field it concerns.
fn scene_error(ck: &Check<'_>, value: &str, e: GeometryError) -> SceneError {
    let field = match e {
        GeometryError::MeshUnits { .. } => "limb.units",
        GeometryError::LandmarksTooClose { .. } | GeometryError::SkinDegenerate { .. } => {
            "limb.axis"
        }
        GeometryError::AnteriorAlongAxis { .. } => "limb.anterior",
        GeometryError::CropEmpty { .. }
        | GeometryError::ScanNotStarShaped { .. }
        | GeometryError::LengthOutOfRange { .. } => "limb.crop_mm",
        _ => "limb.file",
    };
    ck.err(field, value, e.to_string())
}

/// Read, prepare, frame, crop and sample the scan of `raw.limb` from the `bytes` of its file
/// (module docs). `file` names the scene in errors.
pub fn load_scan(raw: &SceneFile, file: &str, bytes: &[u8]) -> Result<LoadedScan, SceneError> {
    let ck = Check { file };
    let LimbFile::Scan {
        file: mesh_file,
        units,
        scale,
        anterior,
        axis,
        crop_mm,
        ..
    } = &raw.limb
    else {
        return Err(ck.err(
            "limb",
            "Limb(..)",
            "a scan is loaded only for `limb: Scan(..)`",
        ));
    };
    let shown = format!("{mesh_file:?}");
    let format = format_of(&ck, mesh_file)?;
    let u = unit(*units);
    let read = match format {
        MeshFormat::Stl => mesh::read_stl(bytes, u),
        MeshFormat::Obj => match std::str::from_utf8(bytes) {
            Ok(text) => mesh::read_obj(text, u),
            Err(e) => {
                return Err(ck.err(
                    "limb.file",
                    &shown,
                    format!("an OBJ file is text, but this one is not UTF-8 ({e})"),
                ))
            }
        },
        MeshFormat::Ply => mesh::read_ply(bytes, u),
    };
    let mut raw_mesh = read.map_err(|e| scene_error(&ck, &shown, e))?;
    let factor = scale_of(&ck, *scale)?;
    if factor != 1.0 {
        raw_mesh.vertices.iter_mut().for_each(|v| *v *= factor);
    }
    raw_mesh
        .check_limb_size(u)
        .map_err(|e| scene_error(&ck, &format!("{units:?}"), e))?;
    let scan = mesh::prepare(&raw_mesh, format).map_err(|e| scene_error(&ck, &shown, e))?;
    let axis = match axis {
        AxisFile::Auto => Axis::Auto,
        AxisFile::Landmarks {
            distal_mm,
            proximal_mm,
        } => Axis::Landmarks {
            distal: point(&ck, "limb.axis.distal_mm", *distal_mm, u)? * factor,
            proximal: point(&ck, "limb.axis.proximal_mm", *proximal_mm, u)? * factor,
        },
    };
    let ant = Vec3::new(anterior.0, anterior.1, anterior.2);
    let frame = SegmentFrame::fit(&scan, axis, ant)
        .map_err(|e| scene_error(&ck, &format!("{anterior:?}"), e))?;
    let heights_m = crop(&ck, &scan, &frame, *crop_mm)?;
    let origin = match axis {
        Axis::Auto => ZOrigin::CropStart,
        Axis::Landmarks { .. } => ZOrigin::Height(0.0),
    };
    // without a crop the whole skin is asked for: its cap and cut rows are trimmed, not refused
    let trim = crop_mm.is_none();
    let limb = ScanLimb::from_scan(
        &scan,
        &frame,
        heights_m,
        origin,
        trim,
        Resolution::default(),
    )
    .map_err(|e| scene_error(&ck, &format!("{crop_mm:?}"), e))?;
    let (lo, hi) = limb.z_range_m();
    let heights_m = (limb.origin_height_m() + lo, limb.origin_height_m() + hi);
    let bones =
        bones_of(&scan, &frame, limb.origin_height_m()).map_err(|e| scene_error(&ck, &shown, e))?;
    let report = ScanReport {
        file: mesh_file.clone(),
        prepare: scan.report.clone(),
        bodies: scan
            .bodies
            .iter()
            .map(|b| (b.triangles.len(), b.extent_m()))
            .collect(),
        flipped: scan.bodies.iter().map(|b| b.flipped).sum(),
        frame,
        heights_m,
        holes: limb.holes().to_vec(),
    };
    Ok(LoadedScan {
        key: key_of(&raw.limb),
        limb: Arc::new(limb),
        report,
        bones,
    })
}

/// The crop as heights (m): the one written, checked against the skin, or the whole skin less
/// [`DEFAULT_CROP_MARGIN_MM`] at each end.
fn crop(
    ck: &Check<'_>,
    scan: &PreparedScan,
    frame: &SegmentFrame,
    crop_mm: Option<(f64, f64)>,
) -> Result<(f64, f64), SceneError> {
    match crop_mm {
        Some((from, to)) => {
            let from_m = ck.bounded(
                "limb.crop_mm.0",
                from,
                &POSITION_MM,
                "a height along the axis",
            )? * 1e-3;
            let to_m = ck.bounded(
                "limb.crop_mm.1",
                to,
                &POSITION_MM,
                "a height along the axis",
            )? * 1e-3;
            frame
                .crop(scan, from_m, to_m)
                .map_err(|e| scene_error(ck, &format!("({from}, {to})"), e))?;
            Ok((from_m, to_m))
        }
        None => {
            let skin = scan
                .skin()
                .ok_or_else(|| ck.err("limb.file", "(mesh)", "the mesh has no body"))?;
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for &t in &skin.triangles {
                for v in scan.mesh.triangles[t as usize] {
                    let h = frame.to_local(scan.mesh.vertices[v as usize]).z;
                    lo = lo.min(h);
                    hi = hi.max(h);
                }
            }
            let m = DEFAULT_CROP_MARGIN_MM * 1e-3;
            Ok((lo + m, hi - m))
        }
    }
}
