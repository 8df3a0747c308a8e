//! Generic panels: line/marker/fill series on linear axes, and box plots.

use std::ops::Range;
use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::PlotError;
use crate::record::style::Rgba;

/// A drawing area of a PNG figure.
pub type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;

/// The font family every text uses; registered from the embedded DejaVu Sans.
const FONT: &str = "sans-serif";
static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// A drawing failure inside one figure; [`save`] adds the file name.
#[derive(Debug)]
pub struct DrawError(String);

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for DrawError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        Self(e.to_string())
    }
}

/// Registers the embedded font once per process (plotters keeps a global font table).
fn register_font() -> Result<(), PlotError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| plotters::style::register_font(FONT, FontStyle::Normal, DEJAVU_SANS).is_ok());
    ok.then_some(()).ok_or(PlotError::Font)
}

/// Draws a `size` PNG at `path`: white background, `title` on top, the rest left to `draw`.
pub fn save(
    path: &Path,
    size: (u32, u32),
    title: &str,
    draw: impl FnOnce(&Area) -> Result<(), DrawError>,
) -> Result<(), PlotError> {
    register_font()?;
    let wrap = |e: DrawError| PlotError::Draw { path: path.display().to_string(), message: e.0 };
    let root = BitMapBackend::new(path, size).into_drawing_area();
    let body = (|| -> Result<(), DrawError> {
        root.fill(&WHITE)?;
        let inner = root.titled(title, (FONT, 26))?;
        draw(&inner)?;
        root.present()?;
        Ok(())
    })();
    body.map_err(wrap)
}

/// An opaque plotters colour from a recording colour, so PNGs and recordings match.
pub fn color(c: Rgba) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// A solid 2 px line.
    Line,
    /// A dashed 2 px line.
    Dashed,
    /// A solid 1 px line (secondary series such as bounds).
    Thin,
    /// Filled circles at the points.
    Dots,
    /// Crosses at the points.
    Crosses,
    /// Hollow squares at the points.
    Squares,
    /// A filled, translucent polygon through the points.
    Fill,
}

/// One series of a panel: polylines (gaps between segments) or markers.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend entry; `None` keeps it out of the legend.
    pub label: Option<String>,
    /// Colour.
    pub color: RGBColor,
    /// How it is drawn.
    pub style: Style,
    /// Point lists; lines are not drawn across the gap between two lists.
    pub segments: Vec<Vec<(f64, f64)>>,
}

impl Series {
    /// A series of one segment.
    pub fn new(label: Option<String>, color: RGBColor, style: Style, points: Vec<(f64, f64)>) -> Self {
        Self { label, color, style, segments: vec![points] }
    }

    /// A series whose `None` points are gaps (e.g. the ZMP in flight).
    pub fn with_gaps(
        label: Option<String>,
        color: RGBColor,
        style: Style,
        points: impl IntoIterator<Item = Option<(f64, f64)>>,
    ) -> Self {
        let mut segments = vec![Vec::new()];
        for p in points {
            match p {
                Some(p) => segments.last_mut().expect("never empty").push(p),
                None if segments.last().is_some_and(|s| !s.is_empty()) => segments.push(Vec::new()),
                None => {}
            }
        }
        Self { label, color, style, segments }
    }
}

/// A panel: axes, labels and series; ranges default to the data's, padded by 5 %.
#[derive(Clone, Debug, Default)]
pub struct Panel {
    /// Caption above the panel.
    pub title: String,
    /// x axis label (with unit).
    pub x_label: String,
    /// y axis label (with unit).
    pub y_label: String,
    /// Series, drawn in order (later on top).
    pub series: Vec<Series>,
    /// Fixed x range.
    pub x_range: Option<Range<f64>>,
    /// Fixed y range.
    pub y_range: Option<Range<f64>>,
    /// Whether to draw the legend (in grids, only the first panel does).
    pub legend: bool,
}

/// The padded range of the values `v`; a flat or empty range is widened so axes stay valid.
pub fn padded(v: impl Iterator<Item = f64>) -> Range<f64> {
    let (lo, hi) =
        v.filter(|x| x.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(x), h.max(x)));
    if !lo.is_finite() {
        return -1.0..1.0;
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 0.5 * lo.abs().max(1e-3) };
    lo - pad..hi + pad
}

impl Panel {
    fn points(&self) -> impl Iterator<Item = &(f64, f64)> {
        self.series.iter().flat_map(|s| s.segments.iter().flatten())
    }

    /// `y` raised at the top so the legend (upper left) sits above the data, not on it.
    fn with_legend_room(&self, y: Range<f64>) -> Range<f64> {
        let entries = self.series.iter().filter(|s| s.label.is_some()).count();
        let room = if self.legend { 0.08 * entries as f64 } else { 0.0 };
        y.start..y.end + room * (y.end - y.start)
    }

    /// Draws the panel into `area`.
    pub fn draw(&self, area: &Area) -> Result<(), DrawError> {
        let xr = self.x_range.clone().unwrap_or_else(|| padded(self.points().map(|p| p.0)));
        let yr = self.y_range.clone().unwrap_or_else(|| self.with_legend_room(padded(self.points().map(|p| p.1))));
        let mut chart = ChartBuilder::on(area)
            .caption(&self.title, (FONT, 18))
            .margin(8)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d(xr, yr)?;
        chart
            .configure_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .label_style((FONT, 13))
            .axis_desc_style((FONT, 15))
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        let mut labelled = false;
        for s in &self.series {
            labelled |= draw_series(&mut chart, s)?;
        }
        if labelled && self.legend {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.4))
                .label_font((FONT, 14))
                .position(SeriesLabelPosition::UpperLeft)
                .draw()?;
        }
        Ok(())
    }
}

type Chart<'a, 'b> = ChartContext<
    'a,
    BitMapBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// Draws one series; returns whether it added a legend entry.
fn draw_series<'a, 'b: 'a>(chart: &mut Chart<'a, 'b>, s: &Series) -> Result<bool, DrawError> {
    let c = s.color;
    for (i, seg) in s.segments.iter().enumerate() {
        let pts = seg.iter().copied();
        let anno = match s.style {
            Style::Line => chart.draw_series(LineSeries::new(pts, c.stroke_width(2)))?,
            Style::Thin => chart.draw_series(LineSeries::new(pts, c.stroke_width(1)))?,
            Style::Dashed => chart.draw_series(DashedLineSeries::new(pts, 8, 5, c.stroke_width(2)))?,
            Style::Dots => chart.draw_series(pts.map(|p| Circle::new(p, 4, c.filled())))?,
            Style::Crosses => chart.draw_series(pts.map(|p| Cross::new(p, 5, c.stroke_width(2))))?,
            Style::Squares => chart.draw_series(
                pts.map(|p| EmptyElement::at(p) + Rectangle::new([(-4, -4), (4, 4)], c.stroke_width(1))),
            )?,
            Style::Fill => chart.draw_series(std::iter::once(Polygon::new(seg.clone(), c.mix(0.35).filled())))?,
        };
        if let (0, Some(label)) = (i, &s.label) {
            let ([a, b], stroke, r) = legend_parts(s.style, c);
            anno.label(label.as_str()).legend(move |p| {
                EmptyElement::at(p)
                    + PathElement::new(a.clone(), stroke)
                    + PathElement::new(b.clone(), stroke)
                    + Circle::new((10, 0), r, c.filled())
            });
        }
    }
    Ok(s.label.is_some())
}

/// The legend's sample of a series style, as two polylines (relative to the legend anchor)
/// with their stroke and the radius of a dot: one element type serves every style.
fn legend_parts(style: Style, c: RGBColor) -> ([Vec<(i32, i32)>; 2], ShapeStyle, u32) {
    let (none, line) = (Vec::new(), c.stroke_width(2));
    match style {
        Style::Dots => ([none.clone(), none], line, 4),
        Style::Crosses => ([vec![(6, -4), (14, 4)], vec![(6, 4), (14, -4)]], line, 0),
        Style::Squares => ([vec![(6, -4), (14, -4), (14, 4), (6, 4), (6, -4)], none], c.stroke_width(1), 0),
        Style::Fill => ([vec![(0, 0), (20, 0)], none], c.mix(0.35).stroke_width(9), 0),
        Style::Dashed => ([vec![(0, 0), (7, 0)], vec![(13, 0), (20, 0)]], line, 0),
        Style::Line | Style::Thin => ([vec![(0, 0), (20, 0)], none], line, 0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaps_split_a_series_into_segments() {
        let s = Series::with_gaps(
            None,
            BLACK,
            Style::Line,
            [None, Some((0.0, 1.0)), Some((1.0, 2.0)), None, None, Some((3.0, 0.0))],
        );
        assert_eq!(s.segments, vec![vec![(0.0, 1.0), (1.0, 2.0)], vec![(3.0, 0.0)]]);
    }

    #[test]
    fn padded_range_adds_five_percent_and_widens_flat_data() {
        let r = padded([0.0, 10.0, f64::NAN].into_iter());
        assert_eq!((r.start, r.end), (-0.5, 10.5));
        let flat = padded([2.0, 2.0].into_iter());
        assert_eq!((flat.start, flat.end), (1.0, 3.0));
        assert_eq!(padded(std::iter::empty()), -1.0..1.0);
    }
}
