//! The Whipple-Carvallo benchmark bicycle against the published benchmark
//! (Meijaard, Papadopoulos, Ruina & Schwab 2007, Proc. R. Soc. A 463:1955).
//!
//! Every number in `PAPER_*` below is transcribed from that paper: the
//! matrices from section 5 (eqs. for M, C1, K0, K2 printed to 14 decimals),
//! the eigenvalues from Table 2 (speeds 0 to 10 m/s in steps of 1 m/s) and
//! the boundary speeds from Table 2(a). The transcriptions were cross-read
//! against the Table 2 values quoted in public benchmark-bicycle test suites
//! (e.g. the Whipple eigenvalue test of Dale Lukas Peterson, and a
//! `test_published_eigenvalues` of a Python port); where those suites round
//! the castering root to 13 decimals (3 and 6 m/s) that rounding is kept,
//! and is 1000 times below the 1e-10 tolerance. Everything under test is
//! computed from the 25 parameters, never from these numbers.

// Published numbers are kept digit for digit as printed, even where f64
// cannot hold the last one.
#![allow(clippy::excessive_precision)]

use leanest_sim::whipple::{
    eigen_table, AppendixA, BenchmarkParams, Complex, LinearModel, Weave, WhippleError,
};

const PAPER_M: [[f64; 2]; 2] = [
    [80.81722, 2.31941332208709],
    [2.31941332208709, 0.29784188199686],
];
const PAPER_C1: [[f64; 2]; 2] = [
    [0.0, 33.86641391492494],
    [-0.85035641456978, 1.68540397397560],
];
const PAPER_K0: [[f64; 2]; 2] = [
    [-80.95, -2.59951685249872],
    [-2.59951685249872, -0.80329488458618],
];
const PAPER_K2: [[f64; 2]; 2] = [[0.0, 76.59734589573222], [0.0, 2.65431523794604]];

/// Table 2 row: speed, weave (re, im; at 0 m/s two real roots), capsize, castering.
struct Row {
    v: f64,
    weave: Weave,
    capsize: f64,
    castering: f64,
}

const fn osc(re: f64, im: f64) -> Weave {
    Weave::Oscillatory(Complex { re, im })
}

#[rustfmt::skip]
const PAPER_TABLE_2: [Row; 11] = [
    Row { v: 0.0, weave: Weave::Real([3.13164324790656, 5.53094371765393]), capsize: -3.13164324790656, castering: -5.53094371765393 },
    Row { v: 1.0, weave: osc(3.52696170990070, 0.80774027519930), capsize: -3.13423125066578, castering: -7.11008014637442 },
    Row { v: 2.0, weave: osc(2.68234517512745, 1.68066296590675), capsize: -3.07158645641514, castering: -8.67387984831735 },
    Row { v: 3.0, weave: osc(1.70675605663975, 2.31582447384325), capsize: -2.63366137253667, castering: -10.35101467245920 },
    Row { v: 4.0, weave: osc(0.41325331521125, 3.07910818603206), capsize: -1.42944427361326, castering: -12.15861426576447 },
    Row { v: 5.0, weave: osc(-0.77534188219585, 4.46486771378823), capsize: -0.32286642900409, castering: -14.07838969279822 },
    Row { v: 6.0, weave: osc(-1.52644486584142, 5.87673060598709), capsize: -0.00406690076970, castering: -16.08537123098030 },
    Row { v: 7.0, weave: osc(-2.13875644258362, 7.19525913329805), capsize: 0.10268170574766, castering: -18.15788466125262 },
    Row { v: 8.0, weave: osc(-2.69348683581097, 8.46037971396931), capsize: 0.14327879765713, castering: -20.27940894394569 },
    Row { v: 9.0, weave: osc(-3.21675402252485, 9.69377351531791), capsize: 0.15790184030917, castering: -22.43788559040858 },
    Row { v: 10.0, weave: osc(-3.72016840437287, 10.90681139476287), capsize: 0.16105338653172, castering: -24.62459635017404 },
];

/// Table 2(a): weave and capsize speeds, the weave frequency at the weave
/// speed, and the speed where the two real roots merge into the weave.
const PAPER_WEAVE_SPEED: f64 = 4.29238253634111;
const PAPER_CAPSIZE_SPEED: f64 = 6.02426201538837;
const PAPER_WEAVE_FREQUENCY_AT_WEAVE_SPEED: f64 = 3.43503384866144;
const PAPER_BIFURCATION_SPEED: f64 = 0.68428307889246;
const PAPER_BIFURCATION_ROOT: f64 = 3.78290405129320;

/// The paper prints 14 decimals, so a faithful model agrees to ~5e-15 plus
/// round-off; 1e-10 is the brief's acceptance bound.
const TABLE_TOL: f64 = 1e-10;

fn benchmark() -> LinearModel {
    LinearModel::from_params(&BenchmarkParams::default()).expect("the benchmark is valid")
}

fn assert_matrix(name: &str, got: [[f64; 2]; 2], want: [[f64; 2]; 2], tol: f64) {
    for i in 0..2 {
        for j in 0..2 {
            let err = (got[i][j] - want[i][j]).abs();
            assert!(
                err <= tol,
                "{name}[{i}][{j}] = {:.17} vs paper {:.14} (err {err:e})",
                got[i][j],
                want[i][j]
            );
        }
    }
}

#[test]
fn matrices_match_the_paper() {
    let m = benchmark();
    // 14 printed decimals: rounding leaves at most 5e-15 per entry.
    let tol = 1e-13;
    assert_matrix("M", m.m, PAPER_M, tol);
    assert_matrix("C1", m.c1, PAPER_C1, tol);
    assert_matrix("K0", m.k0, PAPER_K0, tol);
    assert_matrix("K2", m.k2, PAPER_K2, tol);
    assert_eq!(m.g, 9.81);
}

#[test]
fn appendix_a_totals_follow_from_the_parts() {
    let a = AppendixA::from_params(&BenchmarkParams::default());
    // mT zT = -(0.3*2 + 0.9*85 + 0.7*4 + 0.35*3) = -80.95 kg m exactly.
    assert!((a.m_t - 94.0).abs() < 1e-12);
    assert!((a.m_t * a.z_t + 80.95).abs() < 1e-12);
    // Steer-axis inertia of the front assembly is a positive quantity.
    assert!(a.i_all > 0.0);
}

#[test]
fn eigenvalues_reproduce_table_2_at_every_speed() {
    let model = benchmark();
    for row in &PAPER_TABLE_2 {
        let eigs = model.eigenvalues(row.v);
        let modes = model.modes(row.v).expect("benchmark structure");
        match (modes.weave, row.weave) {
            (Weave::Real(got), Weave::Real(want)) => {
                for k in 0..2 {
                    assert!(
                        (got[k] - want[k]).abs() < TABLE_TOL,
                        "v={} weave {got:?} vs {want:?}",
                        row.v
                    );
                }
            }
            (Weave::Oscillatory(got), Weave::Oscillatory(want)) => {
                assert!(
                    (got - want).norm() < TABLE_TOL,
                    "v={} weave {got} vs {want}",
                    row.v
                );
            }
            (got, want) => panic!("v={}: weave {got:?}, paper {want:?}", row.v),
        }
        assert!(
            (modes.capsize - row.capsize).abs() < TABLE_TOL,
            "v={} capsize {} vs {}",
            row.v,
            modes.capsize,
            row.capsize
        );
        assert!(
            (modes.castering - row.castering).abs() < TABLE_TOL,
            "v={} castering {} vs {}",
            row.v,
            modes.castering,
            row.castering
        );

        // The documented order: ascending real part, pair as [-im, +im].
        let mut want: Vec<Complex<f64>> = vec![
            Complex::new(row.capsize, 0.0),
            Complex::new(row.castering, 0.0),
        ];
        match row.weave {
            Weave::Real([a, b]) => want.extend([Complex::new(a, 0.0), Complex::new(b, 0.0)]),
            Weave::Oscillatory(z) => want.extend([z.conj(), z]),
        }
        want.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        for (got, want) in eigs.iter().zip(&want) {
            assert!(
                (got - want).norm() < TABLE_TOL,
                "v={}: {eigs:?} vs {want:?}",
                row.v
            );
        }
    }
}

#[test]
fn weave_pair_at_5_m_per_s() {
    let eigs = benchmark().eigenvalues(5.0);
    let want = Complex::new(-0.77534188219585, 4.46486771378823);
    assert!((eigs[1] - want.conj()).norm() < TABLE_TOL, "{eigs:?}");
    assert!((eigs[2] - want).norm() < TABLE_TOL, "{eigs:?}");
    assert_eq!(eigs[1], eigs[2].conj(), "exact conjugates");
}

#[test]
fn weave_and_capsize_speeds_match_table_2a() {
    let model = benchmark();
    let (weave, capsize) = model
        .self_stable_range()
        .expect("benchmark is self-stable somewhere");
    assert!(
        (weave - PAPER_WEAVE_SPEED).abs() < TABLE_TOL,
        "weave speed {weave:.15}"
    );
    assert!(
        (capsize - PAPER_CAPSIZE_SPEED).abs() < TABLE_TOL,
        "capsize speed {capsize:.15}"
    );
    let at_weave = model.modes(weave).expect("structure");
    assert!((at_weave.weave.frequency() - PAPER_WEAVE_FREQUENCY_AT_WEAVE_SPEED).abs() < TABLE_TOL);
    // Stable strictly inside, unstable either side (Table 2 rows 3, 5, 7).
    assert!(!model.modes(3.0).unwrap().is_stable());
    assert!(model.modes(5.0).unwrap().is_stable());
    assert!(!model.modes(7.0).unwrap().is_stable());
}

#[test]
fn capsize_speed_is_where_the_stiffness_determinant_vanishes() {
    // A real root crosses s = 0 where a0 = det(g K0 + v^2 K2) = 0. K2 has a
    // zero first column, so this determinant is linear in v^2:
    // v^2 = g (K0_01 K0_10 - K0_00 K0_11) / (K0_00 K2_11 - K2_01 K0_10).
    let m = benchmark();
    let (k0, k2) = (m.k0, m.k2);
    let v2 = m.g * (k0[0][1] * k0[1][0] - k0[0][0] * k0[1][1])
        / (k0[0][0] * k2[1][1] - k2[0][1] * k0[1][0]);
    let closed_form = v2.sqrt();
    let found = m.capsize_speed().unwrap();
    assert!(
        (found - closed_form).abs() < 1e-12,
        "{found:.15} vs {closed_form:.15}"
    );
    assert!((closed_form - PAPER_CAPSIZE_SPEED).abs() < TABLE_TOL);
}

#[test]
fn weave_speed_is_where_the_hurwitz_determinant_vanishes() {
    // Roots +-i w of a4 s^4 + a3 s^3 + a2 s^2 + a1 s + a0 need a1 = a3 w^2 and
    // a0 - a2 w^2 + a4 w^4 = 0, i.e. H = a0 a3^2 - a1 a2 a3 + a1^2 a4 = 0.
    // Bisect H on [4, 5] (Table 2: weave unstable at 4, stable at 5),
    // independently of the eigenvalue code.
    let m = benchmark();
    let h = |v: f64| {
        let [a0, a1, a2, a3, a4] = m.characteristic_polynomial(v);
        a0 * a3 * a3 - a1 * a2 * a3 + a1 * a1 * a4
    };
    let (mut lo, mut hi) = (4.0, 5.0);
    let lo_sign = h(lo).signum();
    assert_ne!(
        lo_sign,
        h(hi).signum(),
        "H changes sign across the weave speed"
    );
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if h(mid).signum() == lo_sign {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let found = m.weave_speed().unwrap();
    assert!(
        (found - 0.5 * (lo + hi)).abs() < 1e-12,
        "{found:.15} vs Hurwitz {lo:.15}"
    );
}

#[test]
fn weave_is_born_from_two_real_roots_at_the_bifurcation_speed() {
    let model = benchmark();
    assert!(matches!(model.modes(0.5).unwrap().weave, Weave::Real(_)));
    assert!(matches!(
        model.modes(0.9).unwrap().weave,
        Weave::Oscillatory(_)
    ));
    // At a double root the eigenvalue moves as sqrt(v - vb): the 5e-15
    // rounding of the printed speed, times a slope of order 10, moves it by
    // ~sqrt(5e-14) ~ 2e-7, and the double root itself is only computable to
    // ~sqrt(eps) ~ 1e-8 relative. Hence 1e-6.
    let modes = model.modes(PAPER_BIFURCATION_SPEED).unwrap();
    let (re, im) = match modes.weave {
        Weave::Real([a, b]) => (0.5 * (a + b), 0.5 * (b - a)),
        Weave::Oscillatory(z) => (z.re, z.im),
    };
    assert!((re - PAPER_BIFURCATION_ROOT).abs() < 1e-6, "{modes:?}");
    assert!(im.abs() < 1e-6, "{modes:?}");
}

#[test]
fn eigenvalues_are_roots_and_obey_vieta() {
    let model = benchmark();
    for n in 0..=60 {
        let v = n as f64 * 0.25;
        let eigs = model.eigenvalues(v);
        let p = model.characteristic_polynomial(v);
        let scale: f64 = eigs.iter().map(|z| z.norm()).fold(1.0, f64::max);
        for z in eigs {
            // |p(z)| relative to the size of its largest term.
            let (mut value, mut size) = (Complex::new(0.0, 0.0), 0.0);
            for (k, a) in p.iter().enumerate() {
                value += z.powi(k as i32) * *a;
                size += a.abs() * z.norm().powi(k as i32);
            }
            assert!(
                value.norm() <= 1e-13 * size,
                "v={v} residual {} of {size}",
                value.norm()
            );
        }
        // Sum of roots = -a3/a4, product = a0/a4.
        let sum: Complex<f64> = eigs.iter().sum();
        let product: Complex<f64> = eigs.iter().product();
        assert!(
            (sum.re + p[3] / p[4]).abs() < 1e-12 * scale && sum.im.abs() < 1e-12 * scale,
            "v={v}"
        );
        assert!(
            (product.re - p[0] / p[4]).abs() < 1e-12 * scale.powi(4),
            "v={v}"
        );
        // Conjugate symmetry is exact.
        let upper: Vec<_> = eigs.iter().filter(|z| z.im > 0.0).collect();
        for z in upper {
            assert!(eigs.contains(&z.conj()), "v={v}: {eigs:?}");
        }
    }
}

#[test]
fn eigenvalues_are_accurate_to_1e_12() {
    // Reference: the same Appendix A equations and quartic evaluated in
    // 40-digit arithmetic (mpmath `polyroots`), rounded to 17 digits. Table 2
    // itself is only good to ~6e-13 (its castering root at 7 m/s is
    // -18.15788466125262, the 40-digit value -18.157884661252021), so this
    // is the check that the double-precision pipeline loses < 1e-12.
    let reference = [
        (5.0, Complex::new(-0.77534188219584193, 4.4648677137882251)),
        (5.0, Complex::new(-14.078389692798247, 0.0)),
        (7.0, Complex::new(-18.157884661252021, 0.0)),
        (7.0, Complex::new(0.10268170574766416, 0.0)),
        (10.0, Complex::new(-24.624596350174, 0.0)),
        (10.0, Complex::new(-3.7201684043728757, 10.906811394762882)),
    ];
    let model = benchmark();
    for (v, want) in reference {
        let eigs = model.eigenvalues(v);
        let best = eigs
            .iter()
            .map(|z| (z - want).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(best < 1e-12, "v={v}: {want} not within 1e-12 of {eigs:?}");
    }
    let (weave, capsize) = model.self_stable_range().unwrap();
    assert!((weave - 4.2923825363411039587).abs() < 1e-13, "{weave:.17}");
    assert!(
        (capsize - 6.0242620153883588899).abs() < 1e-13,
        "{capsize:.17}"
    );
}

#[test]
fn eigen_table_rows_serialise_with_re_and_im() {
    let model = benchmark();
    let rows = eigen_table(&model, &[0.0, 5.0]);
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[1].eigenvalues, model.eigenvalues(5.0));
    assert!(rows[1].is_stable() && !rows[0].is_stable());
    let text = toml::to_string(&rows[1]).expect("serialises");
    let back: toml::Table = toml::from_str(&text).expect("valid TOML");
    assert_eq!(back["speed"].as_float(), Some(5.0));
    let im = back["im"].as_array().expect("array");
    assert_eq!(im.len(), 4);
    assert_eq!(im[2].as_float(), Some(rows[1].im()[2]));
    assert_eq!(
        back["re"].as_array().expect("array")[0].as_float(),
        Some(rows[1].re()[0])
    );
}

#[test]
fn toml_override_of_gravity_rescales_speeds_by_sqrt_g() {
    // Substituting s = k s', v = k v', g = k^2 g' into
    // det(M s^2 + v C1 s + g K0 + v^2 K2) scales it by k^4: all eigenvalues
    // and boundary speeds scale with sqrt(g).
    let mars = BenchmarkParams::from_toml_str("g = 3.71").unwrap();
    assert_eq!(
        BenchmarkParams {
            g: 3.71,
            ..Default::default()
        },
        mars
    );
    let model = LinearModel::from_params(&mars).unwrap();
    let k = (3.71_f64 / 9.81).sqrt();
    let weave = model.weave_speed().unwrap();
    assert!((weave - k * PAPER_WEAVE_SPEED).abs() < TABLE_TOL, "{weave}");
    let at_rest = model.modes(0.0).unwrap();
    assert!((at_rest.castering - k * -5.53094371765393).abs() < TABLE_TOL);
}

#[test]
fn toml_override_of_a_heavier_rider_changes_the_stable_range() {
    let heavy = BenchmarkParams::from_toml_str("mB = 100.0\nIBxx = 11.0").unwrap();
    assert_eq!(heavy.m_b, 100.0);
    assert_eq!(heavy.i_bxx, 11.0);
    assert_eq!(heavy.w, 1.02, "untouched keys keep the benchmark values");
    let heavy = LinearModel::from_params(&heavy).unwrap();
    let base = benchmark();
    // mT zT = -(0.6 + 0.9*100 + 2.8 + 1.05) changes K0_00 by exactly -13.5.
    assert!((heavy.k0[0][0] - (base.k0[0][0] - 13.5)).abs() < 1e-12);
    let (w0, c0) = base.self_stable_range().unwrap();
    let (w1, c1) = heavy.self_stable_range().unwrap();
    assert!(
        (w1 - w0).abs() > 1e-3 || (c1 - c0).abs() > 1e-3,
        "{w0} {c0} -> {w1} {c1}"
    );
}

#[test]
fn bad_parameters_give_typed_errors_naming_them() {
    let err = BenchmarkParams::from_toml_str("mB = -5.0").unwrap_err();
    assert!(
        matches!(err, WhippleError::NotPositive { name: "mB", value } if value == -5.0),
        "{err}"
    );
    assert!(err.to_string().contains("mB"));

    let err = BenchmarkParams::from_toml_str("lambda = 1.6").unwrap_err();
    assert!(matches!(err, WhippleError::SteerAxisTilt { .. }), "{err}");

    let err = BenchmarkParams::from_toml_str("IHxz = 0.03").unwrap_err();
    assert!(
        matches!(
            err,
            WhippleError::InertiaNotPositive {
                body: "front frame",
                ..
            }
        ),
        "{err}"
    );

    let err = BenchmarkParams::from_toml_str("wheelbase = 1.1").unwrap_err();
    assert!(matches!(err, WhippleError::Toml(_)), "{err}");
    assert!(err.to_string().contains("wheelbase"), "{err}");

    let err = BenchmarkParams::from_toml_str("w = \"long\"").unwrap_err();
    assert!(matches!(err, WhippleError::Toml(_)), "{err}");

    let nan = BenchmarkParams {
        c: f64::NAN,
        ..Default::default()
    };
    assert!(matches!(
        LinearModel::from_params(&nan),
        Err(WhippleError::NotFinite { name: "c", .. })
    ));
}

#[test]
fn non_finite_speed_gives_nan_not_a_panic() {
    let model = benchmark();
    assert!(model.eigenvalues(f64::NAN).iter().all(|z| z.re.is_nan()));
    assert!(matches!(
        model.modes(f64::INFINITY),
        Err(WhippleError::ModeStructure { .. })
    ));
}
