//! The equivalent finite-state machine of an exploration, as the paper draws it (Fig. 3),
//! in Graphviz, Mermaid and JSON, and its counts.

use std::fmt::Write as _;

use super::{Exploration, Stats, Target, Transition, counted};

/// A transition's guard is written as a disjunction of conjunctions, one line per path,
/// while it has at most this many paths; past that, in the factored form of its structure.
pub const MAX_LISTED_PATHS: u128 = 16;

/// The FSM in Graphviz's language: one box per state, `Success` and `Failure` as double
/// circles, one edge per transition labelled with its guard, one path per line.
pub fn dot(exploration: &Exploration<'_>) -> String {
    let name = exploration.tree_name();
    let mut out = String::new();
    let _ = writeln!(out, "digraph \"{}\" {{", escape_dot(&format!("{name} FSM")));
    out.push_str("    rankdir=LR;\n");
    out.push_str("    node [shape=box, style=rounded, fontname=\"Helvetica\"];\n");
    out.push_str("    edge [fontname=\"Helvetica\", fontsize=10];\n");
    for (i, state) in exploration.states.iter().enumerate() {
        let _ = writeln!(out, "    s{i} [label=\"{}\"];", escape_dot(&state.name));
    }
    for (target, id) in used_ends(exploration) {
        let _ = writeln!(out, "    {id} [label=\"{target}\", shape=doublecircle];");
    }
    for transition in &exploration.transitions {
        let label = guard_lines(exploration, transition).join("\\n");
        let _ = writeln!(
            out,
            "    s{} -> {} [label=\"{}\"];",
            transition.from,
            target_id(transition.to),
            escape_dot_keep_newlines(&label)
        );
    }
    out.push_str("}\n");
    out
}

/// The FSM as a Mermaid state diagram.
pub fn mermaid(exploration: &Exploration<'_>) -> String {
    let mut out = String::from("stateDiagram-v2\n");
    for (i, state) in exploration.states.iter().enumerate() {
        let _ = writeln!(out, "    s{i} : {}", escape_mermaid(&state.name));
    }
    for (target, id) in used_ends(exploration) {
        let _ = writeln!(out, "    {id} : {target}");
    }
    out.push_str("    [*] --> s0\n");
    for transition in &exploration.transitions {
        let label: Vec<String> = guard_lines(exploration, transition)
            .iter()
            .map(|line| escape_mermaid(line))
            .collect();
        let _ = writeln!(
            out,
            "    s{} --> {} : {}",
            transition.from,
            target_id(transition.to),
            label.join("<br/>")
        );
    }
    for (_, id) in used_ends(exploration) {
        let _ = writeln!(out, "    {id} --> [*]");
    }
    out
}

/// The FSM as one JSON object: `tree`, `stats` (as [`stats_json`]), `states` (`id`,
/// `name`, `running`: the Running action uses), `transitions` (`from`, `to`: a state's
/// id, `"Success"` or `"Failure"`, `paths`, and `guard`: a list of paths, each a list of
/// literals, or, past [`MAX_LISTED_PATHS`], the factored formula as a string).
pub fn json(exploration: &Exploration<'_>) -> String {
    let mut out = String::from("{");
    let _ = write!(
        out,
        "\"tree\":{},\"stats\":{},\"states\":[",
        json_string(exploration.tree_name()),
        stats_json(&exploration.stats())
    );
    for (i, state) in exploration.states.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        let running: Vec<String> = state
            .entries
            .iter()
            .filter_map(|&(node, _)| match exploration.flat.nodes[node].kind {
                super::FlatKind::Leaf { use_ } => {
                    Some(json_string(&exploration.flat.uses[use_].text))
                }
                _ => None,
            })
            .collect();
        let _ = write!(
            out,
            "{{\"id\":{i},\"name\":{},\"running\":[{}]}}",
            json_string(&state.name),
            running.join(",")
        );
    }
    out.push_str("],\"transitions\":[");
    for (i, transition) in exploration.transitions.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        let to = match transition.to {
            Target::State(state) => state.to_string(),
            Target::Success => "\"Success\"".to_owned(),
            Target::Failure => "\"Failure\"".to_owned(),
        };
        let lit = |l| exploration.lit_text(l);
        let guard = match transition.guard.paths_upto(MAX_LISTED_PATHS) {
            Some(paths) => {
                let paths: Vec<String> = paths
                    .iter()
                    .map(|path| {
                        let lits: Vec<String> =
                            path.iter().map(|&l| json_string(&lit(l))).collect();
                        format!("[{}]", lits.join(","))
                    })
                    .collect();
                format!("[{}]", paths.join(","))
            }
            None => json_string(&transition.guard.formula(0, &lit)),
        };
        let _ = write!(
            out,
            "{{\"from\":{},\"to\":{to},\"paths\":{},\"guard\":{guard}}}",
            transition.from,
            transition.guard.paths()
        );
    }
    out.push_str("]}");
    out
}

/// The counts as one JSON object: `nodes`, `states`, `transitions`, `paths`, `literals`.
/// Counts that exceed what a double holds exactly are still printed as exact integers.
pub fn stats_json(stats: &Stats) -> String {
    format!(
        "{{\"nodes\":{},\"states\":{},\"transitions\":{},\"paths\":{},\"literals\":{}}}",
        stats.nodes, stats.states, stats.transitions, stats.paths, stats.literals
    )
}

/// The counts as one line of text.
pub fn stats_text(tree: &str, stats: &Stats) -> String {
    format!(
        "{tree}: {}, {}, {}, {}, {}",
        counted(stats.nodes, "node"),
        counted(stats.states, "state"),
        counted(stats.transitions, "transition"),
        counted(&stats.paths, "path"),
        counted(&stats.literals, "guard literal")
    )
}

/// The guard of `transition`, one line per path (the first line bare, the others after
/// `∨ `), or the factored formula on one line.
fn guard_lines(exploration: &Exploration<'_>, transition: &Transition) -> Vec<String> {
    let lit = |l| exploration.lit_text(l);
    match transition.guard.paths_upto(MAX_LISTED_PATHS) {
        Some(paths) => paths
            .iter()
            .enumerate()
            .map(|(i, path)| {
                let text = super::conjunction(path, &lit);
                if i == 0 { text } else { format!("∨ {text}") }
            })
            .collect(),
        None => vec![transition.guard.formula(0, &lit)],
    }
}

/// `Success` and `Failure`, those some transition reaches, with their node names.
fn used_ends(exploration: &Exploration<'_>) -> Vec<(&'static str, &'static str)> {
    [(Target::Success, "Success"), (Target::Failure, "Failure")]
        .into_iter()
        .filter(|(target, _)| exploration.transitions.iter().any(|t| t.to == *target))
        .map(|(_, name)| (name, name))
        .collect()
}

fn target_id(target: Target) -> String {
    match target {
        Target::State(state) => format!("s{state}"),
        Target::Success => "Success".to_owned(),
        Target::Failure => "Failure".to_owned(),
    }
}

fn escape_dot(text: &str) -> String {
    text.replace('\\', "\\\\").replace('"', "\\\"")
}

/// Escapes for a Graphviz label in which `\n` separates lines.
fn escape_dot_keep_newlines(text: &str) -> String {
    text.split("\\n")
        .map(escape_dot)
        .collect::<Vec<_>>()
        .join("\\n")
}

/// Mermaid reads `:` and `#` in labels as syntax and `<`, `>`, `&` as HTML (a label
/// such as `place(Vec<u8>)` or `a && b` would be cut or shown wrong); their entity codes
/// show them.
fn escape_mermaid(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '#' => out.push_str("#35;"),
            ':' => out.push_str("#58;"),
            '"' => out.push_str("#quot;"),
            '&' => out.push_str("#amp;"),
            '<' => out.push_str("#lt;"),
            '>' => out.push_str("#gt;"),
            c => out.push(c),
        }
    }
    out
}

/// `text` as a JSON string literal.
pub fn json_string(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}
