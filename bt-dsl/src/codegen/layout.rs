//! Where a tree keeps its state: node ids, element ids, regions and counters.
//!
//! An *element* is a node that can be the one Running thing of its region after a tick:
//! an action use, a subtree use, a parallel node, a retry/repeat waiting for its next
//! attempt, or a delay waiting for its time (a timeout is an element too, so that its
//! range is never empty and gives its deadline field a number, but it is never stored). Conditions never are, and sequences, fallbacks and the other decorators are
//! Running only through a descendant. A *region* is the root of the tree or one child of
//! a parallel; inside one region at most one element is Running after any tick, so the
//! whole state of a region is one id.
//!
//! Element ids are handed out 1..=K in depth-first pre-order, so the elements under any
//! node form one contiguous range: "was this node Running after the last tick" is a
//! range check on the region's previous id, and nothing else (memory indices, whether a
//! counter is still valid) needs to be stored.

use crate::ast::LeafKind;
use crate::ir::{Decorator, Node, Program};

/// An inclusive range of element ids.
pub(crate) type Range = (u32, u32);

/// The layout of one tree: every node in depth-first pre-order, with its place.
pub(crate) struct Layout<'p> {
    /// Every node; the index is the node id of the observer API and the info table.
    pub nodes: Vec<Slot<'p>>,
    /// For each region, whether any element lives in it (only those get a field).
    pub regions: Vec<bool>,
    /// The number of elements, K.
    pub elements: u32,
}

/// One node and where it sits.
pub(crate) struct Slot<'p> {
    /// The node.
    pub node: &'p Node,
    /// The parent's node id; `None` for the root.
    pub parent: Option<usize>,
    /// The children's node ids, left to right.
    pub children: Vec<usize>,
    /// The region whose state field records this node's Running element.
    pub region: usize,
    /// The node's own element id, if it is an element.
    pub element: Option<u32>,
    /// The element ids of the node and its descendants in the same or nested regions.
    pub range: Option<Range>,
    /// For a parallel node, the region of each child.
    pub child_regions: Vec<usize>,
}

impl<'p> Layout<'p> {
    /// Lays out the tree rooted at `root`, a tree of `program`.
    pub fn new(program: &Program, root: &'p Node) -> Self {
        let mut layout = Layout {
            nodes: Vec::new(),
            regions: vec![false],
            elements: 0,
        };
        layout.visit(program, root, None, 0);
        layout
    }

    fn visit(
        &mut self,
        program: &Program,
        node: &'p Node,
        parent: Option<usize>,
        region: usize,
    ) -> usize {
        let id = self.nodes.len();
        let first = self.elements + 1;
        let element = match node {
            Node::Leaf { decl, .. } => program.leaf(*decl).kind == LeafKind::Action,
            Node::Subtree { .. } | Node::Parallel { .. } => true,
            Node::Decorator { kind, .. } => matches!(
                kind,
                Decorator::Retry(_)
                    | Decorator::Repeat(_)
                    | Decorator::Timeout(_)
                    | Decorator::Delay(_)
            ),
            Node::Sequence { .. } | Node::Fallback { .. } => false,
        };
        let element = element.then(|| {
            self.elements += 1;
            self.regions[region] = true;
            self.elements
        });
        self.nodes.push(Slot {
            node,
            parent,
            children: Vec::new(),
            region,
            element,
            range: None,
            child_regions: Vec::new(),
        });
        let is_parallel = matches!(node, Node::Parallel { .. });
        for child in node.children() {
            let child_region = if is_parallel {
                self.regions.push(false);
                self.regions.len() - 1
            } else {
                region
            };
            let child_id = self.visit(program, child, Some(id), child_region);
            self.nodes[id].children.push(child_id);
            if is_parallel {
                self.nodes[id].child_regions.push(child_region);
            }
        }
        self.nodes[id].range = (first <= self.elements).then_some((first, self.elements));
        id
    }

    /// The element range covered by the children `from..` of node `id`.
    pub fn children_range(&self, id: usize, from: usize) -> Option<Range> {
        let children = &self.nodes[id].children[from.min(self.nodes[id].children.len())..];
        let mut ranges = children.iter().filter_map(|&c| self.nodes[c].range);
        let first = ranges.next()?;
        let last = ranges.next_back().unwrap_or(first);
        Some((first.0, last.1))
    }

    /// The smallest unsigned type that holds every element id.
    pub fn id_type(&self) -> UInt {
        UInt::fitting(u64::from(self.elements))
    }

    /// The retry and repeat nodes, with their element ids and counts.
    pub fn counters(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        self.nodes.iter().filter_map(|slot| match slot.node {
            Node::Decorator {
                kind: Decorator::Retry(n) | Decorator::Repeat(n),
                ..
            } => Some((slot.element.expect("retry and repeat are elements"), *n)),
            _ => None,
        })
    }

    /// The timing nodes, with their element ids: each keeps a deadline.
    pub fn timers(&self) -> impl Iterator<Item = u32> + '_ {
        self.nodes.iter().filter_map(|slot| match slot.node {
            Node::Decorator { kind, .. } if kind.is_timing() => slot.element,
            _ => None,
        })
    }

    /// The `parallel*` nodes, with their element ids and numbers of children: each
    /// keeps the results of the children that finished.
    pub fn memory_parallels(&self) -> impl Iterator<Item = (u32, usize)> + '_ {
        self.nodes.iter().filter_map(|slot| match slot.node {
            Node::Parallel {
                memory: true,
                children,
                ..
            } => Some((slot.element?, children.len())),
            _ => None,
        })
    }

    /// The uses of actions declared with a state, with their element ids and the state
    /// types.
    pub fn states<'a>(
        &'a self,
        program: &'a Program,
    ) -> impl Iterator<Item = (u32, &'a crate::ast::TypeText)> + 'a {
        self.nodes.iter().filter_map(|slot| match slot.node {
            Node::Leaf { decl, .. } => Some((slot.element?, program.leaf(*decl).state.as_ref()?)),
            _ => None,
        })
    }

    /// The subtree uses, with their element ids and tree indices.
    pub fn subtrees(&self) -> impl Iterator<Item = (u32, usize)> + '_ {
        self.nodes.iter().filter_map(|slot| match slot.node {
            Node::Subtree { tree, .. } => {
                Some((slot.element.expect("subtree uses are elements"), *tree))
            }
            _ => None,
        })
    }
}

/// An unsigned integer type of the generated state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum UInt {
    U8,
    U16,
    U32,
}

impl UInt {
    /// The smallest type that holds `max`.
    pub fn fitting(max: u64) -> Self {
        if max <= u64::from(u8::MAX) {
            UInt::U8
        } else if max <= u64::from(u16::MAX) {
            UInt::U16
        } else {
            UInt::U32
        }
    }

    /// The type's name.
    pub fn name(self) -> &'static str {
        match self {
            UInt::U8 => "u8",
            UInt::U16 => "u16",
            UInt::U32 => "u32",
        }
    }
}
