//! `summary.json`: the machine-readable result of `cuff run` (units in every key).

use crate::units::{kpa, mm, mmhg};
use cuff_strap::equilibrium::SolveStatus;
use cuff_strap::securing::Solution;
use serde::Serialize;

#[derive(Debug, Serialize)]
pub struct Summary {
    pub scene: String,
    pub converged: bool,
    pub status: &'static str,
    pub held: bool,
    pub equilibrium_residual_n: f64,
    pub newton_iterations: usize,
    /// Limb displacement from first contact, `[x, y, z]` (mm).
    pub limb_displacement_mm: [f64; 3],
    /// Limb rotation `[θx, θy, θz]` (degrees).
    pub limb_rotation_deg: [f64; 3],
    /// First-contact translation from the nominal (mounted) pose (mm).
    pub first_contact_offset_mm: [f64; 3],
    pub initial_overlap_mm: f64,
    pub cuffs: Vec<CuffSummary>,
    pub straps: Vec<StrapSummary>,
    pub total_cells: usize,
    pub solve_seconds: f64,
}

#[derive(Debug, Serialize)]
pub struct CuffSummary {
    pub name: String,
    pub model: &'static str,
    pub peak_pressure_kpa: f64,
    pub peak_pressure_mmhg: f64,
    pub p95_pressure_kpa: f64,
    pub mean_active_pressure_kpa: f64,
    pub active_area_fraction: f64,
    pub active_area_mm2: f64,
    /// Area fraction above the 32 mmHg (4.3 kPa) capillary closing pressure.
    pub area_fraction_above_4_3_kpa: f64,
    /// Magnitude of the resultant force of the foam on the limb (N).
    pub contact_force_n: f64,
    pub contact_force_vec_n: [f64; 3],
    /// Sum of the cells' normal forces (N); larger than the resultant on a curved cuff.
    pub normal_force_sum_n: f64,
    /// Centre of pressure `[arc, axial]` from the cuff's centre line and mid-plane (mm).
    pub cop_mm: Option<[f64; 2]>,
    pub foundation_modulus_mpa_per_mm: f64,
    pub max_compression_strain: f64,
    pub cells: [usize; 2],
}

#[derive(Debug, Serialize)]
pub struct StrapSummary {
    pub name: String,
    pub tension_n: f64,
    pub net_force_n: [f64; 3],
    pub skin_pressure_kpa: f64,
    pub skin_pressure_mmhg: f64,
}

pub fn status_name(s: SolveStatus) -> &'static str {
    match s {
        SolveStatus::Converged => "converged",
        SolveStatus::MaxIterations => "not converged: Newton iteration limit reached",
        SolveStatus::StrapUnroutable => {
            "strap cannot be routed: an anchor lies inside the limb outline"
        }
        SolveStatus::NoContact => {
            "no contact: the limb never reaches the foam along the strap's pull"
        }
    }
}

fn v3(v: cuff_geometry::math::Vec3, f: impl Fn(f64) -> f64) -> [f64; 3] {
    [f(v.x), f(v.y), f(v.z)]
}

pub fn build(scene_name: &str, sol: &Solution, total_cells: usize, solve_seconds: f64) -> Summary {
    let rot = sol.pose.rotation();
    Summary {
        scene: scene_name.to_string(),
        converged: sol.converged(),
        status: status_name(sol.status),
        held: sol.held,
        equilibrium_residual_n: sol.residual_n,
        newton_iterations: sol.iterations,
        limb_displacement_mm: v3(sol.displacement_m(), mm),
        limb_rotation_deg: v3(rot, f64::to_degrees),
        first_contact_offset_mm: v3(sol.placement_m, mm),
        initial_overlap_mm: mm(sol.initial_overlap_m),
        cuffs: sol
            .cuffs
            .iter()
            .map(|c| {
                let m = &c.metrics;
                CuffSummary {
                    name: c.name.clone(),
                    model: "Winkler",
                    peak_pressure_kpa: kpa(m.peak_pa),
                    peak_pressure_mmhg: mmhg(m.peak_pa),
                    p95_pressure_kpa: kpa(m.p95_pa),
                    mean_active_pressure_kpa: kpa(m.mean_active_pa),
                    active_area_fraction: m.active_area_fraction,
                    active_area_mm2: m.active_area_m2 * 1e6,
                    area_fraction_above_4_3_kpa: m.fraction_above_threshold,
                    contact_force_n: m.force_n.norm(),
                    contact_force_vec_n: v3(m.force_n, |x| x),
                    normal_force_sum_n: m.normal_force_sum_n,
                    cop_mm: m.cop_m.map(|[s, z]| [mm(s), mm(z)]),
                    foundation_modulus_mpa_per_mm: c.k_pa_per_m * 1e-9,
                    max_compression_strain: c.max_strain,
                    cells: [c.grid.n_arc, c.grid.n_axial],
                }
            })
            .collect(),
        straps: sol
            .straps
            .iter()
            .map(|s| StrapSummary {
                name: s.name.clone(),
                tension_n: s.tension_n,
                net_force_n: v3(s.force_n, |x| x),
                skin_pressure_kpa: kpa(s.skin_pressure_pa),
                skin_pressure_mmhg: mmhg(s.skin_pressure_pa),
            })
            .collect(),
        total_cells,
        solve_seconds,
    }
}

/// The human-readable summary for the terminal.
pub fn render_text(s: &Summary) -> String {
    use std::fmt::Write;
    let mut o = String::new();
    let _ = writeln!(o, "scene: {}", s.scene);
    let _ = writeln!(
        o,
        "status: {}{}  (equilibrium residual {:.2e} N, {} Newton iterations, {} cells, solved in {:.3} s)",
        s.status,
        if s.held { "" } else { " — NOT HELD: nothing holds the limb (zero tension or no contact)" },
        s.equilibrium_residual_n,
        s.newton_iterations,
        s.total_cells,
        s.solve_seconds
    );
    let d = s.limb_displacement_mm;
    let _ = writeln!(
        o,
        "limb displacement from first contact: x {:+.3} mm, y {:+.3} mm, z {:+.3} mm",
        d[0], d[1], d[2]
    );
    if s.initial_overlap_mm > 0.0 {
        let _ = writeln!(o, "warning: the limb overlaps the foam by {:.2} mm before strapping (limb wider than the cuff)", s.initial_overlap_mm);
    }
    let _ = writeln!(o);
    let _ = writeln!(
        o,
        "{:<12} {:>18} {:>10} {:>10} {:>8} {:>9} {:>9} {:>16}",
        "cuff",
        "peak kPa (mmHg)",
        "p95 kPa",
        "mean kPa",
        "active",
        ">32mmHg",
        "force N",
        "CoP arc,axial mm"
    );
    for c in &s.cuffs {
        let cop = c
            .cop_mm
            .map(|[a, z]| format!("{a:+.1}, {z:+.1}"))
            .unwrap_or_else(|| "-".into());
        let _ = writeln!(
            o,
            "{:<12} {:>8.2} ({:>6.1}) {:>10.2} {:>10.2} {:>7.1}% {:>8.1}% {:>9.2} {:>16}",
            c.name,
            c.peak_pressure_kpa,
            c.peak_pressure_mmhg,
            c.p95_pressure_kpa,
            c.mean_active_pressure_kpa,
            100.0 * c.active_area_fraction,
            100.0 * c.area_fraction_above_4_3_kpa,
            c.contact_force_n,
            cop
        );
    }
    let _ = writeln!(o);
    for st in &s.straps {
        let f = st.net_force_n;
        let _ = writeln!(
            o,
            "{}: tension {:.1} N, net pull {:.2} N [{:+.2}, {:+.2}, {:+.2}], skin pressure under the strap ≈ {:.2} kPa ({:.1} mmHg)",
            st.name,
            st.tension_n,
            (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt(),
            f[0],
            f[1],
            f[2],
            st.skin_pressure_kpa,
            st.skin_pressure_mmhg
        );
    }
    o
}
