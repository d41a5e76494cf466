//! The files the repository ships — `checkpoints/` (trained policies) and `train/configs/` —
//! found from any directory: a relative path under one of them that does not exist from the
//! working directory is looked up in the checkout hisrl was built from.
use std::path::{Path, PathBuf};

/// The checkout hisrl was built from (this crate's parent directory).
pub fn checkout() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// The shipped directories a relative path may name.
pub const SHIPPED_DIRS: [&str; 2] = ["checkpoints", "train/configs"];

/// `path` itself when it exists (or is absolute, or names nothing shipped); else the file of
/// that name in the checkout, when there is one.
pub fn shipped_path(path: &Path) -> PathBuf {
    if path.is_absolute() || path.exists() {
        return path.to_path_buf();
    }
    let shipped = SHIPPED_DIRS.iter().any(|d| {
        path.strip_prefix(d)
            .is_ok_and(|rest| rest.components().next().is_some())
    });
    let there = checkout().join(path);
    if shipped && there.exists() {
        there
    } else {
        path.to_path_buf()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_files_are_found_from_anywhere_and_nothing_else_is() {
        let p = shipped_path(Path::new("checkpoints/ppo-default/policy.json"));
        assert!(p.is_file(), "{p:?}");
        let c = shipped_path(Path::new("train/configs/emulator-paper.toml"));
        assert!(c.is_file(), "{c:?}");
        // a user's own relative path outside the shipped directories stays as given
        let user = Path::new("out/train/checkpoints/mine");
        assert_eq!(shipped_path(user), user);
        assert_eq!(
            shipped_path(Path::new("checkpoints/no-such-run")),
            Path::new("checkpoints/no-such-run")
        );
    }
}
