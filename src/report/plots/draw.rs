//! Drawing a [`Figure`] as PNG and SVG with plotters.
//!
//! PNG text is drawn with the DejaVu Sans font embedded at build time (see `build.rs`), so the
//! pictures need no fonts on the machine that draws them; SVG text names the same family and is
//! drawn by the viewer.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::{Figure, Legend, Panel};
use crate::report::OutputError;

static FONT: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/plot_font.ttf"));
const FAMILY: &str = "sans-serif";

/// Width of every figure, px (readable at 100 % on a laptop screen).
const WIDTH: u32 = 1000;
/// Height of a figure with one panel, px; each further panel adds [`PANEL_HEIGHT`].
const HEIGHT: u32 = 560;
const PANEL_HEIGHT: u32 = 380;

/// plotters' error, whatever the backend.
type DrawError = Box<dyn std::error::Error + Send + Sync>;

/// Draws `figure` into `dir` as `<name>.png` and `<name>.svg`; returns the two paths.
///
/// # Errors
/// A file cannot be written (full disk, no permission), or plotters cannot draw it.
pub fn write_figure(dir: &Path, figure: &Figure) -> Result<[PathBuf; 2], OutputError> {
    register_font()?;
    let height = HEIGHT + PANEL_HEIGHT * (figure.panels.len().max(1) as u32 - 1);
    let png = dir.join(format!("{}.png", figure.name));
    let svg = dir.join(format!("{}.svg", figure.name));
    let fail = |path: &Path, source| OutputError::Draw {
        path: path.to_path_buf(),
        source,
    };
    {
        let root = BitMapBackend::new(&png, (WIDTH, height)).into_drawing_area();
        draw(root, figure, Joins::Separate).map_err(|e| fail(&png, e))?;
    }
    {
        let root = SVGBackend::new(&svg, (WIDTH, height)).into_drawing_area();
        draw(root, figure, Joins::Polyline).map_err(|e| fail(&svg, e))?;
    }
    Ok([png, svg])
}

fn register_font() -> Result<(), OutputError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED
        .get_or_init(|| plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok());
    if ok {
        Ok(())
    } else {
        Err(OutputError::Font)
    }
}

/// How a curve's segments are joined.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Joins {
    /// One polyline (SVG: the viewer joins the segments).
    Polyline,
    /// Every segment drawn on its own. The bitmap backend of plotters 0.3 mitres the joins of a
    /// wide polyline, and at the sharp reversals of an oscillating curve the mitre runs out of
    /// the plot (plotters issue #549); separate segments have no joins.
    Separate,
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    figure: &Figure,
    joins: Joins,
) -> Result<(), DrawError>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| -> DrawError { Box::new(e) };
    root.fill(&WHITE).map_err(e)?;
    let body = root.titled(&figure.title, (FAMILY, 24)).map_err(e)?;
    let areas = body.split_evenly((figure.panels.len().max(1), 1));
    let x = x_range(figure);
    for (area, panel) in areas.iter().zip(&figure.panels) {
        let mut builder = ChartBuilder::on(area);
        builder
            .margin(14)
            .x_label_area_size(52)
            .y_label_area_size(92);
        if !panel.caption.is_empty() {
            builder.caption(&panel.caption, (FAMILY, 19));
        }
        let (lo, hi) = y_range(panel);
        if panel.log_y {
            let (bold, light) = log_key_points(lo, hi);
            let y = (lo..hi)
                .log_scale()
                .with_key_points(bold)
                .with_light_points(light);
            let mut chart = builder.build_cartesian_2d(x.0..x.1, y).map_err(e)?;
            draw_panel(&mut chart, figure, panel, joins, |p| p.1 > 0.0).map_err(e)?;
        } else {
            let mut chart = builder.build_cartesian_2d(x.0..x.1, lo..hi).map_err(e)?;
            draw_panel(&mut chart, figure, panel, joins, |_| true).map_err(e)?;
        }
    }
    root.present().map_err(e)
}

fn draw_panel<'a, DB: DrawingBackend + 'a, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, Y>>,
    figure: &Figure,
    panel: &Panel,
    joins: Joins,
    keep: impl Fn(&(f64, f64)) -> bool,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let x_span = chart.x_range().end - chart.x_range().start;
    let y_span = if panel.log_y {
        0.0
    } else {
        chart.y_range().end - chart.y_range().start
    };
    chart
        .configure_mesh()
        .x_desc(&figure.x_label)
        .x_labels(if figure.x_ticks.is_empty() {
            10
        } else {
            figure.x_ticks.len().min(20)
        })
        .y_desc(&panel.y_label)
        .label_style((FAMILY, 16))
        .axis_desc_style((FAMILY, 18))
        .x_label_formatter(&|v| match categorical_tick(&figure.x_ticks, *v) {
            Some(name) => name,
            None => tick(*v, x_span),
        })
        .y_label_formatter(&|v| tick(*v, y_span))
        .max_light_lines(if panel.log_y { 1 } else { 4 })
        .light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(205, 205, 205))
        .draw()?;
    for s in &panel.series {
        let style = ShapeStyle::from(&s.color).stroke_width(s.width);
        let points = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite() && keep(p));
        let drawn = match joins {
            Joins::Polyline => chart.draw_series(LineSeries::new(points.clone(), style))?,
            Joins::Separate => {
                let kept: Vec<(f64, f64)> = points.clone().collect();
                chart.draw_series(
                    kept.windows(2)
                        .map(|w| PathElement::new(vec![w[0], w[1]], style)),
                )?
            }
        };
        if !s.label.is_empty() {
            drawn
                .label(s.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 28, y)], style));
        }
        if s.markers {
            chart.draw_series(points.map(|p| Circle::new(p, 3, style.filled())))?;
        }
    }
    chart
        .configure_series_labels()
        .label_font((FAMILY, 16))
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .position(match panel.legend {
            Legend::UpperRight => SeriesLabelPosition::UpperRight,
            Legend::LowerRight => SeriesLabelPosition::LowerRight,
        })
        .draw()
}

/// The name of the categorical x position `v`: the tick at a whole number within the names,
/// empty between them; `None` for a numeric axis.
fn categorical_tick(names: &[String], v: f64) -> Option<String> {
    if names.is_empty() {
        return None;
    }
    let i = v.round();
    Some(
        if (v - i).abs() < 1e-9 && i >= 0.0 && (i as usize) < names.len() {
            names[i as usize].clone()
        } else {
            String::new()
        },
    )
}

/// The x range shared by the panels: the extent of every finite x.
fn x_range(figure: &Figure) -> (f64, f64) {
    if !figure.x_ticks.is_empty() {
        return (-0.5, figure.x_ticks.len() as f64 - 0.5);
    }
    let xs = figure
        .panels
        .iter()
        .flat_map(|p| &p.series)
        .flat_map(|s| &s.points)
        .map(|p| p.0)
        .filter(|x| x.is_finite());
    let (lo, hi) = extent(xs);
    if !lo.is_finite() {
        // No point at all (a sweep whose every case failed): plotters would hang on an infinite
        // range.
        (0.0, 1.0)
    } else if lo < hi {
        (lo, hi)
    } else {
        (lo - 0.5, lo + 0.5)
    }
}

/// The y range of a panel: the finite (and, on a log axis, positive) values, with a margin.
fn y_range(panel: &Panel) -> (f64, f64) {
    let ys = panel
        .series
        .iter()
        .flat_map(|s| &s.points)
        .map(|p| p.1)
        .filter(|y| y.is_finite() && (!panel.log_y || *y > 0.0));
    let (lo, hi) = extent(ys);
    if !lo.is_finite() {
        return if panel.log_y {
            (1e-6, 1.0)
        } else {
            (-1.0, 1.0)
        };
    }
    if panel.log_y {
        (lo / 1.6, hi * 1.6)
    } else if hi > lo {
        let pad = 0.06 * (hi - lo);
        (lo - pad, hi + pad)
    } else {
        let pad = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo - pad, hi + pad)
    }
}

fn extent(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    })
}

/// A tick label: plain decimals in [0.01, 10⁴), otherwise scientific with at most 3 digits; a
/// value within 10⁻⁹ of the axis `span` from zero is rounding noise and shown as 0.
/// The labelled (bold) and the light key points of a log axis over `lo..hi`: over two decades or
/// more, the powers of ten are labelled and 2…9 times them are light lines; over less, 1, 2 and 5
/// times a power of ten are labelled. (plotters' own key points labelled every light line, so
/// "9e-3" overlapped "0.01".)
fn log_key_points(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    let (mut bold, mut light) = (Vec::new(), Vec::new());
    if !(lo > 0.0 && hi > lo && lo.is_finite() && hi.is_finite()) {
        return (bold, light);
    }
    let decades = hi.log10() - lo.log10();
    let labelled: &[f64] = if decades >= 2.0 {
        &[1.0]
    } else {
        &[1.0, 2.0, 5.0]
    };
    for e in (lo.log10().floor() as i32)..=(hi.log10().ceil() as i32) {
        for m in 1..10 {
            // Written as m·10^e from the decimal text, so 1e-3 is exactly the literal 1e-3.
            let v: f64 = format!("{m}e{e}").parse().unwrap_or(f64::NAN);
            if !(lo..=hi).contains(&v) {
                continue;
            }
            if labelled.contains(&f64::from(m)) {
                bold.push(v);
            } else {
                light.push(v);
            }
        }
    }
    (bold, light)
}

fn tick(v: f64, span: f64) -> String {
    let a = v.abs();
    if a <= 1e-9 * span || a == 0.0 {
        "0".into()
    } else if (1e-2..1e4).contains(&a) {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        let s = format!("{v:.2e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        format!("{mantissa}e{exponent}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::plots::{Series, REFERENCE};

    #[test]
    fn ticks_are_short_and_exact_enough() {
        assert_eq!(tick(0.0, 1.0), "0");
        assert_eq!(tick(-2.22e-16, 1.6), "0");
        assert_eq!(tick(1.5, 1.0), "1.5");
        assert_eq!(tick(-2.0, 1.0), "-2");
        assert_eq!(tick(0.0125, 1.0), "0.013");
        assert_eq!(tick(1.5e-4, 1e-3), "1.5e-4");
        assert_eq!(tick(1e-3, 0.0), "1e-3");
        assert_eq!(tick(2.5e5, 1e6), "2.5e5");
    }

    /// Regression: every key point of a log axis was labelled, so "0.01" and "9e-3" overlapped.
    #[test]
    fn log_axes_label_decades() {
        let (bold, light) = log_key_points(4e-4, 6e-2);
        assert_eq!(bold, [1e-3, 1e-2]);
        assert_eq!(light.len(), 6 + 8 + 5, "4e-4..9e-4, 2e-3..9e-3, 2e-2..6e-2");
        // Within less than two decades, 1, 2 and 5 times a power of ten.
        let (bold, _) = log_key_points(7e-4, 3e-2);
        assert_eq!(bold, [1e-3, 2e-3, 5e-3, 1e-2, 2e-2]);
        assert_eq!(log_key_points(0.0, 1.0), (vec![], vec![]));
    }

    #[test]
    fn ranges_ignore_non_finite_and_non_positive_log_values() {
        let panel = Panel {
            caption: String::new(),
            y_label: String::new(),
            log_y: true,
            legend: Legend::UpperRight,
            series: vec![Series {
                label: String::new(),
                color: REFERENCE,
                points: vec![(1.0, 0.0), (2.0, 1e-3), (3.0, f64::NAN), (4.0, 1e-1)],
                markers: true,
                width: 2,
            }],
        };
        let (lo, hi) = y_range(&panel);
        assert!((lo - 1e-3 / 1.6).abs() < 1e-15 && (hi - 0.16).abs() < 1e-15);
    }

    /// A figure without a single point (a sweep whose every case failed) gets a finite x range:
    /// an infinite one made plotters loop for ever.
    #[test]
    fn a_figure_without_points_has_a_finite_x_range() {
        let figure = Figure {
            name: "empty".into(),
            title: String::new(),
            x_label: String::new(),
            x_ticks: Vec::new(),
            panels: vec![Panel {
                caption: String::new(),
                y_label: String::new(),
                log_y: true,
                legend: Legend::UpperRight,
                series: Vec::new(),
            }],
        };
        assert_eq!(x_range(&figure), (0.0, 1.0));
    }
}
