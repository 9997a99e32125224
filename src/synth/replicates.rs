//! Generator replicates of the bending comparison: how the two-sample p-value of figure 2b
//! scatters when the stand-in's bending scene is drawn again with other seeds, so the report
//! can say where the paper's p = 6.87·10⁻³ falls in that distribution instead of choosing a
//! seed that matches it. Each replicate is the full chain — ramps from the bending scene,
//! B per filament (`analysis::bending`), Mann–Whitney U (`analysis::comparison`) — at the
//! spec's true pipette constant.

use rayon::prelude::*;

use super::bending::{BendingSample, at_4_decimals, bending_samples};
use super::spec::SyntheticSpec;
use crate::analysis::bending::analyze_bending;
use crate::analysis::comparison::compare_bending_moduli;
use crate::dataset::schema::{BendingRow, Direction};

/// The rows a reader of the generator's bending.csv gets, built without writing and parsing
/// the text (`bending::at_4_decimals`; equal to it, `tests`).
fn rows(samples: &[BendingSample]) -> Vec<BendingRow> {
    samples
        .iter()
        .map(|r| BendingRow {
            filament: format!("b{:02}", r.filament),
            measurement: format!("m{}", r.measurement),
            direction: if r.push {
                Direction::Push
            } else {
                Direction::Retract
            },
            speed_um_s: r.speed_um_s,
            span_um: r.span_um,
            deflection_um: at_4_decimals(r.deflection_um),
            pipette_deflection_um: at_4_decimals(r.pipette_deflection_um),
        })
        .collect()
}

/// p-values of the first two species' comparison over `n` replicates (seeds `seed + 1 …
/// seed + n`), in replicate order; replicates run in parallel, results do not depend on the
/// thread count.
pub fn bending_p_values(spec: &SyntheticSpec, n: usize) -> Result<Vec<f64>, String> {
    if spec.species.len() < 2 {
        return Err("the comparison needs two species".into());
    }
    let k = spec.pipette.spring_constant_nN_per_um;
    (1..=n as u64)
        .into_par_iter()
        .map(|r| {
            let seed = spec.seed.wrapping_add(r);
            let fit = |s: &super::spec::SpeciesSpec| {
                let (samples, _) = bending_samples(seed, k, &spec.scenes.bending, s);
                analyze_bending(&rows(&samples), k).map_err(|e| e.to_string())
            };
            let (a, b) = (&spec.species[0], &spec.species[1]);
            let (fa, fb) = (fit(a)?, fit(b)?);
            let pair = [(a.id.as_str(), &fa), (b.id.as_str(), &fb)];
            let c =
                compare_bending_moduli(&a.id, &fa, &b.id, &fb, &pair).map_err(|e| e.to_string())?;
            Ok(c.p_value)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::spec::read_spec;

    /// Replicate 0 would be the committed data; the replicates are other draws of the same
    /// law: all p in (0, 1], not all equal, and the same at one thread as at two.
    #[test]
    fn replicates_scatter_and_are_deterministic() {
        let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/synthetic.yaml");
        let spec = read_spec(&path).unwrap();
        let p = bending_p_values(&spec, 12).unwrap();
        assert!(p.iter().all(|v| *v > 0.0 && *v <= 1.0));
        assert!(p.iter().any(|v| *v != p[0]));
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| bending_p_values(&spec, 12).unwrap());
        assert_eq!(p, one);
    }

    /// The rows built without text are those a reader of the written bending.csv gets, bit
    /// for bit, for both species over several replicate seeds.
    #[test]
    fn rows_equal_the_written_and_parsed_csv() {
        let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/synthetic.yaml");
        let spec = read_spec(&path).unwrap();
        let k = spec.pipette.spring_constant_nN_per_um;
        let parse = |csv: &str| -> Vec<BendingRow> {
            csv.lines()
                .skip(1)
                .map(|line| {
                    let f: Vec<&str> = line.split(',').collect();
                    let num = |i: usize| f[i].parse::<f64>().unwrap();
                    BendingRow {
                        filament: f[0].to_string(),
                        measurement: f[1].to_string(),
                        direction: if f[2] == "push" {
                            Direction::Push
                        } else {
                            Direction::Retract
                        },
                        speed_um_s: num(3),
                        span_um: num(4),
                        deflection_um: num(5),
                        pipette_deflection_um: num(6),
                    }
                })
                .collect()
        };
        let bits = |r: &BendingRow| {
            (
                r.filament.clone(),
                r.measurement.clone(),
                r.direction == Direction::Push,
                [
                    r.speed_um_s,
                    r.span_um,
                    r.deflection_um,
                    r.pipette_deflection_um,
                ]
                .map(f64::to_bits),
            )
        };
        let mut compared = 0;
        for seed in [1, 2, 3, 17, 200] {
            for s in &spec.species {
                let (csv, _) = super::super::bending::bending_csv(seed, k, &spec.scenes.bending, s);
                let (samples, _) = bending_samples(seed, k, &spec.scenes.bending, s);
                let (a, b) = (rows(&samples), parse(&csv));
                assert_eq!(a.len(), b.len());
                for (x, y) in a.iter().zip(&b) {
                    assert_eq!(bits(x), bits(y));
                }
                compared += a.len();
            }
        }
        assert!(compared > 1000, "{compared} rows");
    }
}
