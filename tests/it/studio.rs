//! `lrc studio` end to end: the served page in a real headless Chromium,
//! driven through WebDriver (chromedriver), and the API's refusals as
//! plain HTTP requests.
//!
//! The WebDriver client is a few synchronous calls over ureq and
//! serde_json (ARCHITECTURE.md says why not an async client). Without a
//! browser (`/usr/bin/chromium` and `/usr/bin/chromedriver`, or
//! `LRC_CHROMIUM` and `LRC_CHROMEDRIVER`) the browser tests say so loudly
//! and pass; the HTTP tests always run. The browser tests write a
//! screenshot of each view to `target/screenshots/studio-*.png` for a
//! person to look at, and with `LRC_SCREENSHOTS=docs` to `docs/` too (the
//! committed pictures the guide shows), so that a test run leaves the
//! working tree as it was.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::{json, Value};

const MAX_BODY: usize = 1 << 20;

/// A running `lrc studio` on a free port, stopped when dropped.
struct Server {
    child: Child,
    url: String,
}

impl Server {
    fn start(folder: &Path) -> Server {
        let mut child = Command::new(env!("CARGO_BIN_EXE_lrc"))
            .args(["studio", "--port", "0"])
            .arg(folder)
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("lrc studio starts");
        let mut line = String::new();
        BufReader::new(child.stdout.take().expect("piped stdout"))
            .read_line(&mut line)
            .expect("lrc studio prints its address");
        let url = line
            .split_whitespace()
            .find(|w| w.starts_with("http://127.0.0.1:"))
            .unwrap_or_else(|| panic!("no address in {line:?}"))
            .trim_end_matches('/')
            .to_string();
        Server { child, url }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn agent() -> ureq::Agent {
    ureq::AgentBuilder::new()
        .timeout(Duration::from_secs(120))
        .build()
}

/// One request; (status, body as JSON or as a string).
fn request(method: &str, url: &str, body: Option<&[u8]>) -> (u16, Value) {
    let req = agent().request(method, url);
    let result = match body {
        Some(b) => req.set("Content-Type", "application/json").send_bytes(b),
        None => req.call(),
    };
    let response = match result {
        Ok(r) => r,
        Err(ureq::Error::Status(_, r)) => r,
        Err(e) => panic!("{method} {url}: {e}"),
    };
    let status = response.status();
    let text = response.into_string().expect("a text body");
    let value = serde_json::from_str(&text).unwrap_or(Value::String(text));
    (status, value)
}

fn post(url: &str, body: &Value) -> (u16, Value) {
    request("POST", url, Some(body.to_string().as_bytes()))
}

fn temp_folder() -> tempfile::TempDir {
    tempfile::tempdir().expect("a temporary folder")
}

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

fn square() -> Value {
    json!({"floor": true, "modules": [[0, 0], [0, 1], [1, 0], [1, 1]]})
}

/// What is wrong, the URL, the body (`None`: a GET), the status and a
/// part of the message.
type Case<'a> = (&'a str, String, Option<Vec<u8>>, u16, &'a str);

#[test]
fn bad_requests_get_4xx_with_a_message_and_the_server_keeps_serving() {
    let dir = temp_folder();
    std::fs::write(dir.path().join("kept.demo"), "person's file\n").unwrap();
    let server = Server::start(dir.path());
    let api = |p: &str| format!("{}{p}", server.url);
    let demo = json!({"name": "d", "start": square(), "steps": []});
    let cases: Vec<Case> = vec![
        (
            "bad JSON",
            api("/api/demo"),
            Some(b"{not json".to_vec()),
            400,
            "bad JSON",
        ),
        (
            "unknown path",
            api("/api/nothing"),
            Some(b"{}".to_vec()),
            404,
            "unknown path",
        ),
        (
            "unknown page",
            api("/nothing.html"),
            None,
            404,
            "unknown path",
        ),
        ("wrong method", api("/api/demo"), None, 405, "not allowed"),
        (
            "oversized body",
            api("/api/demo"),
            Some(vec![b' '; MAX_BODY + 1]),
            413,
            "over 1048576 bytes",
        ),
        (
            "missing field",
            api("/api/demo"),
            Some(b"{}".to_vec()),
            400,
            "no `demo`",
        ),
        (
            "`..` path",
            api("/api/open"),
            Some(json!({"path": "../kept.demo"}).to_string().into_bytes()),
            403,
            "`..` is refused",
        ),
        (
            "absolute path",
            api("/api/save"),
            Some(
                json!({"path": "/tmp/x.demo", "demo": demo})
                    .to_string()
                    .into_bytes(),
            ),
            403,
            "absolute paths are refused",
        ),
        (
            "overwrite without confirmation",
            api("/api/save"),
            Some(
                json!({"path": "kept.demo", "demo": demo})
                    .to_string()
                    .into_bytes(),
            ),
            409,
            "exists; confirm to overwrite it",
        ),
        (
            "bad world",
            api("/api/moves"),
            Some(
                json!({"world": {"floor": true, "modules": [[0, -1]]}, "at": [0, -1]})
                    .to_string()
                    .into_bytes(),
            ),
            400,
            "under the floor",
        ),
        (
            "bad demonstration name",
            api("/api/demo"),
            Some(
                json!({"demo": {"name": "a b", "start": square()}})
                    .to_string()
                    .into_bytes(),
            ),
            400,
            "a demonstration name is",
        ),
        (
            "unknown controller",
            api("/api/play"),
            Some(
                json!({"controller": "builtin:nothing", "world": square()})
                    .to_string()
                    .into_bytes(),
            ),
            400,
            "unknown built-in controller",
        ),
    ];
    for (what, url, body, status, message) in cases {
        let method = if body.is_some() { "POST" } else { "GET" };
        let (got, value) = request(method, &url, body.as_deref());
        assert_eq!(got, status, "{what}: {value}");
        let error = value["error"].as_str().unwrap_or_default();
        assert!(
            error.contains(message),
            "{what}: {error:?} lacks {message:?}"
        );
        // And the server still answers.
        let (ok, files) = request("GET", &api("/api/files"), None);
        assert_eq!(ok, 200, "{what}: the server stopped serving");
        assert_eq!(files["demos"], json!(["kept.demo"]));
    }
    assert_eq!(
        std::fs::read_to_string(dir.path().join("kept.demo")).unwrap(),
        "person's file\n",
        "a refused save wrote nothing"
    );
    // With the confirmation the save goes through, in canonical form.
    let (got, value) = post(
        &api("/api/save"),
        &json!({"path": "kept.demo", "demo": demo, "overwrite": true}),
    );
    assert_eq!(got, 200, "{value}");
    assert_eq!(
        std::fs::read_to_string(dir.path().join("kept.demo")).unwrap(),
        "demo d\n  start\n    oo\n    oo\n    ==\nend\n"
    );
}

#[test]
fn verify_gives_lrc_verifys_counterexamples_as_moves() {
    let dir = temp_folder();
    std::fs::copy(
        repo("tests/verify/disconnection.lr"),
        dir.path().join("disconnection.lr"),
    )
    .unwrap();
    let server = Server::start(dir.path());
    let world = json!({"floor": true, "modules": [[0, 0], [1, 0], [2, 0], [3, 0]]});
    let (status, v) = post(
        &format!("{}/api/verify", server.url),
        &json!({"controller": "disconnection.lr", "world": world}),
    );
    assert_eq!(status, 200, "{v}");
    assert_eq!(v["clean"], json!(false));
    let first = &v["counterexamples"][0];
    assert_eq!(first["kind"], json!("disconnection"));
    // The moves are the counterexample's trace, the last one disconnecting.
    let trace: Vec<Value> = first["trace"]
        .as_str()
        .unwrap()
        .lines()
        .filter_map(|l| serde_json::from_str::<Value>(l).ok())
        .filter(|l| l.get("step").is_some())
        .collect();
    let steps = first["steps"].as_array().unwrap();
    assert_eq!(steps.len(), trace.len());
    for (s, t) in steps.iter().zip(&trace) {
        assert_eq!(
            (&s["from"], &s["to"], &s["dir"]),
            (&t["from"], &t["to"], &t["dir"])
        );
    }
    assert_eq!(steps.last().unwrap()["disconnects"], json!(true));
    // `lrc verify` finds the same first counterexample.
    let (_, out, _) =
        crate::common::lrc_in(dir.path(), &["verify", "disconnection.lr", "--rect", "1x4"]);
    assert!(out.contains("disconnection"), "{out}");
}

#[test]
fn a_link_out_of_the_folder_is_refused() {
    let dir = temp_folder();
    let outside = temp_folder();
    std::fs::write(outside.path().join("secret.demo"), "x\n").unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(outside.path(), dir.path().join("out")).unwrap();
    let server = Server::start(dir.path());
    let (got, value) = post(
        &format!("{}/api/open", server.url),
        &json!({"path": "out/secret.demo"}),
    );
    assert_eq!(got, 403, "{value}");
    assert!(value["error"]
        .as_str()
        .unwrap()
        .contains("leads out of the folder"));
}

// ---- the browser ---------------------------------------------------------

const ELEMENT: &str = "element-6066-11e4-a52e-4f735466cecf";

/// A chromedriver and one headless Chromium session, ended when dropped.
struct Browser {
    driver: Child,
    base: String,
    _profile: tempfile::TempDir,
}

fn tool(env: &str, default: &str) -> Option<PathBuf> {
    let path = std::env::var_os(env).map_or_else(|| PathBuf::from(default), PathBuf::from);
    path.is_file().then_some(path)
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port")
}

impl Browser {
    /// A browser, or `None` (said loudly) when none can be had.
    fn start() -> Option<Browser> {
        let (Some(chromium), Some(chromedriver)) = (
            tool("LRC_CHROMIUM", "/usr/bin/chromium"),
            tool("LRC_CHROMEDRIVER", "/usr/bin/chromedriver"),
        ) else {
            eprintln!("!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!");
            eprintln!("!!! tests/it/studio.rs: SKIPPED a browser test: no /usr/bin/chromium");
            eprintln!("!!! and /usr/bin/chromedriver (Debian: apt-get install chromium");
            eprintln!("!!! chromium-driver; or set LRC_CHROMIUM and LRC_CHROMEDRIVER)");
            eprintln!("!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!!");
            return None;
        };
        let port = free_port();
        let driver = Command::new(chromedriver)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("chromedriver starts");
        let root = format!("http://127.0.0.1:{port}");
        let deadline = Instant::now() + Duration::from_secs(30);
        while agent().get(&format!("{root}/status")).call().is_err() {
            assert!(Instant::now() < deadline, "chromedriver did not come up");
            std::thread::sleep(Duration::from_millis(100));
        }
        let profile = temp_folder();
        let args = [
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-dev-shm-usage",
            "--window-size=1400,1000",
            &format!("--user-data-dir={}", profile.path().display()),
        ];
        let caps = json!({"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {"binary": chromium, "args": args},
        }}});
        let (status, v) = post(&format!("{root}/session"), &caps);
        assert_eq!(status, 200, "a WebDriver session: {v}");
        let id = v["value"]["sessionId"].as_str().expect("a session id");
        Some(Browser {
            driver,
            base: format!("{root}/session/{id}"),
            _profile: profile,
        })
    }

    fn call(&self, method: &str, path: &str, body: Option<Value>) -> Value {
        let url = format!("{}{path}", self.base);
        let bytes = body.map(|b| b.to_string().into_bytes());
        let (status, v) = request(method, &url, bytes.as_deref());
        assert_eq!(status, 200, "{method} {path}: {v}");
        v["value"].clone()
    }

    fn goto(&self, url: &str) {
        self.call("POST", "/url", Some(json!({ "url": url })));
        self.wait("return document.body && document.body.dataset.ready === '1'");
    }

    fn find(&self, css: &str) -> String {
        let v = self.call(
            "POST",
            "/element",
            Some(json!({"using": "css selector", "value": css})),
        );
        v[ELEMENT].as_str().expect("an element").to_string()
    }

    /// Clicks the element `css` finds, then waits for the page's requests.
    fn click(&self, css: &str) {
        self.click_only(css);
        self.idle();
    }

    /// Clicks without waiting (the click opens a dialog, which blocks the
    /// page's scripts until it is answered).
    fn click_only(&self, css: &str) {
        let el = self.find(css);
        self.call("POST", &format!("/element/{el}/click"), Some(json!({})));
    }

    /// Clicks the cell (x, y) of a board: the topmost thing drawn there
    /// (the last in document order: a target, a module, the empty cell).
    fn click_cell(&self, board: &str, x: i32, y: i32) {
        let found = self.call(
            "POST",
            "/elements",
            Some(json!({"using": "css selector", "value": format!("#{board} rect[data-x='{x}'][data-y='{y}']")})),
        );
        let el = found
            .as_array()
            .and_then(|a| a.last())
            .and_then(|e| e[ELEMENT].as_str())
            .unwrap_or_else(|| panic!("no cell ({x}, {y}) on #{board}"))
            .to_string();
        self.call("POST", &format!("/element/{el}/click"), Some(json!({})));
        self.idle();
    }

    fn type_into(&self, css: &str, text: &str) {
        let el = self.find(css);
        self.call("POST", &format!("/element/{el}/clear"), Some(json!({})));
        self.call(
            "POST",
            &format!("/element/{el}/value"),
            Some(json!({ "text": text })),
        );
        self.idle();
    }

    fn script(&self, script: &str) -> Value {
        self.call(
            "POST",
            "/execute/sync",
            Some(json!({"script": script, "args": []})),
        )
    }

    fn wait(&self, script: &str) {
        let deadline = Instant::now() + Duration::from_secs(60);
        while self.script(script) != json!(true) {
            assert!(Instant::now() < deadline, "the page never got to: {script}");
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Waits until the page has no request in flight.
    fn idle(&self) {
        self.wait("return window.studioIdle ? window.studioIdle() : false");
    }

    fn text(&self, id: &str) -> String {
        self.script(&format!(
            "return document.getElementById('{id}').textContent"
        ))
        .as_str()
        .unwrap_or_default()
        .to_string()
    }

    /// Accepts the dialog the page opens (waiting for it to open).
    fn accept_alert(&self) {
        let deadline = Instant::now() + Duration::from_secs(60);
        loop {
            let url = format!("{}/alert/accept", self.base);
            let (status, v) = request("POST", &url, Some(b"{}"));
            if status == 200 {
                break;
            }
            assert!(Instant::now() < deadline, "no dialog opened: {v}");
            std::thread::sleep(Duration::from_millis(20));
        }
        self.idle();
    }

    /// A PNG of the page, written to `target/screenshots/NAME` and, with
    /// `LRC_SCREENSHOTS=docs`, to `docs/NAME`.
    fn screenshot(&self, name: &str) {
        let v = self.call("GET", "/screenshot", None);
        let png = base64_decode(v.as_str().expect("base64 text"));
        assert!(png.starts_with(b"\x89PNG"), "a PNG");
        let shots = repo("target").join("screenshots");
        std::fs::create_dir_all(&shots).expect("target/ is writable");
        std::fs::write(shots.join(name), &png).expect("target/screenshots is writable");
        if std::env::var_os("LRC_SCREENSHOTS").is_some_and(|v| v == "docs") {
            std::fs::write(repo("docs").join(name), png).expect("docs/ is writable");
        }
    }

    /// The modules drawn on a board, sorted.
    fn modules(&self, board: &str) -> Vec<(i32, i32)> {
        let v = self.script(&format!(
            "return [...document.querySelectorAll('#{board} rect.module')].map(r => [+r.dataset.x, +r.dataset.y])"
        ));
        let mut out: Vec<(i32, i32)> = v
            .as_array()
            .expect("an array")
            .iter()
            .map(|p| (p[0].as_i64().unwrap() as i32, p[1].as_i64().unwrap() as i32))
            .collect();
        out.sort();
        out
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = agent().delete(&self.base).call();
        let _ = self.driver.kill();
        let _ = self.driver.wait();
    }
}

fn base64_decode(text: &str) -> Vec<u8> {
    let value = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        b'/' => 63,
        _ => panic!("not base64: {c}"),
    };
    let digits: Vec<u8> = text
        .bytes()
        .filter(|c| !c.is_ascii_whitespace() && *c != b'=')
        .map(value)
        .collect();
    let mut out = Vec::with_capacity(digits.len() * 3 / 4);
    for chunk in digits.chunks(4) {
        let n = chunk
            .iter()
            .enumerate()
            .fold(0u32, |n, (i, &d)| n | (d as u32) << (18 - 6 * i));
        let bytes = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
        out.extend_from_slice(&bytes[..chunk.len() - 1]);
    }
    out
}

/// The east-3x3 cycle of `demos/east-small.demo`, clicked: (module's
/// position, direction), in order.
const EAST_3X3: [((i32, i32), &str); 15] = [
    ((0, 2), "NE"),
    ((1, 3), "E"),
    ((2, 3), "SE"),
    ((3, 2), "S"),
    ((3, 1), "S"),
    ((0, 1), "N"),
    ((0, 2), "NE"),
    ((1, 3), "E"),
    ((2, 3), "SE"),
    ((3, 2), "S"),
    ((0, 0), "N"),
    ((0, 1), "N"),
    ((0, 2), "NE"),
    ((1, 3), "E"),
    ((2, 3), "SE"),
];

fn step(dir: &str) -> (i32, i32) {
    match dir {
        "N" => (0, 1),
        "NE" => (1, 1),
        "E" => (1, 0),
        "SE" => (1, -1),
        "S" => (0, -1),
        "SW" => (-1, -1),
        "W" => (-1, 0),
        _ => (-1, 1),
    }
}

/// The same demonstration typed by hand (not in canonical form: other
/// indentation, comments, one at the end of a line).
const EAST_3X3_BY_HAND: &str = "// The west column climbs over and down the east side.
demo east-3x3
 start
  Aoo
  Boo
  Coo
  ===
 A NE
 A E   // along the top
 A SE
 A S
 A S
 check
  .oo.
  Boo.
  CooA
  ====
 B N
 B NE
 B E
 B SE
 B S
 C N
 C N
 C NE
 C E
 C SE
 cycle
end
";

#[test]
fn a_cycle_demonstrated_by_clicking_is_saved_as_lrc_demos_fmt_writes_it_by_hand() {
    let Some(browser) = Browser::start() else {
        return;
    };
    let dir = temp_folder();
    let server = Server::start(dir.path());
    browser.goto(&format!("{}/", server.url));
    // A 3×3 world drawn cell by cell.
    browser.click("#clear");
    assert_eq!(browser.modules("board").len(), 0);
    browser.click("#mode-module");
    for x in 0..3 {
        for y in 0..3 {
            browser.click_cell("board", x, y);
        }
    }
    browser.click("#mode-demonstrate");
    assert_eq!(browser.modules("board").len(), 9);
    browser.type_into("#demo-name", "east-3x3");
    for (i, &((x, y), dir)) in EAST_3X3.iter().enumerate() {
        browser.click_cell("board", x, y);
        // The legal targets are drawn, the clicked one among them.
        let (dx, dy) = step(dir);
        let targets = browser.script(&format!(
            "return document.querySelectorAll(\"#board rect.target[data-x='{}'][data-y='{}']\").length",
            x + dx,
            y + dy
        ));
        assert_eq!(targets, json!(1), "move {}: {dir} is drawn as legal", i + 1);
        if i == 4 {
            browser.screenshot("studio-demonstrate.png");
        }
        browser.click_cell("board", x + dx, y + dy);
        if i == 4 {
            browser.click("#checkpoint");
        }
        assert!(
            browser.text("status").contains(&if i == 0 {
                "1 move ·".to_string()
            } else {
                format!("{} moves", i + 1)
            }),
            "move {}: {}",
            i + 1,
            browser.text("message")
        );
    }
    browser.click("#cycle");
    // Undo and redo the last move; the text is the same after.
    browser.click("#undo");
    assert!(browser.text("status").contains("14 moves"));
    browser.click("#redo");
    assert!(browser.text("status").contains("15 moves"));
    browser.type_into("#save-path", "east-3x3.demo");
    browser.click("#save");
    assert_eq!(browser.text("message"), "saved east-3x3.demo");
    let saved = std::fs::read_to_string(dir.path().join("east-3x3.demo")).unwrap();

    // The hand-typed file, formatted by lrc, is the same bytes.
    let by_hand = dir.path().join("by-hand.demo");
    std::fs::write(&by_hand, EAST_3X3_BY_HAND).unwrap();
    let (code, formatted, err) =
        crate::common::lrc_in(dir.path(), &["demos", "fmt", "by-hand.demo"]);
    assert_eq!(code, 0, "{err}");
    let without_comments: String = formatted
        .lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .map(|l| format!("{l}\n"))
        .collect();
    assert_eq!(saved, without_comments);
    // It checks, and gives the samples of the hand-typed file.
    let (code, _, err) = crate::common::lrc_in(dir.path(), &["demos", "check", "east-3x3.demo"]);
    assert_eq!(code, 0, "{err}");
    let samples = |f: &str| crate::common::lrc_in(dir.path(), &["samples", f]).1;
    assert_eq!(samples("east-3x3.demo"), samples("by-hand.demo"));
    assert!(!samples("east-3x3.demo").is_empty());
    // Saving again asks first; confirmed, it overwrites.
    browser.click_only("#save");
    browser.accept_alert();
    assert_eq!(browser.text("message"), "saved east-3x3.demo");

    // Opened again, the demonstration steps through to the same end.
    browser.script("document.getElementById('open-file').value = 'east-3x3.demo'");
    browser.click("#open");
    for _ in 0..16 {
        browser.click("#redo");
    }
    let end: Vec<(i32, i32)> = (1..4).flat_map(|x| (0..3).map(move |y| (x, y))).collect();
    assert_eq!(browser.modules("board"), end);
}

#[test]
fn an_illegal_click_is_refused_with_the_reason_lrc_demos_check_gives() {
    let Some(browser) = Browser::start() else {
        return;
    };
    let dir = temp_folder();
    let server = Server::start(dir.path());
    browser.goto(&format!("{}/", server.url));
    // The top west module slides west: nothing beside it to slide on.
    browser.type_into("#demo-name", "illegal");
    browser.click_cell("board", 0, 2);
    browser.click_cell("board", -1, 2);
    let message = browser.text("message");
    browser.screenshot("studio-illegal.png");
    std::fs::write(
        dir.path().join("illegal.demo"),
        "demo illegal\n  start\n    Aoo\n    ooo\n    ooo\n    ===\n  A W\nend\n",
    )
    .unwrap();
    let (code, _, err) = crate::common::lrc_in(dir.path(), &["demos", "check", "illegal.demo"]);
    assert_eq!(code, 2);
    assert_eq!(
        message,
        "move 1 `A W` is illegal: no substrate: a slide needs modules beside both the start and the target cell, on the same side"
    );
    assert!(err.contains(&format!("error: {message}")), "{err}");
    // Nothing was recorded.
    assert!(browser.text("status").contains("0 moves"));
}

/// The positions after each move of a `lrc sim --trace` trace.
fn trace_positions(trace: &str) -> Vec<Vec<(i32, i32)>> {
    let mut lines = trace.lines();
    let header: Value = serde_json::from_str(lines.next().unwrap()).unwrap();
    let mut world: Vec<(i32, i32)> = header["modules"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_i64().unwrap() as i32, p[1].as_i64().unwrap() as i32))
        .collect();
    let mut out = vec![];
    for line in lines {
        let v: Value = serde_json::from_str(line).unwrap();
        if v.get("step").is_none() || v.get("disconnects").is_some() {
            continue;
        }
        let xy = |k: &str| {
            (
                v[k][0].as_i64().unwrap() as i32,
                v[k][1].as_i64().unwrap() as i32,
            )
        };
        let i = world.iter().position(|&p| p == xy("from")).unwrap();
        world[i] = xy("to");
        let mut sorted = world.clone();
        sorted.sort();
        out.push(sorted);
    }
    out
}

#[test]
fn an_episode_played_in_the_page_moves_as_lrc_sim_trace_says() {
    let Some(browser) = Browser::start() else {
        return;
    };
    let dir = temp_folder();
    std::fs::copy(repo("rules/eastward.lr"), dir.path().join("eastward.lr")).unwrap();
    let server = Server::start(dir.path());
    browser.goto(&format!("{}/", server.url));
    browser.click("#tab-gait");
    browser.click("#controller option[value='eastward.lr']");
    browser.click("#scheduler option[value='random']");
    browser.type_into("#seed", "3");
    browser.click("#run");
    let trace = dir.path().join("t.jsonl");
    let (_, _, err) = crate::common::lrc_in(
        dir.path(),
        &[
            "sim",
            "eastward.lr",
            "--rect",
            "3x3",
            "--scheduler",
            "random",
            "--seed",
            "3",
            "--trace",
            "t.jsonl",
        ],
    );
    let want =
        trace_positions(&std::fs::read_to_string(&trace).unwrap_or_else(|_| panic!("{err}")));
    assert!(want.len() > 10, "a real episode: {} moves", want.len());
    for (i, positions) in want.iter().enumerate() {
        browser.click("#gait-step");
        assert_eq!(
            &browser.modules("gait-board"),
            positions,
            "after move {}",
            i + 1
        );
        let rule = browser.text("gait-rule");
        assert!(
            !rule.is_empty() && rule != "–",
            "move {}: the rule is named",
            i + 1
        );
        if i == 6 {
            browser.screenshot("studio-gait.png");
        }
    }
    assert!(browser.text("gait-status").contains("success"));
}

// ---- teaching ------------------------------------------------------------

/// A browser on a studio serving `dir`, its page loaded (`None`, said
/// loudly, without a browser).
fn page(dir: &Path) -> Option<(Browser, Server)> {
    let browser = Browser::start()?;
    let server = Server::start(dir);
    browser.goto(&format!("{}/", server.url));
    Some((browser, server))
}

/// A studio folder holding people's three flat files under `demos/`.
fn teach_folder() -> tempfile::TempDir {
    let dir = temp_folder();
    std::fs::create_dir(dir.path().join("demos")).unwrap();
    for f in ["east-4x4.demo", "east-narrow.demo", "east-small.demo"] {
        std::fs::copy(repo("demos").join(f), dir.path().join("demos").join(f)).unwrap();
    }
    dir
}

#[test]
fn bad_teach_requests_get_4xx_and_the_server_keeps_serving() {
    let dir = teach_folder();
    std::fs::create_dir(dir.path().join("demos/answers")).unwrap();
    std::fs::write(dir.path().join("demos/answers/round-01.demo"), "kept\n").unwrap();
    let server = Server::start(dir.path());
    let api = |p: &str| format!("{}{p}", server.url);
    let questions = api("/api/teach/questions");
    let answer = api("/api/teach/answer");
    // The top west module of a 3×3 square: W has nothing to slide on.
    let world =
        json!({"floor": true, "modules": [[0,0],[0,1],[0,2],[1,0],[1,1],[1,2],[2,0],[2,1],[2,2]]});
    let one = |label: &str| json!([{"world": world, "at": [0, 2], "label": label}]);
    let cases: Vec<(&str, &String, Value, u16, &str)> = vec![
        ("no folder", &questions, json!({}), 400, "no `folder`"),
        (
            "`..`",
            &questions,
            json!({"folder": "../x"}),
            403,
            "`..` is refused",
        ),
        (
            "not a folder",
            &questions,
            json!({"folder": "nothing"}),
            400,
            "is not a folder",
        ),
        (
            "bad rectangles",
            &questions,
            json!({"folder": "demos", "rect": "big"}),
            400,
            "`rect`",
        ),
        (
            "no questions",
            &questions,
            json!({"folder": "demos", "per_round": 0}),
            400,
            "`per_round`",
        ),
        (
            "too many episodes",
            &questions,
            json!({"folder": "demos", "rect": "2..8x2..8", "seeds": 100}),
            400,
            "at most 1000",
        ),
        (
            "no answers",
            &answer,
            json!({"folder": "demos", "round": 2, "answers": []}),
            400,
            "`answers`",
        ),
        (
            "round 0",
            &answer,
            json!({"folder": "demos", "round": 0, "answers": one("STAY")}),
            400,
            "`round`",
        ),
        (
            "not a direction",
            &answer,
            json!({"folder": "demos", "round": 2, "answers": one("UP")}),
            400,
            "`UP` is not a direction",
        ),
        (
            "an illegal answer",
            &answer,
            json!({"folder": "demos", "round": 2, "answers": one("W")}),
            400,
            "answer 1: move 1 `A W` is illegal: no substrate",
        ),
        (
            "no module there",
            &answer,
            json!({"folder": "demos", "round": 2, "answers": [{"world": world, "at": [5, 5], "label": "STAY"}]}),
            400,
            "no module at",
        ),
        (
            "a round's file exists",
            &answer,
            json!({"folder": "demos", "round": 1, "answers": one("STAY")}),
            409,
            "exists; confirm to overwrite it",
        ),
    ];
    for (what, url, body, status, message) in cases {
        let (got, value) = post(url, &body);
        assert_eq!(got, status, "{what}: {value}");
        let error = value["error"].as_str().unwrap_or_default();
        assert!(
            error.contains(message),
            "{what}: {error:?} lacks {message:?}"
        );
        let (ok, _) = request("GET", &api("/api/files"), None);
        assert_eq!(ok, 200, "{what}: the server stopped serving");
    }
    assert_eq!(
        std::fs::read_to_string(dir.path().join("demos/answers/round-01.demo")).unwrap(),
        "kept\n",
        "a refused answer wrote nothing"
    );
    assert!(!dir.path().join("demos/answers/round-02.demo").exists());
}

#[test]
fn three_teach_questions_answered_by_clicking_are_written_as_peoples_demonstrations() {
    let dir = teach_folder();
    let Some((browser, _server)) = page(dir.path()) else {
        return;
    };
    browser.click("#tab-teach");
    browser.type_into("#teach-per-round", "3");
    browser.click("#teach-ask");
    assert!(
        browser
            .text("teach-status")
            .starts_with("round 1 · answers given 0 · sequential "),
        "{}",
        browser.text("teach-status")
    );
    let questions = browser.script("return S.teach.questions");
    let questions = questions.as_array().expect("questions");
    assert_eq!(questions.len(), 3, "three questions a round");
    let mut expected = Vec::new();
    for (k, q) in questions.iter().enumerate() {
        let world = &q["world"];
        let occupied = |to: &Value| world["modules"].as_array().unwrap().contains(to);
        let choices = q["choices"].as_array().unwrap();
        // An illegal target on an empty cell is refused with its reason.
        if let Some(bad) = choices
            .iter()
            .find(|c| c["legal"] == json!(false) && !c["to"].is_null() && !occupied(&c["to"]))
        {
            let to = &bad["to"];
            browser.click_cell(
                "teach-board",
                to[0].as_i64().unwrap() as i32,
                to[1].as_i64().unwrap() as i32,
            );
            assert_eq!(
                browser.text("teach-message"),
                bad["reason"].as_str().unwrap()
            );
            assert_eq!(
                browser.script("return S.teach.k"),
                json!(k),
                "a refusal answers nothing"
            );
        }
        // A legal move by clicking its target, else STAY.
        let label = match choices
            .iter()
            .find(|c| c["legal"] == json!(true) && !c["to"].is_null())
        {
            Some(c) => {
                let to = &c["to"];
                browser.click_cell(
                    "teach-board",
                    to[0].as_i64().unwrap() as i32,
                    to[1].as_i64().unwrap() as i32,
                );
                c["label"].as_str().unwrap().to_string()
            }
            None => {
                browser.click("#teach-stay");
                "STAY".to_string()
            }
        };
        expected.push(label);
        if k == 1 {
            browser.screenshot("studio-teach.png");
        }
    }
    // The third answer wrote the round and compiled again.
    browser.wait("return S.teach && S.teach.round === 2");
    browser.idle();
    assert!(
        browser
            .text("teach-status")
            .starts_with("round 2 · answers given 3 · "),
        "{}",
        browser.text("teach-status")
    );
    let text = std::fs::read_to_string(dir.path().join("demos/answers/round-01.demo")).unwrap();
    assert!(
        text.contains("\nasked by lrc teach --ask\n  round 1\n  command lrc studio (teach view)\n"),
        "{text}"
    );
    assert!(!text.contains("taught by"));
    let decided: Vec<String> = text
        .lines()
        .filter_map(|l| l.trim().strip_prefix("A decides "))
        .map(str::to_string)
        .collect();
    assert_eq!(decided, expected);
    // Each answer's start is its question's world (redrawn from x = 0).
    let (code, fmt, err) =
        crate::common::lrc_in(dir.path(), &["demos", "fmt", "demos/answers/round-01.demo"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(fmt, text, "the file is in canonical form");
    let (code, report, err) = crate::common::lrc_in(
        dir.path(),
        &["demos", "check", "demos/answers/round-01.demo"],
    );
    assert_eq!(code, 0, "{err}");
    for k in 1..=3 {
        assert!(
            report.contains(&format!(
                "answer-1-{k} (demos/answers/round-01.demo, asked by lrc teach --ask, round 1): moves 0, checkpoints 0, labels 1, conflicts 0"
            )),
            "{report}"
        );
    }
    assert!(report.contains("labels by author: people 3\n"), "{report}");
    // The samples are the asked modules' windows, labelled by the answers.
    let (code, samples, err) = crate::common::lrc_in(
        dir.path(),
        &["samples", "demos/answers/round-01.demo", "--format", "json"],
    );
    assert_eq!(code, 0, "{err}");
    let samples: Value = serde_json::from_str(&samples).expect("JSON samples");
    let got: Vec<(String, Value)> = samples["samples"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            (
                s["label"].as_str().unwrap_or("").to_string(),
                s["window"].clone(),
            )
        })
        .collect();
    let want: Vec<(String, Value)> = questions
        .iter()
        .zip(&expected)
        .map(|(q, l)| (l.clone(), q["window"].clone()))
        .collect();
    assert_eq!(got, want);
}

#[test]
fn the_verify_view_lists_counterexamples_and_steps_through_one() {
    let dir = temp_folder();
    std::fs::copy(
        repo("tests/verify/disconnection.lr"),
        dir.path().join("disconnection.lr"),
    )
    .unwrap();
    let Some((browser, server)) = page(dir.path()) else {
        return;
    };
    // A 1×4 row.
    browser.type_into("#rect-rows", "1");
    browser.type_into("#rect-cols", "4");
    browser.click("#rect");
    browser.click("#tab-verify");
    browser.click("#verify-controller option[value='disconnection.lr']");
    browser.click("#verify");
    let message = browser.text("verify-message");
    assert!(message.ends_with("counterexamples"), "{message}");
    browser.screenshot("studio-verify.png");
    let (status, v) = post(
        &format!("{}/api/verify", server.url),
        &json!({"controller": "disconnection.lr", "world": {"floor": true, "modules": [[0, 0], [1, 0], [2, 0], [3, 0]]}}),
    );
    assert_eq!(status, 200);
    let steps = v["counterexamples"][0]["steps"].as_array().unwrap().clone();
    browser.click("#counterexample-0");
    assert!(browser.text("gait-message").contains("disconnection"));
    for (i, s) in steps.iter().enumerate() {
        browser.click("#gait-step");
        let dir_shown = browser.text("gait-dir");
        assert!(
            dir_shown.starts_with(s["dir"].as_str().unwrap()),
            "step {}: {dir_shown}",
            i + 1
        );
    }
    assert!(browser.text("gait-dir").contains("would disconnect"));
}
