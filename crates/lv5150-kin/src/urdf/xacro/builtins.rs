//! The built-in functions of expressions beyond the one-argument math functions of
//! [`super::eval`]: two-argument math, `floor` and `ceil` (whole numbers, as in Python 3),
//! `abs`, `min`, `max`, `round`, `int`, `float`, `str`, `bool`, `len`.

use super::eval::{MAX_STRING, number_of_text};
use super::value::Value;

fn num(f: &str, v: &Value) -> Result<f64, String> {
    v.number()
        .ok_or_else(|| format!("{f}() needs a number, got a {}", v.type_name()))
}

fn arity(f: &str, args: &[Value], n: std::ops::RangeInclusive<usize>) -> Result<(), String> {
    if n.contains(&args.len()) {
        Ok(())
    } else {
        Err(format!(
            "{f}() takes {} argument(s), {} given",
            if n.start() == n.end() {
                n.start().to_string()
            } else {
                format!("{} to {}", n.start(), n.end())
            },
            args.len()
        ))
    }
}

/// A float to a whole number, refused when not finite or out of range.
fn whole(f: &str, x: f64) -> Result<Value, String> {
    #[allow(clippy::cast_possible_truncation, clippy::cast_precision_loss)]
    if x.is_finite() && x.abs() < 9.2e18 {
        Ok(Value::Int(x as i64))
    } else {
        Err(format!("{f}() cannot make a whole number of {x}"))
    }
}

/// A two-argument math function, if `name` is one.
fn binary_math(name: &str) -> Option<fn(f64, f64) -> Option<f64>> {
    Some(match name {
        "atan2" => |y: f64, x: f64| Some(y.atan2(x)),
        "pow" => |x: f64, y: f64| (x != 0.0 || y >= 0.0).then(|| x.powf(y)),
        "hypot" => |x: f64, y: f64| Some(x.hypot(y)),
        "copysign" => |x: f64, y: f64| Some(x.copysign(y)),
        "fmod" => |x: f64, y: f64| (y != 0.0).then_some(x % y),
        _ => return None,
    })
}

/// Calls the built-in `bare` (written `f` in the file) with `args`.
pub(crate) fn call(bare: &str, f: &str, args: &[Value]) -> Result<Value, String> {
    if let Some(g) = binary_math(bare) {
        arity(f, args, 2..=2)?;
        let (x, y) = (num(f, &args[0])?, num(f, &args[1])?);
        return g(x, y)
            .map(Value::Float)
            .ok_or_else(|| format!("math domain error in {f}({x}, {y})"));
    }
    match bare {
        "log" => {
            arity(f, args, 1..=2)?;
            let x = num(f, &args[0])?;
            let base = args.get(1).map(|b| num(f, b)).transpose()?;
            let ok = x > 0.0 && base.is_none_or(|b| b > 0.0 && b.ln().abs() > 0.0);
            let v = base.map_or(x.ln(), |b| x.ln() / b.ln());
            ok.then_some(Value::Float(v))
                .ok_or_else(|| format!("math domain error in {f}()"))
        }
        "floor" | "ceil" | "trunc" => {
            arity(f, args, 1..=1)?;
            if let Some(i) = args[0].int() {
                return Ok(Value::Int(i));
            }
            let x = num(f, &args[0])?;
            let r = match bare {
                "floor" => x.floor(),
                "ceil" => x.ceil(),
                _ => x.trunc(),
            };
            whole(f, r)
        }
        "isnan" | "isinf" | "isfinite" => {
            arity(f, args, 1..=1)?;
            let x = num(f, &args[0])?;
            Ok(Value::Bool(match bare {
                "isnan" => x.is_nan(),
                "isinf" => x.is_infinite(),
                _ => x.is_finite(),
            }))
        }
        "abs" => {
            arity(f, args, 1..=1)?;
            match &args[0] {
                Value::Float(x) => Ok(Value::Float(x.abs())),
                v => v
                    .int()
                    .and_then(i64::checked_abs)
                    .map(Value::Int)
                    .ok_or_else(|| format!("bad operand type for {f}(): {}", v.type_name())),
            }
        }
        "min" | "max" => extreme(bare == "max", f, args),
        "round" => round(f, args),
        _ => conversion(bare, f, args),
    }
}

/// `min(a, b, ...)`, `max(a, b, ...)` of numbers (the first of equal ones).
fn extreme(max: bool, f: &str, args: &[Value]) -> Result<Value, String> {
    if args.len() < 2 {
        return Err(format!(
            "{f}() of one value needs a list, which is not supported; give two or more"
        ));
    }
    let mut best = &args[0];
    let mut best_x = num(f, best)?;
    for a in &args[1..] {
        let x = num(f, a)?;
        if (max && x > best_x) || (!max && x < best_x) {
            best = a;
            best_x = x;
        }
    }
    Ok(best.clone())
}

/// Python's `round(x)` (to a whole number, ties to even) and `round(x, n)`.
fn round(f: &str, args: &[Value]) -> Result<Value, String> {
    arity(f, args, 1..=2)?;
    if let (Some(i), None) = (args[0].int(), args.get(1)) {
        return Ok(Value::Int(i));
    }
    let x = num(f, &args[0])?;
    match args.get(1) {
        None => whole(f, x.round_ties_even()),
        Some(n) => {
            let n = n
                .int()
                .ok_or_else(|| format!("{f}(): the digits must be a whole number"))?;
            if !x.is_finite() || n > 300 {
                return Ok(Value::Float(x));
            }
            if n < 0 {
                let p = 10f64.powi(i32::try_from(-n).unwrap_or(400));
                return Ok(Value::Float((x / p).round_ties_even() * p));
            }
            let digits = usize::try_from(n).unwrap_or(0);
            Ok(Value::Float(format!("{x:.digits$}").parse().unwrap_or(x)))
        }
    }
}

/// `int`, `float`, `str`, `bool`, `len`.
fn conversion(bare: &str, f: &str, args: &[Value]) -> Result<Value, String> {
    let known = ["int", "float", "str", "bool", "len"];
    if !known.contains(&bare) {
        return Err(format!("{f}() is not a function this xacro reader knows"));
    }
    arity(f, args, 1..=1)?;
    let v = &args[0];
    match (bare, v) {
        ("int", Value::Float(x)) => whole(f, x.trunc()),
        ("int" | "float", Value::Str(s)) => number_of_text(s, bare == "float")
            .ok_or_else(|| format!("{f}() cannot read {s:?} as a number")),
        ("int", v) => v.int().map(Value::Int).ok_or_else(|| format!("{f}({v:?})")),
        ("float", v) => num(f, v).map(Value::Float),
        ("str", v) => {
            let s = v.to_text();
            if s.len() > MAX_STRING {
                return Err(format!("a string longer than {MAX_STRING} bytes"));
            }
            Ok(Value::Str(s))
        }
        ("bool", v) => Ok(Value::Bool(v.truthy())),
        (_, Value::Str(s)) => Ok(Value::Int(
            i64::try_from(s.chars().count()).unwrap_or(i64::MAX),
        )),
        (_, v) => Err(format!("{f}() of a {} is not defined", v.type_name())),
    }
}
