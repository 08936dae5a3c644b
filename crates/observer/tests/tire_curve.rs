//! The observer's tire curve (`Params::tire_curve`) against a synthetic truth whose tires
//! follow a Magic Formula (Pacejka's typical lateral shape C = 1.3, E = -1, written in the
//! slip angle rather than its tangent): near the friction limit the paper's eq 4 curve,
//! which saturates later and never falls off, misreads the force it sees; the Magic Formula
//! curve fitted to the tire, like Cy, does not.
//!
//! On mu 0.3 only: this truth has no combined slip (its rear tires carry the drive force on
//! top of their full side force), so on mu 0.85 a steady turn above 0.8 friction use ends in
//! a spin at 80 km/h.
mod support;

use observer::{Estimator, Params, TireCurve};
use support::*;

const C: f64 = 1.3;
const E: f64 = -1.0;
const TRUTH: TruthTire = TruthTire::MagicFormula { c: C, e: E };
const FITTED: TireCurve = TireCurve::MagicFormula {
    shape_c: C,
    curvature_e: E,
};

const MU: f64 = 0.3;

fn near_limit(curve: TireCurve, mu_init: f64) -> Metrics {
    let base = Params::default();
    // 0.95 of the limit: with the declared car errors mu moves only on evidence that would
    // make it informed, which 0.9 of the limit does not give even for this exact car
    let steer = steer_for_use_on(&base, TRUTH, MU, 0.95);
    let mut sc = Scenario::new(Estimator::Ekf, MU, steer, mu_init);
    sc.truth_tire = TRUTH;
    let rec = run(
        &sc,
        Params {
            tire_curve: curve,
            ..base
        },
    );
    metrics(&rec, sc.onset_s)
}

#[test]
fn near_the_limit_a_fitted_magic_formula_curve_reads_a_magic_formula_tire_where_eq_4_does_not() {
    for mu_init in [0.5, 1.0] {
        let fitted = near_limit(FITTED, mu_init);
        let eq4 = near_limit(TireCurve::Paper, mu_init);
        println!(
            "mu {MU}, mu_hat(0) {mu_init}, friction use {:.2}: fitted curve settles (0.05) in {:.2} s, \
             final error {:.3}, final band {:.3}, coverage {:.3}; eq 4: settles in {:.2} s, final error {:.3}, \
             final band {:.3}, coverage {:.3}",
            fitted.steady_use,
            fitted.settle_005_s,
            fitted.err_end,
            fitted.band_width_end,
            fitted.band_coverage,
            eq4.settle_005_s,
            eq4.err_end,
            eq4.band_width_end,
            eq4.band_coverage,
        );
        assert!(fitted.steady_use >= 0.88, "the run must be near the limit: {fitted:?}");
        // mu moves once the forces bound it for a car `INFORMED_SIGMAS` (3.5) declared
        // sigmas off: at 0.95 of the limit that takes 2.2 s (under 2 s at 3)
        assert!(fitted.settle_005_s <= 2.5, "{fitted:?}");
        assert!(fitted.err_end <= 0.02, "{fitted:?}");
        assert!(fitted.band_coverage >= 0.95, "{fitted:?}");
        assert!(
            eq4.err_end > 3.0 * fitted.err_end,
            "eq 4 should misread a Magic Formula tire: {eq4:?}"
        );
    }
}
