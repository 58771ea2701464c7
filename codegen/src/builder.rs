//! The public entry point for build scripts and the command-line tool: a
//! small builder with defaults that work, one call that writes the files,
//! and errors as values naming what is wrong.

use crate::derive::Model;
use crate::elaborate::selftest::SelfTest;
use crate::emit::c::CBackend;
use crate::emit::rust::RustBackend;
use crate::emit::{Backend, File, Float, ModelProgram, Trig};
use crate::optimize::Options;
use crate::pipeline::{self, PipelineError};
use crate::signature::{check_params, PARAMS};
use std::fmt;
use std::path::{Path, PathBuf};

/// Generates code for one or more models.
///
/// Defaults: parameters read at run time (a `prepare` step computes the
/// coefficients once per robot), `double` C, sine and cosine from the
/// bounded-range table kernel ([`Trig::Poly`]; [`Builder::trig`] selects the
/// math library's instead), the optimiser's default rules.
///
/// ```
/// use delta_codegen::{emit::Float, Builder, Model};
/// let dir = std::env::temp_dir().join("delta-codegen-doc");
/// let written = Builder::new(Model::Simplified).float(Float::F32).emit_c(&dir)?;
/// let names: Vec<_> = written.iter().map(|w| w.path.file_name().unwrap().to_owned()).collect();
/// assert_eq!(names, ["delta_common.h", "delta_trig.c", "delta_s.h", "delta_s.c"]);
///
/// // Without writing: the programs and their operation counts.
/// let programs = Builder::new(Model::Full).programs()?;
/// let mixed = programs[0].first()?;
/// assert_eq!(mixed.signature.name, "tau_mixed");
/// assert_eq!(mixed.model_counts.total(), 179); // 164 and the joint friction's 15
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug)]
pub struct Builder {
    models: Vec<Model>,
    params: Option<Vec<(String, f64)>>,
    fold_params: bool,
    float: Float,
    c_inline: bool,
    trig: Trig,
    options: Options,
    selftest: bool,
    plcopen: bool,
}

/// A file the builder wrote (or found up to date).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Written {
    /// Where.
    pub path: PathBuf,
    /// Whether its content changed (files are only rewritten when it does).
    pub changed: bool,
}

/// Why generation failed.
#[derive(Debug)]
pub enum BuildError {
    /// A parameter is missing, unknown or invalid.
    Params(String),
    /// A stage of the pipeline failed (optimisation or elaboration).
    Pipeline(PipelineError),
    /// The emitter could not write the program.
    Emit(Model, String),
    /// A file could not be written.
    Io(PathBuf, std::io::Error),
    /// The model list is empty.
    NoModels,
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BuildError::Params(e) => write!(f, "invalid parameters: {e}"),
            BuildError::Pipeline(e) => write!(f, "{e}"),
            BuildError::Emit(m, e) => write!(f, "{m}: {e}"),
            BuildError::Io(p, e) => write!(f, "{}: {e}", p.display()),
            BuildError::NoModels => write!(f, "no model selected"),
        }
    }
}

impl std::error::Error for BuildError {}

impl From<PipelineError> for BuildError {
    fn from(e: PipelineError) -> Self {
        BuildError::Pipeline(e)
    }
}

impl Builder {
    /// A builder for one model, parameters at run time, `double` C.
    pub fn new(model: Model) -> Self {
        Builder {
            models: vec![model],
            params: None,
            fold_params: false,
            float: Float::F64,
            c_inline: false,
            trig: Trig::Poly,
            options: Options::default(),
            selftest: true,
            plcopen: false,
        }
    }

    /// A builder for all three models.
    pub fn all() -> Self {
        Builder { models: Model::ALL.to_vec(), ..Self::new(Model::Full) }
    }

    /// The models to generate.
    pub fn models(mut self, models: &[Model]) -> Self {
        self.models = models.to_vec();
        self
    }

    /// Concrete parameter values, by their docs/model.md names (`r_f`, `I2`, ...):
    /// folded into the code on request, and the robot of the C and
    /// Structured Text self-test (the D3-1200 without them).
    pub fn params<S: Into<String>>(mut self, values: impl IntoIterator<Item = (S, f64)>) -> Self {
        self.params = Some(values.into_iter().map(|(k, v)| (k.into(), v)).collect());
        self
    }

    /// The parameters in the TOML file at `path` (the keys of docs/model.md
    /// section 2, read exactly as `delta --params` reads them), validated.
    /// A build script using it should also print
    /// `cargo:rerun-if-changed=<path>`.
    ///
    /// ```no_run
    /// use delta_codegen::{Builder, Model};
    /// let out = std::env::var("OUT_DIR").unwrap();
    /// Builder::new(Model::Full).params_file("robots/d3-1200.toml")?.fold_params(true).emit_rust(&out)?;
    /// println!("cargo:rerun-if-changed=robots/d3-1200.toml");
    /// # Ok::<(), delta_codegen::BuildError>(())
    /// ```
    pub fn params_file(self, path: impl AsRef<Path>) -> Result<Self, BuildError> {
        let params = crate::params_file::load(Some(path.as_ref())).map_err(BuildError::Params)?;
        Ok(self.params(params.fields()))
    }

    /// Fold the parameters into the code as literal constants (needs
    /// [`Builder::params`]); `prepare` then has no coefficients to compute.
    pub fn fold_params(mut self, fold: bool) -> Self {
        self.fold_params = fold;
        self
    }

    /// The C scalar type.
    pub fn float(mut self, float: Float) -> Self {
        self.float = float;
        self
    }

    /// Header-only C: every function `static inline` in `delta_<m>.h` and no
    /// `.c` files, for callers who want their compiler to inline the entry
    /// points (a controller's tick compiled in one translation unit).
    pub fn c_inline(mut self, inline: bool) -> Self {
        self.c_inline = inline;
        self
    }

    /// How the code computes the sines and cosines of the joint angles: the
    /// table kernel ([`Trig::Poly`], the default) or the math library.
    pub fn trig(mut self, trig: Trig) -> Self {
        self.trig = trig;
        self
    }

    /// Whether the C and Structured Text carry `delta_<m>_selftest` (the
    /// default): a function that runs every entry point on states embedded
    /// by the generator and counts the results that differ from what the
    /// generator computed for them, to be called once on a new target.
    pub fn selftest(mut self, selftest: bool) -> Self {
        self.selftest = selftest;
        self
    }

    /// Whether the Structured Text files are also written as one PLCopen
    /// XML project, `delta_dynamics.xml` (the exchange format CODESYS and
    /// TwinCAT import).
    pub fn plcopen(mut self, plcopen: bool) -> Self {
        self.plcopen = plcopen;
        self
    }

    /// Optimiser settings.
    pub fn optimize_options(mut self, options: Options) -> Self {
        self.options = options;
        self
    }

    /// The given parameters, validated, in [`PARAMS`] order.
    fn given(&self) -> Result<Option<Vec<(String, f64)>>, BuildError> {
        let Some(values) = self.params.as_ref() else { return Ok(None) };
        check_params(values).map_err(BuildError::Params)?;
        // check_params has made sure that every parameter is there.
        Ok(Some(
            PARAMS
                .iter()
                .filter_map(|p| values.iter().find(|(k, _)| k == p.name).map(|v| (p.name.to_string(), v.1)))
                .collect(),
        ))
    }

    fn folded(&self) -> Result<Option<Vec<(String, f64)>>, BuildError> {
        if !self.fold_params {
            return Ok(None);
        }
        match self.given()? {
            Some(values) => Ok(Some(values)),
            None => Err(BuildError::Params("folding needs parameter values".into())),
        }
    }

    /// Derives, optimises and elaborates every model, with the self-test's
    /// cases unless [`Builder::selftest`] turned them off.
    pub fn programs(&self) -> Result<Vec<ModelProgram>, BuildError> {
        self.programs_with(self.selftest)
    }

    /// As [`Builder::programs`]; `selftest`: with the self-test's cases
    /// (the Rust has no self-test, so a robot for which none can be built
    /// does not stop its generation).
    fn programs_with(&self, selftest: bool) -> Result<Vec<ModelProgram>, BuildError> {
        if self.models.is_empty() {
            return Err(BuildError::NoModels);
        }
        let folded = self.folded()?;
        let robot: Vec<f64> = match self.given()? {
            Some(values) => values.iter().map(|v| v.1).collect(),
            None => pipeline::validation::D3_1200.to_vec(),
        };
        self.models
            .iter()
            .map(|&model| {
                let optimized = pipeline::optimized(model, &self.options)?;
                let mut program = optimized.elaborate(folded.as_deref())?;
                if selftest {
                    let mut robots = vec![optimized.selftest("the robot generated for", &robot)?];
                    // A folded build can only test its own robot.
                    if folded.is_none() {
                        robots.push(optimized.selftest(
                            "a synthetic robot, every parameter non-zero and distinct",
                            &pipeline::SYNTHETIC,
                        )?);
                    }
                    program.selftest = Some(SelfTest { robots });
                }
                Ok(program)
            })
            .collect()
    }

    /// The Rust files, without writing them.
    pub fn rust_files(&self) -> Result<(Vec<ModelProgram>, Vec<File>), BuildError> {
        let programs = self.programs_with(false)?;
        let files =
            RustBackend { trig: self.trig }.files(&programs).map_err(|e| BuildError::Emit(programs[0].model, e))?;
        Ok((programs, files))
    }

    /// The C files, without writing them.
    pub fn c_files(&self) -> Result<(Vec<ModelProgram>, Vec<File>), BuildError> {
        let programs = self.programs()?;
        let files = CBackend { float: self.float, inline: self.c_inline, trig: self.trig }
            .files(&programs)
            .map_err(|e| BuildError::Emit(programs[0].model, e))?;
        Ok((programs, files))
    }

    /// The Structured Text files (`delta_common.st`, `delta_<m>.st`, and
    /// `delta_dynamics.xml` with [`Builder::plcopen`]), without writing them.
    pub fn st_files(&self) -> Result<(Vec<ModelProgram>, Vec<File>), BuildError> {
        let programs = self.programs()?;
        let emit = |e| BuildError::Emit(programs[0].model, e);
        let mut files = crate::emit::st::StBackend { float: self.float }.files(&programs).map_err(emit)?;
        if self.plcopen {
            let project = crate::emit::plcopen_project(&files, "delta_dynamics").map_err(emit)?;
            files.push(project);
        }
        Ok((programs, files))
    }

    /// Writes `<module>.rs` per model into `dir`.
    pub fn emit_rust(&self, dir: impl AsRef<Path>) -> Result<Vec<Written>, BuildError> {
        write_all(dir.as_ref(), &self.rust_files()?.1)
    }

    /// Writes `delta_common.h` and `delta_<m>.h/.c` per model into `dir`.
    pub fn emit_c(&self, dir: impl AsRef<Path>) -> Result<Vec<Written>, BuildError> {
        write_all(dir.as_ref(), &self.c_files()?.1)
    }
}

/// That `dir` can hold the files: a directory, or nothing yet. The
/// command line asks before generating, so that a wrong path fails at once
/// rather than after the optimiser's seconds.
pub fn check_out_dir(dir: &Path) -> Result<(), BuildError> {
    if dir.exists() && !dir.is_dir() {
        // create_dir_all's own message is "File exists", which does not say
        // what is wrong with the path.
        let why = "not a directory: the files are written into one, a file per model";
        return Err(BuildError::Io(dir.to_path_buf(), std::io::Error::new(std::io::ErrorKind::NotADirectory, why)));
    }
    Ok(())
}

/// Writes each file into `dir` (created if needed), only when its content changed.
pub fn write_all(dir: &Path, files: &[File]) -> Result<Vec<Written>, BuildError> {
    check_out_dir(dir)?;
    std::fs::create_dir_all(dir).map_err(|e| BuildError::Io(dir.to_path_buf(), e))?;
    files
        .iter()
        .map(|f| {
            let path = dir.join(&f.path);
            let same = std::fs::read_to_string(&path).is_ok_and(|old| old == f.text);
            if !same {
                std::fs::write(&path, &f.text).map_err(|e| BuildError::Io(path.clone(), e))?;
            }
            Ok(Written { path, changed: !same })
        })
        .collect()
}
