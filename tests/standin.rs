//! Issue "a stand-in dataset that does not assume the answers", acceptance, end to end through
//! the binary: bead-chain events rendered to frames, midlines extracted, profiles fitted.

mod common;

use common::{buckle_bin, paper_project as project, run, stderr};

fn results(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("reports/results.json")).expect("results"))
        .expect("json")
}

/// On the committed stand-in (bead-chain events rendered to micrographs): the extracted
/// midlines lie within 0.5 px RMS of the generator's, and per species the median
/// |f_fit/f_true − 1| and |η_fit/η_true − 1| are below 10 %; with isotropic friction (the
/// spec's anisotropy 1) the estimated transverse/tangential ratio is 1 within 0.15.
#[test]
fn committed_events_are_recovered_from_their_frames() {
    let p = project();
    let o = run(&buckle_bin(), p.path(), &["run", "profile_fits"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r = results(p.path());
    for (sp, s) in r["species"].as_object().expect("species") {
        let m = &s["midlines"];
        assert_eq!(m["source"], "rendered frames", "{sp}");
        let rms = m["rms_error_px"].as_f64().unwrap_or(f64::NAN);
        assert!(rms < 0.5, "{sp}: midline RMS {rms} px");
        let pf = &s["profile_fits"];
        assert!(pf["n"].as_f64().unwrap_or(0.0) >= 10.0, "{sp}: {pf}");
        for k in ["f_median_abs_rel_error", "eta_median_abs_rel_error"] {
            let e = pf["recovery"][k].as_f64().unwrap_or(f64::NAN);
            assert!(e < 0.10, "{sp}: {k} = {e}");
        }
        let a = pf["friction_anisotropy_median"]
            .as_f64()
            .unwrap_or(f64::NAN);
        assert!((a - 1.0).abs() < 0.15, "{sp}: anisotropy {a}");
        // The fits said what they trimmed: every event has frames before contact.
        assert!(
            pf["trimmed"]["frames_before_rest"].as_f64().unwrap_or(0.0)
                >= pf["n"].as_f64().unwrap_or(0.0)
        );
    }
}

/// Findings are outputs: generated with transverse friction twice the tangential one, the
/// profile fits' η (transverse) is twice the free-gliding f/v0 (figure 4b's relation moves off
/// the diagonal), and the estimated ratio is 2 ± 0.3.
#[test]
fn friction_anisotropy_two_is_detected() {
    let p = project();
    let spec_path = p.path().join("data/synthetic.yaml");
    let spec = std::fs::read_to_string(&spec_path).expect("spec");
    assert!(spec.contains("friction_anisotropy: 1.0"));
    let spec = spec
        .replace("friction_anisotropy: 1.0", "friction_anisotropy: 2.0")
        .replace("tracked_fraction: 0.12", "tracked_fraction: 0.25");
    std::fs::write(&spec_path, spec).expect("write spec");
    let o = run(&buckle_bin(), p.path(), &["synthesize"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(
        &buckle_bin(),
        p.path(),
        &["run", "profile_fits/oscillatoria_lutea"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let r = results(p.path());
    let pf = &r["species"]["oscillatoria_lutea"]["profile_fits"];
    assert!(pf["n"].as_f64().unwrap_or(0.0) >= 10.0, "{pf}");
    let a = pf["friction_anisotropy_median"]
        .as_f64()
        .unwrap_or(f64::NAN);
    assert!((a - 2.0).abs() <= 0.3, "anisotropy {a}");
    // The friction estimates themselves: the fits' η recovers the transverse truth.
    let e = pf["recovery"]["eta_median_abs_rel_error"]
        .as_f64()
        .unwrap_or(f64::NAN);
    assert!(e < 0.15, "η error {e}");
}
