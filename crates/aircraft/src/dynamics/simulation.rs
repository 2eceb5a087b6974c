//! Simulation API: advance the assembled [`FlexibleAircraft`] with control inputs and a gust
//! field by a fixed-step fourth-order method, and read states, outputs and loads.
//!
//! Two methods ([`Method`]), both with the modal oscillators propagated exactly:
//!
//! * [`Method::Ab4`] (default): the exponential Adams–Bashforth 4 of [`super::adams`], one
//!   evaluation of the right-hand side per step, the indicial lags and downwash delay lines also
//!   integrated exactly. It restarts (three RK4 steps) when a control jumps by more than
//!   [`CONTROL_JUMP`] in one step, and takes its frozen lag rates anew when the speed has changed
//!   by more than [`SPEED_RESTART`] since they were taken.
//! * [`Method::Rk4`]: the Lawson RK4 of [`super::integrator`], four evaluations per step.
//!
//! Controls are held constant over a step (zero-order hold at the step rate). The step is at
//! most 5 ms and, with aerodynamics, at most 0.6 of the fastest aerodynamic time constant
//! ([`default_step`]).

use super::adams::Ab4;
use super::gust::GustField;
use super::integrator::{LinearBlock, OdeSystem, Rk4};
use super::quaternion;
use super::rigid::{cross, dot};
use crate::error::AircraftError;
use crate::model::{Controls, FlexibleAircraft};

/// Largest allowed integration step (s).
pub const MAX_STEP_S: f64 = 0.005;

/// Default step for a model flying at true airspeed `tas_m_s`: `min(5 ms, 0.6 τ_min)`, `τ_min`
/// the fastest aerodynamic time constant. At `h = 0.6 τ` RK4's one-step factor for `ẋ = −x/τ`
/// is `1 − 0.6 + 0.6²/2 − 0.6³/6 + 0.6⁴/24 = 0.5494` against the exact `e^−0.6 = 0.5488`
/// (0.1 %), far inside its stability limit `h < 2.785 τ`; the exponential Adams method
/// propagates the lag exactly and resolves its input (a cubic over four steps).
pub fn default_step(model: &FlexibleAircraft, tas_m_s: f64) -> f64 {
    match model.fastest_aero_time_constant(tas_m_s) {
        Some(tau) if tau > 0.0 => MAX_STEP_S.min(0.6 * tau),
        _ => MAX_STEP_S,
    }
}

/// Relative change of speed `|v|` since the multistep method's start that restarts it (its
/// frozen lag rates scale with the speed).
pub const SPEED_RESTART: f64 = 0.1;

/// Change of a control surface (rad) or throttle in one step that restarts the multistep method:
/// a step input, not the step-to-step change of a smooth command.
pub const CONTROL_JUMP: f64 = 1e-3;

/// Whether the controls jump between two steps (see [`CONTROL_JUMP`]).
fn control_jump(a: &Controls, b: &Controls) -> bool {
    let far = |p: &[f64], q: &[f64]| p.iter().zip(q).any(|(x, y)| (x - y).abs() > CONTROL_JUMP);
    far(&a.surfaces_rad, &b.surfaces_rad) || far(&a.throttle, &b.throttle)
}

/// The model with fixed inputs as an [`OdeSystem`].
pub struct ModelSystem<'a, G: GustField + ?Sized> {
    /// The model.
    pub model: &'a mut FlexibleAircraft,
    /// Controls held over the step.
    pub controls: Controls,
    /// The gust field.
    pub gust: &'a G,
}

impl<G: GustField + ?Sized> OdeSystem for ModelSystem<'_, G> {
    fn dim(&self) -> usize {
        self.model.layout.len
    }
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) {
        self.model.derivatives(t, x, &self.controls, self.gust, dx);
    }
    fn project(&self, x: &mut [f64]) {
        let q = self.model.layout.quat;
        quaternion::normalize(&mut x[q..q + 4]);
    }
    fn check(&self, x: &[f64]) -> Option<(usize, f64, &'static str)> {
        self.model.check_bounds(x)
    }
    fn state_name(&self, i: usize) -> String {
        self.model.state_name(i)
    }
    fn decay_rates(&self, d: &mut [f64]) {
        self.model.decay_rates(d);
    }
    fn linear_blocks(&self, blocks: &mut Vec<LinearBlock>) {
        self.model.linear_blocks(blocks);
    }
}

/// Output quantities at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Outputs {
    /// Time (s).
    pub t_s: f64,
    /// Roll, pitch, yaw Euler angles (rad).
    pub euler_rad: [f64; 3],
    /// Body rates p, q, r (rad/s).
    pub rates_rad_s: [f64; 3],
    /// Angle of attack `atan(w/u)` of the CG velocity relative to the air (rad).
    pub alpha_rad: f64,
    /// Sideslip `asin(v/V)` (rad).
    pub beta_rad: f64,
    /// True airspeed at the CG (m/s).
    pub tas_m_s: f64,
    /// Altitude (m).
    pub alt_m: f64,
    /// Normal load factor at the CG, `−f_z/g` (1 in level flight).
    pub nz_cg: f64,
    /// Normal load factor at the pilot station, rigid + elastic acceleration.
    pub nz_pilot: f64,
    /// Lateral load factor at the CG, `f_y/g`.
    pub ny_cg: f64,
}

impl Outputs {
    /// Column names of [`Outputs::to_row`] (units in the names).
    pub const NAMES: [&'static str; 14] = [
        "phi_rad",
        "theta_rad",
        "psi_rad",
        "p_rad_s",
        "q_rad_s",
        "r_rad_s",
        "alpha_rad",
        "beta_rad",
        "tas_m_s",
        "alt_m",
        "nz_cg",
        "nz_pilot",
        "ny_cg",
        "t_s",
    ];

    /// The values in the order of [`Outputs::NAMES`].
    pub fn to_row(&self) -> [f64; 14] {
        [
            self.euler_rad[0],
            self.euler_rad[1],
            self.euler_rad[2],
            self.rates_rad_s[0],
            self.rates_rad_s[1],
            self.rates_rad_s[2],
            self.alpha_rad,
            self.beta_rad,
            self.tas_m_s,
            self.alt_m,
            self.nz_cg,
            self.nz_pilot,
            self.ny_cg,
            self.t_s,
        ]
    }
}

impl FlexibleAircraft {
    /// Outputs at `(t, x)` with controls `u` and gust `gust`; `dx` is scratch of the state length
    /// (it receives `f(t, x)`).
    pub fn outputs<G: GustField + ?Sized>(
        &mut self,
        t: f64,
        x: &[f64],
        u: &Controls,
        gust: &G,
        dx: &mut [f64],
    ) -> Outputs {
        self.derivatives(t, x, u, gust, dx);
        let l = self.layout;
        let g = self.options.gravity_m_s2;
        let m = self.rigid.mass_kg;
        let q = &x[l.quat..l.quat + 4];
        let r = quaternion::dcm_body_to_ned(q);
        let wind = quaternion::apply_transpose(&r, gust.velocity_ned(t, [x[0], x[1], x[2]]));
        let va = [
            x[l.vel] - wind[0],
            x[l.vel + 1] - wind[1],
            x[l.vel + 2] - wind[2],
        ];
        let tas = dot(va, va).sqrt();
        let w = [x[l.rates], x[l.rates + 1], x[l.rates + 2]];
        let f = self.last.force_n;
        let f_cg = [f[0] / m, f[1] / m, f[2] / m];
        // Pilot station: f_p = f_cg + ω̇ × r + ω × (ω × r) + Σ φᵢ η̈ᵢ.
        let rp = [
            self.options.pilot_station_m[0] - self.cg_m[0],
            self.options.pilot_station_m[1] - self.cg_m[1],
            self.options.pilot_station_m[2] - self.cg_m[2],
        ];
        let a1 = cross(self.last.omega_dot, rp);
        let a2 = cross(w, cross(w, rp));
        let mut el = 0.0;
        for i in 0..l.n_modes {
            el += self.pilot_shapes[i][2] * dx[l.eta_dot + i];
        }
        let fz_p = f_cg[2] + a1[2] + a2[2] + el;
        Outputs {
            t_s: t,
            euler_rad: quaternion::to_euler(q),
            rates_rad_s: w,
            alpha_rad: va[2].atan2(va[0]),
            beta_rad: if tas > 0.0 { (va[1] / tas).asin() } else { 0.0 },
            tas_m_s: tas,
            alt_m: -x[l.pos + 2],
            nz_cg: -f_cg[2] / g,
            nz_pilot: -fz_p / g,
            ny_cg: f_cg[1] / g,
        }
    }

    /// Name of state `i` (aerodynamic states by the aerodynamic model's names when it has them).
    pub fn state_name(&self, i: usize) -> String {
        self.layout.name(i)
    }
}

/// Time-stepping method of a [`Simulation`]; both are fourth order and integrate the modal
/// oscillators exactly.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Lawson–Adams–Bashforth 4 ([`Ab4`]): one right-hand side per step, the indicial lags also
    /// integrated exactly; restarted by RK4 after control jumps.
    #[default]
    Ab4,
    /// Lawson RK4 ([`Rk4`]): four right-hand sides per step.
    Rk4,
}

#[derive(Debug, Clone)]
enum Stepper {
    Ab4(Box<Ab4>),
    Rk4(Rk4),
}

/// A running simulation: the model, its state and time, and the integrator.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The model.
    pub model: FlexibleAircraft,
    /// Current state ([`Self::x`]; changed only by stepping or [`Self::set_state`], so that the
    /// multistep method's history stays the history of this state).
    x: Vec<f64>,
    /// Current time (s).
    t: f64,
    stepper: Stepper,
    /// Controls of the last step.
    last_u: Option<Controls>,
    /// Speed `|v|` the multistep method's lag rates were frozen at (`None`: take them anew at
    /// the next step).
    frozen_speed: Option<f64>,
    dx: Vec<f64>,
}

impl Simulation {
    /// Start from state `x0` at `t = 0` with step `dt` (s, `0 < dt ≤ 5 ms`).
    pub fn new(model: FlexibleAircraft, x0: Vec<f64>, dt: f64) -> Result<Self, AircraftError> {
        if !(dt > 0.0 && dt <= MAX_STEP_S) {
            return Err(AircraftError::range("dt_s", dt, "0 < dt <= 0.005 s"));
        }
        if x0.len() != model.layout.len {
            return Err(AircraftError::Model(format!(
                "initial state has {} values, the model {}",
                x0.len(),
                model.layout.len
            )));
        }
        let n = x0.len();
        let osc = model.modal.oscillators(&model.layout);
        Ok(Self {
            model,
            x: x0,
            t: 0.0,
            stepper: Stepper::Ab4(Box::new(Ab4::new(n, dt, &osc))),
            last_u: None,
            frozen_speed: None,
            dx: vec![0.0; n],
        })
    }

    /// Current state.
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// Current time (s).
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Continue from state `x` at time `t` (s); the multistep method starts afresh.
    pub fn set_state(&mut self, t: f64, x: &[f64]) -> Result<(), AircraftError> {
        if x.len() != self.x.len() {
            return Err(AircraftError::Model(format!(
                "state has {} values, the model {}",
                x.len(),
                self.x.len()
            )));
        }
        self.x.copy_from_slice(x);
        self.t = t;
        self.frozen_speed = None;
        Ok(())
    }

    /// The same simulation stepped by `method`.
    pub fn with_method(mut self, method: Method) -> Self {
        let (n, dt) = (self.x.len(), self.dt());
        let osc = self.model.modal.oscillators(&self.model.layout);
        self.stepper = match method {
            Method::Ab4 => Stepper::Ab4(Box::new(Ab4::new(n, dt, &osc))),
            Method::Rk4 => Stepper::Rk4(Rk4::new(n, dt).with_oscillators(&osc)),
        };
        self.frozen_speed = None;
        self
    }

    /// The time-stepping method.
    pub fn method(&self) -> Method {
        match self.stepper {
            Stepper::Ab4(_) => Method::Ab4,
            Stepper::Rk4(_) => Method::Rk4,
        }
    }

    /// Integration step (s).
    pub fn dt(&self) -> f64 {
        match &self.stepper {
            Stepper::Ab4(a) => a.dt,
            Stepper::Rk4(r) => r.dt,
        }
    }

    /// Advance one step with controls `u` held over it. Divergence stops with
    /// [`AircraftError::Diverged`] naming the time and state.
    pub fn step<G: GustField + ?Sized>(
        &mut self,
        u: &Controls,
        gust: &G,
    ) -> Result<(), AircraftError> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the processor supports AVX-512F (checked just above), the only requirement
            // of calling a function compiled with `target_feature(enable = "avx512f")`.
            return unsafe { self.step_avx512(u, gust) };
        }
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor supports AVX2 (checked just above), the only requirement of
            // calling a function compiled with `target_feature(enable = "avx2")`.
            return unsafe { self.step_avx2(u, gust) };
        }
        self.step_impl(u, gust)
    }

    /// [`Self::step`] compiled for AVX-512F (the integrator's vector updates, the same
    /// operations: the same results).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn step_avx512<G: GustField + ?Sized>(
        &mut self,
        u: &Controls,
        gust: &G,
    ) -> Result<(), AircraftError> {
        self.step_impl(u, gust)
    }

    /// [`Self::step`] compiled for AVX2 (the integrator's vector updates).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn step_avx2<G: GustField + ?Sized>(
        &mut self,
        u: &Controls,
        gust: &G,
    ) -> Result<(), AircraftError> {
        self.step_impl(u, gust)
    }

    #[inline(always)]
    fn step_impl<G: GustField + ?Sized>(
        &mut self,
        u: &Controls,
        gust: &G,
    ) -> Result<(), AircraftError> {
        let l = self.model.layout;
        let mut sys = ModelSystem {
            model: &mut self.model,
            controls: *u,
            gust,
        };
        let dt = match &mut self.stepper {
            Stepper::Rk4(rk) => {
                rk.step(&mut sys, self.t, &mut self.x)?;
                rk.dt
            }
            Stepper::Ab4(ab) => {
                let v = &self.x[l.vel..l.vel + 3];
                let speed = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                match self.frozen_speed {
                    Some(v0) if (speed - v0).abs() <= SPEED_RESTART * v0 => {
                        if self.last_u.is_some_and(|p| control_jump(&p, u)) {
                            ab.restart();
                        }
                    }
                    _ => {
                        ab.restart_with_new_rates();
                        self.frozen_speed = Some(speed);
                    }
                }
                ab.step(&mut sys, self.t, &mut self.x)?;
                ab.dt
            }
        };
        self.last_u = Some(*u);
        self.t += dt;
        Ok(())
    }

    /// Outputs at the current state; [`Self::last_derivatives`] then holds `f(t, x)`.
    pub fn outputs<G: GustField + ?Sized>(&mut self, u: &Controls, gust: &G) -> Outputs {
        self.model.outputs(self.t, &self.x, u, gust, &mut self.dx)
    }

    /// `f(t, x)` of the last [`Self::outputs`] or [`Self::derivatives`] call (zeros before
    /// either).
    pub fn last_derivatives(&self) -> &[f64] {
        &self.dx
    }

    /// `f(t, x)` at the current state (also refreshes `model.last`).
    pub fn derivatives<G: GustField + ?Sized>(&mut self, u: &Controls, gust: &G) -> &[f64] {
        self.model
            .derivatives(self.t, &self.x, u, gust, &mut self.dx);
        &self.dx
    }
}
