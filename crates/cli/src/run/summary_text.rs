//! The terminal text of `cuff run`'s summary: one section after another, from [`Summary`].

use crate::run::summary::{residual_text, Summary};

/// The human-readable summary for the terminal: one section after another.
pub fn render_text(s: &Summary) -> String {
    let mut o = String::new();
    render_header(&mut o, s);
    // the cuff-name column is as wide as the longest name, at least 12
    let w = s
        .cuffs
        .iter()
        .map(|c| c.name.chars().count())
        .max()
        .unwrap_or(0)
        .max(12);
    render_cuffs(&mut o, s, w);
    render_straps(&mut o, s);
    render_load_cases(&mut o, s, w);
    render_limits(&mut o, s, w);
    render_spring_models(&mut o, s);
    render_spring_curves(&mut o, s);
    if let Some(g) = &s.gait {
        o += &crate::run::gait_out::render_text(g);
    }
    o
}

/// Scene, status, displacement and the initial-overlap warning.
fn render_header(o: &mut String, s: &Summary) {
    use std::fmt::Write;
    let _ = writeln!(o, "scene: {}", s.scene);
    let _ = writeln!(
        o,
        "status: {}{}  (equilibrium residual {}, {} Newton iterations, {} cells, solved in {:.3} s)",
        s.status,
        if s.held { "" } else { " — NOT HELD: nothing holds the limb (zero tension or no contact)" },
        residual_text(s.equilibrium_residual_n),
        s.newton_iterations,
        s.total_cells,
        s.solve_seconds
    );
    if let Some(f) = &s.contact_failure {
        let _ = writeln!(o, "contact_failure: {f}");
    }
    let d = s.limb_displacement_mm;
    let _ = writeln!(
        o,
        "limb displacement from first contact: x {:+.3} mm, y {:+.3} mm, z {:+.3} mm",
        d[0], d[1], d[2]
    );
    if s.initial_overlap_mm > 1e-3 {
        let _ = writeln!(o, "warning: the limb overlaps the foam by {:.2} mm before strapping (limb wider than the cuff)", s.initial_overlap_mm);
    }
}

/// The cuff table.
fn render_cuffs(o: &mut String, s: &Summary, w: usize) {
    use std::fmt::Write;
    let _ = writeln!(o);
    let _ = writeln!(
        o,
        "{:<w$} {:>18} {:>10} {:>10} {:>8} {:>9} {:>9} {:>16}",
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
            "{:<w$} {:>8.2} ({:>6.1}) {:>10.2} {:>10.2} {:>7.1}% {:>8.1}% {:>9.2} {:>16}",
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
    for c in s.cuffs.iter().filter(|c| c.peak_on_trim_line) {
        let _ = writeln!(
            o,
            "note: {}'s peak is on its trim line, an edge bearing on the soft tissue: pressure \
             concentrates at such an edge and the peak grows with finer cells (docs/rectification.md, \
             \"What moves with the mesh\"); roll the edge away (edge_flare_mm, or a conforming \
             shell's end_flare_mm / wrap_flare_mm) or read the P95",
            c.name
        );
    }
}

/// One line per strap (and a warning for a leg on the skin).
fn render_straps(o: &mut String, s: &Summary) {
    use std::fmt::Write;
    let _ = writeln!(o);
    for st in &s.straps {
        let f = st.net_force_n;
        let pull = format!(
            "{:.2} N [{:+.2}, {:+.2}, {:+.2}]",
            (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt(),
            f[0],
            f[1],
            f[2]
        );
        let Some(clamp) = &st.over_clamp else {
            let _ = writeln!(
                o,
                "{}: tension {:.1} N, net pull {pull}, skin pressure under the strap ≈ {:.2} kPa ({:.1} mmHg)",
                st.name, st.tension_n, st.skin_pressure_kpa, st.skin_pressure_mmhg
            );
            continue;
        };
        let d = s
            .cuffs
            .iter()
            .find(|c| &c.name == clamp)
            .and_then(|c| c.clamp_offset_mm)
            .unwrap_or([0.0; 2]);
        let _ = writeln!(
            o,
            "{}: tension {:.1} N over the clamp shell {clamp:?}, pressing it on with {pull}{}; the clamp moved {:+.3}, {:+.3} mm",
            st.name,
            st.tension_n,
            if st.leg_on_skin { "" } else { " (no skin contact)" },
            d[0],
            d[1]
        );
        if st.leg_on_skin {
            let _ = writeln!(o, "    warning: a leg of {} runs through the limb's outline between its anchor and the clamp: it would press on the skin there, which this model leaves out (make the clamp wider or thicker)", st.name);
        }
    }
}

/// The load-case table and the variability over the load cases.
fn render_load_cases(o: &mut String, s: &Summary, w: usize) {
    use std::fmt::Write;
    if !s.load_cases.is_empty() || !s.unsolved_load_cases.is_empty() {
        let _ = writeln!(o);
        let _ = writeln!(
            o,
            "load cases (from the secured state, straps fastened as elastic bands):"
        );
        let _ = writeln!(
            o,
            "{:<34} {:<w$} {:>9} {:>8} {:>18} {:>9} {:>12}",
            "load case", "cuff", "peak kPa", "active", "CoP shift mm", "friction", "limb mm"
        );
        for l in &s.load_cases {
            for (i, c) in l.cuffs.iter().enumerate() {
                let shift = c
                    .cop_shift_mm
                    .map(|[a, z]| format!("{a:+.2}, {z:+.2}"))
                    .unwrap_or_else(|| "-".into());
                let d = l.limb_displacement_mm;
                let _ = writeln!(
                    o,
                    "{:<34} {:<w$} {:>9.2} {:>7.1}% {:>18} {:>8.0}% {:>12}{}",
                    if i == 0 { l.name.as_str() } else { "" },
                    c.name,
                    c.peak_pressure_kpa,
                    100.0 * c.active_area_fraction,
                    shift,
                    100.0 * c.friction_utilisation,
                    if i == 0 {
                        format!("{:+.2},{:+.2}", d[0], d[1])
                    } else {
                        String::new()
                    },
                    if c.separated {
                        "  << SEPARATED"
                    } else if c.slipped {
                        "  << SLIPPED"
                    } else {
                        ""
                    }
                );
            }
            for w in l
                .warnings
                .iter()
                .filter(|w| !w.contains("SEPARATED") && !w.contains("SLIPPED"))
            {
                let _ = writeln!(o, "    warning: {w}");
            }
        }
        for u in &s.unsolved_load_cases {
            let why = u
                .contact_failure
                .as_ref()
                .map(|f| format!(" ({f})"))
                .unwrap_or_default();
            let _ = writeln!(o, "{:<34} NOT SOLVED: {}{why}", u.name, u.status);
        }
        for v in &s.load_case_variability {
            let _ = writeln!(
                o,
                "{}: CoP variance over load cases {:.3} mm² (arc), {:.3} mm² (axial); active-area variance {:.2e}",
                v.cuff, v.cop_variance_mm2[0], v.cop_variance_mm2[1], v.active_area_variance
            );
        }
    }
}

/// The limits table (`limits_out`): every cuff of the secured state, then of each load case.
fn render_limits(o: &mut String, s: &Summary, w: usize) {
    let Some(t) = &s.limits else { return };
    let mut rows: Vec<crate::run::limits_out::Row<'_>> = Vec::new();
    for (i, c) in s.cuffs.iter().enumerate() {
        rows.push((if i == 0 { "secured" } else { "" }, &c.name, &c.limits));
    }
    for l in &s.load_cases {
        for (i, c) in l.cuffs.iter().enumerate() {
            rows.push((if i == 0 { &l.name } else { "" }, &c.name, &c.limits));
        }
    }
    let deep: Vec<_> = s
        .cuffs
        .iter()
        .filter_map(|c| {
            c.deep_tissue
                .as_ref()
                .map(|d| crate::run::limits_out::DeepRow {
                    cuff: &c.name,
                    bone_pressure_kpa: d.bone_pressure_kpa,
                    dti_threshold_kpa: d.dti_threshold_kpa,
                    dti_margin_kpa: d.dti_margin_kpa,
                    max_compressive_strain: d.max_compressive_strain,
                })
        })
        .collect();
    crate::run::limits_out::render_text(o, t, &rows, &deep, w);
}

/// The models fitted to each translational spring curve.
fn render_spring_models(o: &mut String, s: &Summary) {
    use std::fmt::Write;
    for m in &s.spring_models {
        match (&m.models, &m.error) {
            (Some(fit), _) => {
                let p = &fit.precompression;
                let _ = writeln!(
                    o,
                    "spring models {}: linear k {:.1} N/mm (RMS {:.2} N); precompression k1 {:.1} / k2 {:.1} N/mm, preload {:.2} N, separates at {:+.2} / {:+.2} mm (RMS {:.2} N)",
                    m.axis,
                    fit.linear_elasto_gap.k_n_per_m * 1e-3,
                    fit.linear_elasto_gap.rms_residual_n,
                    p.k1_n_per_m * 1e-3,
                    p.k2_n_per_m * 1e-3,
                    p.preload_n,
                    p.separation_positive_m * 1e3,
                    p.separation_negative_m * 1e3,
                    p.rms_residual_n
                );
            }
            (None, Some(e)) => {
                let _ = writeln!(o, "spring models {}: not fitted: {e}", m.axis);
            }
            _ => {}
        }
    }
}

/// Stiffness, separation and slack of each spring curve.
fn render_spring_curves(o: &mut String, s: &Summary) {
    use std::fmt::Write;
    for c in &s.spring_curves {
        let f = |v: Option<f64>| {
            v.map(|x| format!("{x:+.2} {}", c.unit))
                .unwrap_or_else(|| "beyond the sweep".into())
        };
        let _ = writeln!(
            o,
            "spring curve {}: stiffness {} {} at the secured state; a cuff separates at {} / {}, a strap goes slack at {} / {}",
            c.axis,
            c.stiffness_at_zero
                .map_or_else(|| "-".to_string(), |k| format!("{k:.1}")),
            if c.unit == "deg" { "N·m/deg" } else { "N/mm" },
            f(c.cuff_separation[0]),
            f(c.cuff_separation[1]),
            f(c.strap_slack[0]),
            f(c.strap_slack[1])
        );
    }
}
