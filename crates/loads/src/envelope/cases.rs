//! The load cases flown at every grid point, their families and ids.

use serde::{Deserialize, Serialize};

/// A family of cases: what `--cases` selects and how the figures group the envelopes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// CS 25.331(c)(1) unchecked pitch up/down and CS 25.331(c)(2) checked pitch.
    Pitch,
    /// CS 25.349(a) rolling at 1 g and at 2/3 of the limit load factor.
    Roll,
    /// CS 25.351 yaw manoeuvre.
    Yaw,
    /// CS 25.341(a) discrete 1 − cos gusts.
    Gust,
    /// CS 25.341(b) continuous turbulence.
    Turbulence,
}

impl Family {
    /// All families in report order.
    pub const ALL: [Family; 5] = [
        Family::Pitch,
        Family::Roll,
        Family::Yaw,
        Family::Gust,
        Family::Turbulence,
    ];

    /// The `--cases` name.
    pub fn name(self) -> &'static str {
        match self {
            Family::Pitch => "pitch",
            Family::Roll => "roll",
            Family::Yaw => "yaw",
            Family::Gust => "gust",
            Family::Turbulence => "turbulence",
        }
    }

    /// The family of a `--cases` name.
    pub fn from_name(s: &str) -> Option<Family> {
        Family::ALL.into_iter().find(|f| f.name() == s)
    }
}

/// Which turbulence components a continuous-turbulence run has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TurbulenceAxes {
    /// Vertical (w) only: the CS 25.341(b) vertical case.
    Vertical,
    /// Lateral (v) only: the CS 25.341(b) lateral case.
    Lateral,
    /// u, v and w at once, as the paper flies it.
    All,
}

impl TurbulenceAxes {
    /// Name in case ids.
    pub fn name(self) -> &'static str {
        match self {
            TurbulenceAxes::Vertical => "vertical",
            TurbulenceAxes::Lateral => "lateral",
            TurbulenceAxes::All => "all_axes",
        }
    }
}

/// One book case (at some grid point).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "case")]
pub enum CaseKind {
    /// CS 25.331(c)(1): stick fully aft until the load factor reaches 2.5 g or its maximum,
    /// then released; loads after the release not counted.
    PitchUp,
    /// The negative case to −1 g: stick fully forward until −1 g or the minimum.
    PitchDown,
    /// CS 25.331(c)(2) checked: full aft to 2.5 g (or the maximum), then full forward until the
    /// load factor is back at 1 g, then released; loads counted to 3 s after the release.
    PitchChecked,
    /// CS 25.349(a) roll at `n_g` (1 or 2/3 of the limit load factor).
    Roll {
        /// Load factor held during the roll (g).
        n_g: f64,
    },
    /// CS 25.351 yaw: full pedal, overswing, steady sideslip, pedal back to neutral.
    Yaw,
    /// CS 25.341(a) 1 − cos gust of gradient `h_m`, up or down.
    Gust {
        /// Gust gradient H (m).
        h_m: f64,
        /// Up-gust (true) or down-gust.
        up: bool,
    },
    /// CS 25.341(b) continuous turbulence.
    Turbulence {
        /// The components.
        axes: TurbulenceAxes,
    },
}

impl CaseKind {
    /// The family.
    pub fn family(&self) -> Family {
        match self {
            CaseKind::PitchUp | CaseKind::PitchDown | CaseKind::PitchChecked => Family::Pitch,
            CaseKind::Roll { .. } => Family::Roll,
            CaseKind::Yaw => Family::Yaw,
            CaseKind::Gust { .. } => Family::Gust,
            CaseKind::Turbulence { .. } => Family::Turbulence,
        }
    }

    /// A short unique label at a point, e.g. `pitch_up`, `gust_up_h107m`, `turbulence_lateral`.
    pub fn label(&self) -> String {
        match self {
            CaseKind::PitchUp => "pitch_up".into(),
            CaseKind::PitchDown => "pitch_down".into(),
            CaseKind::PitchChecked => "pitch_checked".into(),
            CaseKind::Roll { n_g } => format!("roll_{n_g:.2}g"),
            CaseKind::Yaw => "yaw".into(),
            CaseKind::Gust { h_m, up } => {
                format!("gust_{}_h{h_m:.0}m", if *up { "up" } else { "down" })
            }
            CaseKind::Turbulence { axes } => format!("turbulence_{}", axes.name()),
        }
    }

    /// Rough flight time of the case (s), to start the longest first.
    pub fn cost_s(&self, turbulence_s: f64) -> f64 {
        match self {
            CaseKind::Turbulence { .. } => turbulence_s,
            CaseKind::Roll { .. } => 16.0,
            CaseKind::Yaw => 14.0,
            CaseKind::PitchChecked => 8.0,
            CaseKind::PitchUp | CaseKind::PitchDown => 4.0,
            CaseKind::Gust { .. } => 4.0,
        }
    }
}

/// The cases flown at each point for `families`, gradients `gradients_m` for the gusts and
/// `limit_n_g` for the roll at 2/3 of the limit load factor (CS 25.349(a): `n = ⅔ n_limit`,
/// 1.67 g for the 2.5 g transport).
pub fn cases_for(families: &[Family], gradients_m: &[f64], limit_n_g: f64) -> Vec<CaseKind> {
    let mut out = Vec::new();
    for f in Family::ALL {
        if !families.contains(&f) {
            continue;
        }
        match f {
            Family::Pitch => out.extend([
                CaseKind::PitchUp,
                CaseKind::PitchDown,
                CaseKind::PitchChecked,
            ]),
            Family::Roll => out.extend([
                CaseKind::Roll { n_g: 1.0 },
                CaseKind::Roll {
                    n_g: 2.0 / 3.0 * limit_n_g,
                },
            ]),
            Family::Yaw => out.push(CaseKind::Yaw),
            Family::Gust => {
                for &h in gradients_m {
                    out.push(CaseKind::Gust { h_m: h, up: true });
                    out.push(CaseKind::Gust { h_m: h, up: false });
                }
            }
            Family::Turbulence => out.extend(
                [
                    TurbulenceAxes::Vertical,
                    TurbulenceAxes::Lateral,
                    TurbulenceAxes::All,
                ]
                .map(|axes| CaseKind::Turbulence { axes }),
            ),
        }
    }
    out
}
