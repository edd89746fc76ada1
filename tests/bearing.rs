//! Independent checks of the ball-bearing model: the exact Hertz solution, the Stribeck
//! load distribution, catalogue stiffness figures, hand-computed kinematics, finite
//! differences and the invalid-input messages. Only the public API is used.

use std::f64::consts::{PI, TAU};

use nalgebra::{Matrix2, Vector2};
use planetary_gearbox::bearing::{BallBearing, BearingError, LoadedRing};

/// The 6205-size deep-groove bearing of the physics reference, zero clearance.
fn bearing_6205() -> BallBearing {
    BallBearing {
        balls: 9,
        ball_diameter: 7.94e-3,
        pitch_diameter: 39.04e-3,
        contact_angle: 0.0,
        inner_conformity: 0.52,
        outer_conformity: 0.52,
        diametral_clearance: 0.0,
        youngs_modulus: 208e9,
        poisson_ratio: 0.3,
        density: 7800.0,
    }
}

fn with_clearance(c: f64) -> BallBearing {
    BallBearing {
        diametral_clearance: c,
        ..bearing_6205()
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Static tangent matrix for a load of `magnitude` [N] along the angle `direction` [rad].
fn static_matrix(
    b: &BallBearing,
    magnitude: f64,
    direction: f64,
    cage: f64,
    fc: f64,
) -> Matrix2<f64> {
    let load = Vector2::new(direction.cos(), direction.sin()) * magnitude;
    let u = b.static_displacement(load, cage, fc).unwrap();
    b.force_and_stiffness(u.x, u.y, cage, fc).1
}

// 1. Hamrock–Brewe against the exact Hertz solution -------------------------------------

/// Complete elliptic integrals `(K(m), E(m))` of parameter `m = e^2` by the
/// arithmetic-geometric mean: `K = pi / (2 AGM(1, sqrt(1-m)))`,
/// `E = K (1 - sum_n 2^(n-1) c_n^2)` with `c_0^2 = m`, `c_(n+1) = (a_n - b_n)/2`.
fn elliptic_integrals(m: f64) -> (f64, f64) {
    let (mut a, mut b) = (1.0_f64, (1.0 - m).sqrt());
    let (mut sum, mut weight) = (0.5 * m, 0.5);
    for _ in 0..40 {
        let c = 0.5 * (a - b);
        weight *= 2.0;
        sum += weight * c * c;
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
        if c.abs() < 1e-17 {
            break;
        }
    }
    let k = PI / (2.0 * a);
    (k, k * (1.0 - sum))
}

/// Exact Hertz point-contact constant `K = Q/delta^1.5` [N/m^1.5] for the relative
/// curvature radii `rx < ry` [m] and Johnson's `E* = E / (2 (1 - nu^2))` [Pa].
///
/// Johnson, Contact Mechanics (1985) section 4.2, ellipse semi-axes `a` (across, along `y`)
/// `> b`, `kappa = a/b`, `m = 1 - 1/kappa^2`:
/// `Ry/Rx = (kappa^2 E - K)/(K - E)` fixes `kappa`; `p0 = E* b (A + B)/E` with
/// `A + B = (1/Rx + 1/Ry)/2`, `P = (2/3) pi a b p0` and `delta = p0 b K/E*`; eliminating
/// `b` gives `K_contact = (2 pi kappa E*/3) sqrt(E/(A + B)) / K^1.5`.
fn exact_hertz_constant(rx: f64, ry: f64, e_star: f64) -> f64 {
    let ratio = |kappa: f64| {
        let (k, e) = elliptic_integrals(1.0 - 1.0 / (kappa * kappa));
        (kappa * kappa * e - k) / (k - e)
    };
    let (mut lo, mut hi) = (1.0 + 1e-6, 1e3);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if ratio(mid) < ry / rx {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let kappa = 0.5 * (lo + hi);
    let (k, e) = elliptic_integrals(1.0 - 1.0 / (kappa * kappa));
    let a_plus_b = 0.5 * (1.0 / rx + 1.0 / ry);
    2.0 * PI * kappa * e_star / 3.0 * (e / a_plus_b).sqrt() / k.powf(1.5)
}

#[test]
fn elliptic_integrals_match_tabulated_values() {
    // Abramowitz & Stegun table 17.5: K(0.5) = 1.854074677, E(0.5) = 1.350643881.
    let (k, e) = elliptic_integrals(0.5);
    assert!((k - 1.854_074_677).abs() < 1e-9 && (e - 1.350_643_881).abs() < 1e-9);
    let (k0, e0) = elliptic_integrals(0.0);
    assert!((k0 - PI / 2.0).abs() < 1e-15 && (e0 - PI / 2.0).abs() < 1e-15);
}

#[test]
fn hamrock_brewe_constants_agree_with_the_exact_hertz_solution() {
    let b = bearing_6205();
    let (d, dm, f) = (b.ball_diameter, b.pitch_diameter, 0.52);
    // Curvature sums: ball 2/D in both directions; the inner race is convex with radius
    // (d_m - D)/2 around the axis, the outer race concave with (d_m + D)/2; across, the
    // groove of radius f D is concave.
    let across = 1.0 / (2.0 / d - 1.0 / (f * d));
    let inner_rx = 1.0 / (2.0 / d + 2.0 / (dm - d));
    let outer_rx = 1.0 / (2.0 / d - 2.0 / (dm + d));
    let e_star = b.youngs_modulus / (2.0 * (1.0 - b.poisson_ratio.powi(2)));
    let exact_i = exact_hertz_constant(inner_rx, across, e_star);
    let exact_o = exact_hertz_constant(outer_rx, across, e_star);
    let hc = b.contact();
    eprintln!(
        "K_i {:.5e} (exact {:.5e}, {:+.2} %), K_o {:.5e} (exact {:.5e}, {:+.2} %), K_n {:.5e}",
        hc.inner,
        exact_i,
        100.0 * (hc.inner / exact_i - 1.0),
        hc.outer,
        exact_o,
        100.0 * (hc.outer / exact_o - 1.0),
        hc.combined
    );
    assert!(rel(hc.inner, exact_i) < 0.03);
    assert!(rel(hc.outer, exact_o) < 0.03);
    // The two contacts in series with one load: deflections add.
    let exact_n = (exact_i.powf(-2.0 / 3.0) + exact_o.powf(-2.0 / 3.0)).powf(-1.5);
    assert!(rel(hc.combined, exact_n) < 0.03);
    assert!(rel(hc.combined, 9.4e9) < 0.10, "K_n {}", hc.combined);
}

// 2. Stribeck load distribution --------------------------------------------------------

/// Most loaded ball of a zero-clearance bearing whose ball set is symmetric about the load
/// (along x): the rings move along the load by `delta_r`, ball `k` at `psi_k` is squeezed
/// by `delta_r cos(psi_k)`, so `Q_k = Q_0 cos(psi_k)^1.5` (the Stribeck distribution with
/// `eps = 0.5`; `Q_0` is the load a ball on the load line would carry) and the balance
/// `F_r = sum_k Q_k cos(psi_k)` gives `Q_0 = F_r / sum cos(psi_k)^2.5`.
fn stribeck_q_max(balls: u32, cage: f64, load: f64) -> f64 {
    let cosines: Vec<f64> = (0..balls)
        .map(|k| (TAU * f64::from(k) / f64::from(balls) + cage).cos())
        .filter(|c| *c > 0.0)
        .collect();
    let q0 = load / cosines.iter().map(|c| c.powf(2.5)).sum::<f64>();
    cosines.iter().map(|c| q0 * c.powf(1.5)).fold(0.0, f64::max)
}

fn computed_q_max(b: &BallBearing, load: f64, cage: f64) -> f64 {
    let u = b
        .static_displacement(Vector2::new(load, 0.0), cage, 0.0)
        .unwrap();
    b.ball_loads(u, cage, 0.0)
        .iter()
        .map(|l| l.inner)
        .fold(0.0, f64::max)
}

#[test]
fn load_distribution_follows_stribeck() {
    let b = bearing_6205();
    let f = 1000.0;
    // A ball on the load line (Nb Q_max/F_r = 4.385), and two balls straddling it at
    // +-20 deg (3.969): the most loaded ball then sits off the line.
    for cage in [0.0, PI / 9.0] {
        let q = computed_q_max(&b, f, cage);
        let expected = stribeck_q_max(9, cage, f);
        eprintln!(
            "9 balls, cage {cage:.4}: Q_max Nb / F_r = {:.4}",
            q * 9.0 / f
        );
        assert!(rel(q, expected) < 1e-9, "{q} vs {expected}");
        assert!((3.9..4.4).contains(&(q * 9.0 / f)));
    }
    // First sample of the passage, load along x at cage angle 0: same figure.
    let passage = b
        .stiffness_over_ball_passage(Vector2::new(f, 0.0), 0.0, 3)
        .unwrap();
    let q0 = passage.ball_loads.iter().copied().fold(0.0, f64::max);
    assert!(rel(q0, stribeck_q_max(9, 0.0, f)) < 1e-9);
    assert_eq!(passage.ball_loads.len(), 9);
}

#[test]
fn many_balls_give_the_catalogue_ratio_4_37() {
    // Nb -> infinity: Nb Q_max / F_r -> 2 pi / integral(cos^2.5, -pi/2, pi/2) = 4.370.
    let n = 20_000;
    let h = PI / f64::from(n);
    let integral: f64 = (0..n)
        .map(|j| (-PI / 2.0 + (f64::from(j) + 0.5) * h).cos().powf(2.5) * h)
        .sum();
    let limit = TAU / integral;
    assert!((limit - 4.37).abs() < 0.005, "{limit}");
    let b = BallBearing {
        balls: 40,
        ball_diameter: 3e-3,
        pitch_diameter: 60e-3,
        ..bearing_6205()
    };
    b.validate("many").unwrap();
    let q = computed_q_max(&b, 2000.0, 0.0);
    eprintln!(
        "40 balls: Q_max Nb / F_r = {:.4} (limit {limit:.4})",
        q * 40.0 / 2000.0
    );
    assert!(rel(q, stribeck_q_max(40, 0.0, 2000.0)) < 1e-9);
    assert!(rel(q * 40.0 / 2000.0, limit) < 0.01);
}

// 3. Radial stiffness ------------------------------------------------------------------

#[test]
fn radial_stiffness_matches_the_sanity_figure_and_grows_as_the_cube_root() {
    let b = bearing_6205();
    let one = b
        .stiffness_over_ball_passage(Vector2::new(1000.0, 0.0), 0.0, 8)
        .unwrap();
    let eight = b
        .stiffness_over_ball_passage(Vector2::new(8000.0, 0.0), 0.0, 8)
        .unwrap();
    eprintln!(
        "1 kN: radial stiffness mean {:.4e}, min {:.4e}, max {:.4e} N/m; 8 kN / 1 kN = {:.6}",
        one.mean_radial_stiffness(),
        one.min_radial_stiffness(),
        one.max_radial_stiffness(),
        eight.mean_radial_stiffness() / one.mean_radial_stiffness()
    );
    assert!(rel(one.mean_radial_stiffness(), 1.1e8) < 0.15);
    // Q ~ delta^1.5 with no clearance: F ~ u^1.5, so K = dF/du ~ F^(1/3); 8^(1/3) = 2.
    for (k8, k1) in eight.radial_stiffness.iter().zip(&one.radial_stiffness) {
        assert!(rel(k8 / k1, 2.0) < 0.02);
    }
    assert!(one.min_radial_stiffness() <= one.mean_radial_stiffness());
    assert!(one.mean_radial_stiffness() <= one.max_radial_stiffness());
    let mean = one.mean_stiffness();
    assert!(rel(mean[(0, 0)], one.mean_radial_stiffness()) < 1e-12);
}

// 4. Symmetric, positive (semi-)definite -----------------------------------------------

fn loaded_balls_non_collinear(b: &BallBearing, u: Vector2<f64>, cage: f64, fc: f64) -> bool {
    let angles: Vec<f64> = b
        .ball_loads(u, cage, fc)
        .iter()
        .enumerate()
        .filter(|(_, l)| l.inner > 0.0)
        .map(|(k, _)| TAU * k as f64 / f64::from(b.balls) + cage)
        .collect();
    angles
        .iter()
        .any(|a| angles.iter().any(|c| (a - c).sin().abs() > 1e-6))
}

#[test]
fn stiffness_matrices_are_symmetric_and_positive() {
    for c in [0.0, 20e-6, -5e-6] {
        let b = with_clearance(c);
        for j in 0..23 {
            let cage = 0.137 * f64::from(j);
            for (magnitude, direction) in
                [(10.0, 0.0_f64), (300.0, 1.0), (1000.0, 2.5), (6000.0, 4.0)]
            {
                let load = Vector2::new(direction.cos(), direction.sin()) * magnitude;
                let u = b.static_displacement(load, cage, 2.0).unwrap();
                let k = b.force_and_stiffness(u.x, u.y, cage, 2.0).1;
                assert_eq!(k[(0, 1)], k[(1, 0)]);
                let eig = k.symmetric_eigenvalues();
                let (lo, hi) = (eig.min(), eig.max());
                assert!(lo >= -1e-9 * hi, "c {c}, cage {cage}: {eig}");
                if loaded_balls_non_collinear(&b, u, cage, 2.0) {
                    assert!(lo > 1e-6 * hi, "c {c}, cage {cage}, load {load}: {eig}");
                }
            }
        }
    }
}

#[test]
fn a_single_loaded_ball_gives_a_singular_matrix() {
    // Large clearance, displacement toward ball 0 only: one ball, K = k n n^T.
    let b = with_clearance(100e-6);
    let (_, k) = b.force_and_stiffness(55e-6, 0.0, 0.0, 0.0);
    assert!(k[(0, 0)] > 0.0);
    assert!(
        k[(1, 1)].abs() < 1e-20 * k[(0, 0)] && k.determinant().abs() < 1e-12 * k[(0, 0)].powi(2)
    );
}

// 5. Centrifugal force -----------------------------------------------------------------

#[test]
fn centrifugal_force_matches_a_hand_computation() {
    // 6205, inner ring at 10000 rpm, outer fixed, by hand:
    // gamma = 7.94/39.04 = 0.203381; w_cage = 1047.198 (1 - gamma)/2 = 417.109 rad/s;
    // m_b = 7800 pi 0.00794^3 / 6 = 2.044348e-3 kg; F_c = m_b 0.01952 417.109^2 = 6.9428 N.
    let b = bearing_6205();
    let w_cage = b.cage_speed(10_000.0 * TAU / 60.0, 0.0);
    assert!(rel(w_cage, 417.109) < 1e-5);
    assert!(rel(b.ball_mass(), 2.044_348e-3) < 1e-6);
    assert!(rel(b.centrifugal_force(w_cage), 6.9428) < 1e-4);
}

#[test]
fn centrifugal_force_adds_to_the_outer_race_load_of_every_ball() {
    let b = bearing_6205();
    let hc = b.contact();
    let fc = 40.0;
    let cage = 0.2;
    let u = b
        .static_displacement(Vector2::new(800.0, 300.0), cage, fc)
        .unwrap();
    let loads = b.ball_loads(u, cage, fc);
    assert!(loads.iter().filter(|l| l.inner > 0.0).count() >= 3);
    for (k, l) in loads.iter().enumerate() {
        let theta = TAU * k as f64 / 9.0 + cage;
        let approach = u.x * theta.cos() + u.y * theta.sin();
        assert!(
            (l.outer - l.inner - fc).abs() <= 1e-12 * fc,
            "ball {k}: {l:?}"
        );
        if l.inner > 0.0 {
            // The ball's two deflections add up to the approach of the rings.
            let sum = (l.inner / hc.inner).powf(2.0 / 3.0) + (l.outer / hc.outer).powf(2.0 / 3.0);
            assert!(rel(sum, approach) < 1e-10, "ball {k}");
            // Ball stiffness: derivative of the inner load with respect to the approach.
            let h = 1e-6 * approach;
            let dq = b.ball_load(approach + h, fc).inner - b.ball_load(approach - h, fc).inner;
            assert!(rel(l.stiffness, dq / (2.0 * h)) < 1e-6, "ball {k}");
        } else {
            assert!(approach <= (fc / hc.outer).powf(2.0 / 3.0));
            assert_eq!(l.stiffness, 0.0);
        }
    }
}

#[test]
fn centrifugal_force_unloads_the_inner_race_of_lightly_loaded_balls() {
    // The outer race is pre-indented by (F_c/K_o)^(2/3); a smaller approach leaves the
    // ball off the inner race.
    let b = bearing_6205();
    let fc = 50.0;
    let free = (fc / b.contact().outer).powf(2.0 / 3.0);
    assert_eq!(b.ball_load(0.99 * free, fc).inner, 0.0);
    assert!(b.ball_load(1.01 * free, fc).inner > 0.0);
    assert!(b.ball_load(3e-6, fc).inner < b.ball_load(3e-6, 0.0).inner);
}

#[test]
fn the_hot_path_sums_the_ball_by_ball_law() {
    // `ball_set_state` (tabulated law, balls in groups) against the sum over
    // `ball_loads` (each ball by the bracketed iteration), with clearance, a contact
    // angle, and centrifugal forces from none to far above the ball loads.
    let b = BallBearing {
        contact_angle: 0.2,
        ..with_clearance(6e-6)
    };
    let contact = b.ball_set_contact();
    let cos_beta = b.contact_angle.cos();
    for fc in [0.0, 0.03, 5.0, 500.0] {
        for (j, cage) in [0.0, 0.37, 2.9, -41.3].into_iter().enumerate() {
            let angle = 1.1 * j as f64;
            for reach in [2e-6, 8e-6, 20e-6, 60e-6] {
                let u = Vector2::new(angle.cos(), angle.sin()) * reach;
                let state = b.ball_set_state(&contact, u.x, u.y, cage, fc);
                let (mut force, mut stiffness) = (Vector2::zeros(), Matrix2::zeros());
                let (mut loaded, mut max_load, mut load_sum) = (0, 0.0_f64, 0.0);
                for (k, ball) in b.ball_loads(u, cage, fc).iter().enumerate() {
                    let theta = TAU * k as f64 / f64::from(b.balls) + cage;
                    let n = Vector2::new(theta.cos(), theta.sin());
                    force += ball.inner * cos_beta * n;
                    stiffness += ball.stiffness * cos_beta * cos_beta * n * n.transpose();
                    if ball.inner > 0.0 {
                        loaded += 1;
                        max_load = max_load.max(ball.inner);
                        load_sum += ball.inner;
                    }
                }
                let case = format!("fc {fc}, cage {cage}, u {u:?}");
                assert_eq!(state.loaded_balls, loaded, "{case}");
                assert!(
                    (state.max_ball_load - max_load).abs() <= 1e-12 * max_load,
                    "{case}"
                );
                assert!((state.force - force).norm() <= 1e-12 * load_sum, "{case}");
                assert!(
                    (state.stiffness - stiffness).norm() <= 1e-12 * stiffness.norm(),
                    "{case}"
                );
            }
        }
    }
}

// 6. Force balance and tangent matrix --------------------------------------------------

#[test]
fn static_displacement_balances_the_load_and_the_tangent_is_the_derivative() {
    let cases = [
        (0.0, 1000.0, 0.0, 0.0),
        (0.0, 3000.0, 0.7, 0.0),
        (20e-6, 500.0, 2.0, 5.0),
        (-8e-6, 200.0, 3.5, 20.0),
        (5e-6, 8000.0, 5.9, 60.0),
    ];
    for (c, magnitude, direction, fc) in cases {
        let b = with_clearance(c);
        for cage in [0.0, 0.11, 0.31] {
            let load = Vector2::new(f64::cos(direction), f64::sin(direction)) * magnitude;
            let u = b.static_displacement(load, cage, fc).unwrap();
            let (f, k) = b.force_and_stiffness(u.x, u.y, cage, fc);
            assert!(
                (f - load).norm() <= 1e-9 * magnitude,
                "c {c}, cage {cage}: {f} vs {load}"
            );
            let h = 1e-5 * u.norm();
            let mut fd = Matrix2::zeros();
            for axis in 0..2 {
                let e = Vector2::ith(axis, h);
                let plus = b.force_and_stiffness(u.x + e.x, u.y + e.y, cage, fc).0;
                let minus = b.force_and_stiffness(u.x - e.x, u.y - e.y, cage, fc).0;
                fd.set_column(axis, &((plus - minus) / (2.0 * h)));
            }
            assert!(
                (fd - k).norm() < 1e-4 * k.norm(),
                "c {c}, cage {cage}: {k} vs {fd}"
            );
        }
    }
}

/// Deterministic uniform numbers in [0, 1) (a 64-bit LCG), for parameter sweeps.
fn uniform(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    (*seed >> 11) as f64 / (1_u64 << 53) as f64
}

#[test]
fn static_solution_converges_over_the_parameter_ranges() {
    // Balls 3..100, contact angle up to 45 deg, conformity 0.505..0.6, clearance -50..200 um
    // (the gearbox parameter ranges), loads 1 mN..100 kN, centrifugal force 0..1 kN.
    let mut seed = 2024;
    for _ in 0..3000 {
        let mut r = || uniform(&mut seed);
        let balls = 3 + (r() * 97.0) as u32;
        let pitch = 0.02 + 0.1 * r();
        let b = BallBearing {
            balls,
            ball_diameter: pitch * (PI / f64::from(balls)).sin() * (0.2 + 0.75 * r()),
            pitch_diameter: pitch,
            contact_angle: 0.785 * r(),
            inner_conformity: 0.505 + 0.095 * r(),
            outer_conformity: 0.505 + 0.095 * r(),
            diametral_clearance: -50e-6 + 250e-6 * r(),
            ..bearing_6205()
        };
        let magnitude = 10_f64.powf(-3.0 + 8.0 * r());
        let direction = TAU * r();
        let (cage, fc) = (
            TAU * r(),
            if r() < 0.3 {
                0.0
            } else {
                10_f64.powf(-3.0 + 6.0 * r())
            },
        );
        let load = Vector2::new(direction.cos(), direction.sin()) * magnitude;
        let u = b.static_displacement(load, cage, fc).unwrap();
        let (f, _) = b.force_and_stiffness(u.x, u.y, cage, fc);
        // Balanced to 1e-9 of the load unless the load is tiny next to a preload.
        let scale = magnitude.max(
            1e-4 * b
                .ball_loads(u, cage, fc)
                .iter()
                .map(|l| l.inner)
                .sum::<f64>(),
        );
        assert!(
            (f - load).norm() <= 1e-9 * scale,
            "{b:?}, load {load}, fc {fc}"
        );
    }
}

#[test]
fn zero_load_gives_zero_displacement() {
    for c in [0.0, 20e-6, -5e-6] {
        let u = with_clearance(c)
            .static_displacement(Vector2::zeros(), 0.4, 3.0)
            .unwrap();
        assert_eq!(u, Vector2::zeros());
    }
}

// 7. Clearance and preload -------------------------------------------------------------

#[test]
fn clearance_loads_fewer_balls_and_softens_the_bearing() {
    let load = Vector2::new(1000.0, 0.0);
    let loaded = |b: &BallBearing| {
        let u = b.static_displacement(load, 0.0, 0.0).unwrap();
        b.ball_loads(u, 0.0, 0.0)
            .iter()
            .filter(|l| l.inner > 0.0)
            .count()
    };
    let tight = bearing_6205();
    let loose = with_clearance(20e-6);
    assert!(
        loaded(&loose) < loaded(&tight),
        "{} vs {}",
        loaded(&loose),
        loaded(&tight)
    );
    let k_tight = static_matrix(&tight, 1000.0, 0.0, 0.0, 0.0)[(0, 0)];
    let k_loose = static_matrix(&loose, 1000.0, 0.0, 0.0, 0.0)[(0, 0)];
    assert!(k_loose < k_tight);
}

#[test]
fn preload_gives_isotropic_stiffness_at_zero_load() {
    // Every ball squeezed by -c/2 = 5 um: k_b = 1.5 K_n sqrt(5 um), and sum n n^T = Nb/2 I
    // for Nb >= 3 evenly spaced balls.
    let b = with_clearance(-10e-6);
    let (f, k) = b.force_and_stiffness(0.0, 0.0, 0.3, 0.0);
    let k_ball = 1.5 * b.contact().combined * 5e-6_f64.sqrt();
    assert!(f.norm() < 1e-9 * k_ball * 5e-6);
    assert!(rel(k[(0, 0)], 4.5 * k_ball) < 1e-9 && rel(k[(1, 1)], 4.5 * k_ball) < 1e-9);
    assert!(k[(0, 1)].abs() < 1e-9 * k_ball);
}

// 8. Varying-compliance frequency and periodicity --------------------------------------

#[test]
fn varying_compliance_frequency_is_the_ball_pass_frequency() {
    // Inner ring at 1000 rpm, outer fixed, by hand: f_s = 16.6667 Hz, gamma = 0.203381,
    // BPFO = 9/2 f_s (1 - gamma) = 59.7464 Hz, BPFI = 9/2 f_s (1 + gamma) = 90.2536 Hz.
    let b = bearing_6205();
    let w = 1000.0 * TAU / 60.0;
    let bpfo = b.varying_compliance_frequency_hz(w, 0.0, LoadedRing::Outer);
    let bpfi = b.varying_compliance_frequency_hz(w, 0.0, LoadedRing::Inner);
    assert!(rel(bpfo, 59.7464) < 1e-5, "{bpfo}");
    assert!(rel(bpfi, 90.2536) < 1e-5, "{bpfi}");
    assert!(rel(b.diameter_ratio(), 0.203_381) < 1e-5);
}

#[test]
fn stiffness_repeats_after_one_ball_spacing() {
    let b = with_clearance(5e-6);
    let load = Vector2::new(700.0, -400.0);
    let passage = b.stiffness_over_ball_passage(load, 3.0, 12).unwrap();
    assert_eq!(passage.cage_angle.len(), 12);
    assert!(passage
        .cage_angle
        .iter()
        .all(|a| (0.0..TAU / 9.0).contains(a)));
    for (j, &angle) in passage.cage_angle.iter().enumerate() {
        let shifted = angle + TAU / 9.0;
        let u = b.static_displacement(load, shifted, 3.0).unwrap();
        let k = b.force_and_stiffness(u.x, u.y, shifted, 3.0).1;
        assert!(
            (k - passage.stiffness[j]).norm() < 1e-9 * k.norm(),
            "sample {j}"
        );
        assert!(
            (u - passage.displacement[j]).norm() < 1e-9 * u.norm(),
            "sample {j}"
        );
    }
    // And it does vary within the passage.
    assert!(passage.max_radial_stiffness() > 1.01 * passage.min_radial_stiffness());
}

// 9. Invalid input ---------------------------------------------------------------------

fn message(b: BallBearing) -> String {
    b.validate("planet").unwrap_err().to_string()
}

#[test]
fn the_reference_bearing_is_valid() {
    assert_eq!(bearing_6205().validate("sun"), Ok(()));
}

#[test]
fn ball_larger_than_pitch_diameter_is_rejected() {
    let m = message(BallBearing {
        ball_diameter: 0.05,
        pitch_diameter: 0.03,
        ..bearing_6205()
    });
    assert_eq!(
        m,
        "bearing `planet`: ball_diameter 0.05 m must be below pitch_diameter 0.03 m"
    );
}

#[test]
fn conformity_at_or_below_half_is_rejected() {
    let m = message(BallBearing {
        inner_conformity: 0.5,
        ..bearing_6205()
    });
    assert!(
        m.contains("inner_conformity 0.5 must be") && m.contains("above 0.5"),
        "{m}"
    );
    let m = message(BallBearing {
        outer_conformity: 0.3,
        ..bearing_6205()
    });
    assert!(m.contains("outer_conformity 0.3 must be"), "{m}");
}

#[test]
fn flat_groove_outside_the_hamrock_brewe_range_is_rejected() {
    // f_o = 5: Ry = 5 D / 9 = 0.0044 m < Rx = D (d_m + D)/(2 d_m) = 0.0048 m.
    let m = message(BallBearing {
        outer_conformity: 5.0,
        ..bearing_6205()
    });
    assert!(
        m.contains("outer_conformity 5 must be") && m.contains("Ry"),
        "{m}"
    );
}

#[test]
fn too_many_balls_are_rejected() {
    // Centres d_m sin(pi/16) = 7.62 mm apart, less than D = 7.94 mm; 15 balls still fit.
    let m = message(BallBearing {
        balls: 16,
        ..bearing_6205()
    });
    assert!(m.starts_with("bearing `planet`: balls 16 must be"), "{m}");
    assert!(m.contains("0.00794 m"), "{m}");
    assert!(BallBearing {
        balls: 15,
        ..bearing_6205()
    }
    .validate("p")
    .is_ok());
}

#[test]
fn zero_or_two_balls_are_rejected() {
    let m = message(BallBearing {
        balls: 0,
        ..bearing_6205()
    });
    assert_eq!(m, "bearing `planet`: balls 0 must be at least 3");
    assert!(message(BallBearing {
        balls: 2,
        ..bearing_6205()
    })
    .contains("balls 2"));
}

#[test]
fn negative_modulus_is_rejected() {
    let m = message(BallBearing {
        youngs_modulus: -2e11,
        ..bearing_6205()
    });
    assert_eq!(
        m,
        "bearing `planet`: youngs_modulus -200000000000 Pa must be finite and positive"
    );
}

#[test]
fn poisson_ratio_outside_zero_to_half_is_rejected() {
    let m = message(BallBearing {
        poisson_ratio: 0.5,
        ..bearing_6205()
    });
    assert_eq!(m, "bearing `planet`: poisson_ratio 0.5 must be in [0, 0.5)");
}

#[test]
fn non_finite_values_are_rejected() {
    let m = message(BallBearing {
        density: f64::NAN,
        ..bearing_6205()
    });
    assert_eq!(
        m,
        "bearing `planet`: density NaN kg/m3 must be finite and positive"
    );
    let m = message(BallBearing {
        pitch_diameter: f64::INFINITY,
        ..bearing_6205()
    });
    assert!(m.contains("pitch_diameter inf m"), "{m}");
    let m = message(BallBearing {
        diametral_clearance: f64::NAN,
        ..bearing_6205()
    });
    assert!(
        m.contains("diametral_clearance NaN m must be finite"),
        "{m}"
    );
    let m = message(BallBearing {
        contact_angle: f64::NEG_INFINITY,
        ..bearing_6205()
    });
    assert!(m.contains("contact_angle -inf rad"), "{m}");
}

#[test]
fn invalid_arguments_of_the_static_solution_are_rejected() {
    let b = bearing_6205();
    let e = b
        .static_displacement(Vector2::new(f64::NAN, 0.0), 0.0, 0.0)
        .unwrap_err();
    assert_eq!(e.to_string(), "load x NaN N must be finite");
    let e = b
        .static_displacement(Vector2::new(1.0, 0.0), 0.0, -1.0)
        .unwrap_err();
    assert!(e.to_string().contains("centrifugal force -1 N"), "{e}");
    let e = b
        .stiffness_over_ball_passage(Vector2::new(1.0, 0.0), 0.0, 0)
        .unwrap_err();
    assert_eq!(e.to_string(), "samples 0 must be at least 1");
    let bad = BallBearing { balls: 1, ..b };
    let e = bad
        .static_displacement(Vector2::new(1.0, 0.0), 0.0, 0.0)
        .unwrap_err();
    assert!(
        matches!(
            e,
            BearingError::InvalidParameter {
                quantity: "balls",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn nan_displacement_in_the_hot_path_gives_nan_not_a_panic() {
    let (f, _) = bearing_6205().force_and_stiffness(f64::NAN, 0.0, 0.0, 0.0);
    assert!(f.x.is_nan());
}
