//! The emitted C timed as C callers use it: `benches/c/bench.c` compiled by
//! the system compiler at `-O2` with the emitted sources in one build, as a
//! PLC or controller project compiles them (the calls cross translation
//! units, with no FFI), and again with the header-only form (`--c-inline`),
//! where the compiler can inline the entry points into the caller's loop.
//! Every entry point of every model, over the same 1,000 states as the
//! criterion benchmark (`evaluation.rs`).
//!
//! `cargo bench --bench c_program` (without `--bench`, as `cargo test
//! --benches` runs it, one short pass checks that it builds and runs).

use delta_codegen::builder::write_all;
use delta_codegen::emit::Trig;
use delta_codegen::Builder;
use delta_runtime::sample::{consistent_states, Limits};
use delta_runtime::Params;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const STATES: usize = 1000;
const FLAGS: &[&str] = &["-std=c99", "-O2", "-Wall", "-Wextra", "-Wpedantic", "-Werror"];

/// Generates the C into `dir` (header-only when `inline`, with sines and
/// cosines by `trig`) and builds the benchmark program there.
fn build(dir: &Path, inline: bool, trig: Trig) -> Result<PathBuf, String> {
    let _ = std::fs::remove_dir_all(dir);
    let (_, files) = Builder::all().c_inline(inline).trig(trig).c_files().map_err(|e| e.to_string())?;
    write_all(dir, &files).map_err(|e| e.to_string())?;
    let bench = Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/c/bench.c");
    let exe = dir.join("bench");
    let mut cmd = Command::new("gcc");
    cmd.args(FLAGS).arg("-I").arg(dir).arg(&bench);
    // Every model's file and, with the table kernel, delta_trig.c.
    for f in files.iter().filter(|f| f.path.ends_with(".c")) {
        cmd.arg(dir.join(&f.path));
    }
    let out = cmd.arg("-o").arg(&exe).arg("-lm").output().map_err(|e| format!("gcc: {e}"))?;
    if !out.status.success() {
        return Err(format!("gcc failed:\n{}", String::from_utf8_lossy(&out.stderr)));
    }
    Ok(exe)
}

/// Runs the program: per entry point `(model, form, ns per evaluation)`.
fn run(exe: &Path, input: &str, passes: u32, rounds: u32) -> Result<Vec<(String, String, f64)>, String> {
    let mut child = Command::new(exe)
        .args([passes.to_string(), rounds.to_string()])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("{}: {e}", exe.display()))?;
    child.stdin.take().ok_or("no stdin")?.write_all(input.as_bytes()).map_err(|e| e.to_string())?;
    let out = child.wait_with_output().map_err(|e| e.to_string())?;
    if !out.status.success() {
        return Err(format!("{} failed: {}", exe.display(), String::from_utf8_lossy(&out.stderr)));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    text.lines()
        .map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            let [model, form, ns, failed] = f[..] else { return Err(format!("unexpected line {l:?}")) };
            if failed != "0" {
                return Err(format!("{model} {form}: {failed} calls failed on consistent states"));
            }
            let ns: f64 = ns.parse().map_err(|_| format!("unexpected time {ns:?}"))?;
            Ok((model.to_string(), form.to_string(), ns))
        })
        .collect()
}

fn main() -> Result<(), String> {
    // `cargo bench` passes `--bench`; `cargo test --benches` does not.
    let measuring = std::env::args().any(|a| a == "--bench");
    let (passes, rounds) = if measuring { (200, 21) } else { (1, 1) };
    let p = Params::d3_1200();
    let states = consistent_states(&p, 2022, STATES, &Limits::default());
    let mut input: String = p.fields().iter().map(|f| format!("{:e} ", f.1)).collect();
    let _ = writeln!(input, "\n{}", states.len());
    for s in &states {
        for v in [s.x, s.xd, s.xdd, s.th, s.thd, s.thdd].concat() {
            let _ = write!(input, "{v:e} ");
        }
        input.push('\n');
    }
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("c_program");
    // Kept beside the programs, to rerun them by hand: `bench 200 21 < states.txt`.
    std::fs::create_dir_all(&root).map_err(|e| e.to_string())?;
    std::fs::write(root.join("states.txt"), &input).map_err(|e| e.to_string())?;
    let separate = run(&build(&root.join("separate"), false, Trig::Poly)?, &input, passes, rounds)?;
    let inline = run(&build(&root.join("inline"), true, Trig::Poly)?, &input, passes, rounds)?;
    let libm = run(&build(&root.join("libm"), false, Trig::Libm)?, &input, passes, rounds)?;
    println!("C benchmark program (gcc {}), D3-1200, {STATES} states, median of {rounds} rounds", FLAGS.join(" "));
    println!("| model | entry point | separate .c files | header-only (--c-inline) | separate, --trig libm |");
    println!("|---|---|---|---|---|");
    for (((model, form, a), (_, _, b)), (_, _, l)) in separate.iter().zip(&inline).zip(&libm) {
        println!("| {model} | {form} | {a:.1} ns | {b:.1} ns | {l:.1} ns |");
    }
    Ok(())
}
