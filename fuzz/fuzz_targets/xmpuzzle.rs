//! The BurrTools reader: never a panic; what reads writes back and reads the same; every
//! problem converts or gives an error.
#![no_main]

use interlock_xmpuzzle::{read_xmpuzzle, write_xmpuzzle};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(xm) = read_xmpuzzle(data) else { return };
    let back = read_xmpuzzle(&write_xmpuzzle(&xm)).expect("a written file reads");
    assert_eq!(back, xm);
    for i in 0..xm.problems.len().min(4) {
        let _ = xm.to_puzzle(i, None);
    }
});
