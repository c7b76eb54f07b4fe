//! Measured vibration records: the CWRU bearing data's MATLAB files and
//! plain CSV, read into one [`Record`] — a channel's samples, its sampling rate and the shaft
//! speed when the file has them.
//!
//! Channels: a MAT-file of the CWRU data holds `X105_DE_time` (drive end), `X105_FE_time` (fan
//! end), `X105_BA_time` (base) and `X105RPM`; `DE`, `FE` or `BA` picks the variable ending in
//! `_DE_time` … of the record whose `…RPM` variable the file has (some copies of the data set
//! hold a neighbouring record's variables too: variables are chosen by record number and
//! suffix, never by position), any other name picks that variable. The CWRU files do not store
//! their sampling rate (12 kHz for these records): give it.
//!
//! WAV (`hound`): integer PCM scaled to ±1 at full scale, or 32-bit float; the rate from the
//! file; channel `0`, `1`, … of an interleaved file (default 0).
//!
//! CSV: one number a line (the samples; the rate must be given), or two (time in s and value:
//! the rate is the inverse of the mean step, which must be uniform to 0.1 %); a first line that
//! is not numbers is a header; blank lines and `#` comments are skipped.

pub mod mat;

use std::path::{Path, PathBuf};

/// What went wrong reading a record; the message names the file.
#[derive(Debug, thiserror::Error)]
pub enum MeasuredError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file's contents are not what its format says (no file name: see [`read`]).
    #[error("{0}")]
    Format(String),
    /// The file, and what is wrong with it.
    #[error("{path}: {what}")]
    Bad {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        what: String,
    },
}

/// A measured record: one channel's samples.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Where it came from.
    pub path: PathBuf,
    /// The channel (the MAT variable's name, or "csv").
    pub channel: String,
    /// The samples, in the file's unit (the CWRU accelerometers: g).
    pub samples: Vec<f64>,
    /// Sampling rate, Hz, when the file has it (CSV with a time column) or it was given.
    pub fs_hz: Option<f64>,
    /// Shaft speed, rpm, when the file has it (the CWRU `…RPM` variable) or it was given.
    pub rpm: Option<f64>,
}

/// Largest file read, bytes (a CWRU record is 3–4 MB; a day of 12 kHz samples as text is
/// about 10 GB, which is not what this is for).
pub const MAX_FILE_BYTES: u64 = 512 * 1024 * 1024;

/// Reads `path` (`.mat`, or `.csv`/`.txt`), the channel `channel` (default `DE` for a MAT-file),
/// with `fs_hz` and `rpm` overriding what the file says.
pub fn read(
    path: &Path,
    channel: Option<&str>,
    fs_hz: Option<f64>,
    rpm: Option<f64>,
) -> Result<Record, MeasuredError> {
    let io = |source| MeasuredError::Io {
        path: path.to_path_buf(),
        source,
    };
    let bad = |what: String| MeasuredError::Bad {
        path: path.to_path_buf(),
        what,
    };
    let len = std::fs::metadata(path).map_err(io)?.len();
    if len > MAX_FILE_BYTES {
        return Err(bad(format!(
            "{len} bytes: larger than the {MAX_FILE_BYTES} bytes a record may have"
        )));
    }
    let bytes = std::fs::read(path).map_err(io)?;
    let mut r = parse(&bytes, channel).map_err(|e| match e {
        MeasuredError::Format(w) => bad(w),
        other => other,
    })?;
    r.path = path.to_path_buf();
    if let Some(f) = fs_hz {
        r.fs_hz = Some(f);
    }
    if let Some(s) = rpm {
        r.rpm = Some(s);
    }
    if let Some(f) = r.fs_hz
        && !(f > 0.0 && f.is_finite())
    {
        return Err(bad(format!("sampling rate {f} Hz: must be positive")));
    }
    Ok(r)
}

/// Reads a record from `bytes` (a MAT-file or a WAV file if it starts like one, else CSV text).
pub fn parse(bytes: &[u8], channel: Option<&str>) -> Result<Record, MeasuredError> {
    if bytes.starts_with(b"MATLAB") {
        from_mat(&mat::parse(bytes)?, channel)
    } else if bytes.starts_with(b"RIFF") {
        from_wav(bytes, channel)
    } else {
        let text = std::str::from_utf8(bytes).map_err(|e| {
            MeasuredError::Format(format!(
                "neither a MAT-file nor text (not UTF-8 at byte {})",
                e.valid_up_to()
            ))
        })?;
        if let Some(c) = channel
            && c != "csv"
        {
            return Err(MeasuredError::Format(format!(
                "channel {c}: a CSV file has one channel"
            )));
        }
        from_csv(text)
    }
}

/// Shortest vector the default channel choice takes for a signal.
const MIN_SIGNAL_SAMPLES: usize = 100;

/// "3000×2".
fn dims_text(dims: &[usize]) -> String {
    dims.iter()
        .map(usize::to_string)
        .collect::<Vec<_>>()
        .join("×")
}

/// Whether `v` is a vector (at most one dimension above 1).
fn is_vector(v: &mat::Variable) -> bool {
    v.dims.iter().filter(|&&d| d > 1).count() <= 1
}

/// Column `k` (1-based) of a 2-D variable, `(:, k)`, or row `k`, `(k, :)`, as a variable of its
/// own named as asked.
fn slice_of(vars: &[mat::Variable], spec: &str) -> Option<Result<mat::Variable, MeasuredError>> {
    let (name, rest) = spec.split_once('(')?;
    let inner = rest.strip_suffix(')')?;
    let v = vars.iter().find(|v| v.name == name)?;
    let (a, b) = inner.split_once(',')?;
    let (a, b) = (a.trim(), b.trim());
    let bad = |w: String| Some(Err(MeasuredError::Format(w)));
    let [rows, cols] = v.dims[..] else {
        return bad(format!(
            "{name} is {}: (:, k) and (k, :) pick from a 2-D matrix",
            dims_text(&v.dims)
        ));
    };
    let (column, k) = match (a, b) {
        (":", k) => (true, k),
        (k, ":") => (false, k),
        _ => {
            return bad(format!(
                "channel {spec}: name a column, {name}(:,k), or a row, {name}(k,:)"
            ));
        }
    };
    let n = if column { cols } else { rows };
    let Some(k) = k.parse::<usize>().ok().filter(|k| (1..=n).contains(k)) else {
        return bad(format!(
            "channel {spec}: {name} is {}; k must be in [1, {n}]",
            dims_text(&v.dims)
        ));
    };
    // Column-major: element (i, j) is values[j * rows + i].
    let values: Vec<f64> = if column {
        v.values[(k - 1) * rows..k * rows].to_vec()
    } else {
        (0..cols).map(|j| v.values[j * rows + k - 1]).collect()
    };
    Some(Ok(mat::Variable {
        name: spec.to_string(),
        dims: vec![values.len(), 1],
        values,
    }))
}

/// The record's channel from a MAT-file's variables: `channel` (DE, FE or BA of a CWRU file,
/// a variable's name or path such as `rec.acc`, or a column `data(:,2)` of a matrix), or by
/// default the CWRU drive end, else the one numeric vector of at least 100 samples.
fn from_mat(vars: &[mat::Variable], channel: Option<&str>) -> Result<Record, MeasuredError> {
    let candidates = || {
        vars.iter()
            .map(|v| format!("{} ({})", v.name, dims_text(&v.dims)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    // The record number: from the RPM variable ("X105RPM" → "X105").
    let rpm_var = vars.iter().find(|v| v.name.ends_with("RPM"));
    let record = rpm_var.map(|v| v.name.trim_end_matches("RPM").to_string());
    let cwru = |channel: &str| {
        let suffix = format!("_{channel}_time");
        let by_record = record
            .as_ref()
            .and_then(|r| vars.iter().find(|v| v.name == format!("{r}{suffix}")));
        by_record.or_else(|| {
            let mut all = vars.iter().filter(|v| v.name.ends_with(&suffix));
            match (all.next(), all.next()) {
                (Some(v), None) => Some(v),
                _ => None,
            }
        })
    };
    let sliced;
    let var = match channel {
        Some(c @ ("DE" | "FE" | "BA")) => cwru(c).ok_or_else(|| {
            MeasuredError::Format(format!(
                "no channel {c}{} (variables: {})",
                record
                    .as_ref()
                    .map(|r| format!(" of record {r}"))
                    .unwrap_or_default(),
                candidates()
            ))
        })?,
        Some(name) => match vars.iter().find(|v| v.name == name) {
            Some(v) => v,
            None => match slice_of(vars, name) {
                Some(r) => {
                    sliced = r?;
                    &sliced
                }
                None => {
                    return Err(MeasuredError::Format(format!(
                        "no variable {name} (variables: {})",
                        candidates()
                    )));
                }
            },
        },
        None => match cwru("DE") {
            Some(v) => v,
            None => {
                let long: Vec<&mat::Variable> = vars
                    .iter()
                    .filter(|v| is_vector(v) && v.values.len() >= MIN_SIGNAL_SAMPLES)
                    .collect();
                match long[..] {
                    [v] => v,
                    _ => {
                        return Err(MeasuredError::Format(format!(
                            "{} numeric vectors of at least {MIN_SIGNAL_SAMPLES} samples and no \
                             CWRU drive-end channel: name the channel (--channel NAME, a path \
                             such as rec.acc, or a column such as data(:,1)); variables: {}",
                            long.len(),
                            candidates()
                        )));
                    }
                }
            }
        },
    };
    if !is_vector(var) {
        let [rows, cols] = var.dims[..] else {
            return Err(MeasuredError::Format(format!(
                "variable {} is {}: a channel is a vector",
                var.name,
                dims_text(&var.dims)
            )));
        };
        return Err(MeasuredError::Format(format!(
            "variable {} is a {rows}×{cols} matrix, not one channel: name a column, {0}(:,1) … \
             {0}(:,{cols}), or a row, {0}(1,:) … {0}({rows},:)",
            var.name
        )));
    }
    if var.values.is_empty() {
        return Err(MeasuredError::Format(format!(
            "variable {} is empty",
            var.name
        )));
    }
    if let Some(k) = var.values.iter().position(|v| !v.is_finite()) {
        return Err(MeasuredError::Format(format!(
            "variable {}: sample {k} is not a finite number",
            var.name
        )));
    }
    let rpm = rpm_var
        .and_then(|v| v.values.first().copied())
        .filter(|r| r.is_finite() && *r > 0.0);
    Ok(Record {
        path: PathBuf::new(),
        channel: var.name.clone(),
        samples: var.values.clone(),
        fs_hz: None,
        rpm,
    })
}

/// Largest number of samples read from a WAV file (its header may claim any length).
const MAX_WAV_SAMPLES: usize = 64 * 1024 * 1024;

/// A WAV record: one channel of an interleaved file.
fn from_wav(bytes: &[u8], channel: Option<&str>) -> Result<Record, MeasuredError> {
    let bad = |w: String| MeasuredError::Format(w);
    let reader = hound::WavReader::new(std::io::Cursor::new(bytes))
        .map_err(|e| bad(format!("not a readable WAV file: {e}")))?;
    let spec = reader.spec();
    let channels = usize::from(spec.channels.max(1));
    let ch = match channel {
        None => 0,
        Some(c) => c
            .parse::<usize>()
            .ok()
            .filter(|k| *k < channels)
            .ok_or_else(|| {
                bad(format!(
                    "channel {c}: a WAV file's channels are numbered 0 to {}",
                    channels - 1
                ))
            })?,
    };
    if spec.sample_rate == 0 {
        return Err(bad("a sampling rate of 0 Hz in the WAV header".into()));
    }
    let mut samples = Vec::new();
    let push = |k: usize, v: f64, samples: &mut Vec<f64>| {
        if k % channels == ch {
            samples.push(v);
        }
    };
    match spec.sample_format {
        hound::SampleFormat::Float => {
            for (k, v) in reader.into_samples::<f32>().enumerate() {
                if k >= MAX_WAV_SAMPLES {
                    return Err(bad(format!("more than {MAX_WAV_SAMPLES} samples")));
                }
                let v = v.map_err(|e| bad(format!("sample {k}: {e}")))?;
                push(k, f64::from(v), &mut samples);
            }
        }
        hound::SampleFormat::Int => {
            if !(1..=32).contains(&spec.bits_per_sample) {
                return Err(bad(format!(
                    "{} bits a sample: 1 to 32 are read",
                    spec.bits_per_sample
                )));
            }
            let full = f64::from(2u32.pow(u32::from(spec.bits_per_sample) - 1));
            for (k, v) in reader.into_samples::<i32>().enumerate() {
                if k >= MAX_WAV_SAMPLES {
                    return Err(bad(format!("more than {MAX_WAV_SAMPLES} samples")));
                }
                let v = v.map_err(|e| bad(format!("sample {k}: {e}")))?;
                push(k, f64::from(v) / full, &mut samples);
            }
        }
    }
    if samples.len() < 2 {
        return Err(bad(format!(
            "{} samples in channel {ch}: a record needs at least 2",
            samples.len()
        )));
    }
    if let Some(k) = samples.iter().position(|v| !v.is_finite()) {
        return Err(bad(format!("sample {k} is not a finite number")));
    }
    Ok(Record {
        path: PathBuf::new(),
        channel: format!("wav channel {ch}"),
        samples,
        fs_hz: Some(f64::from(spec.sample_rate)),
        rpm: None,
    })
}

/// A CSV record: one column (samples) or two (time, value).
fn from_csv(text: &str) -> Result<Record, MeasuredError> {
    let bad = |w: String| MeasuredError::Format(w);
    let mut rows: Vec<(f64, Option<f64>)> = Vec::new();
    let mut columns = None;
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line
            .split([',', ';', '\t'])
            .map(str::trim)
            .filter(|f| !f.is_empty())
            .collect();
        let nums: Result<Vec<f64>, _> = fields.iter().map(|f| f.parse::<f64>()).collect();
        let Ok(nums) = nums else {
            if rows.is_empty() && columns.is_none() {
                columns = Some(fields.len()); // a header
                continue;
            }
            return Err(bad(format!(
                "line {}: \"{}\" is not {}",
                i + 1,
                line.chars().take(60).collect::<String>(),
                if columns == Some(2) {
                    "a time and a value"
                } else {
                    "a number"
                }
            )));
        };
        if nums.is_empty() || nums.len() > 2 {
            return Err(bad(format!(
                "line {}: {} numbers; one (a sample) or two (time in s, value) a line",
                i + 1,
                nums.len()
            )));
        }
        if let Some(k) = nums.iter().position(|v| !v.is_finite()) {
            return Err(bad(format!(
                "line {}: field {} is not finite",
                i + 1,
                k + 1
            )));
        }
        let row = if nums.len() == 2 {
            (nums[1], Some(nums[0]))
        } else {
            (nums[0], None)
        };
        if let Some(first) = rows.first()
            && first.1.is_some() != row.1.is_some()
        {
            return Err(bad(format!(
                "line {}: {} numbers where the first line had {}",
                i + 1,
                nums.len(),
                if first.1.is_some() { 2 } else { 1 }
            )));
        }
        rows.push(row);
    }
    if rows.len() < 2 {
        return Err(bad(format!(
            "{} samples: a record needs at least 2",
            rows.len()
        )));
    }
    let fs_hz = match (rows[0].1, rows[rows.len() - 1].1) {
        (Some(t0), Some(t1)) => {
            let n = (rows.len() - 1) as f64;
            let dt = (t1 - t0) / n;
            if !(dt > 0.0) {
                return Err(bad("the time column does not increase".into()));
            }
            for (k, w) in rows.windows(2).enumerate() {
                let step = w[1].1.unwrap_or(0.0) - w[0].1.unwrap_or(0.0);
                if (step - dt).abs() > 1e-3 * dt {
                    return Err(bad(format!(
                        "the time step between samples {k} and {} is {step:e} s, not the mean \
                         {dt:e} s: samples must be uniform (to 0.1 %)",
                        k + 1
                    )));
                }
            }
            // n/(t_n − t_0), and a rate within 10⁻⁹ of a whole number of hertz taken as that
            // number: the time column's decimal rounding undone (a record written at
            // 12 500 Hz reads back at 12 500 Hz, not 12 499.999 999 999 998).
            let fs = n / (t1 - t0);
            let whole = fs.round();
            Some(if (fs - whole).abs() <= 1e-9 * fs {
                whole
            } else {
                fs
            })
        }
        _ => None,
    };
    Ok(Record {
        path: PathBuf::new(),
        channel: "csv".into(),
        samples: rows.into_iter().map(|r| r.0).collect(),
        fs_hz,
        rpm: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_one_or_two_columns() {
        let r = parse(b"# a comment\nvalue\n0.5\n-1\n2.5\n", None).expect("one column");
        assert_eq!(r.samples, vec![0.5, -1.0, 2.5]);
        assert_eq!(r.fs_hz, None);
        let r = parse(b"t,x\n0,1\n0.001,2\n0.002,3\n", None).expect("two columns");
        assert_eq!(r.samples, vec![1.0, 2.0, 3.0]);
        assert_eq!(r.fs_hz, Some(1000.0));
        // A rate that is not a whole number of hertz is kept as the time column gives it.
        let r = parse(b"t,x\n0,1\n0.0003,2\n0.0006,3\n", None).expect("two columns");
        assert!((r.fs_hz.expect("rate") - 1.0 / 0.0003).abs() < 1e-6);
    }

    #[test]
    fn bad_csv_says_where() {
        let e = parse(b"1\n2\nabc\n", None).unwrap_err().to_string();
        assert!(e.contains("line 3"), "{e}");
        let e = parse(b"0,1\n0.001,2\n0.005,3\n", None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("uniform"), "{e}");
        let e = parse(b"1\n2,3\n", None).unwrap_err().to_string();
        assert!(e.contains("line 2"), "{e}");
        assert!(parse(b"1\n", None).is_err());
        assert!(parse(&[0xff, 0xfe, 0x00], None).is_err());
        let e = parse(b"1\n2\n", Some("FE")).unwrap_err().to_string();
        assert!(e.contains("one channel"), "{e}");
    }

    /// A 16-bit stereo WAV written by hound reads back scaled to full scale, per channel, at
    /// its rate; a channel it does not have is refused; truncations never panic.
    #[test]
    fn wav_channels_and_scale() {
        let mut buf = std::io::Cursor::new(Vec::new());
        {
            let spec = hound::WavSpec {
                channels: 2,
                sample_rate: 12_000,
                bits_per_sample: 16,
                sample_format: hound::SampleFormat::Int,
            };
            let mut w = hound::WavWriter::new(&mut buf, spec).expect("writer");
            for (a, b) in [(16384i16, -32768i16), (0, 8192), (-16384, 32767)] {
                w.write_sample(a).expect("a");
                w.write_sample(b).expect("b");
            }
            w.finalize().expect("finalize");
        }
        let bytes = buf.into_inner();
        let r = parse(&bytes, None).expect("channel 0");
        assert_eq!(r.samples, vec![0.5, 0.0, -0.5]);
        assert_eq!(r.fs_hz, Some(12_000.0));
        let r = parse(&bytes, Some("1")).expect("channel 1");
        assert_eq!(r.samples, vec![-1.0, 0.25, 32767.0 / 32768.0]);
        let e = parse(&bytes, Some("2")).unwrap_err().to_string();
        assert!(e.contains("0 to 1"), "{e}");
        for n in 0..bytes.len() {
            let _ = parse(&bytes[..n], None);
        }
    }

    #[test]
    fn mat_channels_by_record_and_suffix() {
        let f = mat::tests::tiny_mat(&[1.0, 2.0], 1797);
        let r = parse(&f, None).expect("DE");
        assert_eq!(r.channel, "X001_DE_time");
        assert_eq!(r.rpm, Some(1797.0));
        let e = parse(&f, Some("BA")).unwrap_err().to_string();
        assert!(
            e.contains("no channel BA of record X001") && e.contains("X001_DE_time"),
            "{e}"
        );
        assert_eq!(
            parse(&f, Some("X001RPM")).expect("by name").samples,
            vec![1797.0]
        );
    }
}
