//! `delta plot`: SVG figures in the manner of the paper's Figs. 6-10 through
//! the `plotters` crate: torques over time per joint, the per-joint mean
//! error with standard-deviation bars, and the platform path in top and
//! side views. Text is written as SVG text in a generic sans-serif family
//! (plotters' built-in metrics lay it out), so no font file is needed.
//! Legends sit in a column of their own right of the charts, so that no
//! legend ever covers a curve; the path views are drawn to equal scale.

use crate::cli::{PlotArgs, PlotKind};
use crate::commands::compare::{load, statistics, Loaded};
use crate::io::columns::Columns;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::ops::Range;
use std::process::ExitCode;

/// The series colours: the actual torque black, the estimates after it.
const COLOURS: [RGBColor; 6] = [
    RGBColor(0, 0, 0),
    RGBColor(214, 39, 40),
    RGBColor(31, 119, 180),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
];

/// Width of the figures (px): readable at a page's width.
const WIDTH: u32 = 900;

/// Height of one legend entry, and the legend's inner margin (px).
const LEGEND_ROW: i32 = 22;

fn err(e: impl std::fmt::Display) -> String {
    format!("cannot draw the figure: {e}")
}

/// `lo..hi` widened by 5 per cent, and to a unit range around a constant.
fn padded(values: impl Iterator<Item = f64>) -> Range<f64> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !(lo.is_finite() && hi.is_finite()) {
        return 0.0..1.0;
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 0.5 };
    lo - pad..hi + pad
}

/// Runs the command; `Err` is an unusable argument or file (exit 2).
pub fn run(args: &PlotArgs) -> Result<ExitCode, String> {
    let inputs =
        [(Some(args.estimates.input.as_path()), "--input"), (args.estimates.robot.params.as_deref(), "--params")];
    crate::io::outputs::check_not_an_input(&args.out, &inputs)?;
    if args.out.extension().and_then(|e| e.to_str()) != Some("svg") {
        return Err(format!("--out {}: the figure is SVG; name the file *.svg", args.out.display()));
    }
    // Everything is drawn into memory first: a failure writes nothing.
    let mut svg = String::new();
    match args.kind {
        PlotKind::Torques => torques(&load(&args.estimates.selection())?, &args.estimates.actual, &mut svg)?,
        PlotKind::Errors => errors(&load(&args.estimates.selection())?, &args.estimates.actual, &mut svg)?,
        PlotKind::Path => path(&Columns::read(&args.estimates.input)?, &mut svg)?,
    }
    std::fs::write(&args.out, svg).map_err(|e| format!("{}: cannot write: {e}", args.out.display()))?;
    Ok(ExitCode::SUCCESS)
}

/// One panel per joint: the actual torque and each estimate over time (or
/// over the row number when the file has no `t`). A series with no row to
/// draw (a blank column) refuses the figure, as `compare` refuses it.
fn torques(data: &Loaded, actual: &str, svg: &mut String) -> Result<(), String> {
    statistics(data)?;
    let n = data.actual.len();
    let x: Vec<f64> = match &data.t {
        Some(t) if t.iter().all(Option::is_some) => t.iter().map(|v| v.unwrap_or(0.0)).collect(),
        _ => (0..n).map(|k| k as f64).collect(),
    };
    let x_label = if data.t.is_some() { "t (s)" } else { "row" };
    let names: Vec<String> =
        std::iter::once(format!("{actual} (actual)")).chain(data.estimates.iter().map(|s| s.name.clone())).collect();
    let entries: Vec<Entry> = names.iter().enumerate().map(|(k, name)| Entry::line(name, colour(k))).collect();
    let root = SVGBackend::with_string(svg, (WIDTH, 3 * 320)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (charts, key) = root.split_horizontally(WIDTH - legend_width(&entries));
    draw_legend(&key, &entries)?;
    for (j, panel) in charts.split_evenly((3, 1)).iter().enumerate() {
        let mut series: Vec<Vec<(f64, f64)>> =
            vec![data.actual.iter().zip(&x).filter_map(|(a, &t)| a.map(|a| (t, a[j]))).collect()];
        for s in &data.estimates {
            let points = s.rows.iter().zip(&x).filter_map(|(e, &t)| match e {
                Some(Ok(e)) => Some((t, e[j])),
                _ => None,
            });
            series.push(points.collect());
        }
        let xr = padded(x.iter().copied());
        let yr = padded(series.iter().flat_map(|s| s.iter().map(|p| p.1)));
        let mut chart = chart_on(panel, &format!("joint {}", j + 1), (xr, yr), (x_label, "torque (N m)"))?;
        for (k, points) in series.into_iter().enumerate() {
            chart.draw_series(LineSeries::new(points, colour(k).stroke_width(2))).map_err(err)?;
        }
    }
    root.present().map_err(err)
}

/// The colour of the `k`-th series.
fn colour(k: usize) -> RGBColor {
    COLOURS[k % COLOURS.len()]
}

/// A series' sample in a legend: a line or a dot.
enum Sample {
    Line,
    Dot,
}

/// One legend entry.
struct Entry<'a> {
    name: &'a str,
    colour: RGBColor,
    sample: Sample,
}

impl<'a> Entry<'a> {
    fn line(name: &'a str, colour: RGBColor) -> Self {
        Entry { name, colour, sample: Sample::Line }
    }

    fn dot(name: &'a str, colour: RGBColor) -> Self {
        Entry { name, colour, sample: Sample::Dot }
    }
}

/// The width of the legend column for `entries` (px): the sample, and the
/// longest name at about 8 px a character, within 120 to 320 px.
fn legend_width(entries: &[Entry]) -> u32 {
    let longest = entries.iter().map(|e| e.name.chars().count()).max().unwrap_or(0) as u32;
    (64 + 8 * longest).clamp(120, 320)
}

/// The legend, framed, at the top of its own column `area`: beside the
/// charts, so that it covers no data.
fn draw_legend(area: &DrawingArea<SVGBackend<'_>, Shift>, entries: &[Entry]) -> Result<(), String> {
    let (w, _) = area.dim_in_pixel();
    let (left, top) = (8, 48);
    let bottom = top + LEGEND_ROW * entries.len() as i32 + LEGEND_ROW / 2;
    area.draw(&Rectangle::new([(left, top), (w as i32 - 8, bottom)], BLACK.stroke_width(1))).map_err(err)?;
    let style = TextStyle::from(("sans-serif", 15).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    for (k, e) in entries.iter().enumerate() {
        let y = top + LEGEND_ROW * (k as i32 + 1);
        match e.sample {
            Sample::Line => area
                .draw(&PathElement::new(vec![(left + 8, y), (left + 32, y)], e.colour.stroke_width(2)))
                .map_err(err)?,
            Sample::Dot => area.draw(&Circle::new((left + 20, y), 5, e.colour.filled())).map_err(err)?,
        }
        let text = Text::new(e.name.to_string(), (left + 40, y), style.clone());
        area.draw(&text).map_err(err)?;
    }
    Ok(())
}

/// A tick label: plotters' own form, and scientific from 1e6 on, where the
/// decimal form would run to many digits.
/// A tick at zero that rounding left a hair below it reads "0.0".
fn tick(v: &f64) -> String {
    let s =
        plotters::data::float::FloatPrettyPrinter { allow_scientific: v.abs() >= 1e6, min_decimal: 1, max_decimal: 5 }
            .print(*v);
    if s.trim_start_matches('-').trim_start_matches(['0', '.']).is_empty() {
        "0.0".into()
    } else {
        s
    }
}

/// A chart of the figures: an SVG backend, `f64` axes.
type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A chart on `area` with `title`, the ranges, and its mesh with axis
/// descriptions `(x, y)`: the layout every figure shares.
fn chart_on<'a, 'b: 'a>(
    area: &'a DrawingArea<SVGBackend<'b>, Shift>,
    title: &str,
    (xr, yr): (Range<f64>, Range<f64>),
    (xl, yl): (&str, &str),
) -> Result<Chart<'a, 'b>, String> {
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(xr, yr)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(xl)
        .y_desc(yl)
        .label_style(("sans-serif", 15))
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .light_line_style(WHITE)
        .draw()
        .map_err(err)?;
    Ok(chart)
}

/// The per-joint mean error of each estimate with bars of one standard
/// deviation either side (the paper's Fig. 10).
fn errors(data: &Loaded, actual: &str, svg: &mut String) -> Result<(), String> {
    let stats = statistics(data)?;
    let entries: Vec<Entry> = stats.iter().enumerate().map(|(k, (name, _))| Entry::dot(name, colour(k + 1))).collect();
    let root = SVGBackend::with_string(svg, (WIDTH, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (area, key) = root.split_horizontally(WIDTH - legend_width(&entries));
    draw_legend(&key, &entries)?;
    let yr = padded(
        stats.iter().flat_map(|(_, s)| (0..3).flat_map(move |j| [s.mean[j] - s.std[j], s.mean[j] + s.std[j], 0.0])),
    );
    let mut chart = ChartBuilder::on(&area)
        .caption(format!("error = {actual} - estimate: mean and one standard deviation"), ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(0.5f64..3.5f64, yr)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("joint")
        .y_desc("error (N m)")
        .label_style(("sans-serif", 15))
        .x_labels(3)
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_label_formatter(&tick)
        .light_line_style(WHITE)
        .draw()
        .map_err(err)?;
    let width = 0.6 / stats.len() as f64;
    for (k, (_, s)) in stats.iter().enumerate() {
        let colour = colour(k + 1);
        let offset = (k as f64 - (stats.len() as f64 - 1.0) / 2.0) * width;
        let bars = (0..3).map(|j| {
            let x = j as f64 + 1.0 + offset;
            ErrorBar::new_vertical(x, s.mean[j] - s.std[j], s.mean[j], s.mean[j] + s.std[j], colour.filled(), 12)
        });
        chart.draw_series(bars).map_err(err)?;
    }
    root.present().map_err(err)
}

/// The platform path in a top view (x, y) and a side view (x, z), as the
/// paper's Fig. 6 shows its trajectories.
fn path(cols: &Columns, svg: &mut String) -> Result<(), String> {
    let k: Vec<usize> = ["x", "y", "z"].iter().map(|n| cols.index(n, "the platform path")).collect::<Result<_, _>>()?;
    cols.say_used(&k);
    let mut points = Vec::with_capacity(cols.len());
    for row in 0..cols.len() {
        if let Some(p) = cols.numbers(row, &[k[0], k[1], k[2]])? {
            points.push(p);
        }
    }
    if points.is_empty() {
        return Err(format!("{}: no row has a platform position (x, y, z all filled)", cols.file()));
    }
    let entries = [Entry::line("platform path", colour(2)), Entry::dot("start", BLACK)];
    let root = SVGBackend::with_string(svg, (WIDTH, 460)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let width = WIDTH - legend_width(&entries);
    let (views, key) = root.split_horizontally(width);
    draw_legend(&key, &entries)?;
    let (top, side) = views.split_horizontally(width / 2);
    view(&top, "top view", ("x (m)", "y (m)"), points.iter().map(|p| (p[0], p[1])).collect())?;
    view(&side, "side view", ("x (m)", "z (m)"), points.iter().map(|p| (p[0], p[2])).collect())?;
    root.present().map_err(err)
}

/// One view of the path, a metre as long across as up.
fn view(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    title: &str,
    labels: (&str, &str),
    points: Vec<(f64, f64)>,
) -> Result<(), String> {
    let ranges = (padded(points.iter().map(|p| p.0)), padded(points.iter().map(|p| p.1)));
    let ranges = equal_aspect(ranges, plot_pixels(area.dim_in_pixel(), title, labels)?);
    let mut chart = chart_on(area, title, ranges, labels)?;
    let start = points[0];
    chart.draw_series(LineSeries::new(points, colour(2).stroke_width(2))).map_err(err)?;
    chart.draw_series(std::iter::once(Circle::new(start, 5, BLACK.filled()))).map_err(err)?;
    Ok(())
}

/// The size (px) of the plotting area [`chart_on`] leaves in an area of
/// `size`: laid out once on a scratch figure, so that it is the layout's
/// own and not a copy of its margins.
fn plot_pixels(size: (u32, u32), title: &str, labels: (&str, &str)) -> Result<(u32, u32), String> {
    let mut scratch = String::new();
    let area = SVGBackend::with_string(&mut scratch, size).into_drawing_area();
    let chart = chart_on(&area, title, (0.0..1.0, 0.0..1.0), labels)?;
    Ok(chart.plotting_area().dim_in_pixel())
}

/// `ranges` widened about their centres so that a unit spans as many
/// pixels across as up in a plotting area of `pixels`.
fn equal_aspect((xr, yr): (Range<f64>, Range<f64>), pixels: (u32, u32)) -> (Range<f64>, Range<f64>) {
    let (w, h) = (f64::from(pixels.0.max(1)), f64::from(pixels.1.max(1)));
    let per_pixel = ((xr.end - xr.start) / w).max((yr.end - yr.start) / h);
    let about = |r: Range<f64>, px: f64| {
        let (mid, half) = (0.5 * (r.start + r.end), 0.5 * per_pixel * px);
        mid - half..mid + half
    };
    (about(xr, w), about(yr, h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_aspect_keeps_the_data_and_one_scale() {
        let (x, y) = equal_aspect((-0.2..0.2, -1.0..-0.9), (300, 200));
        assert!(x.start <= -0.2 && x.end >= 0.2 && y.start <= -1.0 && y.end >= -0.9);
        let (sx, sy) = ((x.end - x.start) / 300.0, (y.end - y.start) / 200.0);
        assert!((sx - sy).abs() < 1e-15 * sx, "{sx} vs {sy} m per pixel");
        // The wider range sets the scale and keeps its span.
        assert!((x.end - x.start - 0.4).abs() < 1e-15);
    }

    #[test]
    fn ticks_beyond_a_million_are_scientific() {
        assert_eq!(tick(&2.5e6), "2.5e6");
        assert_eq!(tick(&-3e300), "-3.0e300");
        assert_eq!(tick(&0.25), "0.25");
        assert_eq!(tick(&1500.0), "1500.0");
        assert_eq!(tick(&-1e-17), "0.0");
    }
}
