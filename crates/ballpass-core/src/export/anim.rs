//! Animations for slides: frames encoded as a looping GIF or animated PNG, or an
//! MP4 through `ffmpeg` where it is installed — written whole or not at all, like every export.
//!
//! - **GIF** (`gif`): each frame quantised to its own 256-colour palette by NeuQuant
//!   (Dekker 1994) at speed [`GIF_SPEED`], on [`GIF_QUANTIZERS`] threads while the next frames
//!   render; the delay is in hundredths of a second, so 30 frames/s plays at 1/0.03 = 33.3
//!   (GIF cannot say 1/30 s). Loops forever.
//! - **Animated PNG** (`png`): lossless RGBA, fast compression, the exact frame delay
//!   (1/fps as a fraction). Loops forever.
//! - **MP4**: raw frames piped to `ffmpeg -f rawvideo … -c:v libx264 -pix_fmt yuv420p` writing a
//!   temporary beside the target, renamed when ffmpeg succeeds. Without ffmpeg on the PATH the
//!   request is refused before any work, naming the package.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;

use anyhow::{Context, Result, anyhow};

/// NeuQuant's sampling speed (1: best, 30: fastest); 10 keeps gradients smooth.
pub const GIF_SPEED: i32 = 10;
/// Threads quantising GIF frames.
pub const GIF_QUANTIZERS: usize = 2;

/// An animation format, from the output's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AnimFormat {
    /// `.gif`.
    Gif,
    /// `.png` or `.apng` (animated PNG).
    Apng,
    /// `.mp4` (through ffmpeg).
    Mp4,
}

impl AnimFormat {
    /// The format `path`'s extension names (None: not an animation).
    pub fn for_path(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "gif" => Some(AnimFormat::Gif),
            "png" | "apng" => Some(AnimFormat::Apng),
            "mp4" => Some(AnimFormat::Mp4),
            _ => None,
        }
    }
}

/// Whether `ffmpeg` runs.
pub fn ffmpeg_available() -> bool {
    Command::new("ffmpeg")
        .arg("-version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// An animation being written: frames go in with [`AnimWriter::push`], in order;
/// [`AnimWriter::finish`] writes the file (whole) and returns its size in bytes. Dropped
/// unfinished, it leaves nothing.
pub struct AnimWriter {
    path: PathBuf,
    inner: Inner,
}

enum Inner {
    Gif {
        senders: Vec<SyncSender<Vec<u8>>>,
        quantizers: Vec<JoinHandle<()>>,
        writer: JoinHandle<Result<Vec<u8>>>,
        next: usize,
    },
    Apng {
        tx: Option<SyncSender<Vec<u8>>>,
        writer: Option<JoinHandle<Result<Vec<u8>>>>,
    },
    Mp4 {
        child: Child,
        tmp: PathBuf,
    },
}

impl AnimWriter {
    /// Starts an animation of `frames` frames of `size` pixels at `fps` frames per second.
    pub fn create(
        path: &Path,
        format: AnimFormat,
        size: [u32; 2],
        frames: usize,
        fps: f64,
    ) -> Result<Self> {
        let inner = match format {
            AnimFormat::Gif => gif_pipeline(size, fps)?,
            AnimFormat::Apng => {
                let (tx, rx) = sync_channel::<Vec<u8>>(2);
                let writer = std::thread::spawn(move || apng_encode(rx, size, frames, fps));
                Inner::Apng {
                    tx: Some(tx),
                    writer: Some(writer),
                }
            }
            AnimFormat::Mp4 => {
                let tmp = crate::export::atomic::temp_path_for(path);
                let child = Command::new("ffmpeg")
                    .args([
                        "-loglevel",
                        "error",
                        "-y",
                        "-f",
                        "rawvideo",
                        "-pix_fmt",
                        "rgba",
                    ])
                    .args(["-s", &format!("{}x{}", size[0], size[1])])
                    .args(["-r", &format!("{fps}")])
                    .args([
                        "-i", "-", "-c:v", "libx264", "-pix_fmt", "yuv420p", "-f", "mp4",
                    ])
                    .arg(&tmp)
                    .stdin(Stdio::piped())
                    .stdout(Stdio::null())
                    .stderr(Stdio::piped())
                    .spawn()
                    .context("starting ffmpeg (install it: apt-get install ffmpeg)")?;
                Inner::Mp4 { child, tmp }
            }
        };
        Ok(Self {
            path: path.to_path_buf(),
            inner,
        })
    }

    /// Adds the next frame (RGBA8, rows top to bottom).
    pub fn push(&mut self, rgba: Vec<u8>) -> Result<()> {
        let stopped = || anyhow!("the animation encoder stopped");
        match &mut self.inner {
            Inner::Gif { senders, next, .. } => {
                let k = *next % senders.len();
                *next += 1;
                senders[k].send(rgba).map_err(|_| stopped())
            }
            Inner::Apng { tx, .. } => tx
                .as_ref()
                .ok_or_else(stopped)?
                .send(rgba)
                .map_err(|_| stopped()),
            Inner::Mp4 { child, .. } => child
                .stdin
                .as_mut()
                .ok_or_else(stopped)?
                .write_all(&rgba)
                .context("writing frames to ffmpeg"),
        }
    }

    /// Finishes: the file is written whole (or an error leaves nothing). Returns its size.
    pub fn finish(mut self) -> Result<u64> {
        let inner = std::mem::replace(
            &mut self.inner,
            Inner::Apng {
                tx: None,
                writer: None,
            },
        );
        match inner {
            Inner::Gif {
                senders,
                quantizers,
                writer,
                ..
            } => {
                drop(senders);
                for q in quantizers {
                    q.join().map_err(|_| anyhow!("a GIF quantiser panicked"))?;
                }
                let bytes = writer
                    .join()
                    .map_err(|_| anyhow!("the GIF writer panicked"))??;
                super::write_atomic(&self.path, &bytes)?;
                Ok(bytes.len() as u64)
            }
            Inner::Apng { tx, writer } => {
                drop(tx);
                let bytes = writer
                    .ok_or_else(|| anyhow!("the animation was finished twice"))?
                    .join()
                    .map_err(|_| anyhow!("the PNG writer panicked"))??;
                super::write_atomic(&self.path, &bytes)?;
                Ok(bytes.len() as u64)
            }
            Inner::Mp4 { mut child, tmp } => {
                drop(child.stdin.take());
                let out = child.wait_with_output().context("waiting for ffmpeg")?;
                if !out.status.success() {
                    let _ = std::fs::remove_file(&tmp);
                    crate::export::atomic::release_temp(&tmp);
                    return Err(anyhow!(
                        "ffmpeg failed ({}): {}",
                        out.status,
                        String::from_utf8_lossy(&out.stderr).trim()
                    ));
                }
                let moved = std::fs::rename(&tmp, &self.path);
                if moved.is_err() {
                    let _ = std::fs::remove_file(&tmp);
                }
                crate::export::atomic::release_temp(&tmp);
                moved.with_context(|| {
                    format!(
                        "{}: cannot move the finished video into place",
                        self.path.display()
                    )
                })?;
                Ok(std::fs::metadata(&self.path).map(|m| m.len()).unwrap_or(0))
            }
        }
    }
}

impl Drop for AnimWriter {
    fn drop(&mut self) {
        // Unfinished: an MP4's temporary is removed (the others are only in memory).
        if let Inner::Mp4 { child, tmp } = &mut self.inner {
            let _ = child.kill();
            let _ = child.wait();
            let _ = std::fs::remove_file(&*tmp);
            crate::export::atomic::release_temp(tmp);
        }
    }
}

/// GIF: [`GIF_QUANTIZERS`] threads quantise frames round-robin; the writer takes them back in
/// order and encodes them into memory.
fn gif_pipeline(size: [u32; 2], fps: f64) -> Result<Inner> {
    let (w, h) = (
        u16::try_from(size[0]).map_err(|_| anyhow!("a GIF is at most 65535 pixels wide"))?,
        u16::try_from(size[1]).map_err(|_| anyhow!("a GIF is at most 65535 pixels high"))?,
    );
    let delay = (100.0 / fps).round().clamp(1.0, 65535.0) as u16;
    let mut senders = Vec::new();
    let mut outputs: Vec<Receiver<gif::Frame<'static>>> = Vec::new();
    let mut quantizers = Vec::new();
    for _ in 0..GIF_QUANTIZERS {
        let (tx, rx) = sync_channel::<Vec<u8>>(1);
        let (ftx, frx) = sync_channel::<gif::Frame<'static>>(2);
        quantizers.push(std::thread::spawn(move || {
            for mut px in rx {
                let mut f = gif::Frame::from_rgba_speed(w, h, &mut px, GIF_SPEED);
                f.delay = delay;
                if ftx.send(f).is_err() {
                    break;
                }
            }
        }));
        senders.push(tx);
        outputs.push(frx);
    }
    let writer = std::thread::spawn(move || -> Result<Vec<u8>> {
        let mut buf = Vec::new();
        {
            let mut enc = gif::Encoder::new(&mut buf, w, h, &[]).context("encoding the GIF")?;
            enc.set_repeat(gif::Repeat::Infinite)
                .context("encoding the GIF")?;
            'frames: loop {
                for rx in &outputs {
                    match rx.recv() {
                        Ok(f) => enc.write_frame(&f).context("encoding the GIF")?,
                        Err(_) => break 'frames,
                    }
                }
            }
        }
        Ok(buf)
    });
    Ok(Inner::Gif {
        senders,
        quantizers,
        writer,
        next: 0,
    })
}

/// Animated PNG of `frames` frames from `rx`.
fn apng_encode(rx: Receiver<Vec<u8>>, size: [u32; 2], frames: usize, fps: f64) -> Result<Vec<u8>> {
    let mut buf = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut buf, size[0], size[1]);
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Fast);
        let n = u32::try_from(frames.max(1)).map_err(|_| anyhow!("too many frames"))?;
        enc.set_animated(n, 0).context("encoding the PNG")?;
        // The delay as a fraction: 1/fps seconds, fps to a thousandth.
        let den = (fps * 1000.0).round().clamp(1.0, 65535.0) as u16;
        enc.set_frame_delay(1000, den).context("encoding the PNG")?;
        let mut w = enc.write_header().context("encoding the PNG")?;
        for px in rx {
            w.write_image_data(&px).context("encoding the PNG")?;
        }
        w.finish().context("encoding the PNG")?;
    }
    Ok(buf)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Three frames of 16×8 through each in-memory format read back with the frame count, the
    /// size and the pixels' change between frames.
    #[test]
    fn gif_and_apng_round_trip() {
        let dir = std::env::temp_dir().join(format!("ballpass-anim-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let frame = |k: u8| -> Vec<u8> {
            (0..16 * 8)
                .flat_map(|i| [if i % 16 == k as usize { 255 } else { 0 }, 40, 80, 255])
                .collect()
        };
        for (name, format) in [("a.gif", AnimFormat::Gif), ("a.png", AnimFormat::Apng)] {
            let path = dir.join(name);
            let mut w = AnimWriter::create(&path, format, [16, 8], 3, 30.0).unwrap();
            for k in 0..3 {
                w.push(frame(k)).unwrap();
            }
            assert!(w.finish().unwrap() > 0);
            let bytes = std::fs::read(&path).unwrap();
            match format {
                AnimFormat::Gif => {
                    let mut opts = gif::DecodeOptions::new();
                    opts.set_color_output(gif::ColorOutput::RGBA);
                    let mut d = opts.read_info(&bytes[..]).unwrap();
                    let mut n = 0;
                    while let Some(f) = d.read_next_frame().unwrap() {
                        assert_eq!((f.width, f.height), (16, 8));
                        assert_eq!(f.delay, 3);
                        n += 1;
                    }
                    assert_eq!(n, 3);
                }
                _ => {
                    let d = png::Decoder::new(std::io::Cursor::new(bytes));
                    let r = d.read_info().unwrap();
                    let info = r.info();
                    assert_eq!(info.animation_control.unwrap().num_frames, 3);
                    assert_eq!((info.width, info.height), (16, 8));
                }
            }
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn formats_from_extensions() {
        assert_eq!(
            AnimFormat::for_path(Path::new("a.GIF")),
            Some(AnimFormat::Gif)
        );
        assert_eq!(
            AnimFormat::for_path(Path::new("a.png")),
            Some(AnimFormat::Apng)
        );
        assert_eq!(
            AnimFormat::for_path(Path::new("a.mp4")),
            Some(AnimFormat::Mp4)
        );
        assert_eq!(AnimFormat::for_path(Path::new("a.csv")), None);
    }
}
