//! An output file must not be one of the files the command reads: every
//! command reads its inputs before it writes, so writing over one would
//! lose it (`delta torque --input run.csv --out run.csv` replaced the
//! states with their torques).

use std::path::Path;

/// Refuses `out` when it names the same file as one of `inputs` (each with
/// the option that gave it), links and relative paths followed. An output
/// that does not exist yet cannot be an input.
pub fn check_not_an_input(out: &Path, inputs: &[(Option<&Path>, &str)]) -> Result<(), String> {
    let Ok(written) = out.canonicalize() else { return Ok(()) };
    for (path, option) in inputs {
        if path.and_then(|p| p.canonicalize().ok()).is_some_and(|read| read == written) {
            return Err(format!(
                "{}: the output is the file {option} reads, which writing it would destroy: choose another output",
                out.display()
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_file_by_another_name_is_refused_and_a_new_file_is_not() {
        let dir = std::env::temp_dir().join(format!("delta-outputs-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        let input = dir.join("in.csv");
        std::fs::write(&input, "t\n").unwrap();
        let other = dir.join("sub").join("..").join("in.csv");
        let err = check_not_an_input(&other, &[(None, "--params"), (Some(&input), "--input")]).unwrap_err();
        assert!(err.contains("the file --input reads"), "{err}");
        assert_eq!(check_not_an_input(&dir.join("new.csv"), &[(Some(&input), "--input")]), Ok(()));
        std::fs::write(dir.join("out.csv"), "t\n").unwrap();
        assert_eq!(check_not_an_input(&dir.join("out.csv"), &[(Some(&input), "--input")]), Ok(()));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
