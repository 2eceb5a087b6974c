//! The combined 9-state pilot model of one axis (paper Eq. 23) and the dual-channel pilot.
//!
//! State order (Eq. 23): `x_f1, x_f2` (feed-forward, Eq. 22), `x_e` (error path), `x_edot`
//! (error-rate path, Eq. 18), `x_d1, x_d2` (2nd-order Padé of the delay), `x_n1, x_n2, x_n3`
//! (neuromuscular, Eq. 20). Inputs `[r, e, edot]` (rad, rad, rad/s), output `stick` (±1),
//! without the remnant (which is added to the output, see [`crate::remnant`]).
//!
//! With the blocks `(A_f, B_f, C_f, D_f)`, `(A_e, …)`, `(A_ė, …)`, the delay `(A_d, B_d, C_d,
//! D_d)` and the neuromuscular `(A_n, B_n, C_n, 0)`, the delay input is
//! `u_d = C_f x_f + C_e x_e + C_ė x_ė + D_f r + D_e e + D_ė ė`, and
//!
//! ```text
//! ẋ_f = A_f x_f + B_f r,  ẋ_e = A_e x_e + B_e e,  ẋ_ė = A_ė x_ė + B_ė ė,
//! ẋ_d = A_d x_d + B_d u_d,
//! ẋ_n = A_n x_n + B_n (C_d x_d + D_d u_d),         δ_m = C_n x_n
//! ```
//!
//! which is Eq. 23 (its rows 4–5 read `B_d C_f, B_d C_e, B_d C_ė, A_d` and
//! `B_n C_f, B_n C_e, B_n C_ė, B_n C_d, A_n` because `D_d = 1`).

use crate::blocks::{delay_ss, error_path_ss, feedforward_ss, neuromuscular_ss, rate_path_ss};
use crate::params::{AxisParams, PilotParams};
use lti::StateSpace;
use nalgebra::{DMatrix, SMatrix};

/// Number of states of one axis.
pub const AXIS_STATES: usize = 9;
/// Input names of one axis, in order.
pub const AXIS_INPUTS: [&str; 3] = ["r", "e", "edot"];
/// State names of one axis, in Eq. 23 order.
pub const AXIS_STATE_NAMES: [&str; 9] = [
    "x_f1", "x_f2", "x_e", "x_edot", "x_d1", "x_d2", "x_n1", "x_n2", "x_n3",
];

/// Structural sparsity of Eq. 23: for each state row, the half-open range of state columns of
/// `A` that can be non-zero. The feed-forward (`x_f`), error (`x_e`) and error-rate (`x_ė`)
/// blocks are driven only by themselves, the delay (`x_d`) by those and itself, the
/// neuromuscular block (`x_n`) by everything: `A` is block lower triangular, and so is
/// `e^(A dt)` (a power series of block lower triangular matrices).
pub const A_ROW_COLUMNS: [(usize, usize); AXIS_STATES] = [
    (0, 2),
    (0, 2),
    (2, 3),
    (3, 4),
    (0, 6),
    (0, 6),
    (0, 9),
    (0, 9),
    (0, 9),
];
/// For each state row, the half-open range of inputs `[r, e, ė]` of `B` that can be non-zero
/// (`x_f` sees `r`, `x_e` sees `e`, `x_ė` sees `ė`, the delay and neuromuscular blocks all
/// three through `u_d`); the ZOH input matrix `∫ e^(A s) ds B` keeps the same pattern.
pub const B_ROW_INPUTS: [(usize, usize); AXIS_STATES] = [
    (0, 1),
    (0, 1),
    (1, 2),
    (2, 3),
    (0, 3),
    (0, 3),
    (0, 3),
    (0, 3),
    (0, 3),
];
/// The states `C` reads: the stick is the neuromuscular output `C_n x_n`.
pub const C_COLUMNS: (usize, usize) = (6, 9);

/// `A` (9×9), `B` (9×3) and `C` (1×9) of Eq. 23 as fixed-size matrices (`D = 0`).
pub type AxisMatrices = (SMatrix<f64, 9, 9>, SMatrix<f64, 9, 3>, SMatrix<f64, 1, 9>);

/// Assemble Eq. 23 for one axis.
pub fn axis_matrices(p: &AxisParams) -> AxisMatrices {
    let f = feedforward_ss(p);
    let e = error_path_ss(p);
    let q = rate_path_ss(p);
    let d = delay_ss(p.tau_s);
    let n = neuromuscular_ss(p);
    let mut a = SMatrix::<f64, 9, 9>::zeros();
    let mut b = SMatrix::<f64, 9, 3>::zeros();
    let mut c = SMatrix::<f64, 1, 9>::zeros();
    // u_d = Cu x + Du u with x in Eq. 23 order and u = [r, e, edot]
    let mut cu = DMatrix::<f64>::zeros(1, 9);
    cu.view_mut((0, 0), (1, 2)).copy_from(&f.c);
    cu[(0, 2)] = e.c[(0, 0)];
    cu[(0, 3)] = q.c[(0, 0)];
    let du = DMatrix::from_row_slice(1, 3, &[f.d[(0, 0)], e.d[(0, 0)], q.d[(0, 0)]]);
    // block diagonal parts
    let mut set = |r0: usize, c0: usize, m: &DMatrix<f64>| {
        for i in 0..m.nrows() {
            for j in 0..m.ncols() {
                a[(r0 + i, c0 + j)] = m[(i, j)];
            }
        }
    };
    set(0, 0, &f.a);
    set(2, 2, &e.a);
    set(3, 3, &q.a);
    set(4, 4, &d.a);
    set(6, 6, &n.a);
    // delay driven by u_d
    let bd_cu = &d.b * &cu;
    let bn_dd = &n.b * d.d[(0, 0)];
    let bn_du = &bn_dd * &cu;
    let bn_cd = &n.b * &d.c;
    for i in 0..2 {
        for j in 0..4 {
            a[(4 + i, j)] += bd_cu[(i, j)];
        }
    }
    for i in 0..3 {
        for j in 0..4 {
            a[(6 + i, j)] += bn_du[(i, j)];
        }
        for j in 0..2 {
            a[(6 + i, 4 + j)] += bn_cd[(i, j)];
        }
    }
    // inputs
    b[(0, 0)] = f.b[(0, 0)];
    b[(1, 0)] = f.b[(1, 0)];
    b[(2, 1)] = e.b[(0, 0)];
    b[(3, 2)] = q.b[(0, 0)];
    let bd_du = &d.b * &du;
    let bn_ddu = &bn_dd * &du;
    for j in 0..3 {
        for i in 0..2 {
            b[(4 + i, j)] += bd_du[(i, j)];
        }
        for i in 0..3 {
            b[(6 + i, j)] += bn_ddu[(i, j)];
        }
    }
    for j in 0..3 {
        c[(0, 6 + j)] = n.c[(0, j)];
    }
    (a, b, c)
}

/// The 9-state model of one axis (Eq. 23) as a named [`StateSpace`]: inputs `r, e, edot`,
/// output `stick`.
pub fn axis_ss(p: &AxisParams) -> StateSpace {
    let (a, b, c) = axis_matrices(p);
    StateSpace::new(
        DMatrix::from_column_slice(9, 9, a.as_slice()),
        DMatrix::from_column_slice(9, 3, b.as_slice()),
        DMatrix::from_column_slice(1, 9, c.as_slice()),
        DMatrix::zeros(1, 3),
    )
    .expect("9-state sizes")
    .named(&AXIS_INPUTS, &["stick"], &AXIS_STATE_NAMES)
    .expect("names")
}

/// The same model built a second way: the blocks joined by signal name with
/// [`lti::interconnect`] (used to cross-check [`axis_ss`]).
pub fn axis_ss_interconnected(p: &AxisParams) -> lti::Result<StateSpace> {
    let f = feedforward_ss(p);
    let e = error_path_ss(p);
    let q = rate_path_ss(p);
    let sum = lti::summing_junction(&[("u_f", 1.0), ("u_e", 1.0), ("u_edot", 1.0)], "u_d");
    let d = delay_ss(p.tau_s);
    let n = neuromuscular_ss(p);
    lti::interconnect(&[&f, &e, &q, &sum, &d, &n], &AXIS_INPUTS, &["stick"])
}

fn prefixed(mut g: StateSpace, axis: &str) -> StateSpace {
    g.inputs = g.inputs.iter().map(|s| format!("{axis}_{s}")).collect();
    g.outputs = g.outputs.iter().map(|s| format!("{axis}_{s}")).collect();
    g.prefix_states(axis)
}

/// The dual-channel pilot (pitch and roll, 18 states): inputs `pitch_r, pitch_e, pitch_edot,
/// roll_r, roll_e, roll_edot`, outputs `pitch_stick, roll_stick`, states `pitch.x_f1 …`.
pub fn dual_ss(p: &PilotParams) -> StateSpace {
    let pitch = prefixed(axis_ss(&p.pitch), "pitch");
    let roll = prefixed(axis_ss(&p.roll), "roll");
    lti::append(&[&pitch, &roll])
}
