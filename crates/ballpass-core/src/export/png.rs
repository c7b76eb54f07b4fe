//! PNG frames.

use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result};

use super::AtomicFile;

/// Encodes RGBA8 pixels (rows top to bottom) as PNG into `w`. Fast compression: the frames are
/// for CI artifacts and videos, where encoding time matters more than size.
pub fn encode(w: &mut dyn Write, size: [u32; 2], rgba: &[u8]) -> image::ImageResult<()> {
    use image::ImageEncoder;
    let enc = image::codecs::png::PngEncoder::new_with_quality(
        w,
        image::codecs::png::CompressionType::Fast,
        image::codecs::png::FilterType::Sub,
    );
    enc.write_image(rgba, size[0], size[1], image::ExtendedColorType::Rgba8)
}

/// Encodes RGBA8 pixels as PNG into `path`, written completely or not at all.
pub fn write_png(path: &Path, size: [u32; 2], rgba: &[u8]) -> Result<()> {
    let mut f = AtomicFile::create(path)?;
    encode(f.writer(), size, rgba).with_context(|| format!("encoding {}", path.display()))?;
    f.writer()
        .flush()
        .with_context(|| format!("writing {}", path.display()))?;
    f.commit()?;
    Ok(())
}
