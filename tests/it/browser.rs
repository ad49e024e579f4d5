//! The HTML report rendered in headless Chromium: no console errors, every plot present and
//! drawn, and a screenshot saved beside the test's own `--quick` report
//! (`target/xval-browser-test/`, never the real report's `target/xval-report/`).
//!
//! Chromium is Debian's `chromium` package (`.ci/run` installs it). Without it this test says
//! loudly that it was skipped and how to run it, and passes — a fresh machine with only Rust
//! passes `cargo test`; with `XVAL_REQUIRE_BROWSER=1` (set by `.ci/run`) it fails instead.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::support::xval;

fn chromium() -> Option<PathBuf> {
    if let Ok(path) = std::env::var("XVAL_CHROMIUM") {
        return Some(PathBuf::from(path));
    }
    ["chromium", "chromium-browser", "google-chrome"]
        .iter()
        .find_map(|name| {
            let out = Command::new("sh")
                .args(["-c", &format!("command -v {name}")])
                .output()
                .ok()?;
            out.status
                .success()
                .then(|| PathBuf::from(String::from_utf8_lossy(&out.stdout).trim()))
        })
}

/// Runs headless Chromium on `page` with the flags a root user on this machine needs; returns
/// (stdout, stderr).
fn headless(chromium: &Path, page: &Path, extra: &[&str]) -> (String, String) {
    // A fresh profile per start: two Chromiums on one profile refuse to run side by side.
    static STARTS: AtomicUsize = AtomicUsize::new(0);
    let n = STARTS.fetch_add(1, Ordering::Relaxed);
    let profile = std::env::temp_dir().join(format!("xval-chromium-{}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&profile);
    let out = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-quic",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(format!("file://{}", page.display()))
        .output()
        .expect("chromium starts");
    let _ = std::fs::remove_dir_all(&profile);
    (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Console messages in Chromium's log. Headless Chromium logs every console message (errors,
/// uncaught exceptions, `console.log`) at the same `INFO:CONSOLE` level, so none is allowed:
/// the report itself writes nothing to the console.
fn console_messages(stderr: &str) -> Vec<&str> {
    stderr
        .lines()
        .filter(|l| l.contains(":CONSOLE") || l.contains("Uncaught"))
        .collect()
}

/// `src`/`href` values that leave the page: the report must open from disk with no network.
fn external_references(html: &str) -> Vec<String> {
    let mut out = Vec::new();
    for attr in ["src=\"", "href=\""] {
        for (i, _) in html.match_indices(attr) {
            let rest = &html[i + attr.len()..];
            let value = &rest[..rest.find('"').unwrap_or(rest.len())];
            if !(value.starts_with('#') || value.starts_with("data:")) {
                out.push(value.to_string());
            }
        }
    }
    out
}

fn body_attribute<'a>(dom: &'a str, name: &str) -> Option<&'a str> {
    let body = &dom[dom.find("<body")?..];
    let start = body.find(&format!("{name}=\""))? + name.len() + 2;
    let end = body[start..].find('"')?;
    Some(&body[start..start + end])
}

/// The directory of this test's report and screenshot: `target/xval-browser-test/` (beside the
/// real report, not in it).
fn own_dir() -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR").map_or_else(
        || Path::new(env!("CARGO_MANIFEST_DIR")).join("target"),
        PathBuf::from,
    );
    target.join("xval-browser-test")
}

/// What the test does without Chromium: fails under `XVAL_REQUIRE_BROWSER=1`, else says loudly
/// that the page was not checked and how to check it.
fn no_browser() {
    let how = "install Debian's `chromium` package (apt-get install chromium) or point \
               XVAL_CHROMIUM at a Chromium, then rerun `cargo test --release --test it browser`";
    assert!(
        std::env::var("XVAL_REQUIRE_BROWSER").as_deref() != Ok("1"),
        "no Chromium found and XVAL_REQUIRE_BROWSER=1: {how}"
    );
    eprintln!(
        "\n!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!\n\
         !!! browser test SKIPPED: no Chromium found.                           !!!\n\
         !!! The HTML report was NOT checked in a browser. To check it:         !!!\n\
         !!! {how}\n\
         !!! (XVAL_REQUIRE_BROWSER=1 makes a missing Chromium a failure.)       !!!\n\
         !!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!\n"
    );
}

#[test]
fn report_renders_in_chromium_without_console_errors_and_with_every_plot_drawn() {
    let Some(chromium) = chromium() else {
        no_browser();
        return;
    };
    let dir = own_dir();
    let out = xval(&["report", "--quick", "--out", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let page = dir.join("index.html");
    let html = std::fs::read_to_string(&page).unwrap();
    let figures = html.matches("<figure class=\"plot\"").count();
    assert!(figures >= 4 * 3, "only {figures} plots in the page");
    // The overview gives each flavour's fitted order (the modest sweep): first order for the
    // pendulum's impulse joint (measured 1.00).
    let row = html
        .split("<tr>")
        .find(|r| r.contains(">pendulum</a>") && r.contains("<td>impulse</td>"))
        .expect("an overview row for pendulum / impulse");
    let cells: Vec<&str> = row
        .split("<td")
        .skip(1)
        .map(|c| c.split_once('>').map_or("", |(_, rest)| rest))
        .map(|c| c.split("</td>").next().unwrap_or(""))
        .collect();
    // The column is found by its header, so that a column added before it moves nothing.
    let header = html
        .split("<tr>")
        .find(|r| r.contains("<th>system</th>"))
        .expect("the overview's header row");
    let column = header
        .split("<th")
        .skip(1)
        .position(|h| h.contains(">order</th>"))
        .expect("an order column");
    let order: f64 = cells[column].parse().expect("the order cell is a number");
    assert!(
        (0.9..=1.1).contains(&order),
        "pendulum impulse order {order}"
    );

    let (dom, log) = headless(
        &chromium,
        &page,
        &["--virtual-time-budget=5000", "--dump-dom"],
    );
    assert_eq!(
        external_references(&html),
        Vec::<String>::new(),
        "the page is not self-contained"
    );
    let messages = console_messages(&log);
    assert!(
        messages.is_empty(),
        "console messages:\n{}",
        messages.join("\n")
    );
    assert_eq!(
        body_attribute(&dom, "data-plots-total"),
        Some(figures.to_string().as_str()),
        "the page's self-check did not run or counted other plots"
    );
    assert_eq!(
        body_attribute(&dom, "data-plots-bad"),
        Some(""),
        "plots without data"
    );

    let shot = dir.join("screenshot.png");
    let _ = std::fs::remove_file(&shot);
    headless(
        &chromium,
        &page,
        &[
            "--window-size=1400,2400",
            "--hide-scrollbars",
            &format!("--screenshot={}", shot.display()),
        ],
    );
    let png = std::fs::read(&shot).expect("screenshot written");
    assert!(
        png.len() > 10_000 && png.starts_with(b"\x89PNG"),
        "screenshot is {} bytes",
        png.len()
    );
}

#[test]
fn the_checks_catch_a_console_error_an_empty_plot_and_a_remote_script() {
    // Guards the checks above: a page with a console error, an empty plot and a script from
    // the network must fail each of them.
    assert_eq!(
        external_references(
            "<a href=\"#x\"></a><script src=\"https://cdn.example/x.js\"></script>"
        ),
        vec!["https://cdn.example/x.js".to_string()]
    );
    let Some(chromium) = chromium() else {
        no_browser();
        return;
    };
    let page = Path::new(env!("CARGO_TARGET_TMPDIR")).join("broken.html");
    let mut html = compare::report::html::render_page_for_test(
        "<figure class=\"plot\" data-plot=\"empty\"><svg width=\"200\" height=\"100\"></svg></figure>\
         <script>console.error(\"deliberate\");</script>",
    );
    html.push('\n');
    std::fs::write(&page, html).unwrap();
    let (dom, log) = headless(
        &chromium,
        &page,
        &["--virtual-time-budget=2000", "--dump-dom"],
    );
    assert!(
        !console_messages(&log).is_empty(),
        "console.error not caught:\n{log}"
    );
    assert_eq!(body_attribute(&dom, "data-plots-bad"), Some("empty"));
}
