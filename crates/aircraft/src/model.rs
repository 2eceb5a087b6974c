//! Assembly of the nonlinear flexible aircraft (DESIGN.md 4.6): the free-free modal structure
//! ([`crate::structure::ModalModel`]), the strip-theory unsteady aerodynamics
//! ([`crate::aero::AeroModel`]), the engines ([`crate::propulsion`]) and the 6-DOF + modal
//! equations of motion ([`crate::dynamics`]) into one right-hand side `ẋ = f(t, x, u, gust)` over
//! the flat state vector of [`StateLayout`].
//!
//! Per right-hand side, for every aerodynamic strip `k` with reference point `r_k` and the
//! precomputed mode shapes `φᵢ(r_k) = (uᵢ, θᵢ)` there:
//!
//! ```text
//! elastic displacement / rotation   d_k = Σᵢ uᵢ ηᵢ,   ϑ_k = Σᵢ θᵢ ηᵢ
//! elastic velocity / rotation rate  ḋ_k = Σᵢ uᵢ η̇ᵢ,   ϑ̇_k = Σᵢ θᵢ η̇ᵢ
//! air-relative velocity (body)      V_k = v + ω × (r_k − r_cg) + ḋ_k − Rᵀ w_gust(t, p_k)
//! ```
//!
//! with `p_k = p_cg + R (r_k − r_cg)` the strip's NED position (each strip meets the gust at its
//! own place: gust penetration). The aerodynamics returns the strip force `F_k` and moment `M_k`
//! about `r_k` (body axes); they sum to the rigid-body force and moment about the CG and project
//! on the modes: `Qᵢ = Σ_k uᵢ(r_k)·F_k + θᵢ(r_k)·M_k` (plus the engines'). Each RHS therefore costs
//! O(strips × modes) and allocates nothing (all buffers live in the model).

use crate::aero::{AeroModel, AeroWork, ElementKind, StripKinematics, StripLoads};
use crate::config::AircraftConfig;
use crate::dynamics::gust::GustField;
use crate::dynamics::modal::ModalDynamics;
use crate::dynamics::quaternion;
use crate::dynamics::rigid::{cross, dot, RigidBody, G0};
use crate::dynamics::shapes::{ElementShapes, Kernel};
use crate::dynamics::{LinearBlock, StateLayout};
use crate::error::AircraftError;
use crate::propulsion::Propulsion;
use crate::structure::{Component, ModalModel, PointMass};
use nalgebra::Matrix3;

mod attach;
mod controls;
mod state;

pub use attach::nearest_node;
use attach::{dist2, rigid_link};
pub use controls::{Controls, MAX_ENGINES, N_SURFACES};

/// Options of the assembled model.
#[derive(Debug, Clone)]
pub struct ModelOptions {
    /// Flexible modes kept (12 in the paper).
    pub n_modes: usize,
    /// Modal damping ratio; `None` uses the file's `structure.damping_ratio`.
    pub damping_ratio: Option<f64>,
    /// Include the aerodynamic forces (off: structure, gravity and thrust only).
    pub aerodynamics: bool,
    /// Gravity (m/s²).
    pub gravity_m_s2: f64,
    /// Pilot station (body axes from the file's reference point, m) for `nz_pilot`.
    pub pilot_station_m: [f64; 3],
    /// Aircraft mass (kg); `None` uses the structural model's mass. A difference is carried as a
    /// rigid ballast mass (payload/fuel) on the fuselage placed so the CG lands at `cg_m`; the
    /// mode shapes are those of the structural model. A mass within 1e-6 of the structural one
    /// with the structural CG is taken as the structural mass.
    pub mass_kg: Option<f64>,
    /// Centre of gravity (body axes, m); `None` keeps the structural model's CG.
    pub cg_m: Option<[f64; 3]>,
}

impl Default for ModelOptions {
    fn default() -> Self {
        Self {
            n_modes: 12,
            damping_ratio: None,
            aerodynamics: true,
            gravity_m_s2: G0,
            // Boeing 747 flight deck: ~6 m aft of the nose, upper deck ~3 m above the axis.
            pilot_station_m: [-6.0, -0.55, -3.0],
            mass_kg: None,
            cg_m: None,
        }
    }
}

/// Quantities of the last right-hand-side evaluation, for outputs and loads recovery.
#[derive(Debug, Clone, Default)]
pub struct LastEval {
    /// Non-gravitational body force (N): aerodynamics plus thrust.
    pub force_n: [f64; 3],
    /// Aerodynamic part of the body force (N).
    pub aero_force_n: [f64; 3],
    /// Moment about the CG (N·m).
    pub moment_nm: [f64; 3],
    /// Inertial acceleration of the CG in body axes `v̇ + ω × v` (m/s²), gravity included.
    pub accel_cg: [f64; 3],
    /// Angular acceleration `ω̇` (rad/s²).
    pub omega_dot: [f64; 3],
    /// Air density used (kg/m³).
    pub density_kg_m3: f64,
}

/// A load point of the model: where a force acts and which structural point carries it.
#[derive(Debug, Clone, Copy)]
pub struct Attachment {
    /// Component carrying it.
    pub component: Component,
    /// Point of application (m).
    pub pos_m: [f64; 3],
    /// Attachment point on the elastic axis (m).
    pub attach_m: [f64; 3],
}

/// The assembled flexible aircraft.
#[derive(Debug, Clone)]
pub struct FlexibleAircraft {
    /// The aircraft file it was built from.
    pub config: AircraftConfig,
    /// Mach number the aerodynamics was built for.
    pub mach: f64,
    /// Options used.
    pub options: ModelOptions,
    /// Free-free modal model.
    pub structure: ModalModel,
    /// Engines.
    pub propulsion: Propulsion,
    /// Rigid-body mass properties (mass, inertia about the CG).
    pub rigid: RigidBody,
    /// Modal frequencies and damping.
    pub modal: ModalDynamics,
    /// State layout.
    pub layout: StateLayout,
    /// Centre of gravity, body axes from the file's reference point (m).
    pub cg_m: [f64; 3],
    /// Point masses (lumped structure + ballast) for inertial loads, and their attachment.
    pub masses: Vec<PointMass>,
    /// Engine attachments (thrust points carried by their pylon nodes).
    pub engine_points: Vec<Attachment>,
    /// Mode shapes at the point masses: `[mass · n_modes + mode]`.
    pub mass_shapes: Vec<[f64; 6]>,
    /// Mode shapes at the engine thrust points: `[engine · n_modes + mode]`.
    pub engine_shapes: Vec<[f64; 6]>,
    /// Mode shapes at the pilot station.
    pub pilot_shapes: Vec<[f64; 6]>,
    /// The aerodynamic model (`None` with aerodynamics switched off).
    pub aero: Option<AeroModel>,
    /// Attachment of every aerodynamic element (strip, body segment, nacelle) to the structure.
    pub strip_points: Vec<Attachment>,
    /// Mode shapes at the aerodynamic elements' reference points: `[strip · n_modes + mode]`.
    pub strip_shapes: Vec<[f64; 6]>,
    /// The same shapes as blocked matrices for the elastic kinematics and modal projection.
    shapes: ElementShapes,
    /// The translations of [`Self::engine_shapes`] by engine and axis, modes contiguous:
    /// `[(engine · 3 + axis) · n_modes + mode]` (taken at construction).
    engine_u_cols: Vec<f64>,
    /// Arm `r_k − r_cg` of every element (m), axis-major like the [`AeroWork`] arrays.
    arm: Vec<f64>,
    /// Largest `|r_k − r_cg|` (m): the aircraft is clear of a gust field that is zero within it.
    radius_m: f64,
    /// Per-element kinematics and loads of the last evaluation (see [`Self::strip_load`]).
    work: AeroWork,
    /// Results of the last right-hand side.
    pub last: LastEval,
    q_gen: Vec<f64>,
}

impl FlexibleAircraft {
    /// Build the model from an aircraft file at the flight Mach number `mach` (used by the
    /// compressibility corrections of the aerodynamics).
    pub fn new(
        config: &AircraftConfig,
        mach: f64,
        options: ModelOptions,
    ) -> Result<Self, AircraftError> {
        let damping = options
            .damping_ratio
            .unwrap_or(config.structure.damping_ratio);
        let structure = ModalModel::from_config(&config.structure, options.n_modes, damping)?;
        let nm = structure.n_modes();
        let propulsion = Propulsion::from_config(&config.propulsion);
        if propulsion.n_engines() > MAX_ENGINES {
            return Err(AircraftError::range(
                "propulsion.engines",
                propulsion.n_engines(),
                format!("at most {MAX_ENGINES} engines"),
            ));
        }

        // Mass properties, with an optional ballast mass moving mass and CG.
        let mut masses = structure.lumped_masses();
        let m0 = structure.mass_kg;
        let cg0 = structure.cg_m;
        let mut inertia = Matrix3::from_fn(|a, b| structure.inertia_kgm2[a][b]);
        let mut mass = options.mass_kg.unwrap_or(m0);
        let cg = options.cg_m.unwrap_or(cg0);
        if !(mass.is_finite() && mass > 0.5 * m0 && mass < 2.0 * m0) {
            return Err(AircraftError::range(
                "mass_kg",
                mass,
                format!(
                    "{:.0} ..= {:.0} kg (0.5 .. 2 × structural mass)",
                    0.5 * m0,
                    2.0 * m0
                ),
            ));
        }
        let same_cg = (0..3).all(|i| (cg[i] - cg0[i]).abs() <= 1e-9);
        if same_cg && (mass - m0).abs() < 1e-6 * m0 {
            // Within 1e-6 of the structural mass at the structural CG: no ballast.
            mass = m0;
        }
        let dm = mass - m0;
        if dm.abs() > 1e-9 * m0 || !same_cg {
            if dm.abs() < 1e-6 * m0 {
                return Err(AircraftError::range(
                    "cg_m",
                    format!("{cg:?}"),
                    format!("the structural CG {cg0:?} unless mass_kg differs from {m0:.0} kg"),
                ));
            }
            let pb = [
                (mass * cg[0] - m0 * cg0[0]) / dm,
                (mass * cg[1] - m0 * cg0[1]) / dm,
                (mass * cg[2] - m0 * cg0[2]) / dm,
            ];
            // Parallel-axis theorem: both parts about the new CG.
            let shift = |m: f64, d: [f64; 3]| {
                let dd = dot(d, d);
                Matrix3::from_fn(|a, b| m * (if a == b { dd } else { 0.0 } - d[a] * d[b]))
            };
            let d0 = [cg0[0] - cg[0], cg0[1] - cg[1], cg0[2] - cg[2]];
            let db = [pb[0] - cg[0], pb[1] - cg[1], pb[2] - cg[2]];
            inertia += shift(m0, d0) + shift(dm, db);
            let node = nearest_node(&structure, Component::Fuselage, pb)?;
            masses.push(PointMass {
                node,
                component: Component::Fuselage,
                pos_m: pb,
                mass_kg: dm,
                inertia: [[0.0; 3]; 3],
            });
        }
        let rigid = RigidBody::new(mass, inertia)
            .ok_or_else(|| AircraftError::Model("singular inertia tensor".into()))?;

        // Mode shapes at the point masses (rigidly attached to their nodes).
        let mut mass_shapes = Vec::with_capacity(masses.len() * nm);
        for pm in &masses {
            let node_m = structure.nodes[pm.node].pos_m;
            for i in 0..nm {
                mass_shapes.push(rigid_link(structure.shape(i, pm.node), node_m, pm.pos_m));
            }
        }
        // Engines: carried by the node of the structural mass at the same place (the pylon), else
        // by the nearest wing node.
        let mut engine_points = Vec::new();
        let mut engine_shapes = Vec::new();
        for e in &propulsion.engines {
            let comp = if e.position_m[1] >= 0.0 {
                Component::WingRight
            } else {
                Component::WingLeft
            };
            let node = masses
                .iter()
                .find(|pm| {
                    pm.component == comp
                        && (0..3).all(|a| (pm.pos_m[a] - e.position_m[a]).abs() < 1.0)
                })
                .map(|pm| pm.node)
                .map_or_else(|| nearest_node(&structure, comp, e.position_m), Ok)?;
            let node_m = structure.nodes[node].pos_m;
            engine_points.push(Attachment {
                component: comp,
                pos_m: e.position_m,
                attach_m: node_m,
            });
            for i in 0..nm {
                engine_shapes.push(rigid_link(structure.shape(i, node), node_m, e.position_m));
            }
        }
        let pilot_node = nearest_node(&structure, Component::Fuselage, options.pilot_station_m)?;
        let pilot_shapes = (0..nm)
            .map(|i| {
                rigid_link(
                    structure.shape(i, pilot_node),
                    structure.nodes[pilot_node].pos_m,
                    options.pilot_station_m,
                )
            })
            .collect();

        // Aerodynamics: strips attached to their component's elastic axis (rigid link from the
        // nearest axis point); nacelles ride on their engine's pylon node.
        let aero = if options.aerodynamics {
            Some(AeroModel::new(&config.aero, mach)?)
        } else {
            None
        };
        let mut strip_points = Vec::new();
        let mut strip_shapes = Vec::new();
        if let Some(a) = &aero {
            for st in a.strips() {
                let nacelle_engine = if st.kind == ElementKind::Nacelle {
                    engine_points
                        .iter()
                        .enumerate()
                        .min_by(|x, y| {
                            dist2(x.1.pos_m, st.r_m).total_cmp(&dist2(y.1.pos_m, st.r_m))
                        })
                        .map(|(k, _)| k)
                } else {
                    None
                };
                match nacelle_engine {
                    Some(k) => {
                        let ep = engine_points[k];
                        let node = nearest_node(&structure, ep.component, ep.attach_m)?;
                        strip_points.push(Attachment {
                            component: ep.component,
                            pos_m: st.r_m,
                            attach_m: ep.attach_m,
                        });
                        for i in 0..nm {
                            strip_shapes.push(rigid_link(
                                structure.shape(i, node),
                                ep.attach_m,
                                st.r_m,
                            ));
                        }
                    }
                    None => {
                        let ap = structure.axis_point(st.component, st.r_m)?;
                        strip_points.push(Attachment {
                            component: st.component,
                            pos_m: st.r_m,
                            attach_m: ap.point_m,
                        });
                        for i in 0..nm {
                            strip_shapes.push(structure.shape_at(i, st.component, st.r_m)?);
                        }
                    }
                }
            }
        }
        let n_strips = strip_points.len();
        let shapes = ElementShapes::new(&strip_shapes, n_strips, nm);
        let work = aero
            .as_ref()
            .map_or_else(|| AeroWork::new(0, 0, 0), |a| a.work());
        let mut arm = vec![0.0; 3 * work.n4];
        for (k, pt) in strip_points.iter().enumerate() {
            let d = [
                pt.pos_m[0] - cg[0],
                pt.pos_m[1] - cg[1],
                pt.pos_m[2] - cg[2],
            ];
            AeroWork::set(work.n4, &mut arm, k, d);
        }
        let radius_m = strip_points
            .iter()
            .map(|pt| dist2(pt.pos_m, cg).sqrt())
            .fold(0.0, f64::max);

        let modal = ModalDynamics {
            omega_rad_s: structure.omega_rad_s.clone(),
            damping_ratio: structure.damping_ratio.clone(),
        };
        let n_aero = aero.as_ref().map_or(0, |a| a.n_states());
        let layout = StateLayout::new(nm, propulsion.n_engines(), n_aero);
        Ok(Self {
            config: config.clone(),
            mach,
            options,
            structure,
            propulsion,
            rigid,
            modal,
            layout,
            cg_m: cg,
            masses,
            engine_points,
            mass_shapes,
            engine_u_cols: (0..engine_shapes.len() * 3)
                .map(|j| engine_shapes[(j / (3 * nm)) * nm + j % nm][(j / nm) % 3])
                .collect(),
            engine_shapes,
            pilot_shapes,
            aero,
            strip_points,
            strip_shapes,
            shapes,
            arm,
            radius_m,
            work,
            last: LastEval::default(),
            q_gen: vec![0.0; nm],
        })
    }

    /// Number of flexible modes.
    pub fn n_modes(&self) -> usize {
        self.layout.n_modes
    }

    /// Number of engines.
    pub fn n_engines(&self) -> usize {
        self.layout.n_engines
    }

    /// Fastest time constant of the aerodynamic states at true airspeed `tas_m_s` (s), `None`
    /// without aerodynamics.
    pub fn fastest_aero_time_constant(&self, tas_m_s: f64) -> Option<f64> {
        self.aero
            .as_ref()
            .map(|a| a.fastest_time_constant_s(tas_m_s))
    }

    /// Diagonal of the aerodynamic states' Jacobian at the last [`Self::derivatives`] call into
    /// `d` (state length, zero outside the aerodynamic states), see
    /// [`crate::aero::AeroModel::decay_rates`].
    pub fn decay_rates(&self, d: &mut [f64]) {
        d.fill(0.0);
        if let Some(a) = &self.aero {
            let l = self.layout;
            a.decay_rates(&self.work, &mut d[l.aero..l.aero + l.n_aero]);
        }
    }

    /// The downwash delay lines' 2 × 2 linear blocks at the last [`Self::derivatives`] call
    /// into `blocks` (state indices), see [`crate::aero::AeroModel::delay_blocks`].
    pub fn linear_blocks(&self, blocks: &mut Vec<LinearBlock>) {
        blocks.clear();
        if let Some(a) = &self.aero {
            let o = self.layout.aero;
            blocks.extend(a.delay_blocks(&self.work).map(|(k, m)| LinearBlock {
                a: o + k,
                b: o + k + 1,
                l: nalgebra::Matrix2::new(m[0][0], m[0][1], m[1][0], m[1][1]),
            }));
        }
    }

    /// Per-element kinematics of state `x` at time `t` into the aerodynamic work arrays: rigid
    /// `v + ω × (r − r_cg)` plus elastic rate `Σ uᵢη̇ᵢ`, elastic rotation `Σ θᵢηᵢ`, angular
    /// velocity `ω + Σ θᵢη̇ᵢ`, and the gust at the element's own NED position (gust
    /// penetration), all body axes.
    #[inline(always)]
    fn element_kinematics<G: GustField + ?Sized>(&mut self, t: f64, x: &[f64], gust: &G) {
        Self::kinematics_into(
            &self.layout,
            &self.shapes,
            (&self.arm, self.radius_m),
            &mut self.work,
            t,
            x,
            gust,
        );
    }

    /// [`Self::element_kinematics`] on the parts of the model it needs.
    #[inline(always)]
    fn kinematics_into<G: GustField + ?Sized>(
        l: &StateLayout,
        shapes: &ElementShapes,
        (arm, radius_m): (&[f64], f64),
        wk: &mut AeroWork,
        t: f64,
        x: &[f64],
        gust: &G,
    ) {
        let nm = l.n_modes;
        let v = [x[l.vel], x[l.vel + 1], x[l.vel + 2]];
        let w = [x[l.rates], x[l.rates + 1], x[l.rates + 2]];
        let eta = &x[l.eta..l.eta + nm];
        let eta_d = &x[l.eta_dot..l.eta_dot + nm];
        // Elastic rotation and rates of every element: one blocked matrix–vector product (the
        // elastic translation itself is not needed by the aerodynamics).
        shapes.kinematics(eta, eta_d, &mut wk.rot, &mut wk.vel, &mut wk.omega);
        let (n, n4) = (wk.n, wk.n4);
        let (ax, ay, az) = (&arm[..n], &arm[n4..n4 + n], &arm[2 * n4..2 * n4 + n]);
        let (vel, omega) = (&mut wk.vel, &mut wk.omega);
        let (vx, rest) = vel.split_at_mut(n4);
        let (vy, vz) = rest.split_at_mut(n4);
        let (ox, rest) = omega.split_at_mut(n4);
        let (oy, oz) = rest.split_at_mut(n4);
        // All slices of length `n` (no bounds checks in the loop: it vectorises).
        let (vx, vy, vz) = (&mut vx[..n], &mut vy[..n], &mut vz[..n]);
        let (ox, oy, oz) = (&mut ox[..n], &mut oy[..n], &mut oz[..n]);
        for k in 0..n {
            let wxr = cross(w, [ax[k], ay[k], az[k]]);
            vx[k] += v[0] + wxr[0];
            vy[k] += v[1] + wxr[1];
            vz[k] += v[2] + wxr[2];
            ox[k] += w[0];
            oy[k] += w[1];
            oz[k] += w[2];
        }
        let p_cg = [x[l.pos], x[l.pos + 1], x[l.pos + 2]];
        // Still air, or every element clear of a discrete gust: the field is exactly zero.
        if gust.is_calm() || gust.is_zero_near(t, p_cg, radius_m) {
            wk.gust.fill(0.0);
        } else {
            let r = quaternion::dcm_body_to_ned(&x[l.quat..l.quat + 4]);
            let (gx, rest) = wk.gust.split_at_mut(n4);
            let (gy, gz) = rest.split_at_mut(n4);
            let (gx, gy, gz) = (&mut gx[..n], &mut gy[..n], &mut gz[..n]);
            for k in 0..n {
                let pn = quaternion::apply(&r, [ax[k], ay[k], az[k]]);
                let g_ned =
                    gust.velocity_ned(t, [p_cg[0] + pn[0], p_cg[1] + pn[1], p_cg[2] + pn[2]]);
                // Outside the gust the field is exactly zero, and so is its body-axis form.
                let g = if g_ned == [0.0; 3] {
                    [0.0; 3]
                } else {
                    quaternion::apply_transpose(&r, g_ned)
                };
                (gx[k], gy[k], gz[k]) = (g[0], g[1], g[2]);
            }
        }
    }

    /// Per-element kinematics of state `x` at time `t` (see [`Self::derivatives`]), one
    /// [`StripKinematics`] per aerodynamic element.
    pub fn strip_kinematics<G: GustField + ?Sized>(
        &mut self,
        t: f64,
        x: &[f64],
        gust: &G,
    ) -> Vec<StripKinematics> {
        self.element_kinematics(t, x, gust);
        let w = &self.work;
        (0..w.n)
            .map(|k| StripKinematics {
                v_m_s: w.get(&w.vel, k),
                gust_m_s: w.get(&w.gust, k),
                rot_rad: w.get(&w.rot, k),
                omega_rad_s: w.get(&w.omega, k),
            })
            .collect()
    }

    /// Force and moment (body axes, about its reference point) of aerodynamic element `k` in
    /// the last [`Self::derivatives`] evaluation.
    pub fn strip_load(&self, k: usize) -> StripLoads {
        StripLoads {
            force_n: self.work.get(&self.work.force, k),
            moment_nm: self.work.get(&self.work.moment, k),
        }
    }

    /// Set the aerodynamic states of `x` to their steady-flow equilibrium for the kinematics of
    /// `x` (no gust) and controls `u` (used by trim).
    pub fn aero_equilibrium(&mut self, x: &mut [f64], u: &Controls) {
        if self.aero.is_none() {
            return;
        }
        self.element_kinematics(0.0, x, &crate::dynamics::gust::NoGust);
        let l = self.layout;
        if let Some(a) = &self.aero {
            a.equilibrium_work(
                &u.surfaces_rad,
                &mut x[l.aero..l.aero + l.n_aero],
                &mut self.work,
            );
        }
    }

    /// Weight `m g` (N).
    pub fn weight_n(&self) -> f64 {
        self.rigid.mass_kg * self.options.gravity_m_s2
    }

    /// ISA density at altitude `alt_m` (m); outside the atmosphere model the nearest bound's.
    #[inline]
    pub fn density(&self, alt_m: f64) -> f64 {
        let h = alt_m.clamp(-2000.0, 20000.0);
        atmos::Atmosphere::at(h).map_or(f64::NAN, |a| a.density_kg_m3)
    }

    /// Right-hand side `ẋ = f(t, x, u, gust)` into `dx` (no allocation). The forces, moments
    /// and accelerations of this evaluation are kept in [`FlexibleAircraft::last`].
    ///
    /// On x86-64 processors with AVX-512F (else AVX2 and FMA) the same code runs compiled for 512-bit
    /// (256-bit) vectors, the lifting strips in blocks of 8 (4), selected at run time; the
    /// operations and their order are the same, so are the results, except for the fused
    /// multiply–adds of the mode-shape products (see [`ElementShapes`]), which are the same in
    /// both vector forms. State values below the smallest normal `f64` should be flushed by the
    /// caller (both integrators do, see `dynamics::integrator::flush_subnormal`): subnormal
    /// operands make every operation ~100× slower.
    pub fn derivatives<G: GustField + ?Sized>(
        &mut self,
        t: f64,
        x: &[f64],
        u: &Controls,
        gust: &G,
        dx: &mut [f64],
    ) {
        self.derivatives_path(self.shapes.kernel(), t, x, u, gust, dx);
    }

    /// [`Self::derivatives`] on one vector path, for tests that compare the paths:
    /// `Kernel::Avx512` (512-bit code, strips in blocks of 8, AVX-512F mode-shape products),
    /// `Kernel::Avx2Fma` (256-bit, blocks of 4, AVX2/FMA products) or `Kernel::Portable`
    /// (blocks of 4, portable products; the strip kernel's own AVX2 rates and load resultant
    /// still run where the processor has AVX2). Returns `false`, leaving `dx`, if the
    /// processor lacks `path`.
    #[doc(hidden)]
    pub fn derivatives_on<G: GustField + ?Sized>(
        &mut self,
        path: Kernel,
        t: f64,
        x: &[f64],
        u: &Controls,
        gust: &G,
        dx: &mut [f64],
    ) -> bool {
        if !path.is_available() {
            return false;
        }
        let chosen = self.shapes.kernel();
        self.shapes.set_kernel(path);
        self.derivatives_path(path, t, x, u, gust, dx);
        self.shapes.set_kernel(chosen);
        true
    }

    /// The right-hand side compiled for `path` (the portable code if the processor lacks it);
    /// the mode-shape products use the kernel held by `self.shapes`.
    #[inline(always)]
    fn derivatives_path<G: GustField + ?Sized>(
        &mut self,
        path: Kernel,
        t: f64,
        x: &[f64],
        u: &Controls,
        gust: &G,
        dx: &mut [f64],
    ) {
        match path {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: AVX-512F is available (the guard), the only requirement of calling a
            // function compiled with `target_feature(enable = "avx512f")`.
            Kernel::Avx512 if path.is_available() => unsafe {
                self.derivatives_avx512(t, x, u, gust, dx)
            },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: AVX2 (and FMA) are available (the guard), the only requirement of
            // calling a function compiled with `target_feature(enable = "avx2")`.
            Kernel::Avx2Fma if path.is_available() => unsafe {
                self.derivatives_avx2(t, x, u, gust, dx)
            },
            _ => self.derivatives_impl::<G, 4>(t, x, u, gust, dx),
        }
    }

    /// [`Self::derivatives`] compiled for AVX-512F.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn derivatives_avx512<G: GustField + ?Sized>(
        &mut self,
        t: f64,
        x: &[f64],
        u: &Controls,
        gust: &G,
        dx: &mut [f64],
    ) {
        self.derivatives_impl::<G, 8>(t, x, u, gust, dx);
    }

    /// [`Self::derivatives`] compiled for AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn derivatives_avx2<G: GustField + ?Sized>(
        &mut self,
        t: f64,
        x: &[f64],
        u: &Controls,
        gust: &G,
        dx: &mut [f64],
    ) {
        self.derivatives_impl::<G, 4>(t, x, u, gust, dx);
    }

    /// The right-hand side with the lifting-strip passes in blocks of `L` strips.
    #[inline(always)]
    fn derivatives_impl<G: GustField + ?Sized, const L: usize>(
        &mut self,
        t: f64,
        x: &[f64],
        u: &Controls,
        gust: &G,
        dx: &mut [f64],
    ) {
        let l = self.layout;
        let nm = l.n_modes;
        let cg = self.cg_m;
        let alt = -x[l.pos + 2];
        let rho = self.density(alt);

        let mut force = [0.0; 3];
        let mut moment = [0.0; 3];
        self.q_gen.fill(0.0);
        let mut aero_force_n = [0.0; 3];

        // Aerodynamics: kinematics per element, evaluation, sums and modal projection.
        if let Some(aero) = &self.aero {
            let (xa, dxa) = (
                &x[l.aero..l.aero + l.n_aero],
                &mut dx[l.aero..l.aero + l.n_aero],
            );
            let w = &mut self.work;
            let arm = (&self.arm[..], self.radius_m);
            Self::kinematics_into(&l, &self.shapes, arm, w, t, x, gust);
            aero.evaluate_work_blocks::<L>(rho, &u.surfaces_rad, xa, dxa, w);
            (aero_force_n, moment) = w.resultant(&self.arm);
            // Generalised forces Qᵢ = Σ_k uᵢ·F_k + θᵢ·M_k: one transposed blocked product.
            self.shapes.project(&w.force, &w.moment, &mut self.q_gen);
            force = aero_force_n;
        }

        // Engines: thrust along the thrust line at the engine point.
        let lapse = self.propulsion.density_factor(rho);
        let mut thrust_n = [[0.0; 3]; MAX_ENGINES];
        for ((e, f_k), &x_k) in self
            .propulsion
            .engines
            .iter()
            .zip(&mut thrust_n)
            .zip(&x[l.engines..l.engines + l.n_engines])
        {
            let thrust = x_k * e.thrust_max_n * lapse;
            let f = [
                thrust * e.direction[0],
                thrust * e.direction[1],
                thrust * e.direction[2],
            ];
            let arm = [
                e.position_m[0] - cg[0],
                e.position_m[1] - cg[1],
                e.position_m[2] - cg[2],
            ];
            let m = cross(arm, f);
            for a in 0..3 {
                force[a] += f[a];
                moment[a] += m[a];
            }
            *f_k = f;
        }
        // Qᵢ += Σ_k uᵢ(engine k)·F_k, engines in order, vectorised across the modes.
        let ne = l.n_engines;
        let q = &mut self.q_gen[..nm];
        let cols = self.engine_u_cols.chunks_exact(3 * nm.max(1));
        for (f, u) in thrust_n.iter().zip(cols).take(ne) {
            let (ux, rest) = u.split_at(nm);
            let (uy, uz) = rest.split_at(nm);
            for (((q, &x), &y), &z) in q.iter_mut().zip(ux).zip(uy).zip(uz) {
                *q += x * f[0] + y * f[1] + z * f[2];
            }
        }

        // Rigid body, modes, engines.
        let a = self
            .rigid
            .derivatives(&l, x, force, moment, self.options.gravity_m_s2, dx);
        self.modal.derivatives(&l, x, &self.q_gen, dx);
        self.propulsion.derivatives(
            &x[l.engines..l.engines + ne],
            &u.throttle[..ne],
            &mut dx[l.engines..l.engines + ne],
        );
        self.last = LastEval {
            force_n: force,
            aero_force_n,
            moment_nm: moment,
            accel_cg: a,
            omega_dot: [dx[l.rates], dx[l.rates + 1], dx[l.rates + 2]],
            density_kg_m3: rho,
        };
    }
}
