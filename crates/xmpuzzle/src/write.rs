//! Writing `.xmpuzzle` files: gzip-compressed XML, as BurrTools saves them.

use std::fmt::Write as _;
use std::io::Write as _;

use crate::{CellState, XmPuzzle};

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// The file's XML text.
pub fn xml_text(xm: &XmPuzzle) -> String {
    let mut s = String::from("<?xml version=\"1.0\"?>\n<puzzle version=\"2\">\n<gridType type=\"0\"/>\n<shapes>\n");
    for shape in &xm.shapes {
        let [x, y, z] = shape.dims;
        let _ = write!(s, "<voxel x=\"{x}\" y=\"{y}\" z=\"{z}\" type=\"0\"");
        if shape.hotspot != [0; 3] {
            let [hx, hy, hz] = shape.hotspot;
            let _ = write!(s, " hx=\"{hx}\" hy=\"{hy}\" hz=\"{hz}\"");
        }
        if let Some(name) = &shape.name {
            let _ = write!(s, " name=\"{}\"", escape(name));
        }
        s.push('>');
        for (i, c) in shape.cells.iter().enumerate() {
            s.push(match c {
                CellState::Empty => '_',
                CellState::Filled => '#',
                CellState::Variable => '+',
            });
            if shape.colour(i) != 0 && *c != CellState::Empty {
                let _ = write!(s, "{}", shape.colour(i));
            }
        }
        s.push_str("</voxel>\n");
    }
    s.push_str("</shapes>\n<problems>\n");
    for p in &xm.problems {
        let solved = !p.assemblies.is_empty();
        s.push_str("<problem");
        if let Some(name) = &p.name {
            let _ = write!(s, " name=\"{}\"", escape(name));
        }
        if let Some(holes) = p.max_holes {
            let _ = write!(s, " maxHoles=\"{holes}\"");
        }
        let _ = writeln!(
            s,
            " state=\"{}\" assemblies=\"{}\" solutions=\"{}\" time=\"0\">",
            if solved { 2 } else { 0 },
            p.assemblies.len(),
            p.assemblies.len()
        );
        s.push_str("<shapes>");
        for part in &p.parts {
            let counts = if part.min == part.max {
                format!("count=\"{}\"", part.min)
            } else {
                format!("min=\"{}\" max=\"{}\"", part.min, part.max)
            };
            if part.groups.is_empty() {
                let _ = write!(s, "<shape id=\"{}\" {counts}/>", part.shape);
            } else {
                let _ = write!(s, "<shape id=\"{}\" {counts}>", part.shape);
                for (g, n) in &part.groups {
                    let _ = write!(s, "<group group=\"{g}\" count=\"{n}\"/>");
                }
                s.push_str("</shape>");
            }
        }
        let _ = write!(s, "</shapes>\n<result id=\"{}\"/>\n<bitmap>", p.result);
        // BurrTools' pairs number colours from 0: colour c (from 1, as voxels have it) is c − 1.
        for (piece, result) in &p.colour_pairs {
            let _ = write!(s, "<pair piece=\"{}\" result=\"{}\"/>", piece.saturating_sub(1), result.saturating_sub(1));
        }
        s.push_str("</bitmap>\n");
        if solved {
            s.push_str("<solutions>\n");
            for (i, a) in p.assemblies.iter().enumerate() {
                let words: Vec<String> = a
                    .iter()
                    .map(|pl| match pl {
                        Some(pl) => {
                            format!("{} {} {} {}", pl.position[0], pl.position[1], pl.position[2], pl.transform)
                        }
                        None => "x".to_string(),
                    })
                    .collect();
                let _ = writeln!(s, "<solution asmNum=\"{i}\"><assembly>{}</assembly></solution>", words.join(" "));
            }
            s.push_str("</solutions>\n");
        }
        s.push_str("</problem>\n");
    }
    s.push_str("</problems>\n");
    if let Some(c) = &xm.comment {
        let _ = writeln!(s, "<comment>{}</comment>", escape(c));
    }
    s.push_str("</puzzle>\n");
    s
}

/// The file's bytes: the XML text, gzip-compressed.
pub fn write_xmpuzzle(xm: &XmPuzzle) -> Vec<u8> {
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
    // Writing into a Vec cannot fail.
    let _ = gz.write_all(xml_text(xm).as_bytes());
    gz.finish().unwrap_or_default()
}
