//! Disassembly graphs as Graphviz files, in the authors' style (docs/notes/formats.md
//! §2): one node per configuration labelled with every piece's offset, the assembled state
//! green, targets red, single pieces pink, and the edges of the disassembly path blue.
//!
//! Kernel file: node IDs in BFS order from the root; each target is followed by a pseudo node
//! (its ID written twice, e.g. `4242`) for "the group has left", whose label shows ±∞ on the
//! removal axis. Unlike the authors' files the sign is the true one (they print +∞ for a removal
//! along −x), and a pseudo ID that would collide with a real one is written as `"r<ID>"`.
//! Complete file: kernel nodes first, then every sub-search's nodes, then single pieces.

use std::collections::{HashSet, VecDeque};
use std::fmt::Write;

use interlock_solver::{Analysis, GraphRef, NodeId, SearchGraph, SeparatedPart};

const ROOT: &str = "#96FF96";
const TARGET: &str = "#FF9696";
const PIECE: &str = "#FF96FF";
const END: &str = "#9696FF";
const BLUE: &str = "[color=\"#1E96FF\", penwidth=4.0]";
const BLACK: &str = "[color=black]";

/// Node IDs in BFS order from the root over the links in creation order, as the authors number
/// them: `order[i]` is the node with ID `i`, and `id[node]` its ID.
fn bfs_numbering(g: &SearchGraph, adjacency: &[Vec<NodeId>]) -> (Vec<NodeId>, Vec<u32>) {
    let mut id = vec![u32::MAX; g.len()];
    let mut order = Vec::with_capacity(g.len());
    let mut queue = VecDeque::from([0 as NodeId]);
    id[0] = 0;
    while let Some(v) = queue.pop_front() {
        order.push(v);
        for &w in &adjacency[v as usize] {
            if id[w as usize] == u32::MAX {
                id[w as usize] = (order.len() + queue.len()) as u32;
                queue.push_back(w);
            }
        }
    }
    (order, id)
}

fn label(pieces: &[u8], offsets: &[[i16; 3]], removed: Option<(u32, usize, i32)>) -> String {
    let mut s = String::new();
    for (i, (&p, o)) in pieces.iter().zip(offsets).enumerate() {
        let _ = write!(s, "P{}:", p + 1);
        for (axis, &v) in o.iter().enumerate() {
            match removed {
                Some((group, a, sign)) if group & (1 << i) != 0 && a == axis => {
                    s.push_str(if sign > 0 { " +∞" } else { " -∞" })
                }
                _ => {
                    let _ = write!(s, " {v}");
                }
            }
        }
        s.push_str(" \n");
    }
    s
}

fn node_line(out: &mut String, id: &str, label: &str, fill: Option<&str>) {
    let _ = write!(out, "{id} [label = \"{label}\"");
    if let Some(c) = fill {
        let _ = write!(out, ",  style=\"filled\", fillcolor = \"{c}\"");
    }
    out.push_str("];\n");
}

/// Edges of `g` on the creation path from its root to `node`, as (min, max) node pairs.
fn path_edges(g: &SearchGraph, node: NodeId) -> HashSet<(NodeId, NodeId)> {
    g.path_to(node).windows(2).map(|w| (w[0].min(w[1]), w[0].max(w[1]))).collect()
}

/// The kernel graph of `analysis` as a Graphviz file.
pub fn kernel_graph_dot(analysis: &Analysis) -> String {
    let g = analysis.kernel.graph();
    let adjacency = g.adjacency();
    let (order, id) = bfs_numbering(g, &adjacency);
    let n = g.len() as u64;
    let chosen = analysis.kernel.nearest_target();
    let blue = chosen.map(|t| path_edges(g, t)).unwrap_or_default();
    let pseudo_id = |v: NodeId| {
        let i = id[v as usize];
        let doubled = format!("{i}{i}");
        if doubled.parse::<u64>().is_ok_and(|d| d < n) { format!("\"r{i}\"") } else { doubled }
    };
    let mut out = String::from("graph G {\ncolor = \"black\"\n");
    for &v in &order {
        let offsets = g.offsets(v);
        node_line(&mut out, &id[v as usize].to_string(), &label(g.pieces(), offsets, None), (v == 0).then_some(ROOT));
        if let Some(r) = g.removal(v) {
            let d = r.direction();
            let l = label(g.pieces(), offsets, Some((r.group, d.axis().index(), d.sign())));
            node_line(&mut out, &pseudo_id(v), &l, Some(TARGET));
        }
    }
    out.push_str("edge [style=bold];\n");
    for &v in &order {
        let mut any = false;
        for &w in &adjacency[v as usize] {
            if id[w as usize] > id[v as usize] {
                let colour = if blue.contains(&(v.min(w), v.max(w))) { BLUE } else { BLACK };
                let _ = writeln!(out, "{} -- {} {colour};", id[v as usize], id[w as usize]);
                any = true;
            }
        }
        if any {
            out.push('\n');
        }
        if g.removal(v).is_some() {
            let colour = if Some(v) == chosen { BLUE } else { BLACK };
            let _ = writeln!(out, "{} -- {} {colour};\n", id[v as usize], pseudo_id(v));
        }
    }
    out.push_str("}\n");
    out
}

/// The complete disassembly graph of `analysis` (kernel, every sub-search, single pieces) as a
/// Graphviz file; just the kernel's real nodes when there is no removal.
pub fn complete_graph_dot(analysis: &Analysis) -> String {
    let kernel = analysis.kernel.graph();
    let (order, kid) = bfs_numbering(kernel, &kernel.adjacency());
    let empty = Vec::new();
    let (parts, separations) = match &analysis.disassembly {
        Some(d) => (&d.parts, &d.separations),
        None => (&empty, &Vec::new()),
    };
    // IDs: kernel in BFS order, then each part in creation order, then single pieces.
    let mut base = vec![kernel.len() as u32];
    for p in parts {
        base.push(base.last().copied().unwrap_or(0) + p.len() as u32);
    }
    let global = |which: GraphRef, v: NodeId| match which {
        GraphRef::Kernel => kid[v as usize],
        GraphRef::Part(i) => base[i] + v,
    };
    let mut next_single = *base.last().unwrap_or(&0);
    let mut blue: HashSet<(u32, u32)> = HashSet::new();
    let mut edges: Vec<(u32, u32)> = Vec::new();
    let mut out = String::from("graph G {\ncolor = \"black\"\n");
    for &v in &order {
        let fill = if v == 0 {
            Some(ROOT)
        } else if kernel.removal(v).is_some() {
            Some(TARGET)
        } else {
            None
        };
        node_line(&mut out, &kid[v as usize].to_string(), &label(kernel.pieces(), kernel.offsets(v), None), fill);
    }
    for &[a, b] in kernel.edges() {
        edges.push((kid[a as usize], kid[b as usize]));
    }
    if let Some(t) = analysis.kernel.nearest_target() {
        blue.extend(path_edges(kernel, t).into_iter().map(|(a, b)| (kid[a as usize], kid[b as usize])));
    }
    for (i, p) in parts.iter().enumerate() {
        for v in 0..p.len() as NodeId {
            let fill = p.removal(v).is_some().then_some(TARGET);
            node_line(&mut out, &(base[i] + v).to_string(), &label(p.pieces(), p.offsets(v), None), fill);
        }
        edges.extend(p.edges().iter().map(|&[a, b]| (base[i] + a, base[i] + b)));
        if let Some(stop) = p.first_removal() {
            blue.extend(path_edges(p, stop).into_iter().map(|(a, b)| (base[i] + a, base[i] + b)));
        }
    }
    let singles = separations
        .iter()
        .flat_map(|s| [&s.remaining, &s.removed])
        .filter(|p| matches!(p, SeparatedPart::Piece { .. }))
        .count();
    for s in separations {
        let from = global(s.graph, s.node);
        for part in [&s.remaining, &s.removed] {
            let to = match part {
                SeparatedPart::Assembly { index } => base[*index],
                SeparatedPart::Piece { piece, offset } => {
                    let id = next_single;
                    next_single += 1;
                    let fill = if (id - base[parts.len()]) as usize + 1 == singles { END } else { PIECE };
                    node_line(&mut out, &id.to_string(), &label(&[*piece as u8], &[*offset], None), Some(fill));
                    id
                }
                SeparatedPart::Pending { .. } => continue,
            };
            edges.push((from, to));
            blue.insert((from.min(to), from.max(to)));
        }
    }
    out.push_str("edge [style=bold];\n");
    edges.sort_by_key(|&(a, b)| (a.min(b), a.max(b)));
    for (a, b) in edges {
        let (a, b) = (a.min(b), a.max(b));
        let colour = if blue.contains(&(a, b)) { BLUE } else { BLACK };
        let _ = writeln!(out, "{a} -- {b} {colour};");
    }
    out.push_str("}\n");
    out
}
