//! The HTML report end to end: the real binary on a copy of the project (workflow.yaml and
//! data/), every implemented panel in reports/index.html, a partial run computing only its
//! closure, and the report loaded by headless Chromium without console errors.
//!
//! Costly steps are cheapened with `--set` (fewer bootstrap replicates, a small accuracy grid)
//! and the full run targets every panel plus `kirchhoff_accuracy`, leaving out the bead-chain
//! sweep and the accuracy tables that only feed numbers, so the file stays well under a minute.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Every panel the workflow draws (figures 1–4, S1–S6).
const PANELS: [&str; 32] = [
    "fig1a", "fig1b", "fig1c", "fig1d", "fig2a", "fig2b", "fig3a", "fig3b", "fig3c", "fig3d",
    "fig3e", "fig3f", "fig3g", "fig4a", "fig4b", "fig4c", "fig4d", "figS1a", "figS1b", "figS1c",
    "figS1d", "figS2", "figS3a", "figS3b", "figS4", "figS5a", "figS5b", "figS5c", "figS5d",
    "figS6a", "figS6b", "figS6c",
];

/// Cheaper settings for the test (same code paths, fewer replicates).
const SETS: [&str; 6] = [
    "logistic.bootstrap=20",
    "velocity_logistic.bootstrap=20",
    "profile_fits.bootstrap=2",
    "kirchhoff_accuracy.gammas=[100]",
    "kirchhoff_accuracy.ns=[16, 32, 64]",
    "kirchhoff_accuracy.rtols=[1.0e-2, 3.0e-3]",
];

fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_buckle"))
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("mkdir");
    for e in std::fs::read_dir(from).expect("read_dir") {
        let e = e.expect("entry");
        let target = to.join(e.file_name());
        if e.file_type().expect("file type").is_dir() {
            copy_dir(&e.path(), &target);
        } else {
            std::fs::copy(e.path(), &target).expect("copy");
        }
    }
}

/// A temporary copy of the project: workflow.yaml and data/.
fn project() -> tempfile::TempDir {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().expect("tempdir");
    std::fs::copy(root.join("workflow.yaml"), dir.path().join("workflow.yaml")).expect("copy");
    copy_dir(&root.join("data"), &dir.path().join("data"));
    dir
}

/// `buckle <args> --workflow … --cache-dir … --set …` in `dir`.
fn buckle(dir: &Path, args: &[&str]) -> Output {
    let mut cmd = Command::new(bin());
    cmd.current_dir(dir)
        .args(args)
        .arg("--workflow")
        .arg(dir.join("workflow.yaml"))
        .arg("--cache-dir")
        .arg(dir.join("cache"));
    for s in SETS {
        cmd.arg("--set").arg(s);
    }
    cmd.output().expect("run buckle")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn full_report_has_every_panel_and_loads_in_chromium() {
    let dir = project();
    let mut args = vec!["run"];
    args.extend(PANELS);
    args.push("kirchhoff_accuracy");
    let o = buckle(dir.path(), &args);
    assert!(o.status.success(), "buckle run failed: {}", stderr(&o));
    let html_path = dir.path().join("reports/index.html");
    let html = std::fs::read_to_string(&html_path).expect("reports/index.html");
    for id in PANELS {
        assert_drawn(&html, id);
    }
    for needle in [
        "synthetic stand-in for doi:10.17617",
        "Dataset hash",
        "id=\"numbers\"",
        "id=\"acc-kirchhoff\"",
        "Parameter hash: <code>blake3:",
        "buckling.csv</code>",
        "rendered from simulation",
    ] {
        assert!(html.contains(needle), "report lacks {needle:?}");
    }
    assert!(!html.contains("<script"), "the report must carry no script");
    // The reproduced Γc cell (not the paper's column) shows the computed root, to its digits.
    let results: serde_json::Value = serde_json::from_slice(
        &std::fs::read(dir.path().join("reports/results.json")).expect("results.json"),
    )
    .expect("json");
    let computed = results["theory"]["critical_gamma"]
        .as_f64()
        .expect("Γc computed");
    let row = html
        .split("<tr>")
        .find(|r| r.contains("Critical activity Γc"))
        .expect("a Γc row in the numbers table");
    let cells: Vec<&str> = row
        .split("<td class=\"num\">")
        .skip(1)
        .map(|c| c.split('<').next().unwrap_or(""))
        .collect();
    let shown: f64 = cells
        .get(1)
        .and_then(|c| c.trim().parse().ok())
        .unwrap_or_else(|| panic!("reproduced Γc cell in {row}"));
    let decimals = cells[1].trim().split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    assert!(
        (shown - computed).abs() <= 0.5 * 10f64.powi(-decimals) + 1e-12,
        "reproduced cell {shown} against computed {computed}"
    );
    // every drawn panel can be downloaded: its SVG beside the report, linked from it
    for id in PANELS {
        let file = dir.path().join(format!("reports/panels/{id}.svg"));
        let svg = std::fs::read_to_string(&file).unwrap_or_else(|_| panic!("{id}: no download"));
        assert!(
            html.contains(&svg),
            "{id}: the download is not the panel shown"
        );
        assert!(
            html.contains(&format!("href=\"panels/{id}.svg\" download")),
            "{id}: no link"
        );
    }
    browser_check(dir.path(), &html_path);

    // Nothing changed: nothing is rewritten (the report is a cached product).
    let results_path = dir.path().join("reports/results.json");
    let results = std::fs::read(&results_path).expect("results.json");
    let o = buckle(dir.path(), &args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("up to date"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&html_path).expect("report"), html);
    // A download deleted by hand is written again, too.
    std::fs::remove_file(dir.path().join("reports/panels/fig3b.svg")).expect("rm download");
    let o = buckle(dir.path(), &args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stderr(&o).contains("up to date"), "{}", stderr(&o));
    assert!(dir.path().join("reports/panels/fig3b.svg").exists());
    // A product edited by hand is no longer up to date: it is written again.
    std::fs::write(&html_path, "edited").expect("edit");
    let o = buckle(dir.path(), &args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stderr(&o).contains("up to date"), "{}", stderr(&o));
    // A run of one panel after the full run leaves the report and results.json whole (issue 17)
    // — also when it has to write them again (the report removed), from the entries it did not
    // compute, verified then.
    std::fs::remove_file(&html_path).expect("rm report");
    let o = buckle(dir.path(), &["run", "fig3b", "--force", "fig3b"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stderr(&o).contains("up to date"), "{}", stderr(&o));
    let after = std::fs::read_to_string(&html_path).expect("report");
    for id in PANELS {
        assert_drawn(&after, id);
    }
    assert_eq!(
        std::fs::read(&results_path).expect("results.json"),
        results,
        "results.json stays whole after a targeted run"
    );
}

/// Panel `id` is in `html` as a drawn figure: an SVG with text in it (axis labels, legends,
/// the micrographs' label), not a placeholder.
fn assert_drawn(html: &str, id: &str) {
    let at = html
        .find(&format!("<figure id=\"{id}\""))
        .unwrap_or_else(|| panic!("panel {id} missing from the report"));
    let rest = &html[at..];
    let figure = &rest[..rest.find("</figure>").expect("figure end")];
    assert!(
        !figure.contains("not computed yet"),
        "{id} is a placeholder"
    );
    let svg_at = figure
        .find("<svg")
        .unwrap_or_else(|| panic!("{id} has no SVG"));
    let svg = &figure[svg_at..];
    assert!(
        svg.matches("<text").count() >= 1,
        "{id}: an SVG without any text"
    );
    assert!(
        svg.len() > 1000,
        "{id}: a near-empty SVG ({} bytes)",
        svg.len()
    );
}

/// Headless Chromium with the flags both checks share (no network, no sync, its own profile),
/// under `timeout 120` where there is one.
fn headless(chromium: &Path, profile: &Path) -> Command {
    let mut cmd = if Path::new("/usr/bin/timeout").exists() {
        let mut c = Command::new("/usr/bin/timeout");
        c.arg("120").arg(chromium);
        c
    } else {
        Command::new(chromium)
    };
    cmd.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
    ])
    .arg(format!("--user-data-dir={}", profile.display()));
    cmd
}

/// Chromium, where installed: load the report headless, fail on console messages (the report
/// has no JavaScript, so there must be none); in the DOM Chromium built, every panel is a drawn
/// SVG with text and the numbers table has its rows; the screenshot is not blank.
fn browser_check(dir: &Path, html: &Path) {
    let chromium = ["/usr/bin/chromium", "/usr/bin/chromium-browser"]
        .iter()
        .map(PathBuf::from)
        .find(|p| p.exists())
        .or_else(|| {
            std::env::var_os("PATH").and_then(|paths| {
                std::env::split_paths(&paths)
                    .map(|d| d.join("chromium"))
                    .find(|p| p.exists())
            })
        });
    let Some(chromium) = chromium else {
        if std::env::var_os("BUCKLE_REQUIRE_CHROMIUM").is_some() {
            panic!("chromium not found, but BUCKLE_REQUIRE_CHROMIUM is set");
        }
        println!("SKIPPED: chromium not found");
        return;
    };
    let shot = dir.join("report.png");
    let profile = dir.join("chromium-profile");
    let o = headless(&chromium, &profile)
        .args([
            "--disable-quic",
            "--enable-logging=stderr",
            "--v=0",
            "--window-size=1280,4000",
        ])
        .arg(format!("--screenshot={}", shot.display()))
        .arg(format!("file://{}", html.display()))
        .output()
        .expect("run chromium");
    let log = stderr(&o);
    let console: Vec<&str> = log.lines().filter(|l| l.contains("CONSOLE")).collect();
    assert!(
        console.is_empty(),
        "console messages while loading the report:\n{}",
        console.join("\n")
    );
    let size = std::fs::metadata(&shot).map(|m| m.len()).unwrap_or(0);
    assert!(
        size > 0,
        "chromium wrote no screenshot (exit {:?}):\n{log}",
        o.status
    );
    // a blank or failed page is one or two colours; the report's first screen has many
    let img = image::open(&shot)
        .expect("the screenshot decodes")
        .to_rgb8();
    let colours: std::collections::BTreeSet<[u8; 3]> = img.pixels().map(|p| p.0).collect();
    assert!(
        colours.len() > 64,
        "screenshot has {} colours",
        colours.len()
    );

    // What Chromium parsed, not the file: every panel drawn, the numbers table filled.
    let o = headless(&chromium, &profile)
        .arg("--dump-dom")
        .arg(format!("file://{}", html.display()))
        .output()
        .expect("run chromium --dump-dom");
    let dom = String::from_utf8_lossy(&o.stdout);
    assert!(
        dom.contains("</html>"),
        "no DOM from chromium: {}",
        stderr(&o)
    );
    for id in PANELS {
        assert_drawn(&dom, id);
    }
    let numbers = &dom[dom.find("id=\"numbers\"").expect("numbers section")..];
    let numbers = &numbers[..numbers.find("</section>").expect("section end")];
    let filled = numbers
        .split("<tr>")
        .skip(1)
        .filter(|row| {
            row.split("<td class=\"num\">")
                .nth(2)
                .and_then(|c| c.split('<').next())
                .is_some_and(|c| {
                    c.trim()
                        .chars()
                        .next()
                        .is_some_and(|d| d.is_ascii_digit() || d == '-')
                })
        })
        .count();
    assert!(
        filled >= 20,
        "{filled} numbers rows with a reproduced value"
    );
}

#[test]
fn partial_run_computes_only_the_panels_closure() {
    let dir = project();
    let o = buckle(dir.path(), &["run", "fig3d"]);
    assert!(
        o.status.success(),
        "buckle run fig3d failed: {}",
        stderr(&o)
    );
    let html = std::fs::read_to_string(dir.path().join("reports/index.html")).expect("report");
    let figure = |id: &str| {
        let at = html
            .find(&format!("<figure id=\"{id}\""))
            .unwrap_or_else(|| panic!("{id} has no place in the report"));
        let rest = &html[at..];
        rest[..rest.find("</figure>").expect("figure end")].to_string()
    };
    assert!(!figure("fig3d").contains("not computed yet"));
    // the header counts the drawn panel, not the placeholders
    assert!(html.contains("<dt>Panels</dt><dd>1</dd>"), "panel count");
    // every other panel keeps its place, as a placeholder naming the command that draws it
    for other in PANELS.iter().filter(|p| **p != "fig3d") {
        let f = figure(other);
        assert!(
            f.contains("not computed yet") && f.contains(&format!("buckle run {other}")),
            "{other} drawn by a run of fig3d, or no placeholder: {f:.400}"
        );
    }
    let o = buckle(dir.path(), &["plan", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows: Vec<serde_json::Value> = serde_json::from_slice(&o.stdout).expect("plan --json");
    let closure = [
        "logistic/oscillatoria_lutea",
        "logistic/kamptonema_animale",
        "fig3d",
    ];
    assert!(rows.len() > 20, "the full plan has every step");
    for r in &rows {
        let id = r["id"].as_str().expect("id");
        let state = r["state"].as_str().expect("state");
        let want = if closure.contains(&id) {
            "fresh"
        } else {
            "missing"
        };
        assert_eq!(state, want, "{id} after `buckle run fig3d`");
    }
}
