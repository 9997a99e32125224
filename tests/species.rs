//! New species as first-class citizens (issue 19): `buckle species add` scaffolds a species,
//! filling its CSVs is the only other edit, `buckle species check` says what each figure
//! needs, `buckle run species-<id>` runs only that species' closure, and the report gives the
//! species a section `id="species-<id>"` with its own panels.

mod common;

use std::fmt::Write as _;
use std::path::Path;

use common::{buckle_bin, paper_project as project, run, stderr, stdout};

const NEW: &str = "phormidium_x";

/// Every data row of `from` (header dropped) appended to `to`.
fn append_rows(from: &Path, to: &Path) {
    let text = std::fs::read_to_string(from).expect("source csv");
    let rows: String = text.lines().skip(1).map(|l| format!("{l}\n")).collect();
    let mut have = std::fs::read_to_string(to).expect("scaffolded csv");
    have.push_str(&rows);
    std::fs::write(to, have).expect("write csv");
}

/// contours.csv of a lab that traced its events: here the midlines buckle extracted for
/// K. animale (the events of the buckling.csv rows copied with them), as `buckle show` prints.
fn contours_csv(dir: &Path) -> String {
    let o = run(
        &buckle_bin(),
        dir,
        &["show", "midlines/kamptonema_animale", "--format", "json"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("show json");
    let mut csv = String::from("event,frame,time_s,point,x_um,y_um\n");
    for event in doc["record"]["events"].as_array().expect("events") {
        let id = event["event"].as_str().expect("event id");
        for frame in event["frames"].as_array().expect("frames") {
            let t = frame["time_s"].as_f64().expect("time");
            let k = frame["frame"].as_u64().expect("frame");
            for (i, p) in frame["points_um"]
                .as_array()
                .expect("points")
                .iter()
                .enumerate()
            {
                let (x, y) = (p[0].as_f64().expect("x"), p[1].as_f64().expect("y"));
                writeln!(csv, "{id},{k},{t},{i},{x},{y}").expect("fmt");
            }
        }
    }
    csv
}

/// The `<figure id="…">` element of panel `id` and its SVG.
fn figure<'a>(html: &'a str, id: &str) -> &'a str {
    let at = html
        .find(&format!("<figure id=\"{id}\""))
        .unwrap_or_else(|| panic!("no figure {id} in the report"));
    let rest = &html[at..];
    &rest[..rest.find("</figure>").expect("figure end")]
}

#[test]
fn a_species_added_by_command_and_data_gets_its_section_and_target() {
    let p = project();
    let dir = p.path();
    let bin = buckle_bin();
    let manifest_before = std::fs::read_to_string(dir.join("data/manifest.yaml")).expect("m");

    let o = run(
        &bin,
        dir,
        &[
            "species",
            "add",
            NEW,
            "--name",
            "Phormidium autumnale",
            "--strain",
            "lab 3",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let manifest = std::fs::read_to_string(dir.join("data/manifest.yaml")).expect("m");
    // one line more, nothing else touched
    assert_eq!(
        manifest.lines().count(),
        manifest_before.lines().count() + 1
    );
    for line in manifest_before.lines() {
        assert!(manifest.contains(line), "lost line {line:?}");
    }
    assert!(dir.join(format!("data/{NEW}/README.md")).exists());

    // Headers only: check refuses with the file and line, exit 2.
    let o = run(&bin, dir, &["species", "check", NEW]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(&format!("{NEW}/bending.csv:2: no data rows")),
        "{}",
        stderr(&o)
    );
    // Adding it twice is refused and changes nothing.
    let o = run(&bin, dir, &["species", "add", NEW, "--name", "X"]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        std::fs::read_to_string(dir.join("data/manifest.yaml")).expect("m"),
        manifest
    );

    // Fill in the rows: the only other edit.
    let k = dir.join("data/kamptonema_animale");
    let n = dir.join(format!("data/{NEW}"));
    append_rows(&k.join("bending.csv"), &n.join("bending.csv"));
    append_rows(&k.join("buckling.csv"), &n.join("buckling.csv"));
    let o = run(&bin, dir, &["species", "check", NEW]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("data valid"), "{out}");
    let line = |what: &str| {
        out.lines()
            .find(|l| l.contains(what))
            .unwrap_or_else(|| panic!("no line {what:?} in\n{out}"))
            .to_string()
    };
    assert!(line("buckling frequency").contains("ready"), "{out}");
    assert!(line("profile fits").contains("missing"), "{out}");
    assert!(line("checksums").contains("unpinned"), "{out}");

    // Contours, traced by the lab: now the profile fits can run.
    let o = run(&bin, dir, &["run", "midlines/kamptonema_animale"]);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::write(n.join("contours.csv"), contours_csv(dir)).expect("contours");
    let o = run(&bin, dir, &["species", "check", NEW]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o)
            .lines()
            .any(|l| l.contains("profile fits") && l.contains("ready"))
    );

    // The species as a target: only its own closure runs.
    let o = run(&bin, dir, &["run", &format!("species-{NEW}")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let ran: Vec<String> = stderr(&o)
        .lines()
        .filter_map(|l| l.strip_prefix("buckle: ran "))
        .map(|l| l.split(' ').next().unwrap_or("").to_string())
        .collect();
    for id in &ran {
        assert!(
            !id.ends_with("/oscillatoria_lutea") && !id.ends_with("/kamptonema_animale"),
            "species-{NEW} ran {id}: {ran:?}"
        );
        assert!(
            !id.starts_with("fig"),
            "species-{NEW} drew paper panel {id}"
        );
    }
    for step in [
        "species_buckling_frequency",
        "species_velocity_length",
        "species_critical_length",
        "species_profile_fits",
        "profile_fits",
    ] {
        let inst = format!("{step}/{NEW}");
        assert!(ran.contains(&inst), "{inst} did not run: {ran:?}");
    }
    let html = std::fs::read_to_string(dir.join("reports/index.html")).expect("report");
    assert!(html.contains(&format!("<section id=\"species-{NEW}\"")));
    for panel in [
        "buckling-frequency",
        "velocity-length",
        "critical-length",
        "profile-fits",
    ] {
        let f = figure(&html, &format!("species-{NEW}-{panel}"));
        assert!(
            f.contains("<svg") && f.contains("</text>"),
            "{panel}: {f:.300}"
        );
        assert!(
            f.contains("P. autumnale"),
            "{panel}: caption names the species"
        );
    }

    // The whole workflow with three species: every pair compared, its own numbers block.
    let o = run(&bin, dir, &["run"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let results: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("reports/results.json")).expect("r"))
            .expect("results.json");
    let cmp = &results["comparison"]["bending_modulus"];
    assert!(cmp["kruskal_wallis"]["p_value"].is_f64(), "{cmp}");
    assert_eq!(cmp["pairwise"].as_array().map(Vec::len), Some(3), "{cmp}");
    let sp = &results["species"][NEW];
    for key in [
        "bending_modulus_Jm",
        "critical_length_um",
        "friction_nNs_per_um2",
        "active_force_nN_per_um",
    ] {
        assert!(sp[key]["median"].is_f64(), "species.{NEW}.{key}: {sp}");
    }
    let html = std::fs::read_to_string(dir.join("reports/index.html")).expect("report");
    assert!(
        html.contains("Critical length Lc, P. autumnale"),
        "numbers block"
    );
    assert!(
        html.contains("<figure id=\"fig3b\""),
        "paper panels keep their ids"
    );
}
