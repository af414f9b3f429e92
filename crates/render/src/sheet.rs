//! An instruction sheet to print and ship with a puzzle: one PDF with the assembled puzzle, the
//! pieces apart with their numbers and colours, and every step of the disassembly in order,
//! each picture captioned with its move (the solution, read backwards, is the assembly).
//!
//! The pictures are the ones `interlock render` writes ([`render`](crate::render) of the same
//! frames), embedded losslessly; the text uses the PDF's built-in Helvetica, so the file needs
//! no fonts and opens in any viewer. A4 portrait, six steps a page. Hand-written on
//! `pdf-writer` (typst's low-level PDF writer): no crate lays out a picture book like this.

use std::io::Write;

use interlock_model::Puzzle;
use interlock_solver::Plan;
use pdf_writer::{Content, Filter, Finish, Name, Pdf, Rect, Ref, Str};

use crate::scene::{Frame, Scene, piece_rgb, plan_frames, render};

/// A4 in points.
const PAGE: [f32; 2] = [595.0, 842.0];
const MARGIN: f32 = 40.0;
/// Steps per page: two columns of three.
const STEPS_PER_PAGE: usize = 6;
/// Pixels of the pictures: the big ones and the steps.
const BIG: [u32; 2] = [960, 660];
const SMALL: [u32; 2] = [600, 450];

/// What the sheet says about the puzzle.
#[derive(Clone, Debug)]
pub struct SheetText {
    /// Its name (the file's stem).
    pub title: String,
    /// Its level of difficulty, when it has one.
    pub level: Option<usize>,
}

/// Text for the built-in font: Latin-1 only (anything else becomes '?').
fn latin1(s: &str) -> Vec<u8> {
    s.chars().map(|c| if (c as u32) < 256 { c as u8 } else { b'?' }).collect()
}

/// The caption of step `i` (from 1).
fn caption(i: usize, step: &interlock_solver::PlanStep) -> String {
    let pieces: Vec<String> = step.pieces.iter().map(|p| (p + 1).to_string()).collect();
    let who = if pieces.len() == 1 { format!("piece {}", pieces[0]) } else { format!("pieces {}", pieces.join(", ")) };
    match step.distance {
        None => format!("{i}. {who} come{} out along {}", if pieces.len() == 1 { "s" } else { "" }, step.direction),
        Some(d) => format!("{i}. {who} move{} {} by {d}", if pieces.len() == 1 { "s" } else { "" }, step.direction),
    }
}

/// A picture drawn for the sheet: its RGB samples, deflated, and its size.
struct Picture {
    deflated: Vec<u8>,
    size: [u32; 2],
}

fn picture(puzzle: &Puzzle, frame: &Frame, size: [u32; 2]) -> Option<Picture> {
    let pixmap = render(puzzle, frame, size[0], size[1])?;
    // The background is opaque, so the alpha can go.
    let rgb: Vec<u8> = pixmap.data().chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
    let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
    z.write_all(&rgb).ok()?;
    Some(Picture { deflated: z.finish().ok()?, size })
}

/// One page being laid out: its content and the pictures it shows.
struct PageBuilder {
    content: Content,
    pictures: Vec<(Name<'static>, usize)>,
}

/// Names for the pictures of a page (at most [`STEPS_PER_PAGE`] + 2).
const IMAGE_NAMES: [&[u8]; 8] = [b"Im0", b"Im1", b"Im2", b"Im3", b"Im4", b"Im5", b"Im6", b"Im7"];

impl PageBuilder {
    fn new() -> PageBuilder {
        PageBuilder { content: Content::new(), pictures: Vec::new() }
    }

    fn text(&mut self, x: f32, y: f32, size: f32, text: &str) {
        self.content.set_fill_rgb(0.1, 0.1, 0.12);
        self.content.begin_text();
        self.content.set_font(Name(b"F1"), size);
        self.content.next_line(x, y);
        self.content.show(Str(&latin1(text)));
        self.content.end_text();
    }

    /// Picture number `index` fitted in the box at (x, y) of `w` × `h`, keeping its proportions.
    fn image(&mut self, index: usize, size: [u32; 2], [x, y, w, h]: [f32; 4]) {
        let name = Name(IMAGE_NAMES[self.pictures.len()]);
        let scale = (w / size[0] as f32).min(h / size[1] as f32);
        let (iw, ih) = (size[0] as f32 * scale, size[1] as f32 * scale);
        self.content.save_state();
        self.content.transform([iw, 0.0, 0.0, ih, x + (w - iw) / 2.0, y + (h - ih) / 2.0]);
        self.content.x_object(name);
        self.content.restore_state();
        self.pictures.push((name, index));
    }

    fn swatch(&mut self, x: f32, y: f32, rgb: (u8, u8, u8)) {
        let c = |v: u8| f32::from(v) / 255.0;
        self.content.set_fill_rgb(c(rgb.0), c(rgb.1), c(rgb.2));
        self.content.rect(x, y, 12.0, 12.0);
        self.content.fill_nonzero();
    }
}

/// The instruction sheet of `puzzle` taken apart by `plan`, as PDF bytes; `None` when a
/// picture cannot be drawn.
pub fn instruction_sheet(puzzle: &Puzzle, plan: &Plan, text: &SheetText) -> Option<Vec<u8>> {
    use rayon::prelude::*;
    let steps = plan_frames(puzzle, plan);
    let mut frames: Vec<(Frame, [u32; 2])> = vec![
        (Frame::fitted(puzzle, Scene::assembled(puzzle)), BIG),
        (Frame::fitted(puzzle, Scene::exploded(puzzle, 2.2)), BIG),
    ];
    frames.extend(steps.into_iter().map(|f| (f, SMALL)));
    let pictures: Vec<Picture> =
        frames.par_iter().map(|(f, size)| picture(puzzle, f, *size)).collect::<Option<Vec<_>>>()?;

    let [pw, ph] = PAGE;
    let mut pages = Vec::new();
    // Page 1: the puzzle and its pieces.
    let mut first = PageBuilder::new();
    first.text(MARGIN, ph - MARGIN - 10.0, 20.0, &text.title);
    let [w, h, d] = puzzle.dims().as_array();
    let level = text.level.map_or("no piece can be taken out".to_string(), |l| {
        format!("level {l}: the first piece comes out after {l} move{}", if l == 1 { "" } else { "s" })
    });
    first.text(
        MARGIN,
        ph - MARGIN - 32.0,
        11.0,
        &format!("{} pieces, {w} x {h} x {d} voxels, {level}", puzzle.num_pieces()),
    );
    let box_h = (ph - 2.0 * MARGIN - 150.0) / 2.0;
    first.text(MARGIN, ph - MARGIN - 58.0, 12.0, "Assembled");
    first.image(0, BIG, [MARGIN, ph - MARGIN - 62.0 - box_h, pw - 2.0 * MARGIN, box_h]);
    let below = ph - MARGIN - 62.0 - box_h;
    first.text(MARGIN, below - 18.0, 12.0, "The pieces");
    first.image(1, BIG, [MARGIN, below - 22.0 - box_h + 40.0, pw - 2.0 * MARGIN, box_h - 40.0]);
    let sizes = puzzle.piece_sizes();
    for (p, &size) in sizes.iter().enumerate() {
        let (col, row) = (p % 4, p / 4);
        let (x, y) = (MARGIN + col as f32 * 130.0, MARGIN + 8.0 + (4 - row.min(4)) as f32 * 16.0);
        first.swatch(x, y, piece_rgb(p));
        first.text(x + 16.0, y + 2.0, 10.0, &format!("piece {}: {size} voxels", p + 1));
    }
    pages.push(first);
    // The steps, six a page.
    let captions: Vec<String> = plan.steps.iter().enumerate().map(|(i, s)| caption(i + 1, s)).collect();
    for (chunk, start) in captions.chunks(STEPS_PER_PAGE).zip((0..).step_by(STEPS_PER_PAGE)) {
        let mut page = PageBuilder::new();
        let last = (start + chunk.len()).min(captions.len());
        page.text(
            MARGIN,
            ph - MARGIN - 10.0,
            14.0,
            &format!("Taking it apart: steps {} to {last} of {}", start + 1, captions.len()),
        );
        let cell_w = (pw - 2.0 * MARGIN - 20.0) / 2.0;
        let cell_h = (ph - 2.0 * MARGIN - 40.0) / 3.0;
        for (k, c) in chunk.iter().enumerate() {
            let (col, row) = (k % 2, k / 2);
            let x = MARGIN + col as f32 * (cell_w + 20.0);
            let top = ph - MARGIN - 30.0 - row as f32 * cell_h;
            page.text(x, top - 14.0, 10.5, c);
            page.image(2 + start + k, SMALL, [x, top - cell_h + 6.0, cell_w, cell_h - 26.0]);
        }
        pages.push(page);
    }
    if plan.steps.is_empty() {
        pages[0].text(MARGIN, MARGIN - 20.0, 10.0, "No disassembly plan: the puzzle does not come apart.");
    }

    let mut pdf = Pdf::new();
    let mut next = 1;
    let mut id = || {
        next += 1;
        Ref::new(next)
    };
    let (catalog, tree, font) = (Ref::new(1), id(), id());
    let image_ids: Vec<Ref> = pictures.iter().map(|_| id()).collect();
    let page_ids: Vec<(Ref, Ref)> = pages.iter().map(|_| (id(), id())).collect();
    pdf.catalog(catalog).pages(tree);
    pdf.pages(tree).kids(page_ids.iter().map(|p| p.0)).count(pages.len() as i32);
    pdf.type1_font(font).base_font(Name(b"Helvetica")).encoding_predefined(Name(b"WinAnsiEncoding"));
    for (pic, &image) in pictures.iter().zip(&image_ids) {
        let mut x = pdf.image_xobject(image, &pic.deflated);
        x.filter(Filter::FlateDecode);
        x.width(pic.size[0] as i32);
        x.height(pic.size[1] as i32);
        x.color_space().device_rgb();
        x.bits_per_component(8);
        x.finish();
    }
    for (page, &(page_id, content_id)) in pages.into_iter().zip(&page_ids) {
        let mut p = pdf.page(page_id);
        p.media_box(Rect::new(0.0, 0.0, pw, ph));
        p.parent(tree);
        p.contents(content_id);
        let mut resources = p.resources();
        resources.fonts().pair(Name(b"F1"), font);
        let mut xobjects = resources.x_objects();
        for (name, index) in &page.pictures {
            xobjects.pair(*name, image_ids[*index]);
        }
        xobjects.finish();
        resources.finish();
        p.finish();
        pdf.stream(content_id, &page.content.finish());
    }
    Some(pdf.finish())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn captions_say_who_moves_where_and_text_stays_latin1() {
        let step = interlock_solver::PlanStep {
            pieces: vec![1],
            direction: interlock_model::Direction::PosX,
            distance: Some(2),
            removed: false,
            subassembly: vec![0, 1],
        };
        assert_eq!(caption(3, &step), "3. piece 2 moves +x by 2");
        let out = interlock_solver::PlanStep { pieces: vec![0, 2], distance: None, removed: true, ..step };
        assert_eq!(caption(4, &out), "4. pieces 1, 3 come out along +x");
        assert_eq!(latin1("a × b"), b"a \xd7 b");
        assert_eq!(latin1("→"), b"?");
    }
}
