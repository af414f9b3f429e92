"""Interlock from Python: analyse, design and fabricate high-level interlocking puzzles.

The work is done by the Rust crates (the ones the ``interlock`` command runs); this module only
converts between them and Python objects.

Labels layout
-------------
``Puzzle.labels`` is a ``numpy.uint8`` array of shape ``(W, H, D)`` indexed ``labels[x, y, z]``:
0 is an empty cell, 1..K the piece holding it. (The files store x fastest, then y, then z; the
array is that buffer seen in Fortran order, so ``labels[x, y, z]`` is cell (x, y, z).)

Example::

    import interlock
    shape = interlock.read("data/reference/volumes/Cube_5x5x5_E1.vol")
    result = interlock.design(shape, pieces=4, level=6, time_limit=60)
    result.puzzle.write("cube.puz")
    print(interlock.analyze(result.puzzle).level)
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from ._native import InputError, TaskError

__version__ = _native.__version__

PathLike = Union[str, "os.PathLike[str]"]

__all__ = [
    "Puzzle",
    "Analysis",
    "Step",
    "DesignResult",
    "Voxelization",
    "InputError",
    "TaskError",
    "read",
    "analyze",
    "design",
    "modify",
    "assemble",
    "voxelize",
    "export",
    "render",
]


class Puzzle:
    """A voxel puzzle: a W x H x D grid whose cells are empty (0) or hold piece 1..K.

    ``Puzzle(labels)`` takes any integer array of shape (W, H, D) (see the module's labels
    layout); ``voxel_size`` is the edge length of a voxel along x, y and z.
    """

    __slots__ = ("_p",)

    def __init__(self, labels: Any, voxel_size: Sequence[float] = (1.0, 1.0, 1.0)) -> None:
        if isinstance(labels, _native.Puzzle):
            self._p = labels
            return
        array = np.asarray(labels)
        if array.ndim != 3:
            raise InputError(f"labels must be a 3-D array (W, H, D), not of shape {array.shape}")
        if array.size and (array.min() < 0 or array.max() > 255 or not np.issubdtype(array.dtype, np.integer)):
            raise InputError("labels must be integers from 0 (empty) to the number of pieces")
        data = np.asarray(array, dtype=np.uint8).tobytes(order="F")
        w, h, d = (int(n) for n in array.shape)
        self._p = _native.Puzzle.from_bytes((w, h, d), data, tuple(float(v) for v in voxel_size))

    @property
    def labels(self) -> np.ndarray:
        """The piece of each cell, shape (W, H, D), ``labels[x, y, z]`` (a read-only copy)."""
        w, h, d = self._p.dims
        array = np.frombuffer(self._p.label_bytes(), dtype=np.uint8).reshape((w, h, d), order="F")
        return array

    @property
    def dims(self) -> Tuple[int, int, int]:
        """(W, H, D)."""
        return self._p.dims

    @property
    def voxel_size(self) -> Tuple[float, float, float]:
        """The voxel edge lengths along x, y, z."""
        return self._p.voxel_size

    @property
    def num_pieces(self) -> int:
        """K, the number of pieces."""
        return self._p.num_pieces

    @property
    def piece_sizes(self) -> List[int]:
        """Voxels of each piece, piece 1 first."""
        return list(self._p.piece_sizes)

    def write(self, path: PathLike) -> None:
        """Writes ``.puz``, ``.vol`` (the shape) or ``.xmpuzzle`` (BurrTools) by the extension,
        atomically (a temporary file renamed into place)."""
        _native.write(self._p, os.fspath(path))

    def to_puz(self) -> str:
        """The ``.puz`` text."""
        return self._p.to_puz()

    def render(self, width: int = 800, height: int = 600, scene: str = "assembled") -> bytes:
        """A PNG picture (bytes): ``scene`` is "assembled" or "exploded"."""
        return self._p.render_png(width, height, scene)

    def _repr_png_(self) -> bytes:
        return self.render(480, 360)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Puzzle) and self._p == other._p

    def __hash__(self) -> int:
        return hash(self._p)

    def __repr__(self) -> str:
        w, h, d = self.dims
        return f"<interlock.Puzzle {w}x{h}x{d}, {self.num_pieces} pieces {self.piece_sizes}>"


@dataclass(frozen=True)
class Step:
    """One step of a disassembly plan: ``pieces`` (numbered from 1) move ``distance`` cells
    along ``direction`` ("+x", "-y", ...); ``distance`` is None for a removal."""

    pieces: List[int]
    direction: str
    distance: Optional[int]
    removed: bool


@dataclass(frozen=True)
class Analysis:
    """What the solver says about a puzzle (the record of ``interlock analyze --json``)."""

    level: Optional[int]
    """Fewest moves to take out the first subassembly, the removal included (None: no removal)."""
    state: Optional[str]
    lock_state: Optional[str]
    kernel_nodes: Optional[int]
    kernel_edges: Optional[int]
    kernel_targets: Optional[int]
    complete_nodes: Optional[int]
    complete_edges: Optional[int]
    disassemblable: Optional[bool]
    plan: List[Step]
    record: Dict[str, Any] = field(repr=False)
    """The whole record, as JSON would give it."""

    @property
    def level_with_rotations(self) -> Optional[int]:
        """With ``analyze(rotations=True)``: the level when printed pieces may also turn a quarter
        turn (None when nothing comes out or the search stopped; ``record["rotations"]`` says
        which, with the plan and its turns)."""
        return self.record.get("level_with_rotations")

    @property
    def rotations(self) -> Optional[Dict[str, Any]]:
        """With ``analyze(rotations=True)``: the search with turns (gap, bevel, status, shortens,
        plan with each turn's axis, angle and line, counts); None otherwise."""
        return self.record.get("rotations")

    @property
    def interlocking(self) -> bool:
        """Whether only one piece (the key) can move in the assembled puzzle."""
        return self.lock_state == "interlocking"


def _analysis(record: Dict[str, Any]) -> Analysis:
    kernel = record.get("kernel_graph") or {}
    complete = record.get("complete_graph") or {}
    return Analysis(
        level=record.get("level"),
        state=record.get("state"),
        lock_state=record.get("lock_state"),
        kernel_nodes=kernel.get("nodes"),
        kernel_edges=kernel.get("edges"),
        kernel_targets=kernel.get("targets"),
        complete_nodes=complete.get("nodes"),
        complete_edges=complete.get("edges"),
        disassemblable=record.get("disassemblable"),
        plan=[Step(s["pieces"], s["direction"], s.get("distance"), s["removed"]) for s in record.get("plan", [])],
        record=record,
    )


@dataclass(frozen=True)
class DesignResult:
    """The best puzzle of a design or modify run (None when no valid one was found), its level,
    whether it reached the target, and the run's report (report.json of the CLI)."""

    puzzle: Optional[Puzzle]
    level: Optional[int]
    reached: bool
    report: Dict[str, Any] = field(repr=False)


@dataclass(frozen=True)
class Voxelization:
    """A voxelised mesh: the shape (one piece), the report, and the mesh placed over the grid
    (OBJ text, in the frame of the puzzle files: what ``export(mesh=...)`` cuts smooth pieces
    from once written to a file)."""

    shape: Puzzle
    report: Dict[str, Any] = field(repr=False)
    mesh_obj: str = field(repr=False)


def read(path: PathLike, problem: int = 1) -> Puzzle:
    """Reads a ``.puz``, ``.vol`` or ``.xmpuzzle`` (its problem ``problem``, from 1)."""
    return Puzzle(_native.read(os.fspath(path), problem))


def analyze(
    puzzle: Puzzle,
    max_configs: int = 10_000_000,
    time_limit: Optional[float] = None,
    name: str = "puzzle",
    rotations: bool = False,
    tolerance: float = 0.02,
    bevel: float = 0.0,
    kernel_budget: Union[int, str] = "max",
) -> Analysis:
    """The level, the kernel and complete graph sizes and the disassembly plan of ``puzzle``.

    ``kernel_budget`` says how much of the kernel graph to build, as ``analyze --kernel-budget``:
    ``"max"`` (the default here: the whole graph, within ``max_configs``), a number of
    configurations, or ``"auto"`` (the CLI's default: 200,000, and a graph growing past 4 times
    what its level needed is dropped). A graph not built has ``kernel_nodes`` None and
    ``record["kernel_graph_status"]`` says why; the level and the plan are the same.

    With ``rotations``, also the level when its printed pieces (gap ``tolerance``, bevel
    ``bevel``, fractions of the voxel as in ``export``) may turn a quarter turn, decided exactly
    (``Analysis.level_with_rotations``, ``Analysis.rotations``), as ``analyze --rotations``.

    Raises TaskError when the graph needs more than ``max_configs`` configurations or
    ``time_limit`` seconds, ValueError for a gap or bevel the pieces cannot have; the GIL is
    released meanwhile and Ctrl-C interrupts.
    """
    text = _native.analyze(puzzle._p, max_configs, time_limit, name, rotations, tolerance, bevel, str(kernel_budget))
    return _analysis(json.loads(text))


ProgressCallback = Callable[[Dict[str, Any]], None]


class _Search:
    """The search settings of design and modify, as the native module reads them."""

    def __init__(
        self,
        level: Optional[int],
        seed: int,
        time_limit: float,
        unique: bool,
        jobs: Optional[int],
        graph: Optional[str] = None,
        graph_nodes: Optional[int] = None,
        rotation_safe: bool = False,
        tolerance: float = 0.02,
        bevel: float = 0.0,
    ) -> None:
        if level is not None and (not isinstance(level, int) or level < 1):
            raise InputError(f"level {level!r}: give a level of at least 1, or None for as high as possible")
        self.level, self.seed, self.time_limit, self.unique, self.jobs = level, seed, float(time_limit), unique, jobs
        self.graph, self.graph_nodes = graph, graph_nodes
        self.rotation_safe = (float(tolerance), float(bevel)) if rotation_safe else None


def _result(found: Tuple[Optional[Any], str]) -> DesignResult:
    native, text = found
    report = json.loads(text)
    return DesignResult(
        puzzle=Puzzle(native) if native is not None else None,
        level=report.get("level"),
        reached=bool(report.get("reached")),
        report=report,
    )


def design(
    shape: Puzzle,
    pieces: int,
    level: Optional[int],
    *,
    seed: int = 1,
    time_limit: float = 120.0,
    unique: bool = False,
    jobs: Optional[int] = None,
    e1: bool = False,
    graph: Optional[str] = None,
    graph_nodes: Optional[int] = None,
    rotation_safe: bool = False,
    tolerance: float = 0.02,
    bevel: float = 0.0,
    progress: Optional[ProgressCallback] = None,
) -> DesignResult:
    """Designs ``pieces`` interlocking pieces of level at least ``level`` from ``shape`` (its
    filled cells), as ``interlock design``: ``level=None`` hunts for the highest level until
    ``time_limit``; ``unique`` accepts only puzzles that assemble one way; ``e1`` empties an
    enclosed voxel for the key; ``jobs`` worker threads (all cores by default). ``progress`` is
    called with a dict (seconds, trials, evaluations, best_level, best_found_at) as the search
    goes. ``graph="big"`` (or ``"small"``) designs for the kernel graph too: once the level is
    reached, its kernel graph is made as large (a maze) or as small (a clean sequential puzzle)
    as ``time_limit`` allows, or until it has at least (at most) ``graph_nodes`` nodes.
    ``rotation_safe`` accepts only puzzles whose level stays at least ``level`` when the printed
    pieces (gap ``tolerance``, bevel ``bevel``) may also turn; ``report["rotations"]`` gives the
    level with turns. The same seed gives the same puzzle on any thread count. The GIL is
    released; Ctrl-C stops the search and raises KeyboardInterrupt.
    """
    search = _Search(level, seed, time_limit, unique, jobs, graph, graph_nodes, rotation_safe, tolerance, bevel)
    return _result(_native.design(shape._p, pieces, search, e1, progress))


def modify(
    puzzle: Puzzle,
    level: Optional[int],
    *,
    seed: int = 1,
    time_limit: float = 120.0,
    unique: bool = False,
    jobs: Optional[int] = None,
    graph: Optional[str] = None,
    graph_nodes: Optional[int] = None,
    progress: Optional[ProgressCallback] = None,
) -> DesignResult:
    """Raises the level of ``puzzle`` to at least ``level`` (None: as high as possible), keeping
    its shape and its pieces connected, as ``interlock modify``; options as in :func:`design`."""
    search = _Search(level, seed, time_limit, unique, jobs, graph, graph_nodes)
    return _result(_native.modify(puzzle._p, search, progress))


def assemble(
    puzzle: Puzzle,
    max: Optional[int] = None,
    time_limit: float = 600.0,
    max_configs: int = 10_000_000,
    keep_mirrors: bool = False,
    rotations: str = "merged",
) -> Dict[str, Any]:
    """How many ways the pieces go together into the puzzle's shape (pieces rotated and moved, up
    to the shape's symmetries) and the level of each assembly that comes apart: the record
    ``interlock assemble --json`` prints (docs/schema/assemble.schema.json: assemblies, unique,
    complete, solutions, per_assembly, rotation_rule, ...), plus ``levels``, each assembly's level
    (None where it does not come apart). ``rotations`` is BurrTools' rule for rotated copies:
    "merged" (its default), "kept" ("keep rotated solutions") or "complete" ("expensive rotation
    check")."""
    record = json.loads(_native.assemble(puzzle._p, max, time_limit, max_configs, keep_mirrors, rotations))
    record["levels"] = [a["level"] for a in record["per_assembly"]]
    return record


def voxelize(
    mesh: PathLike,
    dims: Optional[Tuple[int, int, int]] = None,
    resolution: Optional[int] = None,
    *,
    optimize: bool = True,
    seed: int = 1,
    out: Optional[PathLike] = None,
    time_limit: Optional[float] = None,
) -> Voxelization:
    """Voxelises a mesh (OBJ, STL, PLY, 3MF; gzip too) into ``dims`` or ``resolution`` voxels
    along its longest side, with the grid search and deformation of Algorithm 1 unless
    ``optimize=False``; with ``out``, writes volume.vol, optimized.obj and report.json there.
    ``time_limit`` (seconds) stops it with ``TaskError``."""
    shape, report, obj = _native.voxelize(
        os.fspath(mesh), dims, resolution, optimize, seed, None if out is None else os.fspath(out), time_limit
    )
    return Voxelization(Puzzle(shape), json.loads(report), obj)


def export(
    puzzle: Puzzle,
    out: PathLike,
    *,
    format: str = "3mf",
    tolerance: float = 0.02,
    voxel_mm: Optional[float] = None,
    bevel: float = 0.0,
    engrave: bool = False,
    layout: Optional[Tuple[float, float]] = None,
    mesh: Optional[PathLike] = None,
    time_limit: Optional[float] = None,
) -> Dict[str, Any]:
    """Printable pieces in the folder ``out`` (replaced whole), as ``interlock export``: the gap
    ``tolerance`` and ``bevel`` as fractions of the voxel, ``engrave`` the piece numbers,
    ``layout=(X, Y)`` one plate for a bed of X x Y mm (needs ``voxel_mm``), ``mesh`` smooth
    pieces cut from it. Returns the record (pieces, files, checks); raises TaskError, after
    writing, when a piece fails its check, and, writing nothing, past ``time_limit`` seconds."""
    return json.loads(
        _native.export(
            puzzle._p,
            os.fspath(out),
            format,
            tolerance,
            voxel_mm,
            bevel,
            engrave,
            layout,
            None if mesh is None else os.fspath(mesh),
            time_limit,
        )
    )


def render(puzzle: Puzzle, width: int = 800, height: int = 600, scene: str = "assembled") -> bytes:
    """A PNG picture of ``puzzle`` (bytes): "assembled" or "exploded"."""
    return puzzle.render(width, height, scene)
