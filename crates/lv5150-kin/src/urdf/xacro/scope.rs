//! The tables of properties and macros: one for the document, one more for each macro
//! call (xacro scopes dynamically: a macro's body sees its caller's names), and the lazy
//! evaluation of a property where it was defined, at its first use.

use std::collections::HashMap;
use std::rc::Rc;

use super::node::Element;
use super::value::Value;

/// The deepest chain of properties evaluated to evaluate one.
pub(crate) const MAX_LAZY_DEPTH: usize = 100;

/// A property.
#[derive(Debug, Clone)]
pub(crate) enum Entry {
    /// A value.
    Value(Value),
    /// Text evaluated at its first use (xacro's lazy properties).
    Lazy(String),
    /// Being evaluated (a use now is a circular definition).
    Resolving,
    /// A block: a macro's `*param` (the element) or `**param`, or a property block (their
    /// children).
    Block(Rc<Element>),
}

/// A macro parameter: its name (with `*` or `**` for blocks), whether `^` takes it from the
/// caller's scope, and its default text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Param {
    pub name: String,
    pub forward: bool,
    pub default: Option<String>,
    /// Whether a default was written at all (`name:=`), even an empty one.
    pub has_spec: bool,
}

/// A macro: its parameters in order and its body (the `xacro:macro` element).
#[derive(Debug)]
pub(crate) struct Macro {
    pub name: String,
    pub params: Vec<Param>,
    pub body: Rc<Element>,
}

/// One table.
#[derive(Debug, Default)]
pub(crate) struct Scope {
    pub vars: HashMap<String, Entry>,
    pub macros: HashMap<String, Rc<Macro>>,
}

/// The stack of tables, the document's first.
#[derive(Debug)]
pub(crate) struct Scopes {
    pub stack: Vec<Scope>,
}

impl Scopes {
    pub(crate) fn new() -> Self {
        Scopes {
            stack: vec![Scope::default()],
        }
    }

    /// The innermost table's index.
    pub(crate) fn top(&self) -> usize {
        self.stack.len() - 1
    }

    /// The table holding `name`, looking from table `from` outwards.
    pub(crate) fn holder(&self, from: usize, name: &str) -> Option<usize> {
        (0..=from.min(self.top()))
            .rev()
            .find(|&i| self.stack[i].vars.contains_key(name))
    }

    /// The macro `name` seen from the innermost table.
    pub(crate) fn macro_named(&self, name: &str) -> Option<Rc<Macro>> {
        self.stack
            .iter()
            .rev()
            .find_map(|s| s.macros.get(name).cloned())
    }

    /// Sets `name` in table `at` as xacro's `_setitem` does: text is read as a literal
    /// (number, boolean, quoted string) and, when `lazy` and still text, evaluated at
    /// first use.
    pub(crate) fn set(&mut self, at: usize, name: &str, value: Value, lazy: bool) {
        let entry = match value {
            Value::Str(s) => match Value::literal(&s) {
                Value::Str(text) if lazy => Entry::Lazy(text),
                v => Entry::Value(v),
            },
            v => Entry::Value(v),
        };
        self.stack[at].vars.insert(name.to_owned(), entry);
    }

    /// The block `name` (`*name` or `**name` as stored) seen from the innermost table.
    pub(crate) fn block(&self, key: &str) -> Option<Rc<Element>> {
        let at = self.holder(self.top(), key)?;
        match self.stack[at].vars.get(key) {
            Some(Entry::Block(b)) => Some(b.clone()),
            _ => None,
        }
    }
}
