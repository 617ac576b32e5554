//! Resolving mesh references (`package://NAME/...` and relative paths) to files, inside the
//! allowed roots only. urdf-rs' `expand_package_path` is never called: it runs `rospack`
//! and panics without ROS.

use std::path::{Component, Path, PathBuf};

use crate::error::ModelError;
use crate::error::UrdfError;

/// Where mesh references may resolve to.
pub(crate) struct MeshRoots {
    /// The URDF's folder: relative paths resolve here, `package://` looks below it (and in
    /// ancestors that are ROS packages of the name).
    pub base_dir: Option<PathBuf>,
    /// The caller's search path, then `ROS_PACKAGE_PATH`: folders holding packages (or
    /// packages themselves).
    pub search: Vec<PathBuf>,
}

/// A mesh reference refused, with why.
fn refuse(link: &str, mesh: &str, condition: impl Into<String>) -> ModelError {
    ModelError::from(UrdfError::MeshOutsideRoots {
        link: link.to_owned(),
        mesh: mesh.to_owned(),
        condition: condition.into(),
    })
}

impl MeshRoots {
    /// Checks that `rel` is a plain relative path that stays where it is joined.
    fn check_relative(link: &str, mesh: &str, rel: &str) -> Result<(), ModelError> {
        let p = Path::new(rel);
        if rel.is_empty() || p.components().next().is_none() {
            return Err(refuse(link, mesh, "the path is empty"));
        }
        if rel.contains('\\') {
            return Err(refuse(
                link,
                mesh,
                "backslashes are not accepted in mesh paths",
            ));
        }
        for c in p.components() {
            match c {
                Component::Normal(_) | Component::CurDir => {}
                Component::ParentDir => {
                    return Err(refuse(link, mesh, "the path climbs out with '..'"));
                }
                Component::RootDir | Component::Prefix(_) => {
                    return Err(refuse(link, mesh, "absolute paths are not accepted"));
                }
            }
        }
        Ok(())
    }

    /// `root/rel` when it is a file whose real path (symbolic links followed) is in `root`.
    fn inside(
        link: &str,
        mesh: &str,
        root: &Path,
        rel: &str,
    ) -> Result<Option<PathBuf>, ModelError> {
        let candidate = root.join(rel);
        // Regular files only (a FIFO or a device would block or never end); `metadata`
        // follows symbolic links, which the canonical-path check below then bounds.
        match std::fs::metadata(&candidate) {
            Err(_) => return Ok(None),
            Ok(m) if !m.is_file() => {
                return Err(refuse(
                    link,
                    mesh,
                    "it is not a regular file (a folder, a FIFO or a device)",
                ));
            }
            Ok(_) => {}
        }
        let (Ok(root_real), Ok(file_real)) = (root.canonicalize(), candidate.canonicalize()) else {
            return Ok(None);
        };
        if file_real.starts_with(&root_real) {
            Ok(Some(file_real))
        } else {
            Err(refuse(
                link,
                mesh,
                format!(
                    "it resolves to {} outside its root {} (a symbolic link)",
                    file_real.display(),
                    root_real.display()
                ),
            ))
        }
    }

    /// The folders a `package://NAME/` reference may resolve in, in search order: `NAME`
    /// below the URDF's folder (or that folder itself, when it is the package), the search
    /// folders (each a package or a folder of packages), and an ancestor of the URDF's folder
    /// only when it is a ROS package of that name (a folder `NAME` holding a `package.xml`
    /// whose `<name>` is `NAME`), or holds one. Nothing else is searched.
    pub(crate) fn package_roots(&self, package: &str) -> Vec<PathBuf> {
        let mut roots = Vec::new();
        if let Some(base) = &self.base_dir {
            roots.push(base.join(package));
            if base.file_name().is_some_and(|n| n == package) {
                roots.push(base.clone());
            }
            for a in base.ancestors().skip(1) {
                for candidate in [a.to_path_buf(), a.join(package)] {
                    if candidate.file_name().is_some_and(|n| n == package)
                        && is_ros_package(&candidate, package)
                    {
                        roots.push(candidate);
                    }
                }
            }
        }
        for p in &self.search {
            if p.file_name().is_some_and(|n| n == package) {
                roots.push(p.clone());
            }
            roots.push(p.join(package));
        }
        roots
    }

    /// The file a mesh reference of `link` names.
    pub(crate) fn resolve(&self, link: &str, mesh: &str) -> Result<PathBuf, ModelError> {
        let searched: Vec<PathBuf>;
        let rel;
        if let Some(rest) = mesh.strip_prefix("package://") {
            let (package, r) = rest.split_once('/').unwrap_or((rest, ""));
            if package.is_empty() || package == "." || package == ".." || package.contains('\\') {
                return Err(refuse(
                    link,
                    mesh,
                    "the package name is empty or not a name",
                ));
            }
            Self::check_relative(link, mesh, r)?;
            rel = r;
            searched = self.package_roots(package);
        } else if mesh.starts_with("file://") {
            return Err(refuse(
                link,
                mesh,
                "absolute file:// references are not accepted",
            ));
        } else if mesh.contains("://") {
            return Err(refuse(
                link,
                mesh,
                "only package:// references and relative paths are accepted",
            ));
        } else {
            Self::check_relative(link, mesh, mesh)?;
            rel = mesh;
            searched = self.base_dir.iter().cloned().collect();
        }
        for root in &searched {
            if let Some(found) = Self::inside(link, mesh, root, rel)? {
                return Ok(found);
            }
        }
        Err(ModelError::from(UrdfError::MeshNotFound {
            link: link.to_owned(),
            mesh: mesh.to_owned(),
            searched: searched
                .iter()
                .map(|r| r.join(rel).display().to_string())
                .collect(),
        }))
    }
}

/// Whether `dir/package.xml` exists and names the package `name` (`<name>NAME</name>`).
fn is_ros_package(dir: &Path, name: &str) -> bool {
    let manifest = dir.join("package.xml");
    let Ok(meta) = std::fs::metadata(&manifest) else {
        return false;
    };
    if !meta.is_file() || meta.len() > 1 << 20 {
        return false;
    }
    std::fs::read_to_string(&manifest).is_ok_and(|text| {
        text.split("<name>")
            .nth(1)
            .and_then(|rest| rest.split("</name>").next())
            .is_some_and(|n| n.trim() == name)
    })
}
