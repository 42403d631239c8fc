//! STEP writer behaviour without a reader: deterministic bytes, refusal of invalid solids
//! (no file), unwritable paths, escaping of names, several parts, colours, structure text.

mod common;

use export::{Colour, ExportError, ExportOptions, Part};
use kernel::fixtures::catalogue;

fn write_twice(parts: &[Part]) -> (Vec<u8>, Vec<u8>) {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let (pa, pb) = (a.path().join("p.step"), b.path().join("p.step"));
    export::write_step(parts, &pa, &ExportOptions::default()).unwrap();
    export::write_step(parts, &pb, &ExportOptions::default()).unwrap();
    (std::fs::read(pa).unwrap(), std::fs::read(pb).unwrap())
}

#[test]
fn output_is_byte_identical_across_runs() {
    for fx in catalogue().unwrap() {
        // Rebuild the catalogue for the second write: equal inputs, separately constructed.
        let again = catalogue()
            .unwrap()
            .into_iter()
            .find(|f| f.name == fx.name)
            .unwrap();
        let (a, _) = write_twice(&[Part::new(fx.name, &fx.body)]);
        let (b, _) = write_twice(&[Part::new(fx.name, &again.body)]);
        assert_eq!(a, b, "{}", fx.name);
        let text = String::from_utf8(a).unwrap();
        assert!(
            text.starts_with("ISO-10303-21;\nHEADER;\n")
                && text.ends_with("ENDSEC;\nEND-ISO-10303-21;\n")
        );
        assert!(
            text.contains("'2000-01-01T00:00:00'"),
            "fixed date by default"
        );
    }
}

#[test]
fn units_context_is_alphabetical_and_every_reference_resolves() {
    let fx = catalogue().unwrap().remove(1);
    let text = export::step::to_string(
        &[Part::new("c", &fx.body)],
        "c.step",
        &ExportOptions::default(),
    )
    .unwrap();
    let ctx = text
        .lines()
        .find(|l| l.contains("GEOMETRIC_REPRESENTATION_CONTEXT(3)"))
        .unwrap();
    let order = [
        "GEOMETRIC_REPRESENTATION_CONTEXT",
        "GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT",
        "GLOBAL_UNIT_ASSIGNED_CONTEXT",
        ")REPRESENTATION_CONTEXT(",
    ];
    let pos: Vec<usize> = order.iter().map(|k| ctx.find(k).unwrap()).collect();
    assert!(pos.windows(2).all(|w| w[0] < w[1]), "{ctx}");
    // Every #n referenced is defined, and defined before use.
    let mut defined = std::collections::BTreeSet::new();
    for l in text.lines().filter(|l| l.starts_with('#')) {
        let (lhs, rhs) = l.split_once('=').unwrap();
        for r in rhs.split('#').skip(1) {
            let n: usize = r
                .chars()
                .take_while(|c| c.is_ascii_digit())
                .collect::<String>()
                .parse()
                .unwrap();
            assert!(defined.contains(&n), "#{n} used before definition in {l}");
        }
        defined.insert(lhs[1..].parse::<usize>().unwrap());
    }
    assert!(text.contains("CYLINDRICAL_SURFACE("));
    assert!(text.contains("ADVANCED_FACE('cyl1.side'"));
}

#[test]
fn invalid_solid_is_refused_and_no_file_is_written() {
    let mut body = catalogue().unwrap().remove(0).body;
    // Move a vertex 1 mm off its edges: a solid that no longer closes.
    body.vertices[0].point.x += 1.0;
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad.step");
    let e = export::write_step(
        &[Part::new("bad_box", &body)],
        &p,
        &ExportOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(&e, ExportError::InvalidSolid { part, .. } if part == "bad_box"),
        "{e}"
    );
    assert!(
        e.to_string().contains("bad_box") && e.to_string().contains("not a valid solid"),
        "{e}"
    );
    assert!(!p.exists());
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "no temporary left behind"
    );
}

#[test]
fn unwritable_path_is_an_io_error_and_leaves_old_file_intact() {
    let fx = catalogue().unwrap().remove(0);
    let parts = [Part::new("box", &fx.body)];
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no_such_dir").join("a.step");
    let e = export::write_step(&parts, &missing, &ExportOptions::default()).unwrap_err();
    assert!(
        matches!(&e, ExportError::Io { path, .. } if path == &missing),
        "{e}"
    );
    // A directory in place of the file: the rename fails, the directory is untouched.
    let target = dir.path().join("taken.step");
    std::fs::create_dir(&target).unwrap();
    assert!(matches!(
        export::write_step(&parts, &target, &ExportOptions::default()),
        Err(ExportError::Io { .. })
    ));
    assert!(target.is_dir());
}

#[test]
fn names_are_escaped_per_part_21() {
    let fx = catalogue().unwrap().remove(0);
    let text = export::step::to_string(
        &[Part::new("Bracket 'A' \u{e9}", &fx.body)],
        "x.step",
        &ExportOptions::default(),
    )
    .unwrap();
    assert!(
        text.contains("PRODUCT('Bracket ''A'' \\X2\\00E9\\X0\\'"),
        "{}",
        text.lines().find(|l| l.contains("PRODUCT(")).unwrap()
    );
}

#[test]
fn several_parts_and_colours() {
    let cat = catalogue().unwrap();
    let mut a = Part::new("first", &cat[0].body);
    a.colour = Some(Colour::new(1.0, 0.0, 0.0));
    let mut b = Part::new("second", &cat[1].body);
    b.face_colours = vec![Some(Colour::new(0.0, 0.5, 1.0))];
    let text = export::step::to_string(&[a, b], "two.step", &ExportOptions::default()).unwrap();
    assert_eq!(text.matches("=PRODUCT(").count(), 2);
    assert_eq!(text.matches("=MANIFOLD_SOLID_BREP(").count(), 2);
    assert_eq!(text.matches("=STYLED_ITEM(").count(), 2);
    assert!(text.contains("COLOUR_RGB('',1.,0.,0.)") && text.contains("COLOUR_RGB('',0.,0.5,1.)"));
    assert_eq!(
        text.matches("MECHANICAL_DESIGN_GEOMETRIC_PRESENTATION_REPRESENTATION")
            .count(),
        1
    );
    let bad = Part {
        colour: Some(Colour::new(2.0, 0.0, 0.0)),
        ..Part::new("x", &cat[0].body)
    };
    assert!(export::step::to_string(&[bad], "x.step", &ExportOptions::default()).is_err());
}

#[test]
fn write_by_extension_picks_the_format() {
    let fx = catalogue().unwrap().remove(0);
    let parts = [Part::new("box", &fx.body)];
    let dir = tempfile::tempdir().unwrap();
    for (name, head) in [
        ("a.STEP", "ISO-10303-21;"),
        ("a.stp", "ISO-10303-21;"),
        ("a.igs", ""),
        ("a.iges", ""),
    ] {
        let p = dir.path().join(name);
        export::write_by_extension(&p, &parts, &ExportOptions::default()).unwrap();
        let t = std::fs::read_to_string(&p).unwrap();
        if head.is_empty() {
            assert_eq!(t.lines().next().unwrap().as_bytes()[72], b'S', "{name}");
        } else {
            assert!(t.starts_with(head), "{name}");
        }
    }
    // STL: binary, 84-byte header and count, 50 bytes per triangle.
    let stl = dir.path().join("a.stl");
    export::write_by_extension(&stl, &parts, &ExportOptions::default()).unwrap();
    let bytes = std::fs::read(&stl).unwrap();
    let n = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
    assert!(
        n >= 12 && bytes.len() == 84 + 50 * n,
        "{n} triangles, {} bytes",
        bytes.len()
    );
    let two = [Part::new("a", &fx.body), Part::new("b", &fx.body)];
    assert!(export::write_by_extension(
        &dir.path().join("two.stl"),
        &two,
        &ExportOptions::default()
    )
    .is_err());
    let e =
        export::write_by_extension(&dir.path().join("a.dxf"), &parts, &ExportOptions::default())
            .unwrap_err();
    assert!(matches!(e, ExportError::UnknownFormat { .. }));
}
