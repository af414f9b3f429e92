//! The authors' animation file `animation.motion.xml` (docs/notes/formats.md §3), made
//! from a [`Plan`].
//!
//! A move action carries the move vector in world units (cells × voxel size) and
//! `frameNum = ⌊|v|·100⌋`; a removal flies the pieces `1.4 × the grid size along the axis`
//! away with `frameNum = ⌊|v|·30⌋`. Numbers are written as pugixml writes floats (`%.9g` of an
//! `f32`), so files match the shipped ones where the plans agree.

use std::fmt::Write;

use interlock_model::Puzzle;
use interlock_solver::Plan;

/// The motion XML for `plan` of `puzzle`.
pub fn motion_xml(puzzle: &Puzzle, plan: &Plan) -> String {
    let k = puzzle.num_pieces();
    let mut s = format!("<?xml version=\"1.0\"?>\n<Root start_id=\"1\" Objects_num=\"{k}\">\n\t<piece_name>\n");
    for p in 1..=k {
        let _ = writeln!(s, "\t\t<piece id=\"{p}\" />");
    }
    s.push_str("\t</piece_name>\n\t<action_all>\n");
    let size = puzzle.voxel_size();
    let dims = puzzle.dims().as_array();
    for step in &plan.steps {
        let axis = step.direction.axis().index();
        let sign = step.direction.sign() as f32;
        let (length, per_unit) = match step.distance {
            Some(d) => (d as f32 * size[axis] as f32, 100.0),
            None => (1.4f32 * dims[axis] as f32 * size[axis] as f32, 30.0),
        };
        let mut v = [0f32; 3];
        v[axis] = sign * length;
        let frames = (length * per_unit) as i64;
        let _ = writeln!(
            s,
            "\t\t<action is_move=\"{}\" frameNum=\"{frames}\" x=\"{}\" y=\"{}\" z=\"{}\">",
            !step.removed,
            format_g9(v[0]),
            format_g9(v[1]),
            format_g9(v[2])
        );
        for &p in &step.pieces {
            let _ = writeln!(s, "\t\t\t<piece id=\"{}\" />", p + 1);
        }
        s.push_str("\t\t</action>\n");
    }
    s.push_str("\t</action_all>\n</Root>\n");
    s
}

/// `printf("%.9g", v)`: 9 significant digits, trailing zeros dropped, exponent form outside
/// 1e-5..1e9.
///
/// Written by hand because Rust's formatter has no `%g`.
pub fn format_g9(v: f32) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    if !v.is_finite() {
        // Puzzles keep their voxel size in range, so this is only reached by a direct caller.
        return v.to_string();
    }
    let v = v as f64;
    let sci = format!("{v:.8e}");
    let (mantissa, exp) = sci.split_once('e').expect("{:e} has an exponent");
    let exp: i32 = exp.parse().expect("{:e} exponent is an integer");
    let trim = |t: &str| -> String {
        if t.contains('.') { t.trim_end_matches('0').trim_end_matches('.').to_string() } else { t.to_string() }
    };
    if !(-5..9).contains(&exp) {
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{}e{sign}{:02}", trim(mantissa), exp.abs())
    } else {
        trim(&format!("{v:.*}", (8 - exp) as usize))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_print_like_pugixml() {
        assert_eq!(format_g9(0.4), "0.400000006");
        assert_eq!(format_g9(1.4 * 5.0 * 0.4), "2.79999995");
        assert_eq!(format_g9(-0.25), "-0.25");
        assert_eq!(format_g9(2.0), "2");
        assert_eq!(format_g9(1e-7), "1.00000001e-07");
        assert_eq!(format_g9(0.0), "0");
    }
}
