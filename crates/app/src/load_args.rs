//! The options of every command that loads a scene's model: how much memory its textures may
//! take and whether its files may name paths outside the scene folder.

use anyhow::{bail, Result};
use scene::LoadOptions;

/// Scene-loading options shared by `info`, `render`, `view`, `illuminate` and `horizon`.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct LoadArgs {
    /// Memory all textures of the scene may take together, decoded (RGBA): a size such as
    /// `512M`, `2G` or `1.5G` (a plain number is MiB). Past it the largest textures are
    /// downscaled. Default: a quarter of the machine's memory.
    #[arg(long, value_name = "SIZE")]
    pub texture_budget: Option<String>,
    /// Read files that scenery3d.ini, `mtllib` or `map_*` name outside the scene folder
    /// (absolute paths, `..` above it); refused by default, since scenes are shared.
    #[arg(long)]
    pub allow_outside_paths: bool,
}

impl LoadArgs {
    /// The loader's options.
    pub fn options(&self) -> Result<LoadOptions> {
        let mut o = LoadOptions { allow_outside_paths: self.allow_outside_paths, ..Default::default() };
        if let Some(s) = &self.texture_budget {
            o.texture_limits.budget_bytes = parse_size(s)?;
        }
        Ok(o)
    }
}

/// `512M`, `2G`, `1.5g`, `300k`, `4096` (MiB) → bytes (binary units).
fn parse_size(s: &str) -> Result<u64> {
    let t = s.trim();
    let (num, unit) = match t.char_indices().find(|(_, c)| c.is_ascii_alphabetic()) {
        Some((i, _)) => (&t[..i], t[i..].to_ascii_lowercase()),
        None => (t, "m".to_string()),
    };
    let mult: f64 = match unit.trim_end_matches("ib").trim_end_matches('b') {
        "k" => 1024.0,
        "m" => 1024.0 * 1024.0,
        "g" => 1024.0 * 1024.0 * 1024.0,
        "t" => 1024.0f64.powi(4),
        _ => bail!("--texture-budget {s}: the unit must be K, M, G or T (e.g. 512M, 2G)"),
    };
    match num.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok((v * mult) as u64),
        _ => bail!("--texture-budget {s}: expected a positive size such as 512M or 2G"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes() {
        assert_eq!(parse_size("512M").ok(), Some(512 << 20));
        assert_eq!(parse_size("2G").ok(), Some(2 << 30));
        assert_eq!(parse_size("1.5GiB").ok(), Some(3 << 29));
        assert_eq!(parse_size("100").ok(), Some(100 << 20));
        assert!(parse_size("-1G").is_err() && parse_size("3X").is_err() && parse_size("G").is_err());
    }
}
