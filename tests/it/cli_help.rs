//! Every command's `--help`, walked: one spelling per idea on the command
//! line. A flag that spells an idea a second way (`--output` beside
//! `--out`), or a help text that names a flag no command has (a spelling
//! left behind by a rename), fails; the old spellings still work, hidden.

use crate::common::cli::delta;

/// `(second spelling, the one the command line uses)`.
const SECOND_SPELLINGS: &[(&str, &str)] = &[
    ("--output", "--out"),
    ("--output-dir", "--out"),
    ("--out-dir", "--out"),
    ("--outdir", "--out"),
    ("--input-form", "--form"),
    ("--state-form", "--form"),
    ("--plant", "--model"),
    ("--models", "--model"),
    ("--param", "--params"),
    ("--parameters", "--params"),
    ("--robot", "--params"),
    ("--in", "--input"),
    ("--file", "--input"),
];

fn help(args: &[&str]) -> String {
    let o = delta(args);
    assert_eq!(o.status.code(), Some(0), "delta {}: {}", args.join(" "), String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).expect("UTF-8 help")
}

/// The subcommands `delta --help` lists (lines indented by exactly two
/// spaces under `Commands:`; wrapped descriptions are indented further).
fn commands() -> Vec<String> {
    let text = help(&["--help"]);
    let list = text.split("Commands:").nth(1).expect("a Commands: section");
    list.lines()
        .skip(1)
        .take_while(|l| !l.trim().is_empty())
        .filter(|l| l.starts_with("  ") && !l[2..].starts_with(' '))
        .map(|l| l.split_whitespace().next().unwrap().to_string())
        .filter(|c| c != "help")
        .collect()
}

/// The long flags a help text declares: its option lines, which clap
/// indents by at most six spaces (descriptions by ten).
fn declared(text: &str) -> Vec<String> {
    text.lines()
        .filter(|l| {
            let t = l.trim_start();
            t.starts_with('-') && l.len() - t.len() <= 6
        })
        .flat_map(|l| l.split([' ', ',', '=', '[', '<']).filter(|w| w.starts_with("--")).map(str::to_string))
        .collect()
}

/// Every `--flag` a help text names, declared or in prose.
fn mentioned(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let bytes = text.as_bytes();
    let mut i = 0;
    while let Some(k) = text[i..].find("--") {
        let start = i + k;
        let mut end = start + 2;
        while end < bytes.len()
            && (bytes[end].is_ascii_lowercase() || bytes[end].is_ascii_digit() || bytes[end] == b'-')
        {
            end += 1;
        }
        let word = text[start..end].trim_end_matches('-');
        let prose_dash = start > 0 && bytes[start - 1] == b'-';
        if word.len() > 2 && !prose_dash {
            out.push(word.to_string());
        }
        i = end.max(start + 2);
    }
    out
}

#[test]
fn every_command_spells_each_idea_one_way() {
    let commands = commands();
    assert!(commands.len() >= 10, "{commands:?}");
    let helps: Vec<(String, String)> = commands.iter().map(|c| (c.clone(), help(&[c, "--help"]))).collect();
    let all: Vec<String> = helps.iter().flat_map(|(_, h)| declared(h)).collect();
    for (command, text) in &helps {
        let flags = declared(text);
        assert!(flags.contains(&"--help".to_string()), "{command}: no --help among {flags:?}");
        for (second, one) in SECOND_SPELLINGS {
            assert!(
                !mentioned(text).iter().any(|f| f == second),
                "delta {command} --help names {second}: the command line spells it {one}"
            );
        }
        for m in mentioned(text) {
            assert!(all.contains(&m), "delta {command} --help names {m}, which no command has");
        }
    }
    // The flags the renames settled on are where they belong.
    for (command, flag) in [
        ("torque", "--out"),
        ("torque", "--form"),
        ("simulate", "--form"),
        ("compare", "--form"),
        ("identify", "--form"),
    ] {
        let text = &helps.iter().find(|(c, _)| c == command).unwrap().1;
        assert!(declared(text).iter().any(|f| f == flag), "delta {command} has no {flag}");
    }
}

#[test]
fn the_old_spellings_still_work_hidden() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli_help");
    std::fs::create_dir_all(&dir).unwrap();
    let input = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/trajectories/pick-and-place.csv");
    let (new, old) = (dir.join("new.csv"), dir.join("old.csv"));
    let run = |form: &str, out: &str, path: &std::path::Path| {
        let o = delta(&["torque", "--model", "f", form, "cartesian", "--input", input, out, path.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{form} {out}: {}", String::from_utf8_lossy(&o.stderr));
    };
    run("--form", "--out", &new);
    run("--input-form", "--output", &old);
    assert_eq!(std::fs::read(&new).unwrap(), std::fs::read(&old).unwrap());
}
