//! Loads recovery on the assembled aircraft at spanwise stations of both wings and both HTP
//! halves: force summation (primary) and the mode-displacement method (cross-check).
//!
//! Stations are the midpoints of the beam elements of each component (the attachment element
//! to the fuselage included: on the wing its midpoint is the carry-through inside the fuselage)
//! plus, on each wing, the side of body: the point of the elastic axis at `|y|` equal to the
//! fuselage radius there (the wing–fuselage intersection, from the `[aero.fuselage]` radii), cut
//! normal to the wing element outboard of it. That station is the wing's root
//! ([`LoadsRecovery::root`]).
//!
//! Bookkeeping: a load belongs to the outboard side of a cut by the point where it enters the
//! wing's elastic axis ([`Cut::is_outboard_point`]): strips by their axis point in the same
//! streamwise section, lumped masses by their node, and everything carried by a pylon (the
//! engine mass, the pylon's own structure, the nacelle's aerodynamic load, the thrust) by the
//! pylon's wing node, the attachment of the pylon to the wing.
//!
//! Each station reports shear, bending and torsion about the elastic axis and bending and
//! torsion about the streamwise (body x, y) axes through the station's elastic-axis point
//! ([`SectionLoads`]). At a station the outboard loads are (docs/models.md §Loads recovery):
//!
//! ```text
//! aerodynamic   F_k, M_k of every strip/nacelle attached outboard (about r_k)
//! thrust        T_e along the thrust line of every engine attached outboard
//! inertial      −m_j a_j,  a_j = a_cg + ω̇ × r_j + ω × (ω × r_j) + Σᵢ uᵢ(r_j) η̈ᵢ
//!               −I_j (ω̇ + Σᵢ θᵢ η̈ᵢ) − ω × I_j ω       (lumped masses, r_j from the CG)
//! gravity       m_j Rᵀ [0, 0, g]
//! ```
//!
//! Mode displacement: `L(station) = Σᵢ ηᵢ Lᵢ(station)`, with `Lᵢ` the internal loads of mode `i`
//! from the element stiffness (`structure::ModalModel::modal_section_loads`), resolved on the
//! same axes as the force summation.
//!
//! Mode acceleration (the static correction of the truncated modal sum): with the modal
//! equations `η̈ᵢ + 2ζᵢωᵢη̇ᵢ + ωᵢ²ηᵢ = Qᵢ/Mᵢ` solved for `ηᵢ`, the elastic deflection is the
//! static response to the applied and rigid-body inertial loads less the modes' own inertia
//! and damping, so
//!
//! ```text
//! L_ma(station) = L_static(aero, thrust, gravity, rigid-body inertia)
//!                 − Σᵢ (η̈ᵢ + 2ζᵢωᵢη̇ᵢ)/ωᵢ² · Lᵢ(station)
//! ```
//!
//! where `L_static` of a load set in equilibrium is, at a cut of the wing or tail (statically
//! determinate outboard of it), the sum of the loads outboard: the force summation with the
//! masses' elastic accelerations left out ([`LoadsRecovery::mode_acceleration`]). Every
//! mode not retained enters through `L_static` at its static response (Bisplinghoff, Ashley &
//! Halfman, *Aeroelasticity*, §9-4).

use super::inertial::{mass_loads, InertialLoads, Motion};
use super::summation::{Cut, ForceSummation, LoadPoint, SectionLoads};
use crate::dynamics::quaternion;
use crate::error::AircraftError;
use crate::model::FlexibleAircraft;
use crate::structure::Component;
use crate::vec3::{cross, dot};

/// The components with load stations, and their group numbers.
pub const LOAD_COMPONENTS: [Component; 4] = [
    Component::WingRight,
    Component::WingLeft,
    Component::HtpRight,
    Component::HtpLeft,
];

fn group_of(c: Component) -> usize {
    Component::ALL
        .iter()
        .position(|&a| a == c)
        .unwrap_or(usize::MAX)
}

fn component_name(c: Component) -> &'static str {
    match c {
        Component::WingRight => "wing_right",
        Component::WingLeft => "wing_left",
        Component::HtpRight => "htp_right",
        Component::HtpLeft => "htp_left",
        Component::Fuselage => "fuselage",
        Component::Fin => "fin",
        Component::PylonRight => "pylon_right",
        Component::PylonLeft => "pylon_left",
    }
}

/// A load station.
#[derive(Debug, Clone)]
pub struct Station {
    /// Component.
    pub component: Component,
    /// Index along the component, 0 at the root.
    pub index: usize,
    /// Spanwise coordinate y of the station (m; negative on the left).
    pub y_m: f64,
    /// Column prefix, e.g. `wing_right_y4.62`.
    pub name: String,
    /// The wing's side-of-body station.
    pub side_of_body: bool,
}

/// `|y|` (m) of the wing–fuselage intersection on `component`'s elastic axis: the fixed point of
/// `y = r(x(y))`, `r(x)` the fuselage radius (linear between the `[aero.fuselage]` stations) and
/// `x(y)` the axis point at `y`; `None` without an element there.
fn side_of_body(
    fe: &crate::structure::fe::FeModel,
    elements: &[usize],
    fuselage: &crate::aero::config::FuselageConfig,
) -> Option<([f64; 3], [f64; 3])> {
    let radius = |x: f64| -> f64 {
        let (xs, rs) = (&fuselage.x_m, &fuselage.radius_m);
        for i in 0..xs.len().saturating_sub(1) {
            let (a, b) = (xs[i], xs[i + 1]);
            if (x <= a && x >= b) || (x >= a && x <= b) {
                let t = if a == b { 0.0 } else { (x - a) / (b - a) };
                return rs[i] + t * (rs[i + 1] - rs[i]);
            }
        }
        0.0
    };
    // The element whose |y| range holds y (the outboard one at a node) and the axis point.
    let at = |y: f64| -> Option<([f64; 3], [f64; 3])> {
        const TOL: f64 = 1e-9;
        elements.iter().find_map(|&e| {
            let el = &fe.elements[e];
            let (mut a, mut b) = (fe.nodes[el.i], fe.nodes[el.j]);
            if a[1].abs() > b[1].abs() {
                std::mem::swap(&mut a, &mut b);
            }
            let (ya, yb) = (a[1].abs(), b[1].abs());
            if !(ya - TOL <= y && y < yb - TOL) {
                return None;
            }
            let t = (y - ya) / (yb - ya);
            let p = [
                a[0] + t * (b[0] - a[0]),
                a[1] + t * (b[1] - a[1]),
                a[2] + t * (b[2] - a[2]),
            ];
            Some((p, [b[0] - a[0], b[1] - a[1], b[2] - a[2]]))
        })
    };
    let mut y = fuselage.radius_m.iter().cloned().fold(0.0, f64::max);
    for _ in 0..20 {
        let (p, _) = at(y)?;
        let r = radius(p[0]);
        if (r - y).abs() < 1e-9 {
            break;
        }
        y = r;
    }
    at(y)
}

/// Loads recovery for one model: stations, outboard sets and modal section loads.
#[derive(Debug, Clone)]
pub struct LoadsRecovery {
    /// The stations (right wing, left wing, right HTP, left HTP; root → tip).
    pub stations: Vec<Station>,
    /// Every load point (strips, masses, engines).
    fs: ForceSummation,
    /// The applied loads' points only (strips, engines), and the inertial and gravity loads of
    /// the masses as a linear map of the motion: the fast form of the summation.
    applied: ForceSummation,
    inertial: InertialLoads,
    /// Modal loads per station and mode: `[station · n_modes + mode]`.
    modal: Vec<SectionLoads>,
    forces: Vec<[f64; 3]>,
    moments: Vec<[f64; 3]>,
    /// Thrust vector of every engine (N, body axes).
    thrust: Vec<[f64; 3]>,
}

impl LoadsRecovery {
    /// Stations and precomputed data for `model`.
    pub fn new(model: &FlexibleAircraft) -> Result<Self, AircraftError> {
        let st = &model.structure();
        let af = st.airframe();
        let fe = &af.fe;
        let mut stations = Vec::new();
        let mut cuts = Vec::new();
        for &comp in &LOAD_COMPONENTS {
            let mut els: Vec<(f64, Cut)> = Vec::new();
            for (e, el) in fe.elements.iter().enumerate() {
                if af.element_component[e] != comp {
                    continue;
                }
                let (a, b) = (fe.nodes[el.i], fe.nodes[el.j]);
                let mid = [
                    0.5 * (a[0] + b[0]),
                    0.5 * (a[1] + b[1]),
                    0.5 * (a[2] + b[2]),
                ];
                let mut span = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
                if span[1] * mid[1] < 0.0 {
                    span = [-span[0], -span[1], -span[2]];
                }
                els.push((mid[1].abs(), Cut::new(group_of(comp), mid, span)));
            }
            let mut sob = None;
            if matches!(comp, Component::WingRight | Component::WingLeft) {
                let own: Vec<usize> = (0..fe.elements.len())
                    .filter(|&e| af.element_component[e] == comp)
                    .collect();
                if let Some((p, span)) = side_of_body(fe, &own, &model.config().aero.fuselage) {
                    sob = Some(p[1].abs());
                    els.push((p[1].abs(), Cut::new(group_of(comp), p, span)));
                }
            }
            els.sort_by(|a, b| a.0.total_cmp(&b.0));
            for (index, (ay, cut)) in els.into_iter().enumerate() {
                stations.push(Station {
                    component: comp,
                    index,
                    y_m: cut.point_m[1],
                    name: format!("{}_y{:.2}", component_name(comp), cut.point_m[1].abs()),
                    side_of_body: sob == Some(ay),
                });
                cuts.push(cut);
            }
        }
        // Pylons: engine node → the pylon's wing node (where the pylon enters the wing), and
        // the wing the pylon belongs to.
        let pylons: Vec<([f64; 3], [f64; 3], Component)> = fe
            .elements
            .iter()
            .enumerate()
            .filter_map(|(e, el)| {
                let wing = match af.element_component[e] {
                    Component::PylonRight => Component::WingRight,
                    Component::PylonLeft => Component::WingLeft,
                    _ => return None,
                };
                Some((fe.nodes[el.j], fe.nodes[el.i], wing))
            })
            .collect();
        let at_pylon_root = |attach: [f64; 3]| -> [f64; 3] {
            pylons
                .iter()
                .find(|(eng, ..)| (0..3).all(|a| (eng[a] - attach[a]).abs() < 1e-6))
                .map_or(attach, |p| p.1)
        };
        // Load points: aero elements, lumped masses, engines (this order).
        let mut points = Vec::new();
        for a in model.strip_points() {
            points.push(LoadPoint {
                group: group_of(a.component),
                pos_m: a.pos_m,
                attach_m: at_pylon_root(a.attach_m),
            });
        }
        for m in model.masses() {
            let node_m = st.nodes[m.node].pos_m;
            // The pylon's own structure (its element's lumped halves) enters the wing at the
            // pylon's wing node, as the engine it carries.
            let pylon = match m.component {
                Component::PylonRight | Component::PylonLeft => pylons
                    .iter()
                    .find(|(eng, root, _)| {
                        let d =
                            |p: [f64; 3]| (0..3).map(|a| (p[a] - node_m[a]).powi(2)).sum::<f64>();
                        d(*eng) < 1e-12 || d(*root) < 1e-12
                    })
                    .map(|p| (p.2, p.1)),
                _ => None,
            };
            let (comp, attach) = pylon.unwrap_or((m.component, at_pylon_root(node_m)));
            points.push(LoadPoint {
                group: group_of(comp),
                pos_m: m.pos_m,
                attach_m: attach,
            });
        }
        for a in model.engine_points() {
            points.push(LoadPoint {
                group: group_of(a.component),
                pos_m: a.pos_m,
                attach_m: at_pylon_root(a.attach_m),
            });
        }
        let n_points = points.len();
        let n_strips = model.strip_points().len();
        let n_masses = model.masses().len();
        let applied_points: Vec<LoadPoint> = points[..n_strips]
            .iter()
            .chain(&points[n_strips + n_masses..])
            .copied()
            .collect();
        let applied = ForceSummation::new(cuts.clone(), applied_points);
        let fs = ForceSummation::new(cuts, points);
        let inertial = InertialLoads::new(
            &fs,
            n_strips,
            model.masses(),
            model.mass_shapes(),
            model.cg_m(),
            model.n_modes(),
        );
        // Modal section loads on the cut axes.
        let nm = model.n_modes();
        let mut modal = Vec::with_capacity(fs.cuts.len() * nm);
        for (c, s) in fs.cuts.iter().zip(&stations) {
            let ap = st.axis_point(s.component, c.point_m)?;
            let flip = if dot(ap.frame[0], c.span) < 0.0 {
                -1.0
            } else {
                1.0
            };
            for i in 0..nm {
                let l = st.modal_section_loads(i, s.component, c.point_m)?;
                let fl = [l.axial_n, l.shear_chord_n, l.shear_flap_n];
                let ml = [l.torsion_nm, l.bending_flap_nm, l.bending_chord_nm];
                let mut f = [0.0; 3];
                let mut m = [0.0; 3];
                for k in 0..3 {
                    for a in 0..3 {
                        f[a] += flip * fl[k] * ap.frame[k][a];
                        m[a] += flip * ml[k] * ap.frame[k][a];
                    }
                }
                modal.push(SectionLoads::resolve(c, f, m));
            }
        }
        Ok(Self {
            stations,
            fs,
            applied,
            inertial,
            modal,
            forces: vec![[0.0; 3]; n_points],
            moments: vec![[0.0; 3]; n_points],
            thrust: vec![[0.0; 3]; model.propulsion().engines.len()],
        })
    }

    /// The cuts, one per station (point on the elastic axis, outboard and up directions).
    pub fn cuts(&self) -> &[Cut] {
        &self.fs.cuts
    }

    /// The load points (aero elements, lumped masses, engines, in that order) with the
    /// attachment points the outboard decision uses.
    pub fn points(&self) -> &[LoadPoint] {
        self.fs.points()
    }

    /// Indices into [`LoadsRecovery::points`] of the loads outboard of station `s`.
    pub fn outboard(&self, s: usize) -> &[usize] {
        self.fs.outboard(s)
    }

    /// The force summation over the stations' cuts.
    pub fn summation(&self) -> &ForceSummation {
        &self.fs
    }

    /// Number of stations.
    pub fn n_stations(&self) -> usize {
        self.stations.len()
    }

    /// Index of the root station of `component`: the side of body on the wings, the most
    /// inboard station otherwise.
    pub fn root(&self, component: Component) -> Option<usize> {
        self.stations
            .iter()
            .position(|s| s.component == component && s.side_of_body)
            .or_else(|| {
                self.stations
                    .iter()
                    .position(|s| s.component == component && s.index == 0)
            })
    }

    /// The motion features of the inertial loads at state `x` with derivative `dx`.
    fn motion<'a>(model: &FlexibleAircraft, x: &[f64], dx: &'a [f64]) -> Motion<'a> {
        let l = model.layout();
        let r = quaternion::dcm_body_to_ned(&x[l.quat..l.quat + 4]);
        let g_b = quaternion::apply_transpose(&r, [0.0, 0.0, model.options().gravity_m_s2]);
        let a_cg = model.last().accel_cg;
        Motion {
            b: std::array::from_fn(|a| g_b[a] - a_cg[a]),
            omega_dot: model.last().omega_dot,
            omega: [x[l.rates], x[l.rates + 1], x[l.rates + 2]],
            eta_dd: &dx[l.eta_dot..l.eta_dot + l.n_modes],
        }
    }

    /// The applied loads (strips, then engines) into `forces`/`moments` from index 0 and
    /// `engines_at` on: `model.last` and `model.strip_load` must belong to `x`.
    fn applied_loads(
        model: &FlexibleAircraft,
        x: &[f64],
        forces: &mut [[f64; 3]],
        moments: &mut [[f64; 3]],
        engines_at: usize,
    ) {
        for k in 0..model.strip_points().len() {
            let sl = model.strip_load(k);
            forces[k] = sl.force_n;
            moments[k] = sl.moment_nm;
        }
        for (e, t) in Self::thrust(model, x).enumerate() {
            forces[engines_at + e] = t;
            moments[engines_at + e] = [0.0; 3];
        }
    }

    /// Thrust vector (N, body axes) of every engine at state `x` (its thrust states, the density
    /// of `model.last`).
    fn thrust<'a>(
        model: &'a FlexibleAircraft,
        x: &'a [f64],
    ) -> impl Iterator<Item = [f64; 3]> + 'a {
        let (l, rho, p) = (
            model.layout(),
            model.last().density_kg_m3,
            model.propulsion(),
        );
        p.engines.iter().enumerate().map(move |(e, eng)| {
            let t = p.thrust_n(e, x[l.engines + e], rho);
            eng.direction.map(|d| t * d)
        })
    }

    /// Every point load (aero, inertial + gravity, thrust) of state `x`, whose derivative `dx`
    /// the model has just evaluated (so `model.last` and `model.strip_load` belong to `x`).
    fn point_loads(&mut self, model: &FlexibleAircraft, x: &[f64], dx: &[f64]) {
        let (ns, nmass) = (model.strip_points().len(), model.masses().len());
        let (f, m) = (&mut self.forces, &mut self.moments);
        Self::applied_loads(model, x, f, m, ns + nmass);
        let motion = Self::motion(model, x, dx);
        let r = ns..ns + nmass;
        mass_loads(
            model.masses(),
            model.mass_shapes(),
            model.cg_m(),
            &motion,
            &mut f[r.clone()],
            &mut m[r],
        );
    }

    /// Force-summation loads at every station into `out` (one per station). `dx` must be the
    /// derivative the model has just computed at `x` (e.g. by `model.derivatives` or
    /// `model.outputs`).
    ///
    /// The applied loads (strips, thrust) are summed point by point; the masses' inertial and
    /// gravity loads come from their precomputed linear map of the motion
    /// ([`super::inertial`]), equal to summing them one by one
    /// ([`Self::force_summation_explicit`]) up to rounding.
    pub fn force_summation(
        &mut self,
        model: &FlexibleAircraft,
        x: &[f64],
        dx: &[f64],
        out: &mut [SectionLoads],
    ) {
        #[cfg(target_arch = "x86_64")]
        if crate::simd::has_avx2() {
            // SAFETY: AVX2 is available (checked just above).
            unsafe { self.force_summation_avx2(model, x, dx, out) };
            return;
        }
        self.force_summation_impl(model, x, dx, out);
    }

    /// [`Self::force_summation`] compiled for AVX2 (the same operations in the same order:
    /// identical results).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn force_summation_avx2(
        &mut self,
        model: &FlexibleAircraft,
        x: &[f64],
        dx: &[f64],
        out: &mut [SectionLoads],
    ) {
        self.force_summation_impl(model, x, dx, out);
    }

    #[inline(always)]
    fn force_summation_impl(
        &mut self,
        model: &FlexibleAircraft,
        x: &[f64],
        dx: &[f64],
        out: &mut [SectionLoads],
    ) {
        let ns = model.strip_points().len();
        for (f, t) in self.thrust.iter_mut().zip(Self::thrust(model, x)) {
            *f = t;
        }
        let thrust = &self.thrust;
        self.applied.evaluate_by(
            |k| {
                if k < ns {
                    let sl = model.strip_load(k);
                    (sl.force_n, sl.moment_nm)
                } else {
                    (thrust[k - ns], [0.0; 3])
                }
            },
            out,
        );
        self.inertial.add_to(&Self::motion(model, x, dx), out);
    }

    /// [`Self::force_summation`] with every load of every point (strips, masses, engines)
    /// formed and summed one by one: the reference of the fast form.
    pub fn force_summation_explicit(
        &mut self,
        model: &FlexibleAircraft,
        x: &[f64],
        dx: &[f64],
        out: &mut [SectionLoads],
    ) {
        self.point_loads(model, x, dx);
        self.fs.evaluate(&self.forces, &self.moments, out);
    }

    /// Resultant force and moment about the CG of every load on the aircraft (aero, thrust,
    /// inertial and gravity): zero for a consistent model at any instant (d'Alembert). Same
    /// preconditions as [`LoadsRecovery::force_summation`].
    pub fn total_resultant(
        &mut self,
        model: &FlexibleAircraft,
        x: &[f64],
        dx: &[f64],
    ) -> [[f64; 3]; 2] {
        self.point_loads(model, x, dx);
        let cg = model.cg_m();
        let mut f = [0.0; 3];
        let mut m = [0.0; 3];
        for (k, p) in self.fs.points().iter().enumerate() {
            let arm = [p.pos_m[0] - cg[0], p.pos_m[1] - cg[1], p.pos_m[2] - cg[2]];
            let mk = cross(arm, self.forces[k]);
            for a in 0..3 {
                f[a] += self.forces[k][a];
                m[a] += self.moments[k][a] + mk[a];
            }
        }
        [f, m]
    }

    /// Mode-displacement loads `Σᵢ ηᵢ Lᵢ` at every station into `out`.
    pub fn mode_displacement(&self, model: &FlexibleAircraft, x: &[f64], out: &mut [SectionLoads]) {
        let l = model.layout();
        let nm = l.n_modes;
        for (c, o) in out.iter_mut().enumerate().take(self.stations.len()) {
            let mut s = SectionLoads::default();
            for i in 0..nm {
                let li = &self.modal[c * nm + i];
                let eta = x[l.eta + i];
                s.shear_n += eta * li.shear_n;
                s.bending_nm += eta * li.bending_nm;
                s.torsion_nm += eta * li.torsion_nm;
                s.bending_stream_nm += eta * li.bending_stream_nm;
                s.torsion_stream_nm += eta * li.torsion_stream_nm;
            }
            *o = s;
        }
    }

    /// Mode-acceleration (static-correction) loads at every station into `out` (module docs):
    /// the force summation of the applied loads, gravity and the rigid-body inertia (elastic
    /// accelerations of the masses left out) less `Σᵢ (η̈ᵢ + 2ζᵢωᵢη̇ᵢ)/ωᵢ² Lᵢ`. Same
    /// preconditions as [`Self::force_summation`] (`dx` the derivative just evaluated at `x`).
    pub fn mode_acceleration(
        &mut self,
        model: &FlexibleAircraft,
        x: &[f64],
        dx: &[f64],
        out: &mut [SectionLoads],
    ) {
        let l = model.layout();
        let nm = l.n_modes;
        let ns = model.strip_points().len();
        for (f, t) in self.thrust.iter_mut().zip(Self::thrust(model, x)) {
            *f = t;
        }
        let thrust = &self.thrust;
        self.applied.evaluate_by(
            |k| {
                if k < ns {
                    let sl = model.strip_load(k);
                    (sl.force_n, sl.moment_nm)
                } else {
                    (thrust[k - ns], [0.0; 3])
                }
            },
            out,
        );
        let zeros = vec![0.0; nm];
        let mut rigid = Self::motion(model, x, dx);
        rigid.eta_dd = &zeros;
        self.inertial.add_to(&rigid, out);
        let md = model.modal();
        for (c, o) in out.iter_mut().enumerate().take(self.stations.len()) {
            for i in 0..nm {
                let (w, z) = (md.omega_rad_s[i], md.damping_ratio[i]);
                let k = (dx[l.eta_dot + i] + 2.0 * z * w * x[l.eta_dot + i]) / (w * w);
                let li = &self.modal[c * nm + i];
                o.shear_n -= k * li.shear_n;
                o.bending_nm -= k * li.bending_nm;
                o.torsion_nm -= k * li.torsion_nm;
                o.bending_stream_nm -= k * li.bending_stream_nm;
                o.torsion_stream_nm -= k * li.torsion_stream_nm;
            }
        }
    }

    /// CSV header of a loads table: `t_s`, then per station `<name>_<suffix>` for each of
    /// [`SectionLoads::COLUMNS`] (`_shear_n`, `_bending_ea_nm`, `_torsion_ea_nm`,
    /// `_bending_stream_nm`, `_torsion_stream_nm`), the order of [`SectionLoads::values`].
    pub fn header(&self) -> Vec<String> {
        let mut h = vec!["t_s".to_string()];
        for s in &self.stations {
            for c in SectionLoads::COLUMNS {
                h.push(format!("{}_{c}", s.name));
            }
        }
        h
    }
}
