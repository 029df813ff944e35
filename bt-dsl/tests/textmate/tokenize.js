// Tokenizes files with a TextMate grammar, as VS Code does (vscode-textmate on the
// Oniguruma regex engine compiled to WebAssembly): the engine for the grammar test in
// ../textmate.rs.
//
// node tokenize.js MODULES GRAMMAR FILE...
// MODULES is the node_modules folder holding vscode-textmate and vscode-oniguruma.
// Prints one JSON object: for each file, its lines, each a list of tokens
// [start, end, scopes] with start and end in UTF-16 code units of the line.
"use strict";
const fs = require("fs");
const path = require("path");

const [modules, grammarPath, ...files] = process.argv.slice(2);
const textmate = require(path.join(modules, "vscode-textmate"));
const oniguruma = require(path.join(modules, "vscode-oniguruma"));

async function main() {
  const wasm = fs.readFileSync(path.join(modules, "vscode-oniguruma", "release", "onig.wasm"));
  await oniguruma.loadWASM(wasm.buffer.slice(wasm.byteOffset, wasm.byteOffset + wasm.byteLength));
  const registry = new textmate.Registry({
    onigLib: Promise.resolve({
      createOnigScanner: (patterns) => new oniguruma.OnigScanner(patterns),
      createOnigString: (text) => new oniguruma.OnigString(text),
    }),
    loadGrammar: async () =>
      textmate.parseRawGrammar(fs.readFileSync(grammarPath, "utf8"), grammarPath),
  });
  const grammar = await registry.loadGrammar("source.bt");
  const out = {};
  for (const file of files) {
    let stack = textmate.INITIAL;
    const lines = [];
    for (const line of fs.readFileSync(file, "utf8").split("\n")) {
      const text = line.endsWith("\r") ? line.slice(0, -1) : line;
      const result = grammar.tokenizeLine(text, stack);
      lines.push(result.tokens.map((t) => [t.startIndex, Math.min(t.endIndex, text.length), t.scopes]));
      stack = result.ruleStack;
    }
    out[file] = lines;
  }
  process.stdout.write(JSON.stringify(out));
}

main().catch((error) => {
  console.error(error);
  process.exit(1);
});
