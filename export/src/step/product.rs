//! The product structure and representation context every AP214 reader needs before it
//! translates any shape: application context and protocol, product, formation, definition,
//! definition shape, shape definition representation, and a complex representation context
//! with millimetre, radian and steradian units and a length uncertainty.
//!
//! The partial types of each complex instance are written in alphabetical order (ISO 10303-21
//! external mapping): OpenCascade silently drops the units otherwise.

use super::writer::{string, Ref, Writer};

/// Entities shared by every part in the file.
pub struct Context {
    pub application: Ref,
    /// The 3D geometric representation context (mm, radians, uncertainty).
    pub geometric: Ref,
}

/// Writes the application context, its protocol and the geometric context.
pub fn write_context(w: &mut Writer, uncertainty: f64) -> Context {
    let application =
        w.add("APPLICATION_CONTEXT('core data for automotive mechanical design processes')");
    w.add(format!("APPLICATION_PROTOCOL_DEFINITION('international standard','automotive_design',2000,{application})"));
    let mm = w.add("(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.MILLI.,.METRE.))");
    let rad = w.add("(NAMED_UNIT(*)PLANE_ANGLE_UNIT()SI_UNIT($,.RADIAN.))");
    let sr = w.add("(NAMED_UNIT(*)SI_UNIT($,.STERADIAN.)SOLID_ANGLE_UNIT())");
    let u = w.real(uncertainty, "uncertainty");
    let unc = w.add(format!(
        "UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE({u}),{mm},'distance_accuracy_value','confusion accuracy')"
    ));
    let geometric = w.add(format!(
        "(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT(({unc}))\
         GLOBAL_UNIT_ASSIGNED_CONTEXT(({mm},{rad},{sr}))REPRESENTATION_CONTEXT('',''))"
    ));
    Context {
        application,
        geometric,
    }
}

/// Writes one part's product chain ending in the `ADVANCED_BREP_SHAPE_REPRESENTATION` of
/// `items` (an origin placement and the part's breps). Returns the product definition shape.
pub fn write_product(w: &mut Writer, ctx: &Context, name: &str, items: &str) -> Ref {
    let app = ctx.application;
    let name = string(name);
    let pc = w.add(format!("PRODUCT_CONTEXT('',{app},'mechanical')"));
    let product = w.add(format!("PRODUCT({name},{name},'',({pc}))"));
    w.add(format!(
        "PRODUCT_RELATED_PRODUCT_CATEGORY('part',$,({product}))"
    ));
    let pdf = w.add(format!("PRODUCT_DEFINITION_FORMATION('','',{product})"));
    let pdc = w.add(format!(
        "PRODUCT_DEFINITION_CONTEXT('part definition',{app},'design')"
    ));
    let pd = w.add(format!("PRODUCT_DEFINITION('design','',{pdf},{pdc})"));
    let pds = w.add(format!("PRODUCT_DEFINITION_SHAPE('','',{pd})"));
    let rep = w.add(format!(
        "ADVANCED_BREP_SHAPE_REPRESENTATION({name},{items},{})",
        ctx.geometric
    ));
    w.add(format!("SHAPE_DEFINITION_REPRESENTATION({pds},{rep})"));
    pds
}
