//! The shipped training configs (`train/configs/*.toml`), embedded: one table, read by
//! [`super::TrainConfig::load`] when a shipped path does not exist where it runs.

/// The repository path of the default configuration.
pub const DEFAULT_CONFIG: &str = "train/configs/ppo.toml";

/// Every shipped config as `(repository path, text)`, the default first.
pub const SHIPPED_CONFIGS: [(&str, &str); 6] = [
    (DEFAULT_CONFIG, include_str!("../../configs/ppo.toml")),
    (
        "train/configs/ppo-passive.toml",
        include_str!("../../configs/ppo-passive.toml"),
    ),
    (
        "train/configs/ppo-full-car.toml",
        include_str!("../../configs/ppo-full-car.toml"),
    ),
    (
        "train/configs/emulator.toml",
        include_str!("../../configs/emulator.toml"),
    ),
    (
        "train/configs/emulator-paper.toml",
        include_str!("../../configs/emulator-paper.toml"),
    ),
    (
        "train/configs/emulator-classic.toml",
        include_str!("../../configs/emulator-classic.toml"),
    ),
];

/// The text of the default configuration ([`DEFAULT_CONFIG`]).
pub fn default_config() -> &'static str {
    SHIPPED_CONFIGS[0].1
}

/// The embedded text of the shipped config at repository path `path`.
pub fn shipped_config(path: &str) -> Option<&'static str> {
    SHIPPED_CONFIGS
        .iter()
        .find(|(p, _)| *p == path)
        .map(|(_, text)| *text)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_file_in_train_configs_is_embedded_as_it_is() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs");
        let mut files = Vec::new();
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap().to_str().unwrap().to_string();
            let text = std::fs::read_to_string(&path).unwrap();
            let shipped = format!("train/configs/{name}");
            assert_eq!(shipped_config(&shipped), Some(text.as_str()), "{shipped}");
            files.push(shipped);
        }
        files.sort();
        let mut embedded: Vec<String> =
            SHIPPED_CONFIGS.iter().map(|(p, _)| p.to_string()).collect();
        embedded.sort();
        assert_eq!(
            files, embedded,
            "the table holds the shipped files and nothing else"
        );
        assert_eq!(shipped_config(DEFAULT_CONFIG), Some(default_config()));
    }
}
