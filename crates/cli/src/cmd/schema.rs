//! `interlock schema`: the JSON Schema of every JSON document Interlock writes, generated with
//! schemars from the very types that write them, so a schema cannot drift from its document.
//! The repository keeps them in docs/schema (a test checks they are up to date and that real
//! documents validate).

use interlock_output::write_atomic;
use schemars::JsonSchema;

use crate::Outcome;
use crate::args::SchemaArgs;

/// A schema's file name, what it describes, and the schema.
pub struct Document {
    /// `name.schema.json`.
    pub file: &'static str,
    /// Where the document comes from.
    pub what: &'static str,
    schema: fn() -> schemars::Schema,
}

/// The schema of what `T` serialises to (serde's serialising side: a field skipped when empty
/// is not required).
fn of<T: JsonSchema>() -> schemars::Schema {
    schemars::generate::SchemaSettings::draft2020_12().for_serialize().into_generator().into_root_schema_for::<T>()
}

/// Every document, in the order `interlock schema` lists them.
pub fn documents() -> Vec<Document> {
    use interlock_studio::api as studio;
    use interlock_viewer::api as viewer;
    let doc = |file, what, schema| Document { file, what, schema };
    vec![
        doc(
            "analyze.schema.json",
            "a line of `analyze --json`; Python's analyze()",
            of::<interlock_formats::FileReport>,
        ),
        doc(
            "design-report.schema.json",
            "report.json of `design` and `modify`; Python's design().report and modify().report",
            of::<super::design::ReportFile>,
        ),
        doc(
            "assemble.schema.json",
            "a line of `assemble --json`; Python's assemble()",
            of::<super::assemble::AssembleLine>,
        ),
        doc(
            "voxelize-report.schema.json",
            "report.json of `voxelize`; Python's voxelize().report",
            of::<interlock_deform::VoxelizeReport>,
        ),
        doc(
            "print-check.schema.json",
            "print/check.json of `export` and `design MESH`",
            of::<interlock_boolean::PrintCheck>,
        ),
        doc("viewer-puzzle.schema.json", "GET /api/puzzle", of::<viewer::PuzzleInfo>),
        doc("viewer-plan.schema.json", "GET /api/plan", of::<viewer::PlanInfo>),
        doc(
            "viewer-rotation-plan.schema.json",
            "GET /api/rotation-plan (view --rotations)",
            of::<viewer::RotationPlanInfo>,
        ),
        doc("viewer-graph.schema.json", "GET /api/graph", of::<viewer::GraphInfo>),
        doc("viewer-smooth.schema.json", "GET /api/smooth", of::<viewer::SmoothInfo>),
        doc("viewer-move.schema.json", "POST /api/move", of::<viewer::MoveAnswer>),
        doc("error.schema.json", "every refusal of the viewer and the studio", of::<viewer::ErrorAnswer>),
        doc("studio-state.schema.json", "the studio's GET /api/state", of::<studio::State>),
        doc(
            "studio-verdict.schema.json",
            "the studio's POST /api/verdict, /api/open, /api/voxelize",
            of::<studio::Verdict>,
        ),
        doc(
            "studio-job-started.schema.json",
            "the studio's POST /api/design and /api/voxelize (202)",
            of::<studio::JobStarted>,
        ),
        doc("studio-progress.schema.json", "a `progress` event of a studio job", of::<studio::ProgressEvent>),
        doc("studio-improved.schema.json", "an `improved` event of a studio job", of::<studio::ImprovedEvent>),
        doc("studio-stage.schema.json", "a `stage` event of a studio voxelisation", of::<studio::StageEvent>),
        doc("studio-failed.schema.json", "a `failed` event of a studio job", of::<studio::FailedEvent>),
        doc("studio-design-done.schema.json", "the `done` event of a studio design job", of::<studio::DesignDone>),
        doc(
            "studio-voxelize-done.schema.json",
            "the `done` event of a studio voxelisation",
            of::<studio::VoxelizeDone>,
        ),
        doc("studio-cancelled.schema.json", "the studio's POST /api/job/cancel", of::<studio::Cancelled>),
        doc("studio-report.schema.json", "the studio's GET /api/export/report", of::<studio::ReportDownload>),
    ]
}

impl Document {
    /// The schema as it is written: pretty JSON, keys sorted, a newline at the end.
    pub fn text(&self) -> String {
        let value = serde_json::to_value((self.schema)()).expect("invariant: schemas serialise");
        let mut text = serde_json::to_string_pretty(&value).expect("invariant: JSON values serialise");
        text.push('\n');
        text
    }
}

pub fn run(args: &SchemaArgs) -> anyhow::Result<Outcome> {
    use std::io::Write;
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    match &args.out {
        None => {
            for d in documents() {
                writeln!(out, "{:<36} {}", d.file, d.what)?;
            }
        }
        Some(dir) => {
            std::fs::create_dir_all(dir).map_err(|e| interlock_output::OutputError::write(dir, e))?;
            for d in documents() {
                write_atomic(&dir.join(d.file), d.text().as_bytes())?;
                writeln!(out, "{}", dir.join(d.file).display())?;
            }
        }
    }
    out.flush()?;
    Ok(Outcome::Success)
}
