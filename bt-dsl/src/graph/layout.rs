//! A tidy-tree layout: where each box of a diagram goes, children left to right below
//! their parent, without Graphviz.
//!
//! The layout follows Reingold and Tilford's idea. Each subtree is laid out on its own
//! and summarised by its *contour*: the leftmost and rightmost extent of its boxes at
//! each depth. Siblings are then pushed apart, left to right, just enough that no depth
//! of one overlaps the next by less than [`GAP`], and the parent is centred over its
//! first and last child. Subtrees keep their shape wherever they end up, so two equal
//! subtrees are drawn alike, and the width grows with the tree's leaves rather than with
//! its depth. The cost is one pass over the nodes plus, per sibling, a walk down the
//! shorter of two contours: fine for thousands of nodes.

/// Horizontal space between neighbouring boxes of one row.
pub const GAP: f64 = 14.0;

/// Vertical space between the bottom of the tallest box of a row and the next row.
pub const ROW_GAP: f64 = 36.0;

/// A box to place: its size and its children, in order.
#[derive(Debug, Clone, PartialEq)]
pub struct Item {
    /// Width and height of the box.
    pub size: (f64, f64),
    /// Indices of the children in the slice given to [`layout`].
    pub children: Vec<usize>,
}

/// Where a box went: the centre of its top edge, and its size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placed {
    /// Horizontal centre.
    pub x: f64,
    /// Top edge.
    pub y: f64,
    /// Width.
    pub width: f64,
    /// Height.
    pub height: f64,
}

/// A laid-out tree: one [`Placed`] per item, and the extent of the drawing, which starts
/// at `(0, 0)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// The boxes, in the order of the items.
    pub boxes: Vec<Placed>,
    /// The width of the drawing.
    pub width: f64,
    /// The height of the drawing.
    pub height: f64,
}

/// Lays out the tree of `items` whose root is `root`. Every item reachable from `root`
/// gets a box; the others keep a zero-sized box at the origin.
pub fn layout(items: &[Item], root: usize) -> Layout {
    let depths = depths(items, root);
    // One row per depth, as tall as its tallest box.
    let rows = depths.iter().flatten().max().map_or(0, |d| d + 1);
    let mut row_height = vec![0.0_f64; rows];
    for (item, depth) in items.iter().zip(&depths) {
        if let Some(d) = depth {
            row_height[*d] = row_height[*d].max(item.size.1);
        }
    }
    let mut row_top = Vec::with_capacity(rows);
    let mut y = 0.0;
    for height in &row_height {
        row_top.push(y);
        y += height + ROW_GAP;
    }

    // Offsets of each child from its parent, then absolute positions from the root down.
    let mut offset = vec![0.0; items.len()];
    let contour = place(items, root, &mut offset);
    let left = contour.iter().map(|(l, _)| *l).fold(0.0, f64::min);
    let right = contour.iter().map(|(_, r)| *r).fold(0.0, f64::max);
    let mut boxes = vec![
        Placed {
            x: 0.0,
            y: 0.0,
            width: 0.0,
            height: 0.0
        };
        items.len()
    ];
    let mut stack = vec![(root, -left)];
    while let Some((node, x)) = stack.pop() {
        let depth = depths[node].unwrap_or(0);
        let (width, height) = items[node].size;
        boxes[node] = Placed {
            x,
            // Boxes are centred vertically in their row.
            y: row_top[depth] + (row_height[depth] - height) / 2.0,
            width,
            height,
        };
        for &child in &items[node].children {
            stack.push((child, x + offset[child]));
        }
    }
    Layout {
        boxes,
        width: right - left,
        height: (y - ROW_GAP).max(0.0),
    }
}

/// The depth of every item below `root`, `None` for the others.
fn depths(items: &[Item], root: usize) -> Vec<Option<usize>> {
    let mut depths = vec![None; items.len()];
    let mut stack = vec![(root, 0)];
    while let Some((node, depth)) = stack.pop() {
        if depths[node].is_some() {
            continue; // not a tree: draw each item once
        }
        depths[node] = Some(depth);
        for &child in &items[node].children {
            stack.push((child, depth + 1));
        }
    }
    depths
}

/// Lays out the subtree of `node`: records each child's offset from `node` in `offset`
/// and returns the subtree's contour, `(left, right)` per depth from `node`'s, relative
/// to `node`'s centre.
fn place(items: &[Item], node: usize, offset: &mut [f64]) -> Vec<(f64, f64)> {
    let half = items[node].size.0 / 2.0;
    let children = &items[node].children;
    if children.is_empty() {
        return vec![(-half, half)];
    }
    // The children's contour so far, relative to the first child's centre.
    let mut together: Vec<(f64, f64)> = Vec::new();
    let mut positions = Vec::with_capacity(children.len());
    for &child in children {
        let contour = place(items, child, offset);
        let shift = together
            .iter()
            .zip(&contour)
            .map(|((_, right), (left, _))| right - left + GAP)
            .fold(if together.is_empty() { 0.0 } else { f64::MIN }, f64::max);
        for (depth, (left, right)) in contour.into_iter().enumerate() {
            let (left, right) = (left + shift, right + shift);
            match together.get_mut(depth) {
                Some(extent) => extent.1 = right,
                None => together.push((left, right)),
            }
        }
        positions.push(shift);
    }
    let middle = (positions[0] + positions[positions.len() - 1]) / 2.0;
    for (&child, position) in children.iter().zip(&positions) {
        offset[child] = position - middle;
    }
    let mut contour = Vec::with_capacity(together.len() + 1);
    contour.push((-half, half));
    contour.extend(
        together
            .into_iter()
            .map(|(left, right)| (left - middle, right - middle)),
    );
    contour
}

#[cfg(test)]
mod tests {
    use super::*;

    fn item(width: f64, children: &[usize]) -> Item {
        Item {
            size: (width, 20.0),
            children: children.to_vec(),
        }
    }

    /// Whether any two boxes of one row overlap or come closer than the gap.
    fn crowded(layout: &Layout) -> bool {
        let boxes = &layout.boxes;
        boxes.iter().enumerate().any(|(i, a)| {
            boxes[i + 1..]
                .iter()
                .any(|b| a.y == b.y && (a.x - b.x).abs() < (a.width + b.width) / 2.0 + GAP - 1e-9)
        })
    }

    #[test]
    fn children_go_left_to_right_below_a_centred_parent() {
        let items = [
            item(30.0, &[1, 2, 3]),
            item(40.0, &[]),
            item(20.0, &[]),
            item(60.0, &[]),
        ];
        let layout = layout(&items, 0);
        let [root, a, b, c] = [0, 1, 2, 3].map(|i| layout.boxes[i]);
        assert!(a.x < b.x && b.x < c.x);
        assert_eq!(b.x - a.x, 20.0 + 10.0 + GAP);
        assert_eq!(c.x - b.x, 10.0 + 30.0 + GAP);
        assert_eq!(root.x, (a.x + c.x) / 2.0);
        assert!(a.y > root.y);
        assert_eq!(a.y, c.y);
        assert_eq!(a.x - a.width / 2.0, 0.0, "the drawing starts at x = 0");
        assert_eq!(layout.width, c.x + c.width / 2.0);
        assert_eq!(layout.height, 20.0 + ROW_GAP + 20.0);
        assert!(!crowded(&layout));
    }

    #[test]
    fn subtrees_are_pushed_apart_by_their_deepest_overlap() {
        // Two children whose own children are wider than they are: the subtrees, not the
        // children, decide the spacing.
        let items = [
            item(10.0, &[1, 2]),
            item(10.0, &[3, 4]),
            item(10.0, &[5, 6]),
            item(50.0, &[]),
            item(50.0, &[]),
            item(50.0, &[]),
            item(50.0, &[]),
        ];
        let layout = layout(&items, 0);
        assert!(!crowded(&layout));
        assert_eq!(layout.boxes[5].x - layout.boxes[4].x, 50.0 + GAP);
        assert_eq!(layout.width, 4.0 * 50.0 + 3.0 * GAP);
    }

    #[test]
    fn a_thousand_nodes_do_not_overlap() {
        // A full ternary tree of depth 6 (1,093 nodes) with labels of varied widths.
        let mut items = vec![item(30.0, &[])];
        let mut level = vec![0];
        for _ in 0..6 {
            let mut next = Vec::new();
            for parent in level {
                for k in 0..3 {
                    let id = items.len();
                    items.push(item(20.0 + ((id * 7 + k) % 9) as f64 * 10.0, &[]));
                    items[parent].children.push(id);
                    next.push(id);
                }
            }
            level = next;
        }
        let layout = layout(&items, 0);
        assert_eq!(items.len(), 1093);
        assert!(!crowded(&layout));
        for (item, placed) in items.iter().zip(&layout.boxes) {
            for &child in &item.children {
                assert!(layout.boxes[child].y > placed.y, "children are below");
            }
            for pair in item.children.windows(2) {
                assert!(layout.boxes[pair[0]].x < layout.boxes[pair[1]].x);
            }
        }
    }
}
