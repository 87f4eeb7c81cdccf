//! Figures from plain (x, y) series, written as PNG and SVG with labelled axes, legend and title.
//!
//! Text is rendered with the DejaVu Sans font compiled into the binary (registered once), so
//! figures render the same on a fresh machine without system fonts.
//!
//! # Example
//! ```no_run
//! use sphmoments::plot::{Chart, Series};
//! let mut c = Chart::new("W of Wendland C2", "r / h", "W · h² (2D)");
//! c.series.push(Series::line("W", (0..=100).map(|i| (i as f64 / 100.0, 0.0)).collect()));
//! c.save(std::path::Path::new("out/w")).unwrap(); // out/w.png and out/w.svg
//! ```

use crate::error::Error;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Style {
    /// Filled circles of the given radius (pixels).
    Points(u32),
    /// A polyline.
    Line,
    /// A dashed-looking thin line (drawn thinner, for reference curves and fits).
    ThinLine,
}

/// One data series.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend entry (empty: not in the legend).
    pub label: String,
    /// Data points (x, y).
    pub points: Vec<(f64, f64)>,
    /// Drawing style.
    pub style: Style,
    /// Colour index into the palette (`None`: the series' position).
    pub color: Option<usize>,
}

impl Series {
    /// A scatter series with points of radius 2.
    pub fn points(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            style: Style::Points(2),
            color: None,
        }
    }

    /// A line series.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            style: Style::Line,
            color: None,
        }
    }

    /// Set the colour index.
    pub fn with_color(mut self, c: usize) -> Self {
        self.color = Some(c);
        self
    }

    /// Set the style.
    pub fn with_style(mut self, s: Style) -> Self {
        self.style = s;
        self
    }
}

/// A chart: title, axis labels (with units), series and optional fixed ranges.
#[derive(Clone, Debug)]
pub struct Chart {
    /// Title above the plot area.
    pub title: String,
    /// x-axis label, with unit.
    pub x_label: String,
    /// y-axis label, with unit.
    pub y_label: String,
    /// Series, drawn in order.
    pub series: Vec<Series>,
    /// Fixed x range, else from the data.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range, else from the data.
    pub y_range: Option<(f64, f64)>,
    /// Equal scaling of x and y (for particle plots).
    pub equal_aspect: bool,
    /// Corner of the plot area holding the legend.
    pub legend_position: LegendPosition,
}

/// Where the legend sits inside the plot area.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LegendPosition {
    /// Upper right corner (the default).
    #[default]
    UpperRight,
    /// Upper left corner.
    UpperLeft,
    /// Lower right corner.
    LowerRight,
    /// Lower left corner.
    LowerLeft,
}

/// The palette: colour-blind-friendly (Okabe–Ito) followed by a few extra colours.
pub const PALETTE: [RGBColor; 10] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(240, 228, 66),
    RGBColor(0, 0, 0),
    RGBColor(150, 150, 150),
    RGBColor(140, 86, 75),
];

fn register_fonts() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The embedded font is valid; failure here would be a build defect.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
    });
}

impl Chart {
    /// A chart with no series.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            x_range: None,
            y_range: None,
            equal_aspect: false,
            legend_position: LegendPosition::UpperRight,
        }
    }

    /// Write `<stem>.png` (900×650) and `<stem>.svg`.
    pub fn save(&self, stem: &Path) -> Result<(), Error> {
        save_grid(std::slice::from_ref(self), 1, "", stem, (900, 650))
    }

    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let pts = || {
            self.series
                .iter()
                .flat_map(|s| s.points.iter())
                .filter(|p| p.0.is_finite() && p.1.is_finite())
        };
        let span = |lo: f64, hi: f64| -> (f64, f64) {
            if !(lo.is_finite() && hi.is_finite()) {
                return (0.0, 1.0);
            }
            let pad = if hi > lo {
                0.05 * (hi - lo)
            } else {
                0.5 * lo.abs().max(1e-12)
            };
            (lo - pad, hi + pad)
        };
        let x = self.x_range.unwrap_or_else(|| {
            span(
                pts().map(|p| p.0).fold(f64::INFINITY, f64::min),
                pts().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max),
            )
        });
        let y = self.y_range.unwrap_or_else(|| {
            span(
                pts().map(|p| p.1).fold(f64::INFINITY, f64::min),
                pts().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max),
            )
        });
        (x, y)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        font_scale: f64,
    ) -> Result<(), String> {
        let ((mut x0, mut x1), (mut y0, mut y1)) = self.ranges();
        if self.equal_aspect {
            let (w, h) = area.dim_in_pixel();
            let (w, h) = ((w as f64 - 80.0).max(1.0), (h as f64 - 80.0).max(1.0));
            let (dx, dy) = (x1 - x0, y1 - y0);
            if dx / w > dy / h {
                let extra = dx * h / w - dy;
                y0 -= extra / 2.0;
                y1 += extra / 2.0;
            } else {
                let extra = dy * w / h - dx;
                x0 -= extra / 2.0;
                x1 += extra / 2.0;
            }
        }
        let fs = |s: f64| (s * font_scale) as u32;
        let mut chart = ChartBuilder::on(area)
            .caption(&self.title, ("sans-serif", fs(20.0)))
            .margin(fs(10.0))
            .x_label_area_size(fs(45.0))
            .y_label_area_size(fs(70.0))
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style(("sans-serif", fs(13.0)))
            .axis_desc_style(("sans-serif", fs(15.0)))
            .x_labels(6)
            .y_labels(6)
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(|e| e.to_string())?;
        let mut any_label = false;
        for (k, s) in self.series.iter().enumerate() {
            let color = PALETTE[s.color.unwrap_or(k) % PALETTE.len()];
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect();
            let anno = match s.style {
                Style::Points(r) => chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, r, color.filled())))
                    .map_err(|e| e.to_string())?,
                Style::Line => chart
                    .draw_series(LineSeries::new(pts, color.stroke_width(2)))
                    .map_err(|e| e.to_string())?,
                Style::ThinLine => chart
                    .draw_series(LineSeries::new(pts, color.stroke_width(1)))
                    .map_err(|e| e.to_string())?,
            };
            if !s.label.is_empty() {
                any_label = true;
                anno.label(s.label.clone()).legend(move |(x, y)| {
                    Rectangle::new([(x, y - 4), (x + 14, y + 4)], color.filled())
                });
            }
        }
        if any_label {
            chart
                .configure_series_labels()
                .label_font(("sans-serif", fs(13.0)))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.5))
                .position(match self.legend_position {
                    LegendPosition::UpperRight => SeriesLabelPosition::UpperRight,
                    LegendPosition::UpperLeft => SeriesLabelPosition::UpperLeft,
                    LegendPosition::LowerRight => SeriesLabelPosition::LowerRight,
                    LegendPosition::LowerLeft => SeriesLabelPosition::LowerLeft,
                })
                .draw()
                .map_err(|e| e.to_string())?;
        }
        Ok(())
    }
}

/// Write several charts laid out in a grid of `cols` columns, with an overall `title`, as
/// `<stem>.png` and `<stem>.svg`; `size` is the pixel size of one cell.
pub fn save_grid(
    charts: &[Chart],
    cols: usize,
    title: &str,
    stem: &Path,
    size: (u32, u32),
) -> Result<(), Error> {
    register_fonts();
    if let Some(dir) = stem.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    }
    let cols = cols.max(1);
    let rows = charts.len().div_ceil(cols).max(1);
    let total = (
        size.0 * cols as u32,
        size.1 * rows as u32 + if title.is_empty() { 0 } else { 40 },
    );
    let scale = (size.0 as f64 / 900.0).clamp(0.6, 1.5);
    let png = stem.with_extension("png");
    let svg = stem.with_extension("svg");
    let err = |p: &Path, message: String| Error::Plot {
        path: p.to_path_buf(),
        message,
    };
    {
        let root = BitMapBackend::new(&png, total).into_drawing_area();
        draw_all(&root, charts, rows, cols, title, scale).map_err(|e| err(&png, e))?;
        root.present().map_err(|e| err(&png, e.to_string()))?;
    }
    {
        let root = SVGBackend::new(&svg, total).into_drawing_area();
        draw_all(&root, charts, rows, cols, title, scale).map_err(|e| err(&svg, e))?;
        root.present().map_err(|e| err(&svg, e.to_string()))?;
    }
    Ok(())
}

fn draw_all<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    charts: &[Chart],
    rows: usize,
    cols: usize,
    title: &str,
    scale: f64,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let body = if title.is_empty() {
        root.clone()
    } else {
        root.titled(title, ("sans-serif", (22.0 * scale) as u32))
            .map_err(|e| e.to_string())?
    };
    let cells = body.split_evenly((rows, cols));
    for (chart, cell) in charts.iter().zip(cells.iter()) {
        chart.draw(cell, scale)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Text must render without system fonts: the title band of the PNG contains dark pixels.
    #[test]
    fn title_text_is_rendered() {
        let dir = tempfile::tempdir().unwrap();
        let stem = dir.path().join("t");
        let mut c = Chart::new("Title text", "x (m)", "y (m)");
        c.series
            .push(Series::line("a line", vec![(0.0, 0.0), (1.0, 1.0)]));
        c.save(&stem).unwrap();
        let img = image::open(stem.with_extension("png")).unwrap().to_rgb8();
        let dark = (0..img.width())
            .flat_map(|x| (0..30).map(move |y| (x, y)))
            .filter(|&(x, y)| img.get_pixel(x, y)[0] < 100)
            .count();
        assert!(dark > 50, "no title text rendered ({dark} dark pixels)");
        let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
        assert!(svg.contains("Title text"));
    }
}
