//! Box plots drawn from rectangles and lines (Fig. 8): median, quartiles, Tukey whiskers and
//! every run as a point, so that a handful of runs is not hidden behind a box.

use plotters::prelude::*;

use super::chart::{padded, Area, DrawError};

/// One box: a labelled group of values.
#[derive(Clone, Debug)]
pub struct BoxGroup {
    /// Category label under the box.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// The values (at least one to draw a box).
    pub values: Vec<f64>,
}

/// The five numbers drawn: whisker ends, quartiles and median.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxStats {
    /// Lowest value within 1.5 IQR below the first quartile.
    pub low: f64,
    /// First quartile.
    pub q1: f64,
    /// Median.
    pub median: f64,
    /// Third quartile.
    pub q3: f64,
    /// Highest value within 1.5 IQR above the third quartile.
    pub high: f64,
}

/// Quantile `p` of sorted values, linear between order statistics (type 7, numpy's default).
fn quantile(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

impl BoxStats {
    /// The statistics of `values`; `None` if there are none (NaNs are ignored).
    pub fn of(values: &[f64]) -> Option<Self> {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| !x.is_nan()).collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let (q1, median, q3) = (quantile(&v, 0.25), quantile(&v, 0.5), quantile(&v, 0.75));
        let fence = 1.5 * (q3 - q1);
        let low = v.iter().copied().find(|&x| x >= q1 - fence).unwrap_or(q1);
        let high = v.iter().rev().copied().find(|&x| x <= q3 + fence).unwrap_or(q3);
        Some(Self { low, q1, median, q3, high })
    }
}

/// Draws one box per group at x = 0, 1, …, labelled below.
pub fn box_plot(area: &Area, title: &str, y_label: &str, groups: &[BoxGroup]) -> Result<(), DrawError> {
    let font = "sans-serif";
    let n = groups.len();
    let names: Vec<String> = groups.iter().map(|g| g.label.clone()).collect();
    let yr = padded(groups.iter().flat_map(|g| g.values.iter().copied()));
    let mut chart = ChartBuilder::on(area)
        .caption(title, (font, 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(-0.5..n as f64 - 0.5, yr)?;
    let label_of = |x: &f64| {
        let i = x.round();
        let on_tick = (x - i).abs() < 1e-6 && i >= 0.0;
        on_tick.then(|| names.get(i as usize).cloned()).flatten().unwrap_or_default()
    };
    chart
        .configure_mesh()
        .x_labels(n)
        .x_label_formatter(&label_of)
        .disable_x_mesh()
        .light_line_style(WHITE.mix(0.0))
        .y_desc(y_label)
        .label_style((font, 14))
        .axis_desc_style((font, 15))
        .draw()?;
    for (i, g) in groups.iter().enumerate() {
        let Some(s) = BoxStats::of(&g.values) else { continue };
        let x = i as f64;
        let (w, c) = (0.3, g.color);
        chart.draw_series(std::iter::once(Rectangle::new([(x - w, s.q1), (x + w, s.q3)], c.mix(0.25).filled())))?;
        chart.draw_series(std::iter::once(Rectangle::new([(x - w, s.q1), (x + w, s.q3)], c.stroke_width(2))))?;
        let lines = [
            vec![(x - w, s.median), (x + w, s.median)],
            vec![(x, s.q3), (x, s.high)],
            vec![(x, s.q1), (x, s.low)],
            vec![(x - w / 2.0, s.high), (x + w / 2.0, s.high)],
            vec![(x - w / 2.0, s.low), (x + w / 2.0, s.low)],
        ];
        chart.draw_series(lines.into_iter().map(|l| PathElement::new(l, BLACK.stroke_width(2))))?;
        // Runs spread evenly across the box width so equal values stay distinguishable.
        let k = g.values.len().max(2) as f64 - 1.0;
        let points =
            g.values.iter().enumerate().map(|(j, &v)| Circle::new((x - w / 2.0 + w * j as f64 / k, v), 4, c.filled()));
        chart.draw_series(points)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_stats_match_hand_computed_quartiles_and_whiskers() {
        // Sorted 1, 2, 3, 4, 100: q1 = 2, median = 3, q3 = 4, IQR = 2, upper fence 7 → 100 is
        // an outlier and the upper whisker stops at 4.
        let s = BoxStats::of(&[4.0, 100.0, 1.0, 3.0, 2.0]).unwrap();
        assert_eq!(s, BoxStats { low: 1.0, q1: 2.0, median: 3.0, q3: 4.0, high: 4.0 });
        let two = BoxStats::of(&[1.0, 2.0]).unwrap();
        assert_eq!((two.q1, two.median, two.q3), (1.25, 1.5, 1.75));
        assert!(BoxStats::of(&[]).is_none());
    }
}
