//! `<default>` classes: each class's attributes per element kind (`joint`, `geom`, `site`,
//! ...), inherited from the enclosing class, and an element's attributes resolved through
//! its `class` (or the nearest `childclass` above it, else `main`).

use std::collections::HashMap;

use super::xml::{El, Fail};

/// Attributes of one element kind.
pub(crate) type Attrs = Vec<(String, String)>;

/// The classes: name → element kind → attributes (inheritance applied).
#[derive(Debug, Default)]
pub(crate) struct Defaults {
    classes: HashMap<String, HashMap<String, Attrs>>,
}

fn overlay(base: &Attrs, top: &[(String, String)]) -> Attrs {
    let mut out = base.clone();
    for (k, v) in top {
        match out.iter_mut().find(|(n, _)| n == k) {
            Some(slot) => slot.1.clone_from(v),
            None => out.push((k.clone(), v.clone())),
        }
    }
    out
}

impl Defaults {
    /// The classes of every `<default>` under `root` (the `<mujoco>` element).
    pub(crate) fn read(root: &El) -> Result<Self, Fail> {
        let mut d = Defaults::default();
        d.classes.insert("main".to_owned(), HashMap::new());
        for el in root.children.iter().filter(|c| c.name == "default") {
            d.class(el, None)?;
        }
        Ok(d)
    }

    fn class(&mut self, el: &El, parent: Option<&str>) -> Result<(), Fail> {
        let name = match (el.attr("class"), parent) {
            (Some(c), _) => c.to_owned(),
            (None, None) => "main".to_owned(),
            (None, Some(_)) => return Err(el.fail("a nested <default> needs a class")),
        };
        if parent.is_some() && self.classes.contains_key(&name) {
            return Err(el.fail(format!("the class {name:?} is defined twice")));
        }
        let mut kinds = parent
            .and_then(|p| self.classes.get(p).cloned())
            .unwrap_or_else(|| self.classes.get(&name).cloned().unwrap_or_default());
        for c in el.children.iter().filter(|c| c.name != "default") {
            let base = kinds.get(&c.name).cloned().unwrap_or_default();
            kinds.insert(c.name.clone(), overlay(&base, &c.attrs));
        }
        self.classes.insert(name.clone(), kinds);
        for c in el.children.iter().filter(|c| c.name == "default") {
            self.class(c, Some(&name))?;
        }
        Ok(())
    }

    /// The attributes of `el`: its class's defaults for its kind, overlaid by its own.
    /// `childclass` is the class in force from the bodies above.
    pub(crate) fn resolve(&self, el: &El, childclass: &str) -> Result<Attrs, Fail> {
        let class = el.attr("class").unwrap_or(childclass);
        let Some(kinds) = self.classes.get(class) else {
            return Err(el.fail(format!("no default class {class:?}")));
        };
        let base = kinds.get(&el.name).cloned().unwrap_or_default();
        Ok(overlay(&base, &el.attrs))
    }

    /// Whether `class` is defined.
    pub(crate) fn has(&self, class: &str) -> bool {
        self.classes.contains_key(class)
    }
}

/// The value of `k` in `attrs`.
pub(crate) fn get<'a>(attrs: &'a Attrs, k: &str) -> Option<&'a str> {
    attrs.iter().find(|(n, _)| n == k).map(|(_, v)| v.as_str())
}
