//! The `Puzzle` class: a voxel grid of piece labels, as the crates' [`interlock_model::Puzzle`].
//!
//! Labels cross the boundary as bytes in the crates' order (x fastest, then y, then z); the
//! Python layer views them as a numpy array of shape (W, H, D) indexed `labels[x, y, z]`.

use pyo3::prelude::*;
use pyo3::types::PyBytes;

use interlock_model::{Dims, puzzle_to_string};
use interlock_render::{Frame, Scene, render_png};

use crate::input_error;

/// A voxel puzzle: W × H × D cells, each empty (0) or holding a piece (1..K).
#[pyclass(module = "interlock._native", frozen, skip_from_py_object)]
#[derive(Clone)]
pub struct Puzzle {
    pub(crate) inner: interlock_model::Puzzle,
}

impl Puzzle {
    pub(crate) fn of(inner: interlock_model::Puzzle) -> Puzzle {
        Puzzle { inner }
    }
}

#[pymethods]
impl Puzzle {
    /// A puzzle from its grid size `dims` (W, H, D), its labels as bytes (x fastest), and the
    /// voxel edge lengths.
    #[staticmethod]
    #[pyo3(signature = (dims, labels, voxel_size = (1.0, 1.0, 1.0)))]
    fn from_bytes(dims: (usize, usize, usize), labels: &[u8], voxel_size: (f64, f64, f64)) -> PyResult<Puzzle> {
        let (w, h, d) = dims;
        if w == 0
            || h == 0
            || d == 0
            || w > interlock_model::MAX_DIM
            || h > interlock_model::MAX_DIM
            || d > interlock_model::MAX_DIM
        {
            return Err(input_error(format!(
                "a {w}x{h}x{d} grid: every side must be 1 to {}",
                interlock_model::MAX_DIM
            )));
        }
        interlock_model::Puzzle::new(Dims::new(w, h, d), [voxel_size.0, voxel_size.1, voxel_size.2], labels.to_vec())
            .map(Puzzle::of)
            .map_err(input_error)
    }

    /// (W, H, D).
    #[getter]
    fn dims(&self) -> (usize, usize, usize) {
        let [w, h, d] = self.inner.dims().as_array();
        (w, h, d)
    }

    /// The voxel edge lengths.
    #[getter]
    fn voxel_size(&self) -> (f64, f64, f64) {
        let [a, b, c] = self.inner.voxel_size();
        (a, b, c)
    }

    /// K.
    #[getter]
    fn num_pieces(&self) -> usize {
        self.inner.num_pieces()
    }

    /// Voxels of each piece, piece 1 first.
    #[getter]
    fn piece_sizes(&self) -> Vec<usize> {
        self.inner.piece_sizes()
    }

    /// The labels as bytes, x fastest.
    fn label_bytes<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        PyBytes::new(py, self.inner.labels())
    }

    /// The `.puz` text (the authors' format).
    fn to_puz(&self) -> String {
        puzzle_to_string(&self.inner)
    }

    /// A PNG picture: `scene` is "assembled" or "exploded".
    #[pyo3(signature = (width = 800, height = 600, scene = "assembled"))]
    fn render_png<'py>(&self, py: Python<'py>, width: u32, height: u32, scene: &str) -> PyResult<Bound<'py, PyBytes>> {
        if !(16..=8192).contains(&width) || !(16..=8192).contains(&height) {
            return Err(input_error(format!("a {width}x{height} picture: give 16 to 8192 pixels a side")));
        }
        let scene = match scene {
            "assembled" => Scene::assembled(&self.inner),
            "exploded" => Scene::exploded(&self.inner, 1.0),
            other => return Err(input_error(format!("scene {other:?}: give \"assembled\" or \"exploded\""))),
        };
        let frame = Frame::fitted(&self.inner, scene);
        let png = py
            .detach(|| render_png(&self.inner, &frame, width, height))
            .ok_or_else(|| input_error("the picture could not be drawn"))?;
        Ok(PyBytes::new(py, &png))
    }

    fn __eq__(&self, other: &Puzzle) -> bool {
        self.inner.dims() == other.inner.dims()
            && self.inner.labels() == other.inner.labels()
            && self.inner.voxel_size() == other.inner.voxel_size()
    }

    fn __hash__(&self) -> u64 {
        use std::hash::{Hash, Hasher};
        let mut h = std::collections::hash_map::DefaultHasher::new();
        self.inner.dims().as_array().hash(&mut h);
        self.inner.labels().hash(&mut h);
        h.finish()
    }
}
