//! The filters against their definitions.
//!
//! The bilinear map `s = K (z - 1)/(z + 1)` sends `z = e^{j w T}` to
//! `s = j K tan(w T / 2)`; so the discrete response at `w` must equal the
//! continuous prototype at `j K tan(w T / 2)`, `K = w_w / tan(w_w T / 2)` with the
//! prewarp frequency `w_w` (the notch's centre, the low-pass's cut-off, the
//! lead-lag's `sqrt(w_z w_p)`). At `w_w` itself the two coincide: the notch
//! attenuates by its depth, the low-pass has gain `1/(2 zeta)` and phase -90 deg,
//! the lead-lag has its largest phase `atan(sqrt(w_p/w_z)) - atan(sqrt(w_z/w_p))`.
//! The time-domain recursion must reproduce the response: a sinusoid's steady
//! amplitude through [`Biquad::step`] is the gain.

use azel_control::{Biquad, BiquadCoeffs, FilterChain, FilterChainConfig, FilterKind};
use azel_testing::{assert_abs, assert_rel};
use core::f64::consts::{PI, TAU};

const T: f64 = 1e-3;

/// A minimal complex number for the prototypes.
#[derive(Clone, Copy)]
struct C(f64, f64);
impl C {
    fn mul(self, o: C) -> C {
        C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn div(self, o: C) -> C {
        let d = o.0 * o.0 + o.1 * o.1;
        C(
            (self.0 * o.0 + self.1 * o.1) / d,
            (self.1 * o.0 - self.0 * o.1) / d,
        )
    }
    fn abs(self) -> f64 {
        self.0.hypot(self.1)
    }
    fn arg(self) -> f64 {
        self.1.atan2(self.0)
    }
}

/// `(n2 s^2 + n1 s + n0)/(d2 s^2 + d1 s + d0)` at `s = j w`.
fn proto(n: [f64; 3], d: [f64; 3], w: f64) -> C {
    let s = C(0.0, w);
    let poly = |c: [f64; 3]| {
        let s2 = s.mul(s);
        C(c[0] * s2.0 + c[1] * s.0 + c[2], c[0] * s2.1 + c[1] * s.1)
    };
    poly(n).div(poly(d))
}

fn discrete(c: &BiquadCoeffs<f64>, w: f64) -> C {
    let (re, im) = c.response(w * T);
    C(re, im)
}

fn warp(prewarp: f64, w: f64) -> f64 {
    prewarp / (prewarp * T / 2.0).tan() * (w * T / 2.0).tan()
}

fn notch(f0: f64, depth_db: f64, width_hz: f64) -> FilterKind<f64> {
    FilterKind::Notch {
        centre_hz: f0,
        depth_db,
        width_hz,
    }
}

#[test]
fn notch_attenuates_by_its_depth_at_the_centre_and_passes_far_from_it() {
    for (f0, depth, width) in [(40.0, 20.0, 20.0), (150.0, 12.0, 40.0), (450.0, 30.0, 30.0)] {
        let c = BiquadCoeffs::design(&notch(f0, depth, width), T).unwrap();
        let g_db = 20.0 * c.gain(f0, T).log10();
        assert_abs("gain at centre (dB)", g_db, -depth, 1e-9);
        // Exactly 1 at DC and at Nyquist (s = 0 and s = infinity).
        assert_abs("DC gain", c.gain(0.0, T), 1.0, 1e-12);
        assert_abs("Nyquist gain", c.gain(0.5 / T, T), 1.0, 1e-12);
        // Against the continuous prototype at the warped frequency, across the band.
        let w0 = TAU * f0;
        let (zp, zz) = (
            width / (2.0 * f0),
            width / (2.0 * f0) * 10f64.powf(-depth / 20.0),
        );
        for f in [1.0, 10.0, 0.7 * f0, f0, 1.3 * f0, 0.45 / T] {
            let w = TAU * f;
            let want = proto(
                [1.0, 2.0 * zz * w0, w0 * w0],
                [1.0, 2.0 * zp * w0, w0 * w0],
                warp(w0, w),
            );
            let got = discrete(&c, w);
            assert_rel("|H|", got.abs(), want.abs(), 1e-9);
            assert_abs("arg H", got.arg(), want.arg(), 1e-9);
        }
    }
    // Far below the centre the gain is 1 within the prototype's own deviation.
    let c = BiquadCoeffs::design(&notch(40.0, 20.0, 20.0), T).unwrap();
    assert_abs("gain at f0/20", c.gain(2.0, T), 1.0, 2e-3);
}

#[test]
fn low_pass_and_lead_lag_match_their_prototypes() {
    let (f0, zeta) = (80.0, 0.5);
    let lp = BiquadCoeffs::design(
        &FilterKind::LowPass {
            cutoff_hz: f0,
            damping: zeta,
        },
        T,
    )
    .unwrap();
    let w0 = TAU * f0;
    let at = discrete(&lp, w0);
    assert_rel(
        "low-pass gain at cut-off",
        at.abs(),
        1.0 / (2.0 * zeta),
        1e-10,
    );
    assert_abs("low-pass phase at cut-off", at.arg(), -PI / 2.0, 1e-10);
    for f in [1.0, 30.0, 200.0, 450.0] {
        let w = TAU * f;
        let want = proto(
            [0.0, 0.0, w0 * w0],
            [1.0, 2.0 * zeta * w0, w0 * w0],
            warp(w0, w),
        );
        assert_rel("low-pass |H|", discrete(&lp, w).abs(), want.abs(), 1e-9);
    }
    let (fz, fp) = (5.0, 50.0);
    let ll = BiquadCoeffs::design(
        &FilterKind::LeadLag {
            zero_hz: fz,
            pole_hz: fp,
        },
        T,
    )
    .unwrap();
    let (wz, wp) = (TAU * fz, TAU * fp);
    let wm = (wz * wp).sqrt();
    let max_phase = (wp / wz).sqrt().atan() - (wz / wp).sqrt().atan();
    assert_abs(
        "lead phase at sqrt(wz wp)",
        discrete(&ll, wm).arg(),
        max_phase,
        1e-10,
    );
    for f in [0.5, 5.0, 50.0, 300.0] {
        let w = TAU * f;
        let want = proto([0.0, 1.0 / wz, 1.0], [0.0, 1.0 / wp, 1.0], warp(wm, w));
        assert_rel("lead-lag |H|", discrete(&ll, w).abs(), want.abs(), 1e-9);
        assert_abs("lead-lag arg", discrete(&ll, w).arg(), want.arg(), 1e-9);
    }
}

/// The steady amplitude of a sinusoid through the recursion, over whole periods
/// after the transient.
fn steady_gain(b: &mut Biquad<f64>, f: f64) -> f64 {
    let n_period = (1.0 / (f * T)).round() as usize;
    let mut peak: f64 = 0.0;
    for k in 0..(200 * n_period) {
        let y = b.step((TAU * f * k as f64 * T).sin());
        if k >= 150 * n_period {
            peak = peak.max(y.abs());
        }
    }
    peak
}

#[test]
fn the_recursion_realizes_the_response() {
    // 40 Hz at 1 kHz: 25 samples a period, the peak is sampled within cos(pi/25).
    let c = BiquadCoeffs::design(&notch(40.0, 20.0, 20.0), T).unwrap();
    let mut b = Biquad::new(c);
    let g = steady_gain(&mut b, 40.0);
    assert_rel("notch steady gain at centre", g, 0.1, 0.01);
    let mut b = Biquad::new(c);
    let g = steady_gain(&mut b, 5.0);
    assert_rel("notch steady gain at 5 Hz", g, c.gain(5.0, T), 1e-3);
}

#[test]
fn f32_notch_keeps_its_depth() {
    let k = FilterKind::Notch {
        centre_hz: 40.0f32,
        depth_db: 20.0,
        width_hz: 20.0,
    };
    let c = BiquadCoeffs::<f32>::design(&k, 1e-3).unwrap();
    let g_db = 20.0 * c.gain(40.0, 1e-3).log10();
    assert!((g_db + 20.0).abs() < 0.05, "{g_db}");
}

#[test]
fn settle_gives_the_steady_state_and_a_chain_multiplies() {
    let cfg = FilterChainConfig {
        stages: [
            Some(notch(40.0, 20.0, 20.0)),
            Some(FilterKind::LowPass {
                cutoff_hz: 150.0,
                damping: 0.7,
            }),
            None,
        ],
    };
    let mut chain = FilterChain::new(&cfg, T).unwrap();
    chain.settle(0.3);
    for _ in 0..10 {
        assert_abs("settled output", chain.step(0.3), 0.3, 1e-12);
    }
    let (re, im) = cfg.response(TAU * 40.0 * T, T).unwrap();
    let n = BiquadCoeffs::design(&notch(40.0, 20.0, 20.0), T).unwrap();
    let l = BiquadCoeffs::design(
        &FilterKind::LowPass {
            cutoff_hz: 150.0,
            damping: 0.7,
        },
        T,
    )
    .unwrap();
    assert_rel(
        "chain gain",
        re.hypot(im),
        n.gain(40.0, T) * l.gain(40.0, T),
        1e-12,
    );
}

#[test]
fn a_notch_above_nyquist_is_refused_by_name() {
    let e = BiquadCoeffs::design(&notch(600.0, 20.0, 20.0), T).unwrap_err();
    assert_eq!(e.parameter, "centre_hz");
    assert!(e.allowed.contains("Nyquist"), "{}", e.allowed);
    let e = BiquadCoeffs::design(&notch(40.0, -3.0, 20.0), T).unwrap_err();
    assert_eq!(e.parameter, "depth_db");
    let e = BiquadCoeffs::design(
        &FilterKind::LeadLag {
            zero_hz: 5.0,
            pole_hz: f64::NAN,
        },
        T,
    )
    .unwrap_err();
    assert_eq!(e.parameter, "pole_hz");
    // A non-finite input never leaves a non-finite output.
    let mut b = Biquad::new(BiquadCoeffs::design(&notch(40.0, 20.0, 20.0), T).unwrap());
    assert!(b.step(f64::NAN).is_finite());
    assert!(b.step(f64::INFINITY).is_finite());
}
