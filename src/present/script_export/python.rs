//! The Python (python-control 0.10) cross-check script: `template.py` with the scenario filled in.

/// The script from `template` for the config text `json` (with every key) and, for a random road,
/// its samples.
pub fn script(template: &str, json: &str, samples: Option<&[f64]>) -> String {
    let road = match samples {
        None => "None".to_string(),
        Some(z) => super::number_list(z, ", ", ",\n    "),
    };
    super::fill_both(template, json.trim_end(), &road)
}
