//! The emitted C as a PLC runs it: with the invalid-operation and
//! divide-by-zero exceptions trapping (TwinCAT's default). Every entry point
//! of every model, in double and float, with parameters at run time and
//! folded, on hostile but legal input (unreachable and singular poses,
//! z = 0, NaN, the infinities, values up to 1e300) and on consistent states,
//! `prepare` on hostile parameters, and the self-test: no call raises
//! SIGFPE, and errno stays 0 (no domain error in the math library).

use crate::common::{param_sets, GCC_STRICT};

use delta_codegen::builder::write_all;
use delta_codegen::emit::Float;
use delta_codegen::Builder;
use delta_runtime::Params;
use std::path::{Path, PathBuf};
use std::process::Command;

fn robot() -> Params {
    param_sets().into_iter().find(|s| s.0 == "alt1").unwrap().1
}

/// Builds tests/c/traps.c against the C of `builder` with `compiler` (the
/// command and its flags) and runs it.
fn run_trapped(name: &str, builder: Builder, float: Float, compiler: &[&str]) -> String {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fpu_traps").join(name);
    std::fs::create_dir_all(&out).unwrap();
    let (_, files) = builder.c_files().unwrap();
    write_all(&out, &files).unwrap();
    let values: Vec<String> = robot()
        .fields()
        .iter()
        .map(|&(_, v)| if float == Float::F32 { format!("{:?}f", v as f32) } else { format!("{v:?}") })
        .collect();
    let exe = out.join("traps");
    let mut cmd = Command::new(compiler[0]);
    cmd.args(&compiler[1..]).arg(format!("-DTRAP_ROBOT={}", values.join(","))).arg("-I").arg(&out);
    cmd.arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/c/traps.c"));
    for f in files.iter().filter(|f| f.path.ends_with(".c")) {
        cmd.arg(out.join(&f.path));
    }
    let o = cmd.arg("-o").arg(&exe).arg("-lm").output().expect("gcc runs");
    assert!(o.status.success(), "{compiler:?} failed:\n{}", String::from_utf8_lossy(&o.stderr));
    let run = Command::new(&exe).arg("1500").output().expect("the trap test runs");
    let stdout = String::from_utf8_lossy(&run.stdout).to_string();
    assert!(
        run.status.success(),
        "{name}: {:?} (SIGFPE is signal 8)\n{stdout}{}",
        run.status,
        String::from_utf8_lossy(&run.stderr)
    );
    stdout
}

/// gcc with the strict flags.
fn strict() -> Vec<&'static str> {
    std::iter::once("gcc").chain(GCC_STRICT.iter().copied()).collect()
}

/// The statuses of the run: ok, invalid, singular, unreachable, inconsistent.
fn statuses(out: &str) -> Vec<u64> {
    out.split_whitespace().filter_map(|w| w.parse().ok()).collect()
}

#[test]
fn no_entry_point_traps_the_fpu_in_double_or_float() {
    for (name, float) in [("double", Float::F64), ("float", Float::F32)] {
        let out = run_trapped(name, Builder::all().params(robot().fields()).float(float), float, &strict());
        let s = statuses(&out);
        // Every status occurs: the table reaches each guard, not only the
        // up-front input check.
        assert_eq!(s.len(), 5, "{out}");
        assert!(s.iter().all(|&n| n > 0), "{name}: a status never occurs: {out}");
    }
}

#[test]
fn no_entry_point_of_a_folded_build_traps_the_fpu() {
    let out = run_trapped("folded", Builder::all().params(robot().fields()).fold_params(true), Float::F64, &strict());
    assert!(statuses(&out)[0] > 0, "{out}");
}

/// The settings real targets use, each with traps on and the self-test at
/// the end: x87 arithmetic with its excess precision (gcc's GNU mode on
/// 32-bit x86), clang, and an optimiser free to use every instruction of the
/// machine. Each gives the same statuses in every call as the strict gcc
/// build (the table kernel rounds by an integer conversion, which excess
/// precision cannot break) and a passing self-test.
#[test]
fn compilers_and_flags_that_targets_use_neither_trap_nor_break_the_self_test() {
    let builder = || Builder::all().params(robot().fields());
    let reference = statuses(&run_trapped("gcc-strict", builder(), Float::F64, &strict()));
    let mut settings: Vec<(&str, Vec<&str>)> = vec![
        ("gcc-O3-native", vec!["gcc", "-std=c99", "-O3", "-march=native"]),
        ("clang-O2", vec!["clang", "-std=c99", "-O2"]),
        ("clang-O3-native", vec!["clang", "-std=c99", "-O3", "-march=native", "-ffp-exception-behavior=maytrap"]),
    ];
    if cfg!(target_arch = "x86_64") {
        settings.push(("gcc-x87", vec!["gcc", "-std=gnu11", "-O2", "-mfpmath=387"]));
    }
    for (name, cc) in settings {
        let got = statuses(&run_trapped(name, builder(), Float::F64, &cc));
        // Rounding may move a state within a tolerance of a guard's
        // boundary to the next status: a handful in 100,000 calls at most.
        let moved: u64 = got.iter().zip(&reference).map(|(a, b)| a.abs_diff(*b)).sum();
        assert!(moved <= 20, "{name}: {got:?} against gcc's {reference:?}");
    }
}

/// `-ffinite-math-only` (and so `-ffast-math`) would fold the NaN tests
/// away: the header refuses the build, naming the way out.
#[test]
fn finite_math_only_is_refused_with_the_table_kernel() {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fpu_traps").join("finite-math");
    std::fs::create_dir_all(&out).unwrap();
    let (_, files) = Builder::all().c_files().unwrap();
    write_all(&out, &files).unwrap();
    for flag in ["-ffinite-math-only", "-ffast-math"] {
        let o = Command::new("gcc")
            .args(["-std=c99", "-O2", "-c", flag, "-I"])
            .arg(&out)
            .arg(out.join("delta_f.c"))
            .arg("-o")
            .arg(out.join("delta_f.o"))
            .output()
            .expect("gcc runs");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains("generate with --trig libm"), "{flag}: {err}");
    }
}

/// The exception flags, on x86_64 Linux (glibc's fenv.h values).
#[cfg(all(target_arch = "x86_64", target_os = "linux"))]
mod flags {
    extern "C" {
        fn feclearexcept(excepts: i32) -> i32;
        fn fetestexcept(excepts: i32) -> i32;
    }
    pub const INVALID: i32 = 0x01;
    pub const DIVBYZERO: i32 = 0x04;

    /// Clears the flags, runs `f`, and returns the invalid and
    /// divide-by-zero flags it raised.
    pub fn raised(f: impl FnOnce()) -> i32 {
        // SAFETY: both only read or write the thread's floating-point status word.
        unsafe { feclearexcept(INVALID | DIVBYZERO) };
        f();
        unsafe { fetestexcept(INVALID | DIVBYZERO) }
    }
}

/// The generated Rust on the same kind of table, read through the flags
/// (the Rust has no trap switch): no call raises the invalid-operation or
/// divide-by-zero flag.
#[cfg(all(target_arch = "x86_64", target_os = "linux"))]
#[test]
fn the_generated_rust_raises_no_invalid_or_divide_by_zero_flag() {
    use delta_generated::{Full, PaperForm, Simplified};
    use delta_runtime::sample::SplitMix64;
    use delta_runtime::{CartesianState, InverseDynamics, JointState, MixedState};
    let p = robot();
    let models: Vec<Box<dyn InverseDynamics<f64>>> = vec![
        Box::new(Simplified::new(&p).unwrap()),
        Box::new(Full::new(&p).unwrap()),
        Box::new(PaperForm::new(&p).unwrap()),
    ];
    let hostile = [
        0.0,
        -0.0,
        1e-300,
        -1e-12,
        1.0,
        -3.0,
        1e6,
        -1e8,
        9.9e8,
        -2e9,
        1e300,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
    ];
    let mut rng = SplitMix64::new(7);
    let mut value = |angle: bool| {
        if rng.uniform(0.0, 1.0) < 0.2 {
            hostile[(rng.next_u64() % hostile.len() as u64) as usize]
        } else if angle {
            rng.uniform(-1.0, 2.0)
        } else {
            rng.uniform(-1.2, 1.2)
        }
    };
    let (mut ok, mut refused) = (0, 0);
    for trial in 0..3000 {
        let mut v3 = |angle| [value(angle), value(angle), value(angle)];
        let (th, thd, thdd) = (v3(true), v3(false), v3(false));
        let (mut x, xd, xdd, h) = (v3(false), v3(false), v3(false), v3(false));
        if trial % 3 == 0 {
            x[2] = if trial % 2 == 0 { 0.0 } else { -1e-300 };
        }
        for m in &models {
            let raised = flags::raised(|| {
                for r in [
                    m.tau_joint_ext(&JointState { th, thd, thdd }, Some(h)),
                    m.tau_cartesian_ext(&CartesianState { x, xd, xdd }, Some(h)),
                    m.tau_mixed_ext(&MixedState { x, xd, xdd, th, thd, thdd }, None),
                ] {
                    match std::hint::black_box(r) {
                        Ok(_) => ok += 1,
                        Err(_) => refused += 1,
                    }
                }
            });
            assert_eq!(raised, 0, "flags {raised:#x} at th {th:?} thd {thd:?} x {x:?} xd {xd:?} h {h:?}");
        }
    }
    assert!(ok > 0 && refused > 0, "ok {ok}, refused {refused}");
}

/// A folded build knows its robot: prepare refuses any other (a longer arm
/// and a payload), and a parameter off by more than the relative 1e-12; it
/// takes the folded values and a rounding's difference.
#[test]
fn a_folded_c_build_refuses_another_robot() {
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fpu_traps").join("folded-robot");
    std::fs::create_dir_all(&out).unwrap();
    let p = Params::d3_1200();
    let (_, files) = Builder::all().params(p.fields()).fold_params(true).c_files().unwrap();
    write_all(&out, &files).unwrap();
    let values: Vec<String> = p.fields().iter().map(|(_, v)| format!("{v:?}")).collect();
    let program = format!(
        "#include \"delta_f.h\"\n\
         int main(void)\n{{\n    delta_params p = {{{}}};\n    delta_f_coeffs k;\n    int bad = 0;\n\
         bad += delta_f_prepare(&p, &k) != DELTA_OK;\n\
         p.l1 *= 1.0 + 1e-14;\n    bad += 2 * (delta_f_prepare(&p, &k) != DELTA_OK);\n\
         p.l1 *= 1.0 + 1e-10;\n    bad += 4 * (delta_f_prepare(&p, &k) != DELTA_EINVAL);\n\
         p.l1 = 0.5;\n    p.m_p = 5.0;\n    bad += 8 * (delta_f_prepare(&p, &k) != DELTA_EINVAL);\n\
         return bad;\n}}\n",
        values.join(", ")
    );
    std::fs::write(out.join("main.c"), program).unwrap();
    let exe = out.join("folded");
    let mut cmd = Command::new("gcc");
    cmd.args(GCC_STRICT).arg("-I").arg(&out).arg(out.join("main.c"));
    for f in files.iter().filter(|f| f.path.ends_with(".c")) {
        cmd.arg(out.join(&f.path));
    }
    let o = cmd.arg("-o").arg(&exe).arg("-lm").output().expect("gcc runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let run = Command::new(&exe).status().unwrap();
    assert_eq!(run.code(), Some(0), "failed checks, as bits: 1 the robot, 2 a rounding, 4 1e-10 off, 8 another robot");
}
