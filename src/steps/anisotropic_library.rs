//! Step `kirchhoff_anisotropic`: the profile library again at each tangential/transverse
//! friction ratio ε = η∥/η⊥ of `friction_ratios` (`theory::kirchhoff::anisotropic`), with the Γ
//! and run options of the `kirchhoff_sweep` it needs — for the profile fits' friction-ratio
//! refits (`profile_fit::anisotropy`). A step of its own so the libraries are computed once
//! for all species and cached like any intermediate.
//!
//! `friction_ratios` is empty by default (the paper's analysis is isotropic): then the step
//! computes nothing and the fits refit nothing. Ask for the refits with
//! `--set 'kirchhoff_anisotropic.friction_ratios=[0.35, 0.5, 0.71, 1.41]'`. Each library is
//! stored as the sweep's is (`kirchhoff::profile_table`), as table `profiles_<k>` for the k-th
//! ratio; a ratio whose library cannot be built (a run that does not reach 90°) is left out
//! and named in the record and a note.

use serde::{Deserialize, Serialize};

use super::kirchhoff::{self, LibraryRecord};
use crate::error::{Error, Result};
use crate::theory::sweep::{ProfileLibrary, anisotropic_profile_library};
use crate::workflow::kind::bounded;
use crate::workflow::{StepContext, StepKind, StepOutput};

pub struct KirchhoffAnisotropic;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnisotropicParams {
    /// ε = η∥/η⊥ of each library, 1 excluded (that is `kirchhoff_sweep`'s own).
    #[serde(default)]
    pub friction_ratios: Vec<f64>,
}

/// One library of the set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RatioLibrary {
    /// ε = η∥/η⊥.
    pub tangential_over_transverse: f64,
    /// Its table, `profiles_<k>`.
    pub table: String,
    pub library: LibraryRecord,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnisotropicRecord {
    pub libraries: Vec<RatioLibrary>,
    /// Ratios left out, with the reason.
    pub failed: Vec<(f64, String)>,
}

/// The libraries of the step's input `kirchhoff_anisotropic` by ε, and the ratios it left out
/// (with the reason); none if the step does not need one (a workflow without it refits
/// nothing).
pub type RatioLibraries = (Vec<(f64, ProfileLibrary)>, Vec<(f64, String)>);

pub fn libraries(ctx: &StepContext) -> Result<RatioLibraries> {
    let id = KirchhoffAnisotropic::NAME;
    if ctx.find(id).is_none() {
        return Ok((Vec::new(), Vec::new()));
    }
    let record = ctx.input::<KirchhoffAnisotropic>(id)?;
    let a = ctx.input_artifact(id)?;
    let libraries = record
        .libraries
        .into_iter()
        .map(|r| {
            let table = a
                .table(&r.table)
                .map_err(|why| Error::failed(format!("input {id}: {why}")))?;
            let lib = kirchhoff::decode_library(id, r.library, &r.table, table)?;
            Ok((r.tangential_over_transverse, lib))
        })
        .collect::<Result<_>>()?;
    Ok((libraries, record.failed))
}

impl StepKind for KirchhoffAnisotropic {
    type Params = AnisotropicParams;
    type Output = AnisotropicRecord;
    const NAME: &'static str = "kirchhoff_anisotropic";
    const VERSION: u32 = 1;

    /// At most 8 ratios, each in [0.1, 10], none equal to 1, no repeats.
    fn check(p: &Self::Params) -> std::result::Result<(), String> {
        bounded("friction_ratios (count)", p.friction_ratios.len(), 0..=8)?;
        for (k, &e) in p.friction_ratios.iter().enumerate() {
            bounded(&format!("friction_ratios[{k}]"), e, 0.1..=10.0)?;
            if e == 1.0 {
                return Err(format!(
                    "friction_ratios[{k}] = 1 is kirchhoff_sweep's own (isotropic) library"
                ));
            }
            if p.friction_ratios[..k].contains(&e) {
                return Err(format!("friction_ratios[{k}] = {e} is repeated"));
            }
        }
        Ok(())
    }

    fn run(p: &AnisotropicParams, ctx: &StepContext) -> Result<StepOutput<AnisotropicRecord>> {
        let mut record = AnisotropicRecord {
            libraries: Vec::new(),
            failed: Vec::new(),
        };
        if p.friction_ratios.is_empty() {
            return Ok(StepOutput::new(record));
        }
        let iso = kirchhoff::library(ctx)?;
        let gammas: Vec<f64> = iso.entries.iter().map(|e| e.gamma).collect();
        let mut ratios = p.friction_ratios.clone();
        ratios.sort_by(f64::total_cmp);
        let mut tables = Vec::new();
        for e in ratios {
            match anisotropic_profile_library(&gammas, e, &iso.options) {
                Ok(lib) => {
                    let name = format!("profiles_{}", record.libraries.len());
                    tables.push((name.clone(), kirchhoff::profile_table(&lib)?));
                    record.libraries.push(RatioLibrary {
                        tangential_over_transverse: e,
                        table: name,
                        library: LibraryRecord::of(&lib),
                    });
                }
                Err(why) => record.failed.push((e, why.to_string())),
            }
        }
        let notes: Vec<String> = record
            .failed
            .iter()
            .map(|(e, why)| format!("kirchhoff_anisotropic: no library at ε = {e}: {why}"))
            .collect();
        let mut out = StepOutput::new(record);
        for (name, table) in tables {
            out = out.table(&name, table);
        }
        for n in notes {
            out = out.note(n);
        }
        Ok(out)
    }
}
