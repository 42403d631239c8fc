//! Bad input gives a typed error naming the item (and its index, which the model-file layer
//! maps to a line). The sketches are written in the model file's TOML shape.

use sketch::{Sketch, SketchError, SolveError, SolveOptions};

fn parse(toml_text: &str) -> Sketch {
    toml::from_str(toml_text).expect("valid TOML for the spec shape")
}

fn err(toml_text: &str) -> SketchError {
    match sketch::solve(&parse(toml_text), &SolveOptions::default()) {
        Err(SolveError::Input(e)) => {
            assert_eq!(
                sketch::validate(&parse(toml_text)).unwrap_err().to_string(),
                e.to_string(),
                "validate agrees with solve"
            );
            e
        }
        r => panic!("expected an input error, got {r:?}"),
    }
}

const BASE: &str = r#"
[[entities]]
id = "l1"
kind = "line"
start = [0.0, 0.0]
end = [10.0, 0.0]

[[entities]]
id = "c1"
kind = "circle"
center = [5.0, 5.0]
radius = 2.0
"#;

#[test]
fn toml_maps_onto_the_spec_and_solves() {
    let sk = parse(&format!(
        "{BASE}\n[[constraints]]\nid = \"h\"\ntype = \"horizontal\"\nline = \"l1\"\n\n[[constraints]]\nid = \"r\"\ntype = \"radius\"\nentity = \"c1\"\nvalue = 3.0\n\n[[constraints]]\nid = \"m\"\ntype = \"radius\"\nentity = \"c1\"\ndriving = false\n"
    ));
    assert_eq!(sk.entities.len(), 2);
    assert!(!sk.constraints[2].driving);
    let sol = sketch::solve(&sk, &SolveOptions::default()).unwrap();
    assert_eq!(sol.measurements[0].constraint, "m");
    assert!((sol.measurements[0].value - 3.0).abs() < 1e-12);
}

#[test]
fn unknown_entity_id() {
    let e = err(&format!(
        "{BASE}\n[[constraints]]\nid = \"h\"\ntype = \"horizontal\"\nline = \"l9\"\n"
    ));
    assert_eq!(
        e,
        SketchError::UnknownEntity {
            constraint: "h".into(),
            index: 0,
            reference: "l9".into()
        }
    );
    assert!(e.to_string().contains("unknown entity `l9`"));
}

#[test]
fn constraint_on_the_wrong_entity_kinds() {
    let e = err(&format!(
        "{BASE}\n[[constraints]]\nid = \"r\"\ntype = \"radius\"\nentity = \"l1\"\nvalue = 2.0\n"
    ));
    match e {
        SketchError::WrongEntityKinds {
            constraint,
            index,
            kind,
            found,
            ..
        } => {
            assert_eq!((constraint.as_str(), index, kind), ("r", 0, "radius"));
            assert_eq!(found, "line `l1`");
        }
        e => panic!("{e:?}"),
    }
    let e = err(&format!(
        "{BASE}\n[[constraints]]\nid = \"t\"\ntype = \"tangent\"\na = \"l1\"\nb = \"l1\"\n"
    ));
    assert!(
        matches!(e, SketchError::WrongEntityKinds { ref constraint, kind: "tangent", .. } if constraint == "t"),
        "{e:?}"
    );
    let e = err(&format!(
        "{BASE}\n[[constraints]]\nid = \"k\"\ntype = \"coincident\"\na = \"l1.center\"\nb = \"c1.center\"\n"
    ));
    assert!(
        matches!(e, SketchError::BadReference { ref reference, .. } if reference == "l1.center"),
        "{e:?}"
    );
}

#[test]
fn nan_and_negative_radius() {
    let neg = BASE.replace("radius = 2.0", "radius = -2.0");
    let e = err(&neg);
    assert_eq!(
        e,
        SketchError::InvalidEntity {
            entity: "c1".into(),
            index: 1,
            field: "radius",
            value: -2.0,
            reason: "must be positive"
        }
    );
    let nan = BASE.replace("radius = 2.0", "radius = nan");
    match err(&nan) {
        SketchError::InvalidEntity {
            entity,
            field: "radius",
            value,
            ..
        } => {
            assert_eq!(entity, "c1");
            assert!(value.is_nan());
        }
        e => panic!("{e:?}"),
    }
    let e = err(&format!(
        "{BASE}\n[[constraints]]\nid = \"r\"\ntype = \"radius\"\nentity = \"c1\"\nvalue = -1.0\n"
    ));
    assert!(
        matches!(e, SketchError::InvalidValue { ref constraint, value, .. } if constraint == "r" && value == -1.0),
        "{e:?}"
    );
    let e = err(&format!(
        "{BASE}\n[[constraints]]\nid = \"d\"\ntype = \"length\"\nentity = \"l1\"\nvalue = nan\n"
    ));
    assert!(
        matches!(e, SketchError::InvalidValue { ref constraint, .. } if constraint == "d"),
        "{e:?}"
    );
}

#[test]
fn missing_value_duplicate_id_and_degenerate_entities() {
    let e = err(&format!(
        "{BASE}\n[[constraints]]\nid = \"d\"\ntype = \"length\"\nentity = \"l1\"\n"
    ));
    assert_eq!(
        e,
        SketchError::MissingValue {
            constraint: "d".into(),
            index: 0
        }
    );
    let e = err(&format!(
        "{BASE}\n[[constraints]]\nid = \"l1\"\ntype = \"horizontal\"\nline = \"l1\"\n"
    ));
    assert_eq!(
        e,
        SketchError::DuplicateId {
            id: "l1".into(),
            index: 0
        }
    );
    let e = err(&BASE.replace("end = [10.0, 0.0]", "end = [0.0, 0.0]"));
    assert!(
        matches!(e, SketchError::InvalidEntity { ref entity, field: "end", .. } if entity == "l1"),
        "{e:?}"
    );
    let spline =
        "[[entities]]\nid = \"s\"\nkind = \"bspline\"\npoints = [[0.0, 0.0], [1.0, 1.0]]\n";
    assert!(
        matches!(err(spline), SketchError::InvalidEntity { ref entity, field: "points", .. } if entity == "s")
    );
}

#[test]
fn unknown_kind_is_a_parse_error_naming_it() {
    let bad = BASE.replace("kind = \"circle\"", "kind = \"hyperbola\"");
    let e = toml::from_str::<Sketch>(&bad).unwrap_err();
    assert!(e.to_string().contains("hyperbola"), "{e}");
}
