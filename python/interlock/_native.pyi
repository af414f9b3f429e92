"""Type stubs of the native module (the Rust crates); use the functions of ``interlock``."""

from typing import Any, Callable, Dict, Optional, Tuple

__version__: str

class InputError(ValueError): ...
class TaskError(RuntimeError): ...

class Puzzle:
    @staticmethod
    def from_bytes(
        dims: Tuple[int, int, int], labels: bytes, voxel_size: Tuple[float, float, float] = ...
    ) -> "Puzzle": ...
    @property
    def dims(self) -> Tuple[int, int, int]: ...
    @property
    def voxel_size(self) -> Tuple[float, float, float]: ...
    @property
    def num_pieces(self) -> int: ...
    @property
    def piece_sizes(self) -> list[int]: ...
    def label_bytes(self) -> bytes: ...
    def to_puz(self) -> str: ...
    def render_png(self, width: int = ..., height: int = ..., scene: str = ...) -> bytes: ...
    def __eq__(self, other: object) -> bool: ...
    def __hash__(self) -> int: ...

def read(path: str, problem: int = ...) -> Puzzle: ...
def write(puzzle: Puzzle, path: str) -> None: ...
def voxelize(
    path: str,
    dims: Optional[Tuple[int, int, int]] = ...,
    resolution: Optional[int] = ...,
    optimize: bool = ...,
    seed: int = ...,
    out: Optional[str] = ...,
    time_limit: Optional[float] = ...,
) -> Tuple[Puzzle, str, str]: ...
def export(
    puzzle: Puzzle,
    out: str,
    format: str = ...,
    tolerance: float = ...,
    voxel_mm: Optional[float] = ...,
    bevel: float = ...,
    engrave: bool = ...,
    layout: Optional[Tuple[float, float]] = ...,
    mesh: Optional[str] = ...,
    time_limit: Optional[float] = ...,
) -> str: ...
def analyze(
    puzzle: Puzzle,
    max_configs: int = ...,
    time_limit: Optional[float] = ...,
    name: str = ...,
    rotations: bool = ...,
    tolerance: float = ...,
    bevel: float = ...,
    kernel_budget: str = ...,
) -> str: ...
def design(
    shape: Puzzle,
    pieces: int,
    search: Any,
    e1: bool = ...,
    progress: Optional[Callable[[Dict[str, Any]], None]] = ...,
) -> Tuple[Optional[Puzzle], str]: ...
def modify(
    puzzle: Puzzle, search: Any, progress: Optional[Callable[[Dict[str, Any]], None]] = ...
) -> Tuple[Optional[Puzzle], str]: ...
def assemble(
    puzzle: Puzzle,
    max: Optional[int] = ...,
    time_limit: float = ...,
    max_configs: int = ...,
    keep_mirrors: bool = ...,
    rotations: str = ...,
) -> str: ...
