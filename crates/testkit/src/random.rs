//! Random small puzzles for property tests: a box cut into K face-connected pieces by growing
//! them from random seeds, driven by a caller-supplied sequence of numbers so that proptest can
//! shrink it.

use interlock_model::{Dims, Direction, Puzzle};

/// A `dims` box split into `pieces` connected pieces, grown from seeds chosen by `choices`
/// (any numbers; they are used modulo what is needed). `None` if the choices starve a piece.
pub fn random_puzzle(dims: Dims, pieces: usize, choices: &[u32]) -> Option<Puzzle> {
    let cells = dims.cells();
    if pieces == 0 || pieces > cells || choices.is_empty() {
        return None;
    }
    let mut next = {
        let mut i = 0usize;
        move |m: usize| {
            let v = choices[i % choices.len()] as usize ^ (i / choices.len()).wrapping_mul(0x9e37_79b9);
            i += 1;
            v % m
        }
    };
    let mut labels = vec![0u8; cells];
    let mut placed = 0;
    while placed < pieces {
        let c = next(cells);
        if labels[c] == 0 {
            placed += 1;
            labels[c] = placed as u8;
        }
    }
    // Grow: repeatedly give an empty cell next to some piece to that piece.
    let mut filled = pieces;
    let mut guard = 0;
    while filled < cells && guard < cells * 64 {
        guard += 1;
        let c = next(cells);
        if labels[c] != 0 {
            continue;
        }
        let cell = dims.cell(c);
        let start = next(6);
        for k in 0..6 {
            let d = Direction::from_index((start + k) % 6);
            if let Some(j) = dims.index(Dims::step(cell, d))
                && labels[j] != 0
            {
                labels[c] = labels[j];
                filled += 1;
                break;
            }
        }
    }
    // Whatever is left goes to a neighbour deterministically.
    while filled < cells {
        for c in 0..cells {
            if labels[c] == 0 {
                let cell = dims.cell(c);
                if let Some(l) = Direction::ALL
                    .iter()
                    .filter_map(|&d| dims.index(Dims::step(cell, d)))
                    .map(|j| labels[j])
                    .find(|&l| l != 0)
                {
                    labels[c] = l;
                    filled += 1;
                }
            }
        }
    }
    Puzzle::new(dims, [1.0; 3], labels).ok()
}

/// `puzzle` with a few voxels handed to a neighbouring piece, chosen by `choices`; every piece
/// stays non-empty and 6-connected. Gives varied puzzles that still interlock now and then.
pub fn perturb_puzzle(puzzle: &Puzzle, choices: &[u32]) -> Puzzle {
    let dims = puzzle.dims();
    let mut current = puzzle.clone();
    for pair in choices.chunks(2) {
        let labels = current.labels();
        let c = pair[0] as usize % labels.len();
        let d = Direction::from_index(pair.get(1).copied().unwrap_or(0) as usize % 6);
        let Some(n) = dims.index(Dims::step(dims.cell(c), d)) else { continue };
        if labels[c] == 0 || labels[n] == 0 || labels[c] == labels[n] {
            continue;
        }
        let mut next = labels.to_vec();
        next[c] = labels[n];
        if let Ok(p) = Puzzle::new(dims, current.voxel_size(), next)
            && p.num_pieces() == current.num_pieces()
            && p.disconnected_pieces().is_empty()
        {
            current = p;
        }
    }
    current
}
