//! The house rules, checked from the code itself: which part of the crate may import which, no
//! import loop between files, and the sizes that keep files and functions readable
//! (`docs/developer/README.md` draws the layers these rules keep).
//!
//! Imports are read from the source text: every `use` tree and every path written in the code
//! (`crate::plant::Plant`, `super::limits`, `mj_ilc::report` in the binary), each resolved to the
//! file that defines the item (through `pub use` re-exports), so an import of
//! `crate::plant::MujocoPlant` counts as an import of the file that defines it, not of
//! `plant/mod.rs`. A `pub use` only forwards a name: it is an import of its file only where that
//! file's own code uses the name too. Unit-test modules (`#[cfg(test)] mod …`) are left out: they
//! may check the code against anything.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::{Path, PathBuf};

/// The parts of the house, by path prefix (the longest prefix that matches a file wins).
const PARTS: &[(&str, &str)] = &[
    ("src/mujoco/", "mujoco"),
    ("src/dynamics/", "dynamics"),
    ("src/trajectory.rs", "signals"),
    ("src/trajectory/", "signals"),
    ("src/disturbance.rs", "signals"),
    ("src/format.rs", "signals"),
    ("src/files.rs", "signals"),
    ("src/plant/", "plant"),
    ("src/control/", "control"),
    ("src/scenario/", "scenario"),
    ("src/experiment/", "experiment"),
    ("src/analysis/", "analysis"),
    ("src/identification/", "identification"),
    ("src/studies/", "studies"),
    ("src/sweep/", "sweep"),
    ("src/report/", "report"),
    ("src/bin/", "cli"),
];

/// Imports that must never exist: (from, to, why).
const NEVER: &[(&str, &str, &str)] = &[
    (
        "control",
        "mujoco",
        "the controller sees only q, q̇ and t: any plant",
    ),
    (
        "control",
        "plant",
        "the controller knows no plant, not even the analytic one",
    ),
    (
        "dynamics",
        "mujoco",
        "the nominal model is independent of the simulator",
    ),
    (
        "dynamics",
        "plant",
        "the nominal model does not know the plants it is checked against",
    ),
    (
        "experiment",
        "mujoco",
        "the loop talks to a Plant, not to MuJoCo",
    ),
    (
        "experiment",
        "scenario",
        "the loop takes pieces, not a scenario",
    ),
    ("mujoco", "control", "the bindings know nothing of control"),
    (
        "identification",
        "mujoco",
        "identification is mathematics on the nominal model",
    ),
    ("identification", "plant", "identification knows no plant"),
    (
        "identification",
        "report",
        "identification returns data; the report writes it",
    ),
    ("cli", "mujoco", "the binary goes through the library"),
    (
        "scenario",
        "mujoco",
        "the simulator boundary is the plant's ArmInfo",
    ),
    ("studies", "mujoco", "studies run on any plant"),
    (
        "analysis",
        "mujoco",
        "theory from the nominal model and ArmInfo",
    ),
    ("sweep", "mujoco", "sweeps run on any plant"),
    (
        "studies",
        "report",
        "studies return data; the report draws it",
    ),
    ("report", "sweep", "the report layer runs nothing"),
];

/// Largest source file, lines (a file that holds two concepts is two files).
const MAX_FILE_LINES: usize = 700;
/// Largest file of the binary, lines (the binary parses flags and maps exit codes).
const MAX_BIN_FILE_LINES: usize = 250;
/// The Python module's crate, held to the binary's rules.
const PYTHON_SOURCES: &str = "python/src";
/// Longest function outside unit tests, lines.
const MAX_FN_LINES: usize = 100;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every `.rs` file under `dir`, as paths relative to the crate root, but the unit-test modules
/// kept in files of their own (`tests.rs`, declared `#[cfg(test)] mod tests;`).
fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(root().join(dir))
        .expect("the source folder is readable")
        .flatten()
        .collect();
    entries.sort_by_key(|e| e.file_name());
    for e in entries {
        let rel = dir.join(e.file_name());
        if e.path().is_dir() {
            sources(&rel, out);
        } else if rel.extension().is_some_and(|x| x == "rs") && e.file_name() != "tests.rs" {
            out.push(rel);
        }
    }
}

/// The code of a Rust file without comments, string and character literals (their contents
/// become spaces, so line numbers stay), so that only real paths are read.
fn code_only(text: &str) -> String {
    let c: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    let blank = |ch: char| if ch == '\n' { '\n' } else { ' ' };
    while i < c.len() {
        if c[i] == '/' && c.get(i + 1) == Some(&'/') {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if c[i] == '/' && c.get(i + 1) == Some(&'*') {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    out.push(blank(c[i]));
                    i += 1;
                }
            }
        } else if c[i] == 'r'
            && (c.get(i + 1) == Some(&'"') || c.get(i + 1) == Some(&'#'))
            && (i == 0 || !(c[i - 1].is_alphanumeric() || c[i - 1] == '_'))
        {
            let mut j = i + 1;
            let mut hashes = 0;
            while c.get(j) == Some(&'#') {
                hashes += 1;
                j += 1;
            }
            if c.get(j) != Some(&'"') {
                out.push(c[i]);
                i += 1;
                continue;
            }
            j += 1;
            out.push('"');
            loop {
                if j >= c.len() {
                    break;
                }
                if c[j] == '"' && (0..hashes).all(|h| c.get(j + 1 + h) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                out.push(blank(c[j]));
                j += 1;
            }
            out.push('"');
            i = j;
        } else if c[i] == '"' {
            out.push('"');
            i += 1;
            while i < c.len() && c[i] != '"' {
                if c[i] == '\\' {
                    out.push(' ');
                    i += 1;
                }
                if i < c.len() {
                    out.push(blank(c[i]));
                    i += 1;
                }
            }
            out.push('"');
            i += 1;
        } else if c[i] == '\'' {
            // A character literal ('x', '\n', '\u{…}') or a lifetime ('a).
            if c.get(i + 1) == Some(&'\\') {
                let mut j = i + 2;
                while j < c.len() && c[j] != '\'' {
                    j += 1;
                }
                out.push_str("' '");
                i = j + 1;
            } else if c.get(i + 2) == Some(&'\'') {
                out.push_str("' '");
                i += 3;
            } else {
                out.push('\'');
                i += 1;
            }
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

/// `code` without its `#[cfg(test)]` items (the brace-delimited item after the attribute).
fn without_tests(code: &str) -> String {
    let mut out = code.to_string();
    while let Some(at) = out.find("#[cfg(test)]") {
        let after = at + "#[cfg(test)]".len();
        let Some(open) = out[after..].find(['{', ';']).map(|o| after + o) else {
            break;
        };
        let end = if out.as_bytes()[open] == b';' {
            open + 1
        } else {
            matching_brace(&out, open).map_or(out.len(), |e| e + 1)
        };
        let blanked: String = out[at..end]
            .chars()
            .map(|ch| if ch == '\n' { '\n' } else { ' ' })
            .collect();
        out.replace_range(at..end, &blanked);
    }
    out
}

/// The index of the `}` that closes the `{` at `open`.
fn matching_brace(code: &str, open: usize) -> Option<usize> {
    let mut depth = 0usize;
    for (i, b) in code.bytes().enumerate().skip(open) {
        match b {
            b'{' => depth += 1,
            b'}' => {
                depth -= 1;
                if depth == 0 {
                    return Some(i);
                }
            }
            _ => {}
        }
    }
    None
}

/// One parsed file: its module path, what it defines, its `use` paths and its other paths.
#[derive(Debug, Default)]
struct File {
    /// `crate::a::b` (or `bin::…` for the binary's files).
    module: Vec<String>,
    /// Names of the items it defines.
    defines: BTreeSet<String>,
    /// `use` paths: (path segments, imported name, is `pub use`).
    uses: Vec<(Vec<String>, String, bool)>,
    /// Paths written in its code outside `use` statements, as segments.
    paths: Vec<Vec<String>>,
    /// Every identifier in its code outside `use` statements.
    idents: BTreeSet<String>,
}

fn module_of(file: &Path) -> Vec<String> {
    let rel = file.strip_prefix("src").expect("under src/");
    let mut parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().trim_end_matches(".rs").to_string())
        .collect();
    if parts.first().map(String::as_str) == Some("bin") {
        // src/bin/mj_ilc/main.rs is the binary's crate root.
        parts.drain(..2);
        parts.insert(0, "bin".into());
        if parts.last().map(String::as_str) == Some("main") {
            parts.pop();
        }
        return parts;
    }
    if matches!(parts.last().map(String::as_str), Some("mod" | "lib")) {
        parts.pop();
    }
    parts.insert(0, "crate".into());
    parts
}

/// Expands a `use` tree (the text between `use` and `;`) into full paths.
fn expand_use(prefix: &[String], tree: &str, out: &mut Vec<Vec<String>>) {
    let tree = tree.trim();
    if let Some(brace) = tree.find('{') {
        let head: Vec<String> = split_path(&tree[..brace]);
        let mut base = prefix.to_vec();
        base.extend(head);
        let inner = &tree[brace + 1..tree.rfind('}').unwrap_or(tree.len())];
        let mut depth = 0;
        let mut start = 0;
        for (i, ch) in inner.char_indices() {
            match ch {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    expand_use(&base, &inner[start..i], out);
                    start = i + 1;
                }
                _ => {}
            }
        }
        expand_use(&base, &inner[start..], out);
    } else if !tree.is_empty() {
        let tree = tree.split(" as ").next().unwrap_or(tree);
        let mut path = prefix.to_vec();
        path.extend(split_path(tree));
        // `use a::b::{self}` imports the module `a::b` itself.
        if path.last().map(String::as_str) == Some("self") {
            path.pop();
        }
        out.push(path);
    }
}

fn split_path(s: &str) -> Vec<String> {
    s.split("::")
        .map(str::trim)
        .filter(|p| !p.is_empty())
        .map(String::from)
        .collect()
}

fn is_ident_char(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

fn parse(path: &Path, code: &str) -> File {
    let mut file = File {
        module: module_of(path),
        ..File::default()
    };
    // `use` statements, cut out of the code that is scanned for other paths.
    let mut rest = String::with_capacity(code.len());
    let mut i = 0;
    while i < code.len() {
        let starts_use = code[i..].starts_with("use ")
            && (i == 0 || !is_ident_char(code[..i].chars().next_back().unwrap_or(' ')));
        if starts_use {
            let before = code[..i].trim_end();
            let public = before.ends_with("pub") || before.ends_with(')');
            let end = code[i..].find(';').map_or(code.len(), |e| i + e);
            let mut paths = Vec::new();
            expand_use(&[], &code[i + 4..end], &mut paths);
            for p in paths {
                let name = p.last().cloned().unwrap_or_default();
                file.uses.push((p, name, public));
            }
            rest.push_str(&" ".repeat(end - i));
            i = end;
        } else {
            let ch = code[i..].chars().next().unwrap_or(' ');
            rest.push(ch);
            i += ch.len_utf8();
        }
    }
    for word in [
        "fn ",
        "struct ",
        "enum ",
        "trait ",
        "type ",
        "const ",
        "static ",
        "mod ",
        "union ",
        "macro_rules! ",
    ] {
        let mut from = 0;
        while let Some(at) = rest[from..].find(word) {
            let at = from + at;
            from = at + word.len();
            if at > 0 && is_ident_char(rest[..at].chars().next_back().unwrap_or(' ')) {
                continue;
            }
            let name: String = rest[from..]
                .chars()
                .take_while(|c| is_ident_char(*c))
                .collect();
            if !name.is_empty() {
                file.defines.insert(name);
            }
        }
    }
    let mut word = String::new();
    let mut path: Vec<String> = Vec::new();
    let mut chars = rest.chars().peekable();
    while let Some(ch) = chars.next() {
        if is_ident_char(ch) {
            word.push(ch);
            continue;
        }
        if !word.is_empty() {
            file.idents.insert(word.clone());
            path.push(std::mem::take(&mut word));
        }
        if ch == ':' && chars.peek() == Some(&':') {
            chars.next();
            continue;
        }
        if path.len() > 1 {
            file.paths.push(std::mem::take(&mut path));
        }
        path.clear();
    }
    file
}

/// The crate's files, parsed, by their path.
fn house() -> BTreeMap<PathBuf, File> {
    let mut files = Vec::new();
    sources(Path::new("src"), &mut files);
    files
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(root().join(&p)).expect("readable");
            let code = without_tests(&code_only(&text));
            let parsed = parse(&p, &code);
            (p, parsed)
        })
        .collect()
}

struct Resolver<'a> {
    files: &'a BTreeMap<PathBuf, File>,
    by_module: HashMap<Vec<String>, PathBuf>,
}

impl<'a> Resolver<'a> {
    fn new(files: &'a BTreeMap<PathBuf, File>) -> Self {
        let by_module = files
            .iter()
            .map(|(p, f)| (f.module.clone(), p.clone()))
            .collect();
        Resolver { files, by_module }
    }

    /// The file that defines the item `path` names, as seen from `from` (a module path).
    fn resolve(&self, from: &[String], path: &[String], depth: usize) -> Option<PathBuf> {
        if depth > 16 || path.is_empty() {
            return None;
        }
        let mut module: Vec<String> = match path[0].as_str() {
            "crate" => vec!["crate".into()],
            "mj_ilc" if from.first().map(String::as_str) == Some("bin") => vec!["crate".into()],
            "self" => from.to_vec(),
            "super" => {
                let mut m = from.to_vec();
                m.pop();
                m
            }
            _ => {
                // A child module of `from`, or a name `from` imported (e.g. `plant::Plant`
                // after `use crate::plant`).
                let mut child = from.to_vec();
                child.push(path[0].clone());
                if self.by_module.contains_key(&child) {
                    child
                } else {
                    let file = self.files.get(self.by_module.get(from)?)?;
                    let (target, _, _) = file.uses.iter().find(|(_, n, _)| *n == path[0])?;
                    let mut full = target.clone();
                    full.extend(path[1..].iter().cloned());
                    return self.resolve(from, &full, depth + 1);
                }
            }
        };
        let mut rest = &path[1..];
        while rest.first().is_some_and(|s| s == "super") {
            module.pop();
            rest = &rest[1..];
        }
        loop {
            let Some(next) = rest.first() else {
                return self.by_module.get(&module).cloned();
            };
            let mut child = module.clone();
            child.push(next.clone());
            if self.by_module.contains_key(&child) {
                module = child;
                rest = &rest[1..];
                continue;
            }
            let here = self.by_module.get(&module)?;
            let file = self.files.get(here)?;
            if file.defines.contains(next) {
                return Some(here.clone());
            }
            // Forwarded by a `use` (a re-export, or an import the path goes through).
            if let Some((target, _, _)) = file.uses.iter().find(|(_, n, _)| n == next) {
                let mut full = target.clone();
                full.extend(rest[1..].iter().cloned());
                return self.resolve(&module, &full, depth + 1);
            }
            return Some(here.clone());
        }
    }
}

/// Every import between two files: from → to, with the names taken.
fn imports(files: &BTreeMap<PathBuf, File>) -> BTreeMap<(PathBuf, PathBuf), BTreeSet<String>> {
    let resolver = Resolver::new(files);
    let mut edges: BTreeMap<(PathBuf, PathBuf), BTreeSet<String>> = BTreeMap::new();
    for (path, file) in files {
        let mut add = |target: Option<PathBuf>, name: &str| {
            if let Some(t) = target {
                if &t != path {
                    edges
                        .entry((path.clone(), t))
                        .or_default()
                        .insert(name.to_string());
                }
            }
        };
        for (p, name, public) in &file.uses {
            // A re-export only forwards the name, unless this file's code uses it too.
            if *public && !file.idents.contains(name) {
                continue;
            }
            if name == "*" {
                add(resolver.resolve(&file.module, &p[..p.len() - 1], 0), "*");
            } else {
                add(resolver.resolve(&file.module, p, 0), name);
            }
        }
        for p in &file.paths {
            let first = p[0].as_str();
            if matches!(first, "crate" | "super" | "self" | "mj_ilc")
                || file.uses.iter().any(|(_, n, _)| n == first)
            {
                add(
                    resolver.resolve(&file.module, p, 0),
                    p.last().map_or("", String::as_str),
                );
            }
        }
    }
    edges
}

fn part_of(path: &Path) -> Option<&'static str> {
    let p = path.to_string_lossy();
    PARTS
        .iter()
        .filter(|(prefix, _)| p.starts_with(prefix) || p.as_ref() == prefix.trim_end_matches('/'))
        .max_by_key(|(prefix, _)| prefix.len())
        .map(|(_, part)| *part)
}

#[test]
fn no_import_the_house_forbids() {
    let files = house();
    let edges = imports(&files);
    let mut broken = Vec::new();
    for ((from, to), names) in &edges {
        let (Some(a), Some(b)) = (part_of(from), part_of(to)) else {
            continue;
        };
        if let Some((_, _, why)) = NEVER.iter().find(|(x, y, _)| *x == a && *y == b) {
            broken.push(format!(
                "{} -> {} ({a} -> {b}: {why}), taking {names:?}",
                from.display(),
                to.display()
            ));
        }
    }
    assert!(
        broken.is_empty(),
        "forbidden imports:\n{}",
        broken.join("\n")
    );
}

#[test]
fn no_import_loop_between_files() {
    let files = house();
    let edges = imports(&files);
    let mut next: BTreeMap<&PathBuf, Vec<&PathBuf>> = BTreeMap::new();
    for (from, to) in edges.keys() {
        next.entry(from).or_default().push(to);
    }
    // Tarjan's strongly connected components: a component of two files or more is a loop.
    struct State<'a> {
        index: HashMap<&'a PathBuf, usize>,
        low: HashMap<&'a PathBuf, usize>,
        stack: Vec<&'a PathBuf>,
        on_stack: BTreeSet<&'a PathBuf>,
        loops: Vec<Vec<&'a PathBuf>>,
    }
    fn visit<'a>(
        v: &'a PathBuf,
        next: &BTreeMap<&'a PathBuf, Vec<&'a PathBuf>>,
        s: &mut State<'a>,
    ) {
        let i = s.index.len();
        s.index.insert(v, i);
        s.low.insert(v, i);
        s.stack.push(v);
        s.on_stack.insert(v);
        for &w in next.get(v).into_iter().flatten() {
            if !s.index.contains_key(w) {
                visit(w, next, s);
                let low = s.low[v].min(s.low[w]);
                s.low.insert(v, low);
            } else if s.on_stack.contains(w) {
                let low = s.low[v].min(s.index[w]);
                s.low.insert(v, low);
            }
        }
        if s.low[v] == s.index[v] {
            let mut component = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack.remove(w);
                component.push(w);
                if w == v {
                    break;
                }
            }
            if component.len() > 1 {
                s.loops.push(component);
            }
        }
    }
    let mut state = State {
        index: HashMap::new(),
        low: HashMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        loops: Vec::new(),
    };
    for v in files.keys() {
        if !state.index.contains_key(v) {
            visit(v, &next, &mut state);
        }
    }
    let described: Vec<String> = state
        .loops
        .iter()
        .map(|component| {
            let set: BTreeSet<&PathBuf> = component.iter().copied().collect();
            let ties: Vec<String> = edges
                .iter()
                .filter(|((a, b), _)| set.contains(a) && set.contains(b))
                .map(|((a, b), n)| format!("  {} -> {} taking {n:?}", a.display(), b.display()))
                .collect();
            ties.join("\n")
        })
        .collect();
    assert!(
        described.is_empty(),
        "import loops:\n{}",
        described.join("\n\n")
    );
}

#[test]
fn files_and_functions_stay_short() {
    let mut paths = Vec::new();
    sources(Path::new("src"), &mut paths);
    sources(Path::new(PYTHON_SOURCES), &mut paths);
    let mut long = Vec::new();
    for path in paths {
        let text = std::fs::read_to_string(root().join(&path)).expect("readable");
        // The Python module, like the binary, is a front end over the library.
        let limit = if path.starts_with("src/bin") || path.starts_with(PYTHON_SOURCES) {
            MAX_BIN_FILE_LINES
        } else {
            MAX_FILE_LINES
        };
        let lines = text.lines().count();
        if lines > limit {
            long.push(format!(
                "{}: {lines} lines (at most {limit})",
                path.display()
            ));
        }
        let code = without_tests(&code_only(&text));
        let mut from = 0;
        while let Some(at) = code[from..].find("fn ") {
            let at = from + at;
            from = at + 3;
            if at > 0 && is_ident_char(code[..at].chars().next_back().unwrap_or(' ')) {
                continue;
            }
            let name: String = code[from..]
                .chars()
                .take_while(|c| is_ident_char(*c))
                .collect();
            // The body: the first `{` before any `;` (a trait method without a body has none).
            let Some(open) = code[from..].find(['{', ';']).map(|o| from + o) else {
                continue;
            };
            if code.as_bytes()[open] == b';' {
                continue;
            }
            let Some(close) = matching_brace(&code, open) else {
                continue;
            };
            let span = code[at..close].lines().count();
            if span > MAX_FN_LINES {
                long.push(format!(
                    "{}: fn {name}: {span} lines (at most {MAX_FN_LINES})",
                    path.display()
                ));
            }
        }
    }
    assert!(long.is_empty(), "too long:\n{}", long.join("\n"));
}

#[test]
fn errors_are_types_not_strings() {
    let mut paths = Vec::new();
    sources(Path::new("src"), &mut paths);
    sources(Path::new(PYTHON_SOURCES), &mut paths);
    let mut found = Vec::new();
    for path in paths {
        let text = std::fs::read_to_string(root().join(&path)).expect("readable");
        let code = without_tests(&code_only(&text));
        let mut from = 0;
        while let Some(at) = code[from..].find("Result<") {
            let at = from + at;
            from = at + 7;
            // The generic arguments, to the `>` that closes them.
            let mut depth = 1;
            let mut end = from;
            for (i, ch) in code[from..].char_indices() {
                match ch {
                    '<' => depth += 1,
                    '>' => {
                        depth -= 1;
                        if depth == 0 {
                            end = from + i;
                            break;
                        }
                    }
                    _ => {}
                }
            }
            let args = &code[from..end];
            let mut depth = 0;
            let mut last = 0;
            for (i, ch) in args.char_indices() {
                match ch {
                    '<' | '(' | '[' => depth += 1,
                    '>' | ')' | ']' => depth -= 1,
                    ',' if depth == 0 => last = i + 1,
                    _ => {}
                }
            }
            if last > 0 && args[last..].trim() == "String" {
                let line = code[..at].lines().count();
                found.push(format!("{}:{line}: Result<{args}>", path.display()));
            }
        }
    }
    assert!(found.is_empty(), "errors as strings:\n{}", found.join("\n"));
}

/// The checker itself: the paths it reads from a made-up file resolve as the compiler would.
/// The Python module, like the binary, reaches MuJoCo only through the library's layers (a
/// plant, a report), never its bindings.
#[test]
fn the_python_module_goes_through_the_library() {
    let mut paths = Vec::new();
    sources(Path::new(PYTHON_SOURCES), &mut paths);
    assert!(
        !paths.is_empty(),
        "{PYTHON_SOURCES} holds the module's sources"
    );
    let mut found = Vec::new();
    for path in paths {
        let text = std::fs::read_to_string(root().join(&path)).expect("readable");
        let code: String = code_only(&text).split_whitespace().collect();
        if code.contains("mj_ilc::mujoco") {
            found.push(path.display().to_string());
        }
    }
    assert!(
        found.is_empty(),
        "imports mj_ilc::mujoco: {}",
        found.join(", ")
    );
}

#[test]
fn the_checker_reads_uses_and_paths() {
    let code = code_only(
        "use crate::a::{b::{C, D as E}, F};\n// use crate::nope;\nfn g() { let s = \"crate::x::y\"; super::h::I::new(); }\n",
    );
    let f = parse(Path::new("src/m/n.rs"), &without_tests(&code));
    let used: Vec<String> = f.uses.iter().map(|(p, _, _)| p.join("::")).collect();
    assert_eq!(used, ["crate::a::b::C", "crate::a::b::D", "crate::a::F"]);
    assert!(f.paths.iter().any(|p| p.join("::") == "super::h::I::new"));
    assert!(!f.paths.iter().any(|p| p.join("::").contains("crate::x")));
    assert!(f.defines.contains("g"));
    let tests = without_tests("#[cfg(test)]\nmod tests { use crate::z; }\nfn k() {}\n");
    assert!(!tests.contains("crate::z") && tests.contains("fn k"));
}
