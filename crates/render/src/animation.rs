//! The whole disassembly as one animated GIF, for sharing: the assembled puzzle, then every
//! step of the plan, looping.

use gif::{Encoder, Frame as GifFrame, Repeat};
use interlock_model::Puzzle;

use crate::scene::{Frame, render};

/// A GIF of `frames` (`width × height`, at most 65535 each), `delay_ms` per frame and twice as
/// long on the first and last; `None` if a frame cannot be painted or encoded.
pub fn disassembly_gif(puzzle: &Puzzle, frames: &[Frame], width: u16, height: u16, delay_ms: u16) -> Option<Vec<u8>> {
    let mut out = Vec::new();
    {
        let mut encoder = Encoder::new(&mut out, width, height, &[]).ok()?;
        encoder.set_repeat(Repeat::Infinite).ok()?;
        for (i, f) in frames.iter().enumerate() {
            let pix = render(puzzle, f, width as u32, height as u32)?;
            let mut rgba = pix.data().to_vec();
            // Quantisation (NeuQuant) is deterministic, so the bytes are too.
            let mut frame = GifFrame::from_rgba_speed(width, height, &mut rgba, 10);
            let long = i == 0 || i + 1 == frames.len();
            frame.delay = (if long { 2 * delay_ms } else { delay_ms }) / 10;
            encoder.write_frame(&frame).ok()?;
        }
    }
    Some(out)
}
