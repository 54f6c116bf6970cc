//! A cuff's soft-tissue rung built from its scene: the limb's cross-section at the cuff's
//! mid-height (skin from the limb surface, bones from the scene), meshed and condensed onto
//! the skin under the cuff, the cuff's cell columns placed on it.
//!
//! * Section: the skin as polar radii `r(θ, z₀)` about the limb axis at the height `z₀` of the
//!   cuff's middle row (any limb surface: analytic or scanned); each analytic bone's ellipse
//!   at `z₀`, or a scanned bone's section there as polar radii about its centre
//!   (`BoneMesh::section_at`). Bones the plane misses (a femur above a shank cuff) are left
//!   out. The stretch under the cuff is taken as prismatic (`ladder::soft_tissue` in
//!   `cuff-foundation` states the assumptions).
//! * Cells: column `c`'s middle-row cell at `P` (limb frame, at the pose the rung is built)
//!   with normal `N` faces the skin at `S = P + g N` (`g` the gap along `N`); its polar angle
//!   places it among the skin's hats, and the hats' loads act along `N`'s in-plane direction
//!   (the cuff's normal: frictionless contact pushes along it).
//! * Wavenumbers: sampled from 0 to the grid's axial Nyquist `π/Δz` ([`wavenumber_count`]).

use crate::error::TissueRungError;
use crate::scene::Scene;
use cuff_foundation::ladder::cuff_contact::{CuffContact, CuffSolveSettings};
use cuff_foundation::ladder::soft_tissue::basis::NodeBasis;
use cuff_foundation::ladder::soft_tissue::galerkin::axial_period_m;
use cuff_foundation::ladder::soft_tissue::galerkin::column_widths;
use cuff_foundation::ladder::soft_tissue::{mesh_settings, node_spacing_m};
use cuff_foundation::material::Layer;
use cuff_foundation::Fidelity;
use cuff_geometry::cuff_grid::CellGrid;
use cuff_geometry::limb::bones::BoneShape;
use cuff_geometry::pose::Pose;
use cuff_tissue::{
    midpoint_intervals, wavenumber_samples_on_bins, CellCompliance, DeepTissue, Factorised,
    MidPlaneField, Outline, SkinCell, SkinHats, TissueSection,
};
use std::f64::consts::TAU;
use std::sync::Arc;

/// Polar radii the skin's outline is sampled at.
const SKIN_RADII: usize = 256;
/// Polar radii a scanned bone's section is sampled at.
const BONE_RADII: usize = 128;
/// Hats kept beyond the cells' span on either side (so that cells' intervals lie inside).
const HAT_MARGIN: usize = 4;

/// Sampled axial wavenumbers at each fidelity: the grid's first bins exactly, then equally in
/// `ln(1 + kR)` to the axial Nyquist of the rung's nodes (the interpolation in `k` between
/// them is checked against direct solves in `crates/tissue/tests/interpolation.rs`).
pub fn wavenumber_count(fidelity: Fidelity) -> usize {
    match fidelity {
        Fidelity::Fast => 10,
        Fidelity::Balanced => 14,
        Fidelity::Reference => 20,
    }
}

/// The skin and bone outlines of `scene`'s limb at height `z` \[m\] (limb frame).
pub fn section_outlines(scene: &Scene, z: f64) -> Result<(Outline, Vec<Outline>), TissueRungError> {
    let radii: Vec<f64> = (0..SKIN_RADII)
        .map(|i| {
            scene
                .limb
                .radius_at(TAU * i as f64 / SKIN_RADII as f64, z)
                .r_m
        })
        .collect();
    let skin = Outline::Polar {
        centre_m: [0.0, 0.0],
        radii_m: radii,
    };
    let mut bones = Vec::with_capacity(scene.bones.len());
    for b in &scene.bones {
        match b {
            BoneShape::Sections(bone) => {
                let s = bone.section_at(z);
                bones.push(Outline::Ellipse {
                    centre_m: [s.centre_m.x, s.centre_m.y],
                    semi_axes_m: [s.a_m, s.b_m],
                });
            }
            BoneShape::Mesh(m) if !m.spans(z) => {}
            BoneShape::Mesh(m) => {
                let (c, radii) =
                    m.section_at(z, BONE_RADII)
                        .ok_or_else(|| TissueRungError::BoneSection {
                            bone: m.name.clone(),
                            height_mm: z * 1e3,
                        })?;
                bones.push(Outline::Polar {
                    centre_m: [c.x, c.y],
                    radii_m: radii,
                });
            }
        }
    }
    Ok((skin, bones))
}

/// A cell column on the skin: its polar angle \[rad\] and the in-plane unit direction of the
/// cuff's normal there.
type Column = (f64, [f64; 2]);

/// Where each cell column of `grid` meets the skin at `pose`: (polar angle, in-plane unit
/// direction of the cuff's normal), and the height of the middle row. A column whose normal
/// misses the skin (a wrap edge beyond a thin limb's flank) cannot touch it: it is placed on
/// the skin by extending its neighbours' angular spacing (its overlap keeps it out of contact).
fn columns_on_skin(
    scene: &Scene,
    grid: &CellGrid,
    pose: &Pose,
) -> Result<(Vec<Column>, f64), TissueRungError> {
    let row = grid.n_axial / 2;
    let mut hits: Vec<Option<f64>> = Vec::with_capacity(grid.n_arc);
    let mut dirs = Vec::with_capacity(grid.n_arc);
    let (mut z_sum, mut n_hit) = (0.0, 0usize);
    for c in &grid.cells[row * grid.n_arc..(row + 1) * grid.n_arc] {
        let p = pose.point_to_limb(&c.centre);
        let n = pose.dir_to_limb(&c.normal);
        let d = (n.x * n.x + n.y * n.y).sqrt();
        if d < 1e-6 {
            return Err(TissueRungError::NormalAlongAxis { column: dirs.len() });
        }
        dirs.push([n.x / d, n.y / d]);
        hits.push(scene.limb.ray_gap(&p, &n).map(|g| {
            let s = p + n * g.gap_m;
            z_sum += s.z;
            n_hit += 1;
            s.y.atan2(s.x)
        }));
    }
    let facing = hits.iter().filter(|h| h.is_some()).count();
    let theta = fill_missed(&mut hits).ok_or(TissueRungError::ColumnsOffSkin {
        facing,
        columns: grid.n_arc,
    })?;
    Ok((theta.into_iter().zip(dirs).collect(), z_sum / n_hit as f64))
}

/// The columns' polar angles unwrapped so that neighbours differ by less than π, the missed
/// ones (`None`) extended from the nearest two hits' spacing; `None` with fewer than two hits.
fn fill_missed(hits: &mut [Option<f64>]) -> Option<Vec<f64>> {
    let idx: Vec<usize> = (0..hits.len()).filter(|&i| hits[i].is_some()).collect();
    if idx.len() < 2 {
        return None;
    }
    // unwrap the hits in order
    for w in idx.windows(2) {
        let (prev, mut cur) = (hits[w[0]]?, hits[w[1]]?);
        while cur - prev > std::f64::consts::PI {
            cur -= TAU;
        }
        while cur - prev < -std::f64::consts::PI {
            cur += TAU;
        }
        hits[w[1]] = Some(cur);
    }
    let (first, last) = (idx[0], idx[idx.len() - 1]);
    let step_lo = (hits[idx[1]]? - hits[first]?) / (idx[1] - first) as f64;
    let k = idx.len() - 2;
    let step_hi = (hits[last]? - hits[idx[k]]?) / (last - idx[k]) as f64;
    let mut out = vec![0.0; hits.len()];
    let mut prev_hit = first;
    for (i, o) in out.iter_mut().enumerate() {
        *o = match hits[i] {
            Some(t) => {
                prev_hit = i;
                t
            }
            None if i < first => hits[first]? - step_lo * (first - i) as f64,
            None if i > last => hits[last]? + step_hi * (i - last) as f64,
            None => {
                // inside the wrap: between the hits either side
                let next = idx.iter().copied().find(|&j| j > i)?;
                let (a, b) = (hits[prev_hit]?, hits[next]?);
                a + (b - a) * (i - prev_hit) as f64 / (next - prev_hit) as f64
            }
        };
    }
    Some(out)
}

/// A cuff's cross-section, meshed and factorised at its wavenumbers: what a rung rebuilt at
/// another pose of the same cuff reuses.
#[derive(Clone)]
pub struct PreparedSection {
    section: Arc<TissueSection>,
    facts: Arc<Vec<Factorised>>,
    wavenumbers_per_m: Vec<f64>,
    r_skin_m: f64,
    /// The height of the cross-section \[m\] (limb frame).
    pub z_m: f64,
}

/// The cross-section of `scene`'s limb at `z0`, meshed and factorised at the wavenumbers of
/// `grid` with nodes `spacing` cells apart along the axis.
fn prepare_section(
    scene: &Scene,
    grid: &CellGrid,
    spacing_axial: usize,
    z0: f64,
) -> Result<PreparedSection, TissueRungError> {
    let tissue = scene
        .soft_tissue
        .as_ref()
        .ok_or(TissueRungError::NoSoftTissue)?;
    let (skin, bones) = section_outlines(scene, z0)?;
    let section = TissueSection::new(
        &skin,
        &bones,
        tissue.material,
        &mesh_settings(scene.fidelity),
    )
    .map_err(at_height(z0))?;
    let r_skin = skin.perimeter_m() / TAU;
    let period = axial_period_m(min_period_m(grid, r_skin), grid.d_axial_m, grid.n_axial);
    let ks = wavenumber_samples_on_bins(
        period,
        r_skin,
        std::f64::consts::PI / (grid.d_axial_m * spacing_axial as f64),
        wavenumber_count(scene.fidelity),
    );
    let facts = section.factorise_all(&ks).map_err(at_height(z0))?;
    Ok(PreparedSection {
        section: Arc::new(section),
        facts: Arc::new(facts),
        wavenumbers_per_m: ks,
        r_skin_m: r_skin,
        z_m: z0,
    })
}

/// A tissue-crate failure of the section at height `z` \[m\].
fn at_height(z: f64) -> impl Fn(cuff_tissue::TissueError) -> TissueRungError {
    move |source| TissueRungError::Section {
        height_mm: z * 1e3,
        source,
    }
}

/// The shortest axial period the rung's limb repeats at \[m\]: the cuff's width plus four
/// skin radii, so that the repeats do not feel each other.
fn min_period_m(grid: &CellGrid, r_skin: f64) -> f64 {
    grid.d_axial_m * grid.n_axial as f64 + 4.0 * r_skin
}

/// The window of skin hats under the cells (with [`HAT_MARGIN`] on either side), the cells'
/// angles on the window's branch, and the cuff normal's in-plane direction at each hat.
type Window = (Vec<usize>, Vec<f64>, Vec<[f64; 2]>);

fn window_under(hats: &SkinHats, cols: &[Column]) -> Result<Window, TissueRungError> {
    let first = hats.angles_rad[0];
    // the cells' angles on the hats' branch
    let on_branch = |t: f64| first + (t - first).rem_euclid(TAU);
    let mut theta: Vec<f64> = cols.iter().map(|c| c.0).collect();
    let shift = on_branch(theta[0]) - theta[0];
    theta.iter_mut().for_each(|t| *t += shift);
    let (lo, hi) = theta
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &t| {
            (l.min(t), h.max(t))
        });
    let n_hat = hats.angles_rad.len();
    // hats as a window that may wrap past the first: index on a doubled circle
    let ang = |j: usize| hats.angles_rad[j % n_hat] + TAU * (j / n_hat) as f64;
    let start = (0..2 * n_hat)
        .find(|&j| ang(j) >= lo)
        .unwrap_or(0)
        .saturating_sub(HAT_MARGIN);
    let end =
        ((0..2 * n_hat).rev().find(|&j| ang(j) <= hi).unwrap_or(0) + HAT_MARGIN).min(2 * n_hat - 1);
    if end - start + 1 > n_hat {
        return Err(TissueRungError::WrapsWholeLimb);
    }
    // the window of hats in order round the skin, and the cells on its first hat's branch
    let window: Vec<usize> = (start..=end).map(|j| j % n_hat).collect();
    let to_window = TAU * (start / n_hat) as f64;
    theta.iter_mut().for_each(|t| *t -= to_window);
    let dirs: Vec<[f64; 2]> = (start..=end)
        .map(|j| {
            let a = ang(j) - to_window;
            let k = theta
                .iter()
                .enumerate()
                .min_by(|x, y| (x.1 - a).abs().total_cmp(&(y.1 - a).abs()))
                .map_or(0, |x| x.0);
            cols[k].1
        })
        .collect();
    Ok((window, theta, dirs))
}

/// The load vector of each arc node (free dofs, sparse): `Σ_i ψ(i) w_i b_i`, `b_i` the load of
/// a unit force per length spread over cell column `i` (`transfer` onto the window's hat loads
/// `loads`), `w_i` its width.
fn node_loads(
    arc: &NodeBasis,
    widths: &[f64],
    transfer: &[Vec<(usize, f64)>],
    loads: &[Vec<f64>],
    n_free: usize,
) -> Vec<Vec<(usize, f64)>> {
    let mut dense = vec![vec![0.0; n_free]; arc.nodes];
    for (i, w) in arc.weights.iter().enumerate() {
        for &(node, v) in w.iter().filter(|(_, v)| *v != 0.0) {
            for &(j, t) in &transfer[i] {
                let s = v * widths[i] * t;
                for (x, y) in dense[node].iter_mut().zip(&loads[j]) {
                    *x += s * y;
                }
            }
        }
    }
    dense
        .into_iter()
        .map(|d| {
            d.into_iter()
                .enumerate()
                .filter(|(_, v)| *v != 0.0)
                .collect()
        })
        .collect()
}

/// The soft-tissue contact of a cuff (grid `grid`, foam `layers`) at `pose` (module docs);
/// `prepared` a cross-section of this cuff already meshed and factorised (a rebuild at another
/// pose), else it is prepared here.
pub(crate) fn tissue_contact(
    scene: &Scene,
    grid: &CellGrid,
    layers: &[Layer],
    pose: &Pose,
    (settings, prepared): (CuffSolveSettings, Option<PreparedSection>),
) -> Result<(CuffContact, CuffTissue), TissueRungError> {
    let (cols, z0) = columns_on_skin(scene, grid, pose)?;
    let spacing = node_spacing(grid, scene.fidelity);
    let prepared = match prepared {
        Some(p) => p,
        None => prepare_section(scene, grid, spacing.1, z0)?,
    };
    let section = &prepared.section;
    let hats = section.skin_hats();
    let (window, theta, dirs) = window_under(&hats, &cols)?;
    let transfer =
        cuff_tissue::transfer(&window, &hats, &skin_cells(&theta)).map_err(at_height(z0))?;
    let loads: Vec<Vec<f64>> = window
        .iter()
        .zip(&dirs)
        .map(|(&h, &d)| section.hat_load_along(h, Some(d)))
        .collect();
    let areas: Vec<f64> = grid.cells.iter().map(|c| c.area_m2).collect();
    let arc = NodeBasis::new(grid.n_arc, spacing.0);
    let widths = column_widths(&areas, (grid.n_arc, grid.n_axial), grid.d_axial_m);
    let nodes = node_loads(&arc, &widths, &transfer, &loads, section.n_free());
    let cc = CellCompliance::from_samples(
        prepared.wavenumbers_per_m.clone(),
        prepared.r_skin_m,
        arc.nodes,
        section.condensed(&prepared.facts, &nodes),
    )
    .map_err(at_height(z0))?;
    let contact = CuffContact::soft_tissue(
        layers,
        &cc,
        (grid.n_arc, grid.n_axial, grid.d_axial_m),
        spacing,
        &areas,
        min_period_m(grid, prepared.r_skin_m),
        settings,
    )?;
    let period_m = contact.tissue_period_m().unwrap_or(f64::NAN);
    Ok((
        contact,
        CuffTissue {
            prepared,
            loads,
            compliance: cc,
            transfer,
            d_axial_m: grid.d_axial_m,
            period_m,
        },
    ))
}

/// What a cuff's soft-tissue rung was built from, kept to read the tissue's own answers at
/// the end ([`CuffTissue::deep_tissue`]) and to rebuild the rung at another pose.
pub struct CuffTissue {
    prepared: PreparedSection,
    /// The window's hat loads along the cuff's normal (free dofs).
    loads: Vec<Vec<f64>>,
    /// The compliance on the arc nodes (its wavenumbers and interpolation weights).
    compliance: CellCompliance,
    transfer: Vec<Vec<(usize, f64)>>,
    d_axial_m: f64,
    period_m: f64,
}

impl CuffTissue {
    /// The bone pressure and the largest compressive strain at the cuff's mid-plane under the
    /// pressures `pressures_pa` on cells of areas `areas_m2` (grid order): the cell forces'
    /// cosine and sine sums over the axial wavenumbers of the rung's period, moved onto the
    /// sampled wavenumbers by the same interpolation weights as the compliance, one solve per
    /// sample and part (`cuff_tissue::field`).
    pub fn deep_tissue(&self, pressures_pa: &[f64], areas_m2: &[f64]) -> DeepTissue {
        let n_cols = self.transfer.len();
        let rows = pressures_pa.len() / n_cols.max(1);
        let dzb = self.d_axial_m;
        let force: Vec<f64> = pressures_pa
            .iter()
            .zip(areas_m2)
            .map(|(p, a)| p * a)
            .collect();
        let n_fft = (self.period_m / dzb).round() as usize;
        let ns = self.compliance.wavenumbers_per_m.len();
        let (mut cos_w, mut sin_w) = (vec![vec![0.0; n_cols]; ns], vec![vec![0.0; n_cols]; ns]);
        let z0 = 0.5 * rows as f64 * dzb;
        for m in 0..=n_fft / 2 {
            let k = TAU * m as f64 / self.period_m;
            let x = 0.5 * k * dzb;
            let sinc = if x.abs() < 1e-8 { 1.0 } else { x.sin() / x };
            let f = if m == 0 || 2 * m == n_fft { 1.0 } else { 2.0 } * sinc / self.period_m;
            let weights = self.compliance.weights(k);
            for d in 0..n_cols {
                let (mut c, mut s) = (0.0, 0.0);
                for b in 0..rows {
                    let phi = k * (z0 - (b as f64 + 0.5) * dzb);
                    c += force[b * n_cols + d] * phi.cos();
                    s += force[b * n_cols + d] * phi.sin();
                }
                for &(j, w) in &weights {
                    cos_w[j][d] += w * f * c;
                    sin_w[j][d] += w * f * s;
                }
            }
        }
        let section = &self.prepared.section;
        let mut modes = Vec::with_capacity(ns);
        for (j, &k) in self.compliance.wavenumbers_per_m.iter().enumerate() {
            let fact = &self.prepared.facts[j];
            let part = |w: &[f64]| {
                let mut f = vec![0.0; section.n_free()];
                for (d, &wd) in w.iter().enumerate() {
                    for &(i, t) in &self.transfer[d] {
                        for (x, y) in f.iter_mut().zip(&self.loads[i]) {
                            *x += wd * t * y;
                        }
                    }
                }
                section.nodal(&fact.solve(&f))
            };
            modes.push(MidPlaneField {
                wavenumber_per_m: k,
                cos_part: part(&cos_w[j]),
                sin_part: part(&sin_w[j]),
            });
        }
        section.deep_tissue(&modes)
    }

    /// The prepared cross-section, for a rebuild of this cuff's rung at another pose.
    pub fn prepared(&self) -> PreparedSection {
        self.prepared.clone()
    }

    /// The height of the cross-section \[m\] (limb frame).
    pub fn z_m(&self) -> f64 {
        self.prepared.z_m
    }
}

/// The rung's node spacing in cells (arc, axial): the fidelity's spacing in metres over the
/// grid's cell sizes, at least one cell.
fn node_spacing(grid: &CellGrid, fidelity: Fidelity) -> (usize, usize) {
    let (sa, sz) = node_spacing_m(fidelity);
    cuff_foundation::ladder::soft_tissue::grid::node_spacing(
        (grid.n_arc, grid.n_axial),
        (
            ((sa / grid.d_arc_m).round() as usize).max(1),
            ((sz / grid.d_axial_m).round() as usize).max(1),
        ),
    )
}

/// The cells' intervals between their neighbours' midpoints, in increasing order of angle
/// whichever way the grid runs round the limb.
fn skin_cells(theta: &[f64]) -> Vec<SkinCell> {
    midpoint_intervals(theta)
        .into_iter()
        .map(|(lo, hi)| SkinCell {
            theta_lo_rad: lo,
            theta_hi_rad: hi,
            cos_beta: 1.0,
        })
        .collect()
}

#[cfg(test)]
mod missed_columns {
    use super::fill_missed;

    /// Hits unwrapped across ±π; missed columns at both ends and inside extended from their
    /// neighbours' spacing; fewer than two hits refused.
    #[test]
    fn missed_columns_extend_their_neighbours_spacing() {
        let pi = std::f64::consts::PI;
        let mut hits = vec![
            None,
            Some(pi - 0.1),
            Some(pi - 0.05),
            None,
            Some(-pi + 0.05),
            None,
        ];
        let t = fill_missed(&mut hits).expect("two hits");
        let want = [pi - 0.15, pi - 0.1, pi - 0.05, pi, pi + 0.05, pi + 0.1];
        for (a, b) in t.iter().zip(want) {
            assert!((a - b).abs() < 1e-12, "{t:?}");
        }
        assert!(fill_missed(&mut [None, Some(0.1), None]).is_none());
    }
}
