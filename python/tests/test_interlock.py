"""The Python package against the shipped reference data: the 52 published levels and graph
sizes, design round trips, files, pictures, errors, progress and interruption."""

from __future__ import annotations

import csv
import json
import os
import signal
import threading
import zipfile
from pathlib import Path

import numpy as np
import pytest

import interlock

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = Path(os.environ.get("INTERLOCK_REFERENCE", ROOT / "data" / "reference"))


def expected_rows():
    with open(REFERENCE / "expected.tsv", newline="") as f:
        return list(csv.DictReader(f, delimiter="\t"))


def optional(value: str):
    return None if value in ("", "-", "null") else int(value)


@pytest.mark.parametrize("row", expected_rows(), ids=lambda r: r["puzzle"].rsplit("/", 1)[-1])
def test_every_published_puzzle_has_its_level_and_graph_sizes(row):
    puzzle = interlock.read(REFERENCE / "puzzles" / row["puzzle"])
    assert "x".join(map(str, puzzle.dims)) == row["dims"]
    assert puzzle.num_pieces == int(row["pieces"])
    assert int((puzzle.labels > 0).sum()) == int(row["filled_voxels"])
    a = interlock.analyze(puzzle)
    assert a.level == int(row["level"])
    assert (a.kernel_nodes, a.kernel_edges, a.kernel_targets) == tuple(
        optional(row[k]) for k in ("kernel_nodes", "kernel_edges", "kernel_targets")
    )
    assert (a.complete_nodes, a.complete_edges) == (optional(row["complete_nodes"]), optional(row["complete_edges"]))
    # The plan takes it apart: the first removal comes after level - 1 moves.
    first_removal = next(i for i, s in enumerate(a.plan) if s.removed)
    assert first_removal + 1 == a.level


def cube(n: int) -> interlock.Puzzle:
    return interlock.Puzzle(np.ones((n, n, n), dtype=np.uint8))


def test_labels_are_indexed_x_y_z_and_round_trip():
    labels = np.zeros((3, 2, 4), dtype=np.uint8)
    labels[:, :, :2] = 1
    labels[:, :, 2:] = 2
    labels[2, 1, 3] = 0
    p = interlock.Puzzle(labels)
    assert p.dims == (3, 2, 4)
    assert p.piece_sizes == [12, 11]
    assert np.array_equal(p.labels, labels)
    # The file order is x fastest: the last cell of the .puz is (2, 1, 3).
    numbers = p.to_puz().split()
    assert numbers[-1] == "0" and numbers[-2] == "2"
    assert interlock.Puzzle(p.labels) == p


def test_files_round_trip_through_every_format(tmp_path):
    row = expected_rows()[0]
    p = interlock.read(REFERENCE / "puzzles" / row["puzzle"])
    for ext in ("puz", "xmpuzzle"):
        path = tmp_path / f"p.{ext}"
        p.write(path)
        assert interlock.read(path) == p, ext
    p.write(tmp_path / "shape.vol")
    shape = interlock.read(tmp_path / "shape.vol")
    assert shape.num_pieces == 1 and np.array_equal(shape.labels > 0, p.labels > 0)


def test_bad_input_raises_input_error_with_the_reason(tmp_path):
    bad = tmp_path / "bad.puz"
    bad.write_text("2 2 x\n1 1 1 1\n")
    with pytest.raises(interlock.InputError, match="bad.puz"):
        interlock.read(bad)
    with pytest.raises(FileNotFoundError):
        interlock.read(tmp_path / "missing.puz")
    with pytest.raises(interlock.InputError):
        interlock.Puzzle(np.zeros((2, 2), dtype=np.uint8))
    with pytest.raises(interlock.InputError):
        interlock.Puzzle(np.full((2, 2, 2), 300))
    with pytest.raises(interlock.InputError):
        interlock.Puzzle(np.zeros((2, 2, 2), dtype=np.uint8))  # no voxels
    with pytest.raises(interlock.InputError, match="level"):
        interlock.design(cube(3), pieces=3, level=0)
    with pytest.raises(interlock.InputError, match="time_limit"):
        interlock.design(cube(3), pieces=3, level=2, time_limit=-1)
    with pytest.raises(interlock.InputError, match="write takes"):
        cube(2).write(tmp_path / "x.exe")


def test_a_graph_over_its_budget_is_a_task_error():
    row = max(expected_rows(), key=lambda r: optional(r["complete_nodes"]) or 0)
    p = interlock.read(REFERENCE / "puzzles" / row["puzzle"])
    with pytest.raises(interlock.TaskError, match="max_configs"):
        interlock.analyze(p, max_configs=5)


def test_the_kernel_budget_is_the_clis():
    """``kernel_budget`` takes ``analyze --kernel-budget``'s words. Three loose cubes in an open
    box come out in three moves, but the kernel graph holds nearly every placement of the cubes:
    ``"auto"`` drops it once it grows far beyond what the level needed, a number drops it past
    that many configurations; the level and the plan stay those of the whole graph."""
    labels = _loose_cubes_in_a_closed_box(8, 3).labels.copy()
    labels[8, 8, 9] = 0  # a hole in the top, above the hollow's far corner
    p = interlock.Puzzle(labels)
    auto = interlock.analyze(p, kernel_budget="auto")
    budget = interlock.analyze(p, kernel_budget=1000)
    assert (auto.level, auto.kernel_nodes, auto.record["kernel_graph_status"]) == (3, None, "beyond_level")
    assert (budget.level, budget.kernel_nodes, budget.record["kernel_graph_status"]) == (3, None, "over_kernel_budget")
    assert auto.plan == budget.plan and len(auto.plan) == 9
    with pytest.raises(interlock.InputError, match="kernel_budget"):
        interlock.analyze(p, kernel_budget="lots")
    # A published puzzle keeps its whole kernel graph under "auto", as under the default "max".
    row = expected_rows()[0]
    published = interlock.read(REFERENCE / "puzzles" / row["puzzle"])
    assert interlock.analyze(published, kernel_budget="auto").kernel_nodes == interlock.analyze(published).kernel_nodes


def test_rotations_find_the_shelfs_shortcut_and_a_rotation_safe_design_keeps_its_level():
    row = next(r for r in expected_rows() if "Shelf" in r["puzzle"])
    shelf = interlock.read(REFERENCE / "puzzles" / row["puzzle"])
    plain = interlock.analyze(shelf)
    assert plain.level == 15 and plain.level_with_rotations is None and plain.rotations is None
    turned = interlock.analyze(shelf, rotations=True)
    assert turned.level == 15 and turned.level_with_rotations == 11
    r = turned.rotations
    assert r["gap"] == 0.02 and r["shortens"] and r["status"] == "done"
    turns = [s for s in r["plan"] if s["kind"] == "turn"]
    assert turns and abs(turns[0]["angle"]) == 90 and turns[0]["axis"] in "xyz"
    with pytest.raises(ValueError, match="bevel 0.3"):
        interlock.analyze(shelf, rotations=True, bevel=0.3)
    safe = interlock.design(cube(5), pieces=4, level=10, seed=1, time_limit=60, rotation_safe=True, bevel=0.06)
    assert safe.reached
    rec = safe.report["rotations"]
    assert rec["safe"] and rec["level_with_rotations"] >= 10 and rec["bevel"] == 0.06
    assert interlock.analyze(safe.puzzle, rotations=True, bevel=0.06).level_with_rotations == rec["level_with_rotations"]


def test_design_reaches_its_level_deterministically_and_round_trips(tmp_path):
    seen = []
    result = interlock.design(cube(4), pieces=3, level=4, seed=7, time_limit=60, progress=seen.append)
    assert result.reached and result.level >= 4
    assert result.puzzle.num_pieces == 3
    assert interlock.analyze(result.puzzle).level == result.level
    assert seen and {"seconds", "trials", "evaluations", "best_level"} <= set(seen[-1])
    again = interlock.design(cube(4), pieces=3, level=4, seed=7, time_limit=60, jobs=1)
    assert again.puzzle == result.puzzle, "same seed, same puzzle, on one thread or all"
    result.puzzle.write(tmp_path / "d.puz")
    assert interlock.analyze(interlock.read(tmp_path / "d.puz")).level == result.level
    assert result.report["piece_sizes"] == result.puzzle.piece_sizes and result.report["reached"]
    raised = interlock.modify(result.puzzle, level=result.level + 1, seed=3, time_limit=30)
    # Modify starts from the puzzle it is given, so it always has one at least as good.
    assert raised.puzzle is not None and raised.level >= result.level
    assert np.array_equal(raised.puzzle.labels > 0, result.puzzle.labels > 0), "modify keeps the shape"


def test_a_progress_callback_that_raises_stops_the_run():
    def stop(_report):
        raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        interlock.design(cube(5), pieces=4, level=None, time_limit=120, progress=stop)


def test_ctrl_c_interrupts_a_hunt():
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            interlock.design(cube(5), pieces=4, level=None, time_limit=120)
    finally:
        timer.cancel()


def test_assemble_counts_a_unique_reference_assembly():
    row = expected_rows()[0]
    found = interlock.assemble(interlock.read(REFERENCE / "puzzles" / row["puzzle"]), time_limit=120)
    # Every published puzzle goes together exactly one way (the CLI's assembler test counts all 52).
    assert (found["assemblies"], found["solutions"], found["unique"], found["complete"]) == (1, 1, True, True)
    assert found["levels"] == [int(row["level"])]


def test_assemble_follows_burrtools_rotation_settings():
    # A bar of three: a domino and a cube. Its half turn maps domino-left onto domino-right.
    labels = np.zeros((3, 1, 1), dtype=np.uint8)
    labels[:2, 0, 0] = 1
    labels[2, 0, 0] = 2
    bar = interlock.Puzzle(labels)
    counts = {r: interlock.assemble(bar, rotations=r) for r in ("merged", "kept", "complete")}
    assert {r: c["assemblies"] for r, c in counts.items()} == {"merged": 1, "kept": 2, "complete": 1}
    assert counts["kept"]["rotation_rule"] == "kept"
    with pytest.raises(interlock.InputError, match="rotations"):
        interlock.assemble(bar, rotations="sideways")


def test_pictures_and_printable_pieces(tmp_path):
    row = next(r for r in expected_rows() if r["puzzle"].endswith("Sofa_7x8x6_K4_L8.puz"))
    p = interlock.read(REFERENCE / "puzzles" / row["puzzle"])
    png = interlock.render(p, 320, 240)
    assert png.startswith(b"\x89PNG") and p._repr_png_().startswith(b"\x89PNG")
    assert interlock.render(p, 320, 240) == png, "the same picture every time"
    record = interlock.export(p, tmp_path / "print", voxel_mm=10, bevel=0.05, engrave=True, layout=(250, 250))
    assert record["passes"] and record["voxel_check"]["passes"]
    assert {"pieces.3mf", "plate.3mf", "voxel_check.json"} <= set(record["files"])
    assert zipfile.is_zipfile(tmp_path / "print" / "plate.3mf")
    with pytest.raises(interlock.InputError, match="voxel size in mm"):
        interlock.export(p, tmp_path / "x", layout=(250, 250))


def test_a_mesh_is_voxelised_into_a_shape_for_design(tmp_path):
    v = interlock.voxelize(REFERENCE / "meshes" / "Moai.obj.gz", resolution=5, optimize=False, out=tmp_path / "v")
    assert max(v.shape.dims) == 5 and v.shape.num_pieces == 1
    assert (tmp_path / "v" / "volume.vol").is_file() and v.mesh_obj.startswith(("o ", "#", "v "))
    back = interlock.read(tmp_path / "v" / "volume.vol")
    # The .vol keeps the labels exactly and the voxel size to the 6 digits of the authors' format.
    assert np.array_equal(back.labels, v.shape.labels)
    assert back.voxel_size == pytest.approx(v.shape.voxel_size, rel=1e-5)
    assert json.loads((tmp_path / "v" / "report.json").read_text())["dims"] == list(v.shape.dims)


def _loose_cubes_in_a_closed_box(cavity: int, loose: int) -> interlock.Puzzle:
    """Loose unit cubes in a closed box: nothing ever comes out, the kernel graph is every
    placement of the cubes (10^7 for a 6³ cavity and 3 cubes)."""
    n = cavity + 2
    labels = np.full((n, n, n), loose + 1, dtype=np.uint8)
    labels[1:-1, 1:-1, 1:-1] = 0
    for k in range(loose):
        labels[1 + k, 1, 1] = k + 1
    return interlock.Puzzle(labels)


@pytest.mark.parametrize(
    "what",
    ["analyze", "assemble", "design", "modify", "voxelize", "export"],
)
def test_every_time_limit_holds(what, tmp_path):
    """Each long run on an input built to be slow stops within its time limit and 2 s (plus a
    margin for a busy machine), as the CLI does."""
    import time

    limit = 1.0
    moai_puzzle = next(r for r in expected_rows() if "Moai" in r["puzzle"])
    runs = {
        "analyze": lambda: interlock.analyze(_loose_cubes_in_a_closed_box(6, 3), time_limit=limit),
        "assemble": lambda: interlock.assemble(
            interlock.Puzzle(np.repeat(np.arange(1, 33, dtype=np.uint8), 2).reshape(4, 4, 4)), time_limit=limit
        ),
        "design": lambda: interlock.design(cube(24), pieces=4, level=200, time_limit=limit),
        "modify": lambda: interlock.modify(
            interlock.read(ROOT / "examples" / "puzzles" / "slider_lock_l187.puz"), level=100000, time_limit=limit
        ),
        "voxelize": lambda: interlock.voxelize(REFERENCE / "meshes" / "Moai.obj.gz", dims=(8, 6, 9), time_limit=limit),
        "export": lambda: interlock.export(
            interlock.read(REFERENCE / "puzzles" / moai_puzzle["puzzle"]),
            tmp_path / "print",
            mesh=REFERENCE / "meshes" / "Moai.obj.gz",
            time_limit=0.3,
        ),
    }
    start = time.monotonic()
    try:
        result = runs[what]()
    except interlock.TaskError as e:
        assert "time" in str(e), e
    else:
        # A search that runs out of time returns its best (or none); a count says it is incomplete.
        if what in ("design", "modify"):
            assert not result.reached
        elif what == "assemble":
            assert not result["complete"]
        else:
            pytest.fail(f"{what} finished within {limit} s: not a slow input")
    took = time.monotonic() - start
    assert took < limit + 2 + 3, f"{what} took {took:.2f} s with a limit of {limit} s"


def test_time_limits_are_the_librarys_as_in_the_cli():
    """The longest limit any front end takes is the library's (10^9 s, about 30 years); none,
    zero, negative, NaN or larger is refused the same way by every call."""
    small = interlock.read(REFERENCE / "puzzles" / expected_rows()[0]["puzzle"])
    assert interlock.analyze(small, time_limit=1e9).level == int(expected_rows()[0]["level"])
    assert interlock.assemble(small, time_limit=1e9)["unique"]
    for bad in (0.0, -1.0, 1.1e9, float("nan"), float("inf")):
        for run in (
            lambda: interlock.analyze(small, time_limit=bad),
            lambda: interlock.assemble(small, time_limit=bad),
            lambda: interlock.design(cube(3), pieces=2, level=1, time_limit=bad),
            lambda: interlock.voxelize(REFERENCE / "meshes" / "Moai.obj.gz", resolution=3, time_limit=bad),
        ):
            with pytest.raises(interlock.InputError, match="time_limit"):
                run()


def interlock_binary() -> Path:
    """The CLI built beside this package (CI names it in INTERLOCK_BIN)."""
    path = Path(os.environ.get("INTERLOCK_BIN", ROOT / "target" / "release" / "interlock"))
    assert path.is_file(), f"no interlock binary at {path}: build it (cargo build --release) or set INTERLOCK_BIN"
    return path


def without_times(report: dict) -> dict:
    """A report less what differs between two runs of one request: times, the input's name."""
    kept = {k: v for k, v in report.items() if k not in ("input", "seconds", "found_at_seconds", "cluster")}
    kept["history"] = [{k: v for k, v in rise.items() if k != "seconds"} for rise in kept.get("history", [])]
    return kept


def test_design_and_modify_report_as_the_cli_does(tmp_path):
    """One library job behind both front ends: the same request gives the same report, field by
    field, times and the input's name aside (the CLI's own test compares it with the studio's
    and the cluster's)."""
    import subprocess

    solid = tmp_path / "solid.vol"
    solid.write_text("5 5 5\n1 1 1\n" + "1 " * 125)
    cli = [str(interlock_binary()), "design", str(solid), "--pieces", "4", "--level", "6", "--seed", "3"]
    cli += ["--time-limit", "300", "--quiet", "--out", str(tmp_path / "cli")]
    subprocess.run(cli, check=True, capture_output=True)
    from_cli = json.loads((tmp_path / "cli" / "report.json").read_text())
    result = interlock.design(interlock.read(solid), pieces=4, level=6, seed=3, time_limit=300)
    assert result.report["emptied_voxel"] is not None, "the solid cube had a voxel emptied"
    assert result.report["input"] == "python"
    assert without_times(result.report) == without_times(from_cli)
    start = tmp_path / "cli" / "puzzle.puz"
    cli = [str(interlock_binary()), "modify", str(start), "--level", "8", "--seed", "2", "--time-limit", "300"]
    subprocess.run(cli + ["--quiet", "--out", str(tmp_path / "mod")], check=True, capture_output=True)
    from_cli = json.loads((tmp_path / "mod" / "report.json").read_text())
    raised = interlock.modify(interlock.read(start), level=8, seed=2, time_limit=300)
    assert raised.report["command"] == "modify" and raised.level >= 8
    assert without_times(raised.report) == without_times(from_cli)


def test_design_for_a_small_or_big_kernel_graph():
    """graph="small"/"big" as `interlock design --graph`: the level at least the target, the
    kernel graph within the bound, the goal in the report; a bad goal is an InputError."""
    cube5 = cube(5)
    small = interlock.design(cube5, 4, 8, graph="small", graph_nodes=15, time_limit=120)
    assert small.reached and small.level >= 8
    assert small.report["kernel_graph"]["nodes"] <= 15 and small.report["graph"] == "small"
    big = interlock.design(cube5, 4, 8, graph="big", graph_nodes=300, time_limit=120)
    assert big.level >= 8 and big.report["kernel_graph"]["nodes"] >= 300
    assert interlock.analyze(big.puzzle).level == big.level
    with pytest.raises(interlock.InputError, match="big, small or any"):
        interlock.design(cube5, 4, 8, graph="sideways")
    with pytest.raises(interlock.InputError, match="target level"):
        interlock.design(cube5, 4, None, graph="big")


SCHEMAS = ROOT / "docs" / "schema"


def _undeclared(document, schema, root, path="$"):
    """Fields of ``document`` that ``schema`` (resolved against ``root``) names nowhere: the
    committed schemas leave objects open for readers of older versions, so a field the package
    adds or renames without its schema would pass plain validation."""
    def resolve(s):
        while isinstance(s, dict) and "$ref" in s:
            target = root
            for part in s["$ref"].lstrip("#/").split("/"):
                target = target[part]
            s = {**{k: v for k, v in s.items() if k != "$ref"}, **target}
        return s

    def properties(s):
        s = resolve(s)
        found = dict(s.get("properties", {})) if isinstance(s, dict) else {}
        for key in ("allOf", "anyOf", "oneOf"):
            for branch in s.get(key, []) if isinstance(s, dict) else []:
                for name, sub in properties(branch).items():
                    found.setdefault(name, sub)
        return found

    def items(s):
        s = resolve(s)
        out = [s["items"]] if isinstance(s, dict) and isinstance(s.get("items"), dict) else []
        for key in ("allOf", "anyOf", "oneOf"):
            for branch in s.get(key, []) if isinstance(s, dict) else []:
                out += items(branch)
        return out

    missing = []
    if isinstance(document, dict):
        declared = properties(schema)
        for name, value in document.items():
            if name not in declared:
                missing.append(f"{path}.{name}")
            else:
                missing += _undeclared(value, declared[name], root, f"{path}.{name}")
    elif isinstance(document, list):
        for n, value in enumerate(document):
            for sub in items(schema)[:1]:
                missing += _undeclared(value, sub, root, f"{path}[{n}]")
    return missing


def _check(name: str, document, extra=()):
    """``document`` validates against docs/schema/``name`` and has no field it does not name;
    ``extra`` names top-level fields the package adds to the CLI's document (and documents)."""
    import jsonschema

    schema = json.loads((SCHEMAS / name).read_text())
    validator = jsonschema.Draft202012Validator(schema)
    errors = [f"{e.message} at {list(e.absolute_path)}" for e in validator.iter_errors(document)]
    assert not errors, f"{name}: {errors}"
    assert not validator.is_valid(12345), f"{name} takes anything"
    kept = {k: v for k, v in document.items() if k not in extra}
    assert not _undeclared(kept, schema, schema), f"{name} does not name {_undeclared(kept, schema, schema)}"


def test_every_document_the_package_returns_follows_the_cli_schema(tmp_path):
    """The records and reports of analyze, design, modify, assemble, voxelize and export are the
    CLI's documents (docs/schema), no field more or less than the schema names."""
    row = next(r for r in expected_rows() if r["puzzle"].endswith("Sofa_7x8x6_K4_L8.puz"))
    sofa = interlock.read(REFERENCE / "puzzles" / row["puzzle"])
    _check("analyze.schema.json", interlock.analyze(sofa).record)
    _check("analyze.schema.json", interlock.analyze(sofa, rotations=True, bevel=0.06).record)
    designed = interlock.design(cube(4), 3, 4, seed=2, time_limit=120)
    assert designed.reached
    _check("design-report.schema.json", designed.report)
    raised = interlock.modify(designed.puzzle, level=designed.level + 1, seed=2, time_limit=120)
    _check("design-report.schema.json", raised.report)
    _check("assemble.schema.json", interlock.assemble(sofa, max=4), extra=("levels",))
    v = interlock.voxelize(REFERENCE / "meshes" / "Moai.obj.gz", resolution=5, optimize=False)
    _check("voxelize-report.schema.json", v.report)
    # A bevel makes the voxel pieces checked (voxel_check.json, the document of a print check).
    record = interlock.export(sofa, tmp_path / "print", voxel_mm=10, bevel=0.05)
    _check("print-check.schema.json", record["voxel_check"])
