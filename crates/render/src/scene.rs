//! Scenes, framing and painting.

use interlock_model::{Direction, Puzzle};
use interlock_solver::Plan;
use tiny_skia::{Color, FillRule, LineCap, Paint, PathBuilder, Pixmap, Stroke, Transform};

/// Okabe & Ito's colour-blind-safe palette (without black), then lighter and darker variants.
const PALETTE: [(u8, u8, u8); 7] =
    [(230, 159, 0), (86, 180, 233), (0, 158, 115), (240, 228, 66), (0, 114, 178), (213, 94, 0), (204, 121, 167)];

/// The colour of piece `p` (0-based) in every picture, as 8-bit RGB, so other views (the web
/// viewer) match the PNGs.
pub fn piece_rgb(p: usize) -> (u8, u8, u8) {
    let (r, g, b) = piece_colour(p);
    ((r * 255.0).round() as u8, (g * 255.0).round() as u8, (b * 255.0).round() as u8)
}

fn piece_colour(p: usize) -> (f32, f32, f32) {
    let (r, g, b) = PALETTE[p % PALETTE.len()];
    let (r, g, b) = (r as f32 / 255.0, g as f32 / 255.0, b as f32 / 255.0);
    match (p / PALETTE.len()) % 3 {
        0 => (r, g, b),
        1 => (0.5 + r / 2.0, 0.5 + g / 2.0, 0.5 + b / 2.0),
        _ => (r * 0.6, g * 0.6, b * 0.6),
    }
}

/// Where every piece is, and what to emphasise.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Offset of every piece in cells (`None`: not shown, e.g. removed).
    pub offsets: Vec<Option<[f64; 3]>>,
    /// Pieces drawn highlighted (the others slightly faded).
    pub highlight: Vec<usize>,
    /// An arrow: the pieces it starts from and its direction, in cells.
    pub arrow: Option<(Vec<usize>, [f64; 3])>,
}

impl Scene {
    /// All pieces in place.
    pub fn assembled(puzzle: &Puzzle) -> Scene {
        Scene { offsets: vec![Some([0.0; 3]); puzzle.num_pieces()], highlight: Vec::new(), arrow: None }
    }

    /// Every piece pushed away from the centre of the puzzle, along the line through its own
    /// centre, by `factor` times half the puzzle's largest size.
    pub fn exploded(puzzle: &Puzzle, factor: f64) -> Scene {
        let dims = puzzle.dims().as_array();
        let centre = dims.map(|d| d as f64 / 2.0);
        let push = factor * dims.into_iter().max().unwrap_or(1) as f64 / 2.0;
        let offsets = (0..puzzle.num_pieces())
            .map(|p| {
                let cells = puzzle.piece_cells(p);
                let n = cells.len().max(1) as f64;
                let c = [0, 1, 2].map(|a| cells.iter().map(|v| v[a] as f64 + 0.5).sum::<f64>() / n);
                let mut d = [0, 1, 2].map(|a| c[a] - centre[a]);
                let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                if len < 1e-6 {
                    // A piece centred on the puzzle's centre: push it along a fixed axis.
                    d = Direction::ALL[p % 6].unit().map(f64::from);
                } else {
                    d = d.map(|v| v / len);
                }
                Some(d.map(|v| (v * push).round()))
            })
            .collect();
        Scene { offsets, highlight: Vec::new(), arrow: None }
    }
}

/// A picture to paint: a scene and the framing shared by a sequence.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// What to draw.
    pub scene: Scene,
    /// Screen-space box (min x, min y, max x, max y) the picture must show.
    pub bounds: [f64; 4],
}

/// Isometric projection with y up: screen x grows with x − z, screen y (down) shrinks with y.
fn project(p: [f64; 3]) -> (f64, f64) {
    let c = (std::f64::consts::PI / 6.0).cos();
    ((p[0] - p[2]) * c, (p[0] + p[2]) * 0.5 - p[1])
}

/// A visible voxel face: depth along the view, piece, screen corners, shade.
type Face = (f64, usize, [(f64, f64); 4], f32);

/// The visible faces, back to front.
fn faces(puzzle: &Puzzle, scene: &Scene) -> Vec<Face> {
    let mut out = Vec::new();
    for (p, off) in scene.offsets.iter().enumerate() {
        let Some(o) = off else { continue };
        for c in puzzle.piece_cells(p) {
            // Faces towards the viewer: +x, +y, +z.
            for (d, shade) in [(Direction::PosX, 0.78f32), (Direction::PosY, 1.0), (Direction::PosZ, 0.62)] {
                let n = interlock_model::Dims::step(c, d);
                if puzzle.piece_at(n) == Some(p) {
                    continue;
                }
                let a = d.axis().index();
                let (u, v) = d.axis().others();
                let (u, v) = (u.index(), v.index());
                let base = [0, 1, 2].map(|k| c[k] as f64 + o[k] + if k == a { 1.0 } else { 0.0 });
                let corner = |du: f64, dv: f64| {
                    let mut q = base;
                    q[u] += du;
                    q[v] += dv;
                    project(q)
                };
                let quad = [corner(0.0, 0.0), corner(1.0, 0.0), corner(1.0, 1.0), corner(0.0, 1.0)];
                let centre = [0, 1, 2].map(|k| base[k] + if k == a { 0.0 } else { 0.5 });
                out.push((centre[0] + centre[1] + centre[2], p, quad, shade));
            }
        }
    }
    out.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    out
}

fn scene_bounds(puzzle: &Puzzle, scene: &Scene) -> [f64; 4] {
    let mut b = [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY];
    for (_, _, quad, _) in faces(puzzle, scene) {
        for (x, y) in quad {
            b = [b[0].min(x), b[1].min(y), b[2].max(x), b[3].max(y)];
        }
    }
    if !b[0].is_finite() {
        return [0.0, 0.0, 1.0, 1.0];
    }
    b
}

/// Paints `frame` into a `width × height` picture.
pub fn render(puzzle: &Puzzle, frame: &Frame, width: u32, height: u32) -> Option<Pixmap> {
    let mut pix = Pixmap::new(width, height)?;
    pix.fill(Color::from_rgba8(250, 250, 247, 255));
    let [x0, y0, x1, y1] = frame.bounds;
    let margin = 0.06 * width.min(height) as f64;
    let scale =
        ((width as f64 - 2.0 * margin) / (x1 - x0).max(1e-9)).min((height as f64 - 2.0 * margin) / (y1 - y0).max(1e-9));
    let ox = (width as f64 - scale * (x1 - x0)) / 2.0 - scale * x0;
    let oy = (height as f64 - scale * (y1 - y0)) / 2.0 - scale * y0;
    let to_px = |(x, y): (f64, f64)| ((ox + scale * x) as f32, (oy + scale * y) as f32);
    let scene = &frame.scene;
    let outline =
        Stroke { width: (scale as f32 * 0.035).max(0.6), line_join: tiny_skia::LineJoin::Round, ..Stroke::default() };
    let mut edge = Paint::default();
    edge.set_color(Color::from_rgba8(40, 40, 40, 255));
    edge.anti_alias = true;
    for (_, p, quad, shade) in faces(puzzle, scene) {
        let mut pb = PathBuilder::new();
        let (x, y) = to_px(quad[0]);
        pb.move_to(x, y);
        for q in &quad[1..] {
            let (x, y) = to_px(*q);
            pb.line_to(x, y);
        }
        pb.close();
        let Some(path) = pb.finish() else { continue };
        let (r, g, b) = piece_colour(p);
        let faded = !scene.highlight.is_empty() && !scene.highlight.contains(&p);
        let mix = |c: f32| if faded { 0.55 * c * shade + 0.45 * 0.96 } else { c * shade };
        let mut paint = Paint::default();
        paint.set_color(Color::from_rgba(mix(r), mix(g), mix(b), 1.0).unwrap_or(Color::BLACK));
        paint.anti_alias = true;
        pix.fill_path(&path, &paint, FillRule::Winding, Transform::identity(), None);
        pix.stroke_path(&path, &edge, &outline, Transform::identity(), None);
    }
    if let Some((pieces, dir)) = &scene.arrow {
        draw_arrow(&mut pix, puzzle, scene, pieces, *dir, &to_px, scale as f32);
    }
    Some(pix)
}

fn draw_arrow(
    pix: &mut Pixmap,
    puzzle: &Puzzle,
    scene: &Scene,
    pieces: &[usize],
    dir: [f64; 3],
    to_px: &dyn Fn((f64, f64)) -> (f32, f32),
    scale: f32,
) {
    let mut sum = [0.0; 3];
    let mut n = 0.0;
    for &p in pieces {
        let Some(o) = scene.offsets.get(p).copied().flatten() else { continue };
        for c in puzzle.piece_cells(p) {
            for k in 0..3 {
                sum[k] += c[k] as f64 + 0.5 + o[k];
            }
            n += 1.0;
        }
    }
    if n == 0.0 {
        return;
    }
    let start = sum.map(|s| s / n);
    let len = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt().max(1e-9);
    let reach = 1.5 + len.min(3.0);
    let end = [0, 1, 2].map(|k| start[k] + dir[k] / len * reach);
    let (sx, sy) = to_px(project(start));
    let (ex, ey) = to_px(project(end));
    let mut paint = Paint::default();
    paint.set_color(Color::from_rgba8(20, 20, 20, 255));
    paint.anti_alias = true;
    let stroke = Stroke { width: (scale * 0.12).max(2.0), line_cap: LineCap::Round, ..Stroke::default() };
    let mut pb = PathBuilder::new();
    pb.move_to(sx, sy);
    pb.line_to(ex, ey);
    let (dx, dy) = (ex - sx, ey - sy);
    let l = (dx * dx + dy * dy).sqrt().max(1e-3);
    let (ux, uy) = (dx / l, dy / l);
    let head = (scale * 0.45).max(8.0);
    pb.move_to(ex - ux * head - uy * head * 0.6, ey - uy * head + ux * head * 0.6);
    pb.line_to(ex, ey);
    pb.line_to(ex - ux * head + uy * head * 0.6, ey - uy * head - ux * head * 0.6);
    if let Some(path) = pb.finish() {
        pix.stroke_path(&path, &paint, &stroke, Transform::identity(), None);
    }
}

/// `frame` as PNG bytes.
pub fn render_png(puzzle: &Puzzle, frame: &Frame, width: u32, height: u32) -> Option<Vec<u8>> {
    render(puzzle, frame, width, height)?.encode_png().ok()
}

/// One frame per step of `plan`: the state after the step, the moved pieces highlighted with an
/// arrow of the move; a removed piece leaves the picture at the next step unless it still has
/// moves to make. All frames share the
/// framing of the assembled puzzle, widened to hold every state.
pub fn plan_frames(puzzle: &Puzzle, plan: &Plan) -> Vec<Frame> {
    let mut offsets: Vec<Option<[f64; 3]>> = vec![Some([0.0; 3]); puzzle.num_pieces()];
    let mut scenes = Vec::new();
    let reach = puzzle.dims().as_array().into_iter().max().unwrap_or(1) as f64 * 0.6;
    for (i, step) in plan.steps.iter().enumerate() {
        let u = step.direction.unit().map(f64::from);
        let distance = step.distance.map_or(reach, f64::from);
        for &p in &step.pieces {
            if let Some(o) = offsets[p].as_mut() {
                for k in 0..3 {
                    o[k] += u[k] * distance;
                }
            }
        }
        scenes.push(Scene {
            offsets: offsets.clone(),
            highlight: step.pieces.clone(),
            arrow: Some((step.pieces.clone(), u)),
        });
        if step.removed {
            // A piece that leaves for good is put away; one that still has moves to make (a
            // removed group taken apart later) stays where it went.
            for &p in &step.pieces {
                if !plan.steps[i + 1..]
                    .iter()
                    .any(|s| s.pieces.contains(&p) || s.subassembly.contains(&p) && s.subassembly.len() > 1)
                {
                    offsets[p] = None;
                }
            }
        }
    }
    let mut bounds = scene_bounds(puzzle, &Scene::assembled(puzzle));
    for s in &scenes {
        let b = scene_bounds(puzzle, s);
        bounds = [bounds[0].min(b[0]), bounds[1].min(b[1]), bounds[2].max(b[2]), bounds[3].max(b[3])];
    }
    scenes.into_iter().map(|scene| Frame { scene, bounds }).collect()
}

/// The frame that shows `scene` alone.
impl Frame {
    /// A frame fitted to `scene`.
    pub fn fitted(puzzle: &Puzzle, scene: Scene) -> Frame {
        let bounds = scene_bounds(puzzle, &scene);
        Frame { scene, bounds }
    }
}
