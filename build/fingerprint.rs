//! Token-level fingerprints of the library's source modules, and the graph of which module's
//! code refers to which. Shared by the build script (`build/main.rs`, which compiles the result
//! into the crate for cache keys) and by tests (`tests/layers.rs`, `tests/fingerprint.rs`).
//!
//! A fingerprint hashes what the compiler sees, not how it is written: the file is tokenized
//! (proc-macro2, outside a macro context, parses any Rust source), and
//! - comments and doc comments (`#[doc = …]` after tokenization) are dropped,
//! - `#[cfg(test)]` items are dropped (tests do not change results),
//! - `use` and `mod` declarations are reduced to the sorted set of what they import or declare
//!   (rustfmt reorders both),
//! - a trailing comma (before a closing delimiter or the `>` of a generic list) is dropped, and
//!   a match arm's or closure's block holding a single expression (`=> { x }`, `|a| { x }`) is
//!   read as the bare expression (rustfmt adds and removes both as line width demands),
//! - two touching puncts count as one token only when they form a compound operator (`::`,
//!   `->`, `&&`, `+=` …): whether `<` touches `&` is whitespace, which rustfmt owns,
//!
//! so `cargo fmt` or a comment edit leaves every fingerprint unchanged, while any change to code
//! changes it. Files a module embeds (`include_str!`, `include_bytes!`) are hashed with it.
//!
//! Dependencies are resolved from paths in the code: `use` trees and qualified paths starting at
//! `crate`, `self`, `super`, a child module or a name the file imports. A path into a module is
//! followed through that module's imports (`pub use` re-exports), so `crate::workflow::StepKind`
//! counts as a use of `workflow::kind`, not of everything `workflow` declares. What this cannot
//! see — a trait impl in a module nothing names, a macro defined elsewhere — is what a step
//! kind's manual `VERSION` is for.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use proc_macro2::{Delimiter, Spacing, TokenStream, TokenTree};

/// One module of the library: its file(s), fingerprint and the modules its code names.
#[derive(Debug, Clone)]
pub struct Module {
    /// `stats::logistic`; the crate root is `""`.
    pub path: String,
    /// The `.rs` file, relative to the crate root (`src/stats/logistic.rs`).
    pub file: String,
    /// BLAKE3 (hex) of the canonical token text and of every embedded file.
    pub fingerprint: String,
    /// Files embedded by `include_str!`/`include_bytes!`: relative path → BLAKE3 hex.
    pub includes: BTreeMap<String, String>,
    /// Module paths this module's code refers to (never itself).
    pub deps: BTreeSet<String>,
}

/// Every module reachable from `src/lib.rs` through `mod` declarations.
#[derive(Debug, Clone, Default)]
pub struct SourceTree {
    pub modules: BTreeMap<String, Module>,
}

/// A file, tokenized and reduced to what the fingerprint and the resolver need.
struct Parsed {
    /// Canonical token text (uses and mods removed).
    text: String,
    /// Flattened use trees: (visibility is `pub`, segments, alias), e.g. `crate::a::B as C`.
    uses: Vec<(bool, Vec<String>, Option<String>)>,
    /// Child modules declared with `mod x;` (not cfg(test)).
    mods: Vec<String>,
    /// Qualified paths in the code (≥ 2 segments).
    paths: Vec<Vec<String>>,
    /// Literal arguments of `include_str!` / `include_bytes!`.
    includes: Vec<String>,
    /// Every identifier in the code (outside `use`/`mod` declarations and cfg(test) items).
    idents: BTreeSet<String>,
}

/// Analyse the crate whose root is `crate_dir` (it holds `src/lib.rs`).
pub fn analyse(crate_dir: &Path) -> Result<SourceTree, String> {
    let mut parsed: BTreeMap<String, (String, PathBuf, Parsed)> = BTreeMap::new();
    let mut queue = vec![(String::new(), crate_dir.join("src").join("lib.rs"))];
    while let Some((module, file)) = queue.pop() {
        let text =
            std::fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display()))?;
        let p = parse(&text).map_err(|e| format!("{}: {e}", file.display()))?;
        for child in &p.mods {
            let child_path = join(&module, child);
            let child_file = child_file(&file, &module, child);
            queue.push((child_path, child_file));
        }
        let rel = file
            .strip_prefix(crate_dir)
            .unwrap_or(&file)
            .to_string_lossy()
            .replace('\\', "/");
        parsed.insert(module, (rel, file, p));
    }
    let names: BTreeSet<String> = parsed.keys().cloned().collect();
    let mut tree = SourceTree::default();
    for (module, (rel, file, p)) in &parsed {
        let mut hasher = blake3::Hasher::new();
        hasher.update(p.text.as_bytes());
        let mut uses: Vec<String> = p
            .uses
            .iter()
            .map(|(public, segs, alias)| {
                format!(
                    "{}use {}{}",
                    if *public { "pub " } else { "" },
                    segs.join("::"),
                    alias
                        .as_ref()
                        .map(|a| format!(" as {a}"))
                        .unwrap_or_default()
                )
            })
            .collect();
        uses.sort();
        let mut mods = p.mods.clone();
        mods.sort();
        hasher.update(format!("\u{0}uses {uses:?}\u{0}mods {mods:?}").as_bytes());
        let mut includes = BTreeMap::new();
        let dir = file.parent().unwrap_or(Path::new("."));
        for inc in &p.includes {
            let path = dir.join(inc);
            let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            let h = blake3::hash(&bytes).to_hex().to_string();
            hasher.update(format!("\u{0}include {inc} {h}").as_bytes());
            let rel_inc = path
                .strip_prefix(crate_dir)
                .unwrap_or(&path)
                .to_string_lossy()
                .replace('\\', "/");
            includes.insert(normalize(&rel_inc), h);
        }
        let mut deps = BTreeSet::new();
        let resolver = Resolver {
            parsed: &parsed,
            names: &names,
        };
        // An import counts where the module's own code names it: a `pub use` that only
        // re-exports is followed by the importers' resolution instead (else a `mod.rs` that
        // re-exports its children would pull all of them into every user's closure).
        for (_, segs, alias) in &p.uses {
            let used = match bound_name(segs, alias.as_deref()) {
                Some("*") | None => true,
                Some(name) => p.idents.contains(name),
            };
            if used && let Some(d) = resolver.resolve(module, segs, 0) {
                deps.insert(d);
            }
        }
        for segs in &p.paths {
            if let Some(d) = resolver.resolve(module, segs, 0) {
                deps.insert(d);
            }
        }
        deps.remove(module);
        tree.modules.insert(
            module.clone(),
            Module {
                path: module.clone(),
                file: rel.clone(),
                fingerprint: hasher.finalize().to_hex().to_string(),
                includes,
                deps,
            },
        );
    }
    Ok(tree)
}

impl SourceTree {
    /// `module` and every module it depends on, transitively.
    pub fn closure(&self, module: &str) -> BTreeSet<String> {
        let mut seen = BTreeSet::new();
        let mut stack = vec![module.to_string()];
        while let Some(m) = stack.pop() {
            if let Some(info) = self.modules.get(&m)
                && seen.insert(m.clone())
            {
                stack.extend(info.deps.iter().cloned());
            }
        }
        seen
    }

    /// Pairs of distinct modules that depend on each other directly.
    pub fn mutual_pairs(&self) -> Vec<(String, String)> {
        let mut out = Vec::new();
        for (a, m) in &self.modules {
            for b in &m.deps {
                if a < b && self.modules.get(b).is_some_and(|mb| mb.deps.contains(a)) {
                    out.push((a.clone(), b.clone()));
                }
            }
        }
        out
    }
}

fn join(module: &str, child: &str) -> String {
    if module.is_empty() {
        child.to_string()
    } else {
        format!("{module}::{child}")
    }
}

/// Where `mod child;` declared in `file` (of `module`) lives: beside a `mod.rs`/`lib.rs`, else
/// in the folder named after the declaring file.
fn child_file(file: &Path, module: &str, child: &str) -> PathBuf {
    let dir = file.parent().unwrap_or(Path::new("."));
    let stem = file.file_stem().and_then(|s| s.to_str()).unwrap_or("");
    let base = if module.is_empty() || stem == "mod" {
        dir.to_path_buf()
    } else {
        dir.join(stem)
    };
    let flat = base.join(format!("{child}.rs"));
    if flat.exists() {
        flat
    } else {
        base.join(child).join("mod.rs")
    }
}

fn normalize(path: &str) -> String {
    let mut out: Vec<&str> = Vec::new();
    for part in path.split('/') {
        match part {
            "." | "" => {}
            ".." => {
                out.pop();
            }
            p => out.push(p),
        }
    }
    out.join("/")
}

struct Resolver<'a> {
    parsed: &'a BTreeMap<String, (String, PathBuf, Parsed)>,
    names: &'a BTreeSet<String>,
}

impl Resolver<'_> {
    /// The module that path `segs`, written in `module`, lands in (following imports), or
    /// `None` for a path outside the crate (std, a dependency).
    fn resolve(&self, module: &str, segs: &[String], depth: usize) -> Option<String> {
        if depth > 16 || segs.is_empty() {
            return None;
        }
        let mut cur: Vec<String> = if module.is_empty() {
            vec![]
        } else {
            module.split("::").map(str::to_string).collect()
        };
        let mut rest = segs;
        match segs[0].as_str() {
            "crate" => {
                cur.clear();
                rest = &segs[1..];
            }
            "self" | "super" => {
                while let Some(s) = rest.first() {
                    match s.as_str() {
                        "self" => {}
                        "super" => {
                            cur.pop()?;
                        }
                        _ => break,
                    }
                    rest = &rest[1..];
                }
            }
            first => {
                if self.names.contains(&join(module, first)) {
                    // a child module: relative path
                } else if let Some(target) = self.import(module, first) {
                    let mut full = target;
                    full.extend_from_slice(&segs[1..]);
                    return self.resolve(module, &full, depth + 1);
                } else {
                    return None;
                }
            }
        }
        let mut at = cur.join("::");
        for (i, s) in rest.iter().enumerate() {
            let child = join(&at, s);
            if self.names.contains(&child) {
                at = child;
                continue;
            }
            if s == "*" || s == "self" {
                return Some(at);
            }
            // An item of `at`: defined there, or imported there from elsewhere.
            if let Some(target) = self.import(&at, s) {
                let mut full = target;
                full.extend_from_slice(&rest[i + 1..]);
                return self.resolve(&at, &full, depth + 1).or(Some(at));
            }
            return Some(at);
        }
        Some(at)
    }

    /// The path a name is imported under in `module` (`use a::b::C;` gives `C` → `a::b::C`).
    fn import(&self, module: &str, name: &str) -> Option<Vec<String>> {
        let (_, _, p) = self.parsed.get(module)?;
        p.uses.iter().find_map(|(_, segs, alias)| {
            let bound = bound_name(segs, alias.as_deref())?;
            (bound == name && bound != "*").then(|| {
                let mut s = segs.clone();
                if s.last().map(String::as_str) == Some("self") {
                    s.pop();
                }
                s
            })
        })
    }
}

/// The name a use entry binds: its alias, its last segment, or for `a::b::{self}` `b`.
fn bound_name<'a>(segs: &'a [String], alias: Option<&'a str>) -> Option<&'a str> {
    if let Some(a) = alias {
        return Some(a);
    }
    let last = segs.last()?;
    if last == "self" {
        segs.get(segs.len().checked_sub(2)?).map(String::as_str)
    } else {
        Some(last.as_str())
    }
}

/// The canonical text a file's fingerprint hashes (without its use/mod sets): for tests and
/// for finding what made two fingerprints differ.
pub fn canonical_text(source: &str) -> Result<String, String> {
    parse(source).map(|p| p.text)
}

/// Pairs of touching puncts that form one operator token.
const COMPOUND: &[[char; 2]] = &[
    [':', ':'],
    ['-', '>'],
    ['=', '>'],
    ['=', '='],
    ['!', '='],
    ['<', '='],
    ['>', '='],
    ['&', '&'],
    ['|', '|'],
    ['+', '='],
    ['-', '='],
    ['*', '='],
    ['/', '='],
    ['%', '='],
    ['^', '='],
    ['&', '='],
    ['|', '='],
    ['.', '.'],
    ['.', '='],
];

/// A block's tokens that hold one expression and nothing else (no statement, no binding).
fn single_expression(inner: &[TokenTree]) -> bool {
    !inner.is_empty()
        && !inner.iter().any(|t| is_punct(t, ';'))
        && !inner.iter().any(|t| is_ident(t, "let"))
}

/// The expression of a block `{ x }`, or of `{ return x; }` (rustfmt's block for a diverging
/// arm `=> return x,` adds the `;`): `None` for any other block.
fn block_expression(inner: &[TokenTree]) -> Option<&[TokenTree]> {
    if single_expression(inner) {
        return Some(inner);
    }
    let (last, body) = inner.split_last()?;
    let diverging = body
        .first()
        .is_some_and(|t| is_ident(t, "return") || is_ident(t, "break") || is_ident(t, "continue"));
    (is_punct(last, ';') && diverging && single_expression(body)).then_some(body)
}

/// Tokenize and reduce a file.
fn parse(text: &str) -> Result<Parsed, String> {
    let ts: TokenStream = text
        .parse()
        .map_err(|e| format!("does not tokenize: {e:?}"))?;
    let mut p = Parsed {
        text: String::new(),
        uses: Vec::new(),
        mods: Vec::new(),
        paths: Vec::new(),
        includes: Vec::new(),
        idents: BTreeSet::new(),
    };
    let tokens: Vec<TokenTree> = ts.into_iter().collect();
    walk(&tokens, &mut p, true);
    Ok(p)
}

fn is_punct(t: &TokenTree, c: char) -> bool {
    matches!(t, TokenTree::Punct(p) if p.as_char() == c)
}

fn is_ident(t: &TokenTree, s: &str) -> bool {
    matches!(t, TokenTree::Ident(i) if i == s)
}

/// The attribute starting at `i` (`#` `!`? `[...]`): its bracket group's tokens and its length.
fn attribute(tokens: &[TokenTree], i: usize) -> Option<(Vec<TokenTree>, usize)> {
    if !is_punct(tokens.get(i)?, '#') {
        return None;
    }
    let mut j = i + 1;
    if tokens.get(j).is_some_and(|t| is_punct(t, '!')) {
        j += 1;
    }
    match tokens.get(j)? {
        TokenTree::Group(g) if g.delimiter() == Delimiter::Bracket => {
            Some((g.stream().into_iter().collect(), j + 1 - i))
        }
        _ => None,
    }
}

/// Length of the item starting at `i`: through its first top-level brace group or `;`.
fn item_len(tokens: &[TokenTree], i: usize) -> usize {
    let mut j = i;
    while j < tokens.len() {
        match &tokens[j] {
            TokenTree::Group(g) if g.delimiter() == Delimiter::Brace => return j + 1 - i,
            t if is_punct(t, ';') => return j + 1 - i,
            _ => j += 1,
        }
    }
    j - i
}

/// Flatten a use tree into (segments, alias) pairs.
fn flatten_use(
    tokens: &[TokenTree],
    prefix: &[String],
    out: &mut Vec<(Vec<String>, Option<String>)>,
) {
    let mut segs = prefix.to_vec();
    let mut i = 0;
    let mut alias = None;
    let flush = |segs: &mut Vec<String>, alias: &mut Option<String>, out: &mut Vec<_>| {
        if segs.len() > prefix.len() {
            out.push((segs.clone(), alias.take()));
        }
        segs.truncate(prefix.len());
    };
    while i < tokens.len() {
        match &tokens[i] {
            TokenTree::Ident(id) if id == "as" => {
                if let Some(TokenTree::Ident(a)) = tokens.get(i + 1) {
                    alias = Some(a.to_string());
                }
                i += 2;
            }
            TokenTree::Ident(id) => {
                segs.push(id.to_string());
                i += 1;
            }
            TokenTree::Punct(p) if p.as_char() == '*' => {
                segs.push("*".into());
                i += 1;
            }
            TokenTree::Punct(p) if p.as_char() == ':' => i += 1,
            TokenTree::Punct(p) if p.as_char() == ',' => {
                flush(&mut segs, &mut alias, out);
                i += 1;
            }
            TokenTree::Group(g) if g.delimiter() == Delimiter::Brace => {
                let inner: Vec<TokenTree> = g.stream().into_iter().collect();
                flatten_use(&inner, &segs, out);
                segs.truncate(prefix.len());
                i += 1;
            }
            _ => i += 1,
        }
    }
    flush(&mut segs, &mut alias, out);
}

/// Canonical text of `tokens` into `p.text`, collecting uses, mods, paths and includes.
/// `items` says whether this token list is a sequence of items/statements (a file or a brace
/// block), where `use`/`mod` declarations and attributes appear.
fn walk(tokens: &[TokenTree], p: &mut Parsed, items: bool) {
    let mut i = 0;
    while i < tokens.len() {
        if let Some((attr, len)) = attribute(tokens, i) {
            let first = attr.first();
            if first.is_some_and(|t| is_ident(t, "doc")) {
                i += len;
                continue;
            }
            let cfg_test = first.is_some_and(|t| is_ident(t, "cfg"))
                && matches!(attr.get(1), Some(TokenTree::Group(g))
                    if g.stream().to_string().trim() == "test");
            if cfg_test {
                i += len;
                i += item_len(tokens, i);
                continue;
            }
        }
        // Visibility before `use`/`mod`: `pub`, `pub(crate)`, `pub(super)`.
        let mut j = i;
        let mut public = false;
        if tokens.get(j).is_some_and(|t| is_ident(t, "pub")) {
            public = true;
            j += 1;
            if matches!(tokens.get(j), Some(TokenTree::Group(g)) if g.delimiter() == Delimiter::Parenthesis)
            {
                j += 1;
            }
        }
        if items && tokens.get(j).is_some_and(|t| is_ident(t, "use")) {
            // through the `;` (a use tree's braces do not end it)
            let len = tokens[j..]
                .iter()
                .position(|t| is_punct(t, ';'))
                .map_or(tokens.len() - j, |k| k + 1);
            let body = &tokens[j + 1..(j + len).saturating_sub(1).max(j + 1)];
            let mut flat = Vec::new();
            flatten_use(body, &[], &mut flat);
            for (segs, alias) in flat {
                p.uses.push((public, segs, alias));
            }
            i = j + len;
            continue;
        }
        if items
            && tokens.get(j).is_some_and(|t| is_ident(t, "mod"))
            && matches!(tokens.get(j + 1), Some(TokenTree::Ident(_)))
            && tokens.get(j + 2).is_some_and(|t| is_punct(t, ';'))
        {
            if let Some(TokenTree::Ident(name)) = tokens.get(j + 1) {
                p.mods.push(name.to_string());
            }
            i = j + 3;
            continue;
        }
        // include_str!("…") / include_bytes!("…")
        if (is_ident(&tokens[i], "include_str") || is_ident(&tokens[i], "include_bytes"))
            && tokens.get(i + 1).is_some_and(|t| is_punct(t, '!'))
            && let Some(TokenTree::Group(g)) = tokens.get(i + 2)
            && let Some(TokenTree::Literal(l)) = g.stream().into_iter().next()
        {
            let s = l.to_string();
            if s.starts_with('"') && s.ends_with('"') && s.len() >= 2 {
                p.includes.push(s[1..s.len() - 1].to_string());
            }
        }
        // A qualified path `a::b(::c)*`, not preceded by `::` (an absolute extern path).
        if let TokenTree::Ident(first) = &tokens[i] {
            let after_colons =
                i >= 2 && is_punct(&tokens[i - 1], ':') && is_punct(&tokens[i - 2], ':');
            if !after_colons {
                let mut segs = vec![first.to_string()];
                let mut k = i + 1;
                while tokens.get(k).is_some_and(|t| is_punct(t, ':'))
                    && tokens.get(k + 1).is_some_and(|t| is_punct(t, ':'))
                {
                    match tokens.get(k + 2) {
                        Some(TokenTree::Ident(id)) => {
                            segs.push(id.to_string());
                            k += 3;
                        }
                        _ => break,
                    }
                }
                if segs.len() >= 2 {
                    p.paths.push(segs);
                }
            }
        }
        // `=> { single expression }` reads as `=> single expression,`.
        if is_punct(&tokens[i], '=')
            && matches!(&tokens[i], TokenTree::Punct(q) if q.spacing() == Spacing::Joint)
            && tokens.get(i + 1).is_some_and(|t| is_punct(t, '>'))
            && let Some(TokenTree::Group(g)) = tokens.get(i + 2)
        {
            let inner: Vec<TokenTree> = g.stream().into_iter().collect();
            if g.delimiter() == Delimiter::Brace
                && let Some(expr) = block_expression(&inner)
            {
                p.text.push_str("=> ");
                walk(expr, p, false);
                i += 3;
                if tokens.get(i).is_some_and(|t| is_punct(t, ',')) {
                    i += 1;
                }
                // as the bare form: a separating comma, none after the last arm
                if i < tokens.len() {
                    p.text.push_str(", ");
                }
                continue;
            }
        }
        // A closure's `|x| { single expression }` reads as `|x| single expression` (rustfmt
        // adds those braces when a body no longer fits on the line).
        if i > 0
            && is_punct(&tokens[i - 1], '|')
            && let TokenTree::Group(g) = &tokens[i]
            && g.delimiter() == Delimiter::Brace
        {
            let inner: Vec<TokenTree> = g.stream().into_iter().collect();
            if single_expression(&inner) {
                walk(&inner, p, false);
                i += 1;
                continue;
            }
        }
        // A trailing comma carries no meaning: at the end of a group, or before the `>` that
        // closes a generic list (`, >` occurs nowhere else).
        if is_punct(&tokens[i], ',')
            && (i + 1 == tokens.len() || tokens.get(i + 1).is_some_and(|t| is_punct(t, '>')))
        {
            i += 1;
            continue;
        }
        match &tokens[i] {
            TokenTree::Group(g) => {
                let (open, close) = match g.delimiter() {
                    Delimiter::Parenthesis => ("(", ")"),
                    Delimiter::Brace => ("{", "}"),
                    Delimiter::Bracket => ("[", "]"),
                    Delimiter::None => ("", ""),
                };
                p.text.push_str(open);
                p.text.push(' ');
                let inner: Vec<TokenTree> = g.stream().into_iter().collect();
                walk(&inner, p, g.delimiter() == Delimiter::Brace);
                p.text.push_str(close);
                p.text.push(' ');
            }
            TokenTree::Punct(q) => {
                p.text.push(q.as_char());
                // Whether two puncts touch is whitespace, which rustfmt owns (`Vec<&str>` is
                // `Vec<` `&str>`, wrapped it is `Vec<\n&str,\n>`); only a compound operator
                // is one token. `<<`/`>>` are left split: generic brackets close that way too.
                let next = match tokens.get(i + 1) {
                    Some(TokenTree::Punct(n)) if q.spacing() == Spacing::Joint => Some(n.as_char()),
                    _ => None,
                };
                let compound = next.is_some_and(|n| COMPOUND.contains(&[q.as_char(), n]));
                if !compound {
                    p.text.push(' ');
                }
            }
            TokenTree::Ident(id) => {
                let id = id.to_string();
                p.text.push_str(&id);
                p.text.push(' ');
                p.idents.insert(id);
            }
            TokenTree::Literal(l) => {
                p.text.push_str(&l.to_string());
                p.text.push(' ');
            }
        }
        i += 1;
    }
}
