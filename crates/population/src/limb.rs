//! Limb `i` of a population: its draw (a pure function of the seed and `i`) and the design's
//! scene on it.
//!
//! **Anthropometric.** A group is picked by its share; independent standard normals truncated
//! at `±c` are correlated by the group's Cholesky factor, `z = L u`, and the girth at station
//! `k` is `C_k = μ_k + σ_k z_k`; the ellipticity is `e = μ_e + σ_e u_e`. The design's limb is then
//! mapped section by section: at height `z` the cross-section is scaled by
//! `x → k_x x, y → k_y y` with `k_x = g c √e`, `k_y = g c / √e`, where `g(z)` interpolates
//! `C_k / P_d(z_k)` linearly between stations (constant beyond) and `c` restores the perimeter
//! `g P_d` that the aspect change alters (Ramanujan's ellipse perimeter). Sections are added at
//! the stations, so the limb's girth there is the drawn one; bones are mapped with their section.
//!
//! **Shape model.** Scores `a_k` are truncated standard normals, the tibia length `L` uniform in
//! its range; the skin and bones are the model's mesh at `a` × `L` (mm). The design's positions
//! (crop, cuffs, load points, pivot) scale by `s = L / L_design`, and its axis is replaced by the
//! population's two points × `s`: a cuff keeps its place relative to the knee (the
//! normalised mesh's origin) as the exoskeleton's shank link is adjusted to the user.

use crate::draw::LimbRng;
use crate::error::PopulationError;
use crate::model::{Anthropometric, Model, Population, ShapeLimbs};
use cuff_strap::scene::{AxisFile, BoneFile, LimbFile, SceneFile, SectionFile, UnitsFile};

/// What was drawn for one limb.
#[derive(Debug, Clone, PartialEq)]
pub struct Draw {
    /// Its index in the population, from 0.
    pub index: usize,
    /// Its group (`"shape model"` for a shape model).
    pub group: String,
    /// The drawn parameters, named with their units (`girth_z285_mm`, `mode_1_sd`).
    pub parameters: Vec<(String, f64)>,
    /// The same, as the model uses them.
    pub kind: DrawKind,
}

/// The model's own numbers of a draw.
#[derive(Debug, Clone, PartialEq)]
pub enum DrawKind {
    /// Girths (m) at the stations (m), and the ellipticity factor.
    Girths {
        /// Stations (m).
        axial_m: Vec<f64>,
        /// Girths there (m).
        girth_m: Vec<f64>,
        /// The ellipticity factor.
        ellipticity: f64,
    },
    /// Mode scores (SD) and the tibia length (m).
    Shape {
        /// One score per mode.
        scores: Vec<f64>,
        /// The tibia length (m).
        tibia_m: f64,
    },
}

/// A limb ready to carry any variant of a design (the design's limb block mapped once): its
/// limb block, the scale of the design's positions, and its mesh.
#[derive(Debug, Clone)]
pub struct PreparedLimb {
    /// The limb block every variant gets.
    pub limb: LimbFile,
    /// The factor on the design's axial positions (1 for an anthropometric limb).
    pub scale: f64,
    /// The mesh `limb` names, with its bytes (a shape model's).
    pub mesh: Option<(String, Vec<u8>)>,
}

impl PreparedLimb {
    /// `design` (a variant of the design it was prepared from) on this limb: the limb block
    /// replaced, positions scaled, no gait sequence.
    pub fn apply(&self, design: &SceneFile) -> SceneFile {
        let mut scene = design.clone();
        scene.gait = None;
        scene.limb = self.limb.clone();
        place(&mut scene, self.scale);
        scene
    }
}

/// Scale a scene's axial positions (cuffs, load points, the pivot) by `s`.
fn place(scene: &mut SceneFile, s: f64) {
    if s == 1.0 {
        return;
    }
    for c in &mut scene.cuffs {
        c.axial_mm *= s;
    }
    for lc in &mut scene.load_cases {
        if let Some(p) = &mut lc.at_mm {
            *p = (p.0 * s, p.1 * s, p.2 * s);
        }
    }
    if let Some(p) = &mut scene.pivot_mm {
        *p = (p.0 * s, p.1 * s, p.2 * s);
    }
}

impl Population {
    /// The parameter names of every draw, in order (the per-limb table's columns).
    pub fn parameter_names(&self) -> Vec<String> {
        match &self.model {
            Model::Anthropometric(a) => {
                let mut n: Vec<String> = a.groups[0]
                    .axial_m
                    .iter()
                    .map(|z| format!("girth_z{}_mm", fmt_mm(*z)))
                    .collect();
                n.push("ellipticity".into());
                n
            }
            Model::ShapeModel(s) => {
                let mut n: Vec<String> =
                    s.names.iter().map(|m| format!("{}_sd", slug(m))).collect();
                n.push("tibia_length_mm".into());
                n
            }
        }
    }

    /// Draw limb `index` (`< self.limbs`, else the draw of that index all the same).
    pub fn draw(&self, index: usize) -> Draw {
        let mut rng = LimbRng::new(self.seed, index);
        match &self.model {
            Model::Anthropometric(a) => draw_girths(a, index, &mut rng),
            Model::ShapeModel(s) => draw_shape(s, index, &mut rng),
        }
    }

    /// Limb `draw` prepared for variants of `design` (whose limb block they all share).
    pub fn prepare(
        &self,
        design: &SceneFile,
        design_name: &str,
        draw: &Draw,
    ) -> Result<PreparedLimb, PopulationError> {
        match (&self.model, &draw.kind, &design.limb) {
            (
                Model::Anthropometric(_),
                DrawKind::Girths {
                    axial_m,
                    girth_m,
                    ellipticity,
                },
                LimbFile::Limb {
                    length_mm,
                    sections,
                    tissue,
                    bones,
                },
            ) => {
                let map = SectionMap::new(sections, axial_m, girth_m, *ellipticity);
                Ok(PreparedLimb {
                    limb: LimbFile::Limb {
                        length_mm: *length_mm,
                        sections: map.sections(sections),
                        tissue: tissue.clone(),
                        bones: bones.iter().map(|b| map.bone(b)).collect(),
                    },
                    scale: 1.0,
                    mesh: None,
                })
            }
            (
                Model::ShapeModel(s),
                DrawKind::Shape { scores, tibia_m },
                limb @ LimbFile::Scan { .. },
            ) => Ok(shape_limb(s, limb.clone(), draw.index, scores, *tibia_m)),
            (Model::Anthropometric(_), _, _) => Err(PopulationError::Design {
                design: design_name.to_string(),
                message: "an Anthropometric population scales the design's own analytic limb: \
                          the design needs `limb: Limb(..)`, not a scan"
                    .into(),
            }),
            _ => Err(PopulationError::Design {
                design: design_name.to_string(),
                message: "a ShapeModel population replaces a scanned limb's mesh: the design \
                          needs `limb: Scan(..)` (e.g. designs/openlimb-generic.ron)"
                    .into(),
            }),
        }
    }
}

fn fmt_mm(z_m: f64) -> String {
    let mm = z_m * 1e3;
    if (mm - mm.round()).abs() < 1e-9 {
        format!("{}", mm.round() as i64)
    } else {
        format!("{mm}")
    }
}

/// A name as a column name: lower case, anything but letters and digits an underscore.
fn slug(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect()
}

fn draw_girths(a: &Anthropometric, index: usize, rng: &mut LimbRng) -> Draw {
    let u = rng.uniform();
    let mut acc = 0.0;
    let mut gi = a.groups.len() - 1;
    for (k, g) in a.groups.iter().enumerate() {
        acc += g.share;
        if u < acc {
            gi = k;
            break;
        }
    }
    let g = &a.groups[gi];
    let n = g.axial_m.len();
    let u: Vec<f64> = (0..n)
        .map(|_| rng.truncated_normal(a.truncate_sd))
        .collect();
    let girth_m: Vec<f64> = (0..n)
        .map(|i| {
            let z: f64 = (0..=i).map(|j| g.chol[i][j] * u[j]).sum();
            g.mean_m[i] + g.sd_m[i] * z
        })
        .collect();
    let ellipticity = a.ellipticity.0 + a.ellipticity.1 * rng.truncated_normal(a.truncate_sd);
    let mut parameters: Vec<(String, f64)> = g
        .axial_m
        .iter()
        .zip(&girth_m)
        .map(|(z, c)| (format!("girth_z{}_mm", fmt_mm(*z)), c * 1e3))
        .collect();
    parameters.push(("ellipticity".into(), ellipticity));
    Draw {
        index,
        group: g.name.clone(),
        parameters,
        kind: DrawKind::Girths {
            axial_m: g.axial_m.clone(),
            girth_m,
            ellipticity,
        },
    }
}

fn draw_shape(s: &ShapeLimbs, index: usize, rng: &mut LimbRng) -> Draw {
    let scores: Vec<f64> = (0..s.names.len())
        .map(|_| rng.truncated_normal(s.truncate_sd))
        .collect();
    let tibia_m = s.tibia_m.0 + (s.tibia_m.1 - s.tibia_m.0) * rng.uniform();
    let mut parameters: Vec<(String, f64)> = s
        .names
        .iter()
        .zip(&scores)
        .map(|(n, a)| (format!("{}_sd", slug(n)), *a))
        .collect();
    parameters.push(("tibia_length_mm".into(), tibia_m * 1e3));
    Draw {
        index,
        group: "shape model".into(),
        parameters,
        kind: DrawKind::Shape { scores, tibia_m },
    }
}

/// Ramanujan's perimeter of an ellipse of semi-axes `a`, `b`:
/// `P ≈ π [3(a + b) − √((3a + b)(a + 3b))]` (exact for a circle, within 4·10⁻⁵ relative for
/// aspect ratios up to 3).
pub(crate) fn ellipse_perimeter(a: f64, b: f64) -> f64 {
    std::f64::consts::PI * (3.0 * (a + b) - ((3.0 * a + b) * (a + 3.0 * b)).sqrt())
}

/// Semi-axes `(x, y)` of a design section (mm).
fn semi_axes(s: &SectionFile) -> (f64, f64) {
    match (s.radius_mm, s.semi_axes_mm) {
        (Some(r), _) => (r, r),
        (None, Some(ab)) => ab,
        (None, None) => (0.0, 0.0),
    }
}

/// The design's section at height `z_mm`, linear between its sections (as the limb is).
fn design_at(sections: &[SectionFile], z_mm: f64) -> (f64, f64) {
    let Some(first) = sections.first() else {
        return (0.0, 0.0);
    };
    if z_mm <= first.axial_mm {
        return semi_axes(first);
    }
    for w in sections.windows(2) {
        if z_mm <= w[1].axial_mm {
            let t = (z_mm - w[0].axial_mm) / (w[1].axial_mm - w[0].axial_mm).max(1e-12);
            let (a0, b0) = semi_axes(&w[0]);
            let (a1, b1) = semi_axes(&w[1]);
            return (a0 + t * (a1 - a0), b0 + t * (b1 - b0));
        }
    }
    sections.last().map_or((0.0, 0.0), semi_axes)
}

/// The cross-section map of an anthropometric limb (module docs).
struct SectionMap<'a> {
    stations_mm: Vec<f64>,
    ratio: Vec<f64>,
    ellipticity: f64,
    sections: &'a [SectionFile],
}

impl<'a> SectionMap<'a> {
    fn new(sections: &'a [SectionFile], axial_m: &[f64], girth_m: &[f64], e: f64) -> Self {
        let stations_mm: Vec<f64> = axial_m.iter().map(|z| z * 1e3).collect();
        let ratio = stations_mm
            .iter()
            .zip(girth_m)
            .map(|(&z, &c)| {
                let (a, b) = design_at(sections, z);
                c * 1e3 / ellipse_perimeter(a, b).max(1e-9)
            })
            .collect();
        SectionMap {
            stations_mm,
            ratio,
            ellipticity: e,
            sections,
        }
    }

    /// `g(z)`: the girth ratio, linear between stations, constant beyond.
    fn g(&self, z_mm: f64) -> f64 {
        let (s, r) = (&self.stations_mm, &self.ratio);
        if z_mm <= s[0] {
            return r[0];
        }
        for k in 1..s.len() {
            if z_mm <= s[k] {
                let t = (z_mm - s[k - 1]) / (s[k] - s[k - 1]);
                return r[k - 1] + t * (r[k] - r[k - 1]);
            }
        }
        r[r.len() - 1]
    }

    /// `(k_x, k_y)` at height `z_mm`.
    fn scale(&self, z_mm: f64) -> (f64, f64) {
        let (a, b) = design_at(self.sections, z_mm);
        let g = self.g(z_mm);
        let (sx, sy) = (self.ellipticity.sqrt(), 1.0 / self.ellipticity.sqrt());
        let p = ellipse_perimeter(a * sx, b * sy);
        let c = if p > 0.0 {
            ellipse_perimeter(a, b) / p
        } else {
            1.0
        };
        (g * c * sx, g * c * sy)
    }

    /// The mapped sections: at the design's heights and at the stations inside its span.
    fn sections(&self, design: &[SectionFile]) -> Vec<SectionFile> {
        let mut z: Vec<f64> = design.iter().map(|s| s.axial_mm).collect();
        let (Some(&lo), Some(&hi)) = (z.first(), z.last()) else {
            return Vec::new();
        };
        for &s in &self.stations_mm {
            if s > lo && s < hi && !z.iter().any(|&d| (d - s).abs() < 1e-9) {
                z.push(s);
            }
        }
        z.sort_by(f64::total_cmp);
        z.iter()
            .map(|&zm| {
                let (a, b) = design_at(design, zm);
                let (kx, ky) = self.scale(zm);
                let (na, nb) = (a * kx, b * ky);
                let circle = (na - nb).abs() <= 1e-12 * na.abs().max(1.0);
                SectionFile {
                    axial_mm: zm,
                    radius_mm: circle.then_some(na),
                    semi_axes_mm: (!circle).then_some((na, nb)),
                }
            })
            .collect()
    }

    /// A bone mapped with the sections it lies in.
    fn bone(&self, b: &BoneFile) -> BoneFile {
        let mut out = b.clone();
        for s in &mut out.sections {
            let (kx, ky) = self.scale(s.axial_mm);
            s.centre_mm = (s.centre_mm.0 * kx, s.centre_mm.1 * ky);
            match (s.radius_mm, s.semi_axes_mm) {
                (Some(r), _) if (kx - ky).abs() < 1e-12 => s.radius_mm = Some(r * kx),
                (Some(r), _) => {
                    s.radius_mm = None;
                    s.semi_axes_mm = Some((r * kx, r * ky));
                }
                (None, Some((a, bb))) => s.semi_axes_mm = Some((a * kx, bb * ky)),
                (None, None) => {}
            }
        }
        out
    }
}

/// The design's scan limb block on a shape-model limb (module docs).
fn shape_limb(
    s: &ShapeLimbs,
    mut limb: LimbFile,
    index: usize,
    scores: &[f64],
    tibia_m: f64,
) -> PreparedLimb {
    let scale = tibia_m / s.design_tibia_m;
    let mm = |p: [f64; 3]| (p[0] * 1e3 * scale, p[1] * 1e3 * scale, p[2] * 1e3 * scale);
    let (a, b) = (mm(s.axis_m.0), mm(s.axis_m.1));
    let name = format!("population-limb-{index:05}.stl");
    let stl = s.shape.stl_bytes(scores, tibia_m * 1e3);
    let heights = height_range(&s.shape.corners(scores), tibia_m * 1e3, a, b);
    if let LimbFile::Scan {
        file,
        units,
        scale: file_scale,
        axis,
        crop_mm,
        ..
    } = &mut limb
    {
        *file = name.clone();
        *units = UnitsFile::Mm;
        *file_scale = None;
        *axis = AxisFile::Landmarks {
            distal_mm: a,
            proximal_mm: b,
        };
        if let Some((from, to)) = s.crop_m {
            *crop_mm = Some((from * 1e3, to * 1e3));
        }
        if let Some((from, to)) = crop_mm {
            *crop_mm = Some((
                (*from * scale).max(heights.0 + TIP_MARGIN_MM),
                (*to * scale).min(heights.1 - CUT_MARGIN_MM),
            ));
        }
    }
    PreparedLimb {
        limb,
        scale,
        mesh: Some((name, stl)),
    }
}

/// How far a shape-model limb's crop keeps above its distal tip (mm): clear of the rounded
/// cap, where the skin is not star-shaped about the axis (the shipped design crops 20 mm above
/// the mean's tip). A cuff below it on a short limb does not fit, and says so.
pub(crate) const TIP_MARGIN_MM: f64 = 20.0;
/// How far the crop keeps below the skin's proximal end (mm).
pub(crate) const CUT_MARGIN_MM: f64 = 1.0;

/// The lowest and highest heights (mm) of the mesh's corners (normalised × `size_mm`) along
/// the axis from `a` towards `b`.
fn height_range(
    corners: &[[f64; 3]],
    size_mm: f64,
    a: (f64, f64, f64),
    b: (f64, f64, f64),
) -> (f64, f64) {
    let d = (b.0 - a.0, b.1 - a.1, b.2 - a.2);
    let len = (d.0 * d.0 + d.1 * d.1 + d.2 * d.2).sqrt().max(1e-12);
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for p in corners {
        let h = ((p[0] * size_mm - a.0) * d.0
            + (p[1] * size_mm - a.1) * d.1
            + (p[2] * size_mm - a.2) * d.2)
            / len;
        lo = lo.min(h);
        hi = hi.max(h);
    }
    (lo, hi)
}
