//! `xacro:include` and `$(find pkg)`, inside named roots only: the top file's folder, its
//! ancestors that are ROS packages, the package search folders of [`UrdfOptions`]
//! (and `ROS_PACKAGE_PATH` when allowed), and the packages `$(find)` resolved; a package is
//! found as `package://` meshes are. An include may not leave them (no `..` past a root,
//! no symbolic link out), and must be a regular file of at most [`MAX_BYTES`].
//!
//! [`UrdfOptions`]: crate::urdf::UrdfOptions

use std::path::{Path, PathBuf};
use std::rc::Rc;

use super::expand::Expander;
use super::node::{Element, Node, parse};
use super::{Fail, MAX_INCLUDE_DEPTH};
use crate::urdf::MAX_BYTES;
use crate::urdf::memory::{self, MemoryFiles};
use crate::urdf::mesh::MeshRoots;

/// Where includes may come from.
pub(crate) struct Roots<'f> {
    /// Finds packages as `package://` meshes are found.
    pub packages: MeshRoots,
    /// Canonical folders an included file must be inside.
    pub allowed: Vec<PathBuf>,
    /// Files in memory, read instead of the file system (any of them may be included), and
    /// the top file's path in them.
    pub memory: Option<(&'f dyn MemoryFiles, String)>,
}

impl Roots<'_> {
    /// The roots of a top file in `dir` (or text resolved against `dir`) with the package
    /// search folders `search`.
    pub(crate) fn new(dir: Option<PathBuf>, search: Vec<PathBuf>) -> Self {
        let mut allowed: Vec<PathBuf> = search
            .iter()
            .filter_map(|p| p.canonicalize().ok())
            .collect();
        if let Some(d) = dir.as_ref().and_then(|d| d.canonicalize().ok()) {
            for a in d.ancestors().skip(1) {
                if a.join("package.xml").is_file() {
                    allowed.push(a.to_path_buf());
                }
            }
            allowed.push(d);
        }
        Roots {
            packages: MeshRoots {
                base_dir: dir,
                search,
            },
            allowed,
            memory: None,
        }
    }

    /// `$(find package)`: the package's folder, which becomes a root.
    pub(crate) fn find(&mut self, package: &str) -> Result<String, String> {
        if package.is_empty() || package.contains(['/', '\\']) || package == ".." {
            return Err(format!("$(find {package}): not a package name"));
        }
        if let Some((files, top)) = &self.memory {
            return memory::find_package(*files, Some(top), package).ok_or_else(|| {
                format!(
                    "$(find {package}): no folder {package:?} among the files given (with a package.xml, or holding the file)"
                )
            });
        }
        let found = self
            .packages
            .package_roots(package)
            .into_iter()
            .find_map(|p| p.canonicalize().ok().filter(|p| p.is_dir()));
        let Some(dir) = found else {
            return Err(format!(
                "$(find {package}): no package {package:?} below the file's folder, in its ROS package ancestors or in the package paths"
            ));
        };
        if !self.allowed.contains(&dir) {
            self.allowed.push(dir.clone());
        }
        Ok(dir.display().to_string())
    }

    /// Whether an optional include's file is there.
    fn exists(&self, path: &Path) -> bool {
        match &self.memory {
            Some((files, _)) => memory::key(path).is_some_and(|k| files.file(&k).is_some()),
            None => path.exists(),
        }
    }

    /// Reads the file at `path` in the files in memory.
    fn read_memory(files: &dyn MemoryFiles, path: &Path) -> Result<(String, PathBuf), String> {
        let key = memory::key(path).unwrap_or_default();
        let bytes = files
            .file(&key)
            .ok_or_else(|| format!("{key}: not among the files given"))?;
        if bytes.len() as u64 > MAX_BYTES {
            return Err(format!(
                "{key} has {} bytes, more than the {MAX_BYTES} accepted",
                bytes.len()
            ));
        }
        let text = std::str::from_utf8(bytes).map_err(|e| format!("{key}: not UTF-8: {e}"))?;
        Ok((text.to_owned(), Path::new("/").join(&key)))
    }

    /// Reads the file at `path` when it is inside a root.
    fn read(&self, path: &Path) -> Result<(String, PathBuf), String> {
        if let Some((files, _)) = &self.memory {
            return Self::read_memory(*files, path);
        }
        let outside = || {
            format!(
                "{} is outside the folders includes may come from (the file's folder, its ROS package, the package paths)",
                path.display()
            )
        };
        // Checked as written (`..` taken back) before the file system is asked, then as
        // the real path (symbolic links followed).
        if !self.inside(&lexical(path)) {
            return Err(outside());
        }
        let real = path
            .canonicalize()
            .map_err(|e| format!("cannot open {}: {e}", path.display()))?;
        if !self.inside(&real) {
            return Err(outside());
        }
        let meta = std::fs::metadata(&real).map_err(|e| e.to_string())?;
        if !meta.is_file() {
            return Err(format!("{} is not a regular file", path.display()));
        }
        if meta.len() > MAX_BYTES {
            return Err(format!(
                "{} has {} bytes, more than the {MAX_BYTES} accepted",
                path.display(),
                meta.len()
            ));
        }
        let text = std::fs::read_to_string(&real)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        Ok((text, real))
    }
}

impl Roots<'_> {
    fn inside(&self, path: &Path) -> bool {
        self.allowed.iter().any(|r| path.starts_with(r))
    }
}

/// `path` with `.` dropped and `..` taking back the component before it.
fn lexical(path: &Path) -> PathBuf {
    use std::path::Component;
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            other => out.push(other.as_os_str()),
        }
    }
    out
}

impl Expander<'_> {
    /// `xacro:include filename="..." [optional="true"]`: the file's root element's
    /// children, evaluated here (its properties and macros join the current table).
    pub(crate) fn include(&mut self, e: &Element, out: &mut Vec<Node>) -> Result<(), Fail> {
        let fail = |r: String| Fail::new("xacro:include", r);
        if e.attr("ns").is_some() {
            return Err(fail("namespaced includes (ns=) are not supported".into()));
        }
        let spec = e
            .attr("filename")
            .ok_or_else(|| fail("needs a filename".into()))?
            .to_owned();
        let optional = match e.attr("optional") {
            Some(o) => {
                let v = self.eval_text(o)?;
                super::value::condition(&v).unwrap_or(false)
            }
            None => false,
        };
        let name = self.eval_text(&spec)?.to_text();
        if name.contains(['*', '?', '[']) {
            return Err(fail(format!(
                "{name:?}: wildcard includes are not supported"
            )));
        }
        if self.files.len() >= MAX_INCLUDE_DEPTH {
            return Err(fail(format!(
                "includes nest deeper than {MAX_INCLUDE_DEPTH}"
            )));
        }
        let path = Path::new(&name);
        let path = if path.is_absolute() {
            path.to_path_buf()
        } else {
            let here = self
                .files
                .last()
                .and_then(|f| f.parent())
                .map(Path::to_path_buf);
            match here.or_else(|| self.roots.packages.base_dir.clone()) {
                Some(dir) => dir.join(path),
                None => {
                    return Err(fail(format!(
                        "{name:?}: a relative include in text without a folder"
                    )));
                }
            }
        };
        if optional && !self.roots.exists(&path) {
            return Ok(());
        }
        let (text, real) = self.roots.read(&path).map_err(fail)?;
        if self.files.contains(&real) {
            return Err(fail(format!("{} includes itself", path.display())));
        }
        let label: Rc<str> = Rc::from(real.display().to_string());
        let root = parse(&text, &label)?;
        self.files.push(real);
        let r = self.eval_element(root);
        self.files.pop();
        out.extend(r?.children);
        Ok(())
    }
}
