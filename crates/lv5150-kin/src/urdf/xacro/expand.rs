//! The expansion itself, in document order as ROS's xacro does it: each element's
//! attributes, then its children, xacro's elements handled where they stand
//! (`property`, `macro`, `arg`, `if`, `unless`, `include`, `insert_block`, `element`,
//! `attribute`, `call`, and macro calls).

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::rc::Rc;

use super::eval::{Names, eval};
use super::expr::parse;
use super::include::Roots;
use super::node::{Element, Node};
use super::scope::{Entry, MAX_LAZY_DEPTH, Scopes};
use super::text::{Piece, join, pieces};
use super::value::{Value, condition};
use super::{Fail, MAX_STEPS};

/// The state of one expansion.
pub(crate) struct Expander<'f> {
    pub scopes: Scopes,
    /// The substitution arguments: the caller's, then `xacro:arg` defaults.
    pub args: BTreeMap<String, String>,
    /// The files being read, the outermost first (canonical paths; empty for text).
    pub files: Vec<PathBuf>,
    pub roots: Roots<'f>,
    /// Elements processed so far (bounded by [`MAX_STEPS`]).
    pub steps: u64,
    /// Macro calls in progress.
    pub macro_depth: usize,
    /// Lazy properties being evaluated.
    pub lazy_depth: usize,
    /// Elements being evaluated inside each other (through macro bodies too).
    pub nesting: usize,
}

/// The deepest nesting of elements being evaluated, macro bodies and blocks included (the
/// stack a hostile file could otherwise exhaust).
pub(crate) const MAX_NESTING: usize = 256;

/// The property names of an expression, looked up from table `scope`.
struct Lookup<'x, 'f> {
    x: &'x mut Expander<'f>,
    scope: usize,
}

impl Names for Lookup<'_, '_> {
    fn property(&mut self, name: &str) -> Result<Option<Value>, String> {
        self.x.resolve(self.scope, name)
    }
}

impl Expander<'_> {
    /// The value of property `name` seen from table `from`, evaluating it if it is lazy.
    pub(crate) fn resolve(&mut self, from: usize, name: &str) -> Result<Option<Value>, String> {
        let Some(at) = self.scopes.holder(from, name) else {
            return Ok(None);
        };
        let text = match self.scopes.stack[at].vars.get(name) {
            Some(Entry::Value(v)) => return Ok(Some(v.clone())),
            Some(Entry::Block(_)) => return Err(format!("{name} is a block, not a value")),
            Some(Entry::Resolving) => {
                return Err(format!(
                    "the property {name} is defined by itself (circular)"
                ));
            }
            Some(Entry::Lazy(t)) => t.clone(),
            None => return Ok(None),
        };
        if self.lazy_depth >= MAX_LAZY_DEPTH {
            return Err(format!(
                "evaluating {name} needs a chain of more than {MAX_LAZY_DEPTH} properties"
            ));
        }
        self.scopes.stack[at]
            .vars
            .insert(name.to_owned(), Entry::Resolving);
        self.lazy_depth += 1;
        let r = self.eval_text_in(&text, at);
        self.lazy_depth -= 1;
        let value = match r {
            Ok(v) => v,
            Err(e) => {
                let message = format!("in property {name} = {text:?}: {e}");
                self.scopes.stack[at]
                    .vars
                    .insert(name.to_owned(), Entry::Lazy(text));
                return Err(message);
            }
        };
        let value = match value {
            Value::Str(s) => Value::literal(&s),
            v => v,
        };
        self.scopes.stack[at]
            .vars
            .insert(name.to_owned(), Entry::Value(value.clone()));
        Ok(Some(value))
    }

    /// `text` with its substitutions, seen from the innermost table.
    pub(crate) fn eval_text(&mut self, text: &str) -> Result<Value, Fail> {
        let top = self.scopes.top();
        self.eval_text_in(text, top).map_err(|reason| Fail {
            construct: bounded(text),
            reason,
            loc: None,
        })
    }

    /// `text` with its substitutions, seen from table `scope`.
    fn eval_text_in(&mut self, text: &str, scope: usize) -> Result<Value, String> {
        if !text.contains('$') {
            return Ok(Value::Str(text.to_owned()));
        }
        let mut values = Vec::new();
        for piece in pieces(text)? {
            values.push(match piece {
                Piece::Text(t) => Value::Str(t.to_owned()),
                Piece::Expr(e) => {
                    let inner = self.eval_text_in(e, scope)?.to_text();
                    let tree = parse(&inner).map_err(|r| format!("in ${{{inner}}}: {r}"))?;
                    let mut names = Lookup { x: self, scope };
                    eval(&tree, &mut names).map_err(|r| format!("in ${{{inner}}}: {r}"))?
                }
                Piece::Extension(e) => {
                    let inner = self.eval_text_in(e, scope)?.to_text();
                    Value::Str(self.extension(&inner)?)
                }
            });
        }
        let joined = join(values);
        if let Value::Str(s) = &joined
            && s.len() > super::eval::MAX_STRING
        {
            return Err("the text grows past a mebibyte".to_owned());
        }
        Ok(joined)
    }

    /// `$(command args)`: `arg`, `find`, `dirname`, `optenv` (its default: the environment
    /// is never read); `env`, `eval`, `cwd` and others are refused.
    fn extension(&mut self, inner: &str) -> Result<String, String> {
        let mut words = inner.split_whitespace();
        let command = words.next().unwrap_or("");
        let rest: Vec<&str> = words.collect();
        match (command, rest.as_slice()) {
            ("arg", [name]) => self.args.get(*name).cloned().ok_or_else(|| {
                format!(
                    "the argument {name:?} is not given and has no <xacro:arg> default (before this use)"
                )
            }),
            ("find", [package]) => self.roots.find(package),
            ("dirname", []) => Ok(self
                .files
                .last()
                .and_then(|f| f.parent())
                .map(|d| d.display().to_string())
                .ok_or("$(dirname) of text that is no file")?),
            ("optenv", [_, default @ ..]) => Ok(default.join(" ")),
            ("env", _) => Err(
                "$(env ...) is refused: the environment is never read; give the value as a xacro argument"
                    .to_owned(),
            ),
            ("arg" | "find" | "dirname" | "optenv", _) => {
                Err(format!("$({inner}): wrong number of arguments"))
            }
            _ => Err(format!(
                "$({command} ...) is not supported (only arg, find, dirname and optenv)"
            )),
        }
    }

    /// Counts one step, refused past [`MAX_STEPS`].
    pub(crate) fn step(&mut self) -> Result<(), Fail> {
        self.steps += 1;
        if self.steps > MAX_STEPS {
            return Err(Fail::new(
                "expansion",
                format!(
                    "the expansion takes more than {MAX_STEPS} steps (macros calling each other too often?)"
                ),
            ));
        }
        Ok(())
    }

    /// Evaluates an element: its attributes (dropping `xacro:` ones and the xacro
    /// namespace declaration), then its children.
    pub(crate) fn eval_element(&mut self, e: Element) -> Result<Element, Fail> {
        self.step()?;
        if self.nesting >= MAX_NESTING {
            return Err(Fail::new(
                &e.name,
                format!("elements and macro bodies nest deeper than {MAX_NESTING}"),
            ));
        }
        self.nesting += 1;
        let r = self.eval_element_inner(e);
        self.nesting -= 1;
        r
    }

    fn eval_element_inner(&mut self, mut e: Element) -> Result<Element, Fail> {
        let loc = e.loc.clone();
        let attrs = std::mem::take(&mut e.attrs);
        for (name, value) in attrs {
            if name.starts_with("xacro:") || (name.starts_with("xmlns") && value.contains("xacro"))
            {
                continue;
            }
            let v = self.eval_text(&value).map_err(|f| f.within(&loc))?;
            e.attrs.push((name, v.to_text()));
        }
        let children = std::mem::take(&mut e.children);
        e.children = self.eval_children(children, &mut e.attrs)?;
        Ok(e)
    }

    /// Evaluates children in order; `parent_attrs` receives `xacro:attribute`s.
    pub(crate) fn eval_children(
        &mut self,
        children: Vec<Node>,
        parent_attrs: &mut Vec<(String, String)>,
    ) -> Result<Vec<Node>, Fail> {
        let mut out = Vec::with_capacity(children.len());
        for child in children {
            match child {
                Node::Text(t) => {
                    let v = self.eval_text(&t)?;
                    out.push(Node::Text(v.to_text()));
                }
                Node::Element(e) => {
                    let loc = e.loc.clone();
                    self.eval_child(e, &mut out, parent_attrs)
                        .map_err(|f| f.within(&loc))?;
                }
            }
        }
        Ok(out)
    }

    /// One child element, its result appended to `out`.
    fn eval_child(
        &mut self,
        e: Element,
        out: &mut Vec<Node>,
        parent_attrs: &mut Vec<(String, String)>,
    ) -> Result<(), Fail> {
        let Some(local) = e.name.strip_prefix("xacro:").map(str::to_owned) else {
            out.push(Node::Element(self.eval_element(e)?));
            return Ok(());
        };
        let construct = |r: String| Fail::new(&format!("xacro:{local}"), r);
        match local.as_str() {
            "property" => self.grab_property(e),
            "macro" => self.grab_macro(e),
            "arg" => self.arg(&e),
            "if" | "unless" => self.condition(e, local == "if", out),
            "insert_block" => self.insert_block(&e, out),
            "include" => self.include(&e, out),
            "element" => {
                let name = e
                    .attr("xacro:name")
                    .ok_or_else(|| construct("needs xacro:name".into()))?
                    .to_owned();
                let name = self.eval_text(&name)?.to_text();
                if !is_xml_name(&name) {
                    return Err(construct(format!("{name:?} is not an element name")));
                }
                let mut renamed = e;
                renamed.name = name;
                renamed.attrs.retain(|(k, _)| k != "xacro:name");
                self.eval_child(renamed, out, parent_attrs)
            }
            "attribute" => self.attribute(&e, parent_attrs),
            "call" => {
                let m = e
                    .attr("macro")
                    .ok_or_else(|| construct("needs a macro".into()))?
                    .to_owned();
                let m = self.eval_text(&m)?.to_text();
                let mut call = e;
                call.attrs.retain(|(k, _)| k != "macro");
                self.call_macro(&m, call, out)
            }
            name => self.call_macro(name, e, out),
        }
    }

    /// `xacro:arg name default`: the default, unless the caller gave the argument.
    fn arg(&mut self, e: &Element) -> Result<(), Fail> {
        let (Some(name), Some(default)) = (e.attr("name"), e.attr("default")) else {
            return Err(Fail::new("xacro:arg", "needs a name and a default".into()));
        };
        let name = self.eval_text(name)?.to_text();
        if !self.args.contains_key(&name) {
            let d = self.eval_text(default)?.to_text();
            self.args.insert(name, d);
        }
        Ok(())
    }

    /// `xacro:if` (`keep_when` true) or `xacro:unless`: the children, when kept.
    fn condition(&mut self, e: Element, keep_when: bool, out: &mut Vec<Node>) -> Result<(), Fail> {
        let construct = if keep_when {
            "xacro:if"
        } else {
            "xacro:unless"
        };
        let Some(cond) = e.attr("value") else {
            return Err(Fail::new(construct, "needs a value".into()));
        };
        let v = self.eval_text(cond)?;
        let Some(truth) = condition(&v) else {
            return Err(Fail::new(
                construct,
                format!("the condition {cond:?} is {:?}, not a boolean", v.to_text()),
            ));
        };
        if truth == keep_when {
            let body = self.eval_element(e)?;
            out.extend(body.children);
        }
        Ok(())
    }

    /// `xacro:attribute name value`: set on the element it stands in.
    fn attribute(
        &mut self,
        e: &Element,
        parent_attrs: &mut Vec<(String, String)>,
    ) -> Result<(), Fail> {
        let (Some(n), Some(v)) = (e.attr("name"), e.attr("value")) else {
            return Err(Fail::new(
                "xacro:attribute",
                "needs a name and a value".into(),
            ));
        };
        let name = self.eval_text(n)?.to_text();
        let value = self.eval_text(v)?.to_text();
        if !is_xml_name(&name) {
            return Err(Fail::new(
                "xacro:attribute",
                format!("{name:?} is not an attribute name"),
            ));
        }
        match parent_attrs.iter_mut().find(|(k, _)| *k == name) {
            Some(slot) => slot.1 = value,
            None => parent_attrs.push((name, value)),
        }
        Ok(())
    }

    /// `xacro:insert_block name="n"`: a `**n` block's children or a `*n` block itself,
    /// evaluated here.
    fn insert_block(&mut self, e: &Element, out: &mut Vec<Node>) -> Result<(), Fail> {
        let name = e
            .attr("name")
            .ok_or_else(|| Fail::new("xacro:insert_block", "needs a name".into()))?;
        if let Some(block) = self.scopes.block(&format!("**{name}")) {
            let b = self.eval_element((*block).clone())?;
            out.extend(b.children);
        } else if let Some(block) = self.scopes.block(&format!("*{name}")) {
            out.push(Node::Element(self.eval_element((*block).clone())?));
        } else {
            return Err(Fail::new(
                "xacro:insert_block",
                format!("no block named {name:?} is in scope"),
            ));
        }
        Ok(())
    }

    /// `xacro:property`: a value (lazy unless `lazy_eval="false"` or a `scope`), a default,
    /// a block, or `remove`.
    fn grab_property(&mut self, e: Element) -> Result<(), Fail> {
        let fail = |r: String| Fail::new("xacro:property", r);
        let name = e.attr("name").ok_or_else(|| fail("needs a name".into()))?;
        let name = self.eval_text(name)?.to_text();
        if !is_identifier(&name) || name.starts_with("__") {
            return Err(fail(format!("{name:?} is not a valid property name")));
        }
        let flag = |x: &mut Self, attr: &str, default: &str| -> Result<bool, Fail> {
            let text = e.attr(attr).unwrap_or(default).to_owned();
            let v = x.eval_text(&text)?;
            condition(&v).ok_or_else(|| fail(format!("{attr}={text:?} is not a boolean")))
        };
        let remove = flag(self, "remove", "false")?;
        let mut lazy = flag(self, "lazy_eval", "true")?;
        let (value, default) = (e.attr("value"), e.attr("default"));
        if usize::from(value.is_some()) + usize::from(default.is_some()) + usize::from(remove) > 1 {
            return Err(fail("value, default and remove exclude each other".into()));
        }
        let top = self.scopes.top();
        if remove {
            for s in &mut self.scopes.stack {
                s.vars.remove(&name);
            }
            return Ok(());
        }
        let value = match (value, default) {
            (_, Some(_)) if self.scopes.holder(top, &name).is_some() => return Ok(()),
            (Some(v), _) | (None, Some(v)) => Some(v.to_owned()),
            (None, None) => None,
        };
        let target = match e.attr("scope") {
            Some("global") => {
                lazy = false;
                0
            }
            Some("parent") if top == 0 => return Ok(()), // xacro warns and drops it
            Some("parent") => {
                lazy = false;
                top - 1
            }
            _ => top,
        };
        match value {
            None => {
                self.scopes.stack[target]
                    .vars
                    .insert(format!("**{name}"), Entry::Block(Rc::new(e)));
            }
            Some(text) => {
                let v = if lazy {
                    Value::Str(text)
                } else {
                    self.eval_text(&text)?
                };
                self.scopes.set(target, &name, v, lazy);
            }
        }
        Ok(())
    }
}

/// `text` cut for a message.
pub(crate) fn bounded(text: &str) -> String {
    let cut: String = text.chars().take(120).collect();
    if cut.len() < text.len() {
        format!("{cut}…")
    } else {
        cut
    }
}

/// Whether `name` is a Python identifier (and no keyword), as property names must be.
pub(crate) fn is_identifier(name: &str) -> bool {
    const KEYWORDS: [&str; 35] = [
        "False", "None", "True", "and", "as", "assert", "async", "await", "break", "class",
        "continue", "def", "del", "elif", "else", "except", "finally", "for", "from", "global",
        "if", "import", "in", "is", "lambda", "nonlocal", "not", "or", "pass", "raise", "return",
        "try", "while", "with", "yield",
    ];
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_alphabetic() || c == '_')
        && chars.all(|c| c.is_alphanumeric() || c == '_')
        && !KEYWORDS.contains(&name)
}

/// Whether `name` is an XML name as xacro checks it.
fn is_xml_name(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_alphabetic() || c == '_' || c == ':')
        && chars.all(|c| c.is_alphanumeric() || matches!(c, '_' | '.' | ':' | '-'))
}
