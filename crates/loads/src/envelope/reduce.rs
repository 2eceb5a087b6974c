//! Envelope reduction: at every station, the max and min of shear, bending and torsion over
//! the cases, with the case and flight point that set each; per family as well (the figures'
//! envelopes by case family); and the correlated bending–torsion pairs with their 2-D
//! envelope (convex hull: the "potato").

use super::cases::Family;
use super::recorder::Quantity;
use super::result::CaseResult;
use serde::Serialize;

/// The extreme of one quantity at one station and who set it.
#[derive(Debug, Clone, Serialize)]
pub struct Bound {
    /// The value (N or N·m).
    pub value: f64,
    /// The case id (`<point>/<case>`).
    pub case: String,
    /// The flight point.
    pub point: String,
}

/// One station's envelope.
#[derive(Debug, Clone, Serialize)]
pub struct StationEnvelope {
    /// Station name (e.g. `wing_right_y4.62`).
    pub station: String,
    /// Spanwise coordinate (m).
    pub y_m: f64,
    /// Component name.
    pub component: String,
    /// `[shear, bending, torsion]` maxima.
    pub max: [Bound; 3],
    /// `[shear, bending, torsion]` minima.
    pub min: [Bound; 3],
}

/// The envelope over a set of cases.
#[derive(Debug, Clone, Serialize)]
pub struct Envelope {
    /// Which cases: `all` or a family name.
    pub of: String,
    /// Per station.
    pub stations: Vec<StationEnvelope>,
}

/// Station metadata the reduction needs: name, y, component name.
#[derive(Debug, Clone, Serialize)]
pub struct StationInfo {
    /// Name.
    pub name: String,
    /// Spanwise y (m).
    pub y_m: f64,
    /// Component (`wing_right`, …).
    pub component: String,
    /// The wing's side-of-body station (its root).
    pub side_of_body: bool,
}

/// The envelope of `cases` (those of `family`, or all with `None`) at `stations`; `None` if
/// no case is in the set.
pub fn envelope(
    stations: &[StationInfo],
    cases: &[CaseResult],
    family: Option<Family>,
) -> Option<Envelope> {
    let set: Vec<&CaseResult> = cases
        .iter()
        .filter(|c| family.is_none_or(|f| c.family == f))
        .collect();
    if set.is_empty() {
        return None;
    }
    let st = stations
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let bound = |q: usize, max: bool| {
                let best = set
                    .iter()
                    .map(|c| {
                        let p = &c.peaks[k][q];
                        (if max { p.max.value } else { p.min.value }, c)
                    })
                    .fold(None::<(f64, &&CaseResult)>, |acc, (v, c)| match acc {
                        Some((bv, _)) if (max && bv >= v) || (!max && bv <= v) => acc,
                        _ => Some((v, c)),
                    })
                    .expect("non-empty set");
                Bound {
                    value: best.0,
                    case: best.1.id.clone(),
                    point: best.1.point.clone(),
                }
            };
            StationEnvelope {
                station: s.name.clone(),
                y_m: s.y_m,
                component: s.component.clone(),
                max: std::array::from_fn(|q| bound(q, true)),
                min: std::array::from_fn(|q| bound(q, false)),
            }
        })
        .collect();
    Some(Envelope {
        of: family.map_or("all".into(), |f| f.name().into()),
        stations: st,
    })
}

/// A correlated (bending, torsion) pair at a station: the loads at the instant a case reached
/// an extreme of one of the three quantities.
#[derive(Debug, Clone, Serialize)]
pub struct Pair {
    /// Bending (N·m).
    pub bending_nm: f64,
    /// Torsion (N·m).
    pub torsion_nm: f64,
    /// The case id.
    pub case: String,
    /// Its family.
    pub family: Family,
    /// Which extreme (`max_bending_nm`, …).
    pub at: String,
}

/// The correlated pairs of station `k` over `cases`: six per case (max and min of each
/// quantity).
pub fn correlated_pairs(k: usize, cases: &[CaseResult]) -> Vec<Pair> {
    let mut out = Vec::new();
    for c in cases {
        for (q, qty) in Quantity::ALL.iter().enumerate() {
            for (which, p) in [("max", &c.peaks[k][q].max), ("min", &c.peaks[k][q].min)] {
                if p.at.iter().all(|v| v.is_finite()) {
                    out.push(Pair {
                        bending_nm: p.at[1],
                        torsion_nm: p.at[2],
                        case: c.id.clone(),
                        family: c.family,
                        at: format!("{which}_{}", qty.column()),
                    });
                }
            }
        }
    }
    out
}

/// Convex hull of `pts` (Andrew's monotone chain), counter-clockwise, without repeating the
/// first point; fewer than three distinct points come back as they are.
pub fn convex_hull(pts: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut p: Vec<(f64, f64)> = pts
        .iter()
        .copied()
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .collect();
    p.sort_by(|a, b| a.partial_cmp(b).expect("finite"));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut h: Vec<(f64, f64)> = Vec::with_capacity(2 * p.len());
    for &q in &p {
        while h.len() >= 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
            h.pop();
        }
        h.push(q);
    }
    let lower = h.len() + 1;
    for &q in p.iter().rev().skip(1) {
        while h.len() >= lower && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
            h.pop();
        }
        h.push(q);
    }
    h.pop();
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_of_a_square_with_inner_points() {
        let pts = [
            (0.0, 0.0),
            (1.0, 0.0),
            (1.0, 1.0),
            (0.0, 1.0),
            (0.5, 0.5),
            (0.2, 0.7),
        ];
        let h = convex_hull(&pts);
        assert_eq!(h.len(), 4);
        // Shoelace area of the hull: 1.
        let a: f64 = (0..h.len())
            .map(|i| {
                let (p, q) = (h[i], h[(i + 1) % h.len()]);
                p.0 * q.1 - q.0 * p.1
            })
            .sum::<f64>()
            / 2.0;
        assert!((a - 1.0).abs() < 1e-12);
    }
}
