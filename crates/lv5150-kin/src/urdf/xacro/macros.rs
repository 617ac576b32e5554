//! Macros: their definition (`xacro:macro name params`, with `p:=default`, `p:=^`,
//! `p:=^|default`, `*block` and `**content` parameters) and their calls, as ROS's xacro
//! expands them: arguments evaluated in the caller's scope, blocks taken from the call's
//! child elements in order, the body evaluated in a new table above the caller's.

use std::rc::Rc;

use super::expand::{Expander, is_identifier};
use super::node::{Element, Node};
use super::scope::{Entry, Macro, Param, Scope};
use super::{Fail, MAX_MACRO_DEPTH};

/// Splits a `params` attribute into parameters.
pub(crate) fn parse_params(spec: &str) -> Result<Vec<Param>, String> {
    let mut out = Vec::new();
    let mut rest = spec.trim_start();
    while !rest.is_empty() {
        let name_end = rest
            .find(|c: char| c.is_whitespace() || c == ':' || c == '=')
            .unwrap_or(rest.len());
        let name = &rest[..name_end];
        let after = rest[name_end..].trim_start();
        let assign = after
            .strip_prefix(":=")
            .or_else(|| after.strip_prefix('='))
            .filter(|_| !name.is_empty());
        let Some(mut value) = assign.map(str::trim_start) else {
            if name.is_empty() {
                return Err(format!("cannot read the parameters {spec:?}"));
            }
            out.push(Param {
                name: name.to_owned(),
                forward: false,
                default: None,
                has_spec: false,
            });
            rest = after;
            continue;
        };
        let forward = value.starts_with('^');
        if forward {
            value = value[1..].strip_prefix('|').unwrap_or(&value[1..]);
        }
        let (default, tail) = default_text(value);
        out.push(Param {
            name: name.to_owned(),
            forward,
            default: (!default.is_empty()).then(|| default.to_owned()),
            has_spec: true,
        });
        rest = tail.trim_start();
    }
    Ok(out)
}

/// The default at the start of `s` and what follows: `${...}` or `$(...)` up to a closing
/// bracket followed by a space or the end, else a run of quoted or unspaced text.
fn default_text(s: &str) -> (&str, &str) {
    for (open, close) in [("${", '}'), ("$(", ')')] {
        if s.starts_with(open) {
            for (k, c) in s.char_indices() {
                if c == close && s[k + 1..].chars().next().is_none_or(char::is_whitespace) {
                    return (&s[..=k], &s[k + 1..]);
                }
            }
        }
    }
    let mut end = 0;
    let mut quote = None;
    for (k, c) in s.char_indices() {
        match quote {
            Some(q) if c == q => quote = None,
            None if c == '\'' || c == '"' => quote = Some(c),
            None if c.is_whitespace() => break,
            _ => {}
        }
        end = k + c.len_utf8();
    }
    (&s[..end], &s[end..])
}

impl Expander<'_> {
    /// `xacro:macro`: stored in the innermost table.
    pub(crate) fn grab_macro(&mut self, e: Element) -> Result<(), Fail> {
        let fail = |r: String| Fail::new("xacro:macro", r);
        let name = e.attr("name").ok_or_else(|| fail("needs a name".into()))?;
        let name = name.strip_prefix("xacro:").unwrap_or(name).to_owned();
        if name == "call" || name.contains('.') || name.is_empty() {
            return Err(fail(format!("{name:?} cannot name a macro")));
        }
        let params = parse_params(e.attr("params").unwrap_or("")).map_err(fail)?;
        for p in &params {
            let bare = p.name.trim_start_matches('*');
            if !is_identifier(bare) || p.name.starts_with("***") {
                return Err(fail(format!("{:?} is not a parameter name", p.name)));
            }
        }
        let top = self.scopes.top();
        self.scopes.stack[top].macros.insert(
            name.clone(),
            Rc::new(Macro {
                name,
                params,
                body: Rc::new(e),
            }),
        );
        Ok(())
    }

    /// A call of the macro `name` (the element `call`), its expansion appended to `out`.
    pub(crate) fn call_macro(
        &mut self,
        name: &str,
        call: Element,
        out: &mut Vec<Node>,
    ) -> Result<(), Fail> {
        let Some(m) = self.scopes.macro_named(name) else {
            return Err(Fail::new(
                &format!("xacro:{name}"),
                format!(
                    "no macro {name:?} is defined here, and it is no construct this xacro reader knows"
                ),
            ));
        };
        let construct = format!("xacro:{name}");
        if self.macro_depth >= MAX_MACRO_DEPTH {
            return Err(Fail::new(
                &construct,
                format!("macros call each other deeper than {MAX_MACRO_DEPTH}"),
            ));
        }
        let scope = self.bind(&m, call, &construct)?;
        self.scopes.stack.push(scope);
        self.macro_depth += 1;
        let body = self.eval_element((*m.body).clone());
        self.macro_depth -= 1;
        self.scopes.stack.pop();
        out.extend(body?.children);
        Ok(())
    }

    /// The table of a call: its arguments, blocks and defaults.
    fn bind(&mut self, m: &Macro, call: Element, construct: &str) -> Result<Scope, Fail> {
        let fail = |r: String| Fail::new(construct, r);
        let mut scope = Scope::default();
        let mut left: Vec<&Param> = m.params.iter().collect();
        for (k, v) in &call.attrs {
            let Some(i) = left
                .iter()
                .position(|p| p.name == *k && !k.starts_with('*'))
            else {
                return Err(fail(format!(
                    "{k:?} is not a parameter of macro {:?} (or given twice)",
                    m.name
                )));
            };
            left.remove(i);
            let value = self.eval_text(v)?;
            put(&mut scope, k, value);
        }
        // The blocks are evaluated in the caller's scope, then taken in order.
        let mut holder = call;
        holder.attrs.clear();
        let evaluated = self.eval_element(holder)?;
        let mut blocks = evaluated.elements();
        for p in left.iter().filter(|p| p.name.starts_with('*')) {
            let Some(b) = blocks.next() else {
                return Err(fail(format!("not enough blocks: {:?} is missing", p.name)));
            };
            scope
                .vars
                .insert(p.name.clone(), Entry::Block(Rc::new(b.clone())));
        }
        if let Some(extra) = blocks.next() {
            return Err(fail(format!("the block <{}> is not used", extra.name)));
        }
        let mut missing = Vec::new();
        for p in left.iter().filter(|p| !p.name.starts_with('*')) {
            let top = self.scopes.top();
            let forwarded = if p.forward {
                self.resolve(top, &p.name).map_err(fail)?
            } else {
                None
            };
            let value = match (forwarded, &p.default) {
                (Some(v), _) => v,
                (None, Some(d)) => self.eval_text(d)?,
                (None, None) => {
                    missing.push(p.name.clone());
                    continue;
                }
            };
            put(&mut scope, &p.name, value);
        }
        if !missing.is_empty() {
            return Err(fail(format!(
                "parameters not given: {}",
                missing.join(", ")
            )));
        }
        Ok(scope)
    }
}

/// Sets a parameter as xacro does (`_setitem`, not lazy).
fn put(scope: &mut Scope, name: &str, value: super::value::Value) {
    use super::value::Value;
    let v = match value {
        Value::Str(s) => Value::literal(&s),
        v => v,
    };
    scope.vars.insert(name.to_owned(), Entry::Value(v));
}

#[cfg(test)]
mod tests {
    use super::parse_params;

    #[test]
    fn reads_parameters_as_xacro_does() {
        let p = parse_params("a b:=1 *origin **content c:=^ d:=^|2.5 e:='x y' f:=${a * 2} g:=")
            .unwrap();
        let names: Vec<_> = p.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(
            names,
            ["a", "b", "*origin", "**content", "c", "d", "e", "f", "g"]
        );
        assert_eq!(p[1].default.as_deref(), Some("1"));
        assert!(p[4].forward && p[4].default.is_none());
        assert!(p[5].forward && p[5].default.as_deref() == Some("2.5"));
        assert_eq!(p[6].default.as_deref(), Some("'x y'"));
        assert_eq!(p[7].default.as_deref(), Some("${a * 2}"));
        assert!(p[8].has_spec && p[8].default.is_none());
    }
}
