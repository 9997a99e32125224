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
/// paper's isotropic fits land between the two (figure 4b's relation moves off the diagonal,
/// but only to ≈ 1.7), and the refits with tangential friction ε·η⊥ (`kirchhoff_anisotropic`,
/// `profile_fit::anisotropy`) estimate the ratio as 2 ± 0.3 — both as η⊥·v0/f and from the
/// shapes alone (1/ε̂) — with η⊥ recovered better than by the isotropic fit.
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
        &[
            "run",
            "profile_fits/oscillatoria_lutea",
            "--set",
            "kirchhoff_anisotropic.friction_ratios=[0.35, 0.5, 0.71, 1.41]",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let r = results(p.path());
    let pf = &r["species"]["oscillatoria_lutea"]["profile_fits"];
    assert!(pf["n"].as_f64().unwrap_or(0.0) >= 10.0, "{pf}");
    let num = |v: &serde_json::Value| v.as_f64().unwrap_or(f64::NAN);
    let iso = num(&pf["friction_anisotropy_median"]);
    assert!(
        iso > 1.2 && iso < 1.85,
        "isotropic estimate {iso}: the known bias moved"
    );
    let a = &pf["anisotropic_fit"];
    assert!(num(&a["n"]) >= 0.9 * num(&pf["n"]), "{a}");
    let ratio = num(&a["friction_anisotropy_median"]);
    assert!((ratio - 2.0).abs() <= 0.3, "η⊥·v0/f {ratio}");
    let shape = num(&a["shape_anisotropy_median"]);
    assert!((shape - 2.0).abs() <= 0.3, "1/ε̂ {shape}");
    let (eta_iso, eta) = (
        num(&pf["recovery"]["eta_median_abs_rel_error"]),
        num(&a["eta_median_abs_rel_error"]),
    );
    assert!(
        eta < 0.10 && eta < eta_iso,
        "η⊥ error {eta} (isotropic {eta_iso})"
    );
    assert!(num(&a["f_median_abs_rel_error"]) < 0.10, "{a}");
    // the report's numbers table shows the refits' ratio as a claim row whose verdict says
    // the paper's f/v ≈ η does not hold here
    let html = std::fs::read_to_string(p.path().join("reports/index.html"))
        .expect("report")
        .replace("&#x2f;", "/");
    let row = "Claim f/v ≈ η, refitted with η∥ ≠ η⊥: median η⊥/(f/v0), O. lutea";
    let at = html
        .find(row)
        .unwrap_or_else(|| panic!("no row '{row}' in the report"));
    let rest = &html[at..];
    let row_html = &rest[..rest.find("</tr>").unwrap_or(rest.len())];
    assert!(
        row_html.contains(&format!("{ratio:.3}")) && row_html.contains("check fails"),
        "{row_html}"
    );
}

/// The control: on the committed stand-in (η⊥ = η∥) the refits find no anisotropy.
#[test]
fn isotropic_friction_is_not_mistaken_for_anisotropy() {
    let p = project();
    let o = run(
        &buckle_bin(),
        p.path(),
        &[
            "run",
            "profile_fits/kamptonema_animale",
            "--set",
            "kirchhoff_anisotropic.friction_ratios=[0.5, 0.71, 1.41]",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let r = results(p.path());
    let pf = &r["species"]["kamptonema_animale"]["profile_fits"];
    let a = &pf["anisotropic_fit"];
    let n = |v: &serde_json::Value| v.as_f64().unwrap_or(0.0);
    assert!(
        n(&a["n"]) >= 0.9 * n(&pf["n"]) && n(&pf["n"]) >= 10.0,
        "{pf}"
    );
    let ratio = a["friction_anisotropy_median"].as_f64().unwrap_or(f64::NAN);
    assert!((ratio - 1.0).abs() < 0.15, "{a}");
    let shape = a["shape_anisotropy_median"].as_f64().unwrap_or(f64::NAN);
    assert!((shape - 1.0).abs() < 0.2, "{a}");
}

/// A species with real images (`data/<id>/frames/`, the README's layout) is read from them: two
/// of the stand-in's events rendered with the library's renderer are written as PNG stacks with
/// their index; the midline step takes them ("data frames") instead of rendering, and a stack
/// whose checksum does not match the index is refused.
#[test]
fn a_species_with_frames_is_read_from_them() {
    use buckle::figures::raster::{Band, Camera, RasterFrame, catmull_rom, render_frame};
    use buckle::synth::events::TrackedEvents;
    use rand::SeedableRng;
    let p = project();
    let sp = p.path().join("data/kamptonema_animale");
    let tracked: TrackedEvents =
        serde_json::from_slice(&std::fs::read(sp.join("events_truth.json")).expect("events truth"))
            .expect("json");
    let im = &tracked.imaging;
    let camera = Camera {
        pixel_size_um: im.pixel_size_um,
        psf_sigma_um: im.psf_sigma_um,
        background_electrons: im.background_electrons,
        electrons_per_level: im.electrons_per_level,
        background_gradient: im.background_gradient,
        gradient_angle_rad: 0.3,
    };
    std::fs::create_dir_all(sp.join("frames")).expect("mkdir");
    let mut index = String::from("event,frame,time_s,pixel_size_um,stack,stack_sha256\n");
    let mut n_frames = 0;
    for e in tracked.events.iter().take(2) {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let frames: Vec<Vec<u8>> = e
            .frames
            .iter()
            .map(|f| {
                let line = catmull_rom(&f.midline_um, 4);
                // Real stacks start at the image corner: the index carries no origin.
                let line: Vec<[f64; 2]> = line
                    .iter()
                    .map(|q| [q[0] - e.roi.x0_um, q[1] - e.roi.y0_um])
                    .collect();
                let frame = RasterFrame {
                    origin_um: [0.0, 0.0],
                    width_px: e.roi.width_px,
                    height_px: e.roi.height_px,
                    bands: vec![Band {
                        polyline_um: &line,
                        width_um: im.filament_width_um,
                        contrast: im.filament_contrast,
                    }],
                };
                render_frame(&frame, &camera, &mut rng).expect("render")
            })
            .collect();
        let png = buckle::dataset::frames::encode_stack(e.roi.width_px, e.roi.height_px, &frames)
            .expect("png");
        let name = format!("{}.png", e.event);
        std::fs::write(sp.join("frames").join(&name), &png).expect("write stack");
        let sha = buckle::dataset::hash::sha256_hex(&png);
        for f in &e.frames {
            index.push_str(&format!(
                "{},{},{},{},{name},sha256:{sha}\n",
                e.event, f.frame, f.time_s, im.pixel_size_um
            ));
            n_frames += 1;
        }
    }
    std::fs::write(sp.join("frames/index.csv"), &index).expect("index");
    let o = run(
        &buckle_bin(),
        p.path(),
        &["run", "midlines/kamptonema_animale"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let r = results(p.path());
    let m = &r["species"]["kamptonema_animale"]["midlines"];
    assert_eq!(m["source"], "data frames", "{m}");
    assert_eq!(m["n_frames"].as_f64(), Some(n_frames as f64), "{m}");
    // A stack that does not match its checksum is refused when read, naming the file (the
    // cache key follows the index, whose checksums name the stacks: `--force` reads again).
    let first = tracked.events[0].event.clone();
    std::fs::write(sp.join("frames").join(format!("{first}.png")), b"not a png").expect("corrupt");
    let o = run(
        &buckle_bin(),
        p.path(),
        &["run", "midlines/kamptonema_animale", "--force", "midlines"],
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("checksum mismatch"), "{}", stderr(&o));
}

/// The friction ratios are checked up front (exit 2, naming the parameter): 1 is the
/// isotropic library itself, and ratios lie in [0.1, 10].
#[test]
fn friction_ratios_are_checked() {
    let p = project();
    for (value, says) in [
        ("[1.0]", "kirchhoff_sweep's own"),
        ("[0.5, 40]", "friction_ratios[1]"),
        ("[0.5, 0.5]", "repeated"),
    ] {
        let set = format!("kirchhoff_anisotropic.friction_ratios={value}");
        let o = run(
            &buckle_bin(),
            p.path(),
            &["run", "profile_fits/kamptonema_animale", "--set", &set],
        );
        assert_eq!(o.status.code(), Some(2), "{value}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{value}: {}", stderr(&o));
    }
}
