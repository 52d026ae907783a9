//! PNG line and scatter plots (plotters, bitmap backend, an embedded DejaVu font so that no
//! system font library is needed): stacked panels with titled axes, tick labels without
//! `-0.0`, switch-on markers whose labels sit in a headroom band above the data, text notes
//! and a legend placed where the caller says.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;
use std::sync::Once;

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

/// The colours of the series, in order (a series may pick one by index).
pub const PALETTE: [RGBColor; 5] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
];

/// One curve.
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    /// Draw points instead of a line.
    pub scatter: bool,
    /// Index into [`PALETTE`] (default: the series' position in its panel).
    pub color: Option<usize>,
    /// Thicker, for fitted lines drawn over data.
    pub bold: bool,
}

impl Series {
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            label: label.into(),
            points,
            scatter: false,
            color: None,
            bold: false,
        }
    }
    pub fn scatter(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            scatter: true,
            ..Series::line(label, points)
        }
    }
    /// The same series in colour `i` of [`PALETTE`].
    pub fn colored(mut self, i: usize) -> Self {
        self.color = Some(i);
        self
    }
    /// The same series drawn bold.
    pub fn bold(mut self) -> Self {
        self.bold = true;
        self
    }
}

/// A text at data coordinates, in a colour of [`PALETTE`], its lower left or lower right
/// corner at `at`.
pub struct Note {
    pub at: (f64, f64),
    pub text: String,
    pub color: usize,
    /// Whether the text ends at `at` (it starts there otherwise).
    pub ends_at: bool,
}

impl Note {
    /// A text that starts at `at`.
    pub fn new(at: (f64, f64), text: impl Into<String>, color: usize) -> Self {
        Note {
            at,
            text: text.into(),
            color,
            ends_at: false,
        }
    }
    /// A text that ends at `at` (to the left of a point it names).
    pub fn ending_at(at: (f64, f64), text: impl Into<String>, color: usize) -> Self {
        Note {
            ends_at: true,
            ..Note::new(at, text, color)
        }
    }
}

/// Where the legend goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Legend {
    UpperLeft,
    UpperRight,
    MiddleLeft,
    LowerLeft,
    LowerRight,
}

/// One panel of a figure: several curves on shared axes, optional vertical markers.
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    /// Vertical lines with a label each (e.g. a controller switched on).
    pub markers: Vec<(f64, String)>,
    pub y_range: Option<(f64, f64)>,
    pub x_range: Option<(f64, f64)>,
    /// Texts at data coordinates.
    pub notes: Vec<Note>,
    pub legend: Legend,
}

impl Panel {
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: vec![],
            markers: vec![],
            y_range: None,
            x_range: None,
            notes: vec![],
            legend: Legend::UpperRight,
        }
    }
    pub fn with(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }
}

/// The data range of `values`, padded by 5 %.
pub fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 * (1.0 + lo.abs()) {
        return (lo - 1.0, hi + 1.0);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// A tick label of `v` on an axis spanning `span`: as many decimals as the tick spacing
/// needs, and `0` for zero (never `-0.0`).
pub fn tick_text(v: f64, span: f64) -> String {
    let step = (span / 8.0).abs().max(f64::MIN_POSITIVE);
    let decimals = (-step.log10().floor()).clamp(0.0, 6.0) as usize;
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0".to_string()
    } else {
        s
    }
}

/// Share of the panel's height above the data kept free for marker labels.
const HEADROOM: f64 = 0.22;

/// Writes the panels stacked vertically into one PNG.
pub fn write_png(
    path: &Path,
    width: u32,
    panel_height: u32,
    panels: &[Panel],
) -> Result<(), String> {
    register_font();
    let h = panel_height * panels.len().max(1) as u32;
    let root = BitMapBackend::new(path, (width, h)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let areas = root.split_evenly((panels.len().max(1), 1));
    for (panel, area) in panels.iter().zip(areas.iter()) {
        draw_panel(panel, area)?;
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}

fn draw_panel(
    panel: &Panel,
    area: &DrawingArea<BitMapBackend<'_>, plotters::coord::Shift>,
) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<_>| e.to_string();
    let points = || panel.series.iter().flat_map(|s| s.points.iter());
    let xr = panel
        .x_range
        .unwrap_or_else(|| range(points().map(|p| p.0)));
    let mut yr = panel
        .y_range
        .unwrap_or_else(|| range(points().map(|p| p.1)));
    let data_top = yr.1;
    if !panel.markers.is_empty() {
        yr.1 += HEADROOM / (1.0 - HEADROOM) * (yr.1 - yr.0);
    }
    let (xs, ys) = (xr.1 - xr.0, yr.1 - yr.0);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(38)
        .y_label_area_size(64)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(err)?;
    let xfmt = |v: &f64| tick_text(*v, xs);
    let yfmt = |v: &f64| tick_text(*v, ys);
    chart
        .configure_mesh()
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .label_style(("sans-serif", 13))
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(BLACK.mix(0.12))
        .draw()
        .map_err(err)?;
    for (i, s) in panel.series.iter().enumerate() {
        let color = PALETTE[s.color.unwrap_or(i) % PALETTE.len()];
        let width = if s.bold { 3 } else { 1 };
        let anno = if s.scatter {
            chart
                .draw_series(s.points.iter().map(|&p| Circle::new(p, 3, color.filled())))
                .map_err(err)?
        } else {
            chart
                .draw_series(LineSeries::new(
                    s.points.iter().copied(),
                    color.stroke_width(width),
                ))
                .map_err(err)?
        };
        if !s.label.is_empty() {
            anno.label(s.label.clone()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
        }
    }
    // Markers: dashed lines over the data; labels in the headroom band, staggered when
    // two markers are close.
    let mut last_x = f64::NEG_INFINITY;
    let mut row = 0;
    for (x, label) in &panel.markers {
        let dash = (0..40).map(|k| {
            let a = yr.0 + ys * k as f64 / 40.0;
            vec![(*x, a), (*x, a + 0.6 * ys / 40.0)]
        });
        chart
            .draw_series(dash.map(|seg| PathElement::new(seg, BLACK.mix(0.6).stroke_width(1))))
            .map_err(err)?;
        row = if *x - last_x < 0.12 * xs { row + 1 } else { 0 };
        last_x = *x;
        let y = yr.1 - (0.035 + 0.07 * (row % 3) as f64) * ys;
        let style = ("sans-serif", 12)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Left, VPos::Center));
        chart
            .draw_series(std::iter::once(Text::new(
                format!(" {label}"),
                (*x, y),
                style,
            )))
            .map_err(err)?;
    }
    if !panel.markers.is_empty() {
        // The line between the data and the labels.
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(xr.0, data_top), (xr.1, data_top)],
                BLACK.mix(0.15).stroke_width(1),
            )))
            .map_err(err)?;
    }
    for n in &panel.notes {
        let h = if n.ends_at { HPos::Right } else { HPos::Left };
        let style = ("sans-serif", 13)
            .into_font()
            .color(&PALETTE[n.color % PALETTE.len()])
            .pos(Pos::new(h, VPos::Bottom));
        chart
            .draw_series(std::iter::once(Text::new(n.text.clone(), n.at, style)))
            .map_err(err)?;
    }
    if panel.series.iter().any(|s| !s.label.is_empty()) {
        let pos = match panel.legend {
            Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
            Legend::UpperRight => SeriesLabelPosition::UpperRight,
            Legend::MiddleLeft => SeriesLabelPosition::MiddleLeft,
            Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
            Legend::LowerRight => SeriesLabelPosition::LowerRight,
        };
        chart
            .configure_series_labels()
            .position(pos)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK.mix(0.4))
            .label_font(("sans-serif", 13))
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::tick_text;

    #[test]
    fn ticks_have_no_negative_zero_and_enough_decimals() {
        assert_eq!(tick_text(-0.00001, 0.3), "0");
        assert_eq!(tick_text(-0.0, 1.0), "0");
        assert_eq!(tick_text(0.15, 0.3), "0.15");
        assert_eq!(tick_text(-0.1, 0.3), "-0.10");
        assert_eq!(tick_text(12.0, 15.0), "12");
        assert_eq!(tick_text(-120.0, 200.0), "-120");
    }
}
