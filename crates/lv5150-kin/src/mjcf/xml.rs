//! The MJCF file as a tree: elements with their attributes and line, `<include file>`
//! replaced by the included file's children (inside the model's folder, bounded), read by
//! roxmltree (no DTD).

use std::path::{Path, PathBuf};
use std::rc::Rc;

use crate::urdf::{MAX_BYTES, MAX_DEPTH, MAX_ELEMENTS, MemoryFiles};

/// The deepest nesting of `<include>`s.
pub const MAX_INCLUDE_DEPTH: usize = 16;

/// An element.
#[derive(Debug, Clone)]
pub(crate) struct El {
    pub name: String,
    pub attrs: Vec<(String, String)>,
    pub children: Vec<El>,
    pub file: Rc<str>,
    pub line: u32,
}

/// A failure: the file, the line, the element, why.
#[derive(Debug, Clone)]
pub(crate) struct Fail {
    pub file: String,
    pub line: u32,
    pub element: String,
    pub reason: String,
}

impl El {
    pub(crate) fn attr(&self, k: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(n, _)| n == k)
            .map(|(_, v)| v.as_str())
    }

    pub(crate) fn fail(&self, reason: impl Into<String>) -> Fail {
        Fail {
            file: self.file.to_string(),
            line: self.line,
            element: self.name.clone(),
            reason: reason.into(),
        }
    }
}

/// Reads the model at `path` (its folder bounds the includes).
pub(crate) fn read(path: &Path) -> Result<El, Fail> {
    let root_dir = path
        .canonicalize()
        .ok()
        .and_then(|p| p.parent().map(Path::to_path_buf))
        .unwrap_or_default();
    let text = crate::urdf::read_text(path).map_err(|e| Fail {
        file: path.display().to_string(),
        line: 0,
        element: "mujoco".into(),
        reason: e.to_string(),
    })?;
    let label: Rc<str> = Rc::from(path.display().to_string());
    let mut count = 0;
    parse(&text, &label, &root_dir, 0, &mut count, None)
}

/// Reads MJCF text; includes resolve in `dir`.
pub(crate) fn read_str(text: &str, dir: &Path) -> Result<El, Fail> {
    let label: Rc<str> = Rc::from("the MJCF text");
    let mut count = 0;
    parse(text, &label, dir, 0, &mut count, None)
}

/// Reads the model at `path` in a set of files in memory; includes come from the set,
/// inside the model's folder.
pub(crate) fn read_in(files: &dyn MemoryFiles, path: &str) -> Result<El, Fail> {
    let fail = |reason: String| Fail {
        file: path.to_owned(),
        line: 0,
        element: "mujoco".into(),
        reason,
    };
    let (text, _) = text_in(files, &Path::new("/").join(path)).map_err(fail)?;
    let dir = crate::urdf::memory::key(&Path::new("/").join(path))
        .and_then(|k| Path::new("/").join(k).parent().map(Path::to_path_buf))
        .unwrap_or_else(|| PathBuf::from("/"));
    let label: Rc<str> = Rc::from(path);
    let mut count = 0;
    parse(&text, &label, &dir, 0, &mut count, Some(files))
}

/// The text of the set's file at the absolute `path`, and its key.
fn text_in(files: &dyn MemoryFiles, path: &Path) -> Result<(String, String), String> {
    let key = crate::urdf::memory::key(path).unwrap_or_default();
    let bytes = files
        .file(&key)
        .ok_or_else(|| format!("{key}: not among the files given"))?;
    if bytes.len() as u64 > MAX_BYTES {
        return Err(format!("{key:?} is larger than {MAX_BYTES} bytes"));
    }
    let text = std::str::from_utf8(bytes).map_err(|e| format!("{key}: not UTF-8: {e}"))?;
    Ok((text.to_owned(), key))
}

fn parse(
    text: &str,
    file: &Rc<str>,
    dir: &Path,
    depth: usize,
    count: &mut u64,
    memory: Option<&dyn MemoryFiles>,
) -> Result<El, Fail> {
    let options = roxmltree::ParsingOptions {
        allow_dtd: false,
        nodes_limit: u32::try_from(MAX_ELEMENTS * 4).unwrap_or(u32::MAX),
    };
    let doc = roxmltree::Document::parse_with_options(text, options).map_err(|e| Fail {
        file: file.to_string(),
        line: e.pos().row,
        element: "XML".into(),
        reason: e.to_string(),
    })?;
    let cx = Cx {
        doc: &doc,
        file,
        dir,
        depth,
        memory,
    };
    cx.convert(doc.root_element(), 0, count)
}

struct Cx<'a, 'd> {
    doc: &'a roxmltree::Document<'d>,
    file: &'a Rc<str>,
    dir: &'a Path,
    depth: usize,
    memory: Option<&'a dyn MemoryFiles>,
}

impl Cx<'_, '_> {
    fn convert(
        &self,
        n: roxmltree::Node<'_, '_>,
        level: usize,
        count: &mut u64,
    ) -> Result<El, Fail> {
        *count += 1;
        let el = El {
            name: n.tag_name().name().to_owned(),
            attrs: n
                .attributes()
                .map(|a| (a.name().to_owned(), a.value().to_owned()))
                .collect(),
            children: Vec::new(),
            file: self.file.clone(),
            line: self.doc.text_pos_at(n.range().start).row,
        };
        if level > MAX_DEPTH || *count > MAX_ELEMENTS {
            return Err(el.fail(format!(
                "more than {MAX_ELEMENTS} elements or nesting deeper than {MAX_DEPTH}"
            )));
        }
        let mut el = el;
        for c in n.children().filter(roxmltree::Node::is_element) {
            if c.tag_name().name() == "include" {
                let inc = self.convert(c, level + 1, count)?;
                el.children.extend(self.include(&inc, count)?.children);
            } else {
                el.children.push(self.convert(c, level + 1, count)?);
            }
        }
        Ok(el)
    }

    /// The root of the file an `<include file>` names.
    fn include(&self, inc: &El, count: &mut u64) -> Result<El, Fail> {
        let Some(file) = inc.attr("file") else {
            return Err(inc.fail("needs a file"));
        };
        if self.depth >= MAX_INCLUDE_DEPTH {
            return Err(inc.fail(format!("includes nest deeper than {MAX_INCLUDE_DEPTH}")));
        }
        let path: PathBuf = self.dir.join(file);
        if let Some(files) = self.memory {
            let inside = crate::urdf::memory::key(&path)
                .is_some_and(|k| Path::new("/").join(k).starts_with(self.dir));
            if !inside {
                return Err(inc.fail(format!("{file:?} is outside the model's folder")));
            }
            let (text, key) = text_in(files, &path).map_err(|r| inc.fail(r))?;
            let label: Rc<str> = Rc::from(key);
            return parse(&text, &label, self.dir, self.depth + 1, count, self.memory);
        }
        let real = path
            .canonicalize()
            .map_err(|e| inc.fail(format!("cannot open {}: {e}", path.display())))?;
        let root = self
            .dir
            .canonicalize()
            .unwrap_or_else(|_| self.dir.to_path_buf());
        if !real.starts_with(&root) {
            return Err(inc.fail(format!("{file:?} is outside the model's folder")));
        }
        let meta = std::fs::metadata(&real).map_err(|e| inc.fail(e.to_string()))?;
        if !meta.is_file() || meta.len() > MAX_BYTES {
            return Err(inc.fail(format!(
                "{file:?} is not a regular file of at most {MAX_BYTES} bytes"
            )));
        }
        let text = std::fs::read_to_string(&real).map_err(|e| inc.fail(e.to_string()))?;
        let label: Rc<str> = Rc::from(real.display().to_string());
        parse(&text, &label, self.dir, self.depth + 1, count, None)
    }
}
