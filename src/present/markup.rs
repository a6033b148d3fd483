//! The page's static markup: the shell that the page mounts (header, presets, toolbar, the controls,
//! the view tabs and every chart cell). Pure, so that native tests check it; the page only sets it as
//! the root's `innerHTML`. The canvases come from the one table of [`crate::present::chart_ids`], the
//! other ids the code uses from [`crate::present::element_ids`].
//!
//! Every interpolated value is a key, label or number of the crate, never text from a URL or a file;
//! none has a character that needs escaping in HTML (a test checks it), and the controls escape their
//! own labels with [`crate::present::format::html_escape`].

use crate::core::scenario::Preset;
use crate::core::scenario::Weighting;
use crate::core::{Output, Suspension};
use crate::present::chart_ids::CanvasId;
use crate::present::element_ids::ElementId;
use crate::present::tradeoff_map;
use crate::present::view_model::{PzChoice, View, DEFAULT_SPEED, FREQ_CHOICES, SPEEDS};
use crate::present::{chart_summary, controls};

/// The whole page shell: header (title, presets, legend, toolbar, share and status lines), the
/// controls, the error line, the view tabs, the charts and the figures.
pub fn shell() -> String {
    let presets: String = Preset::ALL
        .iter()
        .map(|p| {
            format!(
                "<button type=\"button\" data-preset=\"{}\">{}</button>",
                p.key(),
                p.title()
            )
        })
        .collect();
    let pz_options: String = Output::PAPER
        .iter()
        .map(|o| format!("<option value=\"{}\">{}</option>", o.key(), o.label()))
        .collect();
    let pz_views: String = PzChoice::ALL
        .iter()
        .map(|c| format!("<option value=\"{}\">{}</option>", c.key(), c.label()))
        .collect();
    let legend: String = Suspension::ALL
        .iter()
        .enumerate()
        .map(|(i, s)| {
            format!(
                "<span class=\"key key-{}\"><i class=\"swatch s{i}\"></i>{}</span>",
                s.key(),
                s.label()
            )
        })
        .collect::<String>()
        + "<span class=\"key key-road\"><i class=\"swatch road\"></i>road zr</span>";
    let time_figures: Vec<String> = CanvasId::TIME.into_iter().map(time_figure).collect();
    format!(
        r#"<header class="top">
  <h1>Sprung <small>active-suspension lab</small></h1>
  <nav class="presets" aria-label="presets">{presets}<button type="button" data-preset="{reset}" data-reset="1">Reset to paper</button>
    <button type="button" id="{tune_pid}" title="tune the PID gains for the least cost on this random road">Tune PID</button><button type="button" id="{tune_cancel}" hidden>Cancel</button><output id="{tune_progress}" data-progress="" aria-live="polite"></output></nav>
  <div class="legend-keys">{legend}</div>
  <nav class="tools" aria-label="share and export">
    <button type="button" data-action="copy-link" title="copy a link to this exact setting">Copy link</button>
    <button type="button" data-action="export" title="download the config as JSON (runs unchanged in the sprung CLI)">Export config</button>
    <button type="button" data-action="import" title="load a config JSON file">Import config</button>
    <input type="file" id="{import_file}" accept="application/json,.json" hidden>
    <button type="button" data-action="csv" title="the time responses, same columns as sprung simulate">Download CSV</button>
    <button type="button" data-action="png" title="each chart as PNG">Download PNG</button>
    <button type="button" data-action="script-python" title="a python-control script that rebuilds this scenario and prints the figures of sprung metrics">Export Python</button>
    <button type="button" data-action="script-matlab" title="a MATLAB script that rebuilds this scenario and prints the figures of sprung metrics">Export MATLAB</button>
  </nav>
  <nav class="modes" aria-label="lessons and projector">
    <button type="button" id="{lessons_toggle}" aria-expanded="false" aria-controls="{lessons}">Lessons</button>
    <button type="button" id="{present_toggle}" aria-pressed="false" title="larger text and lines for a projector">Projector</button>
  </nav>
  <output id="{share}" aria-live="polite"></output>
  <output id="{status}" data-compute-ms="" data-draw-ms="" data-updates="0" aria-live="polite">starting…</output>
</header>
<div class="layout">
  <aside id="{lessons}" class="lessons" aria-label="lessons" tabindex="0" hidden><h2>Lessons</h2><div id="{lessons_list}">Loading the lessons…</div></aside>
  <div class="controls" role="form" aria-label="settings" tabindex="0">{controls}</div>
  <main class="views">
    <div id="{error}" role="alert" aria-live="assertive"></div>
    {tabs}
    <section class="charts" id="{view_panel}" role="tabpanel" aria-label="charts" data-view="{view}">
      {time_figures}
      <figure class="chart pz">
        <div class="pz-bar"><select id="{pz_output}" aria-label="output of the pole-zero map">{pz_options}</select>
          <select id="{pz_view}" aria-label="pole-zero map view">{pz_views}</select>
          <output id="{pole_readout}" aria-live="polite" title="hover or tap a pole"></output></div>
        {poles}
      </figure>
      {extra}
    </section>
    <section class="figures" aria-label="figures" tabindex="0">
      <div id="{badges}" class="badges"></div>
      <div id="{comfort}" class="comfort-row" aria-label="comfort and road holding (ISO 2631-1)"></div>
      <div id="{random_road}" class="road-row" aria-label="stationary random-road figures (ISO 8608)"></div>
      <div id="{hardware}" class="hardware-row" aria-label="hardware: force limit, stroke and tyre contact"></div>
      <table id="{metrics}"></table>
      <section id="{cost_panel}" class="cost-panel" aria-label="cost on a random road"></section>
      <section id="{benchmark}" class="benchmark" aria-label="benchmark against published values"></section>
    </section>
  </main>
</div>"#,
        reset = Preset::Nominal.key(),
        import_file = ElementId::ImportFile.id(),
        share = ElementId::Share.id(),
        status = ElementId::Status.id(),
        error = ElementId::Error.id(),
        pz_output = ElementId::PzOutput.id(),
        pz_view = ElementId::PzView.id(),
        badges = ElementId::Badges.id(),
        comfort = ElementId::Comfort.id(),
        metrics = ElementId::Metrics.id(),
        cost_panel = ElementId::CostPanel.id(),
        tune_pid = ElementId::TunePid.id(),
        tune_cancel = ElementId::TuneCancel.id(),
        tune_progress = ElementId::TuneProgress.id(),
        lessons = ElementId::Lessons.id(),
        lessons_list = ElementId::LessonsList.id(),
        lessons_toggle = ElementId::LessonsToggle.id(),
        present_toggle = ElementId::PresentToggle.id(),
        benchmark = ElementId::Benchmark.id(),
        view_panel = ElementId::ViewPanel.id(),
        random_road = ElementId::RandomRoad.id(),
        hardware = ElementId::Hardware.id(),
        pole_readout = ElementId::PoleReadout.id(),
        controls = controls::markup(),
        tabs = tabs(),
        view = View::default().key(),
        time_figures = time_figures.join("\n      "),
        poles = chart_canvas(CanvasId::Poles),
        extra = extra_charts()
    )
}

/// The view tab bar; the default view's tab is selected.
pub fn tabs() -> String {
    let tabs: String = View::ALL
        .iter()
        .map(|v| {
            format!(
                "<button type=\"button\" role=\"tab\" data-view=\"{k}\" id=\"tab-{k}\" aria-selected=\"{sel}\" aria-controls=\"{panel}\" tabindex=\"{ti}\">{l}</button>",
                k = v.key(),
                l = v.label(),
                sel = *v == View::default(),
                panel = ElementId::ViewPanel.id(),
                ti = if *v == View::default() { 0 } else { -1 }
            )
        })
        .collect();
    format!("<nav class=\"view-tabs\" role=\"tablist\" aria-label=\"views\">{tabs}</nav>")
}

/// The chart cells of the extra views (inside `.charts`, after the pole-zero map): the frequency
/// response, the robustness sweep, the animation with its playback bar and the trade-off map with its
/// two weight selects (for the default weighting; the page rebuilds them when the weighting changes)
/// and its tooltip.
pub fn extra_charts() -> String {
    let freq_options: String = FREQ_CHOICES
        .iter()
        .map(|o| format!("<option value=\"{}\">{}</option>", o.key(), o.label()))
        .chain(std::iter::once(
            "<option value=\"all\">all three (small multiples)</option>".to_string(),
        ))
        .collect();
    let speeds: String = SPEEDS
        .iter()
        .map(|s| {
            format!(
                "<option value=\"{s}\"{sel}>{s}× speed</option>",
                sel = if *s == DEFAULT_SPEED { " selected" } else { "" }
            )
        })
        .collect();
    let (x, y) = tradeoff_map::default_axes(Weighting::default());
    format!(
        r#"<figure class="chart freq"><div class="chart-bar"><select id="{freq_output}" aria-label="output of the frequency response">{freq_options}</select>
  <span class="hint">|G(jω)| from road displacement zr; all suspensions' body acceleration passes through the invariant point ◆</span></div>
  {freq}</figure>
<figure class="chart robust"><div class="chart-bar"><span>Controllers fixed at their nominal design; plant sprung mass varied</span><output id="{robust_progress}" aria-live="polite"></output></div>
  {robust}</figure>
<figure class="chart car"><div class="chart-bar anim-bar"><button type="button" id="{play}" aria-pressed="false">▶ Play</button>
  <select id="{speed}" aria-label="playback speed">{speeds}</select>
  <input type="range" id="{scrubber}" min="0" max="5" step="0.001" value="0" aria-label="time">
  <output id="{anim_time}">t = 0.000 s</output></div>
  {car}</figure>
<figure class="chart tradeoff"><div class="chart-bar"><label>x <select id="{tradeoff_x}" aria-label="the weight along the map's grid x">{x_options}</select></label>
  <label>y <select id="{tradeoff_y}" aria-label="the weight along the map's grid y">{y_options}</select></label>
  <span class="hint">a dot per LQR design: hover for its figures, click to use its weights</span><output id="{tradeoff_progress}" aria-live="polite"></output></div>
  {tradeoff}<div id="{tradeoff_tip}" class="tip" role="tooltip" hidden></div></figure>"#,
        freq_output = ElementId::FreqOutput.id(),
        robust_progress = ElementId::RobustProgress.id(),
        play = ElementId::Play.id(),
        speed = ElementId::Speed.id(),
        scrubber = ElementId::Scrubber.id(),
        anim_time = ElementId::AnimTime.id(),
        freq = chart_canvas(CanvasId::Freq),
        robust = chart_canvas(CanvasId::Robust),
        car = chart_canvas(CanvasId::Car),
        tradeoff_x = ElementId::TradeoffX.id(),
        tradeoff_y = ElementId::TradeoffY.id(),
        tradeoff_progress = ElementId::TradeoffProgress.id(),
        tradeoff_tip = ElementId::TradeoffTip.id(),
        x_options = tradeoff_map::key_options(Weighting::default(), x),
        y_options = tradeoff_map::key_options(Weighting::default(), y),
        tradeoff = chart_canvas(CanvasId::Tradeoff),
    )
}

/// The element that holds a chart's generated summary ([`crate::present::chart_summary`]).
fn summary_element(c: CanvasId) -> String {
    format!(
        "<p id=\"{}\" class=\"sr-only\"></p>",
        chart_summary::summary_id(c)
    )
}

/// A chart's `<canvas>` (an image with a name and a generated summary), or a cursor overlay's. A time
/// chart's summary follows its cursor overlay ([`time_figure`]).
fn chart_canvas(c: CanvasId) -> String {
    let summary = if c.output().is_some() {
        String::new()
    } else {
        summary_element(c)
    };
    match c.label() {
        Some(label) => format!(
            "<canvas id=\"{id}\" role=\"img\" aria-describedby=\"{sid}\" aria-label=\"{label}\"></canvas>{summary}",
            id = c.id(),
            sid = chart_summary::summary_id(c)
        ),
        None => format!(
            "<canvas id=\"{}\" class=\"cursor\" aria-hidden=\"true\"></canvas>",
            c.id()
        ),
    }
}

/// The cell of a time chart: its canvas and, over it, its cursor overlay.
fn time_figure(c: CanvasId) -> String {
    let cursor = c.cursor().map(chart_canvas).unwrap_or_default();
    format!(
        "<figure class=\"chart time\">{}{cursor}{}</figure>",
        chart_canvas(c),
        summary_element(c)
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::present::format::html_escape;

    fn count(haystack: &str, needle: &str) -> usize {
        haystack.matches(needle).count()
    }

    #[test]
    fn every_canvas_of_the_table_appears_exactly_once() {
        let h = shell();
        for c in CanvasId::ALL {
            assert_eq!(count(&h, &format!("id=\"{}\"", c.id())), 1, "{c:?}");
        }
        assert_eq!(count(&h, "<canvas "), CanvasId::ALL.len());
        // Each cursor overlay sits right after its chart, in the same cell.
        for c in CanvasId::TIME {
            let cursor = c.cursor().unwrap();
            let pair = format!(
                "aria-label=\"{}\"></canvas><canvas id=\"{}\" class=\"cursor\"",
                c.label().unwrap(),
                cursor.id()
            );
            assert_eq!(count(&h, &pair), 1, "{c:?}");
        }
    }

    #[test]
    fn ids_are_unique() {
        let h = shell();
        let mut ids: Vec<&str> = h
            .split(" id=\"")
            .skip(1)
            .map(|rest| rest.split('"').next().unwrap())
            .collect();
        let n = ids.len();
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), n, "duplicate ids in the shell");
        for e in ElementId::ALL {
            assert_eq!(count(&h, &format!(" id=\"{}\"", e.id())), 1, "{e:?}");
        }
        // Every id of the shell is one of a table: an element, a canvas, a tab or a control.
        for id in ids {
            assert!(
                ElementId::from_id(id).is_some()
                    || CanvasId::from_id(id).is_some()
                    || View::ALL.iter().any(|v| id == format!("tab-{}", v.key()))
                    || id.starts_with("ctl-")
                    || id
                        .strip_suffix("-summary")
                        .is_some_and(|c| CanvasId::from_id(c).is_some()),
                "#{id} is in no table"
            );
        }
    }

    #[test]
    fn the_pole_zero_view_select_offers_each_choice() {
        let h = shell();
        let select = format!("<select id=\"{}\" ", ElementId::PzView.id());
        let rest = &h[h.find(&select).unwrap()..];
        let select = &rest[..rest.find("</select>").unwrap()];
        assert_eq!(count(select, "<option "), PzChoice::ALL.len());
        for c in PzChoice::ALL {
            let option = format!("<option value=\"{}\">{}</option>", c.key(), c.label());
            assert_eq!(count(select, &option), 1, "{c:?}");
        }
        // The first option is the default view.
        assert!(select
            .split("<option ")
            .nth(1)
            .unwrap()
            .starts_with(&format!("value=\"{}\"", PzChoice::default().key())));
    }

    #[test]
    fn the_shell_has_the_preset_buttons_and_the_toolbar() {
        let h = shell();
        for p in Preset::ALL {
            let button = format!(
                "<button type=\"button\" data-preset=\"{}\">{}</button>",
                p.key(),
                p.title()
            );
            assert_eq!(count(&h, &button), 1, "{p:?}");
        }
        assert_eq!(count(&h, "data-reset=\"1\">Reset to paper</button>"), 1);
        for action in [
            "copy-link",
            "export",
            "import",
            "csv",
            "png",
            "script-python",
            "script-matlab",
        ] {
            assert_eq!(count(&h, &format!("data-action=\"{action}\"")), 1);
        }
        assert!(h.contains(&controls::markup()));
        assert!(h.contains(&tabs()) && h.contains(&extra_charts()));
    }

    #[test]
    fn one_tab_per_view_and_the_default_selected() {
        let t = tabs();
        assert_eq!(count(&t, "role=\"tab\""), View::ALL.len());
        assert_eq!(count(&t, "aria-selected=\"true\""), 1);
        let default = View::default().key();
        assert!(t.contains(&format!(
            "data-view=\"{default}\" id=\"tab-{default}\" aria-selected=\"true\""
        )));
        assert!(shell().contains(&format!(
            "role=\"tabpanel\" aria-label=\"charts\" data-view=\"{default}\">"
        )));
    }

    #[test]
    fn the_extra_views_offer_their_choices() {
        let e = extra_charts();
        for o in FREQ_CHOICES {
            assert_eq!(count(&e, &format!("<option value=\"{}\">", o.key())), 1);
        }
        // The speed, and one weight per trade-off axis.
        assert_eq!(count(&e, " selected>"), 3);
        assert!(e.contains(&format!(
            "<option value=\"{DEFAULT_SPEED}\" selected>{DEFAULT_SPEED}× speed</option>"
        )));
        assert_eq!(count(&e, "× speed</option>"), SPEEDS.len());
        let (x, y) = tradeoff_map::default_axes(Weighting::default());
        for (id, key) in [(ElementId::TradeoffX, x), (ElementId::TradeoffY, y)] {
            let select = format!("<select id=\"{}\" ", id.id());
            let rest = &e[e.find(&select).unwrap()..];
            let select = &rest[..rest.find("</select>").unwrap()];
            assert_eq!(
                count(select, "<option "),
                tradeoff_map::keys(Weighting::default()).len()
            );
            assert!(select.contains(&format!("<option value=\"{key}\" selected>")));
        }
        let h = shell();
        assert_eq!(
            count(
                &h,
                "id=\"tradeoff-tip\" class=\"tip\" role=\"tooltip\" hidden"
            ),
            1
        );
        assert_eq!(count(&h, "<div id=\"random-road\" class=\"road-row\""), 1);
        assert_eq!(count(&h, "<output id=\"pole-readout\""), 1);
    }

    #[test]
    fn interpolated_texts_need_no_escaping() {
        // Keys, labels and titles go into the markup as they are: none may hold a character that
        // would end an attribute or open a tag. (A bare "&" followed by a space, as in
        // "Time & poles", is text to HTML.)
        let mut texts: Vec<&str> = Vec::new();
        texts.extend(Preset::ALL.iter().flat_map(|p| [p.key(), p.title()]));
        texts.extend(Output::PAPER.iter().flat_map(|o| [o.key(), o.label()]));
        texts.extend(FREQ_CHOICES.iter().flat_map(|o| [o.key(), o.label()]));
        texts.extend(Suspension::ALL.iter().flat_map(|s| [s.key(), s.label()]));
        texts.extend(View::ALL.iter().flat_map(|v| [v.key(), v.label()]));
        texts.extend(PzChoice::ALL.iter().flat_map(|c| [c.key(), c.label()]));
        texts.extend(ElementId::ALL.iter().map(|e| e.id()));
        texts.extend(CanvasId::ALL.iter().map(|c| c.id()));
        texts.extend(CanvasId::ALL.iter().filter_map(|c| c.label()));
        for t in texts {
            let bare = t.replace("& ", "");
            assert_eq!(html_escape(&bare), bare, "{t:?} needs escaping");
        }
    }
}
