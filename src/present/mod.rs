//! Pure presentation, tested natively: number formats, exports, the page's controls, permalinks, view
//! models (the extra views, the trade-off map, the pole loci), the page's markup, ids and figures, the
//! report and the charts. No web types: the page
//! (`web`) and the CLI sit on top.

pub mod benchmarks;
pub mod chart_ids;
pub mod chart_key;
pub mod chart_summary;
pub mod charts;
pub mod controls;
pub mod cost_panel;
pub mod element_ids;
pub mod export;
pub mod figure_keys;
pub mod figures;
pub mod format;
pub mod hardware_controls;
pub mod hardware_export;
pub mod hardware_figures;
pub mod lessons;
pub mod markup;
pub mod markup_patch;
pub mod permalink;
pub mod pole_locus;
pub mod report;
pub mod resolve;
pub mod script_export;
pub mod tradeoff_map;
pub mod tuning;
pub mod view_model;
