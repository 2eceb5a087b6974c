//! Points attached to the structure: the node nearest a point and a point rigidly linked to a
//! node's mode shape.

use crate::dynamics::rigid::{cross, dot};
use crate::error::AircraftError;
use crate::structure::{Component, ModalModel};

/// `u + θ × (p − n)`: a point rigidly attached to node `n` of a mode shape `[u, θ]`.
pub(super) fn rigid_link(shape: [f64; 6], node_m: [f64; 3], p: [f64; 3]) -> [f64; 6] {
    let th = [shape[3], shape[4], shape[5]];
    let d = cross(th, [p[0] - node_m[0], p[1] - node_m[1], p[2] - node_m[2]]);
    [
        shape[0] + d[0],
        shape[1] + d[1],
        shape[2] + d[2],
        shape[3],
        shape[4],
        shape[5],
    ]
}

/// Squared distance between two points (m²).
pub(super) fn dist2(a: [f64; 3], b: [f64; 3]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
}

/// Nearest node of `component` to `p`.
pub fn nearest_node(
    structure: &ModalModel,
    component: Component,
    p: [f64; 3],
) -> Result<usize, AircraftError> {
    structure
        .nodes
        .iter()
        .enumerate()
        .filter(|(_, n)| n.component == component)
        .min_by(|a, b| {
            let d = |n: &crate::structure::Node| {
                let r = [n.pos_m[0] - p[0], n.pos_m[1] - p[1], n.pos_m[2] - p[2]];
                dot(r, r)
            };
            d(a.1).total_cmp(&d(b.1))
        })
        .map(|(i, _)| i)
        .ok_or_else(|| AircraftError::Model(format!("the structure has no {component:?} nodes")))
}
