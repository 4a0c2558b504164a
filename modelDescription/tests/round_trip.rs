//! Reading a hand-written FMI 2.0 description with features ours does not use, and writing
//! then re-reading documents without loss.

use model_description::*;

const FIXTURE: &str = include_str!("fixtures/features.xml");

#[test]
fn reads_a_description_with_features_we_do_not_use() {
    let md = ModelDescription::from_xml(FIXTURE).unwrap();
    assert_eq!(md.model_name, "Test.TwoMasses");
    assert_eq!(md.number_of_event_indicators, Some(1));
    let me = md.model_exchange.as_ref().unwrap();
    assert_eq!(me.completed_integrator_step_not_needed, Some(true));
    let files: Vec<_> = me
        .source_files
        .as_ref()
        .unwrap()
        .files
        .iter()
        .map(|f| f.name.as_str())
        .collect();
    assert_eq!(files, ["all.c", "extra/util.c"]);
    let cs = md.co_simulation.as_ref().unwrap();
    assert_eq!(cs.max_output_derivative_order, Some(1));
    assert_eq!(cs.can_handle_variable_communication_step_size, Some(false));
    let units = &md.unit_definitions.as_ref().unwrap().units;
    assert_eq!(units.len(), 3);
    assert_eq!(units[0].display_units[0].factor, Some(9.549296585513721));
    assert_eq!(units[1].base_unit.as_ref().unwrap().offset, Some(273.15));
    assert_eq!(units[1].base_unit.as_ref().unwrap().k, Some(1));
    assert!(units[2].base_unit.is_none());
    let types = &md.type_definitions.as_ref().unwrap().simple_types;
    assert_eq!(types[0].real.as_ref().unwrap().nominal, Some(100.0));
    let items = &types[1].enumeration.as_ref().unwrap().items;
    assert_eq!(items.iter().map(|i| i.value).collect::<Vec<_>>(), [1, 2, 3]);
    assert_eq!(types[2].integer.as_ref().unwrap().max, Some(100));
    assert_eq!(
        md.default_experiment.as_ref().unwrap().tolerance,
        Some(1e-6)
    );
    let v = &md.model_variables.variables;
    assert_eq!(v.len(), 9);
    assert_eq!(v[0].causality.as_deref(), Some("independent"));
    assert_eq!(v[1].real.as_ref().unwrap().start, Some(-150.0));
    assert_eq!(v[2].real.as_ref().unwrap().derivative, Some(2));
    assert_eq!(v[3].value_reference, v[1].value_reference, "alias");
    assert_eq!(v[4].type_name(), Some("Enumeration"));
    assert_eq!(v[5].boolean.as_ref().unwrap().start, Some(false));
    assert_eq!(
        v[6].string.as_ref().unwrap().start.as_deref(),
        Some("a <b> & \"c\"")
    );
    assert_eq!(v[7].can_handle_multiple_set_per_time_instant, Some(false));
    assert_eq!(v[8].real.as_ref().unwrap().max, Some(f64::INFINITY));
    let outs = &md.model_structure.outputs.as_ref().unwrap().unknowns;
    assert_eq!(outs[0].dependencies.as_deref(), Some(""));
    assert_eq!(
        outs[1].dependencies_kind.as_deref(),
        Some("dependent fixed")
    );
    assert_eq!(
        md.model_structure.derivatives.as_ref().unwrap().unknowns[0].dependencies,
        None
    );
    assert_eq!(md.variable_at(2).unwrap().name, "w1");
    assert!(md.variable_at(0).is_none());
}

#[test]
fn writing_and_reading_back_loses_nothing() {
    let md = ModelDescription::from_xml(FIXTURE).unwrap();
    let xml = md.to_xml().unwrap();
    assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription "));
    assert!(
        xml.contains("max=\"INF\"") && xml.contains("tolerance=\"1e-6\""),
        "{xml}"
    );
    let again = ModelDescription::from_xml(&xml).unwrap();
    assert_eq!(again, md);
    // Writing is deterministic.
    assert_eq!(again.to_xml().unwrap(), xml);
}

#[test]
fn a_built_description_round_trips_and_keeps_empty_dependencies() {
    let md = ModelDescription {
        fmi_version: "2.0".into(),
        model_name: "M".into(),
        guid: "{0}".into(),
        description: Some("d & <e>".into()),
        author: None,
        version: Some("0.1.0".into()),
        copyright: None,
        license: None,
        generation_tool: Some("fmu-build".into()),
        generation_date_and_time: None,
        variable_naming_convention: Some("structured".into()),
        number_of_event_indicators: None,
        model_exchange: None,
        co_simulation: Some(CoSimulation {
            model_identifier: "M".into(),
            can_handle_variable_communication_step_size: Some(true),
            ..Default::default()
        }),
        unit_definitions: None,
        type_definitions: None,
        log_categories: Some(LogCategories {
            categories: vec![Category {
                name: "logEvents".into(),
                description: None,
            }],
        }),
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(1.0),
            tolerance: None,
            step_size: Some(1.0 / 51200.0),
        }),
        model_variables: ModelVariables {
            variables: vec![
                ScalarVariable {
                    name: "gear.tau".into(),
                    value_reference: 0,
                    causality: Some("input".into()),
                    real: Some(Real {
                        start: Some(-20.0 * 47.0 / 18.0),
                        unit: Some("N.m".into()),
                        ..Default::default()
                    }),
                    ..Default::default()
                },
                ScalarVariable {
                    name: "y".into(),
                    value_reference: 1,
                    causality: Some("output".into()),
                    real: Some(Real::default()),
                    ..Default::default()
                },
            ],
        },
        model_structure: ModelStructure {
            outputs: Some(Unknowns {
                unknowns: vec![Unknown {
                    index: 2,
                    dependencies: Some(String::new()),
                    dependencies_kind: None,
                }],
            }),
            derivatives: None,
            initial_unknowns: Some(Unknowns {
                unknowns: vec![Unknown {
                    index: 2,
                    dependencies: None,
                    dependencies_kind: None,
                }],
            }),
        },
    };
    let xml = md.to_xml().unwrap();
    assert!(xml.contains("dependencies=\"\""), "{xml}");
    assert!(xml.contains("d &amp; &lt;e&gt;"), "{xml}");
    let back = ModelDescription::from_xml(&xml).unwrap();
    assert_eq!(back, md);
    assert_eq!(
        back.model_variables.variables[0]
            .real
            .as_ref()
            .unwrap()
            .start
            .unwrap()
            .to_bits(),
        (-20.0f64 * 47.0 / 18.0).to_bits(),
        "floats are written with round-trip precision"
    );
}

#[test]
fn rejects_other_fmi_versions_and_non_descriptions() {
    let fmi3 = FIXTURE.replace("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\"");
    assert!(
        matches!(ModelDescription::from_xml(&fmi3), Err(ModelDescriptionError::NotFmi2(v)) if v == "3.0")
    );
    assert!(ModelDescription::from_xml("<html/>").is_err());
    assert!(ModelDescription::from_xml("not xml at all <").is_err());
}
