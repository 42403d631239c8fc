//! Arithmetic expressions over named parameters: `bore_d + 2 * wall`, `sqrt(a^2 + b^2)`.
//!
//! Numbers, names, `+ - * / ^`, parentheses, unary minus, `pi`, and the functions `sqrt`,
//! `abs`, `min`, `max`, `sin`, `cos`, `tan` (arguments in degrees, as engineers write them).
//! Units arrive with the history-tree work; the parser keeps a tree so dependencies can be
//! listed before evaluation (cycle detection, "used by").

use std::collections::BTreeSet;

/// A parsed expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    Num(f64),
    Name(String),
    Neg(Box<Expr>),
    Bin(char, Box<Expr>, Box<Expr>),
    Call(String, Vec<Expr>),
}

/// Why an expression failed to parse or evaluate.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ExprError {
    #[error("unexpected '{found}' at character {pos}")]
    Unexpected { found: String, pos: usize },
    #[error("unexpected end of expression")]
    UnexpectedEnd,
    #[error("unknown name '{0}'")]
    UnknownName(String),
    #[error("unknown function '{0}'")]
    UnknownFunction(String),
    #[error("function '{name}' takes {expected} argument(s), got {got}")]
    Arity {
        name: String,
        expected: usize,
        got: usize,
    },
    #[error("result is not a finite number")]
    NotFinite,
}

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(f64),
    Name(String),
    Op(char),
}

fn tokenize(s: &str) -> Result<Vec<(Tok, usize)>, ExprError> {
    let b = s.as_bytes();
    let mut i = 0;
    let mut out = Vec::new();
    while i < b.len() {
        let c = b[i] as char;
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || c == '.' {
            let start = i;
            while i < b.len() && ((b[i] as char).is_ascii_digit() || b[i] == b'.') {
                i += 1;
            }
            if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                let save = i;
                i += 1;
                if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
                    i += 1;
                }
                if i < b.len() && (b[i] as char).is_ascii_digit() {
                    while i < b.len() && (b[i] as char).is_ascii_digit() {
                        i += 1;
                    }
                } else {
                    i = save;
                }
            }
            let text = &s[start..i];
            let v: f64 = text.parse().map_err(|_| ExprError::Unexpected {
                found: text.into(),
                pos: start + 1,
            })?;
            out.push((Tok::Num(v), start));
        } else if c.is_ascii_alphabetic() || c == '_' {
            let start = i;
            while i < b.len() && ((b[i] as char).is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            out.push((Tok::Name(s[start..i].to_string()), start));
        } else if "+-*/^(),".contains(c) {
            out.push((Tok::Op(c), i));
            i += 1;
        } else {
            return Err(ExprError::Unexpected {
                found: c.to_string(),
                pos: i + 1,
            });
        }
    }
    Ok(out)
}

struct Parser {
    toks: Vec<(Tok, usize)>,
    i: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.toks.get(self.i).map(|t| &t.0)
    }
    fn unexpected(&self) -> ExprError {
        match self.toks.get(self.i) {
            Some((t, p)) => ExprError::Unexpected {
                found: match t {
                    Tok::Num(v) => v.to_string(),
                    Tok::Name(n) => n.clone(),
                    Tok::Op(c) => c.to_string(),
                },
                pos: p + 1,
            },
            None => ExprError::UnexpectedEnd,
        }
    }
    fn expect(&mut self, c: char) -> Result<(), ExprError> {
        if self.peek() == Some(&Tok::Op(c)) {
            self.i += 1;
            Ok(())
        } else {
            Err(self.unexpected())
        }
    }
    // expr := term (('+'|'-') term)*
    fn expr(&mut self) -> Result<Expr, ExprError> {
        let mut lhs = self.term()?;
        while let Some(Tok::Op(c @ ('+' | '-'))) = self.peek().cloned() {
            self.i += 1;
            lhs = Expr::Bin(c, Box::new(lhs), Box::new(self.term()?));
        }
        Ok(lhs)
    }
    // term := unary (('*'|'/') unary)*
    fn term(&mut self) -> Result<Expr, ExprError> {
        let mut lhs = self.unary()?;
        while let Some(Tok::Op(c @ ('*' | '/'))) = self.peek().cloned() {
            self.i += 1;
            lhs = Expr::Bin(c, Box::new(lhs), Box::new(self.unary()?));
        }
        Ok(lhs)
    }
    // unary := '-' unary | power
    fn unary(&mut self) -> Result<Expr, ExprError> {
        if self.peek() == Some(&Tok::Op('-')) {
            self.i += 1;
            return Ok(Expr::Neg(Box::new(self.unary()?)));
        }
        if self.peek() == Some(&Tok::Op('+')) {
            self.i += 1;
            return self.unary();
        }
        self.power()
    }
    // power := atom ('^' unary)?   (right associative, binds tighter than unary minus on the left)
    fn power(&mut self) -> Result<Expr, ExprError> {
        let base = self.atom()?;
        if self.peek() == Some(&Tok::Op('^')) {
            self.i += 1;
            return Ok(Expr::Bin('^', Box::new(base), Box::new(self.unary()?)));
        }
        Ok(base)
    }
    fn atom(&mut self) -> Result<Expr, ExprError> {
        match self.peek().cloned() {
            Some(Tok::Num(v)) => {
                self.i += 1;
                Ok(Expr::Num(v))
            }
            Some(Tok::Name(n)) => {
                self.i += 1;
                if self.peek() == Some(&Tok::Op('(')) {
                    self.i += 1;
                    let mut args = Vec::new();
                    if self.peek() != Some(&Tok::Op(')')) {
                        loop {
                            args.push(self.expr()?);
                            if self.peek() == Some(&Tok::Op(',')) {
                                self.i += 1;
                            } else {
                                break;
                            }
                        }
                    }
                    self.expect(')')?;
                    Ok(Expr::Call(n, args))
                } else {
                    Ok(Expr::Name(n))
                }
            }
            Some(Tok::Op('(')) => {
                self.i += 1;
                let e = self.expr()?;
                self.expect(')')?;
                Ok(e)
            }
            _ => Err(self.unexpected()),
        }
    }
}

/// Parses an expression.
///
/// ```
/// use features::expr::{parse, Expr};
/// let e = parse("bore_d + 2 * wall").unwrap();
/// let v = e.eval(&|n| match n { "bore_d" => Some(20.0), "wall" => Some(3.0), _ => None }).unwrap();
/// assert_eq!(v, 26.0);
/// ```
pub fn parse(s: &str) -> Result<Expr, ExprError> {
    let toks = tokenize(s)?;
    let mut p = Parser { toks, i: 0 };
    let e = p.expr()?;
    if p.i != p.toks.len() {
        return Err(p.unexpected());
    }
    Ok(e)
}

const CONSTANTS: [(&str, f64); 1] = [("pi", std::f64::consts::PI)];

impl Expr {
    /// The parameter names the expression reads (constants excluded), sorted.
    pub fn names(&self) -> BTreeSet<String> {
        let mut out = BTreeSet::new();
        self.collect(&mut out);
        out
    }
    fn collect(&self, out: &mut BTreeSet<String>) {
        match self {
            Expr::Num(_) => {}
            Expr::Name(n) => {
                if !CONSTANTS.iter().any(|(c, _)| c == n) {
                    out.insert(n.clone());
                }
            }
            Expr::Neg(e) => e.collect(out),
            Expr::Bin(_, a, b) => {
                a.collect(out);
                b.collect(out);
            }
            Expr::Call(_, args) => args.iter().for_each(|a| a.collect(out)),
        }
    }

    /// Evaluates with `lookup` giving parameter values.
    pub fn eval(&self, lookup: &dyn Fn(&str) -> Option<f64>) -> Result<f64, ExprError> {
        let v = self.eval_inner(lookup)?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(ExprError::NotFinite)
        }
    }

    fn eval_inner(&self, lookup: &dyn Fn(&str) -> Option<f64>) -> Result<f64, ExprError> {
        Ok(match self {
            Expr::Num(v) => *v,
            Expr::Name(n) => match CONSTANTS.iter().find(|(c, _)| c == n) {
                Some((_, v)) => *v,
                None => lookup(n).ok_or_else(|| ExprError::UnknownName(n.clone()))?,
            },
            Expr::Neg(e) => -e.eval_inner(lookup)?,
            Expr::Bin(op, a, b) => {
                let (x, y) = (a.eval_inner(lookup)?, b.eval_inner(lookup)?);
                match op {
                    '+' => x + y,
                    '-' => x - y,
                    '*' => x * y,
                    '/' => x / y,
                    _ => x.powf(y),
                }
            }
            Expr::Call(name, args) => {
                let vals: Vec<f64> = args
                    .iter()
                    .map(|a| a.eval_inner(lookup))
                    .collect::<Result<_, _>>()?;
                let arity = |n: usize| {
                    if vals.len() == n {
                        Ok(())
                    } else {
                        Err(ExprError::Arity {
                            name: name.clone(),
                            expected: n,
                            got: vals.len(),
                        })
                    }
                };
                match name.as_str() {
                    "sqrt" => {
                        arity(1)?;
                        vals[0].sqrt()
                    }
                    "abs" => {
                        arity(1)?;
                        vals[0].abs()
                    }
                    "sin" => {
                        arity(1)?;
                        vals[0].to_radians().sin()
                    }
                    "cos" => {
                        arity(1)?;
                        vals[0].to_radians().cos()
                    }
                    "tan" => {
                        arity(1)?;
                        vals[0].to_radians().tan()
                    }
                    "min" => {
                        arity(2)?;
                        vals[0].min(vals[1])
                    }
                    "max" => {
                        arity(2)?;
                        vals[0].max(vals[1])
                    }
                    _ => return Err(ExprError::UnknownFunction(name.clone())),
                }
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev(s: &str) -> Result<f64, ExprError> {
        parse(s)?.eval(&|n| match n {
            "a" => Some(2.0),
            "b" => Some(5.0),
            _ => None,
        })
    }

    #[test]
    fn precedence_and_associativity() {
        assert_eq!(ev("1 + 2 * 3").unwrap(), 7.0);
        assert_eq!(ev("(1 + 2) * 3").unwrap(), 9.0);
        assert_eq!(ev("2 ^ 3 ^ 2").unwrap(), 512.0);
        assert_eq!(ev("-2 ^ 2").unwrap(), -4.0);
        assert_eq!(ev("10 - 4 - 3").unwrap(), 3.0);
        assert_eq!(ev("a * b / 4").unwrap(), 2.5);
        assert_eq!(ev("1.5e2 + .5").unwrap(), 150.5);
        assert_eq!(ev("max(a, b) - min(a, b)").unwrap(), 3.0);
        assert!((ev("cos(60)").unwrap() - 0.5).abs() < 1e-15);
        assert!((ev("2 * pi").unwrap() - std::f64::consts::TAU).abs() < 1e-15);
    }

    #[test]
    fn errors_are_specific() {
        assert_eq!(ev("a + c"), Err(ExprError::UnknownName("c".into())));
        assert!(matches!(ev("a +"), Err(ExprError::UnexpectedEnd)));
        assert!(matches!(
            ev("a $ b"),
            Err(ExprError::Unexpected { pos: 3, .. })
        ));
        assert!(matches!(ev("1 / 0"), Err(ExprError::NotFinite)));
        assert!(matches!(ev("sqrt(1, 2)"), Err(ExprError::Arity { .. })));
        assert!(matches!(ev("foo(1)"), Err(ExprError::UnknownFunction(_))));
    }

    #[test]
    fn names_lists_dependencies_without_constants() {
        let e = parse("a * pi + sqrt(b) + a").unwrap();
        assert_eq!(
            e.names().into_iter().collect::<Vec<_>>(),
            vec!["a".to_string(), "b".to_string()]
        );
    }
}
