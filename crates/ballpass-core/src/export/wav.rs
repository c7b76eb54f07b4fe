//! WAV files (`hound`), written whole or not at all: the samples are encoded in memory and the
//! file is written through [`super::write_atomic`].

use std::path::Path;

use anyhow::{Context, Result};

/// Writes `samples` at `rate_hz` as a mono 32-bit float WAV (values as given: a physical
/// signal, not normalised).
pub fn write_f32(path: &Path, rate_hz: f64, samples: &[f64]) -> Result<()> {
    let bytes = encode_f32(rate_hz, samples)
        .with_context(|| format!("encoding {} as WAV", path.display()))?;
    Ok(super::write_atomic(path, &bytes)?)
}

/// The WAV file's bytes: mono, 32-bit float, `rate_hz` rounded to a whole number of hertz.
pub fn encode_f32(rate_hz: f64, samples: &[f64]) -> hound::Result<Vec<u8>> {
    encode(rate_hz, 32, hound::SampleFormat::Float, samples, |v| {
        v as f32
    })
}

/// The WAV file's bytes of a sound: mono, 16-bit PCM at `rate_hz` (rounded), each sample in
/// [−1, 1] scaled by 32767 and rounded (values beyond full scale clipped).
pub fn encode_i16(rate_hz: f64, samples: &[f64]) -> hound::Result<Vec<u8>> {
    encode(rate_hz, 16, hound::SampleFormat::Int, samples, |v| {
        (v * 32767.0).round().clamp(-32768.0, 32767.0) as i16
    })
}

/// A mono WAV of `samples`, each written as `to_sample` makes it.
fn encode<S: hound::Sample>(
    rate_hz: f64,
    bits_per_sample: u16,
    sample_format: hound::SampleFormat,
    samples: &[f64],
    to_sample: impl Fn(f64) -> S,
) -> hound::Result<Vec<u8>> {
    let spec = hound::WavSpec {
        channels: 1,
        sample_rate: rate_hz.round().clamp(1.0, u32::MAX as f64) as u32,
        bits_per_sample,
        sample_format,
    };
    let bytes = usize::from(bits_per_sample / 8);
    let mut cur = std::io::Cursor::new(Vec::with_capacity(44 + bytes * samples.len()));
    {
        let mut w = hound::WavWriter::new(&mut cur, spec)?;
        for &v in samples {
            w.write_sample(to_sample(v))?;
        }
        w.finalize()?;
    }
    Ok(cur.into_inner())
}

#[cfg(test)]
mod tests {
    /// What is written reads back through ballpass's own reader: rate and samples (f32).
    #[test]
    fn round_trips_through_the_reader() {
        let x: Vec<f64> = (0..1000).map(|i| (i as f64 * 0.01).sin() * 3.0).collect();
        let bytes = super::encode_f32(12_000.0, &x).unwrap();
        let r = crate::measured::parse(&bytes, None).unwrap();
        assert_eq!(r.fs_hz, Some(12_000.0));
        assert_eq!(r.samples.len(), 1000);
        for (a, b) in r.samples.iter().zip(&x) {
            assert!((a - b).abs() <= 1e-6 * b.abs().max(1.0));
        }
    }
}
