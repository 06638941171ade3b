//! Every command that `README.md` and `docs/*.md` mark runnable runs as
//! written, and prints what they say it prints.
//!
//! **The markers.** An HTML comment `<!-- runnable -->` on the line before
//! a ```` ```sh ```` fence marks that block runnable. A plain ```` ``` ````
//! block marked `<!-- output -->` on the line before its fence, directly
//! after a runnable block (blank lines between them allowed, nothing
//! else), is that block's expected standard output. Mark only commands that
//! take seconds (this test runs them all, one after another, in well under
//! 30 s on 2 CPU cores) and whose output is deterministic.
//!
//! **How a block runs.** Each command line of the block (lines ending in
//! `\` joined to the next; blank lines and `#` comments skipped) runs
//! through `bash -c` and must exit 0. It runs in a fresh temporary
//! directory holding a symbolic link to every top-level entry of the
//! workspace root except `out/`: relative inputs (`config/scenes/…`,
//! `tests/data/…`) resolve as they do from the root, where the documents
//! tell the reader to run them, while relative outputs (`--out out/fig3`)
//! land in the temporary directory, which is removed afterwards. So a
//! command is written for the reader, with nothing in it for the test.
//! `cargo run --release --`, and a command that starts with
//! `target/release/formation-drag` or `formation-drag`, run the binary
//! cargo built for this test (`CARGO_BIN_EXE_formation-drag`): the code
//! under test, never a stale build, and no cargo inside cargo.
//!
//! **What is compared.** With an output block, the standard output of the
//! block's commands, concatenated, must equal the block, after trailing
//! whitespace is trimmed from every line and trailing blank lines are
//! dropped, on both sides.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The workspace root, where `README.md` and `config/` are.
const TOP: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");

/// The binary the commands run.
const BIN: &str = env!("CARGO_BIN_EXE_formation-drag");

const RUNNABLE: &str = "<!-- runnable -->";
const OUTPUT: &str = "<!-- output -->";

/// A runnable block: where it is, its commands, and the output it promises.
#[derive(Debug, PartialEq)]
struct Block {
    /// `file:line` of the opening fence.
    at: String,
    commands: Vec<String>,
    output: Option<String>,
}

/// The lines of the fenced block whose opening fence is `lines[open]`, and
/// the index of the line after its closing fence.
fn fenced(lines: &[&str], open: usize, at: &str) -> (Vec<String>, usize) {
    let mut body = Vec::new();
    let mut i = open + 1;
    while i < lines.len() && lines[i].trim() != "```" {
        body.push(lines[i].to_string());
        i += 1;
    }
    assert!(i < lines.len(), "{at}: the block is never closed");
    (body, i + 1)
}

/// The command lines of a block's body: continuations joined, blank lines
/// and comments left out.
fn commands(body: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    let mut current = String::new();
    for line in body {
        let t = line.trim();
        if current.is_empty() && (t.is_empty() || t.starts_with('#')) {
            continue;
        }
        match t.strip_suffix('\\') {
            Some(head) => {
                current.push_str(head);
                current.push(' ');
            }
            None => {
                current.push_str(t);
                out.push(std::mem::take(&mut current));
            }
        }
    }
    assert!(current.is_empty(), "a continuation line ends the block: {current}");
    out
}

/// Every runnable block of a markdown text, `name` naming it in messages.
fn blocks(name: &str, text: &str) -> Vec<Block> {
    let lines: Vec<&str> = text.lines().collect();
    for (k, line) in lines.iter().enumerate() {
        if [RUNNABLE, OUTPUT].contains(&line.trim()) {
            let fence = lines.get(k + 1).is_some_and(|l| l.trim_start().starts_with("```"));
            assert!(
                fence,
                "{name}:{}: `{}` is not on the line before a fence",
                k + 1,
                line.trim()
            );
        }
    }
    let outputs = lines.iter().filter(|l| l.trim() == OUTPUT).count();
    let mut out = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let marked = i > 0 && lines[i - 1].trim() == RUNNABLE;
        if !lines[i].trim_start().starts_with("```") {
            i += 1;
            continue;
        }
        let at = format!("{name}:{}", i + 1);
        if marked {
            assert_eq!(lines[i].trim(), "```sh", "{at}: `{RUNNABLE}` marks a ```sh block only");
        }
        let (body, next) = fenced(&lines, i, &at);
        i = next;
        if !marked {
            continue;
        }
        let mut output = None;
        let mut j = i;
        while j < lines.len() && lines[j].trim().is_empty() {
            j += 1;
        }
        if j + 1 < lines.len() && lines[j].trim() == OUTPUT {
            assert_eq!(
                lines[j + 1].trim(),
                "```",
                "{name}:{}: `{OUTPUT}` marks a plain ``` block",
                j + 2
            );
            let (expected, after) = fenced(&lines, j + 1, &at);
            output = Some(expected.join("\n"));
            i = after;
        }
        out.push(Block {
            at,
            commands: commands(&body),
            output,
        });
    }
    let used = out.iter().filter(|b| b.output.is_some()).count();
    assert_eq!(
        used, outputs,
        "{name}: an `{OUTPUT}` block does not follow a runnable block"
    );
    out
}

/// `text` with trailing whitespace trimmed from every line and trailing
/// blank lines dropped.
fn normalised(text: &str) -> String {
    let lines: Vec<&str> = text.lines().map(str::trim_end).collect();
    let end = lines.iter().rposition(|l| !l.is_empty()).map_or(0, |k| k + 1);
    lines[..end].join("\n")
}

/// Values below this are the round-off of a zero (a symmetric formation's
/// leader's rolling moment, −6.9e-17 here): their digits depend on the
/// machine's kernels (AVX2, AVX-512, generic), so any two such are equal.
const ROUND_OFF: f64 = 1e-12;

/// Whether `actual` prints what `expected` says: the same lines, after
/// [`normalised`], word for word, but that two round-off zeros are equal
/// whatever their digits (the columns' spacing is then not compared).
fn same_output(expected: &str, actual: &str) -> bool {
    let (e, a) = (normalised(expected), normalised(actual));
    let tiny = |w: &str| w.parse::<f64>().is_ok_and(|v| v.abs() < ROUND_OFF && v != 0.0);
    e == a
        || (e.lines().count() == a.lines().count()
            && e.lines().zip(a.lines()).all(|(le, la)| {
                let (we, wa): (Vec<&str>, Vec<&str>) =
                    (le.split_whitespace().collect(), la.split_whitespace().collect());
                we.len() == wa.len() && we.iter().zip(&wa).all(|(x, y)| x == y || (tiny(x) && tiny(y)))
            }))
}

/// `command` with the documented ways of running the CLI pointed at the
/// binary under test.
fn with_binary(command: &str) -> String {
    let c = command.replace("cargo run --release --", BIN);
    for prefix in ["target/release/formation-drag ", "formation-drag "] {
        if let Some(rest) = c.strip_prefix(prefix) {
            return format!("{BIN} {rest}");
        }
    }
    c
}

/// A fresh directory that links every top-level entry of the workspace
/// but `out/`.
fn scratch() -> PathBuf {
    static COUNT: AtomicUsize = AtomicUsize::new(0);
    let dir = std::env::temp_dir().join(format!(
        "formation_drag_readme_{}_{}",
        std::process::id(),
        COUNT.fetch_add(1, Ordering::Relaxed)
    ));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    let top = Path::new(TOP).canonicalize().unwrap();
    for entry in fs::read_dir(&top).unwrap() {
        let name = entry.unwrap().file_name();
        if name != "out" {
            std::os::unix::fs::symlink(top.join(&name), dir.join(&name)).unwrap();
        }
    }
    dir
}

/// Runs a block; `Err` says what went wrong.
fn run(block: &Block) -> Result<(), String> {
    let dir = scratch();
    let mut stdout = String::new();
    let mut result = Ok(());
    for command in &block.commands {
        let out = Command::new("bash")
            .arg("-c")
            .arg(with_binary(command))
            .current_dir(&dir)
            .output()
            .unwrap();
        stdout.push_str(&String::from_utf8_lossy(&out.stdout));
        if !out.status.success() {
            result = Err(format!(
                "{}: `{command}` failed ({}):\n{}",
                block.at,
                out.status,
                String::from_utf8_lossy(&out.stderr)
            ));
            break;
        }
    }
    fs::remove_dir_all(&dir).unwrap();
    result?;
    match &block.output {
        Some(expected) if !same_output(expected, &stdout) => Err(format!(
            "{}: the output differs from the document's.\n--- the document says:\n{}\n--- the commands print:\n{}",
            block.at,
            normalised(expected),
            normalised(&stdout)
        )),
        _ => Ok(()),
    }
}

/// `README.md` and every `docs/*.md`, by their paths from the root.
fn documents() -> Vec<(String, String)> {
    let mut names = vec!["README.md".to_string()];
    let mut docs: Vec<String> = fs::read_dir(Path::new(TOP).join("docs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".md"))
        .map(|n| format!("docs/{n}"))
        .collect();
    docs.sort();
    names.extend(docs);
    names
        .into_iter()
        .map(|n| {
            let text = fs::read_to_string(Path::new(TOP).join(&n)).unwrap();
            (n, text)
        })
        .collect()
}

#[test]
fn every_runnable_command_runs_and_prints_what_the_documents_say() {
    let all: Vec<Block> = documents().iter().flat_map(|(n, t)| blocks(n, t)).collect();
    let readme: Vec<&Block> = all.iter().filter(|b| b.at.starts_with("README.md:")).collect();
    assert!(readme.len() >= 3, "the README marks {} blocks runnable", readme.len());
    assert!(
        readme.iter().any(|b| b.output.is_some()),
        "no README block has its output marked"
    );
    let failures: Vec<String> = all.iter().filter_map(|b| run(b).err()).collect();
    assert!(
        failures.is_empty(),
        "{} of {} runnable blocks failed:\n\n{}",
        failures.len(),
        all.len(),
        failures.join("\n\n")
    );
}

#[test]
fn the_markers_are_read_as_documented() {
    let text = "intro\n\n<!-- runnable -->\n```sh\n# a comment\nformation-drag solve a.yaml \\\n    --json\n\n\
                cargo run --release -- sweep b.yaml\n```\n\n<!-- output -->\n```\nline one   \nline two\n```\n\n\
                ```sh\nnot marked\n```\n";
    let found = blocks("t.md", text);
    assert_eq!(
        found,
        [Block {
            at: "t.md:4".into(),
            commands: vec![
                "formation-drag solve a.yaml  --json".into(),
                "cargo run --release -- sweep b.yaml".into()
            ],
            output: Some("line one   \nline two".into()),
        }]
    );
    assert_eq!(normalised("line one   \nline two\n\n"), "line one\nline two");
    assert_eq!(
        with_binary("formation-drag solve a.yaml"),
        format!("{BIN} solve a.yaml")
    );
    assert_eq!(
        with_binary("cargo run --release -- sweep b.yaml"),
        format!("{BIN} sweep b.yaml")
    );
}

#[test]
fn a_wrong_output_fails() {
    let block = Block {
        at: "t.md:1".into(),
        commands: vec!["echo 0.8774".into()],
        output: Some("0.8775".into()),
    };
    assert!(run(&block).is_err());
    let block = Block {
        output: Some("0.8774".into()),
        ..block
    };
    assert_eq!(run(&block), Ok(()));
    let failing = Block {
        at: "t.md:1".into(),
        commands: vec!["false".into()],
        output: None,
    };
    assert!(run(&failing).is_err());
}

/// Round-off zeros match whatever their digits; nothing else does.
#[test]
fn round_off_zeros_compare_equal_and_nothing_else_does() {
    let e = "lead   5.0000  -6.876e-17\nleft   4.6860  -5.794e-3";
    assert!(same_output(e, "lead   5.0000  1.2e-16\nleft   4.6860  -5.794e-3\n"));
    assert!(!same_output(e, "lead   5.0000  -6.876e-17\nleft   4.6860  -5.795e-3"));
    assert!(!same_output(e, "lead   5.0000  0.5\nleft   4.6860  -5.794e-3"));
    assert!(!same_output(e, "lead   5.0000  -6.876e-17"));
}
