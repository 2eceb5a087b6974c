//! Bad `[structure]` input gets an error naming the file and the field.

use aircraft::config::DEFAULT_AIRCRAFT_TOML;
use aircraft::structure::config::StructureConfig;
use aircraft::structure::ModalModel;
use aircraft::AircraftConfig;

/// The `[structure.wing]` table's line starting with `key` replaced by `new` (or removed).
fn edit_wing(key: &str, new: Option<&str>) -> String {
    let mut out = Vec::new();
    let mut in_wing = false;
    let mut done = false;
    for line in DEFAULT_AIRCRAFT_TOML.lines() {
        if line.starts_with('[') {
            in_wing = line.trim() == "[structure.wing]";
        }
        if in_wing && !done && line.starts_with(key) {
            done = true;
            if let Some(n) = new {
                out.push(n.to_string());
            }
            continue;
        }
        out.push(line.to_string());
    }
    assert!(done, "{key} not found in [structure.wing]");
    out.join("\n")
}

fn structure_of(text: &str) -> Result<StructureConfig, String> {
    let v: toml::Table = toml::from_str(text).map_err(|e| e.to_string())?;
    let s: StructureConfig = v["structure"]
        .clone()
        .try_into()
        .map_err(|e: toml::de::Error| e.to_string())?;
    s.validate().map_err(|e| e.to_string())?;
    Ok(s)
}

fn n_values(key: &str) -> usize {
    DEFAULT_AIRCRAFT_TOML
        .lines()
        .skip_while(|l| l.trim() != "[structure.wing]")
        .find(|l| l.starts_with(key))
        .unwrap()
        .matches(',')
        .count()
        + 1
}

#[test]
fn the_shipped_structure_is_valid() {
    let s = structure_of(DEFAULT_AIRCRAFT_TOML).unwrap();
    assert_eq!(
        s.fuselage.n_nodes()
            + 2 * s.wing.n_nodes()
            + 2 * s.htp.n_nodes()
            + s.fin.n_nodes()
            + 2 * s.pylons.len(),
        40
    );
    assert!((s.damping_ratio - 0.03).abs() < 1e-15);
}

#[test]
fn missing_field_is_named_with_the_file() {
    let text = edit_wing("gj_nm2", None);
    let e = AircraftConfig::from_toml_str(&text, "my_aircraft.toml").unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("my_aircraft.toml"), "{msg}");
    assert!(msg.contains("gj_nm2"), "{msg}");
    assert!(!msg.contains('\n'), "one line: {msg}");
}

#[test]
fn non_positive_stiffness_is_named_with_index_and_range() {
    let n = n_values("gj_nm2");
    let mut vals = vec!["1.0e9"; n];
    vals[3] = "-2.0e9";
    let line = format!("gj_nm2 = [{}]", vals.join(", "));
    let text = edit_wing("gj_nm2", Some(&line));
    let e = AircraftConfig::from_toml_str(&text, "bad.toml").unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("bad.toml"), "{msg}");
    assert!(msg.contains("structure.wing.gj_nm2[3]"), "{msg}");
    assert!(msg.contains("> 0"), "{msg}");

    let mut vals = vec!["1.0e10"; n];
    vals[0] = "0.0";
    let line = format!("ei_flap_nm2 = [{}]", vals.join(", "));
    let err = structure_of(&edit_wing("ei_flap_nm2", Some(&line))).unwrap_err();
    assert!(err.contains("structure.wing.ei_flap_nm2[0]"), "{err}");
}

#[test]
fn non_positive_mass_is_named() {
    let n = n_values("mass_kg_m");
    let mut vals = vec!["500.0"; n];
    vals[n - 1] = "0.0";
    let line = format!("mass_kg_m = [{}]", vals.join(", "));
    let err = structure_of(&edit_wing("mass_kg_m", Some(&line))).unwrap_err();
    assert!(err.contains("structure.wing.mass_kg_m["), "{err}");

    let text = DEFAULT_AIRCRAFT_TOML.replacen("mass_kg = 5500.0", "mass_kg = -5500.0", 1);
    assert_ne!(text, DEFAULT_AIRCRAFT_TOML);
    let err = structure_of(&text).unwrap_err();
    assert!(
        err.contains("structure.masses[") && err.contains("mass_kg"),
        "{err}"
    );
}

#[test]
fn wrong_table_length_and_bad_geometry_are_named() {
    let err = structure_of(&edit_wing("ea_n", Some("ea_n = [1.0e10, 2.0e10]"))).unwrap_err();
    assert!(
        err.contains("structure.wing.ea_n") && err.contains("one value per node"),
        "{err}"
    );

    let err =
        structure_of(&edit_wing("flap_axis", Some("flap_axis = [0.0, 0.0, 0.0]"))).unwrap_err();
    assert!(err.contains("structure.wing.flap_axis"), "{err}");

    let text = DEFAULT_AIRCRAFT_TOML.replacen("damping_ratio = 0.03", "damping_ratio = 1.5", 1);
    let err = structure_of(&text).unwrap_err();
    assert!(err.contains("structure.damping_ratio"), "{err}");
}

#[test]
fn unknown_field_is_rejected() {
    let text = DEFAULT_AIRCRAFT_TOML.replacen(
        "[structure.wing]\n",
        "[structure.wing]\ngj_nm2_typo = [1.0]\n",
        1,
    );
    let err = structure_of(&text).unwrap_err();
    assert!(
        err.contains("gj_nm2_typo") || err.contains("unknown field"),
        "{err}"
    );
}

#[test]
fn too_many_modes_and_bad_damping_are_errors() {
    let s = structure_of(DEFAULT_AIRCRAFT_TOML).unwrap();
    let e = ModalModel::from_config(&s, 500, 0.03).unwrap_err();
    assert!(e.to_string().contains("n_modes"), "{e}");
    let e = ModalModel::from_config(&s, 12, -0.1).unwrap_err();
    assert!(e.to_string().contains("damping_ratio"), "{e}");
}

#[test]
fn non_positive_pylon_stiffness_and_pylon_mass_without_pylons_are_named() {
    // The first pylon's lateral stiffness set to zero.
    let text = DEFAULT_AIRCRAFT_TOML;
    let i = text.find("[[structure.pylons]]").unwrap();
    let j = i + text[i..].find("ei_chord_nm2 = ").unwrap();
    let k = j + text[j..].find('\n').unwrap();
    let bad = format!("{}ei_chord_nm2 = 0.0{}", &text[..j], &text[k..]);
    let err = structure_of(&bad).unwrap_err();
    assert!(
        err.contains("structure.pylons[0].ei_chord_nm2") && err.contains("> 0"),
        "{err}"
    );
    // An engine on a pylon in a file without pylons.
    let mut s = structure_of(DEFAULT_AIRCRAFT_TOML).unwrap();
    s.pylons.clear();
    let err = s.validate().unwrap_err().to_string();
    assert!(
        err.contains("structure.masses[") && err.contains("component"),
        "{err}"
    );
}

#[test]
fn a_pylon_off_its_wing_station_or_along_its_flap_axis_is_named() {
    let s = structure_of(DEFAULT_AIRCRAFT_TOML).unwrap();
    // engine moved 1 m outboard: no wing node at its station
    let mut off = s.clone();
    off.pylons[1].engine_node_m[1] += 1.0;
    let err = ModalModel::from_config(&off, 12, 0.03)
        .unwrap_err()
        .to_string();
    assert!(err.contains("structure.pylons[1].engine_node_m"), "{err}");
    // flap reference along the pylon (wing node → engine node)
    let mut along = s.clone();
    let af = ModalModel::from_config(&s, 12, 0.03)
        .unwrap()
        .airframe()
        .fe
        .clone();
    let root = af
        .nodes
        .iter()
        .filter(|n| {
            (n[1] - s.pylons[0].engine_node_m[1]).abs() < 1e-9
                && n[0] != s.pylons[0].engine_node_m[0]
        })
        .copied()
        .next()
        .unwrap();
    along.pylons[0].flap_axis = [0, 1, 2].map(|k| s.pylons[0].engine_node_m[k] - root[k]);
    let err = ModalModel::from_config(&along, 12, 0.03)
        .unwrap_err()
        .to_string();
    assert!(err.contains("structure.pylons[0].flap_axis"), "{err}");
}

#[test]
fn engines_hang_on_pylon_elements_from_the_wing_node_at_their_station() {
    let s = structure_of(DEFAULT_AIRCRAFT_TOML).unwrap();
    let m = ModalModel::from_config(&s, 12, 0.03).unwrap();
    let af = m.airframe();
    let pylons: Vec<usize> = (0..af.fe.elements.len())
        .filter(|&e| {
            matches!(
                af.element_component[e],
                aircraft::structure::Component::PylonRight
                    | aircraft::structure::Component::PylonLeft
            )
        })
        .collect();
    assert_eq!(pylons.len(), 2 * s.pylons.len());
    for &e in &pylons {
        let el = af.fe.elements[e];
        let (root, engine) = (af.fe.nodes[el.i], af.fe.nodes[el.j]);
        // Root on the wing beam at the engine's span station; engine node at the file's place.
        assert!((root[1] - engine[1]).abs() < 1e-9, "{root:?} {engine:?}");
        let right = [engine[0], engine[1].abs(), engine[2]];
        let given = s
            .pylons
            .iter()
            .any(|p| (0..3).all(|k| (p.engine_node_m[k] - right[k]).abs() < 1e-12));
        assert!(given, "engine node {engine:?}");
        // The engine masses ride on the engine node, and nothing else does.
        let on: Vec<&str> = af
            .fe
            .masses
            .iter()
            .zip(&af.mass_names)
            .filter(|(pm, _)| pm.node == el.j)
            .map(|(_, n)| n.as_str())
            .collect();
        assert!(
            on.len() == 1 && on[0].contains("engine"),
            "masses on the engine node: {on:?}"
        );
    }
}
