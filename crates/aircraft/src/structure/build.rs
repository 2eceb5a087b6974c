//! Build the airframe beam model (nodes, elements, lumped masses) from `[structure]`.
//!
//! Node order: fuselage (nose → tail), right wing, left wing, right HTP, left HTP, fin (each
//! root → tip), then the engine node of each pylon (right, left). The left halves are the mirror
//! images (`y → −y`) of the right halves given in the file. Each wing/HTP half and the fin hangs
//! on the fuselage node nearest to its first node by an attachment element with the first
//! station's section; each pylon is one element from the wing node in its engine's streamwise
//! section (nearest in the y–z plane) to its engine node. Engine nodes belong to the wing
//! component of their side, pylon elements to [`Component::PylonRight`]/[`Component::PylonLeft`].

use super::config::{BeamConfig, MassComponent, PylonConfig, StructureConfig};
use super::fe::{element_frame, BeamElement, FeModel, NodeMass, Section};
use super::Component;
use crate::error::AircraftError;

/// The assembled airframe: the FE model plus which component every node and element belongs to.
#[derive(Debug, Clone)]
pub struct Airframe {
    /// Nodes, elements and lumped masses.
    pub fe: FeModel,
    /// Component of each node.
    pub node_component: Vec<Component>,
    /// Component of each element (an attachment element belongs to the attached beam).
    pub element_component: Vec<Component>,
    /// Name of each lumped mass (mirrored pairs get " (left)"/" (right)").
    pub mass_names: Vec<String>,
}

fn section(b: &BeamConfig, a: usize, c: usize) -> Section {
    let mean = |v: &Vec<f64>| 0.5 * (v[a] + v[c]);
    Section {
        ea_n: mean(&b.ea_n),
        gj_nm2: mean(&b.gj_nm2),
        ei_flap_nm2: mean(&b.ei_flap_nm2),
        ei_chord_nm2: mean(&b.ei_chord_nm2),
        mass_kg_m: mean(&b.mass_kg_m),
        ip_kgm2_m: mean(&b.ip_kgm2_m),
    }
}

fn pylon_section(p: &PylonConfig) -> Section {
    Section {
        ea_n: p.ea_n,
        gj_nm2: p.gj_nm2,
        ei_flap_nm2: p.ei_flap_nm2,
        ei_chord_nm2: p.ei_chord_nm2,
        mass_kg_m: p.mass_kg_m,
        ip_kgm2_m: p.ip_kgm2_m,
    }
}

/// Distance squared in the y–z plane (the streamwise section of a lifting surface).
/// How far (m, spanwise) a pylon's wing node may lie from its engine's station.
const PYLON_STATION_TOL_M: f64 = 0.01;

fn dist2_yz(a: [f64; 3], b: [f64; 3]) -> f64 {
    (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
}

fn mirror(p: [f64; 3]) -> [f64; 3] {
    [p[0], -p[1], p[2]]
}

fn dist2(a: [f64; 3], b: [f64; 3]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)
}

impl Airframe {
    /// Build from a validated `[structure]` section.
    pub fn from_config(cfg: &StructureConfig) -> Result<Self, AircraftError> {
        let mut fe = FeModel::default();
        let mut node_component = Vec::new();
        let mut element_component = Vec::new();

        // Fuselage.
        let f = &cfg.fuselage;
        for &p in &f.nodes_m {
            fe.nodes.push(p);
            node_component.push(Component::Fuselage);
        }
        for k in 0..f.n_nodes() - 1 {
            fe.elements.push(BeamElement {
                i: k,
                j: k + 1,
                section: section(f, k, k + 1),
                flap_axis: f.flap_axis,
            });
            element_component.push(Component::Fuselage);
        }
        let n_fus = f.n_nodes();
        let nearest_fuselage = |p: [f64; 3], nodes: &[[f64; 3]]| -> usize {
            (0..n_fus)
                .min_by(|&a, &b| dist2(nodes[a], p).total_cmp(&dist2(nodes[b], p)))
                .unwrap_or(0)
        };

        let mut attach = |b: &BeamConfig, comp: Component, left: bool, fe: &mut FeModel| {
            let place = |p: [f64; 3]| if left { mirror(p) } else { p };
            let flap = if left {
                mirror(b.flap_axis)
            } else {
                b.flap_axis
            };
            let root = nearest_fuselage(place(b.nodes_m[0]), &fe.nodes);
            let first = fe.nodes.len();
            for &p in &b.nodes_m {
                fe.nodes.push(place(p));
                node_component.push(comp);
            }
            fe.elements.push(BeamElement {
                i: root,
                j: first,
                section: section(b, 0, 0),
                flap_axis: flap,
            });
            element_component.push(comp);
            for k in 0..b.n_nodes() - 1 {
                fe.elements.push(BeamElement {
                    i: first + k,
                    j: first + k + 1,
                    section: section(b, k, k + 1),
                    flap_axis: flap,
                });
                element_component.push(comp);
            }
        };
        attach(&cfg.wing, Component::WingRight, false, &mut fe);
        attach(&cfg.wing, Component::WingLeft, true, &mut fe);
        attach(&cfg.htp, Component::HtpRight, false, &mut fe);
        attach(&cfg.htp, Component::HtpLeft, true, &mut fe);
        attach(&cfg.fin, Component::Fin, false, &mut fe);

        // Pylons: wing node in the engine's streamwise section → engine node.
        let n_beam_nodes = fe.nodes.len();
        for (ip, p) in cfg.pylons.iter().enumerate() {
            for (wing, pylon, place) in [
                (Component::WingRight, Component::PylonRight, p.engine_node_m),
                (
                    Component::WingLeft,
                    Component::PylonLeft,
                    mirror(p.engine_node_m),
                ),
            ] {
                let root = (0..n_beam_nodes)
                    .filter(|&n| node_component[n] == wing)
                    .min_by(|&a, &b| {
                        dist2_yz(fe.nodes[a], place).total_cmp(&dist2_yz(fe.nodes[b], place))
                    })
                    .ok_or_else(|| {
                        AircraftError::Structure(format!("pylon `{}`: no wing node", p.name))
                    })?;
                let field = |f: &str| format!("structure.pylons[{ip}].{f}");
                // the pylon hangs from a wing node at the engine's own spanwise station
                let (y_root, y_engine) = (fe.nodes[root][1], place[1]);
                if (y_root - y_engine).abs() > PYLON_STATION_TOL_M {
                    return Err(AircraftError::range(
                        field("engine_node_m"),
                        format!("y = {:.3} m", y_engine.abs()),
                        format!(
                            "the y of a wing node within {PYLON_STATION_TOL_M} m (nearest: {:.3} m)",
                            y_root.abs()
                        ),
                    ));
                }
                let flap = if wing == Component::WingLeft {
                    mirror(p.flap_axis)
                } else {
                    p.flap_axis
                };
                let offset: f64 = (0..3).map(|k| (place[k] - fe.nodes[root][k]).powi(2)).sum();
                if offset.is_nan() || offset <= 0.0 {
                    return Err(AircraftError::range(
                        field("engine_node_m"),
                        "the wing node itself",
                        "a point off the wing (a pylon of non-zero length)",
                    ));
                }
                if element_frame(fe.nodes[root], place, flap).is_err() {
                    return Err(AircraftError::range(
                        field("flap_axis"),
                        format!("{:?}", p.flap_axis),
                        "a direction not along the pylon",
                    ));
                }
                fe.nodes.push(place);
                node_component.push(wing);
                fe.elements.push(BeamElement {
                    i: root,
                    j: fe.nodes.len() - 1,
                    section: pylon_section(p),
                    flap_axis: flap,
                });
                element_component.push(pylon);
            }
        }
        let engine_node = |n: usize| n >= n_beam_nodes;

        // Lumped masses.
        let mut mass_names = Vec::new();
        for m in &cfg.masses {
            let mut place = vec![(m.position_m, String::new())];
            if m.mirror {
                place = vec![
                    (m.position_m, " (right)".to_string()),
                    (mirror(m.position_m), " (left)".to_string()),
                ];
            }
            for (p, suffix) in place {
                let on_pylon = m.component == MassComponent::Pylon;
                let comp = match m.component {
                    MassComponent::Fuselage => Component::Fuselage,
                    MassComponent::Fin => Component::Fin,
                    MassComponent::Wing | MassComponent::Pylon if p[1] < 0.0 => Component::WingLeft,
                    MassComponent::Wing | MassComponent::Pylon => Component::WingRight,
                    MassComponent::Htp if p[1] < 0.0 => Component::HtpLeft,
                    MassComponent::Htp => Component::HtpRight,
                };
                // Fuselage and pylons: nearest node. Lifting surfaces: the beam node nearest in
                // the y–z plane, i.e. at the mass's streamwise section (a mass ahead of the
                // swept elastic axis hangs on the node at its own span station).
                let d2 = |n: usize| {
                    let q = fe.nodes[n];
                    if comp == Component::Fuselage || on_pylon {
                        dist2(q, p)
                    } else {
                        dist2_yz(q, p)
                    }
                };
                let node = (0..fe.nodes.len())
                    .filter(|&n| node_component[n] == comp && engine_node(n) == on_pylon)
                    .min_by(|&a, &b| d2(a).total_cmp(&d2(b)))
                    .ok_or_else(|| {
                        AircraftError::Structure(format!("mass `{}`: no node to attach to", m.name))
                    })?;
                let i = m.inertia_kgm2;
                fe.masses.push(NodeMass {
                    node,
                    pos_m: p,
                    mass_kg: m.mass_kg,
                    inertia_kgm2: [[i[0], 0.0, 0.0], [0.0, i[1], 0.0], [0.0, 0.0, i[2]]],
                });
                mass_names.push(format!("{}{suffix}", m.name));
            }
        }
        Ok(Self {
            fe,
            node_component,
            element_component,
            mass_names,
        })
    }

    /// Index of the mirror image of every node (`y → −y`), or `None` if some node has no mirror
    /// partner (an asymmetric structure).
    pub fn mirror_map(&self) -> Option<Vec<usize>> {
        let nodes = &self.fe.nodes;
        let scale = nodes
            .iter()
            .flat_map(|p| p.iter())
            .fold(1.0f64, |a, &c| a.max(c.abs()));
        let tol = 1e-9 * scale;
        nodes
            .iter()
            .map(|&p| {
                let q = mirror(p);
                (0..nodes.len()).find(|&n| dist2(nodes[n], q).sqrt() <= tol)
            })
            .collect()
    }
}
