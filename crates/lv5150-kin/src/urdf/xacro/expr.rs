//! The expressions of `${...}`: a small parser of the part of Python that xacro files use
//! (numbers, strings, names, `math.` names, calls, arithmetic, comparisons, `and`, `or`,
//! `not`, `x if c else y`), into a tree that [`super::eval`] evaluates. Nothing is executed:
//! anything else (lists, subscripts, lambdas, attributes of values) is refused by name.

use super::value::Value;

/// The deepest nesting of parentheses and operators accepted in one expression.
pub(crate) const MAX_NESTING: usize = 100;

/// An operator of two operands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    FloorDiv,
    Mod,
    Pow,
}

/// A comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum CmpOp {
    Eq,
    Ne,
    Lt,
    Le,
    Gt,
    Ge,
}

/// A parsed expression.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Expr {
    Lit(Value),
    /// A name, possibly dotted (`math.pi`).
    Name(String),
    Neg(Box<Expr>),
    Pos(Box<Expr>),
    Not(Box<Expr>),
    Bin(BinOp, Box<Expr>, Box<Expr>),
    /// `a < b <= c`: the first operand, then each operator and operand.
    Cmp(Box<Expr>, Vec<(CmpOp, Expr)>),
    And(Box<Expr>, Box<Expr>),
    Or(Box<Expr>, Box<Expr>),
    /// `then if cond else otherwise`.
    If(Box<Expr>, Box<Expr>, Box<Expr>),
    /// A call of a named function.
    Call(String, Vec<Expr>),
}

/// A token of the expression text.
#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Num(Value),
    Str(String),
    Name(String),
    Op(&'static str),
}

/// Splits an expression into tokens.
fn lex(text: &str) -> Result<Vec<Tok>, String> {
    const OPS: [&str; 17] = [
        "**", "//", "==", "!=", "<=", ">=", "+", "-", "*", "/", "%", "<", ">", "(", ")", ",", ".",
    ];
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c.is_ascii_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || (c == b'.' && b.get(i + 1).is_some_and(u8::is_ascii_digit))
        {
            let (tok, end) = number(text, i)?;
            out.push(tok);
            i = end;
        } else if c == b'\'' || c == b'"' {
            let (s, end) = string(text, i)?;
            out.push(Tok::Str(s));
            i = end;
        } else if c.is_ascii_alphabetic() || c == b'_' || c >= 0x80 {
            let start = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_' || b[i] >= 0x80) {
                i += 1;
            }
            let word = &text[start..i];
            if REFUSED_WORDS.contains(&word) {
                return Err(format!("`{word}` is not supported in expressions"));
            }
            out.push(Tok::Name(word.to_owned()));
        } else if let Some(op) = OPS.iter().find(|op| text[i..].starts_with(**op)) {
            out.push(Tok::Op(op));
            i += op.len();
        } else {
            let what = match c {
                b'[' | b']' => "lists and subscripts",
                b'{' | b'}' => "dictionaries and sets",
                b'&' | b'|' | b'^' | b'~' => "bitwise operators",
                b'=' => "assignment",
                _ => "this character",
            };
            let ch = text[i..].chars().next().unwrap_or('?');
            return Err(format!("{what} ({ch:?}) are not supported in expressions"));
        }
    }
    Ok(out)
}

/// A number literal at `i`: digits, a point, an exponent.
fn number(text: &str, start: usize) -> Result<(Tok, usize), String> {
    let b = text.as_bytes();
    let mut i = start;
    let digits = |i: &mut usize| {
        while *i < b.len() && b[*i].is_ascii_digit() {
            *i += 1;
        }
    };
    digits(&mut i);
    let mut float = false;
    if i < b.len() && b[i] == b'.' {
        float = true;
        i += 1;
        digits(&mut i);
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            float = true;
            i = j;
            digits(&mut i);
        }
    }
    if i < b.len() && (b[i].is_ascii_alphabetic() || b[i] == b'_') {
        return Err(format!("invalid number literal {:?}", &text[start..=i]));
    }
    let lit = &text[start..i];
    let value = if float {
        lit.parse().map(Value::Float).map_err(|_| lit.to_owned())
    } else {
        lit.parse().map(Value::Int).map_err(|_| lit.to_owned())
    };
    value
        .map(|v| (Tok::Num(v), i))
        .map_err(|lit| format!("the number {lit} is out of range"))
}

/// A string literal at `i` (`'...'` or `"..."`, with backslash escapes).
fn string(text: &str, start: usize) -> Result<(String, usize), String> {
    let quote = text.as_bytes()[start] as char;
    let mut out = String::new();
    let mut chars = text[start + 1..].char_indices();
    while let Some((k, c)) = chars.next() {
        match c {
            c if c == quote => return Ok((out, start + 1 + k + 1)),
            '\\' => match chars.next().map(|(_, e)| e) {
                Some('n') => out.push('\n'),
                Some('t') => out.push('\t'),
                Some(e) => out.push(e),
                None => break,
            },
            c => out.push(c),
        }
    }
    Err("a string literal is not closed".to_owned())
}

/// Parses a whole expression.
pub(crate) fn parse(text: &str) -> Result<Expr, String> {
    let toks = lex(text)?;
    if toks.is_empty() {
        return Err("the expression is empty".to_owned());
    }
    let mut p = Parser {
        toks,
        at: 0,
        depth: 0,
    };
    let e = p.ternary()?;
    match p.toks.get(p.at) {
        None => Ok(e),
        Some(t) => Err(format!("unexpected {} in the expression", describe(t))),
    }
}

fn describe(t: &Tok) -> String {
    match t {
        Tok::Num(v) => format!("number {}", v.to_text()),
        Tok::Str(s) => format!("string {s:?}"),
        Tok::Name(n) => format!("name {n:?}"),
        Tok::Op(o) => format!("{o:?}"),
    }
}

/// Python keywords that this reader does not evaluate.
const REFUSED_WORDS: [&str; 8] = [
    "lambda", "in", "is", "for", "import", "yield", "await", "del",
];

struct Parser {
    toks: Vec<Tok>,
    at: usize,
    depth: usize,
}

impl Parser {
    fn peek_op(&self, op: &str) -> bool {
        matches!(self.toks.get(self.at), Some(Tok::Op(o)) if *o == op)
    }

    fn peek_word(&self, w: &str) -> bool {
        matches!(self.toks.get(self.at), Some(Tok::Name(n)) if n == w)
    }

    fn expect_op(&mut self, op: &str) -> Result<(), String> {
        if self.peek_op(op) {
            self.at += 1;
            Ok(())
        } else {
            Err(match self.toks.get(self.at) {
                Some(t) => format!("expected {op:?}, found {}", describe(t)),
                None => format!("expected {op:?} at the end of the expression"),
            })
        }
    }

    /// One level deeper for a chain of operators (the caller restores the depth).
    fn deeper(&mut self) -> Result<(), String> {
        self.depth += 1;
        if self.depth > MAX_NESTING {
            return Err(format!("the expression nests deeper than {MAX_NESTING}"));
        }
        Ok(())
    }

    /// One level deeper, refused past [`MAX_NESTING`].
    fn nest<T>(&mut self, f: impl FnOnce(&mut Self) -> Result<T, String>) -> Result<T, String> {
        self.depth += 1;
        if self.depth > MAX_NESTING {
            return Err(format!("the expression nests deeper than {MAX_NESTING}"));
        }
        let r = f(self);
        self.depth -= 1;
        r
    }

    fn ternary(&mut self) -> Result<Expr, String> {
        self.nest(|p| {
            let then = p.or()?;
            if !p.peek_word("if") {
                return Ok(then);
            }
            p.at += 1;
            let cond = p.or()?;
            if !p.peek_word("else") {
                return Err("`x if c` needs an `else`".to_owned());
            }
            p.at += 1;
            let otherwise = p.ternary()?;
            Ok(Expr::If(
                Box::new(then),
                Box::new(cond),
                Box::new(otherwise),
            ))
        })
    }

    fn or(&mut self) -> Result<Expr, String> {
        let mut e = self.and()?;
        let outer = self.depth;
        while self.peek_word("or") {
            self.at += 1;
            self.deeper()?;
            e = Expr::Or(Box::new(e), Box::new(self.and()?));
        }
        self.depth = outer;
        Ok(e)
    }

    fn and(&mut self) -> Result<Expr, String> {
        let mut e = self.not()?;
        let outer = self.depth;
        while self.peek_word("and") {
            self.at += 1;
            self.deeper()?;
            e = Expr::And(Box::new(e), Box::new(self.not()?));
        }
        self.depth = outer;
        Ok(e)
    }

    fn not(&mut self) -> Result<Expr, String> {
        if self.peek_word("not") {
            self.at += 1;
            return self.nest(|p| Ok(Expr::Not(Box::new(p.not()?))));
        }
        self.comparison()
    }

    fn comparison(&mut self) -> Result<Expr, String> {
        let first = self.sum()?;
        let outer = self.depth;
        let mut rest = Vec::new();
        loop {
            let op = match self.toks.get(self.at) {
                Some(Tok::Op("==")) => CmpOp::Eq,
                Some(Tok::Op("!=")) => CmpOp::Ne,
                Some(Tok::Op("<")) => CmpOp::Lt,
                Some(Tok::Op("<=")) => CmpOp::Le,
                Some(Tok::Op(">")) => CmpOp::Gt,
                Some(Tok::Op(">=")) => CmpOp::Ge,
                _ => break,
            };
            self.at += 1;
            self.deeper()?;
            rest.push((op, self.sum()?));
        }
        self.depth = outer;
        Ok(if rest.is_empty() {
            first
        } else {
            Expr::Cmp(Box::new(first), rest)
        })
    }

    fn sum(&mut self) -> Result<Expr, String> {
        let mut e = self.term()?;
        let outer = self.depth;
        loop {
            let op = if self.peek_op("+") {
                BinOp::Add
            } else if self.peek_op("-") {
                BinOp::Sub
            } else {
                self.depth = outer;
                return Ok(e);
            };
            self.at += 1;
            self.deeper()?;
            e = Expr::Bin(op, Box::new(e), Box::new(self.term()?));
        }
    }

    fn term(&mut self) -> Result<Expr, String> {
        let mut e = self.unary()?;
        let outer = self.depth;
        loop {
            let op = match self.toks.get(self.at) {
                Some(Tok::Op("*")) => BinOp::Mul,
                Some(Tok::Op("/")) => BinOp::Div,
                Some(Tok::Op("//")) => BinOp::FloorDiv,
                Some(Tok::Op("%")) => BinOp::Mod,
                _ => {
                    self.depth = outer;
                    return Ok(e);
                }
            };
            self.at += 1;
            self.deeper()?;
            e = Expr::Bin(op, Box::new(e), Box::new(self.unary()?));
        }
    }

    fn unary(&mut self) -> Result<Expr, String> {
        if self.peek_op("-") {
            self.at += 1;
            return self.nest(|p| Ok(Expr::Neg(Box::new(p.unary()?))));
        }
        if self.peek_op("+") {
            self.at += 1;
            return self.nest(|p| Ok(Expr::Pos(Box::new(p.unary()?))));
        }
        self.power()
    }

    /// `a ** b`, right-associative, binding tighter than a unary minus on its left.
    fn power(&mut self) -> Result<Expr, String> {
        let base = self.primary()?;
        if self.peek_op("**") {
            self.at += 1;
            let exp = self.nest(Parser::unary)?;
            return Ok(Expr::Bin(BinOp::Pow, Box::new(base), Box::new(exp)));
        }
        Ok(base)
    }

    fn primary(&mut self) -> Result<Expr, String> {
        let Some(tok) = self.toks.get(self.at).cloned() else {
            return Err("the expression ends too early".to_owned());
        };
        self.at += 1;
        match tok {
            Tok::Num(v) => Ok(Expr::Lit(v)),
            Tok::Str(s) => Ok(Expr::Lit(Value::Str(s))),
            Tok::Op("(") => {
                let e = self.nest(Parser::ternary)?;
                if self.peek_op(",") {
                    return Err("tuples are not supported in expressions".to_owned());
                }
                self.expect_op(")")?;
                Ok(e)
            }
            Tok::Name(n) => self.name(n),
            Tok::Op(o) => Err(format!("unexpected {o:?} in the expression")),
        }
    }

    /// A name, dotted names, and a call of it.
    fn name(&mut self, first: String) -> Result<Expr, String> {
        if REFUSED_WORDS.contains(&first.as_str()) {
            return Err(format!("`{first}` is not supported in expressions"));
        }
        match first.as_str() {
            "True" => return Ok(Expr::Lit(Value::Bool(true))),
            "False" => return Ok(Expr::Lit(Value::Bool(false))),
            _ => {}
        }
        let mut name = first;
        while self.peek_op(".") {
            self.at += 1;
            match self.toks.get(self.at) {
                Some(Tok::Name(n)) => {
                    name.push('.');
                    name.push_str(n);
                    self.at += 1;
                }
                _ => return Err(format!("a name must follow {name}.")),
            }
        }
        if !self.peek_op("(") {
            return Ok(Expr::Name(name));
        }
        self.at += 1;
        let mut args = Vec::new();
        while !self.peek_op(")") {
            args.push(self.nest(Parser::ternary)?);
            if !self.peek_op(",") {
                break;
            }
            self.at += 1;
        }
        self.expect_op(")")?;
        Ok(Expr::Call(name, args))
    }
}

#[cfg(test)]
mod tests {
    use super::{BinOp, Expr, parse};
    use crate::urdf::xacro::value::Value;

    #[test]
    fn precedence_is_python_s() {
        let e = parse("-2**2").unwrap();
        assert!(matches!(e, Expr::Neg(b) if matches!(*b, Expr::Bin(BinOp::Pow, ..))));
        assert!(matches!(parse("1+2*3").unwrap(), Expr::Bin(BinOp::Add, ..)));
        assert_eq!(parse("'a b'").unwrap(), Expr::Lit(Value::Str("a b".into())));
        assert!(
            matches!(parse("math.sin(x)").unwrap(), Expr::Call(n, a) if n == "math.sin" && a.len() == 1)
        );
    }

    #[test]
    fn refuses_what_it_does_not_evaluate_by_name() {
        for (text, word) in [
            ("[1, 2][0]", "lists"),
            ("{'a': 1}", "dictionaries"),
            ("lambda x: x", "lambda"),
            ("1 | 2", "bitwise"),
            ("(1, 2)", "tuples"),
            ("x if y", "else"),
            ("1 +", "ends"),
            ("'open", "not closed"),
        ] {
            let err = parse(text).unwrap_err();
            assert!(err.contains(word), "{text}: {err}");
        }
        let deep = format!("{}1{}", "(".repeat(200), ")".repeat(200));
        assert!(parse(&deep).unwrap_err().contains("deeper"));
        let long = vec!["1"; 500].join("+");
        assert!(parse(&long).unwrap_err().contains("deeper"));
        assert!(parse(&vec!["1"; 50].join("+")).is_ok());
    }
}
