//! Resolving mesh references (`package://NAME/...` and relative paths) to files, inside the
//! allowed roots only. urdf-rs' `expand_package_path` is never called: it runs `rospack`
//! and panics without ROS.

use std::path::{Component, Path, PathBuf};

use crate::ModelError;

/// Where mesh references may resolve to.
pub(crate) struct MeshRoots<'a> {
    pub file: &'a str,
    /// The URDF's folder: relative paths resolve here, `package://` looks here and upwards.
    pub base_dir: Option<PathBuf>,
    /// The caller's search path, then `ROS_PACKAGE_PATH`: folders holding packages (or
    /// packages themselves).
    pub search: Vec<PathBuf>,
}

impl MeshRoots<'_> {
    fn refuse(&self, link: &str, mesh: &str, condition: impl Into<String>) -> ModelError {
        ModelError::UrdfMeshOutsideRoots {
            file: self.file.to_owned(),
            link: link.to_owned(),
            mesh: mesh.to_owned(),
            condition: condition.into(),
        }
    }

    /// Checks that `rel` is a plain relative path that stays where it is joined.
    fn check_relative(&self, link: &str, mesh: &str, rel: &str) -> Result<(), ModelError> {
        let p = Path::new(rel);
        if rel.is_empty() || p.components().next().is_none() {
            return Err(self.refuse(link, mesh, "the path is empty"));
        }
        if rel.contains('\\') {
            return Err(self.refuse(link, mesh, "backslashes are not accepted in mesh paths"));
        }
        for c in p.components() {
            match c {
                Component::Normal(_) | Component::CurDir => {}
                Component::ParentDir => {
                    return Err(self.refuse(link, mesh, "the path climbs out with '..'"));
                }
                Component::RootDir | Component::Prefix(_) => {
                    return Err(self.refuse(link, mesh, "absolute paths are not accepted"));
                }
            }
        }
        Ok(())
    }

    /// `root/rel` when it is a file whose real path (symbolic links followed) is in `root`.
    fn inside(
        &self,
        link: &str,
        mesh: &str,
        root: &Path,
        rel: &str,
    ) -> Result<Option<PathBuf>, ModelError> {
        let candidate = root.join(rel);
        if !candidate.is_file() {
            return Ok(None);
        }
        let (Ok(root_real), Ok(file_real)) = (root.canonicalize(), candidate.canonicalize()) else {
            return Ok(None);
        };
        if file_real.starts_with(&root_real) {
            Ok(Some(file_real))
        } else {
            Err(self.refuse(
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

    /// The file a mesh reference of `link` names.
    pub(crate) fn resolve(&self, link: &str, mesh: &str) -> Result<PathBuf, ModelError> {
        let mut searched = Vec::new();
        if let Some(rest) = mesh.strip_prefix("package://") {
            let (package, rel) = rest.split_once('/').unwrap_or((rest, ""));
            if package.is_empty() || package == "." || package == ".." || package.contains('\\') {
                return Err(self.refuse(link, mesh, "the package name is empty or not a name"));
            }
            self.check_relative(link, mesh, rel)?;
            let mut packages: Vec<PathBuf> = Vec::new();
            if let Some(base) = &self.base_dir {
                for a in base.ancestors() {
                    if a.file_name().is_some_and(|n| n == package) {
                        packages.push(a.to_path_buf());
                    }
                    packages.push(a.join(package));
                }
            }
            for p in &self.search {
                if p.file_name().is_some_and(|n| n == package) {
                    packages.push(p.clone());
                }
                packages.push(p.join(package));
            }
            for root in packages {
                if let Some(found) = self.inside(link, mesh, &root, rel)? {
                    return Ok(found);
                }
                searched.push(root.join(rel).display().to_string());
            }
        } else if mesh.starts_with("file://") {
            return Err(self.refuse(link, mesh, "absolute file:// references are not accepted"));
        } else if mesh.contains("://") {
            return Err(self.refuse(
                link,
                mesh,
                "only package:// references and relative paths are accepted",
            ));
        } else {
            self.check_relative(link, mesh, mesh)?;
            if let Some(base) = &self.base_dir {
                if let Some(found) = self.inside(link, mesh, base, mesh)? {
                    return Ok(found);
                }
                searched.push(base.join(mesh).display().to_string());
            }
        }
        Err(ModelError::UrdfMeshNotFound {
            file: self.file.to_owned(),
            link: link.to_owned(),
            mesh: mesh.to_owned(),
            searched,
        })
    }
}
