//! VTK XML UnstructuredGrid (.vtu) snapshots: one vertex cell per particle, inline
//! base64 binary arrays, each prefixed by its UInt64 byte count; or, compressed
//! (`compressor="vtkZLibDataCompressor"`, which ParaView reads), each array cut into 32 KiB
//! blocks deflated by zlib, with the header of VTK's compressed format (UInt64: number of
//! blocks, block size, size of the last block, compressed size of each block) base64-encoded
//! on its own ahead of the base64 of the compressed blocks.

use super::atomic::{with_path, write_atomic_with};
use super::Frame;
use std::io::{self, Write};
use std::path::Path;

const B64: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Standard base64 with padding.
pub(crate) fn base64(bytes: &[u8]) -> String {
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for i in 0..4 {
            if i <= c.len() {
                out.push(B64[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// Escapes text for an XML attribute.
pub(crate) fn xml_escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c => o.push(c),
        }
    }
    o
}

/// How the arrays of a .vtu file are stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum VtuEncoding {
    /// base64 of the raw bytes (any VTK reader; what the tests read)
    #[default]
    Raw,
    /// zlib-compressed blocks (vtkZLibDataCompressor)
    Zlib,
}

/// Uncompressed block size of the zlib encoding (VTK's default).
pub const ZLIB_BLOCK: usize = 32 * 1024;

/// The array text: raw, the byte count (u64 LE) then the payload as one base64 stream;
/// zlib, the compression header and the compressed blocks as two base64 streams. The blocks
/// are compressed in parallel; the bytes do not depend on the thread count.
fn encoded(payload: Vec<u8>, enc: VtuEncoding) -> String {
    match enc {
        VtuEncoding::Raw => {
            let mut b = Vec::with_capacity(payload.len() + 8);
            b.extend_from_slice(&(payload.len() as u64).to_le_bytes());
            b.extend_from_slice(&payload);
            base64(&b)
        }
        VtuEncoding::Zlib => {
            use rayon::prelude::*;
            use std::io::Write as _;
            let blocks: Vec<Vec<u8>> = payload
                .par_chunks(ZLIB_BLOCK)
                .map(|c| {
                    let mut z = flate2::write::ZlibEncoder::new(
                        Vec::with_capacity(c.len() / 2 + 64),
                        flate2::Compression::fast(),
                    );
                    // writing to a Vec cannot fail
                    let _ = z.write_all(c);
                    z.finish().unwrap_or_default()
                })
                .collect();
            let nb = blocks.len();
            let last = if nb == 0 {
                0
            } else {
                payload.len() - (nb - 1) * ZLIB_BLOCK
            };
            let mut head: Vec<u8> = Vec::with_capacity(8 * (3 + nb));
            for v in [nb, ZLIB_BLOCK, last] {
                head.extend_from_slice(&(v as u64).to_le_bytes());
            }
            for b in &blocks {
                head.extend_from_slice(&(b.len() as u64).to_le_bytes());
            }
            let mut out = base64(&head);
            out.push_str(&base64(&blocks.concat()));
            out
        }
    }
}

fn f64_bytes(v: impl Iterator<Item = f64>) -> Vec<u8> {
    v.flat_map(f64::to_le_bytes).collect()
}

fn data_array(
    w: &mut dyn Write,
    enc: VtuEncoding,
    indent: &str,
    ty: &str,
    name: &str,
    comps: usize,
    payload: Vec<u8>,
) -> io::Result<()> {
    let nc = if comps > 1 {
        format!(" NumberOfComponents=\"{comps}\"")
    } else {
        String::new()
    };
    writeln!(
        w,
        "{indent}<DataArray type=\"{ty}\" Name=\"{}\"{nc} format=\"binary\">",
        xml_escape(name)
    )?;
    writeln!(w, "{indent}  {}", encoded(payload, enc))?;
    writeln!(w, "{indent}</DataArray>")
}

fn check(frame: &Frame) -> io::Result<()> {
    let n = frame.len();
    let bad = |what: &str, len: usize| {
        Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("field '{what}' has {len} values for {n} particles"),
        ))
    };
    if frame.body.len() != n && !frame.body.is_empty() {
        return bad("body", frame.body.len());
    }
    for (name, v) in &frame.scalars {
        if v.len() != n {
            return bad(name, v.len());
        }
    }
    for (name, v) in &frame.vectors {
        if v.len() != n {
            return bad(name, v.len());
        }
    }
    Ok(())
}

/// Writes one snapshot as a .vtu file (atomically), uncompressed. Point data: every scalar,
/// every vector and `body` (Int32). Field data: TIME (Float64) and CYCLE (Int64, the step).
pub fn write_vtu(path: &Path, frame: &Frame) -> io::Result<()> {
    write_vtu_with(path, frame, VtuEncoding::Raw)
}

/// [`write_vtu`] with a chosen encoding.
pub fn write_vtu_with(path: &Path, frame: &Frame, enc: VtuEncoding) -> io::Result<()> {
    write_any(path, frame, None, enc)
}

/// One process's piece of a decomposed snapshot (listed by a `.pvtu`, `super::pvtu`): the
/// [`write_vtu_with`] file of its particles with one more point array, `id` (Int64, the
/// particle's stable id), so that the pieces' union can be put back in the run's order.
pub fn write_piece(path: &Path, frame: &Frame, ids: &[u32], enc: VtuEncoding) -> io::Result<()> {
    if ids.len() != frame.len() {
        return Err(with_path(
            path,
            io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("{} ids for {} particles", ids.len(), frame.len()),
            ),
        ));
    }
    write_any(path, frame, Some(ids), enc)
}

/// The point arrays of a snapshot file, in file order: (VTK type, name, components).
pub(crate) fn point_arrays(frame: &Frame, with_ids: bool) -> Vec<(&'static str, String, usize)> {
    let mut a: Vec<(&'static str, String, usize)> = frame
        .scalars
        .iter()
        .map(|(n, _)| ("Float64", n.clone(), 1))
        .collect();
    a.extend(frame.vectors.iter().map(|(n, _)| ("Float64", n.clone(), 3)));
    a.push(("Int32", "body".into(), 1));
    if with_ids {
        a.push(("Int64", "id".into(), 1));
    }
    a
}

/// The `Scalars`/`Vectors` attributes of a PointData element (the first of each).
pub(crate) fn active_attributes(frame: &Frame) -> String {
    let mut attrs = String::new();
    if let Some((s, _)) = frame.scalars.first() {
        attrs.push_str(&format!(" Scalars=\"{}\"", xml_escape(s)));
    }
    if let Some((v, _)) = frame.vectors.first() {
        attrs.push_str(&format!(" Vectors=\"{}\"", xml_escape(v)));
    }
    attrs
}

fn write_any(path: &Path, frame: &Frame, ids: Option<&[u32]>, enc: VtuEncoding) -> io::Result<()> {
    check(frame).map_err(|e| with_path(path, e))?;
    let compressor = match enc {
        VtuEncoding::Raw => "",
        VtuEncoding::Zlib => " compressor=\"vtkZLibDataCompressor\"",
    };
    let n = frame.len();
    write_atomic_with(path, |w| {
        writeln!(w, "<?xml version=\"1.0\"?>")?;
        writeln!(
            w,
            "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\"{compressor}>"
        )?;
        writeln!(w, "  <UnstructuredGrid>")?;
        writeln!(w, "    <FieldData>")?;
        let fd = |w: &mut dyn Write, ty: &str, name: &str, b: Vec<u8>| -> io::Result<()> {
            writeln!(
                w,
                "      <DataArray type=\"{ty}\" Name=\"{name}\" NumberOfTuples=\"1\" format=\"binary\">"
            )?;
            writeln!(w, "        {}", encoded(b, enc))?;
            writeln!(w, "      </DataArray>")
        };
        fd(w, "Float64", "TIME", frame.time.to_le_bytes().to_vec())?;
        fd(
            w,
            "Int64",
            "CYCLE",
            (frame.step as i64).to_le_bytes().to_vec(),
        )?;
        writeln!(w, "    </FieldData>")?;
        writeln!(
            w,
            "    <Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">"
        )?;
        let ind = "        ";
        writeln!(w, "      <PointData{}>", active_attributes(frame))?;
        for (name, v) in &frame.scalars {
            data_array(
                w,
                enc,
                ind,
                "Float64",
                name,
                1,
                f64_bytes(v.iter().copied()),
            )?;
        }
        for (name, v) in &frame.vectors {
            let b = f64_bytes(v.iter().flat_map(|p| p.iter().copied()));
            data_array(w, enc, ind, "Float64", name, 3, b)?;
        }
        let body: Vec<u8> = (0..n)
            .flat_map(|i| (frame.body.get(i).copied().unwrap_or(0) as i32).to_le_bytes())
            .collect();
        data_array(w, enc, ind, "Int32", "body", 1, body)?;
        if let Some(ids) = ids {
            let b: Vec<u8> = ids.iter().flat_map(|&i| (i as i64).to_le_bytes()).collect();
            data_array(w, enc, ind, "Int64", "id", 1, b)?;
        }
        writeln!(w, "      </PointData>")?;
        writeln!(w, "      <Points>")?;
        let pts = f64_bytes(frame.positions.iter().flat_map(|p| p.iter().copied()));
        data_array(w, enc, ind, "Float64", "Points", 3, pts)?;
        writeln!(w, "      </Points>")?;
        writeln!(w, "      <Cells>")?;
        let conn: Vec<u8> = (0..n as i64).flat_map(i64::to_le_bytes).collect();
        data_array(w, enc, ind, "Int64", "connectivity", 1, conn)?;
        let offs: Vec<u8> = (1..=n as i64).flat_map(i64::to_le_bytes).collect();
        data_array(w, enc, ind, "Int64", "offsets", 1, offs)?;
        data_array(w, enc, ind, "UInt8", "types", 1, vec![1u8; n])?;
        writeln!(w, "      </Cells>")?;
        writeln!(w, "    </Piece>")?;
        writeln!(w, "  </UnstructuredGrid>")?;
        writeln!(w, "</VTKFile>")
    })
}

#[cfg(test)]
pub(crate) fn base64_decode(s: &str) -> Vec<u8> {
    let val = |c: u8| B64.iter().position(|&b| b == c).unwrap() as u32;
    let s: Vec<u8> = s.bytes().filter(|c| !c.is_ascii_whitespace()).collect();
    let mut out = Vec::new();
    for c in s.chunks(4) {
        let pad = c.iter().filter(|&&b| b == b'=').count();
        let n = c
            .iter()
            .fold(0u32, |n, &b| n << 6 | if b == b'=' { 0 } else { val(b) });
        let bytes = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
        out.extend_from_slice(&bytes[..3 - pad]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::atomic::test_dir;

    fn frame3() -> Frame {
        Frame {
            time: 1.5e-6,
            step: 7,
            dim: 2,
            axisymmetric: false,
            positions: vec![[0.0, 1.0, 0.0], [1e-3, -2.5, 0.0], [3.25, 4.0, 0.0]],
            body: vec![0, 0, 1],
            spacing: vec![],
            body_names: vec!["projectile".into(), "target".into()],
            scalars: vec![("pressure".into(), vec![1e9, 2e9, -3e8])],
            vectors: vec![("velocity".into(), vec![[1.0, 2.0, 0.0]; 3])],
        }
    }

    fn array_text<'a>(xml: &'a str, name: &str) -> &'a str {
        let tag = format!("Name=\"{name}\"");
        let start = xml.find(&tag).expect(name);
        let body = &xml[start..];
        let open = body.find('>').unwrap() + 1;
        let close = body.find("</DataArray>").unwrap();
        body[open..close].trim()
    }

    #[test]
    fn base64_known_values() {
        assert_eq!(base64(b""), "");
        assert_eq!(base64(b"f"), "Zg==");
        assert_eq!(base64(b"fo"), "Zm8=");
        assert_eq!(base64(b"foo"), "Zm9v");
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
        assert_eq!(base64_decode("Zm9vYg=="), b"foob");
    }

    #[test]
    fn vtu_has_points_and_arrays() {
        let d = test_dir("vtu");
        let p = d.join("f.vtu");
        let f = frame3();
        write_vtu(&p, &f).unwrap();
        let xml = std::fs::read_to_string(&p).unwrap();
        assert!(xml.contains("NumberOfPoints=\"3\""));
        assert!(xml.contains("header_type=\"UInt64\""));
        for name in ["pressure", "velocity", "body", "Points", "TIME", "types"] {
            assert!(xml.contains(&format!("Name=\"{name}\"")), "{name}");
        }
        let raw = base64_decode(array_text(&xml, "Points"));
        assert_eq!(u64::from_le_bytes(raw[..8].try_into().unwrap()), 72);
        let xs: Vec<f64> = raw[8..]
            .chunks(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        let want: Vec<f64> = f.positions.iter().flatten().copied().collect();
        assert_eq!(xs, want);
        let t = base64_decode(array_text(&xml, "TIME"));
        assert_eq!(f64::from_le_bytes(t[8..16].try_into().unwrap()), 1.5e-6);
        let b = base64_decode(array_text(&xml, "body"));
        assert_eq!(b.len(), 8 + 12);
        assert_eq!(i32::from_le_bytes(b[16..20].try_into().unwrap()), 1);
        std::fs::remove_dir_all(&d).unwrap();
    }

    /// Inflate a zlib-encoded array: the header stream, then the blocks.
    fn inflate(text: &str) -> Vec<u8> {
        use std::io::Read;
        // the header is 8 (3 + nb) bytes: base64 of it is 4 ceil(len/3) characters
        let nb_text = &text[..base64(&[0u8; 24]).len()];
        let h = base64_decode(nb_text);
        let nb = u64::from_le_bytes(h[..8].try_into().unwrap()) as usize;
        let hlen = base64(&vec![0u8; 8 * (3 + nb)]).len();
        let head = base64_decode(&text[..hlen]);
        let data = base64_decode(&text[hlen..]);
        let (bs, last) = (
            u64::from_le_bytes(head[8..16].try_into().unwrap()) as usize,
            u64::from_le_bytes(head[16..24].try_into().unwrap()) as usize,
        );
        let mut out = Vec::new();
        let mut at = 0;
        for k in 0..nb {
            let c = u64::from_le_bytes(head[24 + 8 * k..32 + 8 * k].try_into().unwrap()) as usize;
            let mut d = Vec::new();
            flate2::read::ZlibDecoder::new(&data[at..at + c])
                .read_to_end(&mut d)
                .unwrap();
            assert_eq!(d.len(), if k + 1 == nb { last } else { bs });
            out.extend(d);
            at += c;
        }
        assert_eq!(at, data.len());
        out
    }

    #[test]
    fn zlib_vtu_inflates_to_the_raw_arrays() {
        let d = test_dir("vtu-zlib");
        // 5000 particles: positions span two 32 KiB blocks and a part
        let n = 5000;
        let f = Frame {
            positions: (0..n)
                .map(|i| [i as f64 * 1e-3, (i % 7) as f64, 0.0])
                .collect(),
            body: vec![0; n],
            scalars: vec![(
                "pressure".into(),
                (0..n).map(|i| (i as f64).sin()).collect(),
            )],
            vectors: vec![],
            ..frame3()
        };
        let (pr, pz) = (d.join("r.vtu"), d.join("z.vtu"));
        write_vtu(&pr, &f).unwrap();
        write_vtu_with(&pz, &f, VtuEncoding::Zlib).unwrap();
        let raw = std::fs::read_to_string(&pr).unwrap();
        let z = std::fs::read_to_string(&pz).unwrap();
        assert!(z.contains("compressor=\"vtkZLibDataCompressor\""));
        assert!(!raw.contains("compressor"));
        for name in ["Points", "pressure", "body", "TIME", "types", "offsets"] {
            let want = base64_decode(array_text(&raw, name));
            assert_eq!(inflate(array_text(&z, name)), want[8..], "{name}");
        }
        assert!(z.len() < raw.len());
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn vtu_rejects_wrong_field_length() {
        let d = test_dir("vtu-bad");
        let mut f = frame3();
        f.scalars[0].1.pop();
        let e = write_vtu(&d.join("g.vtu"), &f).unwrap_err();
        assert!(e.to_string().contains("pressure"), "{e}");
        std::fs::remove_dir_all(&d).unwrap();
    }
}
