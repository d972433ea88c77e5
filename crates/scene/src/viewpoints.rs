//! `viewpoints.ini`: a scene's stored views, in Stellarium's `[StoredViews]` array format
//! (`size = N`, then `i/label`, `i/description`, `i/position = E,N,H,eye`,
//! `i/view_fov = az,alt,fov`, optional `i/JD`, with i from 1 to N).

use crate::diag::{Diagnostic, Warnings};
use crate::ini::Ini;
use crate::number::parse_f64_str;

/// One stored view.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Viewpoint {
    /// Short name shown in lists.
    pub label: String,
    /// Longer text (HTML allowed).
    pub description: String,
    /// Grid E, N and H of the observer's feet (metres), as Stellarium stores them.
    pub grid_position: [f64; 3],
    /// Eye height above the feet, metres.
    pub eye_height: f64,
    /// View azimuth (true, degrees from north through east), altitude (degrees) and field of
    /// view (degrees).
    pub az_alt_fov: [f64; 3],
    /// Julian date (UT) that belongs to the view, if the view stores one.
    pub jd: Option<f64>,
}

/// Reads the `[StoredViews]` array of a parsed `viewpoints.ini`. Entries with unusable values
/// are skipped with a warning naming the line.
pub fn parse_viewpoints(ini: &Ini, warnings: &mut Warnings) -> Vec<Viewpoint> {
    let Some(section) = ini.section("StoredViews") else {
        warnings.push(Diagnostic::warning(&ini.file, None, None, "no [StoredViews] section; no viewpoints read"));
        return Vec::new();
    };
    let declared = section.get("size").and_then(|e| e.value.trim().parse::<usize>().ok());
    // Count the indices present, so a wrong `size` loses nothing.
    let mut max_index = 0usize;
    for e in &section.entries {
        if let Some((i, _)) = e.key.split_once('/') {
            if let Ok(i) = i.trim().parse::<usize>() {
                max_index = max_index.max(i);
            }
        }
    }
    let n = declared.unwrap_or(max_index).max(max_index).min(10_000);
    if declared.is_some_and(|d| d != max_index) {
        if let Some(e) = section.get("size") {
            warnings.push(Diagnostic::warning(
                &ini.file,
                Some(e.line),
                Some(e.value_col),
                format!("size = {} but entries up to {max_index} are present; all present entries are read", e.value),
            ));
        }
    }
    let mut out = Vec::new();
    for i in 1..=n {
        let get = |k: &str| section.get(&format!("{i}/{k}"));
        let Some(pos) = get("position") else {
            continue;
        };
        let parse_list = |e: &crate::ini::Entry, count: usize, warnings: &mut Warnings| -> Option<Vec<f64>> {
            let parts: Vec<&str> = e.value.split(',').collect();
            let vals: Result<Vec<f64>, _> = parts.iter().map(|p| parse_f64_str(p)).collect();
            match vals {
                Ok(v) if v.len() == count => Some(v),
                _ => {
                    warnings.push(Diagnostic::warning(
                        &ini.file,
                        Some(e.line),
                        Some(e.value_col),
                        format!(
                            "`{}` is not {count} comma-separated numbers; view {i} skipped",
                            crate::diag::quote(&e.value)
                        ),
                    ));
                    None
                }
            }
        };
        let Some(p) = parse_list(pos, 4, warnings) else { continue };
        let vf = match get("view_fov") {
            Some(e) => match parse_list(e, 3, warnings) {
                Some(v) => [v[0], v[1], v[2]],
                None => continue,
            },
            None => [0.0, 0.0, 60.0],
        };
        let jd = get("JD").and_then(|e| match parse_f64_str(&e.value) {
            Ok(v) => Some(v),
            Err(err) => {
                warnings.push(Diagnostic::warning(
                    &ini.file,
                    Some(e.line),
                    Some(e.value_col),
                    format!("JD: {}; the view keeps no date", err.describe(e.value.as_bytes())),
                ));
                None
            }
        });
        out.push(Viewpoint {
            label: get("label").map(|e| e.value.clone()).unwrap_or_else(|| format!("View {i}")),
            description: get("description").map(|e| e.value.clone()).unwrap_or_default(),
            grid_position: [p[0], p[1], p[2]],
            eye_height: p[3],
            az_alt_fov: vf,
            jd,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_stellarium_layout() {
        let text = "[StoredViews]\nsize = 2\n1/label = Start\n1/position = 593160.60,5333358.00,327.23,1.52\n1/view_fov = 62.0,24.4,83\n2/label=B\n2/position=1,2,3\n2/view_fov=1,2,3\n3/label=C\n3/position=1,2,3,4\n3/JD=2451545.0\n";
        let mut w = Warnings::default();
        let ini = Ini::parse("viewpoints.ini", text.as_bytes(), &mut w);
        let v = parse_viewpoints(&ini, &mut w);
        assert_eq!(v.len(), 2, "view 2 is malformed, view 3 is beyond size but present");
        assert_eq!(v[0].label, "Start");
        assert_eq!(v[0].grid_position, [593160.60, 5333358.00, 327.23]);
        assert_eq!(v[0].eye_height, 1.52);
        assert_eq!(v[0].az_alt_fov, [62.0, 24.4, 83.0]);
        assert_eq!(v[1].label, "C");
        assert_eq!(v[1].jd, Some(2451545.0));
        let s = w.to_strings().join("\n");
        assert!(s.contains("viewpoints.ini:7:12: `1,2,3` is not 4 comma-separated numbers; view 2 skipped"), "{s}");
    }
}
