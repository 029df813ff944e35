//! The trace viewer in a real browser: headless Chromium opens pages that `btc view`
//! wrote, the page's own controls are pressed (through the URL fragment that drives
//! them), and what the page then shows is read back from the DOM Chromium dumps.
//!
//! Needs `chromium` (Debian's package; `.ci/run` installs it when missing), or the
//! browser named by `BT_CHROMIUM`; without one, each test is skipped where it would
//! first open a page, with a line saying so, or fails under `BT_REQUIRE_ENGINES`
//! ([`engine`]). The screenshots stay under `target/tmp/`.

#[path = "support/engine.rs"]
mod engine;

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn out_dir() -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("view_browser");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The browser: the one `BT_CHROMIUM` names, else the first of Chromium's names on
/// `PATH`.
fn find_chromium() -> Option<PathBuf> {
    if let Some(path) = std::env::var_os("BT_CHROMIUM") {
        return Some(path.into());
    }
    engine::on_path(&["chromium", "chromium-browser", "google-chrome"])
}

const NO_CHROMIUM: &str =
    "no `chromium`, `chromium-browser` or `google-chrome` on PATH, and BT_CHROMIUM is not set";
const GET_CHROMIUM: &str = "apt install chromium, or run .ci/run";

/// Whether there is a browser for the running test. Every test asks before it opens
/// its first page, and returns when there is none: [`engine::missing`] has then said
/// that it was skipped, or failed it under `BT_REQUIRE_ENGINES`.
fn chromium_here() -> bool {
    let here = find_chromium().is_some();
    if !here {
        engine::missing(NO_CHROMIUM, GET_CHROMIUM);
    }
    here
}

fn chromium() -> PathBuf {
    find_chromium().unwrap_or_else(|| {
        panic!(
            "{NO_CHROMIUM}: a test that opens a page asks `chromium_here()` first, and returns \
             when it is false"
        )
    })
}

/// What Chromium made of a page: the DOM after its scripts ran, and its console lines.
struct Opened {
    dom: String,
    console: Vec<String>,
}

/// Opens `url` in headless Chromium: the DOM once loaded, or a screenshot when asked.
fn open(url: &str, name: &str, screenshot: Option<&Path>) -> Opened {
    let profile = out_dir().join(format!("profile-{name}"));
    let mut command = Command::new(chromium());
    command.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--no-first-run",
        "--enable-logging=stderr",
        "--v=0",
        "--window-size=1200,560",
        "--hide-scrollbars",
    ]);
    command.arg(format!("--user-data-dir={}", profile.display()));
    match screenshot {
        Some(path) => command.arg(format!("--screenshot={}", path.display())),
        None => command.arg("--dump-dom"),
    };
    let output = command.arg(url).output().expect("chromium runs");
    assert!(
        output.status.success(),
        "chromium failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    Opened {
        dom: String::from_utf8_lossy(&output.stdout).into_owned(),
        console: String::from_utf8_lossy(&output.stderr)
            .lines()
            .filter(|line| line.contains(":CONSOLE"))
            .map(str::to_owned)
            .collect(),
    }
}

fn url(page: &Path, fragment: &str) -> String {
    format!(
        "file://{}#{fragment}",
        page.canonicalize().unwrap().display()
    )
}

/// Writes the page for `tree` and `trace` with `btc view`, run from the workspace root
/// so that relative paths are shown as given.
fn view(tree: &Path, trace: &Path, page: &Path) {
    let output = Command::new(env!("CARGO_BIN_EXE_btc"))
        .current_dir(root())
        .arg("view")
        .arg(tree)
        .arg("--trace")
        .arg(trace)
        .arg("-o")
        .arg(page)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
}

/// The opening tag of the element whose attributes include `marker`.
fn tag<'d>(dom: &'d str, marker: &str) -> &'d str {
    let at = dom
        .find(marker)
        .unwrap_or_else(|| panic!("no {marker} in the page"));
    let start = dom[..at].rfind('<').unwrap();
    let end = at + dom[at..].find('>').unwrap();
    &dom[start..=end]
}

/// The text of the element whose opening tag includes `marker`, up to the next tag.
fn text<'d>(dom: &'d str, marker: &str) -> &'d str {
    let at = dom
        .find(marker)
        .unwrap_or_else(|| panic!("no {marker} in the page"));
    let start = at + dom[at..].find('>').unwrap() + 1;
    let end = start + dom[start..].find('<').unwrap();
    &dom[start..end]
}

/// The node with `data-node="id"`: its opening tag, to read its status from.
fn node(dom: &str, id: usize) -> &str {
    tag(dom, &format!("data-node=\"{id}\""))
}

fn no_errors(opened: &Opened) {
    assert!(opened.console.is_empty(), "console: {:#?}", opened.console);
    assert_eq!(
        text(&opened.dom, "id=\"bt-errors\""),
        "",
        "errors shown in the page"
    );
}

#[test]
fn tick_4_of_the_worked_example_shows_the_halt_of_pick_object() {
    let page = out_dir().join("pick_and_place.html");
    view(
        Path::new("examples/trees/pick_and_place.bt"),
        Path::new("examples/trees/pick_and_place.jsonl"),
        &page,
    );
    if !chromium_here() {
        return;
    }
    // Three presses of Next from tick 1, then the same with the arrow key.
    for (name, fragment) in [
        ("buttons", "press=next,next,next"),
        (
            "keys",
            "press=ArrowRight,ArrowRight,last,first,ArrowRight,ArrowRight,ArrowRight",
        ),
    ] {
        let opened = open(&url(&page, fragment), name, None);
        let dom = &opened.dom;
        no_errors(&opened);
        assert_eq!(text(dom, "id=\"bt-tick\""), "4", "{name}");
        assert_eq!(text(dom, "id=\"bt-root\""), "Running", "{name}");
        assert!(tag(dom, "id=\"bt-root\"").contains("st-R"));
        // Node ids in pre-order: 0 sequence, 1 fallback, 2 object_close, 3 approach_object,
        // 4 fallback, 5 object_picked, 6 pick_object, ...
        assert!(
            node(dom, 6).contains("data-status=\"halted\""),
            "{}",
            node(dom, 6)
        );
        assert!(
            node(dom, 3).contains("data-status=\"running\""),
            "{}",
            node(dom, 3)
        );
        assert!(
            node(dom, 3).contains("data-started=\"true\""),
            "{}",
            node(dom, 3)
        );
        assert!(
            node(dom, 2).contains("data-status=\"failure\""),
            "{}",
            node(dom, 2)
        );
        assert!(
            node(dom, 0).contains("data-status=\"running\""),
            "{}",
            node(dom, 0)
        );
        assert!(
            node(dom, 7).contains("data-status=\"not-ticked\""),
            "{}",
            node(dom, 7)
        );
        // The slider moved with the buttons, and the side lists say the same in words.
        assert!(tag(dom, "id=\"bt-slider\"").contains("aria-valuetext=\"tick 4\""));
        assert!(dom.contains("<li>pick_object</li>"), "halted list");
        // Not colour alone: the marks carry the status as a symbol and a word.
        assert!(dom.contains("■ halted"));
    }
    // Hovering pick_object names it, its kind, its arguments and where it is written.
    let opened = open(&url(&page, "press=next,next,next&hover=6"), "hover", None);
    no_errors(&opened);
    let tooltip = &opened.dom[opened.dom.find("id=\"bt-tooltip\"").unwrap()..];
    let tooltip = &tooltip[..tooltip.find("</div></div>").unwrap_or(tooltip.len())];
    assert!(
        tag(&opened.dom, "id=\"bt-tooltip\"").contains("display: block"),
        "{tooltip}"
    );
    for part in [
        "<strong>pick_object</strong> (action)",
        "no arguments",
        "examples/trees/pick_and_place.bt:20:34",
        "this tick: halted",
    ] {
        assert!(tooltip.contains(part), "{part} not in {tooltip}");
    }
    // Tick 5 is different: the page follows the trace, not a fixed picture.
    let opened = open(&url(&page, "tick=5"), "tick5", None);
    no_errors(&opened);
    assert_eq!(text(&opened.dom, "id=\"bt-tick\""), "5");
    assert!(node(&opened.dom, 6).contains("data-status=\"running\""));

    let shot = out_dir().join("pick_and_place_tick4.png");
    let _ = std::fs::remove_file(&shot);
    open(&url(&page, "press=next,next,next"), "shot", Some(&shot));
    let png = std::fs::read(&shot).expect("the screenshot was taken");
    assert!(
        png.starts_with(b"\x89PNG") && png.len() > 10_000,
        "{} bytes",
        png.len()
    );
}

#[test]
fn a_trace_of_another_tree_says_so_in_the_page() {
    let page = out_dir().join("mismatch.html");
    let output = Command::new(env!("CARGO_BIN_EXE_btc"))
        .arg("view")
        .arg(root().join("examples/trees/robust_grasp.bt"))
        .arg("--trace")
        .arg(root().join("examples/trees/pick_and_place.jsonl"))
        .arg("-o")
        .arg(&page)
        .output()
        .unwrap();
    assert!(output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("warning: this trace is not of tree"));
    if !chromium_here() {
        return;
    }
    let opened = open(&url(&page, "press=next"), "mismatch", None);
    no_errors(&opened);
    let message = text(&opened.dom, "id=\"bt-message\"");
    assert!(
        message.starts_with("this trace is not of tree `"),
        "{message}"
    );
    assert!(message.contains("has no such leaf"), "{message}");
    assert!(tag(&opened.dom, "id=\"bt-message\"").contains("shown"));
    assert!(!opened.dom.contains("data-status=\"running\""));
}

/// A script for the fifty pairs: each leaf's statuses for 1,000 ticks, from a fixed
/// pseudo-random sequence, so that the run keeps changing.
fn pairs_script() -> String {
    let mut state: u32 = 12345;
    let mut next = move || {
        state = state.wrapping_mul(1_103_515_245).wrapping_add(12345);
        (state >> 16) % 10
    };
    let mut keys = Vec::new();
    for i in 0..50 {
        let conditions: Vec<&str> = (0..1000)
            .map(|_| if next() < 6 { "\"S\"" } else { "\"F\"" })
            .collect();
        let actions: Vec<&str> = (0..1000)
            .map(|_| match next() {
                0..=4 => "\"R\"",
                5..=8 => "\"S\"",
                _ => "\"F\"",
            })
            .collect();
        keys.push(format!("\"c{i}\": [{}]", conditions.join(",")));
        keys.push(format!("\"a{i}\": [{}]", actions.join(",")));
    }
    format!("{{{}}}", keys.join(",\n"))
}

#[test]
fn a_thousand_ticks_of_fifty_pairs_open_and_step_without_errors() {
    let dir = out_dir();
    let script = dir.join("pairs50.json");
    std::fs::write(&script, pairs_script()).unwrap();
    let tree = root().join("tests/benches/trees/pairs50.bt");
    let page = dir.join("pairs50.html");
    let output = Command::new(env!("CARGO_BIN_EXE_btc"))
        .arg("run")
        .arg(&tree)
        .arg("--script")
        .arg(&script)
        .args(["--ticks", "1000", "--json", "--html"])
        .arg(&page)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let trace = String::from_utf8(output.stdout).unwrap();
    assert_eq!(trace.lines().count(), 1000);
    // `btc view` of the printed trace writes the same page as `btc run --html`.
    let trace_file = dir.join("pairs50.jsonl");
    std::fs::write(&trace_file, &trace).unwrap();
    let viewed = dir.join("pairs50_view.html");
    view(&tree, &trace_file, &viewed);
    assert_eq!(
        std::fs::read_to_string(&viewed).unwrap(),
        std::fs::read_to_string(&page).unwrap()
    );

    if !chromium_here() {
        return;
    }
    let fragment = "tick=500&press=next,next,prev,last,prev,first,play,play,ArrowRight,End,Home,zoom-in,zoom-out,fit";
    let opened = open(&url(&page, fragment), "pairs50", None);
    no_errors(&opened);
    assert_eq!(text(&opened.dom, "id=\"bt-ticks\""), "1000");
    assert_eq!(text(&opened.dom, "id=\"bt-tick\""), "1");
    let stepped = open(
        &url(&page, "tick=500&press=next,next,prev"),
        "pairs50-step",
        None,
    );
    no_errors(&stepped);
    assert_eq!(text(&stepped.dom, "id=\"bt-tick\""), "501");
    let nodes = stepped.dom.matches("class=\"bt-node ").count();
    assert_eq!(
        nodes,
        1 + 50 * 3,
        "a sequence of fifty fallbacks of two leaves"
    );
}

#[test]
fn the_console_check_sees_errors() {
    if !chromium_here() {
        return;
    }
    // The check above can fail: a page with an error in its script is caught.
    let page = out_dir().join("broken.html");
    std::fs::write(
        &page,
        "<html><body><script>notDefined();</script></body></html>",
    )
    .unwrap();
    let opened = open(&url(&page, ""), "broken", None);
    assert_eq!(opened.console.len(), 1, "{:?}", opened.console);
    assert!(opened.console[0].contains("notDefined"));
}

/// The mobile manipulator's mission, whose leaves all live in subtrees: every node of
/// every instance is drawn under its use, with its status in the tick, and a use folds
/// its instance away.
#[test]
fn subtrees_are_drawn_expanded_with_their_statuses_and_fold() {
    let dir = out_dir();
    let script = dir.join("mission.json");
    std::fs::write(
        &script,
        r#"{"battery_ok": ["S", "S", "F"], "holding_object": "F", "at": "F", "path_blocked": "F",
            "navigate_to": ["R", "S", "S"], "scan_shelf": "S", "pick": "S", "drop_object": "S",
            "say": "S", "dock": "S", "charge": "S", "now": "1s"}"#,
    )
    .unwrap();
    let tree = root().join("examples/trees/mobile_manipulator.bt");
    let page = dir.join("mission.html");
    let output = Command::new(env!("CARGO_BIN_EXE_btc"))
        .arg("run")
        .arg(&tree)
        .arg("--script")
        .arg(&script)
        .args(["--ticks", "6", "--html"])
        .arg(&page)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    if !chromium_here() {
        return;
    }
    // Drawn ids, depth first: 3 is the use of FetchTask, 8 its use of GoTo(Place::ShelfA),
    // 17 that instance's navigate_to, 24 the use of GoTo(Place::ShelfB), 31 its
    // path_blocked; 63 the use of Recharge, 79 its repeat(3), 80 the charge under it.
    let status = |dom: &str, id: usize| {
        let tag = node(dom, id);
        let at = tag.find("data-status=\"").unwrap() + "data-status=\"".len();
        tag[at..at + tag[at..].find('"').unwrap()].to_owned()
    };
    let opened = open(&url(&page, "tick=1"), "mission1", None);
    no_errors(&opened);
    let dom = &opened.dom;
    assert_eq!(
        dom.matches("class=\"bt-node ").count(),
        81,
        "every node drawn"
    );
    assert!(node(dom, 3).contains("bt-use"));
    assert_eq!(status(dom, 3), "running");
    assert_eq!(status(dom, 8), "running");
    assert_eq!(status(dom, 17), "running");
    assert!(node(dom, 17).contains("data-started=\"true\""));
    // The other drive was not ticked, though its leaves have the same names.
    assert_eq!(status(dom, 24), "not-ticked");
    assert_eq!(status(dom, 31), "not-ticked");
    assert_eq!(status(dom, 63), "not-ticked");

    // The battery is low in tick 2: the first charge; tick 3 is the second charge, and
    // the repeat goes on; tick 4 is the third, and it is done.
    let opened = open(&url(&page, "tick=3"), "mission3", None);
    no_errors(&opened);
    assert_eq!(status(&opened.dom, 63), "running");
    assert_eq!(status(&opened.dom, 80), "success");
    assert_eq!(status(&opened.dom, 79), "running");
    assert_eq!(status(&opened.dom, 17), "not-ticked");
    let opened = open(&url(&page, "tick=4"), "mission4", None);
    no_errors(&opened);
    assert_eq!(status(&opened.dom, 79), "success");
    assert_eq!(status(&opened.dom, 63), "success");

    // Folding the first drive hides its nodes and edges, and only those.
    let opened = open(&url(&page, "tick=1&fold=8"), "mission-fold", None);
    no_errors(&opened);
    let dom = &opened.dom;
    assert!(
        node(dom, 8).contains("data-folded=\"true\""),
        "{}",
        node(dom, 8)
    );
    assert!(!node(dom, 8).contains("bt-hidden"));
    for id in [9, 17, 20] {
        assert!(node(dom, id).contains("bt-hidden"), "{}", node(dom, id));
        assert!(tag(dom, &format!("data-to=\"{id}\"")).contains("bt-hidden"));
    }
    for id in [3, 21, 24, 31] {
        assert!(!node(dom, id).contains("bt-hidden"), "{}", node(dom, id));
    }
    // Folding it again shows it again.
    let opened = open(&url(&page, "fold=8,8"), "mission-unfold", None);
    no_errors(&opened);
    assert!(!opened.dom.contains(" bt-hidden"), "no element hidden");
    assert!(node(&opened.dom, 8).contains("data-folded=\"false\""));
}

/// What each payload runs if the page ever runs it: a title and an element with an id
/// that the page's own text never holds (the text only has them split in two).
const RUN: &str = "document.title='own'+'ed';document.body.append(Object.assign(document.createElement('p'),{id:'pw'+'ned'}))";

/// Hostile text for every place text from the user reaches the page, with `@` where
/// [`RUN`] goes. None has `"` or `\`, so that each is a string argument as written.
const PAYLOADS: [&str; 22] = [
    "</script><script>@</script>",
    "</SCRIPT ><script>@</script>",
    "<script>@</script>",
    "<img src=x onerror=@>",
    "'><img src=x onerror=@>",
    "<svg onload=@>",
    "--><script>@</script>",
    "<!--",
    "<!--<script>",
    "]]>",
    "\u{2028}\u{2029}",
    "${@}",
    "`;@;`",
    "{{DATA}}",
    "{{SVG}}{{TITLE}}",
    "</title><script>@</script>",
    "<iframe srcdoc='<script>@</script>'>",
    "<a href=javascript:@>a</a>",
    "javascript:@",
    "<style>body{display:none}</style>",
    "&lt;b&gt;&amp;",
    "<b id=bt-bold>bold</b>",
];

fn payloads() -> Vec<String> {
    PAYLOADS.iter().map(|p| p.replace('@', RUN)).collect()
}

/// `text` as Chromium's DOM dump writes a text node.
fn as_dumped(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('\u{a0}', "&nbsp;")
}

/// No payload ran: the page's title is its own, no element a payload adds is there, the
/// console and the page's error box are empty.
fn nothing_ran(opened: &Opened, what: &str) {
    let dom = &opened.dom;
    let title = &dom[dom.find("<title>").unwrap()..dom.find("</title>").unwrap()];
    assert!(!title.contains("owned"), "{what}: {title}");
    assert!(!dom.contains("id=\"pwned\""), "{what}: a payload ran");
    assert!(
        !dom.contains("id=\"bt-bold\""),
        "{what}: a payload made markup"
    );
    assert!(!dom.contains("<iframe"), "{what}: a payload made markup");
    assert!(!dom.contains("<img"), "{what}: a payload made markup");
    no_errors(opened);
}

#[test]
fn hostile_text_everywhere_is_shown_as_text_and_never_run() {
    let payloads = payloads();
    let dir = out_dir().join("hostile");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    // Every payload as a doc comment and as a string argument, all of them joined in the
    // first argument so that one hover shows them together.
    let all = payloads.concat();
    let mut source = String::new();
    for payload in &payloads {
        source.push_str(&format!(
            "/// {}\n",
            payload.replace(['\u{2028}', '\u{2029}'], " ")
        ));
    }
    source.push_str("leaves L {\n");
    for payload in &payloads {
        source.push_str(&format!(
            "    /// {}\n",
            payload.replace(['\u{2028}', '\u{2029}'], " ")
        ));
    }
    source.push_str("    action say(text: &str)\n}\n\n");
    for payload in &payloads {
        source.push_str(&format!(
            "/// {}\n",
            payload.replace(['\u{2028}', '\u{2029}'], " ")
        ));
    }
    source.push_str(&format!(
        "tree T {{\n    sequence {{\n        say(\"{all}\")\n"
    ));
    for payload in &payloads {
        source.push_str(&format!("        say(\"{payload}\")\n"));
    }
    source.push_str("    }\n}\n");
    // A file name holds no `/`: the payloads that can be one.
    let file = format!(
        "<img src=x onerror={RUN}>{{{{DATA}}}}<!--{}.bt",
        "]]>\u{2028}${x}"
    );
    let tree = dir.join(&file);
    std::fs::write(&tree, &source).unwrap();
    // Statuses by node (`nodes`), so that the trace need not spell the labels; `time`
    // and fields the page does not know carry the payloads too.
    let nodes = "S".repeat(payloads.len() + 2);
    let mut trace = String::new();
    for (tick, payload) in payloads.iter().enumerate() {
        trace.push_str(
            &serde_json::json!({
                "tick": tick + 1,
                "status": "S",
                "nodes": nodes,
                "time": payload,
                "extra": payload,
                payload.as_str(): [payload],
            })
            .to_string(),
        );
        trace.push('\n');
    }
    let joined_time = serde_json::json!({"tick": payloads.len() + 1, "status": "S",
        "nodes": nodes, "time": all, "note": {"html": all}});
    trace.push_str(&joined_time.to_string());
    trace.push('\n');
    let trace_path = dir.join("trace.jsonl");
    std::fs::write(&trace_path, &trace).unwrap();
    let page = dir.join("page.html");
    view(&tree, &trace_path, &page);
    // A trace whose leaves are the payloads: the page says it is of another tree, and
    // quotes them.
    let other_path = dir.join("other.jsonl");
    std::fs::write(
        &other_path,
        serde_json::json!({"tick": 1, "status": "S", "ticked": [all]}).to_string() + "\n",
    )
    .unwrap();
    let other = dir.join("other.html");
    view(&tree, &other_path, &other);
    if !chromium_here() {
        return;
    }

    // The marks can be seen: a page that does run the payload shows both.
    let ran = dir.join("ran.html");
    std::fs::write(
        &ran,
        format!("<html><head><title>t</title></head><body><script>{RUN}</script></body></html>"),
    )
    .unwrap();
    let opened = open(&url(&ran, ""), "hostile-ran", None);
    assert!(
        opened.dom.contains("<title>owned</title>"),
        "{}",
        opened.dom
    );
    assert!(opened.dom.contains("id=\"pwned\""), "{}", opened.dom);

    let last = payloads.len() + 1;
    let opened = open(
        &url(&page, &format!("tick={last}&hover=1")),
        "hostile",
        None,
    );
    nothing_ran(&opened, "the joined payloads");
    let dom = &opened.dom;
    assert_eq!(text(dom, "id=\"bt-tick\""), last.to_string());
    assert_eq!(text(dom, "id=\"bt-time\""), as_dumped(&all), "time");
    let tooltip = &dom[dom.find("id=\"bt-tooltip\"").unwrap()..];
    assert!(
        tooltip.contains(&as_dumped(&format!("arguments: \"{all}\""))),
        "the argument is shown as written: {tooltip}"
    );
    assert!(
        tooltip.contains(&as_dumped(&file)),
        "the file name is shown as written: {tooltip}"
    );
    assert!(
        text(dom, "<small").ends_with(&format!("/{}", as_dumped(&file))),
        "the file name under the title"
    );
    assert!(
        node(dom, 1).contains("data-status=\"success\""),
        "{}",
        node(dom, 1)
    );

    // Each payload alone in `time`, at its tick.
    for (tick, payload) in payloads.iter().enumerate().step_by(5) {
        let opened = open(
            &url(&page, &format!("tick={}", tick + 1)),
            "hostile-tick",
            None,
        );
        nothing_ran(&opened, payload);
        assert_eq!(
            text(&opened.dom, "id=\"bt-time\""),
            as_dumped(payload),
            "time"
        );
    }

    let opened = open(&url(&other, "tick=1"), "hostile-other", None);
    nothing_ran(&opened, "a trace of another tree");
    let message = text(&opened.dom, "id=\"bt-message\"");
    assert!(
        message.starts_with("this trace is not of tree `T`"),
        "{message}"
    );
}
