//! Random trees and scripts from a fixed seed, for the differential tests.
//!
//! This file is compiled twice: by `build.rs` (through `#[path]`), which writes the trees
//! into `bt!` calls, and by the library, so that the tests can look at what it makes.
//! Everything comes from [`SEED`], so both see the same trees and the same scripts. It
//! uses nothing but `std`, because the build script has no dependencies.

use std::collections::BTreeSet;
use std::fmt::Write as _;

/// The seed of every tree and script.
pub const SEED: u64 = 0x5EED_0000_B7D5_D1FF;

/// How many cases: one tree to run, with the subtrees it uses.
pub const CASES: usize = 320;

/// How many scripts each case is run against.
pub const SCRIPTS_PER_CASE: usize = 3;

/// How many ticks each run lasts.
pub const TICKS: usize = 24;

/// How many cases share one `bt!` call (and one leaves trait).
pub const CASES_PER_CALL: usize = 20;

/// How deep a tree's own nodes nest, counting the root as 1. Subtree uses nest deeper.
pub const MAX_DEPTH: usize = 5;

/// How many statuses each list of a script holds; after that the last one repeats.
pub const LIST_LEN: usize = 40;

/// The name of the leaves trait in every source.
pub const TRAIT: &str = "DiffLeaves";

/// A parameter of a declared leaf: name, Rust type, and the argument texts the
/// generator picks from.
type Param = (&'static str, &'static str, &'static [&'static str]);

/// One declared leaf.
#[derive(Debug, Clone, Copy)]
pub struct LeafDecl {
    /// The leaf's name.
    pub name: &'static str,
    /// Whether it is a condition (else an action).
    pub condition: bool,
    /// Its parameters.
    pub params: &'static [Param],
    /// Whether it is an action with a per-use state ([`STATE`]).
    pub state: bool,
}

/// The per-use state type of the actions that have one: the number of ticks of the
/// use since its start, which the scripted leaves count and let change what they return.
pub const STATE: &str = "u32";

/// The clock of the leaves block, which the timing nodes read.
pub const CLOCK: &str = "now";

/// The durations of `timeout` and `delay`, in milliseconds: a script's clock moves by
/// 0 to 8 ms a tick, so that some deadlines pass in a tick and some take several.
pub const DURATIONS_MS: &[u64] = &[0, 1, 3, 6, 10];

/// How far a script's clock may move between two ticks, in milliseconds, each as likely:
/// irregularly, and sometimes not at all.
pub const CLOCK_STEPS_MS: &[u64] = &[0, 0, 1, 1, 2, 3, 5, 8];

/// The leaves every tree draws from: conditions and actions, with and without arguments.
pub const LEAVES: &[LeafDecl] = &[
    stateful("s0", &[]),
    stateful("s1", &[("x", "i32", &["-2", "0", "5"])]),
    leaf("c0", true, &[]),
    leaf("c1", true, &[]),
    leaf("c2", true, &[]),
    leaf("near", true, &[("d", "i32", &["-1", "0", "3"])]),
    leaf("a0", false, &[]),
    leaf("a1", false, &[]),
    leaf("a2", false, &[]),
    leaf("a3", false, &[]),
    leaf("move_to", false, &[("x", "i32", &["-2", "0", "5"])]),
    leaf(
        "grip",
        false,
        &[
            ("hand", "u8", &["0", "1"]),
            ("firm", "bool", &["true", "false"]),
        ],
    ),
];

const fn leaf(name: &'static str, condition: bool, params: &'static [Param]) -> LeafDecl {
    LeafDecl {
        name,
        condition,
        params,
        state: false,
    }
}

const fn stateful(name: &'static str, params: &'static [Param]) -> LeafDecl {
    LeafDecl {
        name,
        condition: false,
        params,
        state: true,
    }
}

/// SplitMix64: small, and the same on every platform.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// A generator starting from `seed`.
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A number in `0..n`; `n` must not be 0.
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    /// True with probability `num / den`.
    pub fn chance(&mut self, num: usize, den: usize) -> bool {
        self.below(den) < num
    }

    /// An index into `weights`, with the probability of each proportional to its weight.
    pub fn weighted(&mut self, weights: &[usize]) -> usize {
        let mut roll = self.below(weights.iter().sum());
        for (i, &w) in weights.iter().enumerate() {
            if roll < w {
                return i;
            }
            roll -= w;
        }
        unreachable!("the roll is below the sum of the weights")
    }
}

/// One script: a list of statuses for every leaf use of the case's tree.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScriptSpec {
    /// Key (a bare leaf name, or the call text of a use with arguments), whether it is a
    /// condition, and its statuses as letters (`SFR`).
    pub entries: Vec<(String, bool, String)>,
    /// After which tick, if any, the whole tree is halted from outside.
    pub halt_after: Option<usize>,
    /// The time of the clock at each tick, in milliseconds, when the tree reads it.
    pub clock: Option<Vec<u64>>,
}

impl ScriptSpec {
    /// The script as the JSON that `btc run --script` and `Script::parse` read.
    pub fn to_json(&self) -> String {
        let mut out = String::from("{");
        for (i, (key, _, letters)) in self.entries.iter().enumerate() {
            let sep = if i == 0 { "" } else { "," };
            let list: Vec<String> = letters.chars().map(|c| format!("\"{c}\"")).collect();
            let _ = write!(out, "{sep}\n  \"{key}\": [{}]", list.join(","));
        }
        if let Some(times) = &self.clock {
            let sep = if self.entries.is_empty() { "" } else { "," };
            let list: Vec<String> = times.iter().map(|t| format!("\"{t}ms\"")).collect();
            let _ = write!(out, "{sep}\n  \"{CLOCK}\": [{}]", list.join(","));
        }
        out.push_str("\n}");
        out
    }
}

/// One case: a tree to run, the subtrees it uses, and the scripts to run it against.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CaseSpec {
    /// The name of the tree to run.
    pub tree: String,
    /// The definitions of the tree and its subtrees, in the language.
    pub trees: String,
    /// The scripts.
    pub scripts: Vec<ScriptSpec>,
}

impl CaseSpec {
    /// The whole source of the case on its own: the leaves block and the case's trees.
    pub fn source(&self) -> String {
        format!("{}\n{}", leaves_block(), self.trees)
    }
}

/// The leaves block that every source starts with.
pub fn leaves_block() -> String {
    let mut out = format!("pub leaves {TRAIT} {{\n");
    for decl in LEAVES {
        let kind = if decl.condition {
            "condition"
        } else {
            "action"
        };
        let params: Vec<String> = decl
            .params
            .iter()
            .map(|(name, ty, _)| format!("{name}: {ty}"))
            .collect();
        let params = if params.is_empty() {
            String::new()
        } else {
            format!("({})", params.join(", "))
        };
        let state = if decl.state {
            format!(" state {STATE}")
        } else {
            String::new()
        };
        let _ = writeln!(out, "    {kind} {}{params}{state}", decl.name);
    }
    let _ = writeln!(out, "    clock {CLOCK}");
    out.push('}');
    out
}

/// The Rust text of `impl DiffLeaves for Scripted`: every leaf answers from the script
/// under its call text, every start and halt is recorded under it, and so is every read
/// of the clock.
pub fn leaves_impl(recorder: &str) -> String {
    let mut out = format!("impl {TRAIT} for {recorder} {{\n");
    for decl in LEAVES {
        let mut params: Vec<String> = decl
            .params
            .iter()
            .map(|(name, ty, _)| format!(", {name}: {ty}"))
            .collect();
        if decl.state {
            params.insert(0, format!(", state: &mut {STATE}"));
        }
        let params = params.concat();
        let state = if decl.state { "Some(state)" } else { "None" };
        // The call text, as the interpreter writes it: `grip(1, true)`.
        let text = if decl.params.is_empty() {
            format!("{:?}", decl.name)
        } else {
            let holes: Vec<String> = decl
                .params
                .iter()
                .map(|(n, ..)| format!("{{{n}}}"))
                .collect();
            format!("&format!(\"{}({})\")", decl.name, holes.join(", "))
        };
        let name = decl.name;
        if decl.condition {
            let _ = writeln!(
                out,
                "    fn {name}(&mut self{params}) -> bool {{ self.condition({text}) }}"
            );
        } else {
            let _ = writeln!(
                out,
                "    fn {name}(&mut self{params}) -> ::bt_runtime::Status {{ self.action({text}, {state}) }}"
            );
            let _ = writeln!(
                out,
                "    fn start_{name}(&mut self{params}) {{ self.start({text}, {state}) }}"
            );
            let _ = writeln!(
                out,
                "    fn halt_{name}(&mut self{params}) {{ self.halt({text}, {state}) }}"
            );
        }
    }
    let _ = writeln!(
        out,
        "    fn {CLOCK}(&mut self) -> ::core::time::Duration {{ self.now() }}"
    );
    out.push('}');
    out
}

/// Every case, from [`SEED`].
pub fn cases() -> Vec<CaseSpec> {
    cases_from(SEED, CASES, Nodes::ALL)
}

/// Which nodes the generator may use besides sequences, fallbacks, their memory forms,
/// `invert`, `force_success` and `force_failure`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Nodes {
    /// `parallel(M)`.
    pub parallel: bool,
    /// `retry(n)` and `repeat(n)`.
    pub loops: bool,
    /// `parallel*(M)`.
    pub memory_parallel: bool,
    /// `timeout(D)` and `delay(D)`.
    pub timing: bool,
    /// Uses of the actions with a per-use state.
    pub states: bool,
}

impl Nodes {
    /// Every node of the language.
    pub const ALL: Nodes = Nodes {
        parallel: true,
        loops: true,
        memory_parallel: true,
        timing: true,
        states: true,
    };
}

/// `count` cases from `seed`, with the nodes `nodes` allows; [`cases`] is
/// `cases_from(SEED, CASES, Nodes::ALL)`.
pub fn cases_from(seed: u64, count: usize, nodes: Nodes) -> Vec<CaseSpec> {
    let mut rng = Rng::new(seed);
    (0..count)
        .map(|index| {
            let case_of_the_sequence = case(&mut rng, index, nodes, false);
            // Every sixteenth case, another one, is replaced by one with a wide root, so
            // that its children are ticked in chunks of methods (see `CHUNK_CHILDREN`
            // there). It has a generator of its own, so the other cases stay the same.
            if index % 16 == 7 {
                let mut own = Rng::new(seed ^ ((index as u64) << 32));
                case(&mut own, index, nodes, true)
            } else {
                case_of_the_sequence
            }
        })
        .collect()
}

/// The leaf uses and subtree uses of one tree's own nodes.
#[derive(Debug, Default, Clone)]
struct Uses {
    /// Script key and whether it is a condition, in order of first use.
    keys: Vec<(String, bool)>,
    /// The subtrees used, by index among the case's subtrees, with the argument of each
    /// use of a subtree with a parameter (`p` when it passes its own parameter on).
    subtrees: BTreeSet<(usize, Option<String>)>,
    /// Whether the tree's own nodes hold a `timeout` or a `delay`.
    timing: bool,
}

/// The parameter a subtree may take, and what the uses pass it: the values of the
/// leaves' `i32` parameters, which a tree with the parameter may pass `p` to instead.
const TREE_PARAM: &str = "p: i32";
const TREE_ARGS: &[&str] = &["-2", "0", "5"];

struct TreeGen<'r> {
    rng: &'r mut Rng,
    /// The nodes it may use.
    nodes: Nodes,
    /// The subtrees this tree may use, each with whether it takes the parameter.
    subtrees: Vec<(String, bool)>,
    /// Whether this tree takes the parameter `p`.
    param: bool,
    /// How many more leaves (and subtree uses) the tree may get.
    budget: usize,
    /// Whether the root gets more children than the code generator inlines.
    wide: bool,
    uses: Uses,
}

fn case(rng: &mut Rng, index: usize, nodes: Nodes, wide: bool) -> CaseSpec {
    let tree = format!("Case{index}");
    // Most cases have subtrees; a subtree may use the ones before it.
    let subtree_count = [0, 1, 1, 2, 2, 3][rng.below(6)];
    let mut names = Vec::new();
    let mut uses: Vec<Uses> = Vec::new();
    let mut text = String::new();
    for k in 0..subtree_count {
        let name = format!("{tree}Sub{k}");
        let depth = 2 + rng.below(2);
        let budget = 2 + rng.below(5);
        let param = rng.chance(1, 2);
        let (body, used) = tree_body(rng, &names, param, depth, budget, nodes);
        // A parameter the body happens not to use is declared all the same (W0225).
        let params = if param {
            format!("({TREE_PARAM})")
        } else {
            String::new()
        };
        let _ = writeln!(text, "tree {name}{params} {{ {body} }}");
        names.push((name, param));
        uses.push(used);
    }
    // Every sixteenth tree is large, so that the code generator splits some of its nodes
    // into methods of their own (see `SPLIT_NODES` in bt-dsl's codegen).
    let (depth, budget) = if index % 16 == 15 {
        (MAX_DEPTH + 3, 150 + rng.below(50))
    } else {
        (MAX_DEPTH, 6 + rng.below(12))
    };
    let (body, used) = if wide {
        let budget = 60 + rng.below(60);
        wide_tree_body(rng, &names, budget, nodes)
    } else {
        tree_body(rng, &names, false, depth, budget, nodes)
    };
    let _ = writeln!(text, "pub tree {tree} {{ {body} }}");

    // The keys of every leaf use the tree reaches, through its subtrees, with each
    // subtree's argument in place of `p`: the call texts the uses tick.
    let mut keys: Vec<(String, bool)> = Vec::new();
    let mut pending: Vec<(&Uses, Option<String>)> = vec![(&used, None)];
    let mut seen = BTreeSet::new();
    // Whether the tree reads the clock: it or a subtree it reaches has a timing node.
    let mut reads_clock = false;
    while let Some((u, arg)) = pending.pop() {
        reads_clock |= u.timing;
        let bind = |text: &str| match &arg {
            Some(arg) => text.replace("(p)", &format!("({arg})")),
            None => text.to_owned(),
        };
        for (key, condition) in &u.keys {
            let key = (bind(key), *condition);
            if !keys.contains(&key) {
                keys.push(key);
            }
        }
        for (s, sub_arg) in &u.subtrees {
            let sub_arg = sub_arg.as_ref().map(|a| match (a.as_str(), &arg) {
                ("p", Some(outer)) => outer.clone(),
                _ => a.clone(),
            });
            if seen.insert((*s, sub_arg.clone())) {
                pending.push((&uses[*s], sub_arg));
            }
        }
    }
    let scripts = (0..SCRIPTS_PER_CASE)
        .map(|_| script(rng, &keys, reads_clock))
        .collect();
    CaseSpec {
        tree,
        trees: text,
        scripts,
    }
}

/// A root node (never a bare leaf) of at most `depth` levels and about `budget` leaves.
fn tree_body(
    rng: &mut Rng,
    subtrees: &[(String, bool)],
    param: bool,
    depth: usize,
    budget: usize,
    nodes: Nodes,
) -> (String, Uses) {
    let mut generator = TreeGen {
        nodes,
        rng,
        subtrees: subtrees.to_vec(),
        param,
        budget,
        wide: false,
        uses: Uses::default(),
    };
    let body = generator.control(1, depth);
    (body, generator.uses)
}

/// A root node of between 65 and 104 children, of at most 3 levels.
fn wide_tree_body(
    rng: &mut Rng,
    subtrees: &[(String, bool)],
    budget: usize,
    nodes: Nodes,
) -> (String, Uses) {
    let mut generator = TreeGen {
        nodes,
        rng,
        subtrees: subtrees.to_vec(),
        param: false,
        budget,
        wide: true,
        uses: Uses::default(),
    };
    let body = generator.control(1, 3);
    (body, generator.uses)
}

impl TreeGen<'_> {
    fn node(&mut self, level: usize, depth: usize) -> String {
        if level >= depth || self.budget == 0 {
            return self.leaf_or_subtree();
        }
        // leaf, control node, decorator; fewer leaves near the root, so trees get deep
        let leaf = if level <= 2 { 1 } else { 4 };
        match self.rng.weighted(&[leaf, 5, 3]) {
            0 => self.leaf_or_subtree(),
            1 => self.control(level, depth),
            _ => self.decorator(level, depth),
        }
    }

    fn control(&mut self, level: usize, depth: usize) -> String {
        // The root has two children or more.
        let n = if level == 1 && self.wide {
            65 + self.rng.below(40)
        } else if level == 1 {
            2 + self.rng.weighted(&[4, 4, 2])
        } else {
            1 + self.rng.weighted(&[1, 4, 4, 2])
        };
        let children: Vec<String> = (0..n).map(|_| self.node(level + 1, depth)).collect();
        let parallel = if self.nodes.parallel { 4 } else { 0 };
        let memory_parallel = if self.nodes.memory_parallel { 2 } else { 0 };
        let head = match self.rng.weighted(&[5, 5, 3, 3, parallel, memory_parallel]) {
            0 => "sequence".to_owned(),
            1 => "fallback".to_owned(),
            2 => "sequence*".to_owned(),
            3 => "fallback*".to_owned(),
            4 => format!("parallel({})", 1 + self.rng.below(n)),
            _ => format!("parallel*({})", 1 + self.rng.below(n)),
        };
        format!("{head} {{ {} }}", children.join(" "))
    }

    fn decorator(&mut self, level: usize, depth: usize) -> String {
        let loops = if self.nodes.loops { 1 } else { 0 };
        let timing = if self.nodes.timing { 1 } else { 0 };
        let head = match self.rng.weighted(&[1, 1, 1, loops, loops, timing, timing]) {
            0 => "invert".to_owned(),
            1 => "force_success".to_owned(),
            2 => "force_failure".to_owned(),
            3 => format!("retry({})", 1 + self.rng.below(3)),
            4 => format!("repeat({})", 1 + self.rng.below(3)),
            kind => {
                self.uses.timing = true;
                let ms = DURATIONS_MS[self.rng.below(DURATIONS_MS.len())];
                let name = if kind == 5 { "timeout" } else { "delay" };
                format!("{name}({ms}ms)")
            }
        };
        let child = self.node(level + 1, depth);
        format!("{head} {child}")
    }

    fn leaf_or_subtree(&mut self) -> String {
        self.budget = self.budget.saturating_sub(1);
        if !self.subtrees.is_empty() && self.rng.chance(1, 4) {
            let k = self.rng.below(self.subtrees.len());
            let (name, takes_param) = self.subtrees[k].clone();
            if !takes_param {
                self.uses.subtrees.insert((k, None));
                return name;
            }
            let arg = self.int_arg(TREE_ARGS);
            self.uses.subtrees.insert((k, Some(arg.to_owned())));
            return format!("{name}({arg})");
        }
        let decls: Vec<&LeafDecl> = LEAVES
            .iter()
            .filter(|decl| self.nodes.states || !decl.state)
            .collect();
        let decl = *decls[self.rng.below(decls.len())];
        let text = if decl.params.is_empty() {
            decl.name.to_owned()
        } else {
            let args: Vec<&str> = decl
                .params
                .iter()
                .map(|(_, ty, values)| match *ty {
                    "i32" => self.int_arg(values),
                    _ => values[self.rng.below(values.len())],
                })
                .collect();
            format!("{}({})", decl.name, args.join(", "))
        };
        let key = (text.clone(), decl.condition);
        if !self.uses.keys.contains(&key) {
            self.uses.keys.push(key);
        }
        text
    }
}

impl TreeGen<'_> {
    /// An argument for an `i32` parameter: one of `values`, or the tree's own parameter.
    fn int_arg(&mut self, values: &[&'static str]) -> &'static str {
        if self.param && self.rng.chance(1, 2) {
            "p"
        } else {
            values[self.rng.below(values.len())]
        }
    }
}

/// A script for `keys`: each list leans towards some statuses, so that some leaves
/// mostly run, some mostly succeed, some mostly fail; with `reads_clock`, the times of
/// the clock, from 0 ms, moved on by [`CLOCK_STEPS_MS`] at each tick.
fn script(rng: &mut Rng, keys: &[(String, bool)], reads_clock: bool) -> ScriptSpec {
    const ACTION_LEANINGS: [[usize; 3]; 6] = [
        [1, 1, 1],
        [2, 1, 3],
        [1, 2, 3],
        [3, 1, 1],
        [1, 3, 1],
        [1, 1, 6],
    ];
    const CONDITION_LEANINGS: [[usize; 2]; 3] = [[1, 1], [3, 1], [1, 3]];
    let entries = keys
        .iter()
        .map(|(key, condition)| {
            let letters: String = if *condition {
                let weights = CONDITION_LEANINGS[rng.below(CONDITION_LEANINGS.len())];
                (0..LIST_LEN)
                    .map(|_| ['S', 'F'][rng.weighted(&weights)])
                    .collect()
            } else {
                let weights = ACTION_LEANINGS[rng.below(ACTION_LEANINGS.len())];
                (0..LIST_LEN)
                    .map(|_| ['S', 'F', 'R'][rng.weighted(&weights)])
                    .collect()
            };
            (key.clone(), *condition, letters)
        })
        .collect();
    let halt_after = rng.chance(1, 2).then(|| 1 + rng.below(TICKS - 1));
    let clock = reads_clock.then(|| {
        let mut time = 0;
        (0..TICKS)
            .map(|tick| {
                if tick > 0 {
                    time += CLOCK_STEPS_MS[rng.below(CLOCK_STEPS_MS.len())];
                }
                time
            })
            .collect()
    });
    ScriptSpec {
        entries,
        halt_after,
        clock,
    }
}
