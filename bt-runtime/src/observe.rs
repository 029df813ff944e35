//! Observing ticks: the hooks a tree calls and the static tables that describe it.

use crate::Status;

/// Receives what a tree does during `tick_with` and `halt_with`.
///
/// Every method defaults to doing nothing, and `tick` uses [`NoObserver`], so a tree
/// ticked without an observer compiles to the same code as one with no hooks at all.
pub trait Observer {
    /// Called after the node `node` of `tree` returned `status`.
    #[inline(always)]
    fn on_tick(&mut self, tree: &'static TreeInfo, node: u16, status: Status) {
        let _ = (tree, node, status);
    }

    /// Called right after the halt hook of the Running leaf `node` of `tree` was called.
    #[inline(always)]
    fn on_halt(&mut self, tree: &'static TreeInfo, node: u16) {
        let _ = (tree, node);
    }

    /// Called right after the start hook of the action use `node` of `tree` was called:
    /// the use starts, and is ticked next (its `on_tick` follows).
    #[inline(always)]
    fn on_start(&mut self, tree: &'static TreeInfo, node: u16) {
        let _ = (tree, node);
    }
}

/// The observer that observes nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl Observer for NoObserver {}

impl<O: Observer + ?Sized> Observer for &mut O {
    #[inline(always)]
    fn on_tick(&mut self, tree: &'static TreeInfo, node: u16, status: Status) {
        (**self).on_tick(tree, node, status);
    }

    #[inline(always)]
    fn on_halt(&mut self, tree: &'static TreeInfo, node: u16) {
        (**self).on_halt(tree, node);
    }

    #[inline(always)]
    fn on_start(&mut self, tree: &'static TreeInfo, node: u16) {
        (**self).on_start(tree, node);
    }
}

/// The static description of a tree: its name and its nodes in depth-first order.
#[derive(Debug)]
pub struct TreeInfo {
    /// The tree's name, as written after `tree`.
    pub name: &'static str,
    /// Every node, indexed by its id; the root is node 0.
    pub nodes: &'static [NodeInfo],
}

/// One node of a [`TreeInfo`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct NodeInfo {
    /// The node's kind.
    pub kind: NodeKind,
    /// The leaf or tree name for leaves and subtree uses, with its arguments as written
    /// (`grasp(Hand::Left)`); the keyword for the other nodes (`sequence`, `retry(3)`).
    pub name: &'static str,
    /// The id of the parent node; `None` for the root.
    pub parent: Option<u16>,
    /// The 1-based line of the node in its source.
    pub line: u32,
    /// The 1-based column of the node in its source, counted in characters.
    pub column: u32,
}

impl NodeInfo {
    /// A node's entry; generated tables are lists of these.
    pub const fn new(
        kind: NodeKind,
        name: &'static str,
        parent: Option<u16>,
        line: u32,
        column: u32,
    ) -> Self {
        NodeInfo {
            kind,
            name,
            parent,
            line,
            column,
        }
    }
}

/// What kind of node a [`NodeInfo`] describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum NodeKind {
    /// `sequence`
    Sequence,
    /// `fallback`
    Fallback,
    /// `sequence*`
    SequenceWithMemory,
    /// `fallback*`
    FallbackWithMemory,
    /// `parallel(M)`
    Parallel,
    /// `invert`
    Invert,
    /// `force_success`
    ForceSuccess,
    /// `force_failure`
    ForceFailure,
    /// `retry(n)`
    Retry,
    /// `repeat(n)`
    Repeat,
    /// `parallel*(M)`
    ParallelWithMemory,
    /// `timeout(D)`
    Timeout,
    /// `delay(D)`
    Delay,
    /// A use of a declared condition.
    Condition,
    /// A use of a declared action.
    Action,
    /// A use of another tree.
    Subtree,
}
