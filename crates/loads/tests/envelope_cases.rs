//! The other case families at the Table 1 point: discrete gusts (input peak = U_ds per H, the
//! worst gradient for root bending), continuous turbulence (limit loads = P_1g ± U_σ Ā, Rice's
//! exceedance against the counted one), roll and yaw (antisymmetric root loads).

mod envelope_common;

use aircraft::loads::LoadsRecovery;
use aircraft::structure::Component;
use envelope_common::setup;
use loads::envelope::flight::{run_case, FcsFiles};
use loads::envelope::{CaseKind, EnvelopeOptions, TurbulenceAxes};

fn files() -> FcsFiles<'static> {
    let s = setup();
    FcsFiles {
        fcs: &s.fcs,
        acts: &s.acts,
    }
}

fn root() -> usize {
    LoadsRecovery::new(&setup().table1.model)
        .unwrap()
        .root(Component::WingRight)
        .unwrap()
}

#[test]
fn discrete_gusts_peak_at_u_ds_and_the_worst_gradient_is_found() {
    let o = EnvelopeOptions::default();
    let r = root();
    let mut worst = (0.0, 0.0);
    for h in [9.0, 40.0, 80.0, 107.0] {
        for up in [true, false] {
            let c = run_case(&setup().table1, CaseKind::Gust { h_m: h, up }, files(), &o).unwrap();
            let g = c.gust.unwrap();
            // U_ds = U_ref F_g (H/107)^(1/6) at 3657.6 m: U_ref = 17.07 − 3.66·3657.6/4572,
            // F_g = F_gz + (1 − F_gz)·h/Z_mo with R1 0.8, R2 0.7, Z_mo 12 500 m.
            let u_ref = 17.07 + (13.41 - 17.07) * 3657.6 / 4572.0;
            let fgz = 1.0 - 12_500.0 / 76_200.0;
            let fgm = (0.7f64 * (std::f64::consts::PI * 0.8 / 4.0).tan()).sqrt();
            let fg0 = 0.5 * (fgz + fgm);
            let fg = fg0 + (1.0 - fg0) * 3657.6 / 12_500.0;
            let u_ds = u_ref * fg * (h / 107.0f64).powf(1.0 / 6.0);
            assert!(
                (g.u_ds_eas_mps - u_ds).abs() < 1e-9 * u_ds,
                "H {h}: {} vs {u_ds}",
                g.u_ds_eas_mps
            );
            let sign = if up { 1.0 } else { -1.0 };
            assert!(
                (g.peak_input_tas_mps - sign * g.u_ds_tas_mps).abs() < 1e-6 * g.u_ds_tas_mps,
                "H {h}: peak input {} vs U_ds {}",
                g.peak_input_tas_mps,
                g.u_ds_tas_mps
            );
            let b = c.peaks[r][1];
            let inc = (b.max.value - c.one_g[r][1]).max(c.one_g[r][1] - b.min.value);
            eprintln!(
                "H {h:5.1} {}: U_ds {:.2} m/s EAS, root bending {:.4e} .. {:.4e} (1 g {:.4e}), nz {:.3} .. {:.3}, {:.3} s",
                if up { "up  " } else { "down" },
                g.u_ds_eas_mps,
                b.min.value,
                b.max.value,
                c.one_g[r][1],
                c.nz_range_g.0,
                c.nz_range_g.1,
                c.wall_s
            );
            if inc > worst.1 {
                worst = (h, inc);
            }
        }
    }
    eprintln!(
        "worst gradient for root bending: H = {} m (increment {:.4e} N m)",
        worst.0, worst.1
    );
    assert!(worst.1 > 0.0);
}

#[test]
fn turbulence_limit_loads_are_p1g_plus_u_sigma_a_bar() {
    let o = EnvelopeOptions {
        turbulence_s: 60.0,
        ..Default::default()
    };
    let r = root();
    let c = run_case(
        &setup().table1,
        CaseKind::Turbulence {
            axes: TurbulenceAxes::Vertical,
        },
        files(),
        &o,
    )
    .unwrap();
    let t = c.turbulence.as_ref().unwrap();
    let b = t.loads[r][1];
    eprintln!(
        "vertical 60 s: σ_run {:.2}, σ_gust {:.3} m/s, U_σ {:.2} m/s; root bending P_1g {:.4e}, σ {:.4e}, Ā {:.4e} N m/(m/s), N0 {:.3}/s, limit {:.4e} .. {:.4e}; {:.2} s",
        t.sigma_run_mps, t.sigma_gust_mps, t.u_sigma_tas_mps, b.p_1g, b.sigma, b.a_bar, b.n0_per_s, b.limit_min, b.limit_max, c.wall_s
    );
    for e in &t.root_exceedance {
        eprintln!(
            "  {:.1}σ: counted {:.3}/s, Rice {:.3}/s",
            e.k_sigma, e.counted_per_s, e.rice_per_s
        );
    }
    assert!(b.sigma > 0.0 && b.n0_per_s > 0.0);
    // Limit loads exceed the 1 g load by exactly U_σ Ā, and the envelope carries them.
    assert!((b.limit_max - b.p_1g - t.u_sigma_tas_mps * b.a_bar).abs() < 1e-9 * b.limit_max.abs());
    assert!((b.p_1g - b.limit_min - t.u_sigma_tas_mps * b.a_bar).abs() < 1e-9 * b.limit_max.abs());
    assert_eq!(c.peaks[r][1].max.value, b.limit_max);
    assert_eq!(c.peaks[r][1].min.value, b.limit_min);
    // Ā = σ_load/σ_gust.
    assert!((b.a_bar * t.sigma_gust_mps - b.sigma).abs() < 1e-9 * b.sigma);
}

#[test]
fn roll_and_yaw_load_the_wings_antisymmetrically() {
    let o = EnvelopeOptions::default();
    let rec = LoadsRecovery::new(&setup().table1.model).unwrap();
    let (rr, rl) = (
        rec.root(Component::WingRight).unwrap(),
        rec.root(Component::WingLeft).unwrap(),
    );
    for case in [
        CaseKind::Roll { n_g: 1.0 },
        CaseKind::Roll {
            n_g: 2.5 * 2.0 / 3.0,
        },
        CaseKind::Yaw,
        CaseKind::PitchChecked,
    ] {
        let c = run_case(&setup().table1, case, files(), &o).unwrap();
        let (br, bl) = (c.peaks[rr][1], c.peaks[rl][1]);
        eprintln!(
            "{}: flown {:.1} s, nz {:.3} .. {:.3}; root bending right {:.4e} .. {:.4e}, left {:.4e} .. {:.4e}; {:.3} s",
            case.label(), c.flown_s, c.nz_range_g.0, c.nz_range_g.1, br.min.value, br.max.value, bl.min.value, bl.max.value, c.wall_s
        );
        check(case, &c, br.max.value, bl.max.value);
    }
}

/// What each manoeuvre must do, against the C* law's stick gearing (`n = 1 + (n_max − 1)·stick`)
/// and the symmetry of the aircraft (a symmetric manoeuvre loads both wings alike, a rolling or
/// yawing one does not).
fn check(case: CaseKind, c: &loads::envelope::CaseResult, right_max: f64, left_max: f64) {
    let (lo, hi) = c.nz_range_g;
    let asym = (right_max - left_max).abs() / right_max.abs().max(left_max.abs());
    match case {
        CaseKind::Roll { n_g } if n_g > 1.5 => {
            assert!(
                (hi - n_g).abs() < 0.15,
                "{}: n_max {hi} for {n_g} g",
                case.label()
            );
            assert!(
                asym > 0.01,
                "{}: right {right_max:e} left {left_max:e}",
                case.label()
            );
        }
        CaseKind::Roll { .. } | CaseKind::Yaw => {
            assert!(lo > 0.8 && hi < 1.2, "{}: nz {lo} .. {hi}", case.label());
            assert!(
                asym > 0.02,
                "{}: right {right_max:e} left {left_max:e}",
                case.label()
            );
        }
        CaseKind::PitchChecked => {
            assert!(hi > 2.3 && lo < 1.0, "checked: nz {lo} .. {hi}");
            assert!(
                asym < 1e-3,
                "checked: right {right_max:e} left {left_max:e}"
            );
        }
        _ => {}
    }
}
