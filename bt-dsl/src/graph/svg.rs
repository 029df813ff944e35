//! The diagram as SVG, laid out here by [`layout`](super::layout): `btc graph --format svg`.
//!
//! The boxes are sized from an estimate of their labels' widths (no font is at hand), in
//! the shapes of the dot output. Every node is a `<g class="bt-node bt-KIND"
//! data-node="ID">` holding its shape, its label and a `<title>` (the tooltip), where ID
//! is the node's index in its tree in depth-first pre-order: the id of the node in the
//! tree's `TreeInfo` table and in the `"nodes"` field of traces, which is how the trace
//! viewer finds the box of a node.

use std::fmt::Write as _;

use super::layout::{Item, Layout, layout};
use super::{Diagram, GraphError, Shape, diagram};
use crate::ir::Program;
use crate::xml::escape;

/// Space around the drawing and inside a cluster's frame.
const MARGIN: f64 = 8.0;
/// Height of a cluster's title line.
const TITLE: f64 = 22.0;
/// Horizontal space between clusters.
const CLUSTER_GAP: f64 = 24.0;

/// The tree named `tree` (or, without a name, the only tree or all of them, each in a
/// titled frame, side by side) as a standalone SVG document.
pub fn svg(program: &Program, tree: Option<&str>) -> Result<String, GraphError> {
    Ok(render(&diagram(program, tree)?))
}

/// The width the label `text` takes at `font_size`, estimated from its characters: no
/// font metrics are available, and an average Helvetica glyph is about 0.6 em wide.
fn text_width(text: &str, font_size: f64) -> f64 {
    text.chars().count() as f64 * font_size * 0.6
}

/// The size of a node's box.
fn size(label: &str, shape: Shape) -> (f64, f64) {
    let text = text_width(label, 12.0);
    match shape {
        Shape::Control => (36.0_f64.max(text_width(label, 16.0) + 12.0), 36.0),
        Shape::Decorator => (text + 40.0, 40.0),
        Shape::Action => (text + 20.0, 30.0),
        Shape::Condition => (text + 30.0, 32.0),
        Shape::Subtree => (text + 24.0, 30.0),
    }
}

/// A number as SVG wants it: at most one decimal, no trailing `.0`.
fn num(value: f64) -> String {
    let rounded = (value * 10.0).round() / 10.0;
    if rounded == rounded.trunc() {
        format!("{}", rounded as i64)
    } else {
        format!("{rounded:.1}")
    }
}

fn render(diagram: &Diagram<'_>) -> String {
    // Lay out each tree, then put the trees side by side.
    let layouts: Vec<Layout> = diagram
        .clusters
        .iter()
        .map(|cluster| {
            let first = cluster.nodes.first().map_or(0, |(id, _, _)| *id);
            let mut items: Vec<Item> = cluster
                .nodes
                .iter()
                .map(|(_, label, shape)| Item {
                    size: size(label, *shape),
                    children: Vec::new(),
                })
                .collect();
            for (from, to) in &cluster.edges {
                items[from - first].children.push(to - first);
            }
            layout(&items, 0)
        })
        .collect();
    let frame = if diagram.titled { MARGIN } else { 0.0 };
    let title = if diagram.titled { TITLE } else { 0.0 };
    let mut width = MARGIN;
    let mut height: f64 = 0.0;
    let mut origins = Vec::new();
    for (cluster, layout) in diagram.clusters.iter().zip(&layouts) {
        let title_width = text_width(&cluster.tree.name.name, 13.0);
        let inner = layout
            .width
            .max(if diagram.titled { title_width } else { 0.0 });
        origins.push((width, inner));
        width += inner + 2.0 * frame + CLUSTER_GAP;
        height = height.max(layout.height + 2.0 * frame + title);
    }
    let width = width - CLUSTER_GAP + MARGIN;
    let height = height + 2.0 * MARGIN;
    let name = match (diagram.titled, diagram.clusters.first()) {
        (false, Some(cluster)) => cluster.tree.name.name.as_str(),
        _ => "trees",
    };

    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" class="bt-graph" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="Helvetica, Arial, sans-serif" font-size="12">"#,
        w = num(width),
        h = num(height),
    );
    let _ = writeln!(out, "<title>{}</title>", escape(name));
    for ((cluster, layout), (left, inner)) in diagram.clusters.iter().zip(&layouts).zip(origins) {
        let tree = escape(&cluster.tree.name.name);
        let _ = writeln!(out, r#"<g class="bt-tree" data-tree="{tree}">"#);
        let top = MARGIN;
        if diagram.titled {
            let _ = writeln!(
                out,
                r##"<rect class="bt-frame" x="{}" y="{}" width="{}" height="{}" rx="6" fill="none" stroke="#999"/>"##,
                num(left),
                num(top),
                num(inner + 2.0 * frame),
                num(layout.height + 2.0 * frame + title),
            );
            let _ = writeln!(
                out,
                r#"<text class="bt-title" x="{}" y="{}" text-anchor="middle" font-size="13">{tree}</text>"#,
                num(left + frame + inner / 2.0),
                num(top + frame + 12.0),
            );
        }
        // Centre a tree narrower than its title under it.
        let dx = left + frame + (inner - layout.width) / 2.0;
        let dy = top + frame + title;
        for (from, to) in &cluster.edges {
            let first = cluster.nodes[0].0;
            let (a, b) = (layout.boxes[from - first], layout.boxes[to - first]);
            let _ = writeln!(
                out,
                r##"<path class="bt-edge" data-to="{}" d="M{} {}L{} {}" stroke="#444" fill="none"/>"##,
                to - first,
                num(dx + a.x),
                num(dy + a.y + a.height),
                num(dx + b.x),
                num(dy + b.y),
            );
        }
        for (index, ((_, label, shape), placed)) in
            cluster.nodes.iter().zip(&layout.boxes).enumerate()
        {
            node(&mut out, index, label, *shape, placed, dx, dy);
        }
        out.push_str("</g>\n");
    }
    out.push_str("</svg>\n");
    out
}

/// One node: its group, shape, label and tooltip.
fn node(
    out: &mut String,
    index: usize,
    label: &str,
    shape: Shape,
    placed: &super::layout::Placed,
    dx: f64,
    dy: f64,
) {
    let kind = match shape {
        Shape::Control => "control",
        Shape::Decorator => "decorator",
        Shape::Action => "action",
        Shape::Condition => "condition",
        Shape::Subtree => "subtree",
    };
    let label = escape(label);
    let (cx, top, w, h) = (dx + placed.x, dy + placed.y, placed.width, placed.height);
    let (left, cy) = (cx - w / 2.0, top + h / 2.0);
    let _ = writeln!(
        out,
        r#"<g class="bt-node bt-{kind}" data-node="{index}"><title>{label}</title>"#
    );
    let paint = r##"fill="#fff" stroke="#222" stroke-width="1.2""##;
    let body = match shape {
        Shape::Control | Shape::Action => format!(
            r#"<rect class="bt-shape" x="{}" y="{}" width="{}" height="{}" {paint}/>"#,
            num(left),
            num(top),
            num(w),
            num(h)
        ),
        Shape::Subtree => format!(
            r#"<rect class="bt-shape" x="{}" y="{}" width="{}" height="{}" rx="8" stroke-dasharray="5 3" {paint}/>"#,
            num(left),
            num(top),
            num(w),
            num(h)
        ),
        Shape::Condition => format!(
            r#"<ellipse class="bt-shape" cx="{}" cy="{}" rx="{}" ry="{}" {paint}/>"#,
            num(cx),
            num(cy),
            num(w / 2.0),
            num(h / 2.0)
        ),
        Shape::Decorator => format!(
            r#"<polygon class="bt-shape" points="{},{} {},{} {},{} {},{}" {paint}/>"#,
            num(cx),
            num(top),
            num(left + w),
            num(cy),
            num(cx),
            num(top + h),
            num(left),
            num(cy)
        ),
    };
    out.push_str(&body);
    let font = if shape == Shape::Control {
        r#" font-size="16" font-weight="bold""#
    } else {
        ""
    };
    let _ = writeln!(
        out,
        r#"<text x="{}" y="{}" text-anchor="middle" dominant-baseline="central"{font}>{label}</text></g>"#,
        num(cx),
        num(cy)
    );
}
