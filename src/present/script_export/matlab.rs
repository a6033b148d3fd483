//! The MATLAB (Control System Toolbox) cross-check script: `template.m` with the scenario filled in.

/// The script from `template` for the config text `json` (with every key) and, for a random road,
/// its samples.
pub fn script(template: &str, json: &str, samples: Option<&[f64]>) -> String {
    // The config as a cell array of char rows, one per JSON line (a quote doubled).
    let lines: Vec<String> = json
        .trim_end()
        .split('\n')
        .map(|l| format!("    '{}'", l.replace('\'', "''")))
        .collect();
    let road = match samples {
        None => "[]".to_string(),
        Some(z) => super::number_list(z, " ", " ...\n    "),
    };
    super::fill_both(template, &lines.join(", ...\n"), &road)
}
