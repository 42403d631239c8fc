//! Colours through presentation: one `STYLED_ITEM` per coloured face (or per solid for a
//! part colour) with the `SURFACE_STYLE_USAGE` chain AP214 readers (OpenCascade's XCAF among
//! them) map to face colours, all collected in one
//! `MECHANICAL_DESIGN_GEOMETRIC_PRESENTATION_REPRESENTATION`.

use super::writer::{refs, Ref, Writer};
use crate::options::Colour;

/// Writes the style chain for `colour` on `item` and returns the `STYLED_ITEM`.
pub fn styled_item(w: &mut Writer, item: Ref, colour: Colour) -> Ref {
    let rgb = w.reals(&[colour.r, colour.g, colour.b], "colour");
    let rgb = rgb
        .trim_start_matches('(')
        .trim_end_matches(')')
        .to_string();
    let c = w.add_shared(format!("COLOUR_RGB('',{rgb})"));
    let fac = w.add_shared(format!("FILL_AREA_STYLE_COLOUR('',{c})"));
    let fas = w.add_shared(format!("FILL_AREA_STYLE('',({fac}))"));
    let ssfa = w.add_shared(format!("SURFACE_STYLE_FILL_AREA({fas})"));
    let sss = w.add_shared(format!("SURFACE_SIDE_STYLE('',({ssfa}))"));
    let ssu = w.add_shared(format!("SURFACE_STYLE_USAGE(.BOTH.,{sss})"));
    let psa = w.add_shared(format!("PRESENTATION_STYLE_ASSIGNMENT(({ssu}))"));
    w.add(format!("STYLED_ITEM('color',({psa}),{item})"))
}

/// Collects styled items into the presentation representation (nothing when empty).
pub fn presentation(w: &mut Writer, items: &[Ref], context: Ref) {
    if !items.is_empty() {
        w.add(format!(
            "MECHANICAL_DESIGN_GEOMETRIC_PRESENTATION_REPRESENTATION('',{},{context})",
            refs(items)
        ));
    }
}
