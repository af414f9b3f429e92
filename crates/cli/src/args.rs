//! Command-line flags.

use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// Design, analyse and fabricate high-level interlocking puzzles.
#[derive(Parser, Debug)]
#[command(
    name = "interlock",
    version,
    about,
    long_about = None,
    after_help = "Exit status: 0 done; 1 the task failed (target level not reached, a graph over its budget, a failed check); \
2 bad input or usage; 3 an output could not be written (read-only folder, full disk).\n\
Output folders (--out) are replaced whole by each run: a new or empty folder, or one the same command wrote."
)]
pub struct Args {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Level of difficulty, kernel and complete disassembly graphs and a disassembly plan of
    /// `.puz` files.
    ///
    /// Exit status: 0 when every file was analysed, 1 when a graph went over --max-configs,
    /// 2 when a file could not be read or is not a valid puzzle.
    Analyze(AnalyzeArgs),
    /// Design a puzzle of K pieces and level at least L from a voxel shape.
    ///
    /// Writes puzzle.puz, report.json, kernel_graph.dot, complete_graph.dot and
    /// animation.motion.xml into --out. Exit status: 0 when the level was reached (verified on the
    /// written file), 1 when the time limit came first (the best valid puzzle is still written),
    /// 2 on bad input.
    Design(DesignArgs),
    /// Raise the level of an existing puzzle, keeping its shape and pieces connected and
    /// interlocking.
    ///
    /// Outputs and exit status as for `design`.
    Modify(ModifyArgs),
    /// Printable meshes of a puzzle's voxel pieces (closed, 2-manifold, with a fabrication gap)
    /// and, with --mesh, its smooth pieces and their mechanical check.
    ///
    /// `--format 3mf` writes pieces.3mf with every piece a separate object (one file a slicer
    /// opens); `stl` one pieceN.stl per piece; `obj` one pieceN.obj per piece and pieces.obj with
    /// all of them (smooth pieces: smooth_piece…, smooth_pieces…). Coordinates are in the
    /// puzzle's frame (grid centred at the origin) and units unless --voxel-mm is given.
    Export(ExportArgs),
    /// Voxelise a smooth mesh (OBJ, STL, PLY, 3MF) into a shape for `design`.
    ///
    /// The model spans the grid: every outer layer of it holds a filled voxel, as in the paper's
    /// volumes. Among the voxel sizes and origins at which it does, the search keeps the least
    /// ambiguous voxelisation (the paper's TransformationOpt, with fast winding numbers); a voxel
    /// is filled when it holds at least 0.135 of material. Then the mesh is deformed as rigidly as
    /// possible into the shell of that voxelisation (ARAP and L-BFGS) until every filled voxel
    /// holds at least 0.25 and every empty one at most 0.02. Writes volume.vol, optimized.obj (the
    /// deformed mesh in the frame of the puzzle files: grid centred at the origin) and
    /// report.json (filled voxels, voxel size, empty outer layers, occupancy, Hausdorff distance).
    /// A mesh whose proportions cannot span the grid is refused (exit 2) with dims that fit.
    Voxelize(VoxelizeArgs),
    /// PNG pictures of a puzzle: assembled, exploded, every step of its disassembly, its kernel
    /// graph (also SVG) and, with --gif, the whole disassembly animated.
    ///
    /// Moved pieces are highlighted with an arrow of the move; the same input gives the same
    /// bytes.
    Render(RenderArgs),
    /// A local web page of a puzzle: 3D view, the disassembly step by step, the kernel graph,
    /// and a play mode where you take it apart yourself, every move checked by the solver.
    ///
    /// Serves on 127.0.0.1 only (a free port unless --port), prints the URL and opens the
    /// browser unless --no-open; stops with Ctrl-C. Works offline: the page is in the binary.
    View(ViewArgs),
    /// Convert between the authors' `.puz`/`.vol` and BurrTools' `.xmpuzzle`, by the extensions.
    ///
    /// A puzzle becomes one shape per distinct piece, with a count where pieces are identical
    /// (in any rotation: BurrTools then counts them as interchangeable, as the .puz is counted),
    /// the whole as the result shape, one problem and its assembly (the voxel size and the
    /// pieces' labels ride in the comment); back again gives the identical labels,
    /// dims and voxel size. From a BurrTools file, --problem picks the problem; without a saved
    /// assembly the first one the assembler finds is used. Exit 2 for what cannot be
    /// represented.
    Convert(ConvertArgs),
    /// Count the assemblies of each puzzle's pieces into its shape: pieces rotated (24
    /// orientations) and moved, up to the rotations of the whole shape, copies of one shape
    /// interchangeable; and say which of them come apart (BurrTools' "solutions"). As BurrTools
    /// counts, a file that lists the same solid as several shapes has different pieces (the JSON
    /// says `"identical_rule": "separate"` and gives `assemblies_identical_merged`, the count with
    /// them interchangeable); a `.puz`'s identical pieces are interchangeable (`merged`).
    ///
    /// Exit status: 0 every file counted, 1 a count stopped at a budget, 2 a file could not be
    /// read.
    Assemble(AssembleArgs),
    /// Make, design, edit and print a puzzle in the browser: draw a shape layer by layer or
    /// open a file, design it with live progress, edit pieces with the solver's verdict after
    /// every edit, play it, and download `.puz`, `.xmpuzzle`, the report, a picture and 3MF/STL.
    ///
    /// Serves on 127.0.0.1 only (a free port unless --port), prints the URL and opens the
    /// browser unless --no-open; stops with Ctrl-C. Works offline: the page is in the binary.
    Studio(StudioArgs),
    /// Run a command over several local processes, as a cluster on this machine: writes a
    /// loopback hostfile on free ports and starts every process with `--cluster` and
    /// `--process`. A process that fails ends them all; Ctrl-C ends a design's round, keeps its
    /// best puzzle, then stops them all.
    ///
    /// For example `interlock cluster --processes 2 -- analyze --json big.puz`, or
    /// `interlock cluster --processes 3 -- design shape.vol --pieces 4 --level max --time-limit
    /// 600 --out out`. On many machines, start the command with `--cluster HOSTFILE --process I`
    /// on each instead.
    Cluster(ClusterArgs),
    /// Shell completions for bash, zsh, fish, elvish or PowerShell, on standard output.
    ///
    /// For example `interlock completions bash > ~/.local/share/bash-completion/completions/interlock`,
    /// or `interlock completions zsh > ~/.zfunc/_interlock`.
    Completions(CompletionsArgs),
    /// The manual page interlock(1), generated from these flags, on standard output; with
    /// --out, one page per command (interlock.1, interlock-design.1, …) in a folder.
    ///
    /// For example `interlock man | man -l -`.
    Man(ManArgs),
    /// The JSON Schemas of every JSON document Interlock writes (reports, `--json` lines, the
    /// viewer's and the studio's answers), generated from the types that write them; the
    /// repository keeps them in docs/schema.
    ///
    /// For example `interlock schema --out schemas`. Without --out, the list of documents.
    Schema(SchemaArgs),
}

/// Flags of `interlock schema`.
#[derive(clap::Args, Debug)]
pub struct SchemaArgs {
    /// Write every schema into this folder (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// Flags of `interlock cluster`.
#[derive(clap::Args, Debug)]
pub struct ClusterArgs {
    /// Processes to start (1 to 64).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=64))]
    pub processes: u16,
    /// Worker threads per process.
    #[arg(long, value_name = "W", default_value_t = 1)]
    pub workers: usize,
    /// The command and its flags, after `--`: analyze, design or modify.
    #[arg(last = true, required = true, value_name = "COMMAND")]
    pub command: Vec<String>,
}

/// Flags of `interlock completions`.
#[derive(clap::Args, Debug)]
pub struct CompletionsArgs {
    /// The shell.
    #[arg(value_enum)]
    pub shell: clap_complete::Shell,
}

/// Flags of `interlock man`.
#[derive(clap::Args, Debug)]
pub struct ManArgs {
    /// Write every page into this folder (created if missing) instead of interlock(1) to
    /// standard output.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
}

/// Flags of `interlock studio`.
#[derive(clap::Args, Debug)]
pub struct StudioArgs {
    /// A `.vol`, `.puz` or `.xmpuzzle`, a mesh (OBJ, STL, PLY, 3MF), or a folder holding
    /// `puzzle.puz`, to start with; without it the page starts with an empty grid.
    pub path: Option<PathBuf>,
    /// Port on 127.0.0.1 (0: any free port).
    #[arg(long, default_value_t = 0)]
    pub port: u16,
    /// Do not open a browser; only print the URL.
    #[arg(long)]
    pub no_open: bool,
    /// Most configurations the analysis behind each verdict may create.
    #[arg(long, value_name = "N", default_value_t = interlock_studio::StudioOptions::default().max_configs)]
    pub max_configs: usize,
}

/// Flags of `interlock convert`.
#[derive(clap::Args, Debug)]
pub struct ConvertArgs {
    /// `.puz`, `.vol` or `.xmpuzzle`.
    pub input: PathBuf,
    /// `.puz`, `.vol` or `.xmpuzzle` (the other kind).
    pub output: PathBuf,
    /// Which problem of an `.xmpuzzle` input (from 1).
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub problem: usize,
}

/// Flags of `interlock assemble`.
#[derive(clap::Args, Debug)]
pub struct AssembleArgs {
    /// Puzzle files (`.puz` or `.xmpuzzle`).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// One JSON object per file and line.
    #[arg(long)]
    pub json: bool,
    /// Stop after N distinct assemblies.
    #[arg(long, value_name = "N")]
    pub max: Option<usize>,
    /// Which problem of an `.xmpuzzle` file (from 1).
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub problem: usize,
    /// Most configurations each disassembly check may create.
    #[arg(long, value_name = "N", default_value_t = interlock_solver::SolverOptions::default().max_configs)]
    pub max_configs: usize,
    /// Stop counting after this many seconds per file and report what was found (exit 1).
    #[arg(long, value_name = "SECONDS", default_value_t = interlock_assembler::DEFAULT_TIME_LIMIT, value_parser = parse_seconds, allow_negative_numbers = true)]
    pub time_limit: f64,
    /// Count an assembly and its mirror image as two (BurrTools' "keep mirror solutions").
    /// By default they are one, as BurrTools counts, whenever every piece's mirror image is a
    /// piece of the problem; with ranges of copies, per assembly: when every piece it uses has
    /// its mirror image among the pieces. The JSON's `mirror_rule` says which rule applied.
    #[arg(long)]
    pub keep_mirrors: bool,
    /// Count an assembly and its rotated copies apart (BurrTools' "keep rotated solutions":
    /// what its symmetry breaker leaves, one orientation of one piece; mirror images are kept
    /// too). The JSON's `rotation_rule` says which rule applied.
    #[arg(long, conflicts_with = "complete_rotations")]
    pub keep_rotations: bool,
    /// Count copies that differ by any rotation, or a shift within the target's variable
    /// cells, as one (BurrTools' "expensive rotation check"; nothing changes for a target
    /// without symmetry, as in BurrTools).
    #[arg(long)]
    pub complete_rotations: bool,
}

/// Flags of `interlock view`.
#[derive(clap::Args, Debug)]
pub struct ViewArgs {
    /// A `.puz` or `.xmpuzzle`, or a folder holding `puzzle.puz` (as `design` writes) or one `.puz`; smooth
    /// pieces found beside it (smooth_piece1.obj …, or print/smooth_pieces.3mf) are shown too.
    pub path: PathBuf,
    /// Port on 127.0.0.1 (0: any free port).
    #[arg(long, default_value_t = 0)]
    pub port: u16,
    /// Do not open a browser; only print the URL.
    #[arg(long)]
    pub no_open: bool,
    /// Which problem of an `.xmpuzzle` file (from 1).
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub problem: usize,
    /// Most configurations the analysis may create.
    #[arg(long, value_name = "N", default_value_t = interlock_solver::SolverOptions::default().max_configs)]
    pub max_configs: usize,
    /// --rotations, --tolerance, --bevel: step through the plan with turns instead (to the first
    /// removal), each turn animated about its line.
    #[command(flatten)]
    pub turns: TurnFlags,
}

/// The search with quarter turns of printed pieces (`analyze`, `view`).
#[derive(clap::Args, Debug, Clone)]
pub struct TurnFlags {
    /// Also find the level when a group may turn a quarter turn about a line parallel to x, y
    /// or z (through cell corners or centres), as printed pieces can: the turn counts only if
    /// at every angle from 0 to 90° the group's printed pieces (cells less --tolerance, chamfered
    /// by --bevel) meet no other piece, decided exactly, never by sampling angles (not with
    /// --cluster).
    #[arg(long)]
    pub rotations: bool,
    /// The printed gap --rotations tests turns with, as `export --tolerance` (a fraction of the
    /// voxel; 0 ≤ T < 0.5).
    #[arg(long, value_name = "T", default_value_t = interlock_mesh::DEFAULT_TOLERANCE, requires = "rotations", allow_negative_numbers = true)]
    pub tolerance: f64,
    /// The bevel --rotations tests turns with, as `export --bevel` (0 for none; at most 0.25,
    /// and under half a voxel with the gap).
    #[arg(long, value_name = "R", default_value_t = 0.0, requires = "rotations", allow_negative_numbers = true)]
    pub bevel: f64,
}

impl TurnFlags {
    /// The search these flags ask for, within `max_configs` and `deadline`.
    pub fn options(
        &self,
        max_configs: u64,
        deadline: Option<std::time::Instant>,
    ) -> interlock_rotation::RotationOptions {
        interlock_rotation::RotationOptions {
            gap: self.tolerance,
            bevel: self.bevel,
            turns: true,
            max_configs: usize::try_from(max_configs).unwrap_or(usize::MAX),
            deadline,
        }
    }
}

/// Flags of `interlock analyze`.
#[derive(clap::Args, Debug)]
pub struct AnalyzeArgs {
    /// Puzzle files (`.puz`, or any file in that format, or BurrTools `.xmpuzzle`).
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// One JSON object per file and line instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Which problem of an `.xmpuzzle` file (from 1).
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub problem: usize,
    /// Print the disassembly plan of every file under the table.
    #[arg(long, conflicts_with = "json")]
    pub plan: bool,
    /// Write `<name>_kernel_graph.dot` and `<name>_complete_graph.dot` into this folder.
    #[arg(long, value_name = "DIR")]
    pub dot: Option<PathBuf>,
    /// Write the authors' `animation.motion.xml` into this folder (`<name>.motion.xml` for each
    /// file when several are given).
    #[arg(long, value_name = "DIR")]
    pub motion: Option<PathBuf>,
    /// Most configurations the searches of one file may create.
    #[arg(long, value_name = "N", default_value_t = interlock_solver::DEFAULT_MAX_CONFIGS as u64, value_parser = clap::value_parser!(u64).range(1..))]
    pub max_configs: u64,
    /// Worker threads (default: all cores; at most 256). The output does not depend on it.
    #[arg(long, value_name = "N", value_parser = parse_jobs)]
    pub jobs: Option<usize>,
    /// Stop each file's analysis after this many seconds (it is then reported as stopped, exit 1).
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds, allow_negative_numbers = true)]
    pub time_limit: Option<f64>,
    /// Build the kernel graph (its sizes, the complete graph's, and --dot files) only while it
    /// has at most N configurations; `max` always builds it whole (within --max-configs). Past N
    /// the level and the plan come from a breadth-first search that stops at the first removal,
    /// which is all they need, and the report says `"kernel_graph_status": "over_kernel_budget"`.
    /// `auto` (the default) is 200000, and decides as the graph is built: once the level is
    /// known, a graph that grows past 4 times the configurations the level needed (and past
    /// 10000) is not built (`"beyond_level"`), so a high-level puzzle whose kernel graph is huge
    /// takes about the time its level takes. With --dot, or a number, the graph is asked for:
    /// only the budget counts.
    #[arg(long, value_name = "N|max|auto", default_value = "auto")]
    pub kernel_budget: interlock_solver::KernelBudget,
    /// --rotations, --tolerance, --bevel: the level with quarter turns of the printed pieces.
    #[command(flatten)]
    pub turns: TurnFlags,
    /// --cluster HOSTFILE, --process, --workers, --connect-timeout: count the kernel graph over
    /// every process listed in the hostfile, each holding its share of the configurations; one
    /// FILE. Process 0 prints the report.
    #[command(flatten)]
    pub cluster: ClusterFlags,
}

/// Where this process is in a cluster run (`analyze`, `design`, `modify`).
#[derive(clap::Args, Debug, Clone)]
pub struct ClusterFlags {
    /// Run over every process listed in this hostfile (one host:port a line, process 0 first;
    /// timely's format), each started with the same command but for --process. `interlock
    /// cluster --processes N -- COMMAND` starts them on this machine.
    #[arg(long = "cluster", value_name = "HOSTFILE", requires = "process")]
    pub hostfile: Option<PathBuf>,
    /// This process's index in the --cluster hostfile (0 prints the report and writes --out).
    #[arg(long, value_name = "I", requires = "hostfile")]
    pub process: Option<usize>,
    /// Worker threads of this process in a --cluster run.
    #[arg(long, value_name = "W", default_value_t = 1, requires = "hostfile")]
    pub workers: usize,
    /// How long a --cluster process waits for the others to connect.
    #[arg(long, value_name = "SECONDS", default_value_t = 60.0, requires = "hostfile", value_parser = parse_seconds)]
    pub connect_timeout: f64,
}

/// Flags shared by `design` and `modify`.
#[derive(clap::Args, Debug)]
pub struct SearchArgs {
    /// Target level of difficulty L: stop at the first puzzle of at least this level. `max`
    /// hunts: keep raising the level until the time limit (or Ctrl-C), writing the best puzzle
    /// into --out every time it improves, and exit 0 with the best.
    #[arg(long, value_name = "L|max", value_parser = parse_level)]
    pub level: usize,
    /// Seed of every random choice: the same input, seed and limits give the same puzzle on any
    /// number of threads (unless the time limit cuts the search at a different point).
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seed: u64,
    /// Stop after this many seconds and keep the best valid puzzle found (exit 1, or 0 when
    /// hunting with --level max). Ctrl-C stops the same way.
    #[arg(long, value_name = "SECONDS", default_value_t = interlock_design::DEFAULT_TIME_LIMIT, value_parser = parse_seconds, allow_negative_numbers = true)]
    pub time_limit: f64,
    /// Worker threads (default: all cores; at most 256).
    #[arg(long, value_name = "N", value_parser = parse_jobs)]
    pub jobs: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Accept only puzzles whose pieces go together in exactly one way.
    #[arg(long)]
    pub unique: bool,
    /// Design for the kernel graph too: once the level is reached, make its kernel graph as
    /// large (`big`: a maze to get lost in) or as small (`small`: a clean sequential puzzle) as
    /// the time allows, keeping the level at least L. The paper's user study found that the
    /// graph's size drives solving time as much as the level.
    #[arg(long, value_name = "big|small", value_parser = clap::value_parser!(interlock_design::GraphGoal))]
    pub graph: Option<interlock_design::GraphGoal>,
    /// With --graph: stop as soon as the kernel graph has at least (big) or at most (small)
    /// this many nodes, counted as Table 1 counts them.
    #[arg(long, value_name = "N")]
    pub graph_nodes: Option<usize>,
    /// Accept only puzzles whose level stays at least L when the printed pieces may also be
    /// turned a quarter turn out of their place (checked exactly, at --tolerance and --bevel,
    /// whenever a puzzle would become the best so far); report.json gives the level with turns.
    #[arg(long)]
    pub rotation_safe: bool,
    /// The printed gap --rotation-safe tests turns with, as `export --tolerance`.
    #[arg(long, value_name = "T", default_value_t = interlock_mesh::DEFAULT_TOLERANCE, requires = "rotation_safe", allow_negative_numbers = true)]
    pub tolerance: f64,
    /// The bevel --rotation-safe tests turns with, as `export --bevel` (0 for none).
    #[arg(long, value_name = "R", default_value_t = 0.0, requires = "rotation_safe", allow_negative_numbers = true)]
    pub bevel: f64,
    /// Folder for puzzle.puz, report.json, kernel_graph.dot, complete_graph.dot and
    /// animation.motion.xml (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// With --cluster: search lines, dealt out to all workers of all processes, their bests
    /// agreed after every unit of work. The puzzle depends on the seed and this number, not on
    /// how many processes or workers run them: give at least as many as there are workers.
    #[arg(long, value_name = "N", default_value_t = 8, requires = "hostfile",
        value_parser = clap::value_parser!(u64).range(1..=interlock_cluster::MAX_LINES))]
    pub lines: u64,
    /// --cluster HOSTFILE, --process, --workers, --connect-timeout: one design or hunt over
    /// every process of the hostfile; process 0 writes --out.
    #[command(flatten)]
    pub cluster: ClusterFlags,
}

/// Flags of `interlock design`.
#[derive(clap::Args, Debug)]
pub struct DesignArgs {
    /// The shape: a `.vol` (or a `.puz`, whose labels are ignored), or a mesh (`.obj`, `.stl`,
    /// `.ply`, `.3mf`) with --dims or --resolution: it is voxelised first (into DIR/voxelize),
    /// and the voxel and smooth pieces are exported for printing (into DIR/print).
    pub volume: PathBuf,
    /// Number of pieces K.
    #[arg(long, value_name = "K")]
    pub pieces: usize,
    /// For a mesh: grid size W x H x D, which the model spans (every layer used; see
    /// `interlock voxelize --help`).
    #[arg(long, value_name = "WxHxD", value_parser = parse_dims, conflicts_with = "resolution")]
    pub dims: Option<[usize; 3]>,
    /// For a mesh: voxels along its longest side, all used.
    #[arg(long, value_name = "N")]
    pub resolution: Option<usize>,
    /// Empty one fully enclosed voxel first (like the paper's "E1" models), so that a key piece
    /// has somewhere to slide; always done for a mesh when a voxel is enclosed.
    #[arg(long)]
    pub e1: bool,
    /// Level, seed, time limit, threads, output.
    #[command(flatten)]
    pub search: SearchArgs,
}

/// Flags of `interlock modify`.
#[derive(clap::Args, Debug)]
pub struct ModifyArgs {
    /// The puzzle to improve (`.puz`).
    pub puzzle: PathBuf,
    /// Level, seed, time limit, threads, output.
    #[command(flatten)]
    pub search: SearchArgs,
}

/// Mesh file formats of `interlock export`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFormat {
    /// One 3MF file, every piece a separate object.
    #[value(name = "3mf")]
    ThreeMf,
    /// One binary STL file per piece.
    Stl,
    /// One OBJ file per piece, and all pieces in pieces.obj.
    Obj,
}

/// Flags of `interlock export`.
#[derive(clap::Args, Debug)]
pub struct ExportArgs {
    /// The puzzle (`.puz`).
    pub puzzle: PathBuf,
    /// The gap: every face not touching the same piece moves inward by this fraction of the
    /// voxel size (the paper's user study printed with 0.02). 0 ≤ T < 0.5.
    #[arg(long, value_name = "T", default_value_t = interlock_mesh::DEFAULT_TOLERANCE, allow_negative_numbers = true)]
    pub tolerance: f64,
    /// File format.
    #[arg(long, value_enum, default_value_t = MeshFormat::ThreeMf)]
    pub format: MeshFormat,
    /// Scale so that one voxel measures this many millimetres (3MF and STL are read as mm).
    #[arg(long, value_name = "MM")]
    pub voxel_mm: Option<f64>,
    /// Also cut smooth pieces from this mesh (in the frame of the puzzle files, as
    /// `voxelize` writes optimized.obj): each piece = mesh ∩ its cells shrunk by the gap, checked
    /// to be one solid, to keep material in all its voxels and to stay inside its cells.
    #[arg(long, value_name = "MESH")]
    pub mesh: Option<PathBuf>,
    /// Chamfer every convex edge and corner of every voxel piece by R (a fraction of the voxel
    /// size, like --tolerance; 0 < R ≤ 0.25), so pieces slide and the first layer prints
    /// cleanly. Only material is taken away: pieces stay inside their cells less the gap, and
    /// are checked (voxel_check.json).
    #[arg(long, value_name = "R", default_value_t = 0.0)]
    pub bevel: f64,
    /// Engrave each piece's number (as in the files, from 1) into one of its outer faces.
    #[arg(long)]
    pub engrave: bool,
    /// Also write one plate (plate.3mf, or plate.stl/plate.obj) with every piece on its largest
    /// flat face, none overlapping, within a bed of X by Y mm; needs --voxel-mm.
    #[arg(long, value_name = "XxY", value_parser = parse_bed)]
    pub layout: Option<[f64; 2]>,
    /// Stop after this many seconds (exit 1, nothing written): the smooth pieces' booleans
    /// and checks are looked at between pieces.
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds, allow_negative_numbers = true)]
    pub time_limit: Option<f64>,
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// A bed size `XxY` in millimetres, e.g. `220x220`.
fn parse_bed(s: &str) -> Result<[f64; 2], String> {
    let parts: Vec<&str> = s.split(['x', 'X']).collect();
    let nums: Result<Vec<f64>, _> = parts.iter().map(|p| p.trim().parse::<f64>()).collect();
    match nums {
        Ok(n) if n.len() == 2 && n.iter().all(|v| v.is_finite() && *v > 0.0) => Ok([n[0], n[1]]),
        _ => Err(format!("{s:?} is not a bed size X x Y in mm, e.g. 220x220")),
    }
}

/// Flags of `interlock voxelize`.
#[derive(clap::Args, Debug)]
#[command(group(clap::ArgGroup::new("size").required(true).args(["dims", "resolution"])))]
pub struct VoxelizeArgs {
    /// The mesh.
    pub mesh: PathBuf,
    /// Grid size W x H x D, e.g. 8x6x9: the model spans it, using every layer along every axis.
    #[arg(long, value_name = "WxHxD", value_parser = parse_dims)]
    pub dims: Option<[usize; 3]>,
    /// N voxels along the mesh's longest side, all used; the other sides get as many as the
    /// mesh's proportions need.
    #[arg(long, value_name = "N")]
    pub resolution: Option<usize>,
    /// Keep the naive grid (the smallest voxel size that holds the mesh, centred; its outer
    /// layers may stay empty) and the mesh undeformed.
    #[arg(long)]
    pub no_optimize: bool,
    /// Recorded in the report; the search itself uses no randomness.
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub seed: u64,
    /// Stop after this many seconds (exit 1, nothing written): the grid search and every
    /// deformation step look at the clock.
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds, allow_negative_numbers = true)]
    pub time_limit: Option<f64>,
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// Longest time limit accepted: the library's, about 30 years, so every deadline fits the clock.
pub const MAX_SECONDS: f64 = interlock_design::MAX_TIME_LIMIT;

/// Most worker threads: more only costs memory and start-up time.
pub const MAX_JOBS: usize = 256;

fn parse_seconds(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v > 0.0 && v <= MAX_SECONDS => Ok(v),
        _ => Err(format!("{s:?}: give a number of seconds above 0 and at most {MAX_SECONDS:e}")),
    }
}

fn parse_jobs(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if (1..=MAX_JOBS).contains(&n) => Ok(n),
        _ => Err(format!("{s:?}: give a number of threads from 1 to {MAX_JOBS}")),
    }
}

fn parse_level(s: &str) -> Result<usize, String> {
    if s.eq_ignore_ascii_case("max") {
        return Ok(interlock_design::HUNT);
    }
    match s.trim().parse::<usize>() {
        Ok(l) if (1..interlock_design::HUNT).contains(&l) => Ok(l),
        _ => Err(format!("{s:?} is not a level: give a whole number of at least 1, or max to hunt")),
    }
}

fn parse_dims(s: &str) -> Result<[usize; 3], String> {
    let parts: Vec<&str> = s.split(['x', 'X']).collect();
    let nums: Result<Vec<usize>, _> = parts.iter().map(|p| p.trim().parse::<usize>()).collect();
    match nums {
        Ok(n) if n.len() == 3 && n.iter().all(|&v| v > 0) => Ok([n[0], n[1], n[2]]),
        _ => Err(format!("{s:?} is not W x H x D with three positive integers, e.g. 8x6x9")),
    }
}

/// Flags of `interlock render`.
#[derive(clap::Args, Debug)]
pub struct RenderArgs {
    /// A `.puz`, or a folder holding `puzzle.puz` (as `design` writes).
    pub path: PathBuf,
    /// Picture size in pixels.
    #[arg(long, value_name = "WxH", default_value = "800x600", value_parser = parse_size)]
    pub size: [u32; 2],
    /// Also write disassembly.gif: the assembled puzzle and every step, looping.
    #[arg(long)]
    pub gif: bool,
    /// Also write sheet.pdf, instructions to print and ship with the puzzle: the assembled
    /// puzzle, the pieces apart with their numbers, and every disassembly step in order with its
    /// move (A4, six steps a page).
    #[arg(long)]
    pub sheet: bool,
    /// Output folder (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

fn parse_size(s: &str) -> Result<[u32; 2], String> {
    let parts: Vec<&str> = s.split(['x', 'X']).collect();
    match parts.as_slice() {
        [w, h] => match (w.trim().parse::<u32>(), h.trim().parse::<u32>()) {
            (Ok(w), Ok(h)) if (16..=4096).contains(&w) && (16..=4096).contains(&h) => Ok([w, h]),
            _ => Err(format!("{s:?}: width and height must be whole numbers from 16 to 4096")),
        },
        _ => Err(format!("{s:?} is not WxH, e.g. 800x600")),
    }
}
