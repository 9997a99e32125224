//! The instance graph: steps fanned out over species, edges resolved, targets closed upward.

use std::collections::{BTreeMap, BTreeSet};

use super::spec::{Per, Spec, need_step};
use super::suggest;
use crate::error::{Error, Result};

/// One runnable unit: a step, or one species' copy of a `per: species` step.
#[derive(Debug, Clone, PartialEq)]
pub struct Instance {
    /// `step` or `step/species`.
    pub id: String,
    /// Index into `Spec::steps`.
    pub step: usize,
    pub species: Option<String>,
    /// Instances this one needs, as indices into `Graph::instances`.
    pub needs: Vec<usize>,
}

/// All instances in a topological order (every instance after the ones it needs).
#[derive(Debug, Clone, Default)]
pub struct Graph {
    pub instances: Vec<Instance>,
    pub index: BTreeMap<String, usize>,
    /// Panel id → instances that draw it.
    pub panels: BTreeMap<String, Vec<usize>>,
}

/// A step's `panels:` label for one of its instances: `{species}` becomes the instance's
/// species, so `panels: [species-{species}]` on `per: species` steps makes `species-<id>` a
/// target that denotes exactly that species' instances.
fn panel_label(label: &str, inst: &Instance) -> String {
    match &inst.species {
        Some(sp) => label.replace("{species}", sp),
        None => label.to_string(),
    }
}

impl Graph {
    /// Fan out `spec` over `species` (the manifest's ids, in manifest order).
    pub fn build(spec: &Spec, species: &[String]) -> Result<Graph> {
        let mut by_step: BTreeMap<&str, Vec<(Option<String>, String)>> = BTreeMap::new();
        // step id → whether it fans out (a map: looking steps up by scan made a 10⁵-step
        // workflow quadratic)
        let fans_out: BTreeMap<&str, bool> = spec
            .steps
            .iter()
            .map(|s| (s.id.as_str(), s.per.is_some()))
            .collect();
        for s in &spec.steps {
            let list = match s.per {
                Some(Per::Species) => species
                    .iter()
                    .map(|sp| (Some(sp.clone()), format!("{}/{sp}", s.id)))
                    .collect(),
                None => vec![(None, s.id.clone())],
            };
            by_step.insert(s.id.as_str(), list);
        }
        // Resolve needs at instance level, then order by Kahn's algorithm (stable in spec order).
        let mut pending: Vec<(String, usize, Option<String>, Vec<String>)> = Vec::new();
        for (si, s) in spec.steps.iter().enumerate() {
            for (sp, id) in &by_step[s.id.as_str()] {
                let mut needs = Vec::new();
                for n in &s.needs {
                    let target = need_step(n);
                    let Some(cands) = by_step.get(target) else {
                        return Err(Error::input(format!(
                            "{}: needs unknown step '{n}'",
                            spec.locate(&s.id)
                        )));
                    };
                    if n.contains('/') {
                        if !cands.iter().any(|(_, cid)| cid == n) {
                            return Err(Error::input(format!(
                                "{}: needs '{n}', but '{target}' has no such instance (species: {})",
                                spec.locate(&s.id),
                                species.join(", ")
                            )));
                        }
                        needs.push(n.clone());
                    } else {
                        let fanned = fans_out.get(target).copied().unwrap_or(false);
                        match (fanned, sp) {
                            // per-species needs per-species: same species
                            (true, Some(sp)) => needs.push(format!("{target}/{sp}")),
                            // a gathering step needs every species' instance
                            (true, None) => needs.extend(cands.iter().map(|(_, c)| c.clone())),
                            (false, _) => needs.push(target.to_string()),
                        }
                    }
                }
                pending.push((id.clone(), si, sp.clone(), needs));
            }
        }
        let mut placed: BTreeMap<String, usize> = BTreeMap::new();
        let mut instances: Vec<Instance> = Vec::with_capacity(pending.len());
        let mut done = vec![false; pending.len()];
        loop {
            let mut progressed = false;
            for (pi, (id, si, sp, needs)) in pending.iter().enumerate() {
                if done[pi] || !needs.iter().all(|n| placed.contains_key(n)) {
                    continue;
                }
                let idx = instances.len();
                instances.push(Instance {
                    id: id.clone(),
                    step: *si,
                    species: sp.clone(),
                    needs: needs.iter().map(|n| placed[n]).collect(),
                });
                placed.insert(id.clone(), idx);
                done[pi] = true;
                progressed = true;
            }
            if !progressed {
                break;
            }
        }
        if let Some(pi) = done.iter().position(|d| !d) {
            // Only reachable through instance-level self-reference (`a` needs `a/x`).
            return Err(Error::input(format!(
                "{}: dependency cycle through instance '{}'",
                spec.locate(&spec.steps[pending[pi].1].id),
                pending[pi].0
            )));
        }
        let mut panels: BTreeMap<String, Vec<usize>> = BTreeMap::new();
        for (i, inst) in instances.iter().enumerate() {
            for p in &spec.steps[inst.step].panels {
                panels.entry(panel_label(p, inst)).or_default().push(i);
            }
        }
        Ok(Graph {
            index: placed,
            instances,
            panels,
        })
    }

    /// Instances a target name denotes: an instance id, a step id, or a panel id.
    pub fn resolve(&self, spec: &Spec, target: &str) -> Result<Vec<usize>> {
        if let Some(&i) = self.index.get(target) {
            return Ok(vec![i]);
        }
        let of_step: Vec<usize> = self
            .instances
            .iter()
            .enumerate()
            .filter(|(_, inst)| spec.steps[inst.step].id == target)
            .map(|(i, _)| i)
            .collect();
        if !of_step.is_empty() {
            return Ok(of_step);
        }
        if let Some(p) = self.panels.get(target) {
            return Ok(p.clone());
        }
        let known = spec
            .steps
            .iter()
            .map(|s| s.id.as_str())
            .chain(self.panels.keys().map(String::as_str))
            .chain(self.index.keys().map(String::as_str));
        let hint = match suggest::closest(target, known) {
            Some(c) => format!("did you mean '{c}'?"),
            None => "`buckle plan` lists the instances, `buckle dag` the steps".to_string(),
        };
        Err(Error::input(format!("unknown target '{target}'; {hint}")))
    }

    /// The targets and everything upstream of them, in topological order. No targets: all.
    pub fn closure(&self, spec: &Spec, targets: &[String]) -> Result<Vec<usize>> {
        if targets.is_empty() {
            return Ok((0..self.instances.len()).collect());
        }
        let mut keep = BTreeSet::new();
        let mut stack = Vec::new();
        for t in targets {
            stack.extend(self.resolve(spec, t)?);
        }
        while let Some(i) = stack.pop() {
            if keep.insert(i) {
                stack.extend(self.instances[i].needs.iter().copied());
            }
        }
        // indices are already topological
        Ok(keep.into_iter().collect())
    }

    /// Instances downstream of `roots`, inclusive.
    pub fn descendants(&self, roots: &BTreeSet<usize>) -> BTreeSet<usize> {
        let mut out = roots.clone();
        for (i, inst) in self.instances.iter().enumerate() {
            if inst.needs.iter().any(|n| out.contains(n)) {
                out.insert(i);
            }
        }
        out
    }
}
