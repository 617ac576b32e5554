//! The values of xacro expressions, as ROS's xacro (which evaluates Python) has them: whole
//! numbers, floats, booleans and strings, with Python's conversions to text and from literals.

/// A value of a property, a macro parameter or an expression.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Value {
    /// A whole number (Python `int`, bounded here to 64 bits).
    Int(i64),
    /// A float (Python `float`).
    Float(f64),
    /// `True` or `False`.
    Bool(bool),
    /// A string.
    Str(String),
}

impl Value {
    /// The value as Python's `str()` writes it: `1.0`, `1e-05`, `True`.
    pub(crate) fn to_text(&self) -> String {
        match self {
            Value::Int(i) => i.to_string(),
            Value::Float(x) => py_float(*x),
            Value::Bool(true) => "True".to_owned(),
            Value::Bool(false) => "False".to_owned(),
            Value::Str(s) => s.clone(),
        }
    }

    /// Python's truth value.
    pub(crate) fn truthy(&self) -> bool {
        match self {
            Value::Int(i) => *i != 0,
            Value::Float(x) => *x != 0.0,
            Value::Bool(b) => *b,
            Value::Str(s) => !s.is_empty(),
        }
    }

    /// The number it is (booleans count as 0 and 1, as in Python), if it is one.
    pub(crate) fn number(&self) -> Option<f64> {
        match self {
            #[allow(clippy::cast_precision_loss)]
            Value::Int(i) => Some(*i as f64),
            Value::Float(x) => Some(*x),
            Value::Bool(b) => Some(f64::from(u8::from(*b))),
            Value::Str(_) => None,
        }
    }

    /// The whole number it is (a boolean as 0 or 1), if it is one.
    pub(crate) fn int(&self) -> Option<i64> {
        match self {
            Value::Int(i) => Some(*i),
            Value::Bool(b) => Some(i64::from(*b)),
            _ => None,
        }
    }

    /// Its Python type's name, for messages.
    pub(crate) fn type_name(&self) -> &'static str {
        match self {
            Value::Int(_) => "int",
            Value::Float(_) => "float",
            Value::Bool(_) => "bool",
            Value::Str(_) => "str",
        }
    }

    /// What xacro makes of a property's text: a quoted `'text'` loses its quotes; text with
    /// an underscore stays text; else a whole number, a float, `true`/`false`, or the text.
    pub(crate) fn literal(text: &str) -> Value {
        let b = text.as_bytes();
        if b.len() >= 2 && b[0] == b'\'' && b[b.len() - 1] == b'\'' {
            return Value::Str(text[1..text.len() - 1].to_owned());
        }
        if text.contains('_') {
            return Value::Str(text.to_owned());
        }
        if let Some(i) = parse_int(text) {
            return Value::Int(i);
        }
        if let Some(x) = parse_float(text) {
            return Value::Float(x);
        }
        match text {
            "true" | "True" => Value::Bool(true),
            "false" | "False" => Value::Bool(false),
            _ => Value::Str(text.to_owned()),
        }
    }
}

/// Python's `int(text)` for decimal text (surrounding spaces and a sign allowed).
pub(crate) fn parse_int(text: &str) -> Option<i64> {
    let t = text.trim();
    let digits = t.strip_prefix(['+', '-']).unwrap_or(t);
    if digits.is_empty() || !digits.bytes().all(|c| c.is_ascii_digit()) {
        return None;
    }
    t.strip_prefix('+').unwrap_or(t).parse().ok()
}

/// Python's `float(text)`: decimal and scientific notation, `inf`, `infinity`, `nan`.
pub(crate) fn parse_float(text: &str) -> Option<f64> {
    let t = text.trim();
    let body = t.strip_prefix(['+', '-']).unwrap_or(t);
    let word = body.to_ascii_lowercase();
    let numeric = !body.is_empty()
        && body.bytes().any(|c| c.is_ascii_digit())
        && body
            .bytes()
            .all(|c| c.is_ascii_digit() || matches!(c, b'.' | b'e' | b'E' | b'+' | b'-'));
    if numeric || matches!(word.as_str(), "inf" | "infinity" | "nan") {
        t.parse().ok()
    } else {
        None
    }
}

/// xacro's truth value of a condition (`xacro:if`, `remove`, `lazy_eval`): `true`, `True`,
/// `false`, `False`, or a number's text for strings; Python's truth for other values.
pub(crate) fn condition(value: &Value) -> Option<bool> {
    match value {
        Value::Str(s) => match s.as_str() {
            "true" | "True" => Some(true),
            "false" | "False" => Some(false),
            other => parse_float(other).map(|x| x != 0.0),
        },
        other => Some(other.truthy()),
    }
}

/// A float as Python's `repr` writes it: the shortest digits that read back the same,
/// positional from 1e-4 to 1e16 (always with a `.`), else `1e-05`, `1.5e+16`.
pub(crate) fn py_float(x: f64) -> String {
    if x.is_nan() {
        return "nan".to_owned();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.to_owned();
    }
    let sci = format!("{x:e}");
    let (mantissa, exp) = sci.split_once('e').unwrap_or((sci.as_str(), "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    if (-4..16).contains(&exp) {
        let plain = format!("{x}");
        if plain.contains('.') {
            plain
        } else {
            format!("{plain}.0")
        }
    } else {
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{mantissa}e{sign}{:02}", exp.abs())
    }
}

#[cfg(test)]
mod tests {
    use super::{Value, condition, py_float};

    #[test]
    fn floats_read_as_python_writes_them() {
        for (x, text) in [
            (1.0, "1.0"),
            (0.5, "0.5"),
            (1.0 / 3.0, "0.3333333333333333"),
            (1e-5, "1e-05"),
            (1e-4, "0.0001"),
            (1e16, "1e+16"),
            (1.5e17, "1.5e+17"),
            (9_999_999_999_999_998.0, "9999999999999998.0"),
            (-0.0, "-0.0"),
            (std::f64::consts::FRAC_PI_2, "1.5707963267948966"),
            (-2.5e-300, "-2.5e-300"),
        ] {
            assert_eq!(py_float(x), text, "{x:e}");
        }
    }

    #[test]
    fn literals_convert_as_xacro_converts_them() {
        assert_eq!(Value::literal("3"), Value::Int(3));
        assert_eq!(Value::literal(" -3 "), Value::Int(-3));
        assert_eq!(Value::literal("0.25"), Value::Float(0.25));
        assert_eq!(Value::literal("1e3"), Value::Float(1000.0));
        assert_eq!(Value::literal("true"), Value::Bool(true));
        assert_eq!(Value::literal("'7'"), Value::Str("7".into()));
        assert_eq!(Value::literal("1_000"), Value::Str("1_000".into()));
        assert_eq!(Value::literal("arm"), Value::Str("arm".into()));
        assert_eq!(Value::literal("e"), Value::Str("e".into()));
        assert_eq!(Value::Bool(true).to_text(), "True");
    }

    #[test]
    fn conditions_read_as_xacro_reads_them() {
        assert_eq!(condition(&Value::Str("1.0".into())), Some(true));
        assert_eq!(condition(&Value::Str("False".into())), Some(false));
        assert_eq!(condition(&Value::Str("yes".into())), None);
        assert_eq!(condition(&Value::Int(0)), Some(false));
    }
}
