//! `btc lsp` driven by a real editor: Neovim's built-in LSP client, headless. It sends
//! what a real client sends (its own capabilities, its own incremental changes, its own
//! UTF-16 conversion), which the hand-written client of the other tests cannot vouch
//! for. Without `nvim` on `PATH` the test is skipped with a line saying so, or fails
//! under `BT_REQUIRE_ENGINES` ([`super::engine`]); `.ci/run` installs Neovim.

use std::process::Command;

use serde_json::Value;

const SOURCE: &str = "leaves Robot {\n    // Whether the object is within reach.\n    condition object_close\n    action grasp(hand: Hand)\n}\n\ntree Pick {\n    sequence { /* é🦀 */ object_close grasp(Hand::Left) nope }\n}\n";

/// The Lua the editor runs: open the file, attach the server, then hover, go to the
/// definition, complete, delete ` nope` through the buffer and format; every answer is
/// written to `out` as JSON.
const SCRIPT: &str = r#"
local file, out, btc, line, hover_col, nope_start, nope_end = unpack(_G.args)
vim.cmd("edit " .. file)
local buf = vim.api.nvim_get_current_buf()
local config = { name = "btc", cmd = { btc, "lsp" }, root_dir = vim.fn.fnamemodify(file, ":h") }
if vim.lsp.start then
  vim.lsp.start(config)
else
  vim.lsp.buf_attach_client(buf, vim.lsp.start_client(config))
end
local result = {}
local function ask(method, params)
  local answers = vim.lsp.buf_request_sync(buf, method, params, 20000) or {}
  for _, answer in pairs(answers) do return answer.result or { error = answer.err } end
end
vim.wait(20000, function() return #vim.diagnostic.get(buf) > 0 end)
result.diagnostics = {}
for _, d in ipairs(vim.diagnostic.get(buf)) do
  table.insert(result.diagnostics, { lnum = d.lnum, col = d.col, end_col = d.end_col, message = d.message })
end
local doc = { uri = vim.uri_from_bufnr(buf) }
local at = { textDocument = doc, position = { line = line, character = hover_col } }
result.hover = ask("textDocument/hover", at)
result.definition = ask("textDocument/definition", at)
result.completion = {}
local items = ask("textDocument/completion", { textDocument = doc, position = { line = line, character = 15 } })
for _, item in ipairs(items or {}) do table.insert(result.completion, item.label) end
vim.api.nvim_buf_set_text(buf, line, nope_start, line, nope_end, { "" })
result.cleared = vim.wait(20000, function() return #vim.diagnostic.get(buf) == 0 end)
result.formatting = ask("textDocument/formatting", { textDocument = doc, options = { tabSize = 4, insertSpaces = true } })
vim.fn.writefile({ vim.fn.json_encode(result) }, out)
vim.cmd("qa!")
"#;

#[test]
fn neovim_gets_diagnostics_hover_definition_completion_and_formatting() {
    let Some(nvim) = super::engine::on_path(&["nvim"]) else {
        return super::engine::missing(
            "`nvim` is not on PATH",
            "apt install neovim, or run .ci/run",
        );
    };
    let dir = std::env::temp_dir().join(format!("bt-lsp-neovim-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("pick.bt");
    let out = dir.join("out.json");
    let script = dir.join("test.lua");
    std::fs::write(&file, SOURCE).unwrap();
    std::fs::write(&script, SCRIPT).unwrap();
    let line = SOURCE.lines().position(|l| l.contains("nope")).unwrap();
    let text = SOURCE.lines().nth(line).unwrap();
    // Neovim's buffer columns are bytes; the protocol's, UTF-16 units.
    let utf16 = |bytes: usize| text[..bytes].encode_utf16().count();
    let hover_col = utf16(text.find("object_close").unwrap() + 1);
    let nope = text.find(" nope").unwrap();
    let args = format!(
        "lua _G.args = {{ {:?}, {:?}, {:?}, {line}, {hover_col}, {nope}, {} }}",
        file.to_str().unwrap(),
        out.to_str().unwrap(),
        env!("CARGO_BIN_EXE_btc"),
        nope + " nope".len(),
    );
    let run = Command::new(&nvim)
        .args(["--headless", "-u", "NONE", "-i", "NONE", "-c", &args, "-c"])
        .arg(format!("luafile {}", script.display()))
        .output();
    // Found but not runnable is a fault of the machine to be seen, not a skip.
    let run = match run {
        Ok(run) => run,
        Err(error) => panic!("cannot run {} ({error})", nvim.display()),
    };
    let result: Value = match std::fs::read_to_string(&out) {
        Ok(json) => serde_json::from_str(&json).unwrap(),
        Err(_) => panic!(
            "Neovim wrote no result: {}{}",
            String::from_utf8_lossy(&run.stdout),
            String::from_utf8_lossy(&run.stderr)
        ),
    };
    let _ = std::fs::remove_dir_all(&dir);

    let diagnostics = result["diagnostics"].as_array().unwrap();
    assert_eq!(diagnostics.len(), 1, "{result:#}");
    // Neovim turned the server's UTF-16 range back into the bytes of `nope`.
    assert_eq!(diagnostics[0]["lnum"], line);
    assert_eq!(diagnostics[0]["col"], nope + 1);
    assert_eq!(diagnostics[0]["end_col"], nope + 5);
    assert!(
        diagnostics[0]["message"]
            .as_str()
            .unwrap()
            .contains("`nope`")
    );
    let hover = result["hover"]["contents"]["value"].as_str().unwrap();
    assert!(hover.contains("condition object_close"), "{hover}");
    assert!(
        hover.contains("Whether the object is within reach."),
        "{hover}"
    );
    assert_eq!(result["definition"]["range"]["start"]["line"], 2);
    assert_eq!(result["definition"]["range"]["start"]["character"], 14);
    let completion: Vec<&str> = result["completion"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l.as_str().unwrap())
        .collect();
    assert!(
        completion.contains(&"grasp") && completion.contains(&"fallback*"),
        "{completion:?}"
    );
    assert_eq!(
        result["cleared"], true,
        "the edit cleared the error: {result:#}"
    );
    let edits = result["formatting"].as_array().unwrap();
    assert_eq!(edits.len(), 1, "{result:#}");
    assert!(
        edits[0]["newText"]
            .as_str()
            .unwrap()
            .contains("\n        object_close\n        grasp(Hand::Left)\n"),
        "{result:#}"
    );
}
