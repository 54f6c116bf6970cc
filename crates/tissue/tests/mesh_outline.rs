//! A section whose outline crosses itself is refused with a typed error, never a panic.
//!
//! A star-shaped `Polar` outline interpolates its radii with a periodic Catmull–Rom spline, which
//! overshoots next to a spike: between two equal radii `r` beside a neighbour `R ≫ r` it dips to
//! about `r − 0.07 (R − r)` (the cubic's minimum at t ≈ 0.3), below zero for `R > 15 r`, so the
//! curve passes through its centre and crosses itself. Every node radius is positive, so the
//! outline passes the well-formedness check; the triangulation meets the crossing when it adds
//! the outline's edges (spade panics on a crossing constraint; the mesher must refuse first).

use cuff_tissue::{Mesh, MeshProblem, MeshSettings, Outline, TissueError};

fn spiked_skin(spike_m: f64) -> Outline {
    let mut radii_m = vec![0.04; 16];
    radii_m[4] = spike_m;
    Outline::Polar {
        centre_m: [0.0, 0.0],
        radii_m,
    }
}

#[test]
fn a_self_crossing_outline_is_refused_not_a_panic() {
    let skin = spiked_skin(2.0);
    let dip = (0..2000)
        .map(|i| {
            let p = skin.point(i as f64 / 2000.0);
            // the signed radius along the sample's own direction: negative past the centre
            let phi = std::f64::consts::TAU * i as f64 / 2000.0;
            p[0] * phi.cos() + p[1] * phi.sin()
        })
        .fold(f64::INFINITY, f64::min);
    assert!(
        dip < -0.01,
        "the spline should overshoot through the centre: {dip}"
    );
    let settings = MeshSettings {
        skin_spacing_m: 5e-3,
        bone_spacing_m: 5e-3,
        max_edge_m: 20e-3,
        min_angle_deg: 20.0,
    };
    match Mesh::new(&skin, &[], &settings) {
        Err(TissueError::Mesh(MeshProblem::OutlinesCross { from_m })) => {
            assert!(from_m.iter().all(|v| v.is_finite()));
            let text = TissueError::Mesh(MeshProblem::OutlinesCross { from_m }).to_string();
            assert!(text.contains("crosses another outline edge"), "{text}");
        }
        other => panic!("expected OutlinesCross, got {:?}", other.map(|_| "a mesh")),
    }
}

#[test]
fn the_same_outline_without_its_spike_meshes() {
    let settings = MeshSettings::default();
    assert!(Mesh::new(&spiked_skin(0.04), &[], &settings).is_ok());
}
