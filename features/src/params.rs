//! Parameter evaluation: expressions over other parameters, overrides, cycle detection.

use std::collections::{BTreeMap, BTreeSet};

use crate::error::{ModelError, ModelErrorKind};
use crate::expr::{self, Expr};
use crate::load::Model;
use crate::model::Value;

/// Evaluated parameters.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Params {
    /// Value of each parameter (mm or unitless for now).
    pub values: BTreeMap<String, f64>,
    /// The expression text each parameter was given (after overrides).
    pub expressions: BTreeMap<String, String>,
}

impl Params {
    pub fn get(&self, name: &str) -> Option<f64> {
        self.values.get(name).copied()
    }

    /// Evaluates a model value (number or expression over the parameters).
    pub fn eval(&self, v: &Value) -> Result<f64, ModelErrorKind> {
        match v {
            Value::Num(x) => Ok(*x),
            Value::Expr(s) => {
                let e = expr::parse(s).map_err(|e| ModelErrorKind::Expression {
                    expr: s.clone(),
                    reason: e.to_string(),
                })?;
                e.eval(&|n| self.get(n)).map_err(|e| match e {
                    expr::ExprError::UnknownName(n) => ModelErrorKind::UnknownName {
                        what: "parameter",
                        name: n,
                    },
                    other => ModelErrorKind::Expression {
                        expr: s.clone(),
                        reason: other.to_string(),
                    },
                })
            }
        }
    }
}

/// An override from the command line: `NAME=EXPR`.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    pub name: String,
    pub expr: String,
}

impl std::str::FromStr for Override {
    type Err = String;
    fn from_str(s: &str) -> Result<Override, String> {
        let (n, e) = s
            .split_once('=')
            .ok_or_else(|| format!("expected NAME=EXPR, got '{s}'"))?;
        let name = n.trim().to_string();
        if name.is_empty() {
            return Err(format!("missing parameter name in '{s}'"));
        }
        Ok(Override {
            name,
            expr: e.trim().to_string(),
        })
    }
}

/// Evaluates the model's parameters with `overrides` applied. Overrides must name existing
/// parameters (a typo must not be ignored).
///
/// # Errors
/// Unknown override or parameter names, parse errors, cycles, non-finite values: each located at
/// the parameter's line in the file.
pub fn evaluate(model: &Model, overrides: &[Override]) -> Result<Params, ModelError> {
    let src = &model.source;
    let mut texts: BTreeMap<String, (String, usize)> = BTreeMap::new();
    for (name, v) in &model.spec.parameters {
        let text = match v.get_ref() {
            Value::Num(x) => format!("{x}"),
            Value::Expr(s) => s.clone(),
        };
        texts.insert(name.clone(), (text, v.span().start));
    }
    for o in overrides {
        match texts.get_mut(&o.name) {
            Some(t) => t.0 = o.expr.clone(),
            None => {
                return Err(ModelError {
                    file: "--set".into(),
                    line: 0,
                    column: 0,
                    context: Some(format!("override '{}={}'", o.name, o.expr)),
                    kind: ModelErrorKind::UnknownName {
                        what: "parameter",
                        name: o.name.clone(),
                    },
                })
            }
        }
    }
    let at =
        |name: &str, kind| src.error_at(texts[name].1, Some(format!("parameter '{name}'")), kind);
    let mut parsed: BTreeMap<String, Expr> = BTreeMap::new();
    for (name, (text, _)) in &texts {
        let e = expr::parse(text).map_err(|e| {
            at(
                name,
                ModelErrorKind::Expression {
                    expr: text.clone(),
                    reason: e.to_string(),
                },
            )
        })?;
        for dep in e.names() {
            if !texts.contains_key(&dep) {
                return Err(at(
                    name,
                    ModelErrorKind::UnknownName {
                        what: "parameter",
                        name: dep,
                    },
                ));
            }
        }
        parsed.insert(name.clone(), e);
    }
    // Depth-first evaluation in name order; the stack detects cycles and reports them in order.
    let mut params = Params::default();
    let mut on_stack: Vec<String> = Vec::new();
    fn visit(
        name: &str,
        parsed: &BTreeMap<String, Expr>,
        params: &mut Params,
        stack: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Result<(), (String, ModelErrorKind)> {
        if done.contains(name) {
            return Ok(());
        }
        if let Some(pos) = stack.iter().position(|s| s == name) {
            let mut names: Vec<String> = stack[pos..].to_vec();
            names.push(name.to_string());
            return Err((name.to_string(), ModelErrorKind::Cycle { names }));
        }
        stack.push(name.to_string());
        let e = &parsed[name];
        for dep in e.names() {
            visit(&dep, parsed, params, stack, done)?;
        }
        stack.pop();
        let v = e.eval(&|n| params.values.get(n).copied()).map_err(|err| {
            (
                name.to_string(),
                ModelErrorKind::Expression {
                    expr: name.to_string(),
                    reason: err.to_string(),
                },
            )
        })?;
        params.values.insert(name.to_string(), v);
        done.insert(name.to_string());
        Ok(())
    }
    let mut done = BTreeSet::new();
    for name in parsed.keys() {
        visit(name, &parsed, &mut params, &mut on_stack, &mut done).map_err(|(n, k)| at(&n, k))?;
    }
    params.expressions = texts.into_iter().map(|(k, (t, _))| (k, t)).collect();
    Ok(params)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::load::{parse_model, SourceFile};

    fn model(params: &str) -> Model {
        parse_model(SourceFile::new(
            "m.toml",
            format!("schema = 1\n[parameters]\n{params}"),
        ))
        .unwrap()
    }

    #[test]
    fn expressions_evaluate_in_dependency_order() {
        let m = model("flange_d = \"bore_d + 2 * wall\"\nbore_d = 20\nwall = 3.5\n");
        let p = evaluate(&m, &[]).unwrap();
        assert_eq!(p.get("flange_d"), Some(27.0));
    }

    #[test]
    fn overrides_apply_and_must_exist() {
        let m = model("a = 1\nb = \"a * 10\"\n");
        let p = evaluate(&m, &["a=2.5".parse().unwrap()]).unwrap();
        assert_eq!(p.get("b"), Some(25.0));
        let e = evaluate(&m, &["c=1".parse().unwrap()]).unwrap_err();
        assert!(matches!(e.kind, ModelErrorKind::UnknownName { .. }));
    }

    #[test]
    fn cycles_are_reported_with_the_chain_and_line() {
        let m = model("a = \"b + 1\"\nb = \"c + 1\"\nc = \"a + 1\"\n");
        let e = evaluate(&m, &[]).unwrap_err();
        match &e.kind {
            ModelErrorKind::Cycle { names } => assert_eq!(names, &["a", "b", "c", "a"]),
            k => panic!("{k:?}"),
        }
        assert_eq!(e.line, 3);
    }

    #[test]
    fn unknown_names_report_the_parameter_line() {
        let m = model("a = 1\nb = \"a + nope\"\n");
        let e = evaluate(&m, &[]).unwrap_err();
        assert_eq!(e.line, 4);
        assert_eq!(
            e.kind,
            ModelErrorKind::UnknownName {
                what: "parameter",
                name: "nope".into()
            }
        );
    }
}
