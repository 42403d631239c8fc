//! Regeneration: run the features in order, each into its body, with per-feature status and
//! time. A failing feature is reported with its id, line and reason; the features after it in
//! the same body are skipped (they would build on a wrong state), other bodies go on.
//!
//! Incremental regeneration with caches and a dependency graph arrives with the history-tree
//! work; the outcome types here are what its report will keep.

use std::collections::BTreeMap;
use std::time::Instant;

use kernel::name::History;
use kernel::{Body, Tolerance};

use crate::error::{ModelError, ModelErrorKind};
use crate::load::Model;
use crate::model::{AxisSpec, FeatureSpec};
use crate::params::{self, Override, Params};
use crate::sketch_geom;

/// What happened to a feature.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FeatureStatus {
    Ok,
    Failed,
    Skipped,
}

/// One feature's outcome.
#[derive(Clone, Debug)]
pub struct FeatureOutcome {
    pub id: String,
    pub body: String,
    pub line: usize,
    pub status: FeatureStatus,
    pub ms: f64,
    pub error: Option<ModelError>,
}

/// The result of regenerating a model.
#[derive(Clone, Debug)]
pub struct Regeneration {
    pub name: String,
    pub params: Params,
    /// Bodies by name, in the order they were first used.
    pub bodies: Vec<(String, Body)>,
    pub histories: BTreeMap<String, History>,
    pub features: Vec<FeatureOutcome>,
}

impl Regeneration {
    pub fn ok(&self) -> bool {
        self.features.iter().all(|f| f.status == FeatureStatus::Ok)
    }
    /// The first error, if any feature failed.
    pub fn first_error(&self) -> Option<&ModelError> {
        self.features.iter().find_map(|f| f.error.as_ref())
    }
}

/// Regenerates `model` with parameter `overrides`.
///
/// # Errors
/// Parameter errors stop everything (no feature can be evaluated); feature errors are recorded
/// in the returned [`Regeneration`].
pub fn regenerate(
    model: &Model,
    overrides: &[Override],
    tol: &Tolerance,
) -> Result<Regeneration, ModelError> {
    let params = params::evaluate(model, overrides)?;
    let src = &model.source;
    let mut bodies: Vec<(String, Body)> = Vec::new();
    let mut histories = BTreeMap::new();
    let mut failed_bodies: std::collections::BTreeSet<String> = std::collections::BTreeSet::new();
    let mut outcomes = Vec::new();
    for f in &model.spec.features {
        let spec = f.get_ref();
        let offset = f.span().start;
        let line = src.line_col(offset).0;
        let body_name = spec.body().to_string();
        let ctx = Some(format!("feature '{}'", spec.id()));
        if failed_bodies.contains(&body_name) {
            outcomes.push(FeatureOutcome {
                id: spec.id().into(),
                body: body_name.clone(),
                line,
                status: FeatureStatus::Skipped,
                ms: 0.0,
                error: None,
            });
            continue;
        }
        let t0 = Instant::now();
        let result = run_feature(model, spec, &params, tol).and_then(|(b, h)| {
            if bodies.iter().any(|(n, _)| *n == body_name) {
                Err((
                    offset,
                    ModelErrorKind::NotSupported(format!(
                        "body '{body_name}' already holds a solid: combining features needs Booleans; put this feature in its own body"
                    )),
                ))
            } else {
                Ok((b, h))
            }
        });
        let ms = t0.elapsed().as_secs_f64() * 1e3;
        match result {
            Ok((b, h)) => {
                bodies.push((body_name.clone(), b));
                histories.insert(spec.id().to_string(), h);
                outcomes.push(FeatureOutcome {
                    id: spec.id().into(),
                    body: body_name,
                    line,
                    status: FeatureStatus::Ok,
                    ms,
                    error: None,
                });
            }
            Err((off, kind)) => {
                let err = src.error_at(off, ctx, kind);
                failed_bodies.insert(body_name.clone());
                outcomes.push(FeatureOutcome {
                    id: spec.id().into(),
                    body: body_name,
                    line,
                    status: FeatureStatus::Failed,
                    ms,
                    error: Some(err),
                });
            }
        }
    }
    Ok(Regeneration {
        name: model.name(),
        params,
        bodies,
        histories,
        features: outcomes,
    })
}

type FeatureResult = Result<(Body, History), (usize, ModelErrorKind)>;

fn run_feature(
    model: &Model,
    spec: &FeatureSpec,
    params: &Params,
    tol: &Tolerance,
) -> FeatureResult {
    let fspan = model
        .spec
        .features
        .iter()
        .find(|f| f.get_ref().id() == spec.id())
        .map(|f| f.span().start)
        .unwrap_or(0);
    let sk = model
        .spec
        .sketches
        .iter()
        .find(|s| s.get_ref().id == spec.sketch())
        .ok_or((
            fspan,
            ModelErrorKind::UnknownName {
                what: "sketch",
                name: spec.sketch().to_string(),
            },
        ))?;
    let sk_spec = sk.get_ref();
    let evaluated = sketch_geom::evaluate_sketch(sk_spec, params)
        .map_err(|(part, k)| (sketch_geom::part_offset(sk, &part), k))?;
    let profile = sketch_geom::build_profile(&evaluated).map_err(|k| (sk.span().start, k))?;
    let eval = |v: &crate::model::Value| params.eval(v).map_err(|k| (fspan, k));
    let kerr = |e: kernel::KernelError| (fspan, ModelErrorKind::Kernel(e));
    match spec {
        FeatureSpec::Extrude {
            id,
            distance,
            symmetric,
            forward,
            backward,
            ..
        } => {
            use kernel::ops::extrude::Extent;
            let extent = match (distance, symmetric, forward, backward) {
                (Some(d), None, None, None) => Extent::Distance(eval(d)?),
                (None, Some(s), None, None) => Extent::Symmetric(eval(s)?),
                (None, None, Some(f), b) => Extent::TwoSided {
                    forward: eval(f)?,
                    backward: match b {
                        Some(b) => eval(b)?,
                        None => 0.0,
                    },
                },
                _ => {
                    return Err((
                        fspan,
                        ModelErrorKind::InvalidValue {
                            what: "extrude extent".into(),
                            value: "give exactly one of `distance`, `symmetric`, or `forward` (with optional `backward`)".into(),
                        },
                    ))
                }
            };
            kernel::ops::extrude::extrude(id, &profile, extent, tol).map_err(kerr)
        }
        FeatureSpec::Revolve {
            id,
            axis,
            angle_deg,
            ..
        } => {
            use kernel::ops::revolve::{Angle, Axis};
            let (o2, d2) = match axis {
                AxisSpec::Line { origin, dir } => (
                    kernel::math::DVec2::new(eval(&origin[0])?, eval(&origin[1])?),
                    kernel::math::DVec2::new(eval(&dir[0])?, eval(&dir[1])?),
                ),
                AxisSpec::Entity(name) => {
                    let (a, b) = sketch_geom::line_of(&evaluated, name).ok_or((
                        fspan,
                        ModelErrorKind::InvalidValue {
                            what: "revolve axis".into(),
                            value: format!("'{name}' is not a line of sketch '{}'", evaluated.id),
                        },
                    ))?;
                    (a, b - a)
                }
            };
            let plane = profile.plane;
            let origin = plane.to_world(o2.x, o2.y, 0.0);
            let dir = plane.x * d2.x + plane.y * d2.y;
            let angle = match angle_deg {
                None => Angle::Full,
                Some(v) => {
                    let a = eval(v)?;
                    if (a - 360.0).abs() <= 1e-9 {
                        Angle::Full
                    } else {
                        Angle::Partial(a.to_radians())
                    }
                }
            };
            kernel::ops::revolve::revolve(id, &profile, Axis { origin, dir }, angle, tol)
                .map_err(kerr)
        }
    }
}
