//! The ladder's rungs on the unrolled 2D cuff grid (`ladder::cuff_contact`): the 2D half-space
//! against Hertz, the 2D bonded layer against the axisymmetric and plane-strain ladder, the
//! Winkler limit of a uniform overlap, Pasternak's interior and strip checks, finite-difference
//! checks of the pressure sensitivity, determinism. Tolerances are stated per check.

use cuff_foundation::ladder::auto::auto_model;
use cuff_foundation::ladder::cuff_contact::{CuffContact, CuffSolveSettings};
use cuff_foundation::ladder::indentation::{solve_with, ValidCase};
use cuff_foundation::ladder::pasternak::vlasov_parameters;
use cuff_foundation::ladder::{Body, Indenter};
use cuff_foundation::material::Layer;
use cuff_foundation::material::{constrained_modulus, plane_strain_modulus};
use cuff_foundation::SolveStatus;
use cuff_foundation::{Fidelity, Model};

fn layer(e: f64, nu: f64, h: f64) -> Layer {
    Layer {
        youngs_modulus_pa: e,
        poisson: nu,
        thickness_m: h,
    }
}

/// Exact sphere/cylinder sag `R − √(R² − s²)`.
fn sag(r: f64, s: f64) -> f64 {
    s * s / (r + (r * r - s * s).max(0.0).sqrt())
}

/// A square `n × n` grid (odd `n`, a cell centred on the origin) of cell size `ds`, with the
/// overlap of a sphere of radius `r` at depth `d`.
fn sphere_overlap(n: usize, ds: f64, r: f64, d: f64) -> Vec<f64> {
    let c = (n / 2) as f64;
    let mut v = Vec::with_capacity(n * n);
    for j in 0..n {
        for i in 0..n {
            let (x, y) = ((i as f64 - c) * ds, (j as f64 - c) * ds);
            v.push(d - sag(r, x.hypot(y)));
        }
    }
    v
}

fn tight() -> CuffSolveSettings {
    CuffSolveSettings {
        tolerance: 1e-11,
        max_iterations: 20_000,
    }
}

fn solve_field(
    cc: &mut CuffContact,
    overlap: &[f64],
    areas: &[f64],
) -> (
    Vec<f64>,
    cuff_foundation::ladder::cuff_contact::CuffSolveReport,
) {
    let mut p = vec![0.0; overlap.len()];
    let rep = cc.solve(overlap, areas, &mut p).expect("valid call");
    (p, rep)
}

fn rel(a: f64, b: f64) -> f64 {
    a / b - 1.0
}

/// (a) Hertz on the 2D half-space grid: force and peak within 1 % at 40 cells per radius.
#[test]
fn half_space_sphere_on_2d_grid_matches_hertz_within_1_percent() {
    let (e, nu, r, d): (f64, f64, f64, f64) = (1.0e6, 0.3, 0.05, 1.0e-4);
    let e_star = plane_strain_modulus(e, nu);
    let a = (r * d).sqrt();
    let n = 101;
    let ds = 2.6 * a / n as f64;
    let mut cc = CuffContact::with_settings(
        Model::HalfSpace,
        &[layer(e, nu, 0.01)],
        n,
        n,
        ds,
        ds,
        CuffSolveSettings::default(),
    )
    .expect("valid grid");
    let overlap = sphere_overlap(n, ds, r, d);
    let areas = vec![ds * ds; n * n];
    let (p, rep) = solve_field(&mut cc, &overlap, &areas);
    assert_eq!(rep.status, SolveStatus::Converged);
    let f_hertz = 4.0 / 3.0 * e_star * r.sqrt() * d.powf(1.5);
    let p0 = 2.0 / std::f64::consts::PI * e_star * (d / r).sqrt();
    let p_max = p.iter().cloned().fold(0.0, f64::max);
    let (ef, ep) = (rel(rep.force_n, f_hertz), rel(p_max, p0));
    eprintln!(
        "Hertz 2D: force {ef:+.4}, peak {ep:+.4}, iterations {}",
        rep.iterations
    );
    assert!(ef.abs() < 0.01 && ep.abs() < 0.01, "force {ef}, peak {ep}");
}

/// (b) Sphere on a bonded layer: 2D grid vs the axisymmetric ladder (ring grid), force and
/// peak within 1.5 %, at two Poisson ratios.
#[test]
fn layered_sphere_on_2d_grid_matches_axisymmetric_ladder() {
    for &nu in &[0.3, 0.45] {
        let (e, h, r, d) = (1.0e6, 0.005, 0.05, 5.0e-4);
        let body = Body::BondedLayers(vec![layer(e, nu, h)]);
        let case = ValidCase {
            indenter: Indenter::Sphere { radius_m: r },
            body: body.clone(),
            depth_m: d,
            model: Model::LayeredElastic,
            fidelity: Fidelity::Balanced,
        };
        let axi = solve_with(&case, Model::LayeredElastic).expect("axisymmetric solve");
        let n = 101;
        let ds = 2.6 * axi.contact_half_width_m / n as f64;
        let mut cc = CuffContact::with_settings(
            Model::LayeredElastic,
            &[layer(e, nu, h)],
            n,
            n,
            ds,
            ds,
            CuffSolveSettings::default(),
        )
        .expect("valid grid");
        let overlap = sphere_overlap(n, ds, r, d);
        let areas = vec![ds * ds; n * n];
        let (p, rep) = solve_field(&mut cc, &overlap, &areas);
        assert_eq!(rep.status, SolveStatus::Converged);
        let p_max = p.iter().cloned().fold(0.0, f64::max);
        let (ef, ep) = (rel(rep.force_n, axi.force), rel(p_max, axi.p_max_pa));
        eprintln!("layer sphere ν {nu}: force {ef:+.4}, peak {ep:+.4}");
        assert!(
            ef.abs() < 0.015 && ep.abs() < 0.015,
            "ν {nu}: force {ef}, peak {ep}"
        );
    }
}

/// (b) Cylinder on a bonded layer: the centre row of a long 2D grid vs the plane-strain
/// ladder, force per length and peak within 1.5 %.
#[test]
fn layered_cylinder_on_2d_grid_matches_plane_strain_ladder() {
    let (e, nu, h, r, d) = (1.0e6, 0.3, 0.005, 0.05, 3.0e-4);
    let case = ValidCase {
        indenter: Indenter::Cylinder { radius_m: r },
        body: Body::BondedLayers(vec![layer(e, nu, h)]),
        depth_m: d,
        model: Model::LayeredElastic,
        fidelity: Fidelity::Balanced,
    };
    let ps = solve_with(&case, Model::LayeredElastic).expect("plane-strain solve");
    let (n_arc, n_axial) = (121, 41);
    let ds = 2.6 * ps.contact_half_width_m / n_arc as f64;
    let dz = 2.0 * h; // the overlap is uniform along the axis: the axial cell size is free
    let mut cc = CuffContact::with_settings(
        Model::LayeredElastic,
        &[layer(e, nu, h)],
        n_arc,
        n_axial,
        ds,
        dz,
        CuffSolveSettings::default(),
    )
    .expect("valid grid");
    let c = (n_arc / 2) as f64;
    let overlap: Vec<f64> = (0..n_arc * n_axial)
        .map(|k| d - sag(r, ((k % n_arc) as f64 - c) * ds))
        .collect();
    let areas = vec![ds * dz; n_arc * n_axial];
    let (p, rep) = solve_field(&mut cc, &overlap, &areas);
    assert_eq!(rep.status, SolveStatus::Converged);
    let row = &p[(n_axial / 2) * n_arc..(n_axial / 2 + 1) * n_arc];
    let f_per_length: f64 = row.iter().map(|q| q * ds).sum();
    let p_max = row.iter().cloned().fold(0.0, f64::max);
    let (ef, ep) = (rel(f_per_length, ps.force), rel(p_max, ps.p_max_pa));
    eprintln!("layer cylinder: force/length {ef:+.4}, peak {ep:+.4}");
    assert!(
        ef.abs() < 0.015 && ep.abs() < 0.015,
        "force {ef}, peak {ep}"
    );
}

/// (c) A uniform overlap over the whole foam of a thin layer: the interior tends to the
/// Winkler limit `p = M δ/h` (within 0.1 %), and the pressure departs from it at the foam
/// edge (module docs of `surface2d`: a rise for a compressible layer, where the zero-padded
/// operator sees a punch edge; a squeeze-flow drop for a near-incompressible one).
#[test]
fn uniform_overlap_on_thin_layer_tends_to_winkler_with_edge_effects() {
    let (e, h, delta) = (1.0e6, 1.0e-3, 1.0e-5);
    let (n_arc, n_axial, ds, dz) = (120, 40, 0.5e-3, 1.0e-3);
    for &nu in &[0.3, 0.45] {
        let mut cc = CuffContact::new(
            Model::LayeredElastic,
            &[layer(e, nu, h)],
            n_arc,
            n_axial,
            ds,
            dz,
        )
        .expect("valid grid");
        let overlap = vec![delta; n_arc * n_axial];
        let areas = vec![ds * dz; n_arc * n_axial];
        let (p, rep) = solve_field(&mut cc, &overlap, &areas);
        assert_eq!(rep.status, SolveStatus::Converged);
        let winkler = constrained_modulus(e, nu) * delta / h;
        let mid = (n_axial / 2) * n_arc;
        let centre = p[mid + n_arc / 2];
        let edge = p[mid];
        let one_h_in = p[mid + (h / ds) as usize];
        eprintln!(
            "uniform ν {nu}: centre/(Mδ/h) {:.5}, edge cell {:.3}, one thickness in {:.3}",
            centre / winkler,
            edge / winkler,
            one_h_in / winkler
        );
        assert!(
            rel(centre, winkler).abs() < 1e-3,
            "ν {nu}: {centre} vs {winkler}"
        );
        assert!(
            (edge / winkler - 1.0).abs() > 0.05,
            "ν {nu}: no edge effect"
        );
        if nu < 0.4 {
            assert!(
                edge > centre,
                "compressible: the edge cell carries more (punch edge)"
            );
        } else {
            assert!(
                one_h_in < centre,
                "near-incompressible: the pressure drops at the edge"
            );
        }
    }
}

/// Pasternak: a uniform overlap patch far larger than the decay length √(G/k) gives
/// `p = k δ` in its interior (1e-6), and a uniform overlap over the whole foam gives `k δ`
/// everywhere, edges included (the free edge carries no shear).
#[test]
fn pasternak_uniform_overlap_interior_is_k_delta() {
    let l = layer(2.0e5, 0.2, 4.0e-3);
    let (k, _) = vlasov_parameters(&[l]);
    let (n_arc, n_axial, ds, dz) = (150, 60, 1.0e-3, 1.0e-3);
    let mut cc = CuffContact::new(Model::Pasternak, &[l], n_arc, n_axial, ds, dz).expect("grid");
    let delta = 2.0e-4;
    let areas = vec![ds * dz; n_arc * n_axial];
    let patch: Vec<f64> = (0..n_arc * n_axial)
        .map(|c| {
            let (i, j) = (c % n_arc, c / n_arc);
            if (25..125).contains(&i) && (10..50).contains(&j) {
                delta
            } else {
                -delta
            }
        })
        .collect();
    let (p, rep) = solve_field(&mut cc, &patch, &areas);
    assert_eq!(rep.status, SolveStatus::Converged);
    let centre = p[30 * n_arc + 75];
    assert!(
        rel(centre, k * delta).abs() < 1e-6,
        "{centre} vs {}",
        k * delta
    );
    let edge = p[30 * n_arc + 25];
    assert!(
        edge > 1.2 * centre,
        "shear ring at the patch edge: {edge} vs {centre}"
    );
    let whole = vec![delta; n_arc * n_axial];
    let (p, _) = solve_field(&mut cc, &whole, &areas);
    let worst = p
        .iter()
        .map(|q| rel(*q, k * delta).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "free edge: worst {worst}");
}

/// Pasternak: a cylinder along the axis (a strip problem on a 2D grid with 3 axial cells)
/// matches the plane-strain Pasternak solve, force per length and peak within 0.5 %.
#[test]
fn pasternak_strip_matches_plane_strain_pasternak() {
    let l = layer(1.0e6, 0.3, 5.0e-3);
    let (r, d) = (0.05, 3.0e-4);
    let case = ValidCase {
        indenter: Indenter::Cylinder { radius_m: r },
        body: Body::BondedLayers(vec![l]),
        depth_m: d,
        model: Model::Pasternak,
        fidelity: Fidelity::Balanced,
    };
    let ps = solve_with(&case, Model::Pasternak).expect("plane-strain Pasternak");
    let a = (d * (2.0 * r - d)).sqrt();
    let (k, g) = vlasov_parameters(&[l]);
    let extent = a + 12.0 * (g / k).sqrt();
    let n_arc = 2 * (extent / (a / 160.0)).ceil() as usize + 1;
    let ds = 2.0 * extent / n_arc as f64;
    let (n_axial, dz) = (3, 4.0e-3);
    let mut cc = CuffContact::new(Model::Pasternak, &[l], n_arc, n_axial, ds, dz).expect("grid");
    let c = (n_arc / 2) as f64;
    let overlap: Vec<f64> = (0..n_arc * n_axial)
        .map(|kk| {
            let x = ((kk % n_arc) as f64 - c) * ds;
            if x.abs() < r {
                d - sag(r, x)
            } else {
                -d
            }
        })
        .collect();
    let areas = vec![ds * dz; n_arc * n_axial];
    let (p, rep) = solve_field(&mut cc, &overlap, &areas);
    assert_eq!(rep.status, SolveStatus::Converged);
    let f_per_length = rep.force_n / (n_axial as f64 * dz);
    let p_max = p.iter().cloned().fold(0.0, f64::max);
    let (ef, ep) = (rel(f_per_length, ps.force), rel(p_max, ps.p_max_pa));
    eprintln!("Pasternak strip: force/length {ef:+.5}, peak {ep:+.5}, cells {n_arc}");
    assert!(
        ef.abs() < 0.005 && ep.abs() < 0.005,
        "force {ef}, peak {ep}"
    );
}

/// `pressure_sensitivity` against central finite differences of re-solves, every rung:
/// `Σ A dp` within 1e-4 of `Σ A |dp|` and every cell within 1e-3 of the largest `|dp|`.
#[test]
fn pressure_sensitivity_matches_finite_differences() {
    let l = layer(3.0e5, 0.3, 4.0e-3);
    let (n_arc, n_axial, ds, dz) = (41, 21, 0.5e-3, 1.0e-3);
    let n = n_arc * n_axial;
    let (ca, cz) = ((n_arc / 2) as f64, (n_axial / 2) as f64);
    let coords: Vec<(f64, f64)> = (0..n)
        .map(|c| {
            (
                ((c % n_arc) as f64 - ca) * ds,
                ((c / n_arc) as f64 - cz) * dz,
            )
        })
        .collect();
    // An ellipsoidal limb-like overlap, contact well inside the grid.
    let overlap: Vec<f64> = coords
        .iter()
        .map(|&(x, y)| 2.0e-4 - x * x / (2.0 * 0.03) - y * y / (2.0 * 0.2))
        .collect();
    let areas = vec![ds * dz; n];
    let directions: Vec<Vec<f64>> = vec![
        vec![1.0; n],                             // normal translation
        coords.iter().map(|&(x, _)| x).collect(), // rotation about the axis
        coords
            .iter()
            .map(|&(x, y)| (40.0 * x).cos() + 30.0 * y + 0.3)
            .collect(), // something smooth
    ];
    for model in [
        Model::Winkler,
        Model::Pasternak,
        Model::LayeredElastic,
        Model::HalfSpace,
    ] {
        let mut cc =
            CuffContact::with_settings(model, &[l], n_arc, n_axial, ds, dz, tight()).expect("grid");
        let (_, rep) = solve_field(&mut cc, &overlap, &areas);
        assert_eq!(rep.status, SolveStatus::Converged, "{model:?}");
        let mut dp = Vec::new();
        cc.pressure_sensitivity(&directions, &mut dp)
            .expect("valid call");
        let eps = 1.0e-9;
        for (k, v) in directions.iter().enumerate() {
            let plus: Vec<f64> = overlap.iter().zip(v).map(|(d, w)| d + eps * w).collect();
            let minus: Vec<f64> = overlap.iter().zip(v).map(|(d, w)| d - eps * w).collect();
            let (pp, _) = solve_field(&mut cc, &plus, &areas);
            let (pm, _) = solve_field(&mut cc, &minus, &areas);
            let fd: Vec<f64> = pp
                .iter()
                .zip(&pm)
                .map(|(a, b)| (a - b) / (2.0 * eps))
                .collect();
            let sum_a: f64 = dp[k].iter().zip(&areas).map(|(x, a)| x * a).sum();
            let sum_fd: f64 = fd.iter().zip(&areas).map(|(x, a)| x * a).sum();
            let sum_abs: f64 = dp[k].iter().zip(&areas).map(|(x, a)| x.abs() * a).sum();
            let scale = dp[k].iter().map(|x| x.abs()).fold(0.0, f64::max);
            let worst = dp[k]
                .iter()
                .zip(&fd)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            eprintln!(
                "{model:?} dir {k}: ΣA dp {:+.3e} (err / ΣA|dp| {:.1e}), worst cell {:.1e}",
                sum_a,
                (sum_a - sum_fd).abs() / sum_abs.max(f64::MIN_POSITIVE),
                worst / scale
            );
            assert!(
                (sum_a - sum_fd).abs() <= 1e-4 * sum_abs,
                "{model:?} dir {k}: {sum_a} vs {sum_fd}"
            );
            assert!(
                worst <= 1e-3 * scale,
                "{model:?} dir {k}: worst {worst} of {scale}"
            );
            // restore the base solution for the next direction's warm start
            solve_field(&mut cc, &overlap, &areas);
        }
    }
}

/// Determinism: two fresh contacts give bit-identical pressures; a warm-started repeat agrees
/// to the solver tolerance.
#[test]
fn solves_are_deterministic() {
    let l = layer(3.0e5, 0.3, 4.0e-3);
    let (n_arc, n_axial, ds, dz) = (64, 16, 0.5e-3, 2.0e-3);
    let n = n_arc * n_axial;
    let overlap: Vec<f64> = (0..n)
        .map(|c| {
            let (x, y) = (
                ((c % n_arc) as f64 - 31.5) * ds,
                ((c / n_arc) as f64 - 7.5) * dz,
            );
            3.0e-4 - x * x / 0.06 - 0.002 * y
        })
        .collect();
    let areas = vec![ds * dz; n];
    for model in [
        Model::Winkler,
        Model::Pasternak,
        Model::LayeredElastic,
        Model::HalfSpace,
    ] {
        let mut a = CuffContact::new(model, &[l], n_arc, n_axial, ds, dz).expect("grid");
        let mut b = CuffContact::new(model, &[l], n_arc, n_axial, ds, dz).expect("grid");
        let (pa, _) = solve_field(&mut a, &overlap, &areas);
        let (pb, _) = solve_field(&mut b, &overlap, &areas);
        assert_eq!(pa, pb, "{model:?}");
        let (pc, _) = solve_field(&mut a, &overlap, &areas);
        let scale = pa.iter().cloned().fold(0.0, f64::max);
        let worst = pa
            .iter()
            .zip(&pc)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(
            worst <= 1e-6 * scale,
            "{model:?}: warm repeat differs by {worst}"
        );
    }
}

/// Wrong calls are errors, not panics; no contact is a status.
#[test]
fn wrong_calls_are_errors_and_no_contact_is_a_status() {
    let l = layer(3.0e5, 0.3, 4.0e-3);
    assert!(CuffContact::new(Model::LayeredElastic, &[l], 0, 4, 1e-3, 1e-3).is_err());
    assert!(CuffContact::new(Model::LayeredElastic, &[l], 4, 4, -1e-3, 1e-3).is_err());
    assert!(CuffContact::new(Model::Pasternak, &[], 4, 4, 1e-3, 1e-3).is_err());
    for model in [
        Model::Winkler,
        Model::Pasternak,
        Model::LayeredElastic,
        Model::HalfSpace,
    ] {
        let mut cc = CuffContact::new(model, &[l], 4, 3, 1e-3, 1e-3).expect("grid");
        let mut p = vec![0.0; 12];
        assert!(cc.solve(&[0.0; 11], &[1e-6; 12], &mut p).is_err());
        assert!(cc.solve(&[f64::NAN; 12], &[1e-6; 12], &mut p).is_err());
        assert!(cc.solve(&[0.0; 12], &[0.0; 12], &mut p).is_err());
        let rep = cc.solve(&[-1e-4; 12], &[1e-6; 12], &mut p).expect("valid");
        assert_eq!(rep.status, SolveStatus::NoContact);
        assert!(p.iter().all(|&x| x == 0.0));
        let rep = cc.solve(&[1e-5; 12], &[1e-6; 12], &mut p).expect("valid");
        assert!(rep.force_n > 0.0 && p.iter().all(|x| x.is_finite() && *x >= 0.0));
        // a single cell
        let mut one = CuffContact::new(model, &[l], 1, 1, 1e-3, 1e-3).expect("grid");
        let mut q = [0.0];
        let rep = one.solve(&[1e-5], &[1e-6], &mut q).expect("valid");
        assert!(
            rep.force_n > 0.0 && q[0].is_finite(),
            "{model:?} single cell"
        );
    }
}

/// `auto_model` follows `ladder::auto`: thin compressible foam under a wide contact is a
/// foundation at Fast; near-incompressible foam is layered elastic at every fidelity.
#[test]
fn auto_model_follows_the_ladder_rules() {
    let thin = [layer(1.0e6, 0.1, 1.0e-3)];
    let c = auto_model(&thin, 0.06, Fidelity::Fast);
    assert_eq!(c.model, Model::Winkler, "{c}");
    for f in [Fidelity::Fast, Fidelity::Balanced, Fidelity::Reference] {
        let c = auto_model(&[layer(1.0e6, 0.49, 1.0e-3)], 0.06, f);
        assert_eq!(c.model, Model::LayeredElastic, "{c}");
    }
    let c = auto_model(&thin, 0.0, Fidelity::Fast);
    assert_eq!(c.model, Model::LayeredElastic);
}

/// Speed (not a test: run with `--ignored --nocapture`): solve times per rung on the
/// Balanced H3-like 272 × 20 grid and on a 10⁴-cell grid.
#[test]
#[ignore]
fn timings() {
    use std::time::Instant;
    let l = layer(60.0e3, 0.3, 6.0e-3);
    for &(n_arc, n_axial, ds, dz) in &[(272, 20, 0.5e-3, 2.0e-3), (100, 100, 1.0e-3, 1.0e-3)] {
        let n = n_arc * n_axial;
        let (ca, cz) = (0.5 * (n_arc as f64 - 1.0), 0.5 * (n_axial as f64 - 1.0));
        let overlap: Vec<f64> = (0..n)
            .map(|c| {
                let (x, y) = (
                    ((c % n_arc) as f64 - ca) * ds,
                    ((c / n_arc) as f64 - cz) * dz,
                );
                2.0e-3 - x * x / (2.0 * 0.05) - 0.01 * y
            })
            .collect();
        let areas = vec![ds * dz; n];
        let shifted: Vec<f64> = overlap.iter().map(|d| d + 2.0e-5).collect();
        for model in [
            Model::Winkler,
            Model::Pasternak,
            Model::LayeredElastic,
            Model::HalfSpace,
        ] {
            let t0 = Instant::now();
            let mut cc = CuffContact::new(model, &[l], n_arc, n_axial, ds, dz).expect("grid");
            let build = t0.elapsed().as_secs_f64();
            let t1 = Instant::now();
            let (_, rep) = solve_field(&mut cc, &overlap, &areas);
            let cold = t1.elapsed().as_secs_f64();
            let t2 = Instant::now();
            let (_, rep2) = solve_field(&mut cc, &shifted, &areas);
            let warm = t2.elapsed().as_secs_f64();
            let dirs = vec![vec![1.0; n]; 6];
            let mut out = Vec::new();
            let t3 = Instant::now();
            cc.pressure_sensitivity(&dirs, &mut out).expect("valid");
            let sens = t3.elapsed().as_secs_f64();
            eprintln!(
                "{n_arc}x{n_axial} {:>14}: build {:8.2} ms, cold solve {:8.2} ms ({} it), warm \
                 {:8.2} ms ({} it), 6 sensitivities {:8.2} ms, active {}",
                model.name(),
                1e3 * build,
                1e3 * cold,
                rep.iterations,
                1e3 * warm,
                rep2.iterations,
                1e3 * sens,
                rep.n_active
            );
        }
    }
}
