//! `workflow.yaml`: the declared pipeline, parsed into typed steps.
//!
//! Parsing checks in two passes, both through serde_yaml so that every error carries the
//! parser's line and column (the second pass reads the text again only when the first pass's
//! values show an error, see [`checked_params`]):
//! 1. the document's shape (`deny_unknown_fields`, wrong types) into [`RawDoc`];
//! 2. a seeded pass that knows each step's kind from pass 1 and therefore can deserialize its
//!    `params` straight into the kind's typed struct, and check kinds, ids and `needs` *while
//!    the parser still knows where it is* — an error raised inside a visitor gets the position of
//!    the node being read. (serde_yaml keeps no spans in `Value`, hence this design.)

use std::cell::RefCell;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

use serde::Deserialize;
use serde::de::{self, DeserializeSeed, IgnoredAny, MapAccess, SeqAccess, Visitor};
use serde_json::Value;

use super::kind::Registry;
use crate::error::{Error, Result};

/// Per-step resource request for cluster executors; ignored by the local scheduler.
#[derive(Debug, Clone, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Resources {
    #[serde(default = "Resources::default_cpus")]
    pub cpus: u32,
    #[serde(default = "Resources::default_mem")]
    pub mem_mb: u64,
    #[serde(default = "Resources::default_time")]
    pub time_min: u64,
}

impl Resources {
    fn default_cpus() -> u32 {
        1
    }
    fn default_mem() -> u64 {
        2048
    }
    fn default_time() -> u64 {
        30
    }
}

impl Default for Resources {
    fn default() -> Self {
        Resources {
            cpus: 1,
            mem_mb: 2048,
            time_min: 30,
        }
    }
}

/// `per:` — the only fan-out dimension the paper needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Per {
    Species,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDoc {
    #[serde(default)]
    #[allow(dead_code)]
    workflow: Option<String>,
    seed: u64,
    #[serde(default = "default_data")]
    data: String,
    steps: Vec<RawStep>,
}

fn default_data() -> String {
    "data".into()
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStep {
    id: String,
    kind: String,
    /// `Some(Null)` for an explicit `params: ~`, `None` when absent (the two differ: only an
    /// absent block means "all defaults").
    #[serde(default, deserialize_with = "present")]
    params: Option<serde_yaml::Value>,
    #[serde(default)]
    needs: Vec<String>,
    #[serde(default)]
    per: Option<Per>,
    #[serde(default)]
    panels: Vec<String>,
    #[serde(default)]
    resources: Option<Resources>,
}

/// One declared step, its params validated and canonical.
#[derive(Debug, Clone, PartialEq)]
pub struct StepSpec {
    pub id: String,
    pub kind: String,
    pub params: Value,
    pub needs: Vec<String>,
    pub per: Option<Per>,
    pub panels: Vec<String>,
    pub resources: Resources,
}

/// The whole workflow file.
#[derive(Debug, Clone, PartialEq)]
pub struct Spec {
    /// The file name used in error messages.
    pub file: String,
    pub text: String,
    pub seed: u64,
    pub data: String,
    pub steps: Vec<StepSpec>,
}

/// `file:line:col: message` from a serde_yaml error.
///
/// An error raised inside a seeded visitor travels out through every enclosing node, and
/// serde_yaml appends each node's position and path on the way; the *first* position in the
/// text is the innermost, which is where the user must look.
fn located(file: &str, e: &serde_yaml::Error) -> Error {
    let text = e.to_string();
    let mut inner: Option<(usize, usize)> = None;
    let mut msg = String::new();
    let mut rest = text.as_str();
    while let Some(i) = rest.find(" at line ") {
        msg.push_str(&rest[..i]);
        let tail = &rest[i + " at line ".len()..];
        let digits = |s: &str| {
            s.chars()
                .take_while(|c| c.is_ascii_digit())
                .collect::<String>()
        };
        let line = digits(tail);
        let after = &tail[line.len()..];
        let (col, after) = match after.strip_prefix(" column ") {
            Some(a) => {
                let c = digits(a);
                let n = c.len();
                (c, &a[n..])
            }
            None => (String::new(), after),
        };
        if inner.is_none()
            && let (Ok(l), Ok(c)) = (line.parse(), col.parse())
        {
            inner = Some((l, c));
        }
        rest = after;
    }
    msg.push_str(rest);
    // "steps[0]: steps[0].params: steps[0].params.bootstrap: invalid type" → keep the last path.
    let mut parts: Vec<&str> = msg.split(": ").collect();
    while parts.len() > 2 && !parts[0].contains(' ') && parts[1].starts_with(parts[0]) {
        parts.remove(0);
    }
    let msg = parts.join(": ");
    match inner.or_else(|| e.location().map(|l| (l.line(), l.column()))) {
        Some((l, c)) => Error::input(format!("{file}:{l}:{c}: {msg}")),
        None => Error::input(format!("{file}: {msg}")),
    }
}

impl Spec {
    /// Parse and check `text` (the contents of `file`) against the registered kinds.
    pub fn parse(file: &str, text: &str, registry: &Registry) -> Result<Spec> {
        let raw: RawDoc = serde_yaml::from_str(text).map_err(|e| located(file, &e))?;
        let params = match checked_params(&raw, registry) {
            Some(params) => params,
            // Something is wrong: the seeded pass finds it again, with its line and column.
            None => {
                let check = Check {
                    registry,
                    kinds: raw.steps.iter().map(|s| s.kind.clone()).collect(),
                    ids: raw.steps.iter().map(|s| s.id.clone()).collect(),
                    seen: RefCell::new(BTreeSet::new()),
                    locate: None,
                };
                DocSeed { check: &check }
                    .deserialize(serde_yaml::Deserializer::from_str(text))
                    .map_err(|e| located(file, &e))?
            }
        };
        let mut steps = Vec::with_capacity(raw.steps.len());
        for (s, p) in raw.steps.into_iter().zip(params) {
            steps.push(StepSpec {
                id: s.id,
                kind: s.kind,
                params: p,
                needs: s.needs,
                per: s.per,
                panels: s.panels,
                resources: s.resources.unwrap_or_default(),
            });
        }
        let spec = Spec {
            file: file.to_string(),
            text: text.to_string(),
            seed: raw.seed,
            data: raw.data,
            steps,
        };
        spec.check_cycles()?;
        for s in &spec.steps {
            if s.per.is_none() && s.panels.iter().any(|p| p.contains("{species}")) {
                return Err(Error::input(format!(
                    "{}: panel label with {{species}} on a step that is not `per: species`",
                    spec.locate(&s.id)
                )));
            }
        }
        Ok(spec)
    }

    /// `file:line:col` of step `id`'s `id:` value, for errors found after parsing.
    pub fn locate(&self, id: &str) -> String {
        let check = Check {
            registry: &Registry::default(),
            kinds: vec![],
            ids: BTreeSet::new(),
            seen: RefCell::new(BTreeSet::new()),
            locate: Some(id.to_string()),
        };
        match (DocSeed { check: &check })
            .deserialize(serde_yaml::Deserializer::from_str(&self.text))
        {
            Err(e) => match e.location() {
                Some(l) => format!("{}:{}:{}", self.file, l.line(), l.column()),
                None => self.file.clone(),
            },
            Ok(_) => self.file.clone(),
        }
    }

    pub fn step(&self, id: &str) -> Option<&StepSpec> {
        self.steps.iter().find(|s| s.id == id)
    }

    /// Step-level cycle check (instance edges follow step edges, so this suffices).
    fn check_cycles(&self) -> Result<()> {
        let index: BTreeMap<&str, usize> = self
            .steps
            .iter()
            .enumerate()
            .map(|(i, s)| (s.id.as_str(), i))
            .collect();
        let deps: Vec<Vec<usize>> = self
            .steps
            .iter()
            .map(|s| {
                s.needs
                    .iter()
                    .filter_map(|n| index.get(need_step(n)).copied())
                    .collect()
            })
            .collect();
        // 0 = unvisited, 1 = on the stack, 2 = done
        let mut state = vec![0u8; self.steps.len()];
        let mut stack: Vec<usize> = Vec::new();
        fn dfs(
            v: usize,
            deps: &[Vec<usize>],
            state: &mut [u8],
            stack: &mut Vec<usize>,
        ) -> Option<Vec<usize>> {
            state[v] = 1;
            stack.push(v);
            for &w in &deps[v] {
                if state[w] == 1 {
                    let start = stack.iter().position(|&x| x == w).unwrap_or(0);
                    let mut cycle = stack[start..].to_vec();
                    cycle.push(w);
                    return Some(cycle);
                }
                if state[w] == 0
                    && let Some(c) = dfs(w, deps, state, stack)
                {
                    return Some(c);
                }
            }
            stack.pop();
            state[v] = 2;
            None
        }
        for v in 0..self.steps.len() {
            if state[v] == 0
                && let Some(cycle) = dfs(v, &deps, &mut state, &mut stack)
            {
                {
                    // Print the cycle in dependency order: a needs b needs … needs a.
                    let names: Vec<&str> =
                        cycle.iter().map(|&i| self.steps[i].id.as_str()).collect();
                    return Err(Error::input(format!(
                        "{}: dependency cycle: {}",
                        self.locate(names[0]),
                        names.join(" needs ")
                    )));
                }
            }
        }
        Ok(())
    }
}

/// Deserializes a present field as `Some`, `null` included.
fn present<'de, D: de::Deserializer<'de>>(
    d: D,
) -> std::result::Result<Option<serde_yaml::Value>, D::Error> {
    serde_yaml::Value::deserialize(d).map(Some)
}

/// The checks of the seeded pass (ids, kinds, needs, params into their kinds' types) on the
/// values pass 1 already holds: the canonical params when all hold, `None` at the first that
/// fails. Parsing the text once instead of twice halves the cost of a large workflow
/// (a 100,000-step chain: 1.0 s → 0.57 s); only a workflow with an error pays the second pass
/// that locates it.
fn checked_params(raw: &RawDoc, registry: &Registry) -> Option<Vec<Value>> {
    let ids: std::collections::HashSet<&str> = raw.steps.iter().map(|s| s.id.as_str()).collect();
    let mut seen = std::collections::HashSet::with_capacity(raw.steps.len());
    let mut out = Vec::with_capacity(raw.steps.len());
    for s in &raw.steps {
        if valid_step_id(&s.id).is_err() || !seen.insert(s.id.as_str()) {
            return None;
        }
        let kind = registry.get(&s.kind)?;
        if !s.needs.iter().all(|n| ids.contains(need_step(n))) {
            return None;
        }
        let params = match &s.params {
            Some(v) => {
                let mut erased = <dyn erased_serde::Deserializer>::erase(v);
                kind.parse_params(&mut erased).ok()?
            }
            None => kind.check_params(&Value::Object(Default::default())).ok()?,
        };
        out.push(params);
    }
    Some(out)
}

/// The step id part of a `needs` entry (`logistic` or `logistic/kamptonema_animale`).
pub fn need_step(need: &str) -> &str {
    need.split('/').next().unwrap_or(need)
}

struct Check<'a> {
    registry: &'a Registry,
    kinds: Vec<String>,
    ids: BTreeSet<String>,
    seen: RefCell<BTreeSet<String>>,
    /// When set, the pass stops with an error at this step id (to learn its position).
    locate: Option<String>,
}

struct DocSeed<'a> {
    check: &'a Check<'a>,
}

impl<'de> DeserializeSeed<'de> for DocSeed<'_> {
    type Value = Vec<Value>;
    fn deserialize<D: de::Deserializer<'de>>(
        self,
        d: D,
    ) -> std::result::Result<Vec<Value>, D::Error> {
        d.deserialize_map(self)
    }
}

impl<'de> Visitor<'de> for DocSeed<'_> {
    type Value = Vec<Value>;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a workflow mapping")
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> std::result::Result<Vec<Value>, A::Error> {
        let mut out = Vec::new();
        while let Some(key) = map.next_key::<String>()? {
            if key == "steps" {
                out = map.next_value_seed(StepsSeed { check: self.check })?;
            } else {
                map.next_value::<IgnoredAny>()?;
            }
        }
        Ok(out)
    }
}

struct StepsSeed<'a> {
    check: &'a Check<'a>,
}

impl<'de> DeserializeSeed<'de> for StepsSeed<'_> {
    type Value = Vec<Value>;
    fn deserialize<D: de::Deserializer<'de>>(
        self,
        d: D,
    ) -> std::result::Result<Vec<Value>, D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for StepsSeed<'_> {
    type Value = Vec<Value>;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a list of steps")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> std::result::Result<Vec<Value>, A::Error> {
        let mut out = Vec::new();
        while let Some(p) = seq.next_element_seed(StepSeed {
            check: self.check,
            index: out.len(),
        })? {
            out.push(p);
        }
        Ok(out)
    }
}

struct StepSeed<'a> {
    check: &'a Check<'a>,
    index: usize,
}

impl<'de> DeserializeSeed<'de> for StepSeed<'_> {
    type Value = Value;
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> std::result::Result<Value, D::Error> {
        d.deserialize_map(self)
    }
}

/// A step id names cache state files, report anchors and (with a species) instance ids
/// `step/species`: letters, digits, `_` and `-`, starting with a letter, at most 64 long, so
/// it can never be a path (`../x`) or look like an instance (`a/b`).
fn valid_step_id(id: &str) -> std::result::Result<(), String> {
    let ok_char = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-';
    if id.is_empty()
        || id.len() > 64
        || !id.starts_with(|c: char| c.is_ascii_alphabetic())
        || !id.chars().all(ok_char)
    {
        return Err(format!(
            "step id '{id}' is not allowed: use letters, digits, '_' and '-', starting with a \
             letter (at most 64)"
        ));
    }
    Ok(())
}

impl<'de> Visitor<'de> for StepSeed<'_> {
    type Value = Value;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a step mapping")
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> std::result::Result<Value, A::Error> {
        let check = self.check;
        let kind_name = check.kinds.get(self.index).cloned().unwrap_or_default();
        let kind = check.registry.get(&kind_name);
        let mut params: Option<Value> = None;
        while let Some(key) = map.next_key::<String>()? {
            match key.as_str() {
                "id" => {
                    let id: String = map.next_value()?;
                    if check.locate.as_deref() == Some(id.as_str()) {
                        return Err(de::Error::custom("located"));
                    }
                    if check.locate.is_none() {
                        valid_step_id(&id).map_err(de::Error::custom)?;
                    }
                    if check.locate.is_none() && !check.seen.borrow_mut().insert(id.clone()) {
                        return Err(de::Error::custom(format!("duplicate step id '{id}'")));
                    }
                }
                "kind" => {
                    let k: String = map.next_value()?;
                    if check.locate.is_none() && kind.is_none() {
                        return Err(de::Error::custom(format!(
                            "unknown step kind '{k}' (known: {})",
                            check.registry.names().join(", ")
                        )));
                    }
                }
                "params" => match kind {
                    Some(kind) if check.locate.is_none() => {
                        params = Some(map.next_value_seed(ParamsSeed {
                            kind: kind.as_ref(),
                        })?);
                    }
                    _ => {
                        map.next_value::<IgnoredAny>()?;
                    }
                },
                "needs" if check.locate.is_none() => {
                    map.next_value_seed(NeedsSeed { check })?;
                }
                _ => {
                    map.next_value::<IgnoredAny>()?;
                }
            }
        }
        match (params, kind) {
            (Some(p), _) => Ok(p),
            (None, Some(kind)) if check.locate.is_none() => kind
                .check_params(&Value::Object(Default::default()))
                .map_err(|e| de::Error::custom(format!("params: {e}"))),
            _ => Ok(Value::Null),
        }
    }
}

struct ParamsSeed<'a> {
    kind: &'a dyn super::kind::DynKind,
}

impl<'de> DeserializeSeed<'de> for ParamsSeed<'_> {
    type Value = Value;
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> std::result::Result<Value, D::Error> {
        let mut erased = <dyn erased_serde::Deserializer>::erase(d);
        self.kind
            .parse_params(&mut erased)
            .map_err(de::Error::custom)
    }
}

struct NeedsSeed<'a> {
    check: &'a Check<'a>,
}

impl<'de> DeserializeSeed<'de> for NeedsSeed<'_> {
    type Value = ();
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> std::result::Result<(), D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for NeedsSeed<'_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a list of step ids")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> std::result::Result<(), A::Error> {
        while seq
            .next_element_seed(NeedSeed { check: self.check })?
            .is_some()
        {}
        Ok(())
    }
}

struct NeedSeed<'a> {
    check: &'a Check<'a>,
}

impl<'de> DeserializeSeed<'de> for NeedSeed<'_> {
    type Value = ();
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> std::result::Result<(), D::Error> {
        let need = String::deserialize(d)?;
        if !self.check.ids.contains(need_step(&need)) {
            return Err(de::Error::custom(format!(
                "needs '{need}', but no step has id '{}'",
                need_step(&need)
            )));
        }
        Ok(())
    }
}
