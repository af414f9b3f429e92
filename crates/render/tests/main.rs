//! Pictures: not blank, one per step and all different, the same bytes every time.

use interlock_model::read_puzzle;
use interlock_render::{Frame, Scene, plan_frames, render, render_png};
use interlock_solver::{Solver, SolverOptions};
use interlock_testkit::expected_rows;

fn puzzle(name: &str) -> interlock_model::Puzzle {
    read_puzzle(&expected_rows().into_iter().find(|r| r.name() == name).expect("row").path()).expect("reads")
}

#[test]
fn assembled_and_exploded_pictures_are_not_blank() {
    let p = puzzle("Cube_5x5x5_E1_K4_L16.puz");
    for scene in [Scene::assembled(&p), Scene::exploded(&p, 0.8)] {
        let pix = render(&p, &Frame::fitted(&p, scene), 320, 240).expect("renders");
        let background = pix.pixels()[0];
        let painted = pix.pixels().iter().filter(|&&px| px != background).count();
        assert!(painted > 320 * 240 / 10, "only {painted} pixels painted");
        let colours: std::collections::HashSet<_> =
            pix.pixels().iter().map(|p| (p.red(), p.green(), p.blue())).collect();
        assert!(colours.len() > 8, "several pieces and shades");
    }
}

#[test]
fn every_plan_step_has_its_own_picture_and_bytes_are_stable() {
    let p = puzzle("Cube_5x5x5_E1_K4_L4.puz");
    let a = Solver::new(&p, SolverOptions::default()).expect("ok").analyze().expect("fits");
    let plan = a.disassembly.expect("disassembly").plan;
    let frames = plan_frames(&p, &plan);
    assert_eq!(frames.len(), plan.steps.len());
    let pngs: Vec<Vec<u8>> = frames.iter().map(|f| render_png(&p, f, 200, 160).expect("png")).collect();
    for w in pngs.windows(2) {
        assert_ne!(w[0], w[1], "consecutive steps differ");
    }
    assert!(frames.windows(2).all(|w| w[0].bounds == w[1].bounds), "one framing for the whole sequence");
    let again: Vec<Vec<u8>> = frames.iter().map(|f| render_png(&p, f, 200, 160).expect("png")).collect();
    assert_eq!(pngs, again);
    assert_eq!(&pngs[0][1..4], b"PNG");
}

#[test]
fn the_kernel_graph_picture_has_a_node_per_configuration_and_target() {
    use interlock_render::GraphLayout;
    let p = puzzle("Cube_5x5x5_E1_K4_L16.puz");
    let a = Solver::new(&p, SolverOptions::default()).expect("ok").analyze().expect("fits");
    let layout = GraphLayout::new(&a.kernel);
    let svg = layout.svg(400, 600);
    let stats = a.kernel.stats();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches("<circle").count(), stats.nodes, "real nodes plus one per target");
    assert_eq!(svg.matches("<line").count(), stats.edges);
    assert_eq!(svg.matches("stroke=\"#1e96ff\"").count(), a.level.expect("level"), "the blue path has L edges");
    let png = layout.png(400, 600).expect("png");
    assert_eq!(png, layout.png(400, 600).expect("png"), "byte-stable");
}

#[test]
fn the_instruction_sheet_has_a_cover_and_a_page_per_six_steps_and_is_stable() {
    for row in expected_rows().iter().step_by(13) {
        let p = read_puzzle(&row.path()).expect("reference puzzle");
        let analysis = Solver::new(&p, SolverOptions::default()).expect("solver").analyze().expect("analysis");
        let plan = analysis.disassembly.expect("a plan").plan;
        let text = interlock_render::SheetText { title: row.name().to_string(), level: analysis.level };
        let pdf = interlock_render::instruction_sheet(&p, &plan, &text).expect("a sheet");
        let body = String::from_utf8_lossy(&pdf);
        assert!(pdf.starts_with(b"%PDF-") && body.trim_end().ends_with("%%EOF"), "{}", row.name());
        let pages = body.matches("/Type /Page\n").count()
            + body.matches("/Type /Page ").count()
            + body.matches("/Type /Page>").count();
        let wanted = 1 + plan.steps.len().div_ceil(6);
        assert_eq!(pages, wanted, "{}: a cover and {} steps", row.name(), plan.steps.len());
        // Every step's caption is on the sheet, and the pictures are all there.
        assert!(body.contains(&format!("{}. ", plan.steps.len())), "the last step is captioned");
        assert_eq!(body.matches("/Subtype /Image").count(), 2 + plan.steps.len());
        assert_eq!(interlock_render::instruction_sheet(&p, &plan, &text).expect("again"), pdf, "the same bytes");
    }
}
