//! `delta plot`: each figure is valid SVG with one polyline (or marker) per
//! series and the expected number of points, and renders (resvg) to a
//! picture that is neither empty nor a blot; bad input writes nothing.

use crate::common;

use crate::common::cli::{assert_refused, delta};
use std::path::{Path, PathBuf};
use std::process::Output;

fn tmp(name: &str) -> PathBuf {
    common::cli::scratch("cli_plot", name)
}

/// A file with the state of the `center` preset and its M_f torques, under
/// names starting with `tag` (the tests run in parallel).
fn torque_file(tag: &str) -> (PathBuf, usize) {
    let traj = tmp(&format!("{tag}-center.csv"));
    let o = delta(&["trajectory", "--preset", "center", "--rate", "500", "--out", traj.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let with_tau = tmp(&format!("{tag}-center-f.csv"));
    let o = delta(&[
        "torque",
        "--model",
        "f",
        "--impl",
        "generated",
        "--keep",
        "--input",
        traj.to_str().unwrap(),
        "--out",
        with_tau.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let rows = std::fs::read_to_string(&with_tau).unwrap().lines().count() - 1;
    (with_tau, rows)
}

/// The points (pixels) of each polyline in `svg`.
fn polyline_points(svg: &str) -> Vec<Vec<(f64, f64)>> {
    svg.split("<polyline")
        .skip(1)
        .map(|p| {
            let points = p.split("points=\"").nth(1).and_then(|r| r.split('"').next()).unwrap_or("");
            points
                .split_whitespace()
                .map(|xy| {
                    let (x, y) = xy.split_once(',').expect("x,y");
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect()
        })
        .collect()
}

/// The number of points of each polyline in `svg`.
fn polylines(svg: &str) -> Vec<usize> {
    polyline_points(svg).iter().map(Vec::len).collect()
}

/// The points of the polylines of `svg` with at least `min` of them.
fn series_points(svg: &str, min: usize) -> Vec<(f64, f64)> {
    polyline_points(svg).into_iter().filter(|p| p.len() >= min).flatten().collect()
}

/// The legend frames of `svg` (x0, y0, x1, y1): the unfilled rectangles
/// stroked black (the charts' own rectangles are filled).
fn legend_frames(svg: &str) -> Vec<(f64, f64, f64, f64)> {
    let attr = |r: &str, name: &str| -> Option<f64> {
        r.split(&format!(" {name}=\"")).nth(1)?.split('"').next()?.parse().ok()
    };
    svg.split("<rect")
        .skip(1)
        .map(|r| r.split("/>").next().unwrap_or(""))
        .filter(|r| r.contains("fill=\"none\"") && r.contains("stroke=\"#000000\""))
        .filter_map(|r| {
            let (x, y) = (attr(r, "x")?, attr(r, "y")?);
            Some((x, y, x + attr(r, "width")?, y + attr(r, "height")?))
        })
        .collect()
}

/// Every figure has one legend frame, and no point of a series (of at
/// least `min` points) falls inside it.
fn legend_clear_of_data(svg: &str, min: usize, figure: &str) {
    let frames = legend_frames(svg);
    assert_eq!(frames.len(), 1, "{figure}: one legend frame");
    let points = series_points(svg, min);
    assert!(!points.is_empty(), "{figure}: series drawn");
    for &(x0, y0, x1, y1) in &frames {
        let inside = points.iter().filter(|&&(x, y)| x >= x0 && x <= x1 && y >= y0 && y <= y1).count();
        assert_eq!(inside, 0, "{figure}: {inside} points under the legend ({x0}, {y0})-({x1}, {y1})");
    }
}

/// Parses `svg` (an XML error fails here) and renders it; returns the
/// fraction of pixels that are not white.
fn ink(svg: &str) -> f64 {
    let mut opt = resvg::usvg::Options::default();
    opt.fontdb_mut().load_system_fonts();
    let tree = resvg::usvg::Tree::from_str(svg, &opt).expect("valid SVG");
    let size = tree.size().to_int_size();
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height()).unwrap();
    resvg::render(&tree, resvg::tiny_skia::Transform::default(), &mut pixmap.as_mut());
    let pixels = pixmap.pixels();
    let inked = pixels.iter().filter(|p| p.alpha() > 0 && (p.red() < 240 || p.green() < 240 || p.blue() < 240)).count();
    inked as f64 / pixels.len() as f64
}

fn plot(kind: &str, input: &Path, extra: &[&str], out: &Path) -> Output {
    let mut args = vec!["plot", kind, "--input", input.to_str().unwrap(), "--out", out.to_str().unwrap()];
    args.extend(extra);
    delta(&args)
}

#[test]
fn torques_errors_and_path_figures_hold_their_series_and_render() {
    let (file, rows) = torque_file("good");
    // Torques: three panels, each with the actual torque and two estimates.
    let out = tmp("torques.svg");
    let o = plot("torques", &file, &["--model", "s", "--model", "fp"], &out);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(&out).unwrap();
    let series = polylines(&svg).into_iter().filter(|&n| n == rows).count();
    assert_eq!(series, 3 * 3, "one polyline of {rows} points per series and joint");
    for label in ["joint 1", "joint 3", "torque (N m)", "t (s)", "tau (actual)", "M_s", "M_fp"] {
        assert!(svg.contains(label), "{label}");
    }
    let i = ink(&svg);
    assert!(i > 0.01 && i < 0.5, "torques: {i} of the pixels inked");
    legend_clear_of_data(&svg, rows, "torques");
    // Errors: a marker per estimate and joint, and one per legend entry.
    let out = tmp("errors.svg");
    let o = plot("errors", &file, &["--model", "s", "--model", "fp"], &out);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(&out).unwrap();
    assert_eq!(svg.matches("<circle").count(), 2 * 3 + 2);
    assert!(svg.contains("error (N m)") && svg.contains("joint"));
    let i = ink(&svg);
    assert!(i > 0.005 && i < 0.5, "errors: {i}");
    assert_eq!(legend_frames(&svg).len(), 1, "errors: one legend frame");
    let frame = legend_frames(&svg)[0];
    let bars_x: Vec<f64> = svg
        .split("<circle")
        .skip(1)
        .filter_map(|c| c.split(" cx=\"").nth(1)?.split('"').next()?.parse().ok())
        .collect();
    let under = bars_x.iter().filter(|&&x| x >= frame.0 && x <= frame.2).count();
    assert_eq!(under, 2, "errors: only the legend's own two markers lie in its column");
    // Path: the path in two views.
    let out = tmp("path.svg");
    let o = plot("path", &file, &[], &out);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(&out).unwrap();
    assert_eq!(polylines(&svg).into_iter().filter(|&n| n == rows).count(), 2);
    assert!(svg.contains("top view") && svg.contains("side view") && svg.contains("z (m)"));
    let i = ink(&svg);
    assert!(i > 0.005 && i < 0.5, "path: {i}");
    legend_clear_of_data(&svg, rows, "path");
}

#[test]
fn bad_input_writes_no_figure() {
    let (file, _) = torque_file("bad");
    let no_xyz = tmp("no-xyz.csv");
    std::fs::write(&no_xyz, "t,tau1,tau2,tau3\n0,1,2,3\n").unwrap();
    // The actual torque's second column left blank: every row lacks it.
    let text = std::fs::read_to_string(&file).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let tau2 = header.iter().position(|&c| c == "tau2").unwrap();
    let blanked: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(k, line)| {
            let mut cells: Vec<&str> = line.split(',').collect();
            if k > 0 {
                cells[tau2] = "";
            }
            cells.join(",")
        })
        .collect();
    let blank_tau = tmp("blank-tau2.csv");
    std::fs::write(&blank_tau, blanked.join("\n") + "\n").unwrap();
    let blank_xyz = tmp("blank-xyz.csv");
    std::fs::write(&blank_xyz, "t,x,y,z\n0,,0,-0.9\n").unwrap();
    let cases: Vec<(&str, &Path, Vec<&str>, &str, &str)> = vec![
        ("torques", &file, vec![], "fig.svg", "give at least one --estimate"),
        ("torques", &file, vec!["--estimate", "est"], "fig.svg", "missing column 'est1'"),
        ("path", &no_xyz, vec![], "fig.svg", "missing column 'x' (the platform path)"),
        ("torques", &blank_tau, vec!["--model", "s"], "fig.svg", "M_s: no row could be compared"),
        ("path", &blank_xyz, vec![], "fig.svg", "blank-xyz.csv: no row has a platform position"),
        ("errors", &file, vec!["--model", "s"], "fig.png", "the figure is SVG"),
    ];
    for (kind, input, extra, name, message) in cases {
        let out = tmp(name);
        let o = plot(kind, input, &extra, &out);
        assert_refused(&o, &out, message, kind);
    }
}
