//! Text with substitutions, as xacro splits it: `${expression}`, `$(command args)`, `$${`
//! and `$$(` for a literal `${` and `$(`, and plain text. A text that is a single
//! substitution keeps its value's type; otherwise the parts are joined as text.

use super::value::Value;

/// A piece of text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum Piece<'t> {
    /// The inside of `${...}`.
    Expr(&'t str),
    /// The inside of `$(...)`.
    Extension(&'t str),
    /// Plain text (escapes already undone).
    Text(&'t str),
}

/// Splits `text` as xacro's lexer does (no nesting: `${` runs to the first `}`, `$(` to the
/// first `)`).
pub(crate) fn pieces(text: &str) -> Result<Vec<Piece<'_>>, String> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i] != b'$' {
            let end = text[i..].find('$').map_or(b.len(), |k| i + k);
            out.push(Piece::Text(&text[i..end]));
            i = end;
            continue;
        }
        // A run of '$'.
        let run_end = text[i..].find(|c| c != '$').map_or(b.len(), |k| i + k);
        let next = b.get(run_end).copied();
        let run = run_end - i;
        match next {
            Some(open @ (b'{' | b'(')) if run >= 2 => {
                // `$${` is a literal `${` (one '$' dropped).
                out.push(Piece::Text(&text[i + 1..=run_end]));
                i = run_end + 1;
                let _ = open;
            }
            Some(open @ (b'{' | b'(')) => {
                let close = if open == b'{' { '}' } else { ')' };
                let Some(k) = text[run_end + 1..].find(close) else {
                    return Err(format!(
                        "a substitution {:?} is not closed by {close:?}",
                        &text[i..]
                    ));
                };
                let inner = &text[run_end + 1..run_end + 1 + k];
                out.push(if open == b'{' {
                    Piece::Expr(inner)
                } else {
                    Piece::Extension(inner)
                });
                i = run_end + 1 + k + 1;
            }
            _ => {
                // '$'s followed by other text (or at the end) are text.
                let end = text[run_end..].find('$').map_or(b.len(), |k| run_end + k);
                out.push(Piece::Text(&text[i..end]));
                i = end;
            }
        }
    }
    Ok(out)
}

/// Joins evaluated pieces as xacro does: a single one keeps its type.
pub(crate) fn join(mut values: Vec<Value>) -> Value {
    if values.len() == 1 {
        return values.pop().unwrap_or(Value::Str(String::new()));
    }
    Value::Str(values.iter().map(Value::to_text).collect())
}

#[cfg(test)]
mod tests {
    use super::{Piece, pieces};

    #[test]
    fn splits_as_xacro_does() {
        assert_eq!(
            pieces("a${x*2}b$(arg y)").unwrap(),
            vec![
                Piece::Text("a"),
                Piece::Expr("x*2"),
                Piece::Text("b"),
                Piece::Extension("arg y")
            ]
        );
        assert_eq!(
            pieces("$${x}").unwrap(),
            vec![Piece::Text("${"), Piece::Text("x}")]
        );
        assert_eq!(
            pieces("cost $5 $").unwrap(),
            vec![Piece::Text("cost "), Piece::Text("$5 "), Piece::Text("$")]
        );
        assert!(pieces("${x").unwrap_err().contains("not closed"));
    }
}
