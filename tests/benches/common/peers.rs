//! The same pair trees in bonsai-bt 0.14 and behavior-tree-lite 0.3.
//!
//! Neither crate calls a hook when a Running action is abandoned: bonsai-bt's
//! memoryless `Sequence`/`Select` rebuild the child's state every tick, and
//! behavior-tree-lite's `ReactiveSequence`/`ReactiveFallback` just stop ticking it. A
//! user who needs halts must find them out, so [`PeerWorld`] does what such a user would:
//! after each tick it halts every action that was Running after the previous tick and
//! was not ticked in this one. For trees of pairs this gives the same halts as the
//! language's rules (a halted action is never ticked again in the same tick).

use std::cell::RefCell;
use std::rc::Rc;

use bt_runtime::Status;

use super::world::World;

/// A [`World`] with the halt bookkeeping that the peer libraries leave to their users.
#[derive(Debug, Default)]
pub struct PeerWorld<const N: usize> {
    /// The world itself.
    pub world: World<N>,
    /// The actions that were Running after the previous tick, one bit each.
    running: u64,
    /// The actions Running so far in this tick.
    running_now: u64,
    /// The actions ticked so far in this tick.
    ticked: u64,
}

impl<const N: usize> PeerWorld<N> {
    const FITS: () = assert!(N <= 64, "one bit per action");

    /// Condition `i`.
    #[inline(always)]
    pub fn holds(&mut self, i: usize) -> bool {
        self.world.holds(i)
    }

    /// Action `i`, remembering that it was ticked and whether it is Running.
    #[inline(always)]
    pub fn act(&mut self, i: usize) -> Status {
        let () = Self::FITS;
        let bit = 1u64 << i;
        self.ticked |= bit;
        let s = self.world.act(i);
        if s == Status::Running {
            self.running_now |= bit;
        }
        s
    }

    /// Ends a tick: halts the actions that were Running and were not ticked again.
    #[inline(always)]
    pub fn end_tick(&mut self) {
        let mut abandoned = self.running & !self.ticked;
        while abandoned != 0 {
            let i = abandoned.trailing_zeros() as usize;
            self.world.halt(i);
            abandoned &= abandoned - 1;
        }
        self.running = self.running_now;
        self.running_now = 0;
        self.ticked = 0;
    }
}

/// One leaf of a bonsai-bt tree: condition or action `i`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Leaf {
    /// Condition `i`.
    Cond(usize),
    /// Action `i`.
    Act(usize),
}

/// A tree of `N` pairs in bonsai-bt 0.14, reactive: `Sequence(..)` of `Select(..)`,
/// both with `.memory(false)`.
pub struct Bonsai<const N: usize> {
    bt: bonsai_bt::BT<Leaf, PeerWorld<N>>,
    event: bonsai_bt::Event,
}

impl<const N: usize> Default for Bonsai<N> {
    fn default() -> Self {
        use bonsai_bt::{Action, Select, Sequence};
        let pairs = (0..N)
            .map(|i| Select(vec![Action(Leaf::Cond(i)), Action(Leaf::Act(i))]).memory(false))
            .collect();
        let root = Sequence(pairs).memory(false);
        Bonsai {
            bt: bonsai_bt::BT::new(root, PeerWorld::default()),
            event: bonsai_bt::Event::zero_dt_args(),
        }
    }
}

impl<const N: usize> Bonsai<N> {
    /// Ticks the tree once. bonsai-bt's tree stops after Success or Failure, so it is
    /// reset then, for the next cycle.
    #[inline]
    pub fn tick(&mut self) -> Status {
        let mut leaf = |args: bonsai_bt::ActionArgs<bonsai_bt::Event, Leaf>,
                        w: &mut PeerWorld<N>| {
            let s = match *args.action {
                Leaf::Cond(i) => Status::from_bool(w.holds(i)),
                Leaf::Act(i) => w.act(i),
            };
            let s = match s {
                Status::Success => bonsai_bt::Status::Success,
                Status::Failure => bonsai_bt::Status::Failure,
                Status::Running => bonsai_bt::Status::Running,
            };
            (s, 0.0)
        };
        let (s, _) = self
            .bt
            .tick(&self.event, &mut leaf)
            .expect("reset after every finish");
        self.bt.blackboard_mut().end_tick();
        match s {
            bonsai_bt::Status::Running => Status::Running,
            finished => {
                self.bt.reset_bt();
                if finished == bonsai_bt::Status::Success {
                    Status::Success
                } else {
                    Status::Failure
                }
            }
        }
    }

    /// The world.
    pub fn world(&self) -> &World<N> {
        &self.bt.blackboard().world
    }

    /// The world, to disturb it.
    pub fn world_mut(&mut self) -> &mut World<N> {
        &mut self.bt.blackboard_mut().world
    }
}

/// A condition node of behavior-tree-lite.
struct LiteCond<const N: usize> {
    world: Rc<RefCell<PeerWorld<N>>>,
    i: usize,
}

impl<const N: usize> behavior_tree_lite::BehaviorNode for LiteCond<N> {
    fn tick(
        &mut self,
        _: behavior_tree_lite::BehaviorCallback,
        _: &mut behavior_tree_lite::Context,
    ) -> behavior_tree_lite::BehaviorResult {
        if self.world.borrow_mut().holds(self.i) {
            behavior_tree_lite::BehaviorResult::Success
        } else {
            behavior_tree_lite::BehaviorResult::Fail
        }
    }
}

/// An action node of behavior-tree-lite.
struct LiteAct<const N: usize> {
    world: Rc<RefCell<PeerWorld<N>>>,
    i: usize,
}

impl<const N: usize> behavior_tree_lite::BehaviorNode for LiteAct<N> {
    fn tick(
        &mut self,
        _: behavior_tree_lite::BehaviorCallback,
        _: &mut behavior_tree_lite::Context,
    ) -> behavior_tree_lite::BehaviorResult {
        match self.world.borrow_mut().act(self.i) {
            Status::Success => behavior_tree_lite::BehaviorResult::Success,
            Status::Failure => behavior_tree_lite::BehaviorResult::Fail,
            Status::Running => behavior_tree_lite::BehaviorResult::Running,
        }
    }
}

/// A tree of `N` pairs in behavior-tree-lite 0.3: a `ReactiveSequence` of
/// `ReactiveFallback`s, loaded from its text format (the reactive nodes are only
/// reachable through its registry).
pub struct Lite<const N: usize> {
    root: behavior_tree_lite::BehaviorNodeContainer,
    ctx: behavior_tree_lite::Context,
    world: Rc<RefCell<PeerWorld<N>>>,
}

impl<const N: usize> Default for Lite<N> {
    fn default() -> Self {
        use behavior_tree_lite::{Registry, boxify, load, parse_file};
        let world = Rc::new(RefCell::new(PeerWorld::default()));
        let mut registry = Registry::default();
        let mut text = String::from("tree main = ReactiveSequence {\n");
        for i in 0..N {
            let w = world.clone();
            registry.register(
                format!("C{i}"),
                boxify(move || LiteCond {
                    world: w.clone(),
                    i,
                }),
            );
            let w = world.clone();
            registry.register(
                format!("A{i}"),
                boxify(move || LiteAct {
                    world: w.clone(),
                    i,
                }),
            );
            text.push_str(&format!(
                "  ReactiveFallback {{\n    C{i}\n    A{i}\n  }}\n"
            ));
        }
        text.push_str("}\n");
        let (_, source) = parse_file(&text).expect("the tree text parses");
        let root = load(&source, &registry, false).expect("the tree loads");
        Lite {
            root,
            ctx: behavior_tree_lite::Context::default(),
            world,
        }
    }
}

impl<const N: usize> Lite<N> {
    /// Ticks the tree once.
    #[inline]
    pub fn tick(&mut self) -> Status {
        let s = self.root.tick(&mut |_| None, &mut self.ctx);
        self.world.borrow_mut().end_tick();
        match s {
            behavior_tree_lite::BehaviorResult::Success => Status::Success,
            behavior_tree_lite::BehaviorResult::Fail => Status::Failure,
            behavior_tree_lite::BehaviorResult::Running => Status::Running,
        }
    }

    /// The counts of the world.
    pub fn counts(&self) -> (u64, u64, u64) {
        self.world.borrow().world.counts()
    }

    /// Disturbs the world: action `i` no longer counts as completed.
    pub fn undo(&mut self, i: usize) {
        self.world.borrow_mut().world.undo(i);
    }
}
