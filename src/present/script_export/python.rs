//! The Python (python-control 0.10) cross-check script: `template.py` with the scenario filled in.

use crate::present::format::round_trip;

/// The script from `template` for the config text `json` (with every key) and, for a random road,
/// its samples.
pub fn script(template: &str, json: &str, samples: Option<&[f64]>) -> String {
    let road = match samples {
        None => "None".to_string(),
        Some(z) => {
            let mut out = String::with_capacity(z.len() * 24 + 2);
            out.push('[');
            for (k, v) in z.iter().enumerate() {
                if k > 0 {
                    out.push_str(if k % 8 == 0 { ",\n    " } else { ", " });
                }
                out.push_str(&round_trip(*v));
            }
            out.push(']');
            out
        }
    };
    super::fill_both(template, json.trim_end(), &road)
}
