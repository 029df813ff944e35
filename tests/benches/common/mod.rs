//! What the tick benchmark and its agreement test share: the world, the trees in the
//! language, the hand-written lower bound, the interpreter's leaf handler and the peers.
#![allow(dead_code)]

pub mod hand;
pub mod peers;
pub mod world;

use bt_runtime::Status;
use world::World;

/// The trees' sources, for the interpreter; `bt_file!` reads the same files.
pub mod source {
    /// The pick-and-place tree.
    pub const PICK_AND_PLACE: &str = include_str!("../trees/pick_and_place.bt");
    /// Fifty pairs.
    pub const PAIRS50: &str = include_str!("../trees/pairs50.bt");
    /// Memory nodes, parallel and decorators.
    pub const MIXED: &str = include_str!("../trees/mixed.bt");
}

/// Ticks in one cycle of the world, tree by tree: one tick, then two per action in the
/// order they complete (an action starts in the tick that the one before it completes).
/// The agreement test checks them; the benchmark ticks whole cycles.
pub mod cycle {
    /// The pick-and-place tree.
    pub const PICK_AND_PLACE: usize = 7;
    /// Fifty pairs.
    pub const PAIRS50: usize = 101;
    /// Memory nodes, parallel and decorators.
    pub const MIXED: usize = 23;
}

/// The pick-and-place tree, generated.
pub mod pick_and_place {
    use super::world::World;
    use bt_runtime::Status;

    bt_runtime::bt_file!("benches/trees/pick_and_place.bt");

    impl Manipulator for World<3> {
        #[inline(always)]
        fn object_close(&mut self) -> bool {
            self.holds(0)
        }
        #[inline(always)]
        fn object_picked(&mut self) -> bool {
            self.holds(1)
        }
        #[inline(always)]
        fn object_placed(&mut self) -> bool {
            self.holds(2)
        }
        #[inline(always)]
        fn approach_object(&mut self) -> Status {
            self.act(0)
        }
        #[inline(always)]
        fn halt_approach_object(&mut self) {
            self.halt(0);
        }
        #[inline(always)]
        fn pick_object(&mut self) -> Status {
            self.act(1)
        }
        #[inline(always)]
        fn halt_pick_object(&mut self) {
            self.halt(1);
        }
        #[inline(always)]
        fn place_object(&mut self) -> Status {
            self.act(2)
        }
        #[inline(always)]
        fn halt_place_object(&mut self) {
            self.halt(2);
        }
    }
}

/// Implements a leaves trait for a world: `cK` is condition K, `aK` action K.
macro_rules! world_leaves {
    ($trait:ident for $n:literal: $($i:literal $c:ident $a:ident $h:ident),* $(,)?) => {
        impl $trait for World<$n> {
            $(
                #[inline(always)]
                fn $c(&mut self) -> bool {
                    self.holds($i)
                }
                #[inline(always)]
                fn $a(&mut self) -> Status {
                    self.act($i)
                }
                #[inline(always)]
                fn $h(&mut self) {
                    self.halt($i);
                }
            )*
        }
    };
}

/// Fifty pairs, generated.
pub mod pairs50 {
    use super::world::World;
    use bt_runtime::Status;

    bt_runtime::bt_file!("benches/trees/pairs50.bt");

    world_leaves!(Pairs for 50:
        0 c0 a0 halt_a0, 1 c1 a1 halt_a1, 2 c2 a2 halt_a2, 3 c3 a3 halt_a3, 4 c4 a4 halt_a4,
        5 c5 a5 halt_a5, 6 c6 a6 halt_a6, 7 c7 a7 halt_a7, 8 c8 a8 halt_a8, 9 c9 a9 halt_a9,
        10 c10 a10 halt_a10, 11 c11 a11 halt_a11, 12 c12 a12 halt_a12, 13 c13 a13 halt_a13,
        14 c14 a14 halt_a14, 15 c15 a15 halt_a15, 16 c16 a16 halt_a16, 17 c17 a17 halt_a17,
        18 c18 a18 halt_a18, 19 c19 a19 halt_a19, 20 c20 a20 halt_a20, 21 c21 a21 halt_a21,
        22 c22 a22 halt_a22, 23 c23 a23 halt_a23, 24 c24 a24 halt_a24, 25 c25 a25 halt_a25,
        26 c26 a26 halt_a26, 27 c27 a27 halt_a27, 28 c28 a28 halt_a28, 29 c29 a29 halt_a29,
        30 c30 a30 halt_a30, 31 c31 a31 halt_a31, 32 c32 a32 halt_a32, 33 c33 a33 halt_a33,
        34 c34 a34 halt_a34, 35 c35 a35 halt_a35, 36 c36 a36 halt_a36, 37 c37 a37 halt_a37,
        38 c38 a38 halt_a38, 39 c39 a39 halt_a39, 40 c40 a40 halt_a40, 41 c41 a41 halt_a41,
        42 c42 a42 halt_a42, 43 c43 a43 halt_a43, 44 c44 a44 halt_a44, 45 c45 a45 halt_a45,
        46 c46 a46 halt_a46, 47 c47 a47 halt_a47, 48 c48 a48 halt_a48, 49 c49 a49 halt_a49,
    );
}

/// The action methods of a leaves trait impl: `aK` is action K.
macro_rules! world_actions {
    ($($i:literal $a:ident $h:ident),* $(,)?) => {
        $(
            #[inline(always)]
            fn $a(&mut self) -> Status {
                self.act($i)
            }
            #[inline(always)]
            fn $h(&mut self) {
                self.halt($i);
            }
        )*
    };
}

/// Memory nodes, parallel and decorators, generated.
pub mod mixed {
    use super::world::World;
    use bt_runtime::Status;

    bt_runtime::bt_file!("benches/trees/mixed.bt");

    impl Mixed for World<12> {
        #[inline(always)]
        fn c0(&mut self) -> bool {
            self.holds(0)
        }
        #[inline(always)]
        fn c2(&mut self) -> bool {
            self.holds(2)
        }
        #[inline(always)]
        fn c3(&mut self) -> bool {
            self.holds(3)
        }
        #[inline(always)]
        fn c5(&mut self) -> bool {
            self.holds(5)
        }
        #[inline(always)]
        fn c7(&mut self) -> bool {
            self.holds(7)
        }
        #[inline(always)]
        fn c9(&mut self) -> bool {
            self.holds(9)
        }
        #[inline(always)]
        fn c10(&mut self) -> bool {
            self.holds(10)
        }
        #[inline(always)]
        fn c11(&mut self) -> bool {
            self.holds(11)
        }
        world_actions!(
            0 a0 halt_a0, 1 a1 halt_a1, 2 a2 halt_a2, 3 a3 halt_a3, 4 a4 halt_a4,
            5 a5 halt_a5, 6 a6 halt_a6, 7 a7 halt_a7, 9 a9 halt_a9, 10 a10 halt_a10, 11 a11 halt_a11,
        );
    }
}

/// The world index of a leaf of the bench trees: the paper's names for pick-and-place,
/// the number in `cK` / `aK` otherwise.
pub fn world_index(name: &str) -> usize {
    match name {
        "object_close" | "approach_object" => 0,
        "object_picked" | "pick_object" => 1,
        "object_placed" | "place_object" => 2,
        _ => name[1..].parse().expect("leaf names are cK or aK"),
    }
}

/// The interpreter's leaf handler over a world.
pub struct InterpLeaves<'w, const N: usize> {
    /// The world.
    pub world: &'w mut World<N>,
    /// The world index of each leaf declaration.
    pub index: &'w [usize],
}

impl<const N: usize> bt_dsl::interpret::Leaves for InterpLeaves<'_, N> {
    #[inline]
    fn condition(&mut self, leaf: bt_dsl::interpret::LeafCall<'_>) -> bool {
        self.world.holds(self.index[leaf.index])
    }

    #[inline]
    fn action(&mut self, leaf: bt_dsl::interpret::LeafCall<'_>) -> bt_dsl::interpret::Status {
        match self.world.act(self.index[leaf.index]) {
            Status::Success => bt_dsl::interpret::Status::Success,
            Status::Failure => bt_dsl::interpret::Status::Failure,
            Status::Running => bt_dsl::interpret::Status::Running,
        }
    }

    #[inline]
    fn halt(&mut self, leaf: bt_dsl::interpret::LeafCall<'_>) {
        self.world.halt(self.index[leaf.index]);
    }
}

/// A checked program and the world index of each of its leaf declarations.
pub fn program(source: &str) -> (bt_dsl::ir::Program, Vec<usize>) {
    let compilation = bt_dsl::compile(source);
    let program = compilation.program.expect("the bench trees compile");
    let index = program
        .leaves
        .as_ref()
        .map(|block| {
            block
                .decls
                .iter()
                .map(|decl| world_index(&decl.name.name))
                .collect()
        })
        .unwrap_or_default();
    (program, index)
}

/// The interpreter's status as a runtime status.
pub fn from_interp(s: bt_dsl::interpret::Status) -> Status {
    match s {
        bt_dsl::interpret::Status::Success => Status::Success,
        bt_dsl::interpret::Status::Failure => Status::Failure,
        bt_dsl::interpret::Status::Running => Status::Running,
    }
}

/// An observer that counts what it is told: the cost of a trivial observer.
#[derive(Debug, Default)]
pub struct Counting {
    /// Nodes that returned a status.
    pub ticks: u64,
    /// Leaves halted.
    pub halts: u64,
}

impl bt_runtime::Observer for Counting {
    #[inline(always)]
    fn on_tick(&mut self, _: &'static bt_runtime::TreeInfo, _: u16, _: Status) {
        self.ticks += 1;
    }

    #[inline(always)]
    fn on_halt(&mut self, _: &'static bt_runtime::TreeInfo, _: u16) {
        self.halts += 1;
    }
}
