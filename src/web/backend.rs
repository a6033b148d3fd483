//! A plotters backend for the page: plotters-canvas's `CanvasBackend`, with text measured by the
//! canvas's own `measureText` (cached) instead of plotters' default, which measures every label by
//! inserting a styled `<span>` into the document. That default costs a DOM layout per label and sets an
//! inline style, which the page's Content-Security-Policy forbids.
//!
//! Lines, rectangles, paths, circles and text are drawn here as plotters-canvas draws them, with two
//! savings per call into the browser: a style (colour, width, font, anchor) is set only when it
//! changes, and a path leaves out the vertices that change nothing. Polygons and pixels go to
//! plotters-canvas.

use std::cell::RefCell;
use std::collections::HashMap;

use plotters::prelude::DrawingBackend;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind, FontTransform,
};
use plotters_canvas::CanvasBackend;
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

use crate::present::chart_key::Fingerprint;
use crate::present::charts::simplify_into;

thread_local! {
    /// The key of (font, text) → (width, height) in device pixels.
    static MEASURED: RefCell<HashMap<u64, (u32, u32)>> = RefCell::new(HashMap::new());
}

pub struct PageBackend {
    inner: CanvasBackend,
    context: CanvasRenderingContext2d,
    pen: Pen,
    /// The vertices of the path being drawn (reused).
    vertices: Vec<BackendCoord>,
}

/// What this backend last set on the context, so that a value is passed to the canvas (a string
/// across the wasm boundary, parsed again by the browser) only when it changes. Grid lines, labels and
/// series share a few styles, so most calls set nothing. Anything drawn through `inner` resets the
/// colours.
#[derive(Default)]
struct Pen {
    stroke: Option<(ColorKey, u32)>,
    fill: Option<ColorKey>,
    font: String,
    align: &'static str,
    baseline: &'static str,
}

/// A colour's channels and the bits of its alpha.
type ColorKey = (u8, u8, u8, u64);

fn color_key(c: BackendColor) -> ColorKey {
    (c.rgb.0, c.rgb.1, c.rgb.2, c.alpha.to_bits())
}

/// The CSS colour plotters-canvas gives a backend colour (the same string, so the same pixels).
fn css_color(c: BackendColor) -> String {
    let (r, g, b) = c.rgb;
    format!("rgba({},{},{},{})", r, g, b, c.alpha)
}

impl PageBackend {
    pub fn new(canvas: HtmlCanvasElement) -> Option<PageBackend> {
        let context: CanvasRenderingContext2d = canvas.get_context("2d").ok()??.dyn_into().ok()?;
        let inner = CanvasBackend::with_canvas_object(canvas)?;
        Some(PageBackend {
            inner,
            context,
            pen: Pen::default(),
            vertices: Vec::new(),
        })
    }

    /// The canvas's 2D context.
    pub fn context(&self) -> &CanvasRenderingContext2d {
        &self.context
    }

    fn stroke_style<S: BackendStyle>(&mut self, style: &S) {
        let key = (color_key(style.color()), style.stroke_width());
        if self.pen.stroke != Some(key) {
            self.context.set_stroke_style_str(&css_color(style.color()));
            self.context.set_line_width(f64::from(key.1));
            self.pen.stroke = Some(key);
        }
    }

    fn fill_style(&mut self, color: BackendColor) {
        let key = color_key(color);
        if self.pen.fill != Some(key) {
            self.context.set_fill_style_str(&css_color(color));
            self.pen.fill = Some(key);
        }
    }

    fn font(&mut self, font: &str) {
        if self.pen.font != font {
            self.context.set_font(font);
            self.pen.font.clear();
            self.pen.font.push_str(font);
        }
    }

    /// After a call that `inner` draws: it sets a stroke or fill style of its own (never a font or an
    /// anchor).
    fn forget(&mut self) {
        self.pen.stroke = None;
        self.pen.fill = None;
    }
}

fn font_of<S: BackendTextStyle>(style: &S) -> String {
    format!(
        "{} {}px {}",
        style.style().as_str(),
        style.size(),
        style.family().as_str()
    )
}

type Err = DrawingErrorKind<<CanvasBackend as DrawingBackend>::ErrorType>;

fn js_error(what: &str) -> Err {
    DrawingErrorKind::FontError(what.to_string().into())
}

impl DrawingBackend for PageBackend {
    type ErrorType = <CanvasBackend as DrawingBackend>::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }
    fn ensure_prepared(&mut self) -> Result<(), Err> {
        self.inner.ensure_prepared()
    }
    fn present(&mut self) -> Result<(), Err> {
        self.inner.present()
    }
    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Result<(), Err> {
        self.forget();
        self.inner.draw_pixel(point, color)
    }
    /// As plotters-canvas draws a line (horizontal and vertical ones on the pixel grid), with the
    /// stroke style set only when it changes.
    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), Err> {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let (mut a, mut b) = (
            (f64::from(from.0), f64::from(from.1)),
            (f64::from(to.0), f64::from(to.1)),
        );
        if from.0 == to.0 {
            a.0 -= 0.5;
            b.0 -= 0.5;
        }
        if from.1 == to.1 {
            a.1 -= 0.5;
            b.1 -= 0.5;
        }
        self.stroke_style(style);
        self.context.begin_path();
        self.context.move_to(a.0, a.1);
        self.context.line_to(b.0, b.1);
        self.context.stroke();
        Ok(())
    }
    fn draw_rect<S: BackendStyle>(
        &mut self,
        ul: BackendCoord,
        br: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), Err> {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        let (x, y, w, h) = (
            f64::from(ul.0),
            f64::from(ul.1),
            f64::from(br.0 - ul.0),
            f64::from(br.1 - ul.1),
        );
        if fill {
            self.fill_style(style.color());
            self.context.fill_rect(x, y, w, h);
        } else {
            self.stroke_style(style);
            self.context.stroke_rect(x, y, w, h);
        }
        Ok(())
    }
    /// A polyline less the vertices that change nothing ([`simplify_into`]): one call into the
    /// browser per vertex, and a decimated series that is flat or straight has few that matter.
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), Err> {
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        simplify_into(path, &mut self.vertices);
        if !self.vertices.is_empty() {
            self.stroke_style(style);
        }
        self.context.begin_path();
        if let Some((&(x, y), rest)) = self.vertices.split_first() {
            self.context.move_to(f64::from(x), f64::from(y));
            for &(x, y) in rest {
                self.context.line_to(f64::from(x), f64::from(y));
            }
        }
        self.context.stroke();
        Ok(())
    }
    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), Err> {
        // As plotters-canvas draws a circle, with the pen's style set only when it changes (a pole
        // map's markers share a few).
        if style.color().alpha == 0.0 {
            return Ok(());
        }
        if fill {
            self.fill_style(style.color());
        } else {
            self.stroke_style(style);
        }
        self.context.begin_path();
        let (x, y) = (f64::from(center.0), f64::from(center.1));
        self.context
            .arc(x, y, f64::from(radius), 0.0, std::f64::consts::TAU)
            .map_err(|_| js_error("arc"))?;
        if fill {
            self.context.fill();
        } else {
            self.context.stroke();
        }
        Ok(())
    }
    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), Err> {
        self.forget();
        self.inner.fill_polygon(vert, style)
    }
    /// As plotters-canvas draws text, with the font, colour and anchor set only when they change
    /// (before the `save` of a rotated label, so that its `restore` keeps them).
    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), Err> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let baseline = match style.anchor().v_pos {
            VPos::Top => "top",
            VPos::Center => "middle",
            VPos::Bottom => "bottom",
        };
        if self.pen.baseline != baseline {
            self.context.set_text_baseline(baseline);
            self.pen.baseline = baseline;
        }
        let align = match style.anchor().h_pos {
            HPos::Left => "start",
            HPos::Right => "end",
            HPos::Center => "center",
        };
        if self.pen.align != align {
            self.context.set_text_align(align);
            self.pen.align = align;
        }
        self.fill_style(color);
        self.font(&font_of(style));
        let quarter_turns = match style.transform() {
            FontTransform::None => 0.0,
            FontTransform::Rotate90 => 1.0,
            FontTransform::Rotate180 => 2.0,
            FontTransform::Rotate270 => 3.0,
        };
        let (x, y) = (f64::from(pos.0), f64::from(pos.1));
        let drawn = if quarter_turns == 0.0 {
            self.context.fill_text(text, x, y)
        } else {
            self.context.save();
            let r = self
                .context
                .translate(x, y)
                .and_then(|_| {
                    self.context
                        .rotate(quarter_turns * std::f64::consts::FRAC_PI_2)
                })
                .and_then(|_| self.context.fill_text(text, 0.0, 0.0));
            self.context.restore();
            r
        };
        drawn.map_err(|_| js_error("fillText"))
    }
    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), Err> {
        let font = font_of(style);
        let key = Fingerprint::default().text(&font).text(text).finish();
        if let Some(v) = MEASURED.with(|m| m.borrow().get(&key).copied()) {
            return Ok(v);
        }
        self.context.set_font(&font);
        let width = self
            .context
            .measure_text(text)
            .map(|m| m.width())
            .unwrap_or(0.0);
        // Measuring set the font: put back the one the pen holds.
        if !self.pen.font.is_empty() && self.pen.font != font {
            self.context.set_font(&self.pen.font);
        }
        // Line height ≈ 1.2 em, as a browser lays out a span of that font.
        let size = (
            (width.ceil().max(0.0)) as u32,
            (style.size() * 1.2).ceil().max(0.0) as u32,
        );
        MEASURED.with(|m| {
            let mut m = m.borrow_mut();
            if m.len() > 4096 {
                m.clear();
            }
            m.insert(key, size);
        });
        Ok(size)
    }
}
