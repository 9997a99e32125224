//! The tally both bit-for-bit sweeps (`sincos_bits`, `atan2_bits`) keep: a line per family of
//! arguments, and the total, which must have no mismatch.

pub struct Totals {
    /// What is counted ("arguments", "pairs").
    unit: &'static str,
    /// Width of the family-name column.
    width: usize,
    values: u64,
    mismatches: u64,
}

impl Totals {
    pub fn new(unit: &'static str, width: usize) -> Totals {
        Totals {
            unit,
            width,
            values: 0,
            mismatches: 0,
        }
    }

    /// Print one family's counts and add them to the total.
    pub fn report(&mut self, name: &str, values: u64, mismatches: u64) {
        let (unit, width) = (self.unit, self.width);
        println!("{name:<width$} {values:>11} {unit}, {mismatches} mismatches");
        self.values += values;
        self.mismatches += mismatches;
    }

    /// Print the total, saying whether the vector code was what was compared, and fail on
    /// any mismatch.
    pub fn finish(self, vectorised: bool) {
        println!(
            "TOTAL {} {} (vector path: {vectorised}), {} mismatches",
            self.values, self.unit, self.mismatches
        );
        assert_eq!(self.mismatches, 0);
    }
}
