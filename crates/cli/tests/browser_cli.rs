//! In a real browser: headless Chromium driven through WebDriver (Debian's `chromium` and
//! `chromium-driver`) opens a run's `report.html` from disk and the studio's page.
//!
//! * the report: no console error, the 3-D canvas drawn (pixels other than its background in a
//!   screenshot, some in the pressure colours), a cell clicked on the limb reads the value of
//!   its row in `pressure_<cuff>.csv`;
//! * the studio: a wider cuff set in the page re-solves (Fast, then the scene's fidelity) and
//!   keeps the previous state beside it; a bad width is refused with the scene validator's own
//!   message; the saved scene, run by `cuff run`, gives the page's peak to the digit, as does
//!   the same edit made in the file; two tabs keep their own state; Ctrl-C stops the server;
//!   leaving the last tab stops it too, and a request naming another host is refused;
//! * `cuff optimise`'s and `cuff population`'s pages draw themselves without an error.
//!
//! Where Chromium or its driver is missing the tests write why on the terminal and return
//! (skipped, not passed silently: the message names the packages). With `CUFF_SCREENSHOT_DIR` set they save
//! `report.png` and `studio.png` there (the pictures of docs/report-and-studio.md).

mod common;
use common::{cuff, designs, json, s};
use fantoccini::actions::{InputSource, MouseActions, PointerAction, MOUSE_BUTTON_LEFT};
use fantoccini::{Client, ClientBuilder};
use serde_json::{json, Value};
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// One browser at a time: the machine has two cores.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// The browser's program names, looked up on `PATH` (Debian's package installs `chromium`);
/// `CUFF_CHROMIUM` names another binary.
const CHROMIUM_NAMES: [&str; 3] = ["chromium", "chromium-browser", "google-chrome"];
const DRIVER: &str = "chromedriver";

/// The Chromium binary: `CUFF_CHROMIUM`, else the first of [`CHROMIUM_NAMES`] on `PATH`.
fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("CUFF_CHROMIUM") {
        return Some(PathBuf::from(p)).filter(|p| p.is_file());
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|dir| CHROMIUM_NAMES.iter().map(move |n| dir.join(n)))
        .find(|p| p.is_file())
}

/// Chromium's flags: headless, as root, nothing fetched from the network.
const FLAGS: [&str; 11] = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--enable-unsafe-swiftshader",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-dev-shm-usage",
    "--window-size=1400,1000",
];

/// Why the browser tests cannot run here, if they cannot.
fn missing_browser() -> Option<String> {
    let driver = Command::new(DRIVER).arg("--version").output();
    if chromium().is_none() || driver.map_or(true, |o| !o.status.success()) {
        return Some(format!(
            "SKIPPED browser test: chromium (on PATH, or CUFF_CHROMIUM) or {DRIVER} is missing (apt-get install chromium chromium-driver)"
        ));
    }
    None
}

/// Whether the browser tests cannot run here; if so, says why on the terminal itself (past the
/// test harness' capture of `println!`, so a skip is seen in a plain `cargo test`).
fn skipped() -> bool {
    let Some(why) = missing_browser() else {
        return false;
    };
    use std::io::Write as _;
    let _ = writeln!(std::io::stderr(), "{why}");
    true
}

/// chromedriver on a free port of 127.0.0.1, with a browser session.
struct Browser {
    driver: Child,
    client: Option<Client>,
    _profile: tempfile::TempDir,
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port")
}

impl Browser {
    async fn start() -> Browser {
        let port = free_port();
        let driver = Command::new(DRIVER)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("chromedriver starts");
        let t0 = Instant::now();
        while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
            assert!(
                t0.elapsed() < Duration::from_secs(20),
                "chromedriver did not listen"
            );
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
        let profile = tempfile::tempdir().expect("a profile folder");
        let mut args: Vec<String> = FLAGS.iter().map(|f| f.to_string()).collect();
        args.push(format!("--user-data-dir={}", profile.path().display()));
        let mut caps = serde_json::Map::new();
        caps.insert(
            "goog:chromeOptions".into(),
            json!({ "binary": chromium().expect("checked by missing_browser"), "args": args }),
        );
        let client = ClientBuilder::new(hyper_util::client::legacy::connect::HttpConnector::new())
            .capabilities(caps)
            .connect(&format!("http://127.0.0.1:{port}"))
            .await
            .expect("a WebDriver session");
        Browser {
            driver,
            client: Some(client),
            _profile: profile,
        }
    }

    fn c(&self) -> &Client {
        self.client.as_ref().expect("an open session")
    }

    async fn js(&self, script: &str) -> Value {
        self.c()
            .execute(script, vec![])
            .await
            .expect("the script runs")
    }

    /// Wait until `script` returns true (at most `secs`).
    async fn until(&self, script: &str, secs: u64, what: &str) {
        let t0 = Instant::now();
        while self.js(script).await != Value::Bool(true) {
            assert!(
                t0.elapsed() < Duration::from_secs(secs),
                "timed out waiting for {what}; page errors: {}",
                self.js("return window.cuffErrors || []").await
            );
            tokio::time::sleep(Duration::from_millis(100)).await;
        }
    }

    /// The page's own trap (installed before any other script: script errors, failed
    /// promises and `console.error`) is empty.
    async fn assert_no_console_error(&self) {
        let trapped = self.js("return window.cuffErrors").await;
        assert_eq!(trapped, json!([]), "console errors on the page");
    }

    async fn stop(mut self) {
        if let Some(c) = self.client.take() {
            let _ = c.close().await;
        }
        let _ = self.driver.kill();
        let _ = self.driver.wait();
    }
}

/// The pixels of `png` inside `rect` `[x, y, w, h]` (CSS pixels at ratio 1) that differ from
/// white, and those of them that are saturated (the pressure colours, not the limb's grey).
fn drawn_pixels(png_bytes: &[u8], rect: [u32; 4]) -> (usize, usize) {
    let decoder = png::Decoder::new(std::io::Cursor::new(png_bytes));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("a frame");
    let ch = info.color_type.samples();
    let [x0, y0, w, h] = rect;
    let (mut drawn, mut coloured) = (0, 0);
    for y in y0..(y0 + h).min(info.height) {
        for x in x0..(x0 + w).min(info.width) {
            let k = (y * info.width + x) as usize * ch;
            let (r, g, b) = (buf[k] as i32, buf[k + 1] as i32, buf[k + 2] as i32);
            if r < 250 || g < 250 || b < 250 {
                drawn += 1;
            }
            if r.max(g).max(b) - r.min(g).min(b) > 60 {
                coloured += 1;
            }
        }
    }
    (drawn, coloured)
}

fn save_screenshot(png_bytes: &[u8], name: &str) {
    if let Some(dir) = std::env::var_os("CUFF_SCREENSHOT_DIR") {
        let dir = PathBuf::from(dir);
        std::fs::create_dir_all(&dir).expect("the screenshot folder");
        std::fs::write(dir.join(name), png_bytes).expect("write the screenshot");
    }
}

/// The `pressure_kpa` of row `cell` (0-based, after the header) of a run's CSV.
fn csv_pressure_kpa(csv: &str, cell: usize) -> f64 {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "pressure_kpa")
        .expect("a pressure column");
    let row = lines.nth(cell).expect("the cell's row");
    row.split(',')
        .nth(col)
        .expect("the field")
        .parse()
        .expect("a number")
}

/// The largest `peak_pressure_kpa` over the cuffs of a `summary.json`.
fn summary_peak_kpa(summary: &Value) -> f64 {
    summary["cuffs"]
        .as_array()
        .expect("cuffs")
        .iter()
        .map(|c| c["peak_pressure_kpa"].as_f64().expect("a peak"))
        .fold(0.0, f64::max)
}

fn rt() -> tokio::runtime::Runtime {
    tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .expect("a runtime")
}

#[test]
fn the_report_opens_from_disk_draws_the_limb_and_a_clicked_cell_reads_its_csv_row() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    if skipped() {
        return;
    }
    let t0 = Instant::now();
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("out");
    let scene = designs("openlimb-custom.ron");
    let o = cuff(&["run", s(&scene), "--out", s(&out), "--no-pictures"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report = out.join("report.html");
    assert!(report.is_file());
    let t_run = t0.elapsed();
    rt().block_on(async {
        let b = Browser::start().await;
        let url = format!("file://{}", report.display());
        b.c().goto(&url).await.expect("the page opens");
        b.until("return document.body.dataset.ready === 'true'", 30, "the page")
            .await;
        b.assert_no_console_error().await;

        // the 3-D canvas is drawn: most of it is limb, some of it pressure colours
        let rect = b
            .js("const r = cuffReport.viewers[0].canvas.getBoundingClientRect(); window.scrollTo(0, r.top + scrollY - 10); const q = cuffReport.viewers[0].canvas.getBoundingClientRect(); return [q.left, q.top, q.width, q.height].map(Math.round)")
            .await;
        let rect: Vec<u32> = serde_json::from_value(rect).expect("a rectangle");
        let shot = b.c().screenshot().await.expect("a screenshot");
        let (drawn, coloured) = drawn_pixels(&shot, [rect[0], rect[1], rect[2], rect[3]]);
        let area = (rect[2] * rect[3]) as usize;
        assert!(
            drawn > area / 20 && coloured > area / 500,
            "canvas {area} px: {drawn} drawn, {coloured} in pressure colours"
        );

        // click the limb where it presses hardest (turned to face the camera) and read the cell
        let at = b
            .js("const h = cuffReport.viewers[0]; return h.aimAt(h.peakVertex())")
            .await;
        let [x, y]: [f64; 2] = serde_json::from_value(at).expect("a point");
        let click = MouseActions::new("mouse".into())
            .then(PointerAction::MoveTo {
                duration: None,
                x: x.round(),
                y: y.round(),
            })
            .then(PointerAction::Down {
                button: MOUSE_BUTTON_LEFT,
            })
            .then(PointerAction::Up {
                button: MOUSE_BUTTON_LEFT,
            });
        b.c().perform_actions(click).await.expect("the click");
        let pick = b
            .js("const d = cuffReport.viewers[0].pick.dataset; return [d.cuff, d.cell, d.pressureKpa, cuffReport.viewers[0].pick.textContent]")
            .await;
        let cuff_i: usize = pick[0].as_str().expect("a picked cuff").parse().expect("index");
        let cell: usize = pick[1].as_str().expect("a picked cell").parse().expect("index");
        let shown: f64 = pick[2].as_str().expect("a pressure").parse().expect("number");
        let summary = json(&out.join("summary.json"));
        let name = summary["cuffs"][cuff_i]["name"].as_str().expect("a name");
        let csv = std::fs::read_to_string(out.join(format!("pressure_{name}.csv")))
            .expect("the cuff's CSV");
        let from_csv = csv_pressure_kpa(&csv, cell);
        // the CSV writes 9 decimals of the same f64
        assert!(
            (shown - from_csv).abs() <= 1e-9 * from_csv.abs().max(1.0),
            "picked {shown} kPa, CSV {from_csv} kPa ({})",
            pick[3]
        );
        assert!(pick[3].as_str().unwrap_or("").contains("kPa"));
        let peak = summary_peak_kpa(&summary);
        assert!(shown > 0.5 * peak, "the click missed the peak region: {shown} vs {peak}");
        b.js("window.scrollTo(0, 0)").await;
        save_screenshot(&b.c().screenshot().await.expect("a screenshot"), "report.png");
        b.assert_no_console_error().await;
        b.stop().await;
    });
    println!(
        "report browser test: cuff run {:.1} s, all {:.1} s",
        t_run.as_secs_f64(),
        t0.elapsed().as_secs_f64()
    );
}

/// `cuff studio` on `scene`, the URL it printed and the rest of its output to read.
fn start_studio(scene: &Path) -> (Child, String, BufReader<std::process::ChildStdout>) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_cuff"))
        .args(["studio", s(scene)])
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("cuff studio starts");
    let mut out = BufReader::new(child.stdout.take().expect("its output"));
    let mut line = String::new();
    out.read_line(&mut line).expect("the first line");
    let url = line
        .split_whitespace()
        .find(|w| w.starts_with("http://127.0.0.1:"))
        .unwrap_or_else(|| panic!("no URL in {line:?}"))
        .to_string();
    (child, url, out)
}

/// Ctrl-C (SIGINT) to the studio: it stops within seconds, with exit code 0, saying so.
fn interrupt(studio: &mut Child, mut out: BufReader<std::process::ChildStdout>) {
    let pid = studio.id().to_string();
    let sent = Command::new("kill").args(["-INT", &pid]).status();
    assert!(sent.is_ok_and(|s| s.success()), "kill -INT {pid}");
    let t0 = Instant::now();
    let status = loop {
        if let Some(st) = studio.try_wait().expect("wait") {
            break st;
        }
        assert!(
            t0.elapsed() < Duration::from_secs(10),
            "the studio did not stop on SIGINT"
        );
        std::thread::sleep(Duration::from_millis(50));
    };
    assert!(status.success(), "the studio ended with {status}");
    let mut rest = String::new();
    std::io::Read::read_to_string(&mut out, &mut rest).expect("its output");
    assert!(rest.contains("cuff studio: stopped"), "{rest}");
}

/// Set a control's value in the page as a person would leave the field (a change event).
async fn set_control(b: &Browser, key: &str, value: &str) {
    b.js(&format!(
        "const i = document.querySelector(\"input[data-key='{key}']\"); i.value = '{value}'; i.dispatchEvent(new Event('change')); return true"
    ))
    .await;
}

const PEAK_NOW: &str = "return Number(document.getElementById('studio-current').dataset.peakKpa)";

#[test]
fn the_studio_resolves_a_wider_cuff_and_saves_a_scene_that_cuff_run_reproduces() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    if skipped() {
        return;
    }
    let t0 = Instant::now();
    let dir = tempfile::tempdir().expect("tempdir");
    // the shipped design with a shorter gait sequence (the secured state it does not touch), so
    // that the three `cuff run`s below take seconds
    let text = std::fs::read_to_string(designs("h3-shank.ron"))
        .expect("the shipped design")
        .replace("cycles: 10, rate_hz: 100.0", "cycles: 1, rate_hz: 10.0");
    assert!(
        text.contains("cycles: 1, rate_hz: 10.0"),
        "the gait line moved"
    );
    let scene = dir.path().join("h3-shank.ron");
    std::fs::write(&scene, &text).expect("write the scene");
    common::copy_gait_cycle(dir.path());
    let (mut studio, url, out) = start_studio(&scene);
    rt().block_on(async {
        let b = Browser::start().await;
        b.c().goto(&url).await.expect("the studio page");
        let done = |g: u64| {
            format!("const s = document.getElementById('studio-status'); return !!s && s.dataset.stage === 'done' && s.dataset.generation === '{g}'")
        };
        b.until(&done(1), 120, "the first solve").await;
        let first: f64 = serde_json::from_value(b.js(PEAK_NOW).await).expect("a peak");
        assert!(first > 0.0);

        // a bad width: refused with the validator's message, the design unchanged
        set_control(&b, "cuff.0.width_mm", "-5").await;
        b.until("const e = document.getElementById('studio-error'); return !!e && e.textContent.length > 0", 20, "the refusal")
            .await;
        let refused = b.js("return document.getElementById('studio-error').textContent").await;
        let bad = dir.path().join("bad.ron");
        std::fs::write(&bad, text.replacen("width_mm: 40.0", "width_mm: -5.0", 1)).expect("write");
        let o = cuff(&["run", s(&bad), "--out", s(&dir.path().join("bad"))]);
        assert_eq!(o.status.code(), Some(2));
        let stderr = String::from_utf8_lossy(&o.stderr);
        let validator = stderr.trim().trim_start_matches("error: ");
        // the same words, about the file the studio was opened on
        assert_eq!(
            refused.as_str().expect("text"),
            validator.replace(s(&bad), s(&scene)),
            "the page's refusal and the validator's message differ"
        );

        // a 10 mm wider distal cuff: Fast at once, then the scene's fidelity, the old state beside
        let t_change = Instant::now();
        set_control(&b, "cuff.0.width_mm", "50").await;
        b.until(&done(2), 120, "the re-solve").await;
        let t_resolve = t_change.elapsed();
        let wider: f64 = serde_json::from_value(b.js(PEAK_NOW).await).expect("a peak");
        let before: f64 = serde_json::from_value(
            b.js("return Number(document.getElementById('studio-previous').dataset.peakKpa)").await,
        )
        .expect("the previous peak");
        assert_eq!(before, first, "the previous state is the one before the change");
        assert_ne!(wider, first, "a wider cuff changed nothing");
        b.assert_no_console_error().await;
        // the picture: the controls' last row and the two states' limbs beside each other
        b.js("const r = document.querySelector('#studio-current canvas').getBoundingClientRect(); window.scrollTo(0, r.top + scrollY - 300); return true").await;
        save_screenshot(&b.c().screenshot().await.expect("a screenshot"), "studio.png");
        b.js("window.scrollTo(0, 0); return true").await;

        // a second tab has its own session: its change does not reach the first
        let first_tab = b.c().window().await.expect("this tab");
        let tab = b.c().new_window(true).await.expect("a second tab");
        b.c().switch_to_window(tab.handle).await.expect("switch");
        b.c().goto(&url).await.expect("the studio again");
        b.until(&done(1), 120, "the second tab's solve").await;
        let own: f64 = serde_json::from_value(b.js(PEAK_NOW).await).expect("a peak");
        assert_eq!(own, first, "a new tab starts from the file, not from the other tab");
        set_control(&b, "strap.0.tension_n", "30").await;
        b.c().close_window().await.expect("close the second tab");
        b.c().switch_to_window(first_tab).await.expect("back");
        let still: f64 = serde_json::from_value(b.js(PEAK_NOW).await).expect("a peak");
        assert_eq!(still, wider);

        // save: a new file beside the original, which stays as it was
        b.js("document.getElementById('studio-save').click(); return true").await;
        b.until("return !!document.getElementById('studio-saved').dataset.path", 20, "the save")
            .await;
        assert_eq!(std::fs::read_to_string(&scene).expect("the original"), text);
        let saved = dir.path().join("h3-shank.studio.ron");
        assert!(saved.is_file());
        let o = cuff(&["run", s(&saved), "--out", s(&dir.path().join("saved")), "--no-pictures", "--no-report"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let from_saved = summary_peak_kpa(&json(&dir.path().join("saved/summary.json")));
        assert_eq!(from_saved, wider, "cuff run of the saved scene differs from the page");
        // the same edit made in the file by hand
        let edited = dir.path().join("edited.ron");
        std::fs::write(&edited, text.replacen("width_mm: 40.0", "width_mm: 50.0", 1)).expect("write");
        let o = cuff(&["run", s(&edited), "--out", s(&dir.path().join("edited")), "--no-pictures", "--no-report"]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let from_edit = summary_peak_kpa(&json(&dir.path().join("edited/summary.json")));
        assert_eq!(from_edit, wider, "editing the file gives another peak than the page");
        println!("studio: a change re-solved (Fast, then the scene's fidelity) in {:.1} s", t_resolve.as_secs_f64());
        // Ctrl-C with the page still open
        interrupt(&mut studio, out);
        b.stop().await;
    });
    println!("studio browser test: {:.1} s", t0.elapsed().as_secs_f64());
}

/// A small scene at Fast: its page solves in a moment.
const SMALL: &str = r#"Scene(
    name: "studio close test",
    limb: Limb(length_mm: 300.0, sections: [(axial_mm: 0.0, radius_mm: 50.0)]),
    cuffs: [Cuff(name: "c", axial_mm: 150.0, width_mm: 40.0, shell_radius_mm: 65.0,
                 wrap_angle_deg: 120.0, facing_angle_deg: 180.0,
                 foam: [(material: "EVA", thickness_mm: 5.0)])],
    straps: [Strap(cuff: "c", width_mm: 40.0, tension_n: 39.2)],
    fidelity: Fast,
)"#;

#[test]
fn closing_the_last_tab_stops_the_studio_and_other_hosts_are_refused() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    if skipped() {
        return;
    }
    let t0 = Instant::now();
    let dir = tempfile::tempdir().expect("tempdir");
    let scene = dir.path().join("small.ron");
    std::fs::write(&scene, SMALL).expect("write the scene");
    let (mut studio, url, mut out) = start_studio(&scene);
    // a request naming another host (a page of another site, a rebinding DNS name) is refused
    let port = url
        .trim_end_matches('/')
        .rsplit(':')
        .next()
        .expect("a port");
    let mut tcp = std::net::TcpStream::connect(format!("127.0.0.1:{port}")).expect("connects");
    std::io::Write::write_all(
        &mut tcp,
        b"GET / HTTP/1.1\r\nHost: evil.example:80\r\nConnection: close\r\n\r\n",
    )
    .expect("send");
    let mut answer = String::new();
    std::io::Read::read_to_string(&mut tcp, &mut answer).expect("an answer");
    assert!(answer.starts_with("HTTP/1.1 403"), "{answer}");
    rt().block_on(async {
        let b = Browser::start().await;
        b.c().goto(&url).await.expect("the studio page");
        b.until(
            "const s = document.getElementById('studio-status'); return !!s && s.dataset.stage === 'done'",
            60,
            "the solve",
        )
        .await;
        b.assert_no_console_error().await;
        // leaving the page closes its session; with none left the server stops
        b.c().goto("about:blank").await.expect("leave the page");
        let t_leave = Instant::now();
        let status = loop {
            if let Some(st) = studio.try_wait().expect("wait") {
                break st;
            }
            assert!(t_leave.elapsed() < Duration::from_secs(15), "the studio outlived its last tab");
            tokio::time::sleep(Duration::from_millis(100)).await;
        };
        assert!(status.success(), "the studio ended with {status}");
        b.stop().await;
    });
    let mut rest = String::new();
    std::io::Read::read_to_string(&mut out, &mut rest).expect("its output");
    assert!(rest.contains("cuff studio: stopped"), "{rest}");
    println!("studio close test: {:.1} s", t0.elapsed().as_secs_f64());
}

/// A page opened from disk has drawn itself (its script ran to the end) without an error, with
/// `canvases` 3-D views.
async fn opens_cleanly(b: &Browser, page: &Path, canvases: usize) {
    b.c()
        .goto(&format!("file://{}", page.display()))
        .await
        .expect("the page opens");
    b.until(
        "return document.body.dataset.ready === 'true'",
        30,
        "the page",
    )
    .await;
    b.assert_no_console_error().await;
    let n = b.js("return cuffReport.viewers.length").await;
    assert_eq!(n, json!(canvases), "{}", page.display());
}

#[test]
fn the_optimise_and_population_pages_open_without_error() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    if skipped() {
        return;
    }
    let t0 = Instant::now();
    let dir = tempfile::tempdir().expect("tempdir");
    let opt = dir.path().join("opt");
    let space = designs("h3-shank-space.ron");
    let o = cuff(&[
        "optimise",
        s(&space),
        "--out",
        s(&opt),
        "--max-evals",
        "28",
        "--no-pictures",
    ]);
    assert!(
        matches!(o.status.code(), Some(0 | 1)),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // the shipped population, 3 limbs, its scans found where it lies
    let text = std::fs::read_to_string(designs("shank-population.ron")).expect("shipped");
    let scans = designs("scans");
    let text: Vec<String> = text
        .lines()
        .filter(|l| !l.trim_start().starts_with("robust_limbs:"))
        .map(|l| {
            if l.trim_start().starts_with("limbs:") {
                "    limbs: 3,".to_string()
            } else {
                l.replace("\"scans/", &format!("\"{}/", s(&scans)))
            }
        })
        .collect();
    let pop_file = dir.path().join("pop.ron");
    std::fs::write(&pop_file, text.join("\n")).expect("write the population");
    let pop = dir.path().join("pop");
    let design = designs("h3-shank.ron");
    let o = cuff(&[
        "population",
        s(&design),
        s(&pop_file),
        "--fidelity",
        "Fast",
        "--no-pictures",
        "--out",
        s(&pop),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    rt().block_on(async {
        let b = Browser::start().await;
        opens_cleanly(&b, &opt.join("report.html"), 2).await;
        opens_cleanly(&b, &pop.join("report.html"), 0).await;
        let plots = b
            .js("return document.querySelectorAll('svg.plot').length")
            .await;
        assert!(plots.as_u64() >= Some(1), "no distribution drawn");
        b.stop().await;
    });
    println!(
        "optimise and population pages: {:.1} s",
        t0.elapsed().as_secs_f64()
    );
}
