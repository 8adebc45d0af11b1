//! `regmap gallery` end to end, checked in a real browser: a small gallery (genus-0 and genus-1
//! prints with the preview profile, one map tried and not realized) opened from file:// in
//! headless Chromium, driven by chromedriver (W3C WebDriver over plain HTTP). Screenshots go to
//! output/gallery-test/.

use serde_json::{Value, json};
use std::io::{Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const CHROMIUM: &str = "/usr/bin/chromium";
const ELEMENT: &str = "element-6066-11e4-a52e-4f735466cecf";

use crate::common::regmap;

/// The browser and its driver; the test is ignored by default, and once asked for, missing ones
/// fail it, since CI (.ci/run) installs them.
fn browser() -> PathBuf {
    assert!(
        Path::new(CHROMIUM).is_file(),
        "{CHROMIUM} not found: install Chromium to run the gallery's browser test \
         (apt-get install -y chromium chromium-driver; .ci/run does this)"
    );
    let driver = ["/usr/bin/chromedriver", "/usr/lib/chromium/chromedriver"]
        .into_iter()
        .map(PathBuf::from)
        .find(|p| p.is_file());
    driver.expect(
        "chromedriver not found: install it to run the gallery's browser test \
         (apt-get install -y chromium-driver; .ci/run does this)",
    )
}

/// chromedriver on a free local port, stopped when dropped.
struct Driver {
    child: Child,
    port: u16,
}

impl Driver {
    fn start(binary: &Path) -> Driver {
        let port = TcpListener::bind("127.0.0.1:0")
            .unwrap()
            .local_addr()
            .unwrap()
            .port();
        let child = Command::new(binary)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start {}: {e}", binary.display()));
        let driver = Driver { child, port };
        let started = Instant::now();
        while TcpStream::connect(("127.0.0.1", port)).is_err() {
            assert!(
                started.elapsed() < Duration::from_secs(30),
                "chromedriver did not listen on port {port} within 30 s"
            );
            std::thread::sleep(Duration::from_millis(100));
        }
        driver
    }

    /// One WebDriver command: the `value` of the JSON answer; an error answer fails the test.
    fn call(&self, method: &str, path: &str, body: Option<Value>) -> Value {
        let body = body.map(|b| b.to_string()).unwrap_or_default();
        let mut stream = TcpStream::connect(("127.0.0.1", self.port)).unwrap();
        stream
            .set_read_timeout(Some(Duration::from_secs(120)))
            .unwrap();
        write!(
            stream,
            "{method} {path} HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nContent-Type: application/json\r\n\
             Content-Length: {}\r\nConnection: close\r\n\r\n{body}",
            self.port,
            body.len()
        )
        .unwrap();
        // chromedriver keeps the connection open: read the head, then Content-Length bytes.
        let mut answer = Vec::new();
        let mut byte = [0u8; 1];
        while !answer.ends_with(b"\r\n\r\n") {
            let n = stream.read(&mut byte).unwrap();
            assert!(
                n == 1,
                "{method} {path}: connection closed before the answer's head"
            );
            answer.push(byte[0]);
        }
        let head = String::from_utf8_lossy(&answer).to_ascii_lowercase();
        let payload =
            if let Some(length) = head.lines().find_map(|l| l.strip_prefix("content-length:")) {
                let mut body = vec![0u8; length.trim().parse().unwrap()];
                stream.read_exact(&mut body).unwrap();
                String::from_utf8(body).unwrap()
            } else {
                let mut rest = String::new();
                stream.read_to_string(&mut rest).unwrap();
                rest
            };
        let value: Value = serde_json::from_str(&payload)
            .unwrap_or_else(|e| panic!("{method} {path}: not JSON ({e}): {payload}"));
        let value = value["value"].clone();
        assert!(
            value.get("error").is_none(),
            "{method} {path} failed: {value}"
        );
        value
    }
}

impl Drop for Driver {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn decode_base64(text: &str) -> Vec<u8> {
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
        for i in 0..chunk.len() - 1 {
            out.push((n >> (16 - 8 * i)) as u8);
        }
    }
    out
}

/// A browser session on one driver.
struct Session<'a> {
    driver: &'a Driver,
    id: String,
}

/// The browser quits with its session, also when an assertion fails midway.
impl Drop for Session<'_> {
    fn drop(&mut self) {
        if let Ok(mut stream) = TcpStream::connect(("127.0.0.1", self.driver.port)) {
            let _ = write!(
                stream,
                "DELETE /session/{} HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 0\r\n\r\n",
                self.id
            );
            let _ = stream.set_read_timeout(Some(Duration::from_secs(10)));
            let _ = stream.read(&mut [0u8; 512]);
        }
    }
}

impl Session<'_> {
    fn open(&self, file: &Path) {
        let url = format!("file://{}", file.canonicalize().unwrap().display());
        self.driver.call(
            "POST",
            &format!("/session/{}/url", self.id),
            Some(json!({ "url": url })),
        );
    }

    fn script(&self, script: &str) -> Value {
        self.driver.call(
            "POST",
            &format!("/session/{}/execute/sync", self.id),
            Some(json!({ "script": script, "args": [] })),
        )
    }

    /// Errors the page saw (window.__errors, filled by capture.js) and the browser's SEVERE log.
    fn errors(&self) -> Vec<String> {
        let mut errors: Vec<String> = self
            .script("return window.__errors || ['capture.js did not run'];")
            .as_array()
            .unwrap()
            .iter()
            .map(|e| e.to_string())
            .collect();
        let log = self.driver.call(
            "POST",
            &format!("/session/{}/se/log", self.id),
            Some(json!({ "type": "browser" })),
        );
        for entry in log.as_array().unwrap() {
            if entry["level"] == "SEVERE" {
                errors.push(entry["message"].to_string());
            }
        }
        errors
    }

    /// Every `<img>`: (src, loaded with a non-zero natural width).
    fn images(&self) -> Vec<(String, bool)> {
        let images = self.script(
            "return Array.from(document.images).map(i => [i.src, i.complete && i.naturalWidth > 0]);",
        );
        images
            .as_array()
            .unwrap()
            .iter()
            .map(|i| (i[0].as_str().unwrap().to_string(), i[1].as_bool().unwrap()))
            .collect()
    }

    /// Opens a page and asserts it loaded with no error and `images` images, all loaded.
    fn open_cleanly(&self, page: &Path, images: usize) {
        self.open(page);
        let name = page.display();
        assert_eq!(
            self.errors(),
            Vec::<String>::new(),
            "{name}: console errors"
        );
        let loaded = self.images();
        assert_eq!(loaded.len(), images, "{name}: images {loaded:?}");
        assert!(
            loaded.iter().all(|i| i.1),
            "{name}: images not loaded: {loaded:?}"
        );
    }

    fn screenshot(&self, path: &Path) {
        let png = self
            .driver
            .call("GET", &format!("/session/{}/screenshot", self.id), None);
        let bytes = decode_base64(png.as_str().unwrap());
        assert!(bytes.starts_with(b"\x89PNG"), "screenshot is not a PNG");
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, bytes).unwrap();
    }

    fn visible_rows(&self) -> u64 {
        self.script("return Array.from(document.querySelectorAll('#models tbody tr')).filter(r => !r.hidden && r.offsetParent !== null).length;")
            .as_u64()
            .unwrap()
    }
}

#[test]
#[ignore = "needs Debian's chromium and chromium-driver (apt-get install chromium chromium-driver); .ci/run installs them and runs it"]
fn the_gallery_opens_from_files_in_chromium_with_images_a_3d_view_and_a_working_filter() {
    let driver_binary = browser();
    let dir = std::env::temp_dir().join(format!("regmap-gallery-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let (models, site) = (dir.join("models"), dir.join("site"));
    // A search result that found nothing, as `regmap search` writes it.
    let results = dir.join("results.json");
    std::fs::write(
        &results,
        json!([{ "name": "R2.1", "genus": 2, "p": 3, "q": 8, "realized": false,
                 "target": null, "reason": "no target of genus 2 matched", "seconds": 0.1 }])
        .to_string(),
    )
    .unwrap();
    let out = regmap(&[
        "gallery",
        "--maps",
        "cube",
        "T44-3-0",
        "T44-4-0",
        "--results",
        results.to_str().unwrap(),
        "--models",
        models.to_str().unwrap(),
        "--build",
        "--out",
        site.to_str().unwrap(),
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["models"].as_array().unwrap().len(), 3, "{summary}");
    assert_eq!(summary["unrealized"], json!(["R2.1"]));
    let index = site.join("index.html");
    let cube_page = site.join("models/cube/index.html");
    for f in [
        "model.3mf",
        "model.stl",
        "model.obj",
        "model.glb",
        "report.json",
    ] {
        assert!(site.join("models/cube/files").join(f).is_file(), "{f}");
    }
    let index_html = std::fs::read_to_string(&index).unwrap();
    assert!(index_html.contains("no target of genus 2 matched"));

    let driver = Driver::start(&driver_binary);
    let user_data = dir.join("chromium-profile");
    let args = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--use-angle=swiftshader",
        "--enable-unsafe-swiftshader",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--window-size=1400,1000",
        &format!("--user-data-dir={}", user_data.display()),
    ];
    let capabilities = json!({ "capabilities": { "alwaysMatch": {
        "browserName": "chrome",
        "goog:chromeOptions": { "binary": CHROMIUM, "args": args },
        "goog:loggingPrefs": { "browser": "ALL" },
    }}});
    let created = driver.call("POST", "/session", Some(capabilities));
    let session = Session {
        driver: &driver,
        id: created["sessionId"].as_str().unwrap().to_string(),
    };
    let shots = Path::new(env!("CARGO_MANIFEST_DIR")).join("output/gallery-test");

    // The index: one thumbnail per print.
    session.open_cleanly(&index, 3);
    session.screenshot(&shots.join("index.png"));
    assert_eq!(session.visible_rows(), 3);
    let filter = driver.call(
        "POST",
        &format!("/session/{}/element", session.id),
        Some(json!({ "using": "css selector", "value": "#filter" })),
    );
    let filter = filter[ELEMENT]
        .as_str()
        .unwrap_or_else(|| panic!("no #filter element: {filter}"))
        .to_string();
    driver.call(
        "POST",
        &format!("/session/{}/element/{filter}/value", session.id),
        Some(json!({ "text": "T44-3" })),
    );
    assert_eq!(session.visible_rows(), 1, "the filter T44-3 leaves one row");

    // The cube's page: the plane model and the print preview.
    session.open_cleanly(&cube_page, 2);
    // The 3D view: the share of canvas pixels that are not the white background, and how many
    // distinct colours the drawn model has.
    let drawn = session.script(
        "const c = document.getElementById('view'); if (!c) return null;
         const gl = c.getContext('webgl');
         const px = new Uint8Array(c.width * c.height * 4);
         gl.readPixels(0, 0, c.width, c.height, gl.RGBA, gl.UNSIGNED_BYTE, px);
         let ink = 0; const colours = new Set();
         for (let i = 0; i < px.length; i += 4) {
           if (px[i] < 250 || px[i + 1] < 250 || px[i + 2] < 250) {
             ink++; colours.add((px[i] >> 4) + ',' + (px[i + 1] >> 4) + ',' + (px[i + 2] >> 4));
           }
         }
         return [ink / (c.width * c.height), colours.size, Number(c.dataset.triangles)];",
    );
    assert!(drawn.is_array(), "no 3D canvas on the cube page");
    let (ink, colours, triangles) = (
        drawn[0].as_f64().unwrap(),
        drawn[1].as_u64().unwrap(),
        drawn[2].as_u64().unwrap(),
    );
    assert!(
        ink > 0.05,
        "3D view nearly blank: {ink:.3} of the canvas drawn"
    );
    assert!(
        colours >= 3,
        "3D view shows {colours} colours, expected shaded faces"
    );
    assert!(triangles > 100, "viewer read {triangles} triangles");
    session.screenshot(&shots.join("model.png"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_gallery_with_no_models_and_no_build_is_refused_with_the_way_out() {
    let dir = std::env::temp_dir().join(format!("regmap-gallery-empty-{}", std::process::id()));
    let out = regmap(&[
        "gallery",
        "--models",
        dir.join("none").to_str().unwrap(),
        "--out",
        dir.join("site").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("no model folders in") && stderr.contains("--build"),
        "{stderr}"
    );
    assert!(!dir.join("site").exists(), "nothing written on refusal");
    let bad = regmap(&[
        "gallery",
        "--maps",
        "nosuchmap",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(bad.status.code(), Some(2));
}

/// A chiral map's page carries its plane model, drawn from its darts by the same library policy
/// as `regmap plane` (triangles and colouring from `MapGroups`): the two pictures are the same
/// file, for the map and for its mirror image.
#[test]
fn a_chiral_maps_page_has_the_plane_model_regmap_plane_draws() {
    let dir = std::env::temp_dir().join(format!("regmap-gallery-chiral-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let (models, site) = (dir.join("models"), dir.join("site"));
    for name in ["C7.1", "C7.1~"] {
        let model = regmap(&["model", name, "--out", models.to_str().unwrap()]);
        assert!(
            model.status.success(),
            "{}",
            String::from_utf8_lossy(&model.stderr)
        );
    }
    let out = regmap(&[
        "gallery",
        "--maps",
        "C7.1",
        "C7.1~",
        "--models",
        models.to_str().unwrap(),
        "--out",
        site.to_str().unwrap(),
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: Value = serde_json::from_slice(&out.stdout).unwrap();
    for page in summary["models"].as_array().unwrap() {
        let name = page["name"].as_str().unwrap();
        let folder = Path::new(page["page"].as_str().unwrap()).parent().unwrap();
        let drawn = dir.join(format!("plane-{}.svg", name.replace('~', "-mirror")));
        let plane = regmap(&[
            "plane",
            name,
            "--size",
            "720",
            "-o",
            drawn.to_str().unwrap(),
        ]);
        assert!(
            plane.status.success(),
            "{}",
            String::from_utf8_lossy(&plane.stderr)
        );
        let in_gallery = std::fs::read(folder.join("plane.svg")).expect("a plane picture");
        assert_eq!(in_gallery, std::fs::read(&drawn).unwrap(), "{name}");
        let html = std::fs::read_to_string(folder.join("index.html")).unwrap();
        assert!(
            html.contains("plane.svg") && !html.contains("No plane model"),
            "{name}"
        );
    }
    assert_eq!(summary["models"].as_array().unwrap().len(), 2, "{summary}");
    let _ = std::fs::remove_dir_all(&dir);
}
