//! `recad build MODEL [--set NAME=EXPR]... [--out FILE]... [--report FILE] [--iges-mode MODE]`

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, ValueEnum};

use features::params::Override;
use features::report::{build_report, part_name};
use kernel::Tolerance;

use super::exit::{code, MODEL_FAILED, OK, USAGE_OR_IO};

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum IgesModeArg {
    /// Entity 186 manifold solid B-rep (default).
    Solid,
    /// Entity 144 trimmed surfaces, for readers without 186.
    Faces,
}

#[derive(Args, Debug)]
pub struct BuildArgs {
    /// The model file (TOML).
    pub model: PathBuf,
    /// Override a parameter: NAME=EXPR (repeatable).
    #[arg(long = "set", value_name = "NAME=EXPR")]
    pub set: Vec<Override>,
    /// An output file; the format follows the extension (.stl, .step/.stp, .igs/.iges). Repeatable.
    #[arg(long = "out", value_name = "FILE")]
    pub out: Vec<PathBuf>,
    /// Write the build report (JSON) here.
    #[arg(long, value_name = "FILE")]
    pub report: Option<PathBuf>,
    /// IGES flavour.
    #[arg(long, value_enum, default_value_t = IgesModeArg::Solid)]
    pub iges_mode: IgesModeArg,
    /// Chord tolerance for STL output (mm).
    #[arg(long, default_value_t = 0.01)]
    pub chord_tol: f64,
    /// Angle tolerance for STL output (degrees).
    #[arg(long, default_value_t = 15.0)]
    pub angle_tol: f64,
}

pub fn run(a: &BuildArgs) -> ExitCode {
    let tol = Tolerance::default();
    let model = match features::load_model(&a.model) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            let io = e.line == 0;
            return code(if io { USAGE_OR_IO } else { MODEL_FAILED });
        }
    };
    let regen = match features::regenerate(&model, &a.set, &tol) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return code(if e.file == "--set" {
                USAGE_OR_IO
            } else {
                MODEL_FAILED
            });
        }
    };
    for f in &regen.features {
        if let Some(e) = &f.error {
            eprintln!("error: {e}");
        } else if f.status == features::FeatureStatus::Skipped {
            eprintln!(
                "skipped: feature '{}' (an earlier feature of body '{}' failed)",
                f.id, f.body
            );
        }
    }
    let report = match build_report(&regen, &tol) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {}: computing the report: {e}", a.model.display());
            return code(MODEL_FAILED);
        }
    };
    if let Some(path) = &a.report {
        if let Err(c) = super::exit::write_json(path, &report) {
            return c;
        }
    }
    if report.status != "ok" {
        for p in &report.parts {
            for f in &p.findings {
                eprintln!(
                    "error: {}: part '{}' is invalid: {f}",
                    a.model.display(),
                    p.name
                );
            }
        }
        eprintln!(
            "error: {}: the model failed; no part files written",
            a.model.display()
        );
        return code(MODEL_FAILED);
    }
    for out in &a.out {
        if let Err(msg) = write_output(out, &regen, a) {
            eprintln!("error: {}: {msg}", out.display());
            return code(USAGE_OR_IO);
        }
    }
    for p in &report.parts {
        println!(
            "{}: volume {:.6} mm3, area {:.6} mm2, {} faces, {} edges, {} vertices, valid",
            p.name, p.volume, p.area, p.faces, p.edges, p.vertices
        );
    }
    code(OK)
}

fn write_output(path: &Path, regen: &features::Regeneration, a: &BuildArgs) -> Result<(), String> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let n = regen.bodies.len();
    let names: Vec<String> = regen
        .bodies
        .iter()
        .map(|(b, _)| part_name(&regen.name, b, n))
        .collect();
    match ext.as_str() {
        "stl" => {
            let opts = kernel::tess::TessOptions {
                chord_tol: a.chord_tol,
                angle_tol: a.angle_tol.to_radians(),
                ..Default::default()
            };
            let mut meshes = Vec::new();
            for (_, body) in &regen.bodies {
                meshes.push(kernel::tess::tessellate(body, &opts).map_err(|e| e.to_string())?);
            }
            let mesh = concat(meshes);
            let so = export::stl::StlOptions {
                name: regen.name.clone(),
                ..Default::default()
            };
            export::stl::write_stl(&mesh, path, &so).map_err(|e| e.to_string())
        }
        _ => {
            let parts: Vec<export::Part> = regen
                .bodies
                .iter()
                .zip(&names)
                .map(|((_, body), name)| export::Part::new(name, body))
                .collect();
            let mut opts = export::ExportOptions::default();
            opts.product = Some(regen.name.clone());
            opts.iges_mode = match a.iges_mode {
                IgesModeArg::Solid => export::IgesMode::Solid,
                IgesModeArg::Faces => export::IgesMode::Faces,
            };
            export::write_by_extension(path, &parts, &opts).map_err(|e| e.to_string())
        }
    }
}

/// One mesh of several bodies' meshes (one STL per model holds every part).
fn concat(mut meshes: Vec<kernel::tess::Mesh>) -> kernel::tess::Mesh {
    let mut out = if meshes.is_empty() {
        return kernel::tess::Mesh::default();
    } else {
        meshes.remove(0)
    };
    for m in meshes {
        let off = out.positions.len() as u32;
        let toff = out.triangles.len();
        out.positions.extend(m.positions);
        out.triangles
            .extend(m.triangles.into_iter().map(|t| t.map(|i| i + off)));
        out.normals.extend(m.normals);
        out.faces.extend(m.faces.into_iter().map(|mut f| {
            f.triangles = f.triangles.start + toff..f.triangles.end + toff;
            f
        }));
    }
    out
}
