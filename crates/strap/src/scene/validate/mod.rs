//! Validation: the raw file structs ([`super::file`], mm/kPa/degrees) → the SI scene
//! ([`super::spec`]). This is the only place units convert, and the only place input is
//! checked: every number is finite and within a physical range (below), every name resolves,
//! every sensor lies on its cuff. Nothing downstream indexes, divides or takes a root of a value
//! that has not passed here.
//!
//! The stages, in the order the data needs them, each a function of its own:
//! `limb::validate_limb` (with its tissue: a layer without bones, the material between skin
//! and bones with them) → `cuff::validate_cuff` (its foam in `layer`, a conforming shell in
//! `cuff::conforming`) →
//! `strap::validate_strap` → `settings::validate_pose_settings` →
//! `load_case::validate_load_case` → `settings::validate_spring_curves` →
//! `sensor::validate_sensor` (against the cuff's cell grid).
//!
//! ## Ranges
//! Generous on purpose: a range rejects a typo (a limb radius of 1 km, a strap stiffness of
//! 10⁹ N, a foam modulus of 10¹⁵ kPa), never a design. Every shipped design and test scene lies
//! well inside. A message gives the field, the value and the range.
//!
//! Every length has the floor 0.001 mm (1 µm): a positive length as small as `5e-324` mm becomes
//! 0 m in SI and left a cuff with a zero-width grid.
//!
//! | field | range | why this bound |
//! |---|---|---|
//! | `limb.length_mm` | [0.001, 3000] mm | a whole human leg is about 1 m |
//! | `limb.sections[i].radius_mm`, `semi_axes_mm` | [0.001, 500] mm | the largest thighs (circumference ≈ 1 m) have r ≈ 160 mm; 10³⁰⁸ mm panicked in the limb's interpolation |
//! | `limb.sections[i].axial_mm` | [0, length] | on the segment, increasing |
//! | `cuffs[i].width_mm` | [0.001, 3000] mm, and on the segment | a cuff no longer than a limb |
//! | `cuffs[i].axial_mm` | the cuff within [0, length] | on the segment |
//! | `cuffs[i].shell_radius_mm` | [0.001, 10 000] mm, above the foam thickness | 10 m is a flat plate over any cuff width |
//! | `cuffs[i].shell_thickness_mm` | [0.001, 100] mm | a shell wall, not a block |
//! | `cuffs[i].wrap_angle_deg` | [1, 360) degrees | a shell open on one side; 0.0002° left the residual NaN |
//! | `cuffs[i].facing_angle_deg` | [−720, 720] degrees | any direction, written either way round; beyond two turns is a typo |
//! | `cuffs[i].standoff_mm` | [−100, 100] mm | a clearance or preload of the order of the foam, not of the limb |
//! | `cuffs[i].shell_radius_mm` or `cuffs[i].shape` | exactly one of them | a circular-arc shell or a conforming one |
//! | `cuffs[i].shape.standoff_mm` | [−100, 100] mm, above −(foam thickness) | as `standoff_mm`; deeper and the shell would stand in the skin |
//! | `cuffs[i].shape.relief` | at most 256 reliefs | a bounded list; an orthotist rectifies a handful of places |
//! | `cuffs[i].shape.relief[k].arc_deg`, `axial_mm` | within ±wrap/2 degrees, ±width/2 mm | the relief's centre lies on the shell |
//! | `cuffs[i].shape.relief[k].radius_mm` | [0.001, 1000] mm | a bump, not a second limb |
//! | `cuffs[i].shape.relief[k].depth_mm` | [−100, 100] mm, standoff + min(depth, 0) above −(foam thickness) | a loaded relief pressing deeper than the foam would put the shell in the skin |
//! | `cuffs[i].shape.relief[k].at` | `Bone(name)` of the limb (a scan body also as `"body k"`) or `ThinnestTissue`; the limb has bones; instead of `arc_deg` | the centre is found where the tissue over the bone is thinnest under the wrap |
//! | `cuffs[i].shape.reduction[k]`: `side` or `arc_deg`, `span_deg`, `taper_deg` | one of side/arc_deg (arc in ±180°), span (0, 360], taper [1, min(span, 360 − span)] degrees; the sector reaches onto the wrap | a C¹ blend round the arc (`docs/rectification.md`) |
//! | `cuffs[i].shape.reduction[k]`: `band` or `axial_from_mm`/`axial_to_mm`, `taper_mm` | one of them; ends within ±width/2, from < to; taper [0.001, band length] mm | the band lies on the cuff |
//! | `cuffs[i].shape.reduction[k].depth_mm` | [−100, 100] mm | then the press-in check |
//! | `cuffs[i].shape.wrap_flare_mm`, `wrap_flare_length_mm` | [0, 50] mm; [0.001, 1000] mm and ≤ half the wrap's arc | the wrap edges roll over the shell |
//! | the rectified surface (standoff + reliefs + reductions) | pressed in less than foam + tissue there; no fold of the shell's offset (radius of curvature ≥ foam + shell where a control bends it) | deeper puts the shell in the bone; a fold cannot be printed |
//! | `cuffs[i].edge_flare_mm` | [0, min(width/2, shell thickness)) mm | the shell's edge rolls round it |
//! | layer `thickness_mm` (foam, tissue, pad) | [0.001, 500] mm | thicker than any limb's radius |
//! | `limb.tissue.thickness_mm` | required without bones, refused with them | with bones the tissue's thickness is the skin-to-bone distance |
//! | layer `youngs_modulus_kpa` | [0.01, 10⁸] kPa | 10 Pa (softer than fat, ≈ 1 kPa) to 100 GPa (about steel) |
//! | layer `poisson` | [−0.99, 0.4999] | inside the stable (−1, 0.5); the ends make the constrained modulus `M = E(1−ν)/((1+ν)(1−2ν))` unbounded |
//! | `law: Table` `strain` / `stress_kpa` | (0, 1] / (0, 10⁸] kPa, ≤ 10 000 points | a compressive strain is below 1; stress as the modulus |
//! | `law` `densification_strain` / `stiffening` | (0, 1] / (0, 100) | the law's own check (`StressStrainLaw::validate`) |
//! | a floating clamp's `wrap_angle_deg` | its arc clear of its anchor's: `w_clamp ≤ 2Δφ − w_anchor` | the shells must not interpenetrate; a 200° clamp over a 180° shell kept the clamp solve from finishing |
//! | `straps[i].width_mm`, `pad.width_mm` | [0.001, 1000] mm | a band round a limb |
//! | `straps[i].tension_n` | [0, 5000] N | a hand pulls < 500 N, a ratchet a few kN |
//! | `straps[i].friction` | [0, 3] | dry friction coefficients are below 1–2 |
//! | `straps[i].axial_stiffness_n` | [1, 10⁵] N | textile webbing 25–50 mm wide has `EA` ≈ 10³–10⁵ N; 10⁹ N (a rigid band) kept a floating clamp's solve from finishing |
//! | `skin_friction` | (0, 3] | skin–textile 0.3–0.9 |
//! | `ramp_steps` | 1..=10 000 | a bounded ramp |
//! | `wear_time_h` | (0, 24] h | a day's wear; the deep-tissue threshold is at its 9 kPa plateau beyond about 2 h |
//! | `pivot_mm`, load `at_mm` | each coordinate in [−10 000, 10 000] mm | within a body's reach of the segment |
//! | load `force_n` | each component in [−10⁴, 10⁴] N | ten body weights |
//! | load `moment_nm` | each component in [−1000, 1000] N·m | joint moments in gait peak near 200 N·m |
//! | `spring_curves.points` | 5..=10 001 | an odd sweep through 0 |
//! | `spring_curves.range_mm` / `range_deg` | [0.001, 500] mm / (0, 90) degrees | a sweep past separation, not past the limb |
//! | `sensors[i].rows`, `cols` | 1..=1024 | larger than any Tekscan array |
//! | `sensors[i].row_spacing_mm`, `col_spacing_mm` | [0.001, 100] mm | a sensel pitch, not a sheet |
//! | `sensors[i].arc_mm`, `axial_mm` | [−10 000, 10 000] mm, and overlapping the foam | then the footprint check |
//! | `sensors[i].angle_deg` | [−720, 720] degrees | as the facing angle |
//! | `fidelity: Cells(arc, axial)` | 1..=200 000 each, ≤ 4 × 10⁶ cells in all | about 4 GB of memory (`SOLVE_PEAK_BYTES_PER_CELL`) |
//! | `straps[i].holding_n` | [0, 10⁴] N | below `tension_n` the band pays out from a gait's first step |
//! | `straps[i].payout_mm_per_s_per_n` | (0, 10⁶] mm/(s·N) | above it the law is rate-independent in practice |
//! | layer `viscous.modulus_ratio` / `relaxation_s` | [0, 1000] / (0, 10⁶] s | linear layers only |
//! | `gait.rate_hz` | [1, 10 000] Hz | a step per millisecond or slower; × period an integer |
//! | `gait` cycle period (last key `t_s`) | [0.01, 600] s | a stride is ~1 s; keys increase from 0 |
//! | `gait.cycles` | 1.., ≤ 10⁶ steps in all | bounded run time |
//! | gait key `force_n` / `moment_nm` | as a load case's | |

pub(crate) mod bones;
pub(crate) mod check;
pub(crate) mod cuff;
pub mod gait;
pub(crate) mod layer;
pub(crate) mod limb;
pub(crate) mod load_case;
pub mod scan;
pub(crate) mod sensor;
pub(crate) mod settings;
pub(crate) mod strap;

use super::file::SceneFile;
use super::spec::{Scene, SensorSpec, StrapSpec};
use crate::error::SceneError;
use check::{Bound, Check};
use cuff_geometry::cuff_grid::CuffSurface;

/// Default `EA` of a fastened strap (N per unit strain). **No source**: of the order of
/// 25–50 mm nylon webbing with hook-and-loop, engineering judgement; set it per strap.
pub const DEFAULT_STRAP_EA_N: f64 = 2000.0;
/// Default foam–skin friction coefficient: inside the skin–textile range 0.31–0.90 (static,
/// Temel et al., Tribol Lett 2022 70:1).
pub const DEFAULT_SKIN_FRICTION: f64 = 0.5;
/// Most cells along one direction of one cuff.
pub const MAX_CELLS_PER_DIRECTION: usize = 200_000;
/// Most cells in a whole scene (the memory cap): about 4 GB at [`SOLVE_PEAK_BYTES_PER_CELL`].
pub const MAX_CELLS_TOTAL: usize = 4_000_000;
/// Peak resident memory of `cuff run` per cell (bytes): the cells' geometry, their pressures
/// per load case, curve point and gait step, and the outputs. Measured on `h3-shank.ron` (seven
/// load cases, 81 spring-curve points, a 450-step gait cycle) with explicit cells: 217 MB at
/// 2.5 × 10⁵ cells, 838 MB at 10⁶ (179 s), about 830 bytes per cell; a one-cuff scene without
/// load cases takes about 200 (the CLI's `resources_cli` test measures it); rounded up.
pub const SOLVE_PEAK_BYTES_PER_CELL: u64 = 1000;

// The ranges of the table above, in the file's units.
/// The shortest length any scene field may have (mm): 1 µm, the smallest limb feature the
/// geometry accepts. A length written as `5e-324` is positive but turns into 0 m, and a cell
/// grid of zero width, at the conversion to SI.
pub(crate) const MIN_LENGTH_MM: f64 = 1e-3;
/// The narrowest wrap a shell may have (degrees): a 0.0002° shell left the equilibrium residual
/// NaN; one degree is already far narrower than any cuff.
pub(crate) const MIN_WRAP_DEG: f64 = 1.0;
pub(crate) const LIMB_LENGTH_MM: Bound = Bound::closed(MIN_LENGTH_MM, 3000.0, "mm");
pub(crate) const LIMB_RADIUS_MM: Bound = Bound::closed(MIN_LENGTH_MM, 500.0, "mm");
/// A bone's section: no smaller than the tissue mesh takes (`cuff_tissue::mesh::MIN_BONE_RADIUS_M`;
/// a 0.01 mm bone graded the mesh down to its size and ran for minutes).
pub(crate) const BONE_RADIUS_MM: Bound = Bound::closed(1.0, 500.0, "mm");
pub(crate) const CUFF_WIDTH_MM: Bound = Bound::closed(MIN_LENGTH_MM, 3000.0, "mm");
pub(crate) const SHELL_RADIUS_MM: Bound = Bound::closed(MIN_LENGTH_MM, 10_000.0, "mm");
pub(crate) const SHELL_THICKNESS_MM: Bound = Bound::closed(MIN_LENGTH_MM, 100.0, "mm");
pub(crate) const WRAP_ANGLE_DEG: Bound = Bound::right_open(MIN_WRAP_DEG, 360.0, "degrees");
pub(crate) const ANGLE_DEG: Bound = Bound::closed(-720.0, 720.0, "degrees");
pub(crate) const STANDOFF_MM: Bound = Bound::closed(-100.0, 100.0, "mm");
pub(crate) const RELIEF_RADIUS_MM: Bound = Bound::closed(MIN_LENGTH_MM, 1000.0, "mm");
pub(crate) const RELIEF_DEPTH_MM: Bound = Bound::closed(-100.0, 100.0, "mm");
/// Most reliefs on one conforming shell.
pub(crate) const MAX_RELIEFS: usize = 256;
pub(crate) const LAYER_THICKNESS_MM: Bound = Bound::closed(MIN_LENGTH_MM, 500.0, "mm");
pub(crate) const YOUNGS_MODULUS_KPA: Bound = Bound::closed(1e-2, 1e8, "kPa");
pub(crate) const POISSON: Bound = Bound::closed(-0.99, 0.4999, "");
pub(crate) const TABLE_STRAIN: Bound = Bound::positive(1.0, "");
pub(crate) const TABLE_STRESS_KPA: Bound = Bound::positive(1e8, "kPa");
/// Most points of a tabulated law.
pub(crate) const MAX_TABLE_POINTS: usize = 10_000;
pub(crate) const STRAP_WIDTH_MM: Bound = Bound::closed(MIN_LENGTH_MM, 1000.0, "mm");
pub(crate) const STRAP_TENSION_N: Bound = Bound::closed(0.0, 5000.0, "N");
pub(crate) const STRAP_FRICTION: Bound = Bound::closed(0.0, 3.0, "");
pub(crate) const STRAP_EA_N: Bound = Bound::closed(1.0, 1e5, "N");
pub(crate) const SKIN_FRICTION: Bound = Bound::positive(3.0, "");
pub(crate) const WEAR_TIME_H: Bound = Bound::positive(24.0, "h");
/// Default wear time (h): one hour, a session's wear; the deep-tissue-injury threshold is then
/// 32 kPa (Linder-Ganz et al. 2006, `docs/sources.md` §3). State the real wear time in the scene:
/// beyond about two hours the threshold falls to 9 kPa.
pub const DEFAULT_WEAR_TIME_H: f64 = 1.0;
pub(crate) const POSITION_MM: Bound = Bound::closed(-10_000.0, 10_000.0, "mm");
pub(crate) const FORCE_N: Bound = Bound::closed(-1e4, 1e4, "N");
pub(crate) const HOLDING_N: Bound = Bound::closed(0.0, 1e4, "N");
pub(crate) const PAYOUT_MM_PER_S_PER_N: Bound = Bound::positive(1e6, "mm/(s·N)");
pub(crate) const GAIT_RATE_HZ: Bound = Bound::closed(1.0, 10_000.0, "Hz");
pub(crate) const GAIT_PERIOD_S: Bound = Bound::closed(0.01, 600.0, "s");
/// Most steps a gait sequence may ask for (about 10⁶: 10 cycles of 100 s at 1 kHz).
pub(crate) const MAX_GAIT_STEPS: usize = 1_000_000;
/// Most keyframes a gait cycle may have.
pub(crate) const MAX_GAIT_KEYS: usize = 100_000;
pub(crate) const MOMENT_NM: Bound = Bound::closed(-1000.0, 1000.0, "N·m");
pub(crate) const SWEEP_RANGE_MM: Bound = Bound::closed(MIN_LENGTH_MM, 500.0, "mm");
pub(crate) const SWEEP_RANGE_DEG: Bound = Bound::open(0.0, 90.0, "degrees");
pub(crate) const SENSEL_SPACING_MM: Bound = Bound::closed(MIN_LENGTH_MM, 100.0, "mm");

/// Cell counts `(arc, axial)` of a cuff for a target cell size `(Δs, Δz)` (m): the sizes are
/// not exceeded, `n_arc = ⌈arc length / Δs⌉ ≥ 8`, `n_axial = ⌈width / Δz⌉ ≥ 2`.
///
/// The float → count casts saturate (a NaN gives 0, so the floor of 8 or 2); the caller checks
/// the counts against [`MAX_CELLS_PER_DIRECTION`].
pub fn cell_counts_for_size(surface: &CuffSurface, (ds, dz): (f64, f64)) -> (usize, usize) {
    (
        ((surface.arc_length_m() / ds).ceil() as usize).max(8),
        ((surface.width_m / dz).ceil() as usize).max(2),
    )
}

/// Validate a raw scene into SI; `file` names the scene in errors (and is its name when the
/// file gives none). A scene whose limb is a scan needs [`validate_with`].
pub fn validate(raw: &SceneFile, file: &str) -> Result<Scene, SceneError> {
    validate_with(raw, file, None)
}

/// [`validate`] with the scan its `limb: Scan(..)` names, loaded by [`scan::load_scan`].
pub fn validate_with(
    raw: &SceneFile,
    file: &str,
    scan: Option<&scan::LoadedScan>,
) -> Result<Scene, SceneError> {
    validate_inputs(raw, file, scan, None)
}

/// [`validate_with`] with the text of the gait cycle file its `gait: Gait(cycle: File(..))`
/// names ([`gait::gait_csv_path`]), read by the caller.
pub fn validate_inputs(
    raw: &SceneFile,
    file: &str,
    scan: Option<&scan::LoadedScan>,
    gait_csv: Option<&str>,
) -> Result<Scene, SceneError> {
    let ck = Check { file };
    let limb = limb::validate_limb(&ck, &raw.limb, scan)?;
    if raw.cuffs.is_empty() {
        return Err(ck.err("cuffs", "[]", "give at least one cuff"));
    }
    let mut cuffs = Vec::with_capacity(raw.cuffs.len());
    for (i, c) in raw.cuffs.iter().enumerate() {
        let spec = cuff::validate_cuff(&ck, raw, i, c, &limb, &cuffs)?;
        cuffs.push(spec);
    }
    let total: usize = cuffs.iter().map(|c| c.n_arc * c.n_axial).sum();
    if total > MAX_CELLS_TOTAL {
        let mb = |n: usize| (n as u64).saturating_mul(SOLVE_PEAK_BYTES_PER_CELL) / 1_000_000;
        return Err(ck.err(
            "fidelity",
            total,
            format!(
                "the scene would need {total} cells, about {} MB of memory; the memory cap is {MAX_CELLS_TOTAL} cells (about {} MB): use fewer cells",
                mb(total),
                mb(MAX_CELLS_TOTAL)
            ),
        ));
    }
    let mut straps: Vec<StrapSpec> = Vec::with_capacity(raw.straps.len());
    for (i, s) in raw.straps.iter().enumerate() {
        let spec = strap::validate_strap(&ck, i, s, &mut cuffs, &straps)?;
        straps.push(spec);
    }
    strap::check_anchors(&ck, &cuffs, &straps)?;
    let pose = settings::validate_pose_settings(&ck, raw, &cuffs)?;
    let wear_time_s = settings::validate_wear_time(&ck, raw)?;
    let mut load_cases = Vec::with_capacity(raw.load_cases.len());
    for (i, l) in raw.load_cases.iter().enumerate() {
        let spec = load_case::validate_load_case(&ck, i, l, &cuffs, &load_cases)?;
        load_cases.push(spec);
    }
    let spring_curves = match &raw.spring_curves {
        Some(sc) => Some(settings::validate_spring_curves(&ck, sc)?),
        None => None,
    };
    let mut sensors: Vec<SensorSpec> = Vec::with_capacity(raw.sensors.len());
    for (i, se) in raw.sensors.iter().enumerate() {
        let spec = sensor::validate_sensor(&ck, i, se, &cuffs, &sensors)?;
        sensors.push(spec);
    }
    let gait = match &raw.gait {
        Some(g) => Some(gait::validate_gait(&ck, g, (&cuffs, &pose.free), gait_csv)?),
        None => None,
    };
    Ok(Scene {
        name: raw.name.clone().unwrap_or_else(|| file.to_string()),
        limb: limb.surface,
        tissue: limb.tissue,
        soft_tissue: limb.soft_tissue,
        bones: limb.bones,
        cuffs,
        straps,
        fidelity: raw.fidelity.fidelity(),
        ramp_steps: pose.ramp_steps,
        free: pose.free,
        pivot_m: pose.pivot_m,
        skin_friction: pose.skin_friction,
        wear_time_s,
        load_cases,
        spring_curves,
        sensors,
        gait,
    })
}

/// A small valid scene for the stages' unit tests: two cuffs, one strap, one sensor.
#[cfg(test)]
pub(crate) mod fixture {
    use crate::scene::{parse_scene, validate, Scene, SceneFile};

    /// Its text.
    pub(crate) const TEXT: &str = r#"Scene(
        limb: Limb(length_mm: 400.0, sections: [(axial_mm: 0.0, radius_mm: 50.0)]),
        cuffs: [
            Cuff(name: "a", axial_mm: 100.0, width_mm: 40.0, shell_radius_mm: 70.0,
                 wrap_angle_deg: 120.0, facing_angle_deg: 180.0, foam: [(material: "EVA", thickness_mm: 5.0)]),
            Cuff(name: "b", axial_mm: 300.0, width_mm: 40.0, shell_radius_mm: 70.0,
                 wrap_angle_deg: 120.0, facing_angle_deg: 180.0, foam: [(material: "EVA", thickness_mm: 5.0)]),
        ],
        straps: [Strap(cuff: "a", width_mm: 40.0, tension_n: 39.2)],
        sensors: [Sensor(name: "s", cuff: "a", rows: 4, cols: 4, row_spacing_mm: 5.0, col_spacing_mm: 5.0)],
    )"#;

    /// The raw scene and its validated form.
    pub(crate) fn scene() -> (SceneFile, Scene) {
        let raw = parse_scene(TEXT, "t.ron").expect("fixture parses");
        let scene = validate(&raw, "t.ron").expect("fixture is valid");
        (raw, scene)
    }
}
