//! Per-step random seeds, derived like `targets` does per target: from the workflow seed and
//! the step instance's id, so a step's stream does not depend on scheduling or thread count.

/// A 32-byte ChaCha seed = BLAKE3("buckle-seed-v1", workflow seed, instance id).
pub fn step_seed(workflow_seed: u64, instance: &str) -> [u8; 32] {
    let mut h = blake3::Hasher::new();
    h.update(b"buckle-seed-v1\0");
    h.update(&workflow_seed.to_le_bytes());
    h.update(instance.as_bytes());
    *h.finalize().as_bytes()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_differ_by_instance_and_workflow_seed() {
        assert_ne!(step_seed(1, "a"), step_seed(1, "b"));
        assert_ne!(step_seed(1, "a"), step_seed(2, "a"));
        assert_eq!(step_seed(7, "logistic/x"), step_seed(7, "logistic/x"));
    }
}
