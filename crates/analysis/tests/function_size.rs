//! No function of the repository's own sources is longer than 150 lines or takes more than 6
//! parameters (`self` not counted) (issue 23). Scanned: every `.rs` file under `crates/*/src` and
//! `python/src`; skipped: `tests/` folders, `#[cfg(test)]` modules, and the SIMD kernel
//! `run_impl` of `crates/numerics/src/batch.rs`. A function's length runs from the line of its `fn`
//! keyword to the line of its closing brace, both included.

use std::path::{Path, PathBuf};

/// The longest a function may be, in lines.
const MAX_LINES: usize = 150;
/// The most parameters a function may take, `self` not counted.
const MAX_PARAMS: usize = 6;
/// (file relative to the repository root, function name) exempt from both limits.
const EXEMPT: &[(&str, &str)] = &[("crates/numerics/src/batch.rs", "run_impl")];

/// One function found in a source file.
#[derive(Debug)]
struct Function {
    name: String,
    line: usize,
    lines: usize,
    params: usize,
}

/// `text` with comments, string and char literals blanked out (newlines kept), so that braces,
/// parentheses and `fn` inside them are not seen.
fn code_only(text: &str) -> Vec<char> {
    let s: Vec<char> = text.chars().collect();
    let mut out = s.clone();
    let blank = |out: &mut Vec<char>, from: usize, to: usize| {
        for c in out.iter_mut().take(to.min(s.len())).skip(from) {
            if *c != '\n' {
                *c = ' ';
            }
        }
    };
    let is_ident = |c: char| c.is_alphanumeric() || c == '_';
    let mut i = 0;
    while i < s.len() {
        let c = s[i];
        let next = s.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            let mut j = i;
            while j < s.len() && s[j] != '\n' {
                j += 1;
            }
            blank(&mut out, i, j);
            i = j;
        } else if c == '/' && next == Some('*') {
            let (mut j, mut depth) = (i + 2, 1);
            while j < s.len() && depth > 0 {
                if s[j] == '/' && s.get(j + 1) == Some(&'*') {
                    depth += 1;
                    j += 2;
                } else if s[j] == '*' && s.get(j + 1) == Some(&'/') {
                    depth -= 1;
                    j += 2;
                } else {
                    j += 1;
                }
            }
            blank(&mut out, i, j);
            i = j;
        } else if c == 'r' && (next == Some('"') || next == Some('#')) && (i == 0 || !is_ident(s[i - 1])) {
            // Raw string r"..." or r#"..."#.
            let mut j = i + 1;
            let mut hashes = 0;
            while j < s.len() && s[j] == '#' {
                hashes += 1;
                j += 1;
            }
            if s.get(j) != Some(&'"') {
                i += 1;
                continue;
            }
            j += 1;
            loop {
                if j >= s.len() {
                    break;
                }
                if s[j] == '"' && (1..=hashes).all(|k| s.get(j + k) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                j += 1;
            }
            blank(&mut out, i, j);
            i = j;
        } else if c == '"' {
            let mut j = i + 1;
            while j < s.len() && s[j] != '"' {
                if s[j] == '\\' {
                    j += 1;
                }
                j += 1;
            }
            blank(&mut out, i, j + 1);
            i = j + 1;
        } else if c == '\'' {
            // A char literal ('x', '\n', '\u{..}') or a lifetime ('a).
            if next == Some('\\') {
                let mut j = i + 3;
                while j < s.len() && s[j] != '\'' {
                    j += 1;
                }
                blank(&mut out, i, j + 1);
                i = j + 1;
            } else if s.get(i + 2) == Some(&'\'') {
                blank(&mut out, i, i + 3);
                i += 3;
            } else {
                i += 1;
            }
        } else {
            i += 1;
        }
    }
    out
}

/// Index of the bracket closing the one at `open`, in code with literals blanked.
fn closing(code: &[char], open: usize) -> Option<usize> {
    let mut depth = 0i64;
    for (j, &c) in code.iter().enumerate().skip(open) {
        match c {
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => {
                depth -= 1;
                if depth == 0 {
                    return Some(j);
                }
            }
            _ => {}
        }
    }
    None
}

/// Number of parameters in the parameter list `list` (without its parentheses), `self` excluded.
fn count_params(list: &[char]) -> usize {
    let (mut depth, mut angle) = (0i64, 0i64);
    let mut parts = vec![String::new()];
    let mut k = 0;
    while k < list.len() {
        let c = list[k];
        match c {
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth -= 1,
            '<' => angle += 1,
            '-' if list.get(k + 1) == Some(&'>') => {
                parts.last_mut().unwrap().push_str("->");
                k += 2;
                continue;
            }
            '>' => angle -= 1,
            ',' if depth == 0 && angle == 0 => {
                parts.push(String::new());
                k += 1;
                continue;
            }
            _ => {}
        }
        parts.last_mut().unwrap().push(c);
        k += 1;
    }
    parts
        .iter()
        .map(|p| p.trim())
        .filter(|p| !p.is_empty())
        .filter(|p| {
            let p = p.trim_start_matches('&').trim_start();
            let p = p.strip_prefix("mut ").unwrap_or(p).trim_start();
            let p = p.strip_prefix('\'').map_or(p, |r| {
                r.trim_start_matches(|c: char| c.is_alphanumeric() || c == '_')
                    .trim_start()
            });
            let p = p.strip_prefix("mut ").unwrap_or(p).trim_start();
            !(p == "self" || p.starts_with("self:") || p.starts_with("self "))
        })
        .count()
}

/// The item after an attribute ending at byte `from` of `text`: other attributes and whitespace
/// skipped, and a `pub` / `pub(crate)` visibility.
fn item_after(text: &str, mut from: usize) -> &str {
    loop {
        let rest = text[from..].trim_start();
        from = text.len() - rest.len();
        if !rest.starts_with("#[") {
            break;
        }
        let (mut depth, mut end) = (0i64, rest.len());
        for (k, c) in rest.char_indices() {
            match c {
                '[' => depth += 1,
                ']' => {
                    depth -= 1;
                    if depth == 0 {
                        end = k + 1;
                        break;
                    }
                }
                _ => {}
            }
        }
        from += end;
    }
    let rest = text[from..].trim_start();
    rest.strip_prefix("pub(crate) ")
        .or_else(|| rest.strip_prefix("pub "))
        .unwrap_or(rest)
}

/// The `#[cfg(test)]` module bodies of `code`, as ranges of char indices, and the names of the
/// `#[cfg(test)]` modules declared here with their body in a file of their own.
fn test_modules(code: &[char]) -> (Vec<(usize, usize)>, Vec<String>) {
    let text: String = code.iter().collect();
    let (mut bodies, mut files) = (Vec::new(), Vec::new());
    let mut from = 0;
    while let Some(at) = text[from..].find("#[cfg(test)]") {
        let start = from + at;
        from = start + 1;
        let item = item_after(&text, start + "#[cfg(test)]".len());
        let Some(decl) = item.strip_prefix("mod ") else {
            continue;
        };
        let name: String = decl
            .trim_start()
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        let item_at = text.len() - item.len();
        match text[item_at..].find(['{', ';']).map(|b| item_at + b) {
            Some(b) if text[b..].starts_with('{') => {
                // `text` indexes bytes, `code` chars: map the brace back to its char index.
                let ci = text[..b].chars().count();
                if let Some(end) = closing(code, ci) {
                    bodies.push((ci, end));
                }
            }
            Some(_) => files.push(name),
            None => {}
        }
    }
    (bodies, files)
}

/// Every function with a body in `text`, outside `#[cfg(test)]` modules.
fn functions(text: &str) -> Vec<Function> {
    let code = code_only(text);
    let (skip, _) = test_modules(&code);
    let line_of = {
        let mut lines = Vec::with_capacity(code.len());
        let mut n = 1;
        for &c in &code {
            lines.push(n);
            if c == '\n' {
                n += 1;
            }
        }
        lines
    };
    let is_ident = |c: char| c.is_alphanumeric() || c == '_';
    let mut out = Vec::new();
    let mut i = 0;
    while i + 2 < code.len() {
        let keyword = code[i] == 'f'
            && code[i + 1] == 'n'
            && (i == 0 || !is_ident(code[i - 1]))
            && code[i + 2].is_whitespace();
        if !keyword || skip.iter().any(|&(a, b)| i > a && i < b) {
            i += 1;
            continue;
        }
        let mut j = i + 2;
        while j < code.len() && code[j].is_whitespace() {
            j += 1;
        }
        let name_start = j;
        while j < code.len() && is_ident(code[j]) {
            j += 1;
        }
        let name: String = code[name_start..j].iter().collect();
        if name.is_empty() {
            i += 2;
            continue;
        }
        // Generic parameters `<...>` before the parameter list.
        while j < code.len() && code[j] != '(' && code[j] != '{' && code[j] != ';' {
            j += 1;
        }
        if j >= code.len() || code[j] != '(' {
            i = j;
            continue;
        }
        let Some(close) = closing(&code, j) else { break };
        let params = count_params(&code[j + 1..close]);
        // The body: the first `{` at bracket depth 0 after the list, unless a `;` comes first.
        let mut k = close + 1;
        let mut depth = 0i64;
        let mut body = None;
        while k < code.len() {
            match code[k] {
                '(' | '[' => depth += 1,
                ')' | ']' => depth -= 1,
                '{' if depth == 0 => {
                    body = Some(k);
                    break;
                }
                ';' if depth == 0 => break,
                _ => {}
            }
            k += 1;
        }
        if let Some(open) = body {
            if let Some(end) = closing(&code, open) {
                out.push(Function {
                    name,
                    line: line_of[i],
                    lines: line_of[end] - line_of[i] + 1,
                    params,
                });
            }
        }
        // Continue inside the signature/body so that nested functions are seen too.
        i = close;
    }
    out
}

/// Every `.rs` file under `dir`, recursively, skipping `tests` folders.
fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = entries.flatten().map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            if p.file_name().is_some_and(|n| n != "tests") {
                sources(&p, out);
            }
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The repository root (two levels above this crate).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

/// Every function of the scanned sources that breaks a limit, as report lines.
fn offenders() -> Vec<String> {
    let root = root();
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(root.join("crates"))
        .expect("crates/ readable")
        .flatten()
        .map(|e| e.path().join("src"))
        .filter(|p| p.is_dir())
        .collect();
    dirs.sort();
    dirs.push(root.join("python/src"));
    let mut files = Vec::new();
    for d in &dirs {
        sources(d, &mut files);
    }
    // Files holding a `#[cfg(test)] mod name;`: `name.rs` or `name/mod.rs` beside a `lib.rs`,
    // `main.rs` or `mod.rs`, else in the folder named after the declaring file.
    let mut test_files = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let (_, names) = test_modules(&code_only(&text));
        let stem = f.file_stem().unwrap().to_string_lossy().into_owned();
        let dir = if ["lib", "main", "mod"].contains(&stem.as_str()) {
            f.parent().unwrap().to_path_buf()
        } else {
            f.with_extension("")
        };
        for n in names {
            test_files.push(dir.join(format!("{n}.rs")));
            test_files.push(dir.join(&n).join("mod.rs"));
        }
    }
    let mut bad = Vec::new();
    for f in files {
        if test_files.contains(&f) {
            continue;
        }
        let rel = f
            .strip_prefix(&root)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        let text = std::fs::read_to_string(&f).unwrap();
        for func in functions(&text) {
            if EXEMPT.iter().any(|&(p, n)| p == rel && n == func.name) {
                continue;
            }
            if func.lines > MAX_LINES || func.params > MAX_PARAMS {
                bad.push(format!(
                    "{rel}:{} fn {}: {} lines, {} parameters",
                    func.line, func.name, func.lines, func.params
                ));
            }
        }
    }
    bad
}

#[test]
fn no_function_too_long_or_with_too_many_parameters() {
    let bad = offenders();
    assert!(
        bad.is_empty(),
        "{} functions longer than {MAX_LINES} lines or with more than {MAX_PARAMS} parameters \
         (self excluded):\n{}",
        bad.len(),
        bad.join("\n")
    );
}

/// The scanner itself: lengths, parameter counts, `self`, test modules and literals.
#[test]
fn the_scanner_counts_lines_and_parameters() {
    let src = r##"
fn a(x: f64, y: &dyn Fn(f64, &[f64; 3]) -> f64, z: HashMap<K, V>) -> f64 {
    let s = "fn fake(a, b, c, d, e, f, g, h) {";
    let c = '{';
    let r = r#"}"#;
    // fn commented(a, b, c, d, e, f, g) {}
    0.0
}
impl X {
    fn b<'a, T: Into<f64>>(&'a mut self, p: T) {}
    fn c(self: &Self, q: u8) {}
    fn decl(&self, a: u8, b: u8);
}
#[cfg(test)]
mod tests {
    fn hidden(a: u8, b: u8, c: u8, d: u8, e: u8, f: u8, g: u8) {}
}
#[cfg(test)]
#[allow(dead_code)]
pub(crate) mod more_tests {
    fn hidden_too(a: u8, b: u8, c: u8, d: u8, e: u8, f: u8, g: u8) {}
}
#[cfg(test)]
mod in_a_file;
"##;
    let f = functions(src);
    let got: Vec<(&str, usize, usize)> = f.iter().map(|f| (f.name.as_str(), f.lines, f.params)).collect();
    assert_eq!(got, vec![("a", 7, 3), ("b", 1, 1), ("c", 1, 1)]);
    assert_eq!(test_modules(&code_only(src)).1, vec!["in_a_file".to_string()]);
}

/// Lists the current offenders without failing (run with `--nocapture` to read them).
#[test]
fn list_current_offenders() {
    for line in offenders() {
        println!("{line}");
    }
}
