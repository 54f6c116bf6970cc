//! A statistical shape model in vertex correspondence (OpenLimbTT): a limb is the mean mesh
//! moved along a few shape modes by scores in standard deviations.
//!
//! **Data.** OpenLimbTT (version 2025-04, CC BY-SA 4.0; Sunderland et al. 2024, medRxiv
//! 2024.11.27.24317622) publishes the mean limb and, per mode, two *virtual patients* at
//! `+at_sd` and `−at_sd` standard deviations (`at_sd = 2`), all binary STL files with the same
//! triangles in the same order, in fractions of the intact tibia length (× 380.8 ≈ the full-size
//! mean in mm). Corner `i` of one file is corner `i` of every other: that is the correspondence.
//!
//! **Model.** With `x̄` the mean's corners, `p_k` and `m_k` the corners of mode `k`'s plus and
//! minus files and `a_k` its score (SD):
//!
//! ```text
//! x(a) = x̄ + Σ_k (|a_k| / at_sd_k) · (s_k − x̄),   s_k = p_k if a_k ≥ 0, else m_k
//! ```
//!
//! piecewise linear in each score, continuous at `a_k = 0` (both sides give `x̄`), exact at
//! `a_k = ±at_sd_k` (the published files), and beyond `±at_sd_k` extrapolating along the same
//! side's line.
//!
//! **Why two sides.** A linear mode would have `p_k + m_k = 2 x̄`. The published files do not:
//! `max |p_k + m_k − 2 x̄|` × 380.8 is 27.6 mm for mode 1 and 4.7 mm for mode 2 ([`asymmetry`](
//! ShapeModel::asymmetry)); mode 1 at +2 SD lengthens the mean (257.1 mm along `z`) by 67.7 mm
//! but at −2 SD shortens it by only 41.8 mm. One offset per mode cannot reproduce both files, so
//! each side keeps its own.
//!
//! The module reads no file: the caller hands over each file's name (for errors) and bytes.

use crate::PopulationError;
use cuff_geometry::mesh::{read_stl, LengthUnit};

/// Bytes in a binary STL header (80) plus its triangle count (4).
const STL_HEADER_BYTES: usize = 84;
/// Bytes per binary STL triangle: a normal and three corners as `f32`, and a 2-byte attribute.
const STL_TRIANGLE_BYTES: usize = 50;
/// Bytes of the free-text header at the start of a binary STL.
const STL_TEXT_BYTES: usize = 80;
/// The largest `at_sd` accepted (SD): a virtual patient beyond 10 SD is not a population.
const AT_SD_MAX: f64 = 10.0;

/// One shape mode's data files as the caller read them.
#[derive(Debug, Clone, Copy)]
pub struct ModeData<'a> {
    /// The mode's name (`"mode1"`), used in [`ShapeModel::mode_names`] and STL headers.
    pub name: &'a str,
    /// The virtual patient at `+at_sd`: (file name for errors, binary STL bytes).
    pub plus: (&'a str, &'a [u8]),
    /// The virtual patient at `−at_sd`: (file name for errors, binary STL bytes).
    pub minus: (&'a str, &'a [u8]),
    /// The score of the two files (SD, in (0, 10]); OpenLimbTT's are at 2.
    pub at_sd: f64,
}

/// One mode: the two sides as offsets from the mean.
#[derive(Debug, Clone, PartialEq)]
struct Mode {
    name: String,
    /// `p_k − x̄` per corner (normalised units).
    plus: Vec<[f64; 3]>,
    /// `m_k − x̄` per corner (normalised units).
    minus: Vec<[f64; 3]>,
    /// The files' score (SD).
    at_sd: f64,
}

/// The mean limb and its modes, as corner vertices (three per triangle, in file order) in the
/// files' normalised units (fractions of the intact tibia length).
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeModel {
    mean: Vec<[f64; 3]>,
    modes: Vec<Mode>,
    size: f64,
}

impl ShapeModel {
    /// Read the mean and each mode's two files (binary STL, same triangles in the same order).
    ///
    /// Errors ([`PopulationError::Data`], naming the file): a file too short or whose length is
    /// not what its triangle count says (truncated), an ASCII STL, a mean without triangles, a
    /// triangle count different from the mean's, a non-finite coordinate, `at_sd` outside
    /// (0, 10] (named after the mode's plus file).
    pub fn from_stl(
        mean: (&str, &[u8]),
        modes: &[ModeData<'_>],
    ) -> Result<ShapeModel, PopulationError> {
        let mean_corners = read_corners(mean.0, mean.1)?;
        if mean_corners.is_empty() {
            return Err(data_error(mean.0, "the mean holds no triangle".into()));
        }
        let modes = modes
            .iter()
            .map(|m| read_mode(m, mean.0, &mean_corners))
            .collect::<Result<Vec<_>, _>>()?;
        let size = diagonal(&mean_corners);
        Ok(ShapeModel {
            mean: mean_corners,
            modes,
            size,
        })
    }

    /// The number of modes.
    pub fn modes(&self) -> usize {
        self.modes.len()
    }

    /// The modes' names, in order.
    pub fn mode_names(&self) -> Vec<String> {
        self.modes.iter().map(|m| m.name.clone()).collect()
    }

    /// The number of triangles (the same in every file).
    pub fn triangles(&self) -> usize {
        self.mean.len() / 3
    }

    /// The corners of the limb with mode scores `scores` (SD, one per mode in order),
    /// `x = x̄ + Σ_k (|a_k| / at_sd_k)(s_k − x̄)`, in normalised units, three per triangle.
    ///
    /// A missing score (a slice shorter than [`modes`](Self::modes)) counts as 0; extra scores
    /// are ignored. A non-finite score gives non-finite corners (validate scores upstream).
    pub fn corners(&self, scores: &[f64]) -> Vec<[f64; 3]> {
        let mut corners = self.mean.clone();
        for (mode, &score) in self.modes.iter().zip(scores) {
            if score == 0.0 {
                continue;
            }
            let side = if score >= 0.0 {
                &mode.plus
            } else {
                &mode.minus
            };
            let weight = score.abs() / mode.at_sd;
            for (corner, offset) in corners.iter_mut().zip(side) {
                for (c, o) in corner.iter_mut().zip(offset) {
                    *c += weight * o;
                }
            }
        }
        corners
    }

    /// The limb with mode scores `scores` (as in [`corners`](Self::corners)) as a binary STL in
    /// millimetres: corners × `scale_mm` (mm per normalised unit; 380.8 gives OpenLimbTT's full
    /// size) written as `f32`, each triangle's unit normal `(b − a) × (c − a) / |…|` (zero for a
    /// degenerate triangle), and an 80-byte header naming the scores.
    pub fn stl_bytes(&self, scores: &[f64], scale_mm: f64) -> Vec<u8> {
        let corners = self.corners(scores);
        let mut bytes =
            Vec::with_capacity(STL_HEADER_BYTES + STL_TRIANGLE_BYTES * self.triangles());
        bytes.extend_from_slice(&self.header(scores));
        let count = u32::try_from(self.triangles()).unwrap_or(u32::MAX);
        bytes.extend_from_slice(&count.to_le_bytes());
        for triangle in corners.chunks_exact(3) {
            let mm = [0, 1, 2].map(|i| triangle[i].map(|x| x * scale_mm));
            push_f32s(&mut bytes, unit_normal(&mm));
            for corner in mm {
                push_f32s(&mut bytes, corner);
            }
            bytes.extend_from_slice(&[0, 0]);
        }
        bytes
    }

    /// How far mode `mode`'s two files are from symmetric about the mean,
    /// `max over coordinates of |p + m − 2 x̄|` (normalised units); 0 for a linear mode and for a
    /// mode index that does not exist.
    pub fn asymmetry(&self, mode: usize) -> f64 {
        let Some(mode) = self.modes.get(mode) else {
            return 0.0;
        };
        mode.plus
            .iter()
            .flatten()
            .zip(mode.minus.iter().flatten())
            .map(|(p, m)| (p + m).abs())
            .fold(0.0, f64::max)
    }

    /// The diagonal of the mean's bounding box (normalised units): the scale for tolerances.
    pub fn size(&self) -> f64 {
        self.size
    }

    /// An 80-byte STL header: `OpenLimbTT shape model, scores (SD): mode1 +2.000, …`, cut to
    /// fit at a character boundary and padded with spaces (never starting with `solid`).
    fn header(&self, scores: &[f64]) -> [u8; STL_TEXT_BYTES] {
        let named: Vec<String> = self
            .modes
            .iter()
            .enumerate()
            .map(|(k, m)| format!("{} {:+.3}", m.name, scores.get(k).copied().unwrap_or(0.0)))
            .collect();
        let mut text = format!("OpenLimbTT shape model, scores (SD): {}", named.join(", "));
        while text.len() > STL_TEXT_BYTES {
            text.pop();
        }
        let mut header = [b' '; STL_TEXT_BYTES];
        header[..text.len()].copy_from_slice(text.as_bytes());
        header
    }
}

/// A [`PopulationError::Data`] for `file`.
fn data_error(file: &str, message: String) -> PopulationError {
    PopulationError::Data {
        file: file.to_owned(),
        message,
    }
}

/// Read one mode's two files and check them against the mean (same triangle count).
fn read_mode(
    data: &ModeData<'_>,
    mean_file: &str,
    mean: &[[f64; 3]],
) -> Result<Mode, PopulationError> {
    if !(data.at_sd > 0.0 && data.at_sd <= AT_SD_MAX) {
        return Err(data_error(
            data.plus.0,
            format!(
                "mode `{}`: at_sd = {} must lie in (0, {AT_SD_MAX}] standard deviations",
                data.name, data.at_sd
            ),
        ));
    }
    let offsets = |(file, bytes): (&str, &[u8])| -> Result<Vec<[f64; 3]>, PopulationError> {
        let corners = read_corners(file, bytes)?;
        if corners.len() != mean.len() {
            return Err(data_error(
                file,
                format!(
                    "{} triangles but the mean `{mean_file}` has {}: the files must have the same triangles in the same order",
                    corners.len() / 3,
                    mean.len() / 3
                ),
            ));
        }
        Ok(corners
            .iter()
            .zip(mean)
            .map(|(c, x)| [c[0] - x[0], c[1] - x[1], c[2] - x[2]])
            .collect())
    };
    Ok(Mode {
        name: data.name.to_owned(),
        plus: offsets(data.plus)?,
        minus: offsets(data.minus)?,
        at_sd: data.at_sd,
    })
}

/// The corners of an STL (three per triangle, in file order) as `f64`: `read_stl` keeps each
/// facet's corners as three vertices in file order, and in metres-as-written (`M`) they are
/// the file's numbers unscaled.
fn read_corners(file: &str, bytes: &[u8]) -> Result<Vec<[f64; 3]>, PopulationError> {
    let mesh = read_stl(bytes, LengthUnit::M).map_err(|e| data_error(file, e.to_string()))?;
    Ok(mesh.vertices.iter().map(|v| [v.x, v.y, v.z]).collect())
}

/// Append three `f64`s as little-endian `f32`s.
fn push_f32s(bytes: &mut Vec<u8>, v: [f64; 3]) {
    for x in v {
        bytes.extend_from_slice(&(x as f32).to_le_bytes());
    }
}

/// The unit normal `n = (b − a) × (c − a) / |(b − a) × (c − a)|`, zero when the cross product
/// is zero (a degenerate triangle) or not finite.
fn unit_normal(t: &[[f64; 3]; 3]) -> [f64; 3] {
    let u = [0, 1, 2].map(|i| t[1][i] - t[0][i]);
    let v = [0, 1, 2].map(|i| t[2][i] - t[0][i]);
    let n = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    let length = n.iter().map(|x| x * x).sum::<f64>().sqrt();
    if length > 0.0 && length.is_finite() {
        n.map(|x| x / length)
    } else {
        [0.0; 3]
    }
}

/// The diagonal of the corners' bounding box.
fn diagonal(corners: &[[f64; 3]]) -> f64 {
    let (lo, hi) = bounds(corners);
    (0..3).map(|i| (hi[i] - lo[i]).powi(2)).sum::<f64>().sqrt()
}

/// The corners' bounding box `(min, max)`; `(+∞, −∞)` for no corners.
fn bounds(corners: &[[f64; 3]]) -> ([f64; 3], [f64; 3]) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for c in corners {
        for i in 0..3 {
            lo[i] = lo[i].min(c[i]);
            hi[i] = hi[i].max(c[i]);
        }
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use cuff_geometry::mesh::{read_stl, LengthUnit};

    /// mm per normalised unit: the intact tibia length of OpenLimbTT's mean (designs/scans/openlimb-tt-2025-04/README.md).
    const FULL_SIZE_MM: f64 = 380.8;
    const MEAN: &str = "normalised-mean-limb-shape.stl";
    const FILES: [&str; 4] = [
        "normalised-1p20.stl",
        "normalised-1m20.stl",
        "normalised-102p.stl",
        "normalised-102m.stl",
    ];

    fn read(name: &str) -> Vec<u8> {
        let dir = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../designs/scans/openlimb-tt-2025-04/"
        );
        std::fs::read(format!("{dir}{name}")).expect("the OpenLimbTT file is in the repository")
    }

    /// The mean and the four virtual patients' bytes, in the order of `FILES` after the mean.
    fn all_bytes() -> Vec<Vec<u8>> {
        std::iter::once(MEAN).chain(FILES).map(read).collect()
    }

    fn model(bytes: &[Vec<u8>]) -> ShapeModel {
        let modes = [
            ModeData {
                name: "mode1",
                plus: (FILES[0], &bytes[1]),
                minus: (FILES[1], &bytes[2]),
                at_sd: 2.0,
            },
            ModeData {
                name: "mode2",
                plus: (FILES[2], &bytes[3]),
                minus: (FILES[3], &bytes[4]),
                at_sd: 2.0,
            },
        ];
        ShapeModel::from_stl((MEAN, &bytes[0]), &modes).expect("the OpenLimbTT files read")
    }

    /// Corners read independently of `read_corners`: through cuff-geometry's STL reader (m),
    /// back to file units.
    fn file_corners(bytes: &[u8]) -> Vec<[f64; 3]> {
        let mesh = read_stl(bytes, LengthUnit::M).expect("binary STL");
        mesh.triangles
            .iter()
            .flatten()
            .map(|&i| mesh.vertices[i as usize].into())
            .collect()
    }

    fn max_distance(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
        assert_eq!(a.len(), b.len());
        a.iter()
            .zip(b)
            .flat_map(|(p, q)| (0..3).map(move |i| (p[i] - q[i]).abs()))
            .fold(0.0, f64::max)
    }

    #[test]
    fn zero_scores_give_the_mean_file_exactly() {
        let bytes = all_bytes();
        let model = model(&bytes);
        assert_eq!(model.modes(), 2);
        assert_eq!(model.mode_names(), ["mode1", "mode2"]);
        assert_eq!(model.triangles(), 38_910);
        assert_eq!(model.corners(&[0.0, 0.0]), file_corners(&bytes[0]));
        assert_eq!(model.corners(&[]), file_corners(&bytes[0]));
    }

    #[test]
    fn two_sd_scores_give_the_virtual_patients() {
        let bytes = all_bytes();
        let model = model(&bytes);
        let tolerance = 1e-9 * model.size();
        let cases = [[2.0, 0.0], [-2.0, 0.0], [0.0, 2.0], [0.0, -2.0]];
        for (k, scores) in cases.iter().enumerate() {
            let error = max_distance(&model.corners(scores), &file_corners(&bytes[k + 1]));
            assert!(error <= tolerance, "{}: {error} > {tolerance}", FILES[k]);
        }
    }

    #[test]
    fn scores_between_and_beyond_follow_their_side_linearly() {
        let bytes = all_bytes();
        let model = model(&bytes);
        let mean = file_corners(&bytes[0]);
        let minus = file_corners(&bytes[2]);
        // a₁ = −3: x̄ + 1.5 (m₁ − x̄); a₁ = +1: the midpoint of x̄ and p₁
        let beyond: Vec<[f64; 3]> = mean
            .iter()
            .zip(&minus)
            .map(|(x, m)| [0, 1, 2].map(|i| x[i] + 1.5 * (m[i] - x[i])))
            .collect();
        let tolerance = 1e-9 * model.size();
        assert!(max_distance(&model.corners(&[-3.0, 0.0]), &beyond) <= tolerance);
        let plus = file_corners(&bytes[1]);
        let half: Vec<[f64; 3]> = mean
            .iter()
            .zip(&plus)
            .map(|(x, p)| [0, 1, 2].map(|i| 0.5 * (x[i] + p[i])))
            .collect();
        assert!(max_distance(&model.corners(&[1.0, 0.0, 7.0]), &half) <= tolerance);
    }

    #[test]
    fn asymmetry_matches_the_leads_measurement() {
        let model = model(&all_bytes());
        // measured on the files by the lead: 27.6 mm (mode 1) and 4.7 mm (mode 2) at 380.8 mm
        let mm = [0, 1].map(|k| model.asymmetry(k) * FULL_SIZE_MM);
        assert!((mm[0] - 27.6).abs() < 0.05, "mode 1: {} mm", mm[0]);
        assert!((mm[1] - 4.7).abs() < 0.05, "mode 2: {} mm", mm[1]);
        assert_eq!(model.asymmetry(2), 0.0);
    }

    #[test]
    fn stl_bytes_read_back_at_full_size() {
        let model = model(&all_bytes());
        for scores in [[0.0, 0.0], [2.0, 0.0], [-1.0, 1.5]] {
            let bytes = model.stl_bytes(&scores, FULL_SIZE_MM);
            assert!(!bytes.starts_with(b"solid"));
            let mesh = read_stl(&bytes, LengthUnit::Mm).expect("our STL reads back");
            assert_eq!(mesh.triangles.len(), model.triangles());
            let (lo, hi) = mesh.bounds_m().expect("vertices");
            let (want_lo, want_hi) = bounds(&model.corners(&scores));
            // f32 keeps 2⁻²⁴ of the largest coordinate (≈ 0.33 m): 4 ulps of slack
            let tolerance = 4.0 * f64::from(f32::EPSILON) * 0.33;
            for i in 0..3 {
                assert!((lo[i] - want_lo[i] * FULL_SIZE_MM * 1e-3).abs() < tolerance);
                assert!((hi[i] - want_hi[i] * FULL_SIZE_MM * 1e-3).abs() < tolerance);
            }
            if scores == [0.0, 0.0] {
                // the scan's README: the full-size mean is 257.1 mm along z
                let z_mm = (hi[2] - lo[2]) * 1e3;
                assert!((z_mm - 257.1).abs() < 0.5, "z extent {z_mm} mm");
            }
        }
    }

    #[test]
    fn normals_follow_the_right_hand_rule_and_vanish_when_degenerate() {
        assert_eq!(
            unit_normal(&[[0.0; 3], [2.0, 0.0, 0.0], [0.0, 3.0, 0.0]]),
            [0.0, 0.0, 1.0]
        );
        assert_eq!(
            unit_normal(&[[0.0; 3], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0]]),
            [0.0; 3]
        );
    }

    /// The little-endian `f32`s of a binary STL's triangle records: normal, three corners.
    fn records(bytes: &[u8]) -> Vec<[[f64; 3]; 4]> {
        let f = |b: &[u8]| f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]]));
        bytes[STL_HEADER_BYTES..]
            .chunks_exact(STL_TRIANGLE_BYTES)
            .map(|r| [0, 1, 2, 3].map(|v| [0, 1, 2].map(|i| f(&r[12 * v + 4 * i..]))))
            .collect()
    }

    #[test]
    fn normals_in_the_written_file_are_unit_right_handed_and_outward() {
        let model = model(&all_bytes());
        let bytes = model.stl_bytes(&[0.5, -0.5], FULL_SIZE_MM);
        let recs = records(&bytes);
        assert_eq!(recs.len(), model.triangles());
        let n_points = 3.0 * recs.len() as f64;
        let centroid = [0, 1, 2]
            .map(|i| recs.iter().flat_map(|r| &r[1..]).map(|c| c[i]).sum::<f64>() / n_points);
        let mut outward = 0;
        for [n, a, b, c] in &recs {
            let length = n.iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!((length - 1.0).abs() < 1e-6, "normal length {length}");
            // right-handed about the written corners
            let (u, v) = (
                [0, 1, 2].map(|i| b[i] - a[i]),
                [0, 1, 2].map(|i| c[i] - a[i]),
            );
            let cross = [
                u[1] * v[2] - u[2] * v[1],
                u[2] * v[0] - u[0] * v[2],
                u[0] * v[1] - u[1] * v[0],
            ];
            assert!((0..3).map(|i| cross[i] * n[i]).sum::<f64>() > 0.0);
            // away from the limb's centroid, in the plane of the section
            let mid = [0, 1, 2].map(|i| (a[i] + b[i] + c[i]) / 3.0 - centroid[i]);
            if n[0] * mid[0] + n[1] * mid[1] > 0.0 {
                outward += 1;
            }
        }
        let share = outward as f64 / recs.len() as f64;
        assert!(
            share > 0.9,
            "{share} of the normals point away from the axis"
        );
        let header = String::from_utf8_lossy(&bytes[..STL_TEXT_BYTES]).into_owned();
        assert!(header.contains("mode1 +0.500, mode2 -0.500"), "{header}");
    }

    fn data_file(error: PopulationError) -> (String, String) {
        match error {
            PopulationError::Data { file, message } => (file, message),
            other => panic!("not a Data error: {other}"),
        }
    }

    #[test]
    fn a_truncated_file_is_named() {
        let bytes = all_bytes();
        let cut = &bytes[2][..bytes[2].len() - 7];
        let modes = [ModeData {
            name: "mode1",
            plus: (FILES[0], &bytes[1]),
            minus: ("cut.stl", cut),
            at_sd: 2.0,
        }];
        let error = ShapeModel::from_stl((MEAN, &bytes[0]), &modes).expect_err("truncated");
        let (file, message) = data_file(error);
        assert_eq!(file, "cut.stl");
        assert!(message.contains("truncated"), "{message}");
        let error = ShapeModel::from_stl(("short.stl", &bytes[0][..40]), &[]).expect_err("short");
        assert_eq!(data_file(error).0, "short.stl");
    }

    #[test]
    fn a_different_triangle_count_names_both_counts() {
        let bytes = all_bytes();
        // the first 100 triangles of the plus file, with a header saying so
        let mut fewer = bytes[1][..STL_HEADER_BYTES + 100 * STL_TRIANGLE_BYTES].to_vec();
        fewer[80..84].copy_from_slice(&100u32.to_le_bytes());
        let modes = [ModeData {
            name: "mode1",
            plus: ("fewer.stl", &fewer),
            minus: (FILES[1], &bytes[2]),
            at_sd: 2.0,
        }];
        let error = ShapeModel::from_stl((MEAN, &bytes[0]), &modes).expect_err("count");
        let (file, message) = data_file(error);
        assert_eq!(file, "fewer.stl");
        assert!(message.contains("100 triangles"), "{message}");
        assert!(message.contains("38910"), "{message}");
    }

    #[test]
    fn at_sd_out_of_range_is_named() {
        let bytes = all_bytes();
        for at_sd in [0.0, -2.0, 10.5, f64::NAN] {
            let modes = [ModeData {
                name: "mode1",
                plus: (FILES[0], &bytes[1]),
                minus: (FILES[1], &bytes[2]),
                at_sd,
            }];
            let error = ShapeModel::from_stl((MEAN, &bytes[0]), &modes).expect_err("at_sd");
            let (file, message) = data_file(error);
            assert_eq!(file, FILES[0]);
            assert!(message.contains("at_sd"), "{message}");
        }
    }

    #[test]
    fn damaged_and_non_finite_files_are_named() {
        let ascii = b"solid limb\nfacet normal 0 0 1\nendsolid limb\n";
        let (file, message) =
            data_file(ShapeModel::from_stl(("ascii.stl", ascii), &[]).expect_err("ascii"));
        assert_eq!(file, "ascii.stl");
        assert!(message.contains("facet 1"), "{message}");
        let mut bad = read(MEAN);
        // triangle 1, corner 2, y := NaN
        let at = STL_HEADER_BYTES + 12 + 12 + 4;
        bad[at..at + 4].copy_from_slice(&f32::NAN.to_le_bytes());
        let (file, message) =
            data_file(ShapeModel::from_stl(("nan.stl", &bad), &[]).expect_err("NaN"));
        assert_eq!(file, "nan.stl");
        // triangle 1's corner 2 is the file's vertex 1 (0-based)
        assert!(
            message.contains("vertex 1 ") && message.contains("not a finite"),
            "{message}"
        );
    }
}
