//! Wing downwash at the horizontal tailplane with its transport lag.
//!
//! The downwash angle follows the wing's circulatory lift with the delay `τ = l_t/V` the vorticity
//! shed by the wing needs to reach the tail:
//! `ε(t) = (dε/dα / C_Lα,w) · C_L,w(t − τ)`. `C_L,w` is the (indicial, hence already lagged)
//! circulatory lift coefficient of the wing half on the same side, so control-surface and gust
//! lift of the wing also produce downwash. The delay is realised by a cascade of
//! [`N_PADE_SECTIONS`] second-order Padé approximants of `τ/N` each,
//! `e^{−sτ} ≈ [(1 − sτ/2N + s²τ²/12N²)/(1 + sτ/2N + s²τ²/12N²)]^N` (all-pass: exact gain). One
//! 2/2 section has a phase error of 0.075° at ωτ = 1, 2° at 2 and 10.8° at 3; the two-section
//! cascade keeps it to 0.15° at ωτ = 2 and 1.0° at ωτ = 3 — at the HTP's τ ≈ 0.15 s that is
//! 1° at 20 rad/s, above the twelfth elastic mode. Each section has states scaled to the units
//! of its input, with `τ_N = τ/N`:
//!
//! ```text
//! ξ̇₁ = ξ₂/τ_N,   ξ̇₂ = (12/τ_N)(u − ξ₁) − (6/τ_N)ξ₂,   y = u − ξ₂
//! ```
//!
//! and the output of one section is the input of the next.
//!
//! The gradient `dε/dα` is the DATCOM 4.4.1 estimate
//! `dε/dα = 4.44 [K_A K_λ K_H √cos Λ_c/4]^1.19 · C_Lα(M)/C_Lα(0)` with
//! `K_A = 1/A − 1/(1 + A^1.7)`, `K_λ = (10 − 3λ)/7`, `K_H = (1 − |h_H/b|)/(2l_H/b)^{1/3}`.

/// DATCOM 4.4.1 downwash gradient at the tail.
///
/// `aspect` A, `taper` λ, `sweep_c4_rad` Λ_c/4, `h_over_b` tail height above the wing root chord
/// plane over span, `l_over_b` tail arm (wing MAC c/4 to tail MAC c/4) over span, `cla_ratio`
/// `C_Lα(M)/C_Lα(M=0)` of the wing.
pub fn datcom_deps_dalpha(
    aspect: f64,
    taper: f64,
    sweep_c4_rad: f64,
    h_over_b: f64,
    l_over_b: f64,
    cla_ratio: f64,
) -> f64 {
    let ka = 1.0 / aspect - 1.0 / (1.0 + aspect.powf(1.7));
    let kl = (10.0 - 3.0 * taper) / 7.0;
    let kh = (1.0 - h_over_b.abs()) / (2.0 * l_over_b).cbrt();
    4.44 * (ka * kl * kh * sweep_c4_rad.cos().sqrt()).powf(1.19) * cla_ratio
}

/// Number of second-order Padé sections in one delay line.
pub const N_PADE_SECTIONS: usize = 2;

/// Number of states of one delay line (two per section).
pub const N_DELAY_STATES: usize = 2 * N_PADE_SECTIONS;

/// Fastest pole of a delay line of `tau_s` (1/s): each section's poles have `|s| = √12·N/τ`.
pub fn delay_fastest_rate(tau_s: f64) -> f64 {
    12f64.sqrt() * N_PADE_SECTIONS as f64 / tau_s
}

/// Rates and output of the Padé-cascade delay of `u` by `tau_s`, states `x` (length
/// [`N_DELAY_STATES`], `[ξ₁, ξ₂]` per section in order).
#[inline]
pub fn delay_rates(tau_s: f64, u: f64, x: &[f64], dx: &mut [f64]) -> f64 {
    let it = N_PADE_SECTIONS as f64 / tau_s;
    let mut y = u;
    for k in 0..N_PADE_SECTIONS {
        let (a, b) = (x[2 * k], x[2 * k + 1]);
        dx[2 * k] = b * it;
        dx[2 * k + 1] = 12.0 * it * (y - a) - 6.0 * it * b;
        y -= b;
    }
    y
}

/// The linear block of one section of a delay of `tau_s` on its states `(ξ₁, ξ₂)`:
/// `[[0, 1/τ_N], [−12/τ_N, −6/τ_N]]` (row-major; the section's input enters separately).
pub fn delay_section_block(tau_s: f64) -> [[f64; 2]; 2] {
    let it = N_PADE_SECTIONS as f64 / tau_s;
    [[0.0, it], [-12.0 * it, -6.0 * it]]
}

/// Output of the delay without computing rates.
#[inline]
pub fn delay_output(u: f64, x: &[f64]) -> f64 {
    (0..N_PADE_SECTIONS).fold(u, |y, k| y - x[2 * k + 1])
}

/// Equilibrium states for a constant input (every section passes `u` through).
pub fn delay_equilibrium(u: f64, x: &mut [f64]) {
    for k in 0..N_PADE_SECTIONS {
        x[2 * k] = u;
        x[2 * k + 1] = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Drive the delay line with sin(ωt) for τ = 0.15 s and return the largest deviation from
    /// sin(ω(t − τ)) after the transients (the gain is exactly 1, so this is the phase error).
    fn sine_error(omega_tau: f64) -> f64 {
        let tau = 0.15;
        let w = omega_tau / tau;
        let dt = 1e-4;
        let mut x = [0.0; N_DELAY_STATES];
        let mut t = 0.0;
        let mut err: f64 = 0.0;
        let f = |x: &[f64; N_DELAY_STATES], t: f64| {
            let mut d = [0.0; N_DELAY_STATES];
            delay_rates(tau, (w * t).sin(), x, &mut d);
            d
        };
        let step = |x: &[f64; N_DELAY_STATES], k: &[f64; N_DELAY_STATES], h: f64| {
            let mut o = *x;
            for i in 0..N_DELAY_STATES {
                o[i] += h * k[i];
            }
            o
        };
        while t < 6.0 {
            let k1 = f(&x, t);
            let k2 = f(&step(&x, &k1, 0.5 * dt), t + 0.5 * dt);
            let k3 = f(&step(&x, &k2, 0.5 * dt), t + 0.5 * dt);
            let k4 = f(&step(&x, &k3, dt), t + dt);
            for i in 0..N_DELAY_STATES {
                x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            t += dt;
            if t > 4.0 {
                let y = delay_output((w * t).sin(), &x);
                err = err.max((y - (w * (t - tau)).sin()).abs());
            }
        }
        err
    }

    #[test]
    fn pade_cascade_delays_a_sine() {
        // Phase error of [P(−sτ/2)/P(sτ/2)]², P(z) = 1 + z/2 + z²/12 … per section at ωτ/2:
        // 2·(ωτ/2 − 2 atan((ωτ/4)/(1 − (ωτ/2)²/12))) → 0.005° at ωτ = 1, 1.02° at ωτ = 3.
        let phase = |wt: f64| {
            let x: f64 = wt / N_PADE_SECTIONS as f64;
            N_PADE_SECTIONS as f64 * (x - 2.0 * ((x / 2.0) / (1.0 - x * x / 12.0)).atan())
        };
        for (wt, bound_deg) in [(1.0, 0.01), (3.0, 1.1)] {
            let want = phase(wt);
            assert!(want.to_degrees() < bound_deg, "{}", want.to_degrees());
            let err = sine_error(wt);
            // |sin(a) − sin(a − φ)| peaks at 2 sin(φ/2).
            assert!(
                (err - 2.0 * (want / 2.0).sin()).abs() < 2e-4,
                "{err} vs {want}"
            );
        }
        // A single 2/2 section would be 10.8° off at ωτ = 3.
        let single = 3.0 - 2.0 * (1.5f64 / (1.0 - 0.75)).atan();
        assert!((single.to_degrees() - 10.8).abs() < 0.1);
    }

    #[test]
    fn datcom_747_like() {
        // A = 6.95, λ = 0.25, Λ = 37.5°, h/b = 0.048, l/b = 0.5, C_Lα ratio 1.11 → ≈ 0.40.
        let d = datcom_deps_dalpha(6.95, 0.253, 37.5f64.to_radians(), 0.048, 0.5, 1.11);
        assert!((d - 0.40).abs() < 0.03, "{d}");
    }
}
