//! Sets `cfg(lv5150_repo_docs)` when the crate is built inside the lv5150 repository, where
//! the workspace's guides (`README.md`, `docs/urdf.md`, `docs/rust.md`) sit beside it: their
//! Rust examples then run as this crate's doctests (`src/lib.rs`). A packaged copy of the
//! crate (`cargo package`, a registry) has no such files and leaves those doctests out.

use std::path::Path;

fn main() {
    println!("cargo::rustc-check-cfg=cfg(lv5150_repo_docs)");
    println!("cargo::rerun-if-changed=build.rs");
    let Some(dir) = std::env::var_os("CARGO_MANIFEST_DIR") else {
        return;
    };
    let root = Path::new(&dir).join("../..");
    let guides = ["README.md", "docs/urdf.md", "docs/rust.md"];
    if guides.iter().all(|g| root.join(g).is_file()) {
        println!("cargo::rustc-cfg=lv5150_repo_docs");
    }
}
