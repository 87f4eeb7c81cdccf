//! What a graded support radius does to the kernel sums of a regular lattice: the source of the
//! graded hydrostatic tank's convection cells (docs/adaptivity.md, "Where the drift sits").
//!
//! On a square lattice (spacing dx, volumes dx²) with h growing linearly along x,
//! h(x) = h_c + γ x, the zeroth moment Z = Σ_b V_b ∂_xW(r_ab, h_ab) of an interior particle
//! with h_ab = (h_a + h_b)/2 is not zero, although it vanishes in the continuum for any linear
//! h. To first order in γ, h_ab = h_a − γ r_x/2, so
//! Z ≈ −(γ/2) ∂_h Σ_b V_b r_x ∂_xW(r_ab, h) = (γ/2) dM₁₁/dh, where
//! M₁₁ = −Σ_b V_b r_x ∂_xW = 1 − ε(h/dx) is the lattice's first-moment normalisation. The
//! symmetric pressure term turns Z into a horizontal force 2 (p/ρ) Z, growing with depth, whose
//! sign and size swing with h/dx as ε does.

use sphmoments::kernel::{Kernel, KernelKind};

/// The lattice points (x, z) with spacing 1 around the particle at the origin, within reach
/// (12 spacings: beyond every support of the tests, h ≤ 6 dx).
fn lattice() -> Vec<[f64; 2]> {
    let mut pts = Vec::new();
    for i in -12i32..=12 {
        for j in -12i32..=12 {
            pts.push([f64::from(i), f64::from(j)]);
        }
    }
    pts
}

/// Z = Σ_b V_b ∂_xW(r_ab, h_ab) at the origin with h(x) = h_c + γ x (lengths in dx).
fn zeroth_moment(kind: KernelKind, h_c: f64, gamma: f64) -> f64 {
    let mut z = 0.0;
    for xb in lattice() {
        let r = [-xb[0], -xb[1]];
        if r == [0.0, 0.0] {
            continue;
        }
        let h_ab = 0.5 * (h_c + (h_c + gamma * xb[0]));
        z += Kernel::<2>::new(kind, h_ab).unwrap().gradient(r)[0];
    }
    z
}

/// M₁₁ = −Σ_b V_b r_x ∂_xW(r_ab, h) of the uniform lattice (1 − ε).
fn normalisation(kind: KernelKind, h: f64) -> f64 {
    let k = Kernel::<2>::new(kind, h).unwrap();
    lattice()
        .iter()
        .map(|xb| {
            let r = [-xb[0], -xb[1]];
            -r[0] * k.gradient(r)[0]
        })
        .sum()
}

/// dM₁₁/dh by a central difference (1/dx).
fn normalisation_slope(kind: KernelKind, h: f64) -> f64 {
    let dh = 1e-4;
    (normalisation(kind, h + dh) - normalisation(kind, h - dh)) / (2.0 * dh)
}

const C2: KernelKind = KernelKind::WendlandC2;

#[test]
fn a_uniform_support_leaves_no_zeroth_moment_on_a_lattice() {
    for h in [3.0, 3.5, 4.0, 5.4] {
        assert!(zeroth_moment(C2, h, 0.0).abs() < 1e-14, "{h}");
    }
}

#[test]
fn a_linear_support_ramp_leaves_the_derivative_of_the_normalisation_error() {
    let gamma = 1e-3;
    for h in [3.0, 3.25, 3.5, 3.75, 4.0, 4.5, 5.0, 5.4] {
        let z = zeroth_moment(C2, h, gamma);
        let first_order = 0.5 * gamma * normalisation_slope(C2, h);
        println!("h/dx {h}: Z = {z:+.4e}, (γ/2) dM11/dh = {first_order:+.4e}");
        assert!(
            (z - first_order).abs() <= 0.02 * first_order.abs() + 1e-9 * gamma,
            "h/dx {h}: {z} against {first_order}"
        );
    }
}

#[test]
fn the_ramp_error_swings_with_h_over_dx_and_fades_at_large_supports() {
    let gamma = 0.05; // dh/dx along the wide band's ramp (dimensionless)
    let z = |h: f64| zeroth_moment(C2, h, gamma).abs();
    // h/dx 3.25 and 3.75 (inside the ramp of a daughter lattice, h from 0.9 h0 = 5.4 dx down to
    // 0.58 h0 = 3.5 dx) against 6: the error is many times larger where the ramp passes
    let (mid, large) = (z(3.25).max(z(3.75)), z(6.0));
    println!("|Z| at h/dx 3.25/3.75: {mid:.3e}, at 6: {large:.3e}");
    assert!(mid > 10.0 * large, "{mid} against {large}");
    // and its sign changes along the ramp
    let signs: Vec<bool> = [3.25, 3.5, 4.25]
        .iter()
        .map(|&h| zeroth_moment(C2, h, gamma) > 0.0)
        .collect();
    assert!(
        signs.iter().any(|&s| s) && signs.iter().any(|&s| !s),
        "{signs:?}"
    );
}

/// The ramp's drive for every kernel, h·dM₁₁/dh, and for Wendland C2 the force it gives,
/// a_x/g = −2 Z/dx per metre of depth (from −(2p/ρ) Z with p = ρ g depth) at γ = 0.05 on the
/// daughters' lattice of the wide band, dx = 0.0125 m (printed; `cargo test --release --test
/// graded_lattice_moments ramp_drive -- --ignored --nocapture`).
#[test]
#[ignore]
fn ramp_drive_of_every_kernel() {
    let ratios = [3.0, 3.25, 3.5, 3.75, 4.0, 4.25, 4.5, 4.75, 5.0, 5.4, 6.0];
    for kind in KernelKind::ALL {
        let row: Vec<String> = ratios
            .iter()
            .map(|&h| format!("{:+.1e}", h * normalisation_slope(kind, h)))
            .collect();
        println!("{kind:?}: h dM11/dh at h/dx {ratios:?}: {}", row.join(" "));
    }
    let dx = 0.0125;
    let row: Vec<String> = ratios
        .iter()
        .map(|&h| format!("{:+.3}", -2.0 * zeroth_moment(C2, h, 0.05) / dx))
        .collect();
    println!(
        "WendlandC2: a_x/g per m of depth at h/dx {ratios:?}: {}",
        row.join(" ")
    );
}
