//! Animated PNG (APNG) output for `texstage render --apng`: RGB frames of
//! one size, encoded in memory by the `png` crate (its `set_animated`,
//! the APNG extension's acTL/fcTL/fdAT chunks) and written atomically as
//! [`crate::output::write_png`] writes a still. Viewers without APNG show
//! the first frame.

use std::path::Path;

use crate::output::{write_atomic, OutputError, Replace};
use crate::textures::{png_pixels, PngChannels};

/// Writes `frames` (each `width × height` RGBA8, shown as RGB) to `path`
/// as an APNG looping forever, each frame shown `delay_ms` milliseconds.
pub fn write_apng(
    path: &Path,
    width: u32,
    height: u32,
    frames: &[&[u8]],
    delay_ms: u16,
    replace: Replace,
) -> Result<(), OutputError> {
    let fail = |message: String| OutputError::Encode {
        path: path.to_path_buf(),
        message,
    };
    let want = u64::from(width) * u64::from(height) * 4;
    if frames.is_empty() || width == 0 || height == 0 {
        return Err(fail(
            "an animation needs at least one frame of at least 1x1".into(),
        ));
    }
    if let Some(f) = frames.iter().find(|f| f.len() as u64 != want) {
        return Err(fail(format!(
            "{width}x{height} needs {want} RGBA bytes a frame, {} given",
            f.len()
        )));
    }
    let mut encoded = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut encoded, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder
            .set_animated(frames.len() as u32, 0)
            .and_then(|()| encoder.set_frame_delay(delay_ms, 1000))
            .map_err(|e| fail(e.to_string()))?;
        let mut writer = encoder.write_header().map_err(|e| fail(e.to_string()))?;
        for f in frames {
            writer
                .write_image_data(&png_pixels(f, PngChannels::Rgb))
                .map_err(|e| fail(e.to_string()))?;
        }
        writer.finish().map_err(|e| fail(e.to_string()))?;
    }
    write_atomic(path, &encoded, replace)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_come_back_in_order_from_the_png_decoder() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.png");
        let red = [255u8, 0, 0, 255].repeat(6);
        let blue = [0u8, 0, 255, 255].repeat(6);
        write_apng(&path, 3, 2, &[&red, &blue], 100, Replace::Never).unwrap();
        let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap()));
        let mut reader = decoder.read_info().unwrap();
        let control = reader.info().animation_control.unwrap();
        assert_eq!((control.num_frames, control.num_plays), (2, 0));
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let first = reader.next_frame(&mut buf).unwrap();
        assert_eq!(&buf[..first.buffer_size().min(6)], &[255, 0, 0, 255, 0, 0]);
        reader.next_frame(&mut buf).unwrap();
        assert_eq!(&buf[..6], &[0, 0, 255, 0, 0, 255]);
        let fc = reader.info().frame_control.unwrap();
        assert_eq!((fc.delay_num, fc.delay_den), (100, 1000));
        // Wrong sizes are errors, never the encoder's panic.
        assert!(write_apng(&path, 3, 2, &[&red[..4]], 100, Replace::Allowed).is_err());
        assert!(write_apng(&path, 3, 2, &[], 100, Replace::Allowed).is_err());
    }
}
