//! Observation weights `1/N_i` for repeated collisions of one filament.
//!
//! Kurjahn et al., Methods "Logistic regression", Eq. (log-likelihood): each observation
//! `y_ij` of individual `i` enters with weight `1/N_i`, `N_i` the number of observations of
//! `i`, so that every filament counts once and the estimate represents the population rather
//! than the frequently caught filaments.

use foldhash::{HashMap, HashMapExt};

use super::schema::BucklingRow;

/// Sets `weight = 1/N_i` on every row, `N_i` = rows with the same `filament`.
pub fn assign_observation_weights(rows: &mut [BucklingRow]) {
    let mut counts: HashMap<&str, usize> = HashMap::with_capacity(rows.len());
    for row in rows.iter() {
        *counts.entry(row.filament.as_str()).or_default() += 1;
    }
    // Counted first into owned values so the borrow of `rows` ends before the writes.
    let weights: Vec<f64> = rows
        .iter()
        .map(|r| 1.0 / counts[r.filament.as_str()] as f64)
        .collect();
    for (row, weight) in rows.iter_mut().zip(weights) {
        row.weight = weight;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(event: &str, filament: &str) -> BucklingRow {
        BucklingRow {
            event: event.into(),
            filament: filament.into(),
            length_um: 100.0,
            velocity_um_s: 2.0,
            buckled: false,
            obstacle: "v".into(),
            weight: 0.0,
        }
    }

    /// Independent check: the weights of one filament sum to 1, so all weights sum to the
    /// number of distinct filaments.
    #[test]
    fn weights_sum_to_one_per_filament() {
        let mut rows = vec![
            row("e1", "a"),
            row("e2", "b"),
            row("e3", "a"),
            row("e4", "a"),
        ];
        assign_observation_weights(&mut rows);
        assert_eq!(rows[0].weight, 1.0 / 3.0);
        assert_eq!(rows[1].weight, 1.0);
        let total: f64 = rows.iter().map(|r| r.weight).sum();
        assert!((total - 2.0).abs() < 1e-12);
    }
}
