//! The generated model description follows the table and the FMI rules fmpy and fmutool
//! check; the archive writer is reproducible and writes only plain deflated entries.

use std::collections::{BTreeMap, BTreeSet};
use std::io::Cursor;

use fmi_glue::{Causality, Model, guid};
use fmu_build::{documentation_html, fmu_entries, model_description, write_zip};
use model_description::ModelDescription;
use pitted_gear_pair::fmu::GearFmu;

#[test]
fn the_model_description_is_the_table() {
    let md = model_description::<GearFmu>().unwrap();
    let xml = md.to_xml().unwrap();
    let back = ModelDescription::from_xml(&xml).unwrap();
    assert_eq!(back, md);
    assert_eq!(md.guid, guid::<GearFmu>());
    let table = GearFmu::variables();
    let vars = &md.model_variables.variables;
    assert_eq!(vars.len(), table.len());
    for (i, (sv, v)) in vars.iter().zip(table).enumerate() {
        assert_eq!(sv.name, v.name);
        assert_eq!(sv.value_reference as usize, i);
        if v.causality == Causality::Input {
            assert!(sv.initial.is_none(), "{}: no initial on inputs", v.name);
        }
        let has_start = sv.real.as_ref().map(|r| r.start.is_some()).unwrap_or(false)
            || sv
                .integer
                .as_ref()
                .map(|r| r.start.is_some())
                .unwrap_or(false)
            || sv
                .enumeration
                .as_ref()
                .map(|r| r.start.is_some())
                .unwrap_or(false)
            || sv
                .string
                .as_ref()
                .map(|r| r.start.is_some())
                .unwrap_or(false);
        assert_eq!(has_start, v.causality != Causality::Output, "{}", v.name);
    }
    // Outputs: exactly the outputs, none with direct feedthrough; InitialUnknowns: the
    // calculated outputs.
    let output_idx: BTreeSet<u32> = table
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i as u32 + 1)
        .collect();
    let outs = &md.model_structure.outputs.as_ref().unwrap().unknowns;
    assert_eq!(
        outs.iter().map(|u| u.index).collect::<BTreeSet<_>>(),
        output_idx
    );
    assert!(outs.iter().all(|u| u.dependencies.as_deref() == Some("")));
    let init = &md
        .model_structure
        .initial_unknowns
        .as_ref()
        .unwrap()
        .unknowns;
    assert_eq!(
        init.iter().map(|u| u.index).collect::<BTreeSet<_>>(),
        output_idx
    );
    // Every unit used is defined; the display units too.
    let units = &md.unit_definitions.as_ref().unwrap().units;
    for r in vars.iter().filter_map(|v| v.real.as_ref()) {
        if let Some(u) = &r.unit {
            let def = units.iter().find(|d| &d.name == u).expect(u);
            if let Some(d) = &r.display_unit {
                assert!(def.display_units.iter().any(|x| &x.name == d), "{d}");
            }
        }
    }
    // The capability flags the glue implements.
    let cs = md.co_simulation.as_ref().unwrap();
    assert_eq!(cs.model_identifier, "PittedGearPair");
    assert_eq!(cs.can_handle_variable_communication_step_size, Some(true));
    assert_eq!(cs.can_get_and_set_fmu_state, Some(true));
    assert_eq!(cs.can_serialize_fmu_state, Some(true));
    assert_eq!(cs.can_not_use_memory_management_functions, Some(true));
    // The contract's start values.
    let start = |name: &str| {
        vars.iter()
            .find(|v| v.name == name)
            .and_then(|v| v.real.as_ref()?.start)
            .unwrap()
    };
    assert_eq!(start("pinion.tau"), 20.0);
    assert_eq!(start("gear.tau"), -20.0 * 47.0 / 18.0);
    assert_eq!(start("pinion.w_start"), 2.0 * std::f64::consts::PI * 30.0);
    assert_eq!(start("youngs_modulus"), 2.06e11);
    assert_eq!(start("mesh.damping_ratio"), 0.07);
    // The severity is a plain Integer: libcosim and Ecos drop Enumeration variables.
    assert!(
        !xml.contains("<Enumeration"),
        "no Enumeration variable or type"
    );
    let level = vars.iter().find(|v| v.name == "pitting.level").unwrap();
    let level = level.integer.as_ref().expect("pitting.level is an Integer");
    assert_eq!(
        (level.min, level.max, level.start),
        (Some(0), Some(3), Some(0))
    );
}

/// Every InitialUnknown carries a declared dependency list; whatever a change of a known
/// alters after initialization is on it (from the defaults, and from a severe layout where the
/// pit shape parameters act); and the speeds that motor and load read do not depend on the
/// torques they return, so no master sees a loop at initialization.
#[test]
fn the_initial_dependencies_cover_what_each_known_changes() {
    let md = model_description::<GearFmu>().unwrap();
    let table = GearFmu::variables();
    let declared: BTreeMap<&str, BTreeSet<&str>> = md
        .model_structure
        .initial_unknowns
        .as_ref()
        .unwrap()
        .unknowns
        .iter()
        .map(|u| {
            let name = table[u.index as usize - 1].name;
            let deps = u
                .dependencies
                .as_deref()
                .unwrap_or_else(|| panic!("{name}: no dependencies attribute"));
            let deps = deps
                .split_whitespace()
                .map(|i| table[i.parse::<usize>().unwrap() - 1].name)
                .collect();
            (name, deps)
        })
        .collect();
    let custom = |v: &fmi_glue::Variable<GearFmu>, value: &fmi_glue::Value| match v.name {
        "pitting.custom" => vec![fmi_glue::Value::String("1.9,5,0.3,0.2,0.4".into())],
        // 0 is "zero backlash"; a given distance must lie beyond it (113.75 mm here).
        "centre_distance" => vec![fmi_glue::Value::Real(0.114)],
        // 0 is "ha* + c*"; a given dedendum must exceed c* (a deeper root here).
        "pinion.dedendum_coefficient" | "gear.dedendum_coefficient" => {
            vec![fmi_glue::Value::Real(1.3)]
        }
        _ => fmu_build::dependencies::nearby_values(value),
    };
    let severe = || {
        let mut m = GearFmu::default();
        m.pitting_level = 3;
        m
    };
    let mut unobserved = declared.clone();
    for observed in [
        fmu_build::dependencies::observed_initial_dependencies(GearFmu::default, custom).unwrap(),
        fmu_build::dependencies::observed_initial_dependencies(severe, custom).unwrap(),
    ] {
        assert_eq!(
            observed.keys().collect::<Vec<_>>(),
            declared.keys().collect::<Vec<_>>()
        );
        for (unknown, knowns) in &observed {
            let missing: Vec<_> = knowns.difference(&declared[unknown]).collect();
            assert!(
                missing.is_empty(),
                "{unknown} changes with undeclared {missing:?}"
            );
            for k in knowns {
                unobserved.get_mut(unknown).unwrap().remove(k);
            }
        }
    }
    for speed in ["pinion.w", "gear.w"] {
        assert!(
            declared[speed].iter().all(|k| !k.ends_with(".tau")),
            "{speed} would close a loop through the torques: {:?}",
            declared[speed]
        );
    }
    // Declared but not seen to act from these two points (kept: the formula has them).
    for (unknown, knowns) in unobserved.iter().filter(|(_, k)| !k.is_empty()) {
        println!("{unknown}: declared, not observed: {knowns:?}");
    }
}

#[test]
fn the_documentation_lists_every_variable_with_provenance() {
    let html = documentation_html::<GearFmu>().unwrap();
    for v in GearFmu::variables() {
        assert!(
            html.contains(&format!("<code>{}</code>", v.name)),
            "{}",
            v.name
        );
    }
    assert!(html.contains("reconstructed"));
    assert!(html.contains("N.m"));
}

/// Walks the local headers: each must be deflated, need version ≤ 2.0, carry no data
/// descriptor (flag bit 3) and the fixed 1980-01-01 timestamp; returns the entry names.
fn local_entries(zip: &[u8]) -> Vec<String> {
    let u16_at = |o: usize| u16::from_le_bytes([zip[o], zip[o + 1]]);
    let u32_at = |o: usize| u32::from_le_bytes(zip[o..o + 4].try_into().unwrap());
    let mut names = Vec::new();
    let mut o = 0;
    while u32_at(o) == 0x0403_4b50 {
        assert!(u16_at(o + 4) <= 20, "version needed");
        assert_eq!(u16_at(o + 6) & 0x0008, 0, "data descriptor flag");
        assert_eq!(u16_at(o + 8), 8, "deflate");
        assert_eq!(
            (u16_at(o + 10), u16_at(o + 12)),
            (0, (1 << 5) | 1),
            "1980-01-01 00:00"
        );
        let size = u32_at(o + 18) as usize;
        let (n, extra) = (u16_at(o + 26) as usize, u16_at(o + 28) as usize);
        names.push(String::from_utf8(zip[o + 30..o + 30 + n].to_vec()).unwrap());
        o += 30 + n + extra + size;
    }
    assert_eq!(
        u32_at(o),
        0x0201_4b50,
        "central directory follows the entries"
    );
    names
}

#[test]
fn archives_are_reproducible_sorted_and_plainly_deflated() {
    let so = (0..200_000u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 24) as u8)
        .collect();
    let entries = fmu_entries::<GearFmu>(so).unwrap();
    let a = write_zip(Cursor::new(Vec::new()), &entries)
        .unwrap()
        .into_inner();
    let b = write_zip(Cursor::new(Vec::new()), &entries)
        .unwrap()
        .into_inner();
    assert_eq!(a, b, "byte-identical");
    let names = local_entries(&a);
    assert_eq!(
        names,
        [
            "binaries/linux64/PittedGearPair.so",
            "documentation/index.html",
            "modelDescription.xml"
        ]
    );
    let mut bad = BTreeMap::new();
    bad.insert("a\\b".to_owned(), vec![1]);
    assert!(write_zip(Cursor::new(Vec::new()), &bad).is_err());
}
