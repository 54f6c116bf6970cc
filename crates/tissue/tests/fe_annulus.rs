//! The cross-section's finite elements against the bonded annulus in closed form.

/// Lamé: `u_r = A r + B/r`, `u(a) = 0`, `σ_rr(b) = −p` (plane strain).
fn lame_outer_displacement(a: f64, b: f64, e: f64, nu: f64, p: f64) -> f64 {
    let mu = e / (2.0 * (1.0 + nu));
    let lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
    let big_a = -p / (2.0 * (lambda + mu) + 2.0 * mu * a * a / (b * b));
    big_a * (b - a * a / b)
}

#[test]
fn a_uniform_pressure_on_a_bonded_annulus_gives_lames_displacement() {
    let (a, b, p) = (0.012, 0.05, 1000.0);
    for (nu, spacing) in [(0.3, 0.5e-3), (0.49, 0.5e-3)] {
        let t0 = std::time::Instant::now();
        let sec = annulus(a, b, nu, spacing);
        let hats = sec.skin_hats();
        let n = hats.nodes.len();
        let mut f = vec![0.0; sec.n_free()];
        for j in 0..n {
            for (x, y) in f.iter_mut().zip(sec.hat_load(j)) {
                *x += p * y;
            }
        }
        let fact = sec.factorise(0.0).expect("spd");
        let u = sec.nodal(&fact.solve(&f));
        let exact = lame_outer_displacement(a, b, 50e3, nu, p);
        let worst = hats
            .nodes
            .iter()
            .map(|&i| {
                let x = sec.mesh().nodes[i];
                let r = (x[0] * x[0] + x[1] * x[1]).sqrt();
                let ur = (u[i][0] * x[0] + u[i][1] * x[1]) / r;
                (ur / exact - 1.0).abs()
            })
            .fold(0.0, f64::max);
        eprintln!(
            "nu {nu}: {} nodes, {} free dofs, worst rel err {worst:.3e}, {:?}",
            sec.mesh().nodes.len(),
            sec.n_free(),
            t0.elapsed()
        );
        assert!(worst < 1e-6, "ν = {nu}: {worst}");
    }
}

mod support;
use support::closed_form::annulus_mode;
use support::fe::annulus;

/// A skin displacement error relative to the mode's amplitude: the worst over the skin's nodes
/// and the root mean square over the skin (each node weighted by its hat's length).
#[derive(Clone, Copy, Debug)]
struct SkinError {
    worst: f64,
    rms: f64,
}

/// The skin error of the Michell modes on one mesh, relative to each mode's amplitude
/// `max(|U(b)|, |V(b)|)`: at every skin node (corner and midside) the larger of the radial and
/// the tangential error against Michell's `U(b) cos nθ`, `V(b) sin nθ`. The load is the hat
/// interpolant of `p0 cos nθ` (its nodal values on the skin's hats), one factorisation for all
/// the modes.
fn michell_errors(modes: &[u32], nu: f64, spacing: f64) -> Vec<SkinError> {
    let (a, b, p0) = (0.012, 0.05, 1000.0);
    let sec = annulus(a, b, nu, spacing);
    let hats = sec.skin_hats();
    let loads: Vec<Vec<f64>> = (0..hats.nodes.len()).map(|j| sec.hat_load(j)).collect();
    let fact = sec.factorise(0.0).expect("spd");
    modes
        .iter()
        .map(|&n| {
            let nf = f64::from(n);
            let mut f = vec![0.0; sec.n_free()];
            for (j, load) in loads.iter().enumerate() {
                let q = p0 * (nf * hats.angles_rad[j]).cos();
                for (x, y) in f.iter_mut().zip(load) {
                    *x += q * y;
                }
            }
            let u = sec.nodal(&fact.solve(&f));
            let exact = annulus_mode(a, b, 50e3, nu, n, p0);
            let amp = exact.u_r(b).abs().max(exact.u_theta(b).abs());
            let errs: Vec<f64> = hats
                .nodes
                .iter()
                .map(|&i| {
                    let x = sec.mesh().nodes[i];
                    let th = x[1].atan2(x[0]);
                    let r = (x[0] * x[0] + x[1] * x[1]).sqrt();
                    let ur = (u[i][0] * x[0] + u[i][1] * x[1]) / r;
                    let ut = (-u[i][0] * x[1] + u[i][1] * x[0]) / r;
                    let er = ur - exact.u_r(b) * (nf * th).cos();
                    let et = ut - exact.u_theta(b) * (nf * th).sin();
                    er.abs().max(et.abs()) / amp
                })
                .collect();
            let length: f64 = hats.weights_m.iter().sum();
            let mean_square = errs
                .iter()
                .zip(&hats.weights_m)
                .map(|(e, w)| e * e * w)
                .sum::<f64>()
                / length;
            SkinError {
                worst: errs.iter().cloned().fold(0.0, f64::max),
                rms: mean_square.sqrt(),
            }
        })
        .collect()
}

/// Skin spacings of the Michell meshes \[m\] (midside nodes halve them).
const MICHELL_SPACINGS_M: [f64; 3] = [2e-3, 1e-3, 0.5e-3];

/// The bound on the worst relative skin error of mode `n` at each of [`MICHELL_SPACINGS_M`],
/// per unit `n` (the error grows about in proportion to `n`: the mode's amplitude falls while
/// the mesh's resolution of `cos nθ` and of its dilatation worsens). The P2 element with an
/// element-mean (P0) pressure converges at O(h²) in displacement once the pressure varies
/// inside the elements (the P0 pressure is first order, and the hat load interpolates
/// `cos nθ` to O(h²)), so 1e-6 (the figure, which uniform pressure meets: the Lamé test
/// above) is out of reach at these meshes. Measured worst per unit `n` over n = 1, 2, 3 and
/// ν = 0.3, 0.45: 3.1e-3, 1.0e-3, 3.4e-4 (n = 3, ν = 0.45); the bounds leave 1.6–2×.
const MICHELL_BOUNDS_PER_N: [f64; 3] = [5e-3, 2e-3, 6e-4];

/// The observed order of the skin's rms error between the 1 mm and the 0.5 mm mesh must be at
/// least this: O(h²) less the unstructured meshes' scatter. Measured 1.64–1.75 (the worst-node
/// error, noisier, 1.59–1.78; the lead's n = 1, ν = 0.3: 1.74).
const MICHELL_MIN_ORDER: f64 = 1.6;

/// Michell (1899): a `p0 cos nθ` pressure on the bonded annulus. The element gives O(h²), not
/// the 1e-6: its pressure is one constant per element, exact for Lamé's uniform
/// dilatation (the test above meets 1e-6) but first order when the dilatation varies round the
/// annulus; the displacement then converges at second order. Asserted: a bound on the worst
/// node per mesh and the observed order `log2(e(1 mm)/e(0.5 mm)) ≥ 1.6` of the rms error.
#[test]
fn cos_n_theta_pressures_give_michells_displacements() {
    let modes = [1u32, 2, 3];
    for nu in [0.3, 0.45] {
        let errors: Vec<Vec<SkinError>> = MICHELL_SPACINGS_M
            .iter()
            .map(|&sp| michell_errors(&modes, nu, sp))
            .collect();
        for (m, &n) in modes.iter().enumerate() {
            let e: Vec<SkinError> = errors.iter().map(|row| row[m]).collect();
            let order = (e[1].rms / e[2].rms).log2();
            eprintln!(
                "Michell n {n} ν {nu}: worst {:.3e} / {:.3e} / {:.3e}, rms {:.3e} / {:.3e} / {:.3e} at 2 / 1 / 0.5 mm; order 1→0.5 mm rms {order:.2}, worst {:.2}",
                e[0].worst,
                e[1].worst,
                e[2].worst,
                e[0].rms,
                e[1].rms,
                e[2].rms,
                (e[1].worst / e[2].worst).log2()
            );
            for ((sp, err), per_n) in MICHELL_SPACINGS_M.iter().zip(&e).zip(MICHELL_BOUNDS_PER_N) {
                let bound = per_n * f64::from(n);
                assert!(
                    err.worst < bound,
                    "n {n} ν {nu} at {sp} m: {:e} ≥ {bound:e}",
                    err.worst
                );
            }
            assert!(
                order >= MICHELL_MIN_ORDER,
                "n {n} ν {nu}: order {order:.2} < {MICHELL_MIN_ORDER}"
            );
        }
    }
}
