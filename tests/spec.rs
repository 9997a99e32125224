//! workflow.yaml errors: each names file:line:column and none panics.

use buckle::workflow::{Registry, Spec, StepContext, StepKind, StepOutput};
use serde::{Deserialize, Serialize};

struct Fit;
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FitParams {
    #[serde(default = "default_bootstrap")]
    bootstrap: u32,
    #[serde(default)]
    tolerance: Option<f64>,
}
fn default_bootstrap() -> u32 {
    200
}
impl StepKind for Fit {
    type Params = FitParams;
    type Output = ();
    const NAME: &'static str = "fit";
    const VERSION: u32 = 1;
    fn run(_: &FitParams, _: &StepContext) -> buckle::Result<StepOutput<()>> {
        Ok(StepOutput::new(()))
    }
}

fn registry() -> Registry {
    let mut r = Registry::default();
    r.register::<Fit>();
    r
}

fn error_of(yaml: &str) -> String {
    match Spec::parse("workflow.yaml", yaml, &registry()) {
        Ok(_) => panic!("accepted:\n{yaml}"),
        Err(e) => {
            assert_eq!(e.exit_code(), 2, "{e}");
            assert!(!e.message.contains('\n'), "one line: {e}");
            e.message
        }
    }
}

#[test]
fn params_get_defaults_and_canonical_form() {
    let s = Spec::parse(
        "w",
        "seed: 1\nsteps:\n  - {id: a, kind: fit}\n",
        &registry(),
    )
    .expect("parse");
    assert_eq!(
        s.steps[0].params,
        serde_json::json!({"bootstrap": 200, "tolerance": null})
    );
}

/// (yaml, expected `file:line:col` prefix or fragment, expected message fragment)
const CASES: &[(&str, &str, &str)] = &[
    (
        "seed: 1\nsteps:\n  - id: a\n    kind: fit\n    colour: red\n",
        "workflow.yaml:5:5",
        "unknown field `colour`",
    ),
    (
        "seed: 1\nsteps:\n  - id: a\n    kind: fitt\n",
        "workflow.yaml:3:5",
        "unknown step kind 'fitt'",
    ),
    (
        "seed: 1\nsteps:\n  - id: a\n    kind: fit\n    params:\n      bootstrap: many\n",
        "workflow.yaml:6:18",
        "invalid type",
    ),
    (
        "seed: 1\nsteps:\n  - id: a\n    kind: fit\n    params: {bootsrap: 3}\n",
        "workflow.yaml:5:",
        "unknown field `bootsrap`",
    ),
    (
        "seed: 1\nsteps:\n  - id: a\n    kind: fit\n    needs: [b]\n",
        "workflow.yaml:5:",
        "no step has id 'b'",
    ),
    (
        "seed: 1\nsteps:\n  - {id: a, kind: fit}\n  - {id: a, kind: fit}\n",
        "workflow.yaml:4:",
        "duplicate step id 'a'",
    ),
    (
        "seed: 1\nsteps:\n  - {id: a, kind: fit, needs: [c]}\n  - {id: b, kind: fit, needs: [a]}\n  - {id: c, kind: fit, needs: [b]}\n",
        "workflow.yaml:3:",
        "dependency cycle: a needs c needs b needs a",
    ),
    (
        "seed: 1\nsteps:\n  - {id: a, kind: fit, needs: [a]}\n",
        "workflow.yaml:3:",
        "dependency cycle: a needs a",
    ),
    ("seed: one\nsteps: []\n", "workflow.yaml:1:", "invalid type"),
    ("steps: []\n", "workflow.yaml", "missing field `seed`"),
    (
        "seed: 1\nsteps:\n  - {id: a, kind: fit, per: genus}\n",
        "workflow.yaml:3:",
        "unknown variant `genus`",
    ),
    (
        "seed: 1\nsteps:\n  - {id: a, kind: fit\n",
        "workflow.yaml:",
        "",
    ),
    (
        "seed: 1\nsteps: {a: 1}\n",
        "workflow.yaml:2:",
        "invalid type",
    ),
    (
        "seed: 1\nsteps:\n  - id: [x]\n    kind: fit\n",
        "workflow.yaml:3:",
        "invalid type",
    ),
    ("", "workflow.yaml", ""),
    ("- just\n- a list\n", "workflow.yaml", "invalid type"),
    (
        "seed: 1\nsteps:\n  - {id: a, kind: fit, needs: a}\n",
        "workflow.yaml:3:",
        "invalid type",
    ),
    (
        "seed: 1\nseed: 2\nsteps: []\n",
        "workflow.yaml",
        "duplicate",
    ),
    (
        "seed: 1\nsteps:\n  - {id: a, kind: fit, resources: {gpus: 1}}\n",
        "workflow.yaml:3:",
        "unknown field `gpus`",
    ),
    (
        "seed: 1\nsteps:\n  - {id: a, kind: fit, params: [1, 2]}\n",
        "workflow.yaml:3:",
        "invalid type",
    ),
    (
        "seed: 18446744073709551616\nsteps: []\n",
        "workflow.yaml",
        "",
    ),
    (
        "seed: 1\nsteps:\n  - {id: a, kind: fit, params: {tolerance: .nan}}\n",
        "workflow.yaml:3:",
        "non-finite number",
    ),
    (
        "seed: 1\nsteps:\n  - id: a\n    kind: fit\n    params:\n      tolerance: -.inf\n",
        "workflow.yaml:",
        "non-finite number",
    ),
];

#[test]
fn malformed_workflows_are_refused_with_location() {
    for (yaml, at, what) in CASES {
        let msg = error_of(yaml);
        assert!(
            msg.starts_with(at) || msg.contains(at),
            "expected '{at}' in: {msg}\n--\n{yaml}"
        );
        assert!(
            msg.contains(what),
            "expected '{what}' in: {msg}\n--\n{yaml}"
        );
    }
}
