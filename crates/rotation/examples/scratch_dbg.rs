//! scratch: timing per published puzzle
use interlock_rotation::*;
fn main() {
    for row in interlock_testkit::expected_rows() {
        let p = interlock_model::read_puzzle(&row.path()).unwrap();
        let t = std::time::Instant::now();
        let r = level_with_rotations(&p, &RotationOptions { turns: false, ..Default::default() }).unwrap();
        let t1 = t.elapsed().as_secs_f64();
        let t = std::time::Instant::now();
        let q = level_with_rotations(&p, &RotationOptions::default()).unwrap();
        println!("{:50} K{} L{} slides {:?} {:.3}s ({} cfg) turns {:?} {:.3}s ({} cfg, tested {}, free {}, undecided {})", row.name(), p.num_pieces(), row.level, r.level, t1, r.configurations, q.level, t.elapsed().as_secs_f64(), q.configurations, q.turns_tested, q.turns_free, q.turns_undecided);
    }
}
