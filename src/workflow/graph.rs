//! The instance graph: steps fanned out over species, edges resolved, targets closed upward.

use std::collections::{BTreeMap, BTreeSet, HashMap, VecDeque};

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

/// The order in which repeated passes over `needs` (in index order, placing every instance whose
/// needs are placed) would place the instances — the order the engine has always used, so plans,
/// schedules and the report keep theirs — computed in linear time instead of one pass per
/// dependency level. In pass r an instance p is placed once every need q<p was placed by pass r
/// and every need q>p by pass r−1, so its pass is max(round(q) for q<p, round(q)+1 for q>p, 0);
/// the rounds are filled in a topological order (Kahn's algorithm) and the instances sorted by
/// (round, index). Err(p): p is the first instance on or behind a cycle.
fn stable_topological_order(needs: &[Vec<usize>]) -> std::result::Result<Vec<usize>, usize> {
    let n = needs.len();
    let mut waiting: Vec<usize> = needs.iter().map(Vec::len).collect();
    let mut needed_by: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (p, list) in needs.iter().enumerate() {
        for &q in list {
            needed_by[q].push(p);
        }
    }
    let mut queue: VecDeque<usize> = (0..n).filter(|&p| waiting[p] == 0).collect();
    let mut round = vec![0usize; n];
    let mut done = vec![false; n];
    let mut placed = 0;
    while let Some(p) = queue.pop_front() {
        round[p] = needs[p]
            .iter()
            .map(|&q| round[q] + usize::from(q > p))
            .max()
            .unwrap_or(0);
        done[p] = true;
        placed += 1;
        for &d in &needed_by[p] {
            waiting[d] -= 1;
            if waiting[d] == 0 {
                queue.push_back(d);
            }
        }
    }
    if placed < n {
        return Err(done.iter().position(|d| !d).unwrap_or(0));
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&p| (round[p], p));
    Ok(order)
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
        // Instances in spec order ("pending"), their needs resolved to pending indices.
        let mut ids: Vec<(String, usize, Option<String>)> = Vec::new();
        for (si, s) in spec.steps.iter().enumerate() {
            for (sp, id) in &by_step[s.id.as_str()] {
                ids.push((id.clone(), si, sp.clone()));
            }
        }
        let pending_of: HashMap<&str, usize> = ids
            .iter()
            .enumerate()
            .map(|(i, (id, _, _))| (id.as_str(), i))
            .collect();
        let mut needs_of: Vec<Vec<usize>> = Vec::with_capacity(ids.len());
        for (_, si, sp) in &ids {
            let s = &spec.steps[*si];
            let mut needs = Vec::with_capacity(s.needs.len());
            for n in &s.needs {
                let target = need_step(n);
                let Some(cands) = by_step.get(target) else {
                    return Err(Error::input(format!(
                        "{}: needs unknown step '{n}'",
                        spec.locate(&s.id)
                    )));
                };
                let mut need = |id: &str| needs.push(pending_of[id]);
                if n.contains('/') {
                    if !cands.iter().any(|(_, cid)| cid == n) {
                        return Err(Error::input(format!(
                            "{}: needs '{n}', but '{target}' has no such instance (species: {})",
                            spec.locate(&s.id),
                            species.join(", ")
                        )));
                    }
                    need(n);
                } else {
                    let fanned = fans_out.get(target).copied().unwrap_or(false);
                    match (fanned, sp) {
                        // per-species needs per-species: same species
                        (true, Some(sp)) => need(&format!("{target}/{sp}")),
                        // a gathering step needs every species' instance
                        (true, None) => cands.iter().for_each(|(_, c)| need(c)),
                        (false, _) => need(target),
                    }
                }
            }
            needs_of.push(needs);
        }
        let order = stable_topological_order(&needs_of).map_err(|pi| {
            // Only reachable through instance-level self-reference (`a` needs `a/x`).
            Error::input(format!(
                "{}: dependency cycle through instance '{}'",
                spec.locate(&spec.steps[ids[pi].1].id),
                ids[pi].0
            ))
        })?;
        let mut new_index = vec![0usize; ids.len()];
        for (new, &old) in order.iter().enumerate() {
            new_index[old] = new;
        }
        let mut slots: Vec<Option<(String, usize, Option<String>)>> =
            ids.into_iter().map(Some).collect();
        let mut instances: Vec<Instance> = Vec::with_capacity(order.len());
        for &old in &order {
            let Some((id, step, species)) = slots[old].take() else {
                continue;
            };
            instances.push(Instance {
                id,
                step,
                species,
                needs: needs_of[old].iter().map(|&q| new_index[q]).collect(),
            });
        }
        let placed: BTreeMap<String, usize> = instances
            .iter()
            .enumerate()
            .map(|(i, inst)| (inst.id.clone(), i))
            .collect();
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

#[cfg(test)]
mod tests {
    use super::stable_topological_order;

    /// The definition the linear version replaces: passes in index order, each placing every
    /// instance whose needs are placed, until a pass places nothing.
    fn passes(needs: &[Vec<usize>]) -> Result<Vec<usize>, usize> {
        let mut done = vec![false; needs.len()];
        let mut order = Vec::new();
        loop {
            let mut progressed = false;
            for p in 0..needs.len() {
                if !done[p] && needs[p].iter().all(|&q| done[q]) {
                    done[p] = true;
                    order.push(p);
                    progressed = true;
                }
            }
            if !progressed {
                break;
            }
        }
        match done.iter().position(|d| !d) {
            Some(p) => Err(p),
            None => Ok(order),
        }
    }

    #[test]
    fn linear_order_equals_the_repeated_passes() {
        // a small deterministic generator (xorshift), so the test needs no crate
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move |m: usize| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % m as u64) as usize
        };
        for case in 0..400 {
            let n = 1 + next(30);
            // a random DAG over a random permutation, so needs point both ways in index order
            let mut rank: Vec<usize> = (0..n).collect();
            for i in (1..n).rev() {
                rank.swap(i, next(i + 1));
            }
            let mut needs = vec![Vec::new(); n];
            for p in 0..n {
                for q in 0..n {
                    if rank[q] < rank[p] && next(4) == 0 {
                        needs[p].push(q);
                    }
                }
            }
            if case % 5 == 0 && n > 2 {
                // and some with a cycle
                let (a, b) = (next(n), next(n));
                needs[a].push(b);
                needs[b].push(a);
            }
            assert_eq!(
                stable_topological_order(&needs),
                passes(&needs),
                "{needs:?}"
            );
        }
    }
}
