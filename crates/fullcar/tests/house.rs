//! The library's floors import only downwards: the ground words (`words`, `names`), then physics
//! (`model`, `road`), numerics, analysis, input (`config`), and at the top the error that
//! gathers every module's (`error`). Read from the sources: every `crate::` path outside a
//! comment names a floor no higher than its own.

use std::path::Path;

fn floor(module: &str) -> Option<usize> {
    Some(match module {
        // The ground words, as the crate's root re-exports them too.
        "words" | "names" | "Num" | "Setting" | "Vocabulary" | "Plain" | "significant"
        | "ErrorKind" => 0,
        "model" | "road" => 1,
        "numerics" => 2,
        "analysis" => 3,
        "config" => 4,
        "error" | "Error" => 5,
        _ => return None,
    })
}

fn sources(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn no_floor_imports_from_a_higher_one() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    let mut checked = 0;
    let mut upward = Vec::new();
    for file in &files {
        let relative = file.strip_prefix(&src).unwrap();
        let first = relative.iter().next().unwrap().to_string_lossy();
        let module = first.trim_end_matches(".rs");
        let Some(own) = floor(module) else {
            continue;
        };
        let text = std::fs::read_to_string(file).unwrap();
        for (n, line) in text.lines().enumerate() {
            let code = line.trim_start();
            if code.starts_with("//") {
                continue;
            }
            for (at, _) in code.match_indices("crate::") {
                let rest = &code[at + "crate::".len()..];
                let name: String = rest
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                checked += 1;
                if let Some(theirs) = floor(&name)
                    && theirs > own
                {
                    upward.push(format!(
                        "{}:{}: {module} uses {name}",
                        relative.display(),
                        n + 1
                    ));
                }
            }
        }
    }
    assert!(checked > 100, "the paths were read: {checked}");
    assert!(
        upward.is_empty(),
        "imports from a higher floor:\n{}",
        upward.join("\n")
    );
}
