//! The scripted pilots of the manoeuvre cases: inceptor laws that watch the aircraft's motion
//! (load factor, roll rate, bank, sideslip at the frame) and end the counted window of the case.
//!
//! All inputs are steps of the inceptors: the surfaces then move at the fastest rate the FCS
//! and the actuators' rate limits allow ("suddenly" in CS-25's words).

use aircraft::fcs::{PilotCommands, PilotInput};
use aircraft::runner::Frame;
use aircraft::AircraftError;
use std::cell::Cell;
use std::rc::Rc;

/// Time of the first input after the start of a manoeuvre (s): the trimmed aircraft flies
/// 0.5 s under the FCS first.
pub const T_INPUT_S: f64 = 0.5;

/// A case's pilot: its commands and when the case is finished.
pub trait CasePilot: PilotInput {
    /// Whether the case is over at time `t_s` (the flight may stop).
    fn done(&self, t_s: f64) -> bool;
}

/// A pilot that never moves the inceptors, finished at `end_s` (gusts, turbulence).
pub struct HandsOff {
    /// End of the case (s).
    pub end_s: f64,
}

impl PilotInput for HandsOff {
    fn commands(&mut self, _f: &Frame<'_>) -> Result<PilotCommands, AircraftError> {
        Ok(PilotCommands::default())
    }
}

impl CasePilot for HandsOff {
    fn done(&self, t_s: f64) -> bool {
        t_s >= self.end_s - 1e-9
    }
}

/// CS 25.331(c)(1) unchecked pitch (and its negative form): stick `stick` (±1) from
/// [`T_INPUT_S`] until the CG load factor reaches `target_g` or passes its extreme (it has
/// turned back by 0.02 g), or `max_hold_s` has passed; then released, and the counted window
/// ends there (`count_until`). With `check`, the checked manoeuvre of CS 25.331(c)(2): at the
/// release the stick goes to the opposite stop until the load factor is back at 1 g, then to
/// neutral, and the window ends 3 s after that.
pub struct PitchPilot {
    /// Stick during the pull (+1 full aft, −1 full forward).
    pub stick: f64,
    /// Load factor that ends the pull (g).
    pub target_g: f64,
    /// Longest pull (s).
    pub max_hold_s: f64,
    /// Checked manoeuvre.
    pub check: bool,
    /// The recorder's window end.
    pub count_until: Rc<Cell<f64>>,
    extreme: f64,
    released_at: Option<f64>,
    checked_at: Option<f64>,
}

impl PitchPilot {
    /// The pilot (fields as documented).
    pub fn new(stick: f64, target_g: f64, check: bool, count_until: Rc<Cell<f64>>) -> Self {
        Self {
            stick,
            target_g,
            max_hold_s: 8.0,
            check,
            count_until,
            extreme: 1.0,
            released_at: None,
            checked_at: None,
        }
    }

    /// When the stick was released (s).
    pub fn released_at(&self) -> Option<f64> {
        self.released_at
    }
}

impl PilotInput for PitchPilot {
    fn commands(&mut self, f: &Frame<'_>) -> Result<PilotCommands, AircraftError> {
        let t = f.t_s;
        let nz = f.outputs.nz_cg;
        let sgn = self.stick.signum();
        let mut stick = 0.0;
        if t >= T_INPUT_S {
            match (self.released_at, self.checked_at) {
                (None, _) => {
                    self.extreme = if sgn > 0.0 {
                        self.extreme.max(nz)
                    } else {
                        self.extreme.min(nz)
                    };
                    let reached = sgn * (nz - self.target_g) >= 0.0;
                    let turned =
                        sgn * (self.extreme - 1.0) > 0.2 && sgn * (self.extreme - nz) > 0.02;
                    if reached || turned || t > T_INPUT_S + self.max_hold_s {
                        self.released_at = Some(t);
                        if !self.check {
                            self.count_until.set(t);
                        } else {
                            stick = -self.stick;
                        }
                    } else {
                        stick = self.stick;
                    }
                }
                (Some(_), None) if self.check => {
                    if sgn * (nz - 1.0) <= 0.0 {
                        self.checked_at = Some(t);
                        self.count_until.set(t + 3.0);
                    } else {
                        stick = -self.stick;
                    }
                }
                _ => {}
            }
        }
        Ok(PilotCommands {
            pitch_stick: stick,
            ..Default::default()
        })
    }
}

impl CasePilot for PitchPilot {
    fn done(&self, t_s: f64) -> bool {
        t_s > self.count_until.get() + 1e-9 || t_s > T_INPUT_S + 3.0 * self.max_hold_s
    }
}

/// CS 25.349(a) roll: the pitch stick that commands `n_g` (through the C* law's gearing
/// `stick = (n − 1)/(n_max − 1)`) from [`T_INPUT_S`]; 2 s later (the load factor built up) full
/// right stick until the roll rate has reached its maximum (it has stopped growing for 0.2 s,
/// or the bank reaches 45°), then full left stick until wings level, then neutral; the case
/// ends 3 s later.
pub struct RollPilot {
    /// Pitch stick held (−1..1).
    pub pitch_stick: f64,
    /// Time of the roll input (s).
    pub t_roll_s: f64,
    p_peak: f64,
    t_peak: f64,
    reversed_at: Option<f64>,
    level_at: Option<f64>,
}

impl RollPilot {
    /// The pilot holding `pitch_stick`.
    pub fn new(pitch_stick: f64) -> Self {
        Self {
            pitch_stick,
            t_roll_s: T_INPUT_S + 2.0,
            p_peak: 0.0,
            t_peak: 0.0,
            reversed_at: None,
            level_at: None,
        }
    }
}

impl PilotInput for RollPilot {
    fn commands(&mut self, f: &Frame<'_>) -> Result<PilotCommands, AircraftError> {
        let t = f.t_s;
        let p = f.outputs.rates_rad_s[0];
        let phi = f.outputs.euler_rad[0];
        let mut roll = 0.0;
        if t >= self.t_roll_s {
            match (self.reversed_at, self.level_at) {
                (None, _) => {
                    if p > self.p_peak {
                        self.p_peak = p;
                        self.t_peak = t;
                    }
                    let stopped = t - self.t_peak > 0.2 && self.p_peak > 0.0;
                    if stopped || phi > 45f64.to_radians() || t > self.t_roll_s + 10.0 {
                        self.reversed_at = Some(t);
                        roll = -1.0;
                    } else {
                        roll = 1.0;
                    }
                }
                (Some(t_rev), None) => {
                    if phi <= 0.0 || t > t_rev + 15.0 {
                        self.level_at = Some(t);
                    } else {
                        roll = -1.0;
                    }
                }
                _ => {}
            }
        }
        Ok(PilotCommands {
            pitch_stick: if t >= T_INPUT_S {
                self.pitch_stick
            } else {
                0.0
            },
            roll_stick: roll,
            ..Default::default()
        })
    }
}

impl CasePilot for RollPilot {
    fn done(&self, t_s: f64) -> bool {
        self.level_at.is_some_and(|t| t_s > t + 3.0) || t_s > self.t_roll_s + 30.0
    }
}

/// CS 25.351 yaw: full right pedal at [`T_INPUT_S`] (the rudder to its airspeed-scheduled
/// travel at its rate limit), held through the sideslip overswing until the steady sideslip
/// (6 s), then back to neutral; the case ends 4 s later.
pub struct YawPilot {
    /// Pedal held (−1..1).
    pub pedal: f64,
    /// How long the pedal is held (s).
    pub hold_s: f64,
}

impl PilotInput for YawPilot {
    fn commands(&mut self, f: &Frame<'_>) -> Result<PilotCommands, AircraftError> {
        let t = f.t_s;
        let on = t >= T_INPUT_S && t < T_INPUT_S + self.hold_s;
        Ok(PilotCommands {
            pedal: if on { self.pedal } else { 0.0 },
            ..Default::default()
        })
    }
}

impl CasePilot for YawPilot {
    fn done(&self, t_s: f64) -> bool {
        t_s >= T_INPUT_S + self.hold_s + 4.0
    }
}
