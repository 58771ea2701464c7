//! `delta plot`: SVG figures in the manner of the paper's Figs. 6-10 through
//! the `plotters` crate: torques over time per joint, the per-joint mean
//! error with standard-deviation bars, and the platform path in top and
//! side views. Text is written as SVG text in a generic sans-serif family
//! (plotters' built-in metrics lay it out), so no font file is needed.

use crate::cli::{PlotArgs, PlotKind};
use crate::commands::compare::{load, statistics, Loaded};
use crate::io::columns::Columns;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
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
/// over the row number when the file has no `t`).
fn torques(data: &Loaded, actual: &str, svg: &mut String) -> Result<(), String> {
    let n = data.actual.len();
    let x: Vec<f64> = match &data.t {
        Some(t) if t.iter().all(Option::is_some) => t.iter().map(|v| v.unwrap_or(0.0)).collect(),
        _ => (0..n).map(|k| k as f64).collect(),
    };
    let x_label = if data.t.is_some() { "t (s)" } else { "row" };
    let root = SVGBackend::with_string(svg, (WIDTH, 3 * 320)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let panels = root.split_evenly((3, 1));
    for (j, panel) in panels.iter().enumerate() {
        let mut series: Vec<(String, Vec<(f64, f64)>)> = vec![(
            format!("{actual} (actual)"),
            data.actual.iter().zip(&x).filter_map(|(a, &t)| a.map(|a| (t, a[j]))).collect(),
        )];
        for s in &data.estimates {
            let points = s.rows.iter().zip(&x).filter_map(|(e, &t)| match e {
                Some(Ok(e)) => Some((t, e[j])),
                _ => None,
            });
            series.push((s.name.clone(), points.collect()));
        }
        let xr = padded(x.iter().copied());
        let yr = padded(series.iter().flat_map(|s| s.1.iter().map(|p| p.1)));
        let mut chart = chart_on(panel, &format!("joint {}", j + 1), (xr, yr), (x_label, "torque (N m)"))?;
        for (k, (name, points)) in series.into_iter().enumerate() {
            let colour = COLOURS[k % COLOURS.len()];
            chart
                .draw_series(LineSeries::new(points, colour.stroke_width(2)))
                .map_err(err)?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(2)));
        }
        legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    }
    root.present().map_err(err)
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
        .light_line_style(WHITE)
        .draw()
        .map_err(err)?;
    Ok(chart)
}

/// The legend, framed, at `at`.
fn legend<'a, 'b: 'a>(chart: &mut Chart<'a, 'b>, at: SeriesLabelPosition) -> Result<(), String> {
    chart
        .configure_series_labels()
        .position(at)
        .label_font(("sans-serif", 15))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()
        .map_err(err)
}

/// The per-joint mean error of each estimate with bars of one standard
/// deviation either side (the paper's Fig. 10).
fn errors(data: &Loaded, actual: &str, svg: &mut String) -> Result<(), String> {
    let stats = statistics(data)?;
    let root = SVGBackend::with_string(svg, (WIDTH, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let yr = padded(
        stats.iter().flat_map(|(_, s)| (0..3).flat_map(move |j| [s.mean[j] - s.std[j], s.mean[j] + s.std[j], 0.0])),
    );
    let mut chart = ChartBuilder::on(&root)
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
        .light_line_style(WHITE)
        .draw()
        .map_err(err)?;
    let width = 0.6 / stats.len() as f64;
    for (k, (name, s)) in stats.iter().enumerate() {
        let colour = COLOURS[(k + 1) % COLOURS.len()];
        let offset = (k as f64 - (stats.len() as f64 - 1.0) / 2.0) * width;
        let bars = (0..3).map(|j| {
            let x = j as f64 + 1.0 + offset;
            ErrorBar::new_vertical(x, s.mean[j] - s.std[j], s.mean[j], s.mean[j] + s.std[j], colour.filled(), 12)
        });
        chart
            .draw_series(bars)
            .map_err(err)?
            .label(name.clone())
            .legend(move |(x, y)| Circle::new((x + 10, y), 5, colour.filled()));
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight)?;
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
    let root = SVGBackend::with_string(svg, (WIDTH, 460)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (top, side) = root.split_horizontally(WIDTH / 2);
    view(&top, "top view", ("x (m)", "y (m)"), points.iter().map(|p| (p[0], p[1])).collect())?;
    view(&side, "side view", ("x (m)", "z (m)"), points.iter().map(|p| (p[0], p[2])).collect())?;
    root.present().map_err(err)
}

fn view(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    title: &str,
    (xl, yl): (&str, &str),
    points: Vec<(f64, f64)>,
) -> Result<(), String> {
    let xr = padded(points.iter().map(|p| p.0));
    let yr = padded(points.iter().map(|p| p.1));
    let mut chart = chart_on(area, title, (xr, yr), (xl, yl))?;
    let colour = COLOURS[2];
    let start = points[0];
    chart
        .draw_series(LineSeries::new(points, colour.stroke_width(2)))
        .map_err(err)?
        .label("platform path")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(2)));
    chart
        .draw_series(std::iter::once(Circle::new(start, 5, BLACK.filled())))
        .map_err(err)?
        .label("start")
        .legend(|(x, y)| Circle::new((x + 10, y), 5, BLACK.filled()));
    // Below the middle: the presets travel high and stop at the sides.
    legend(&mut chart, SeriesLabelPosition::LowerMiddle)
}
