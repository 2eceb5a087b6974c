//! How far a flown path strays from its reference: the distance to the reference point of the
//! same time, and the distance to the reference *path* (the nearest point of its polyline,
//! whatever its time) that the tunnel of radius `R_circ` is drawn around (paper Eq. 13).
//!
//! The tunnel is a tube around the path, so a flight that lags along the path by 300 m but is
//! on it is inside; the same-time distance, which also counts that lag, is reported beside it.

use crate::reference::Reference;

/// Running statistics of the deviation of a flown path from a reference.
#[derive(Debug, Clone)]
pub struct PathDeviation {
    /// Reference positions, NED m, one per reference sample.
    path: Vec<[f64; 3]>,
    /// Index of the last nearest segment (the search starts there).
    seg: usize,
    /// Tunnel radius (m).
    radius_m: f64,
    /// Largest distance to the path so far (m) and its time (s).
    pub max_path_m: (f64, f64),
    /// Largest distance to the same-time reference point (m) and its time (s).
    pub max_same_time_m: (f64, f64),
    /// Samples seen, and of those outside the tunnel.
    pub samples: (u64, u64),
}

/// How many segments either side of the last nearest one are searched per sample. The nearest
/// point moves along the path with the aircraft, about one 10 ms segment per 10 ms frame, so
/// the window follows it however far the flight lags or leads; ±16 segments (±0.16 s of the
/// reference) leave a wide margin for speed differences between frames (a wider window cost
/// a tenth of the flight's time).
const SEARCH_WINDOW: usize = 16;

impl PathDeviation {
    /// A tracker for `reference`.
    pub fn new(reference: &Reference) -> Self {
        Self {
            path: reference.samples.iter().map(|s| s.p_m).collect(),
            seg: 0,
            radius_m: reference.tunnel_radius_m,
            max_path_m: (0.0, 0.0),
            max_same_time_m: (0.0, 0.0),
            samples: (0, 0),
        }
    }

    /// Distance (m) from `p` to the polyline of the reference, searched within
    /// [`SEARCH_WINDOW`] segments of the last nearest one.
    pub fn distance_to_path(&mut self, p: [f64; 3]) -> f64 {
        let n = self.path.len();
        let lo = self.seg.saturating_sub(SEARCH_WINDOW);
        let hi = (self.seg + SEARCH_WINDOW).min(n - 1);
        let mut best = (f64::INFINITY, self.seg);
        for j in lo..hi {
            let d = segment_distance(p, self.path[j], self.path[j + 1]);
            if d < best.0 {
                best = (d, j);
            }
        }
        self.seg = best.1;
        best.0
    }

    /// Account the flown position `p` (NED m) at time `t_s` against the reference point of the
    /// same time `p_ref`; returns `(distance to the path, distance to p_ref)` (m).
    pub fn add(&mut self, t_s: f64, p: [f64; 3], p_ref: [f64; 3]) -> (f64, f64) {
        let d_path = self.distance_to_path(p);
        let d_same = norm(sub(p, p_ref));
        if d_path > self.max_path_m.0 {
            self.max_path_m = (d_path, t_s);
        }
        if d_same > self.max_same_time_m.0 {
            self.max_same_time_m = (d_same, t_s);
        }
        self.samples.0 += 1;
        if d_path > self.radius_m {
            self.samples.1 += 1;
        }
        (d_path, d_same)
    }

    /// Whether every sample so far was inside the tunnel.
    pub fn inside(&self) -> bool {
        self.samples.1 == 0
    }

    /// Tunnel radius (m).
    pub fn radius_m(&self) -> f64 {
        self.radius_m
    }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// Distance from `p` to the segment `a–b`.
fn segment_distance(p: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    let ab = sub(b, a);
    let ap = sub(p, a);
    let l2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
    let w = if l2 > 0.0 {
        ((ap[0] * ab[0] + ap[1] * ab[1] + ap[2] * ab[2]) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    norm(sub(ap, [w * ab[0], w * ab[1], w * ab[2]]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::tests::straight;

    #[test]
    fn lag_along_the_path_is_inside_an_offset_is_not() {
        let r = straight(10.0);
        let mut d = PathDeviation::new(&r);
        // Flying 10 % slower than the reference, on its path: every frame inside, the
        // same-time distance growing to 97.5 m at 5 s.
        for k in 0..=500 {
            let t = k as f64 * 0.01;
            let (dp, ds) = d.add(t, [175.5 * t, 0.0, -3660.0], [195.0 * t, 0.0, -3660.0]);
            assert!(dp < 1e-9 && (ds - 19.5 * t).abs() < 1e-9, "{t}");
        }
        assert!(d.inside());
        // 150 m right and 150 m low: 212 m from the path, outside the 200 m tunnel.
        let (dp, _) = d.add(6.0, [877.5, 150.0, -3510.0], [1170.0, 0.0, -3660.0]);
        assert!((dp - 150.0 * 2f64.sqrt()).abs() < 1e-9);
        assert!(!d.inside());
        assert_eq!(d.samples, (502, 1));
        assert_eq!(d.max_path_m.1, 6.0);
    }
}
