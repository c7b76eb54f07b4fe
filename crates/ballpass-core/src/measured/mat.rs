//! MATLAB MAT-files as MATLAB writes them: level 5 (`save -v6`) and v7 (`save`'s default: the
//! same format with each variable zlib-compressed), read by this module with `miniz_oxide` for
//! the compression. v7.3 files are HDF5 and are refused with a message that says so.
//!
//! The format (MathWorks, "MAT-File Format", level 5): a 128-byte header (text, subsystem
//! offset, version 0x0100, endian indicator "IM" for little-endian, "MI" for big-endian), then
//! data elements, each an 8-byte tag (type, byte count) and its data padded to 8 bytes, or a
//! "small" element whose tag's upper 16 bits hold the count and whose 4 data bytes follow in
//! the tag. A variable is a `miMATRIX` element: array flags (its class), dimensions, name and,
//! for a numeric class, the real part in any numeric storage type; a `miCOMPRESSED` element
//! holds one `miMATRIX` element, zlib-compressed. Numeric arrays inside structs and cell arrays
//! are read too and named by their path: `rec.acc` (a field of a 1×1 struct), `runs(2).acc` (of
//! a struct array), `c{1}` (a cell's element), 1-based as in MATLAB. Strings, sparse arrays,
//! objects and function handles are skipped.
//!
//! Every length is checked against what is left of the file before anything is allocated, a
//! compressed variable is inflated to at most [`MAX_INFLATED_BYTES`], and nesting stops at
//! [`MAX_DEPTH`] levels, so a truncated or hostile file is an error, never a panic or a huge
//! allocation (fuzzed: `fuzz/fuzz_targets/measured.rs`).

use super::MeasuredError;

/// One numeric variable: its name, dimensions and values (the real part, column-major, as
/// f64).
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// The variable's name.
    pub name: String,
    /// Its dimensions (rows, columns, …).
    pub dims: Vec<usize>,
    /// Its values.
    pub values: Vec<f64>,
}

/// The most bytes one compressed variable may inflate to (1 GiB).
pub const MAX_INFLATED_BYTES: usize = 1 << 30;
/// The deepest nesting of structs and cells read.
pub const MAX_DEPTH: usize = 16;

const MI_INT8: u32 = 1;
const MI_INT32: u32 = 5;
const MI_UINT32: u32 = 6;
const MI_MATRIX: u32 = 14;
const MI_COMPRESSED: u32 = 15;

/// Reads the variables of a level-5 MAT-file held in `bytes`. Non-numeric variables are
/// skipped; an unreadable file is an error saying what is wrong and where.
pub fn parse(bytes: &[u8]) -> Result<Vec<Variable>, MeasuredError> {
    let bad = |what: String| MeasuredError::Format(what);
    if bytes.len() < 128 {
        return Err(bad(format!(
            "{} bytes: shorter than a MAT-file's 128-byte header",
            bytes.len()
        )));
    }
    // v7.3: an HDF5 file behind a MAT-style text header (the HDF5 signature at byte 512).
    if bytes.starts_with(b"MATLAB 7.3 MAT-file")
        || bytes.get(512..520) == Some(b"\x89HDF\r\n\x1a\n".as_slice())
    {
        return Err(bad(
            "a MAT v7.3 file (HDF5), which this reader does not read: save it with -v7 or -v6 \
             (MATLAB: save(file, vars, '-v7')), or export the channel to CSV"
                .into(),
        ));
    }
    if !bytes.starts_with(b"MATLAB 5.0 MAT-file") {
        return Err(bad(
            "not a MATLAB MAT-file (its header does not start with \"MATLAB 5.0 MAT-file\", \
             as level 5 and v7 files do)"
                .into(),
        ));
    }
    let big = match &bytes[126..128] {
        b"IM" => false,
        b"MI" => true,
        _ => {
            return Err(bad(
                "the header's endian indicator is neither IM nor MI".into()
            ));
        }
    };
    let mut r = Reader {
        bytes,
        pos: 128,
        big,
    };
    let mut out = Vec::new();
    while r.pos + 8 <= bytes.len() {
        let at = r.pos;
        let (ty, data) = r.element()?;
        let located = |e: String| bad(format!("{e} (element at byte {at})"));
        match ty {
            MI_MATRIX => matrix(data, big, None, 0, &mut out).map_err(located)?,
            MI_COMPRESSED => {
                let inflated = miniz_oxide::inflate::decompress_to_vec_zlib_with_limit(
                    data,
                    MAX_INFLATED_BYTES,
                )
                .map_err(|e| {
                    located(format!(
                        "a compressed variable that does not inflate ({:?}; at most {} \
                                 bytes are read)",
                        e.status, MAX_INFLATED_BYTES
                    ))
                })?;
                let mut inner = Reader {
                    bytes: &inflated,
                    pos: 0,
                    big,
                };
                let (ty, data) = inner.element().map_err(|e| located(e.to_string()))?;
                if ty == MI_MATRIX {
                    matrix(data, big, None, 0, &mut out).map_err(located)?;
                }
            }
            _ => {}
        }
    }
    Ok(out)
}

struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
    big: bool,
}

impl<'a> Reader<'a> {
    fn u32_at(&self, at: usize) -> Option<u32> {
        let b: [u8; 4] = self.bytes.get(at..at + 4)?.try_into().ok()?;
        Some(if self.big {
            u32::from_be_bytes(b)
        } else {
            u32::from_le_bytes(b)
        })
    }

    /// The next element: its type and data; advances past its padding.
    fn element(&mut self) -> Result<(u32, &'a [u8]), MeasuredError> {
        let bad = |w: String| MeasuredError::Format(w);
        let first = self
            .u32_at(self.pos)
            .ok_or_else(|| bad(format!("truncated at byte {}", self.pos)))?;
        if first >> 16 != 0 {
            // Small data element: count in the upper half, data in the next 4 bytes.
            let (ty, n) = (first & 0xffff, (first >> 16) as usize);
            if n > 4 {
                return Err(bad(format!(
                    "a small element of {n} bytes at byte {} (at most 4)",
                    self.pos
                )));
            }
            let data = self
                .bytes
                .get(self.pos + 4..self.pos + 4 + n)
                .ok_or_else(|| bad(format!("truncated at byte {}", self.pos)))?;
            self.pos += 8;
            return Ok((ty, data));
        }
        let n = self
            .u32_at(self.pos + 4)
            .ok_or_else(|| bad(format!("truncated at byte {}", self.pos)))?
            as usize;
        let start = self.pos + 8;
        let left = self.bytes.len() - start.min(self.bytes.len());
        if n > left {
            return Err(bad(format!(
                "an element of {n} bytes at byte {} but only {left} bytes follow (truncated?)",
                self.pos
            )));
        }
        let data = &self.bytes[start..start + n];
        // Elements are padded to 8 bytes (the file's last one may end without its padding),
        // except compressed ones, which MATLAB writes back to back.
        let padded = if first == MI_COMPRESSED {
            n
        } else {
            n.div_ceil(8) * 8
        };
        self.pos = (start + padded).min(self.bytes.len().max(start + n));
        Ok((first, data))
    }
}

/// The numeric arrays of a `miMATRIX` element, appended to `out`: the element itself where its
/// class is numeric, the fields of a struct and the elements of a cell array (recursively, to
/// [`MAX_DEPTH`]); other classes add nothing. `path` names it where it is inside another (a
/// field's or a cell's element's own name is empty).
fn matrix(
    data: &[u8],
    big: bool,
    path: Option<&str>,
    depth: usize,
    out: &mut Vec<Variable>,
) -> Result<(), String> {
    if data.is_empty() {
        return Ok(()); // an empty field or cell
    }
    if depth > MAX_DEPTH {
        return Err(format!(
            "structs or cells nested deeper than {MAX_DEPTH} levels"
        ));
    }
    let mut r = Reader {
        bytes: data,
        pos: 0,
        big,
    };
    let e = |m: MeasuredError| m.to_string();
    let (ty, flags) = r.element().map_err(e)?;
    if ty != MI_UINT32 || flags.len() < 4 {
        return Err("a variable without its array flags".into());
    }
    let class = r.u32_at_of(flags, 0) & 0xff;
    let (ty, dims_b) = r.element().map_err(e)?;
    if ty != MI_INT32 || dims_b.len() < 8 {
        return Err("a variable without its dimensions".into());
    }
    let mut dims = Vec::new();
    for k in 0..dims_b.len() / 4 {
        let d = r.u32_at_of(dims_b, 4 * k) as i32;
        if d < 0 {
            return Err(format!("a negative dimension {d}"));
        }
        dims.push(d as usize);
    }
    let (ty, name_b) = r.element().map_err(e)?;
    if ty != MI_INT8 {
        return Err("a variable without its name".into());
    }
    let own = String::from_utf8_lossy(name_b).into_owned();
    let name = path.map_or(own, str::to_string);
    let count = dims
        .iter()
        .try_fold(1usize, |a, d| a.checked_mul(*d))
        .ok_or_else(|| format!("variable {name}: dimensions {dims:?} overflow"))?;
    match class {
        // mxCELL_CLASS: `count` miMATRIX elements, column-major.
        1 => {
            for k in 0..count {
                let (ty, d) = r.element().map_err(e)?;
                if ty == MI_MATRIX {
                    matrix(
                        d,
                        big,
                        Some(&format!("{name}{{{}}}", k + 1)),
                        depth + 1,
                        out,
                    )?;
                }
            }
            Ok(())
        }
        // mxSTRUCT_CLASS: the field names' length, the names, then each element's fields.
        2 => {
            let (ty, len_b) = r.element().map_err(e)?;
            if ty != MI_INT32 || len_b.len() < 4 {
                return Err(format!("struct {name} without its field-name length"));
            }
            let len = r.u32_at_of(len_b, 0) as usize;
            let (ty, names_b) = r.element().map_err(e)?;
            if ty != MI_INT8 || len == 0 || names_b.len() % len != 0 {
                return Err(format!("struct {name} without its field names"));
            }
            if names_b.is_empty() {
                return Ok(()); // a struct without fields holds nothing
            }
            let fields: Vec<String> = names_b
                .chunks(len)
                .map(|c| {
                    let end = c.iter().position(|&b| b == 0).unwrap_or(c.len());
                    String::from_utf8_lossy(&c[..end]).into_owned()
                })
                .collect();
            for k in 0..count {
                for f in &fields {
                    let (ty, d) = r.element().map_err(e)?;
                    let at = if count == 1 {
                        format!("{name}.{f}")
                    } else {
                        format!("{name}({}).{f}", k + 1)
                    };
                    if ty == MI_MATRIX {
                        matrix(d, big, Some(&at), depth + 1, out)?;
                    }
                }
            }
            Ok(())
        }
        // mxDOUBLE_CLASS (6) … mxUINT64_CLASS (15); chars, sparse arrays, objects and
        // function handles are not read.
        6..=15 => {
            let (ty, real) = r.element().map_err(e)?;
            let values = numbers(ty, real, big).ok_or_else(|| {
                format!("variable {name}: its values are stored as type {ty}, which is not numeric")
            })?;
            if values.len() != count {
                return Err(format!(
                    "variable {name}: {} values for dimensions {dims:?}",
                    values.len()
                ));
            }
            // The imaginary part of a complex array, if any, follows: the real part is used.
            out.push(Variable { name, dims, values });
            Ok(())
        }
        _ => Ok(()),
    }
}

impl Reader<'_> {
    fn u32_at_of(&self, b: &[u8], at: usize) -> u32 {
        let mut w = [0u8; 4];
        w.copy_from_slice(&b[at..at + 4]);
        if self.big {
            u32::from_be_bytes(w)
        } else {
            u32::from_le_bytes(w)
        }
    }
}

/// The values of a numeric storage type as f64.
fn numbers(ty: u32, b: &[u8], big: bool) -> Option<Vec<f64>> {
    macro_rules! conv {
        ($t:ty, $n:expr) => {
            b.chunks_exact($n)
                .map(|c| {
                    let mut w = [0u8; $n];
                    w.copy_from_slice(c);
                    (if big {
                        <$t>::from_be_bytes(w)
                    } else {
                        <$t>::from_le_bytes(w)
                    }) as f64
                })
                .collect()
        };
    }
    Some(match ty {
        1 => conv!(i8, 1),
        2 => conv!(u8, 1),
        3 => conv!(i16, 2),
        4 => conv!(u16, 2),
        5 => conv!(i32, 4),
        6 => conv!(u32, 4),
        7 => conv!(f32, 4),
        9 => conv!(f64, 8),
        12 => conv!(i64, 8),
        13 => conv!(u64, 8),
        _ => return None,
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A MAT-file as MATLAB writes it: one 1×n double and one small uint16 scalar.
    pub(crate) fn tiny_mat(values: &[f64], rpm: u16) -> Vec<u8> {
        let mut f = Vec::new();
        let mut header = b"MATLAB 5.0 MAT-file, test".to_vec();
        header.resize(116, b' ');
        f.extend_from_slice(&header);
        f.extend_from_slice(&[0u8; 8]);
        f.extend_from_slice(&[0x00, 0x01]);
        f.extend_from_slice(b"IM");
        let matrix = |name: &str, real: Vec<u8>, class: u32, n: usize| {
            let mut m = Vec::new();
            let push = |m: &mut Vec<u8>, ty: u32, data: &[u8]| {
                m.extend_from_slice(&ty.to_le_bytes());
                m.extend_from_slice(&(data.len() as u32).to_le_bytes());
                m.extend_from_slice(data);
                while !m.len().is_multiple_of(8) {
                    m.push(0);
                }
            };
            push(&mut m, MI_UINT32, &[class as u8, 0, 0, 0, 0, 0, 0, 0]);
            let mut d = Vec::new();
            d.extend_from_slice(&(n as i32).to_le_bytes());
            d.extend_from_slice(&1i32.to_le_bytes());
            push(&mut m, MI_INT32, &d);
            push(&mut m, MI_INT8, name.as_bytes());
            m.extend_from_slice(&real);
            while !m.len().is_multiple_of(8) {
                m.push(0);
            }
            let mut e = Vec::new();
            e.extend_from_slice(&MI_MATRIX.to_le_bytes());
            e.extend_from_slice(&(m.len() as u32).to_le_bytes());
            e.extend_from_slice(&m);
            e
        };
        let mut real = Vec::new();
        real.extend_from_slice(&9u32.to_le_bytes());
        real.extend_from_slice(&((values.len() * 8) as u32).to_le_bytes());
        for v in values {
            real.extend_from_slice(&v.to_le_bytes());
        }
        f.extend(matrix("X001_DE_time", real, 6, values.len()));
        // Small element: type miUINT16 (4), 2 bytes.
        let mut small = Vec::new();
        small.extend_from_slice(&((2u32 << 16) | 4).to_le_bytes());
        small.extend_from_slice(&rpm.to_le_bytes());
        small.extend_from_slice(&[0, 0]);
        f.extend(matrix("X001RPM", small, 6, 1));
        f
    }

    #[test]
    fn reads_what_matlab_writes() {
        let f = tiny_mat(&[0.5, -1.25, 3.0], 1797);
        let vars = parse(&f).expect("parsed");
        assert_eq!(vars.len(), 2);
        assert_eq!(vars[0].name, "X001_DE_time");
        assert_eq!(vars[0].dims, vec![3, 1]);
        assert_eq!(vars[0].values, vec![0.5, -1.25, 3.0]);
        assert_eq!(vars[1].name, "X001RPM");
        assert_eq!(vars[1].values, vec![1797.0]);
    }

    /// Every truncation of a valid file is an error or a shorter list, never a panic.
    #[test]
    fn truncated_files_are_errors() {
        let f = tiny_mat(&[1.0, 2.0, 3.0, 4.0], 1796);
        for n in 0..f.len() {
            let _ = parse(&f[..n]);
        }
        assert!(parse(&f[..100]).is_err());
        let mut wrong = f.clone();
        wrong[126] = b'X';
        assert!(parse(&wrong).unwrap_err().to_string().contains("endian"));
        let mut huge = f.clone();
        // The first element claims 4 GB.
        huge[132..136].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(parse(&huge).unwrap_err().to_string().contains("only"));
    }
}
