//! Evaluating a parsed expression ([`super::expr`]) as Python would: the operators on
//! numbers and strings, and the names xacro puts in every file's reach (`pi`, `radians`,
//! `sin`, ..., the same under `math.`, and `abs`, `min`, `max`, `round`, `int`, `float`,
//! `str`, `bool`, `len`).

use super::expr::{BinOp, CmpOp, Expr};
use super::value::{Value, parse_float, parse_int};

/// The longest string an expression may build (bytes).
pub(crate) const MAX_STRING: usize = 1 << 20;

/// Where names come from: the properties in scope (`Ok(None)` when there is none of the
/// name, then the built-in names are tried).
pub(crate) trait Names {
    /// The value of the property `name`, if one is in scope.
    fn property(&mut self, name: &str) -> Result<Option<Value>, String>;
}

/// The value of `e`.
pub(crate) fn eval(e: &Expr, names: &mut dyn Names) -> Result<Value, String> {
    match e {
        Expr::Lit(v) => Ok(v.clone()),
        Expr::Name(n) => name(n, names),
        Expr::Neg(a) => match eval(a, names)? {
            Value::Float(x) => Ok(Value::Float(-x)),
            v => v
                .int()
                .and_then(i64::checked_neg)
                .map(Value::Int)
                .ok_or_else(|| format!("bad operand type for unary -: {}", v.type_name())),
        },
        Expr::Pos(a) => match eval(a, names)? {
            Value::Float(x) => Ok(Value::Float(x)),
            v => v
                .int()
                .map(Value::Int)
                .ok_or_else(|| format!("bad operand type for unary +: {}", v.type_name())),
        },
        Expr::Not(a) => Ok(Value::Bool(!eval(a, names)?.truthy())),
        Expr::Bin(op, a, b) => binary(*op, &eval(a, names)?, &eval(b, names)?),
        Expr::Cmp(first, rest) => {
            let mut left = eval(first, names)?;
            for (op, r) in rest {
                let right = eval(r, names)?;
                if !compare(*op, &left, &right)? {
                    return Ok(Value::Bool(false));
                }
                left = right;
            }
            Ok(Value::Bool(true))
        }
        Expr::And(a, b) => {
            let l = eval(a, names)?;
            if l.truthy() { eval(b, names) } else { Ok(l) }
        }
        Expr::Or(a, b) => {
            let l = eval(a, names)?;
            if l.truthy() { Ok(l) } else { eval(b, names) }
        }
        Expr::If(then, cond, otherwise) => {
            if eval(cond, names)?.truthy() {
                eval(then, names)
            } else {
                eval(otherwise, names)
            }
        }
        Expr::Call(f, args) => {
            if names.property(f)?.is_some() {
                return Err(format!("{f} is a property, not a function"));
            }
            let values = args
                .iter()
                .map(|a| eval(a, names))
                .collect::<Result<Vec<_>, _>>()?;
            call(f, &values)
        }
    }
}

/// A name: a property in scope, else a constant of `math`.
fn name(n: &str, names: &mut dyn Names) -> Result<Value, String> {
    if let Some(v) = names.property(n)? {
        return Ok(v);
    }
    let bare = n
        .strip_prefix("math.")
        .or_else(|| n.strip_prefix("python."))
        .unwrap_or(n);
    match bare {
        "pi" => Ok(Value::Float(std::f64::consts::PI)),
        "e" => Ok(Value::Float(std::f64::consts::E)),
        "tau" => Ok(Value::Float(std::f64::consts::TAU)),
        "inf" => Ok(Value::Float(f64::INFINITY)),
        "nan" => Ok(Value::Float(f64::NAN)),
        _ if n.starts_with("xacro.") => Err(format!("{n} is not supported (no YAML, no code)")),
        _ if n.contains('.') => Err(format!(
            "name {n:?} is not defined (attributes of values are not supported)"
        )),
        _ => Err(format!("name {n:?} is not defined")),
    }
}

fn type_error(op: &str, a: &Value, b: &Value) -> String {
    format!(
        "unsupported operand types for {op}: {} and {}",
        a.type_name(),
        b.type_name()
    )
}

/// `a op b`.
fn binary(op: BinOp, a: &Value, b: &Value) -> Result<Value, String> {
    let sym = match op {
        BinOp::Add => "+",
        BinOp::Sub => "-",
        BinOp::Mul => "*",
        BinOp::Div => "/",
        BinOp::FloorDiv => "//",
        BinOp::Mod => "%",
        BinOp::Pow => "**",
    };
    match (op, a, b) {
        (BinOp::Add, Value::Str(x), Value::Str(y)) => bounded(format!("{x}{y}")),
        (BinOp::Mul, Value::Str(s), n) | (BinOp::Mul, n, Value::Str(s)) if n.int().is_some() => {
            let k = usize::try_from(n.int().unwrap_or(0).max(0)).unwrap_or(usize::MAX);
            if s.len().saturating_mul(k) > MAX_STRING {
                return Err(format!("a string longer than {MAX_STRING} bytes"));
            }
            Ok(Value::Str(s.repeat(k)))
        }
        _ => match (a.int(), b.int()) {
            (Some(x), Some(y)) if op != BinOp::Div => int_binary(op, x, y)
                .ok_or_else(|| format!("integer overflow or division by zero in {x} {sym} {y}")),
            _ => {
                let (Some(x), Some(y)) = (a.number(), b.number()) else {
                    return Err(type_error(sym, a, b));
                };
                float_binary(op, x, y).map(Value::Float)
            }
        },
    }
}

fn bounded(s: String) -> Result<Value, String> {
    if s.len() > MAX_STRING {
        Err(format!("a string longer than {MAX_STRING} bytes"))
    } else {
        Ok(Value::Str(s))
    }
}

/// Whole-number arithmetic (not `/`), Python's floor division and modulo; `None` on
/// overflow or division by zero. A negative power gives a float.
fn int_binary(op: BinOp, x: i64, y: i64) -> Option<Value> {
    let v = match op {
        BinOp::Add => x.checked_add(y)?,
        BinOp::Sub => x.checked_sub(y)?,
        BinOp::Mul => x.checked_mul(y)?,
        BinOp::FloorDiv => {
            let q = x.checked_div(y)?;
            if (x % y != 0) && ((x < 0) != (y < 0)) {
                q - 1
            } else {
                q
            }
        }
        BinOp::Mod => {
            let r = x.checked_rem(y)?;
            if r != 0 && ((r < 0) != (y < 0)) {
                r + y
            } else {
                r
            }
        }
        BinOp::Pow if y < 0 => {
            #[allow(clippy::cast_precision_loss)]
            return float_binary(op, x as f64, y as f64).ok().map(Value::Float);
        }
        BinOp::Pow => x.checked_pow(u32::try_from(y).ok()?)?,
        BinOp::Div => return None,
    };
    Some(Value::Int(v))
}

/// Float arithmetic as Python does it (division by zero is an error, not infinity).
fn float_binary(op: BinOp, x: f64, y: f64) -> Result<f64, String> {
    let zero = || Err(format!("division by zero ({x} by {y})"));
    Ok(match op {
        BinOp::Add => x + y,
        BinOp::Sub => x - y,
        BinOp::Mul => x * y,
        BinOp::Div | BinOp::FloorDiv | BinOp::Mod if y == 0.0 => return zero(),
        BinOp::Div => x / y,
        BinOp::FloorDiv => (x / y).floor(),
        BinOp::Mod => {
            let r = x % y;
            if r != 0.0 && ((r < 0.0) != (y < 0.0)) {
                r + y
            } else {
                r
            }
        }
        BinOp::Pow if x == 0.0 && y < 0.0 => return zero(),
        BinOp::Pow => x.powf(y),
    })
}

/// `a op b` for a comparison.
fn compare(op: CmpOp, a: &Value, b: &Value) -> Result<bool, String> {
    use std::cmp::Ordering;
    let ord = match (a, b) {
        (Value::Str(x), Value::Str(y)) => Some(x.cmp(y)),
        (Value::Str(_), _) | (_, Value::Str(_)) => {
            return match op {
                CmpOp::Eq => Ok(false),
                CmpOp::Ne => Ok(true),
                _ => Err(type_error("a comparison", a, b)),
            };
        }
        _ => match (a.int(), b.int()) {
            (Some(x), Some(y)) => Some(x.cmp(&y)),
            _ => a
                .number()
                .zip(b.number())
                .and_then(|(x, y)| x.partial_cmp(&y)),
        },
    };
    Ok(match (op, ord) {
        (CmpOp::Ne, None) => true,
        (_, None) => false,
        (CmpOp::Eq, Some(o)) => o == Ordering::Equal,
        (CmpOp::Ne, Some(o)) => o != Ordering::Equal,
        (CmpOp::Lt, Some(o)) => o == Ordering::Less,
        (CmpOp::Le, Some(o)) => o != Ordering::Greater,
        (CmpOp::Gt, Some(o)) => o == Ordering::Greater,
        (CmpOp::Ge, Some(o)) => o != Ordering::Less,
    })
}

/// Python's built-ins that xacro puts in reach without `python.` (and `abs` with it).
const PYTHON: [&str; 8] = ["len", "str", "float", "int", "bool", "min", "max", "round"];

/// A built-in function: `math.` functions with or without the prefix, Python's as xacro
/// exposes them.
fn call(f: &str, args: &[Value]) -> Result<Value, String> {
    if f.starts_with("xacro.") {
        return Err(format!(
            "{f}() is not supported (no YAML, no messages, no code)"
        ));
    }
    let (bare, math) = match (f.strip_prefix("math."), f.strip_prefix("python.")) {
        (Some(b), _) => (b, true),
        (_, Some(b)) => (b, false),
        _ => (f, !PYTHON.contains(&f)),
    };
    let is_python = PYTHON.contains(&bare) || bare == "abs";
    if (math && is_python) || (!math && !is_python) || (bare == "abs" && f == "abs") {
        return Err(format!("name {f:?} is not defined"));
    }
    if let Some(g) = unary_math(bare) {
        let [x] = args else {
            return Err(format!("{f}() takes one argument, {} given", args.len()));
        };
        let x = x
            .number()
            .ok_or_else(|| format!("{f}() needs a number, got a {}", x.type_name()))?;
        return g(x)
            .map(Value::Float)
            .ok_or_else(|| format!("math domain error in {f}({x})"));
    }
    super::builtins::call(bare, f, args)
}

/// The functions of one float that give a float; `None` outside their domain.
fn unary_math(name: &str) -> Option<fn(f64) -> Option<f64>> {
    fn dom(ok: bool, v: f64) -> Option<f64> {
        ok.then_some(v)
    }
    Some(match name {
        "sin" => |x: f64| Some(x.sin()),
        "cos" => |x: f64| Some(x.cos()),
        "tan" => |x: f64| Some(x.tan()),
        "asin" => |x: f64| dom((-1.0..=1.0).contains(&x), x.asin()),
        "acos" => |x: f64| dom((-1.0..=1.0).contains(&x), x.acos()),
        "atan" => |x: f64| Some(x.atan()),
        "sinh" => |x: f64| Some(x.sinh()),
        "cosh" => |x: f64| Some(x.cosh()),
        "tanh" => |x: f64| Some(x.tanh()),
        "sqrt" => |x: f64| dom(x >= 0.0, x.sqrt()),
        "exp" => |x: f64| Some(x.exp()),
        "log10" => |x: f64| dom(x > 0.0, x.log10()),
        "log2" => |x: f64| dom(x > 0.0, x.log2()),
        "fabs" => |x: f64| Some(x.abs()),
        "radians" => |x: f64| Some(x.to_radians()),
        "degrees" => |x: f64| Some(x.to_degrees()),
        _ => return None,
    })
}

/// Python's `int(text)` and `float(text)` for the built-ins.
pub(crate) fn number_of_text(s: &str, float: bool) -> Option<Value> {
    if float {
        parse_float(s).map(Value::Float)
    } else {
        parse_int(s).map(Value::Int)
    }
}
