//! `caster report` as a process, after `caster validate` and `caster run
//! --rrd` on two scenes: the site has a page per scene and subject, every
//! number on a scene page is its report.json field's value to the digits
//! shown, the recording becomes the scene's replay, and what cannot make a
//! site is refused naming the file and the key. (The site in a real
//! browser: `tests/browser/site.test.mjs`, which `.ci/run` runs.)

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

const SCENES: [&str; 2] = [
    "fig08-headon-plastic",
    "freeroot-mu100-fig09-headon-harness",
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn caster(args: &[&str]) -> (i32, String, String) {
    caster_in(&root(), args)
}

fn caster_in(cwd: &Path, args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_caster"))
        .args(args)
        .current_dir(cwd)
        .env_remove("CASTER_RERUN_WEB_VIEWER")
        .output()
        .expect("run caster");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("caster-report-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}

/// Two scenes validated on the judged subject, one recorded, into `dir`.
fn validated(dir: &Path) -> PathBuf {
    let scenes = dir.join("scenes");
    std::fs::create_dir_all(&scenes).expect("scenes folder");
    for id in SCENES {
        std::fs::copy(
            root().join(format!("scenes/{id}.toml")),
            scenes.join(format!("{id}.toml")),
        )
        .expect("copy a scene");
    }
    let out = dir.join("validation");
    let (code, _, err) = caster(&[
        "validate",
        "--subject",
        "rapier-multibody",
        "--out",
        s(&out),
        s(&scenes),
    ]);
    assert_eq!(code, 0, "{err}");
    let rrd = out.join(format!("{}.rrd", SCENES[0]));
    let (code, _, err) = caster(&[
        "run",
        &format!("scenes/{}.toml", SCENES[0]),
        "--rrd",
        s(&rrd),
    ]);
    assert_eq!(code, 0, "{err}");
    out
}

/// Each `data-ptr="…"` of a page and the text of its element.
fn numbers(html: &str) -> Vec<(String, Option<String>, f64, String)> {
    let mut out = Vec::new();
    for part in html.split("data-ptr=\"").skip(1) {
        let ptr = part.split('"').next().unwrap_or_default().to_owned();
        let tag = part.split('>').next().unwrap_or_default();
        let reference = tag
            .split("data-ref-ptr=\"")
            .nth(1)
            .and_then(|r| r.split('"').next())
            .map(str::to_owned);
        let scale = if tag.contains("data-scale=\"100\"") {
            100.0
        } else {
            1.0
        };
        let text = part
            .split_once('>')
            .and_then(|(_, rest)| rest.split('<').next())
            .unwrap_or_default()
            .to_owned();
        out.push((ptr, reference, scale, text));
    }
    out
}

/// Half a unit of the text's last digit.
fn half_unit(text: &str) -> f64 {
    let (mantissa, exponent) = text.split_once('e').map_or((text, 0), |(m, e)| {
        (m, e.parse::<i32>().expect("an exponent"))
    });
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len());
    0.5 * 10f64.powi(exponent - i32::try_from(decimals).expect("few digits"))
}

#[test]
fn the_site_shows_every_scene_and_each_number_is_its_field() {
    let dir = temp("site");
    let validation = validated(&dir);
    let site = dir.join("site");
    let docs = root().join("docs");
    // Run from the temporary folder: no web viewer where the install
    // script would put it.
    let report_in = |out: &Path, extra: &[&str]| {
        let mut args = vec![
            "report",
            "--from",
            s(&validation),
            "--out",
            s(out),
            "--docs",
            s(&docs),
        ];
        args.extend_from_slice(extra);
        caster_in(&dir, &args)
    };
    let (code, out, err) = report_in(&site, &[]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("2 scenes, 1 subjects; 1 replays"), "{out}");
    assert!(out.contains("no web viewer"), "{out}");
    let report: Value = serde_json::from_str(
        &std::fs::read_to_string(validation.join("report.json")).expect("report.json"),
    )
    .expect("JSON");
    for page in [
        "index.html",
        "scenes.html",
        "subjects.html",
        "figures.html",
        "field.html",
        "subjects/rapier-multibody.html",
    ] {
        assert!(site.join(page).is_file(), "{page}");
    }
    let mut checked = 0;
    for id in SCENES {
        let html =
            std::fs::read_to_string(site.join(format!("scenes/{id}.html"))).expect("a scene page");
        assert!(html.contains("<h2>Residuals, law by law</h2>"), "{id}");
        for (ptr, reference, scale, text) in numbers(&html) {
            let a = report
                .pointer(&ptr)
                .and_then(Value::as_f64)
                .unwrap_or_else(|| panic!("{ptr}"));
            let expected = match &reference {
                Some(r) => {
                    let b = report
                        .pointer(r)
                        .and_then(Value::as_f64)
                        .unwrap_or_else(|| panic!("{r}"));
                    (a - b) / b
                }
                None => a,
            } * scale;
            let shown: f64 = text.parse().unwrap_or_else(|_| panic!("{ptr}: {text}"));
            assert!(
                (shown - expected).abs() <= half_unit(&text) * (1.0 + 1e-9),
                "{id}: {ptr} shows {text}, the report has {expected}"
            );
            checked += 1;
        }
    }
    assert!(checked > 20, "only {checked} numbers");
    // The recording is the replay; without the web viewer the page says how
    // to get it.
    assert!(site.join(format!("replays/{}.js", SCENES[0])).is_file());
    let page =
        std::fs::read_to_string(site.join(format!("scenes/{}.html", SCENES[0]))).expect("page");
    assert!(
        page.contains("scripts/install-rerun-web-viewer.sh"),
        "the page names the install script"
    );
    // The history and the findings come from docs/.
    assert!(site.join("upstream/rapier-issue-656.html").is_file());
    // A web viewer of another version than the SDK's is refused; the
    // right one is copied in and the replay's page loads it.
    let viewer = dir.join("viewer");
    std::fs::create_dir_all(&viewer).expect("folder");
    std::fs::write(
        viewer.join("rerun-viewer.js"),
        "window.CasterRerunWidget = null;\n",
    )
    .expect("write");
    std::fs::write(viewer.join("VERSION"), "0.0.1\n").expect("write");
    let (code, _, err) = report_in(&site, &["--web-viewer", s(&viewer)]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("web viewer is 0.0.1"), "{err}");
    std::fs::write(
        viewer.join("VERSION"),
        format!("{}\n", caster_viewer::sdk_version()),
    )
    .expect("write");
    // Writing again replaces the earlier site.
    let (code, out, err) = report_in(&site, &["--web-viewer", s(&viewer)]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("in Rerun's web viewer"), "{out}");
    let page =
        std::fs::read_to_string(site.join(format!("scenes/{}.html", SCENES[0]))).expect("page");
    assert!(
        page.contains("viewer/rerun-viewer.js") && page.contains("id=\"replay\""),
        "the page plays it"
    );
    assert!(site.join("viewer/rerun-viewer.js").is_file());
}

#[test]
fn what_cannot_make_a_site_is_refused_by_file_and_key() {
    let dir = temp("refused");
    let bad = dir.join("bad");
    std::fs::create_dir_all(&bad).expect("folder");
    std::fs::write(
        bad.join("report.json"),
        r#"{"passed": true, "scenes": [{"scene": "x", "subject": "y"}]}"#,
    )
    .expect("write");
    let (code, _, err) = caster(&["report", "--from", s(&bad), "--out", s(&dir.join("site"))]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("report.json") && err.contains("`scenes[0]."),
        "{err}"
    );
    // A folder of someone else's files is never cleared.
    let theirs = dir.join("theirs");
    std::fs::create_dir_all(&theirs).expect("folder");
    std::fs::write(theirs.join("notes.txt"), "mine").expect("write");
    std::fs::write(bad.join("report.json"), "").expect("write");
    let (code, _, err) = caster(&["report", "--from", s(&bad), "--out", s(&theirs)]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("not a report.json"), "{err}");
    let good = validated(&dir);
    let (code, _, err) = caster(&["report", "--from", s(&good), "--out", s(&theirs)]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("not a report site"), "{err}");
    assert!(theirs.join("notes.txt").is_file());
}
