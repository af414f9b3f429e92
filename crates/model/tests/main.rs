//! The authors' files read and write back byte for byte; random puzzles round-trip.

use interlock_model::{Dims, LabelLayout, parse_puzzle, puzzle_to_string, read_puzzle, read_volume};
use interlock_testkit::{expected_rows, random_puzzle, reference_dir};
use proptest::prelude::*;

#[test]
fn every_published_puz_file_round_trips_byte_for_byte() {
    let mut rows = 0;
    for row in expected_rows() {
        let bytes = std::fs::read(row.path()).expect("reads");
        let puzzle = read_puzzle(&row.path()).expect("parses");
        assert_eq!(puzzle_to_string(&puzzle).as_bytes(), bytes.as_slice(), "{}", row.name());
        assert_eq!(puzzle.dims().as_array().map(|d| d.to_string()).join("x"), row.dims);
        rows += usize::from(puzzle.layout() == LabelLayout::Rows);
    }
    assert!(rows > 0, "some shipped files lay labels out in rows");
}

#[test]
fn every_shipped_volume_reads_and_its_canonical_form_is_stable() {
    let mut seen = 0;
    let mut stack = vec![reference_dir().join("volumes")];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("lists") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "vol") {
                let (v, trailing) = read_volume(&path).unwrap_or_else(|e| panic!("{e}"));
                assert_eq!(v.num_pieces(), 1, "{}", path.display());
                // The authors' 5x5x5 cube volumes carry one number too many; the strict reader says so.
                let name = path.file_name().expect("name").to_string_lossy().into_owned();
                assert_eq!(trailing, usize::from(name == "Cube_5x5x5_E1.vol"), "{}", path.display());
                if trailing > 0 {
                    let e = read_puzzle(&path).expect_err("strict").to_string();
                    assert!(e.contains("label count does not match"), "{e}");
                }
                let text = puzzle_to_string(&v);
                let again = parse_puzzle(text.as_bytes()).expect("canonical form parses");
                assert_eq!(again, v);
                assert_eq!(puzzle_to_string(&again), text);
                seen += 1;
            }
        }
    }
    assert!(seen >= 20, "found only {seen} volumes");
}

proptest! {
    #[test]
    fn random_puzzles_round_trip(w in 1usize..6, h in 1usize..6, d in 1usize..6, k in 1usize..6,
                                 choices in proptest::collection::vec(any::<u32>(), 1..32),
                                 size in 0.01f64..10.0, minutes in proptest::option::of(0.001f64..100.0)) {
        if let Some(p) = random_puzzle(Dims::new(w, h, d), k, &choices) {
            let size = (size * 1e6).round() / 1e6;
            let minutes = minutes.map(|m| (m * 1e3).round() / 1e3).filter(|&m| m != 0.0);
            let p = interlock_model::Puzzle::new(p.dims(), [size; 3], p.labels().to_vec()).expect("valid")
                .with_generation_minutes(minutes);
            let text = puzzle_to_string(&p);
            let q = parse_puzzle(text.as_bytes()).expect("parses");
            prop_assert_eq!(&q, &p);
            prop_assert_eq!(puzzle_to_string(&q), text);
        }
    }

    #[test]
    fn arbitrary_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..200)) {
        let _ = parse_puzzle(&bytes);
    }
}

/// Found by the `puz` fuzz target: a voxel size below 5e-7 was written as `0.000000`, which no
/// reader takes back.
#[test]
fn a_tiny_voxel_size_writes_back_readable() {
    let text = b"2 1 1\n0.500000 0.5005 00.0000005\n1 2 ";
    let p = parse_puzzle(text).expect("parses");
    let again = parse_puzzle(puzzle_to_string(&p).as_bytes()).expect("its own output parses");
    assert_eq!(again.voxel_size(), p.voxel_size());
    assert_eq!(again.labels(), p.labels());
}

/// A voxel size beyond f32's range (1e39) made the motion file writer panic; sizes outside
/// 1e-9..=1e9 are refused when read, so every later `f32` and millimetre scale stays finite.
#[test]
fn voxel_sizes_out_of_range_are_refused() {
    for size in ["1e39", "1e10", "1e-10", "0", "-1"] {
        let text = format!("2 1 1\n{size} 1 1\n1 2\n");
        let e = parse_puzzle(text.as_bytes()).expect_err(&text);
        assert!(e.to_string().contains("out of range"), "{size}: {e}");
    }
    for size in ["1e9", "1e-9"] {
        parse_puzzle(format!("2 1 1\n{size} 1 1\n1 2\n").as_bytes()).expect(size);
    }
}

#[test]
fn a_puzzles_shape_is_its_filled_cells_as_one_piece() {
    for row in expected_rows().iter().take(8) {
        let p = read_puzzle(&row.path()).expect("reads");
        let shape = p.shape();
        assert_eq!((shape.num_pieces(), shape.dims(), shape.voxel_size()), (1, p.dims(), p.voxel_size()));
        assert!(shape.labels().iter().zip(p.labels()).all(|(&s, &l)| s == u8::from(l > 0)), "{}", row.puzzle);
        assert_eq!(shape.shape().labels(), shape.labels(), "a shape is its own shape");
    }
}
