//! Robot files held in memory: what the xacro expander and the MJCF reader read their
//! includes from where there is no file system (see [`MemoryFiles`]).

use std::collections::BTreeMap;
use std::path::{Component, Path};

/// Robot files held in memory (a folder or a zip handed to a browser page, where there is no
/// file system): what [`crate::urdf::expand_xacro_in`] and [`crate::mjcf::mjcf_to_urdf_in`]
/// read their includes from.
///
/// A set's paths are `/`-separated and relative to its root (`pkg/urdf/robot.urdf.xacro`);
/// inside an expansion the root is `/`, so `$(find pkg)` and `$(dirname)` give absolute
/// paths such as `/pkg` (a mesh written `file://$(find pkg)/meshes/a.stl` becomes
/// `file:///pkg/meshes/a.stl`, which names `pkg/meshes/a.stl` in the set).
///
/// ```
/// use std::collections::BTreeMap;
/// use lv5150_kin::urdf::{UrdfOptions, expand_xacro_in};
///
/// let mut files = BTreeMap::new();
/// files.insert("arm/robot.urdf.xacro".to_owned(), br#"<robot name="r"
///     xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:include filename="parts.xacro"/>
///     <xacro:part n="a"/></robot>"#.to_vec());
/// files.insert("arm/parts.xacro".to_owned(), br#"<robot
///     xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:macro name="part" params="n">
///     <link name="${n}"/></xacro:macro></robot>"#.to_vec());
/// let urdf = expand_xacro_in(&files, "arm/robot.urdf.xacro", &UrdfOptions::default())?;
/// assert!(urdf.contains(r#"<link name="a"/>"#));
/// # Ok::<(), lv5150_kin::ModelError>(())
/// ```
pub trait MemoryFiles {
    /// The bytes of the file at `path` (`/`-separated, relative to the set's root), if the
    /// set holds it.
    fn file(&self, path: &str) -> Option<&[u8]>;

    /// Every file's path in the set.
    fn paths(&self) -> Vec<&str>;
}

impl MemoryFiles for BTreeMap<String, Vec<u8>> {
    fn file(&self, path: &str) -> Option<&[u8]> {
        self.get(path).map(Vec::as_slice)
    }

    fn paths(&self) -> Vec<&str> {
        self.keys().map(String::as_str).collect()
    }
}

/// The set's path of an absolute path inside an expansion (`/a/./b/../c` is `a/c`); `None`
/// for the root itself. `..` at the root stays at the root.
pub(crate) fn key(path: &Path) -> Option<String> {
    let mut parts: Vec<String> = Vec::new();
    for c in path.components() {
        match c {
            Component::Normal(p) => parts.push(p.to_string_lossy().into_owned()),
            Component::ParentDir => {
                parts.pop();
            }
            Component::CurDir | Component::RootDir | Component::Prefix(_) => {}
        }
    }
    (!parts.is_empty()).then(|| parts.join("/"))
}

/// `$(find package)` in a set: the folder named `package` that holds a `package.xml`
/// (nearest the root first), else an ancestor of the file at `top` named `package`, else any
/// folder of the set named `package` (nearest the root first); as an absolute path.
pub(crate) fn find_package(
    files: &dyn MemoryFiles,
    top: Option<&str>,
    package: &str,
) -> Option<String> {
    let named = |dir: &str| dir.rsplit('/').next() == Some(package);
    let mut folders: Vec<String> = Vec::new();
    let mut manifests: Vec<String> = Vec::new();
    for p in files.paths() {
        let mut dir = p;
        while let Some((parent, _)) = dir.rsplit_once('/') {
            dir = parent;
            if named(dir) {
                folders.push(dir.to_owned());
                if p.strip_prefix(dir) == Some("/package.xml") {
                    manifests.push(dir.to_owned());
                }
            }
        }
    }
    let nearest = |v: &mut Vec<String>| {
        v.sort_by_key(|d| (d.matches('/').count(), d.clone()));
        v.first().cloned()
    };
    let ancestor = top.and_then(|t| {
        let mut dir = t;
        while let Some((parent, _)) = dir.rsplit_once('/') {
            dir = parent;
            if named(dir) {
                return Some(dir.to_owned());
            }
        }
        None
    });
    nearest(&mut manifests)
        .or(ancestor)
        .or_else(|| nearest(&mut folders))
        .map(|d| format!("/{d}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(paths: &[&str]) -> BTreeMap<String, Vec<u8>> {
        paths
            .iter()
            .map(|p| ((*p).to_owned(), Vec::new()))
            .collect()
    }

    #[test]
    fn keys_are_set_paths() {
        assert_eq!(key(Path::new("/a/./b/../c")).as_deref(), Some("a/c"));
        assert_eq!(key(Path::new("/../../x")).as_deref(), Some("x"));
        assert_eq!(key(Path::new("/")), None);
    }

    #[test]
    fn a_package_is_found_by_its_manifest_then_by_its_name() {
        let s = set(&[
            "zip/other/mypkg/x.stl",
            "zip/src/mypkg/package.xml",
            "zip/src/mypkg/urdf/r.xacro",
        ]);
        assert_eq!(
            find_package(&s, Some("zip/other/mypkg/r.xacro"), "mypkg").as_deref(),
            Some("/zip/src/mypkg")
        );
        let s = set(&["robots/mypkg/urdf/r.xacro", "a/b/mypkg/m.stl"]);
        assert_eq!(
            find_package(&s, Some("robots/mypkg/urdf/r.xacro"), "mypkg").as_deref(),
            Some("/robots/mypkg")
        );
        assert_eq!(
            find_package(&s, None, "mypkg").as_deref(),
            Some("/robots/mypkg")
        );
        assert_eq!(find_package(&s, None, "nothing"), None);
    }
}
