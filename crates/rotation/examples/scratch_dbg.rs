//! scratch
use interlock_rotation::*;
fn main() {
    // A single cube rolling about its edge on an empty plane: the still part is far.
    let moving = printed_parts(&[[0, 0, 0]], 0.02, 0.0);
    let still = printed_parts(&[[5, 5, 5]], 0.02, 0.0);
    let f = Frame { axis: 2, point: [1.0, 1.0, 0.0], sense: -1.0 };
    let m: Vec<&Part> = moving.iter().collect();
    let s: Vec<&Part> = still.iter().collect();
    println!("far: {:?}", sweep(&f, &m, &s));
    // A neighbour at (1,0,0): the cube rolls up-left away from it (clockwise about (1,1)).
    let still = printed_parts(&[[1, 0, 0]], 0.02, 0.0);
    let s: Vec<&Part> = still.iter().collect();
    println!("right neighbour, roll away: {:?}", sweep(&f, &m, &s));
    let f2 = Frame { axis: 2, point: [1.0, 1.0, 0.0], sense: 1.0 };
    println!("right neighbour, roll into it: {:?}", sweep(&f2, &m, &s));
    let still = printed_parts(&[[-1, 0, 0]], 0.02, 0.0);
    let s: Vec<&Part> = still.iter().collect();
    println!("left neighbour, roll towards: {:?}", sweep(&f, &m, &s));
}
