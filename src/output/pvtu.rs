//! The parallel snapshot of a decomposed run (.pvtu): VTK's `PUnstructuredGrid` file, which
//! holds no data but the arrays' names and types (`PPointData`, `PPoints`) and one
//! `<Piece Source="..."/>` per process's `.vtu` (`vtu::write_piece`), so that ParaView opens
//! the pieces as one data set (VTK file formats, "Parallel File Formats").

use super::atomic::write_atomic_with;
use super::vtu::{active_attributes, point_arrays, xml_escape};
use super::Frame;
use std::io;
use std::path::Path;

/// Write `path` listing `pieces` (paths relative to the .pvtu's folder); `frame` is any one
/// piece's frame (every piece has the same arrays).
pub fn write_pvtu(path: &Path, frame: &Frame, pieces: &[String]) -> io::Result<()> {
    write_atomic_with(path, |w| {
        writeln!(w, "<?xml version=\"1.0\"?>")?;
        writeln!(
            w,
            "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">"
        )?;
        writeln!(w, "  <PUnstructuredGrid GhostLevel=\"0\">")?;
        writeln!(w, "    <PPointData{}>", active_attributes(frame))?;
        for (ty, name, comps) in point_arrays(frame, true) {
            let nc = if comps > 1 {
                format!(" NumberOfComponents=\"{comps}\"")
            } else {
                String::new()
            };
            writeln!(
                w,
                "      <PDataArray type=\"{ty}\" Name=\"{}\"{nc}/>",
                xml_escape(&name)
            )?;
        }
        writeln!(w, "    </PPointData>")?;
        writeln!(w, "    <PPoints>")?;
        writeln!(
            w,
            "      <PDataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"/>"
        )?;
        writeln!(w, "    </PPoints>")?;
        for p in pieces {
            writeln!(w, "    <Piece Source=\"{}\"/>", xml_escape(p))?;
        }
        writeln!(w, "  </PUnstructuredGrid>")?;
        writeln!(w, "</VTKFile>")
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::atomic::test_dir;
    use crate::output::vtu::write_piece;

    #[test]
    fn pvtu_lists_the_pieces_and_their_arrays() {
        let d = test_dir("pvtu");
        let f = Frame {
            time: 1e-6,
            step: 3,
            dim: 2,
            positions: vec![[0.0, 1.0, 0.0], [2.0, 3.0, 0.0]],
            body: vec![0, 1],
            body_names: vec!["a".into(), "b".into()],
            scalars: vec![("density".into(), vec![1.0, 2.0])],
            vectors: vec![("velocity".into(), vec![[0.0; 3]; 2])],
            ..Default::default()
        };
        std::fs::create_dir_all(d.join("rank-0000")).unwrap();
        write_piece(
            &d.join("rank-0000/s_0001.vtu"),
            &f,
            &[7, 9],
            Default::default(),
        )
        .unwrap();
        let pieces = vec!["rank-0000/s_0001.vtu".into(), "rank-0001/s_0001.vtu".into()];
        write_pvtu(&d.join("s_0001.pvtu"), &f, &pieces).unwrap();
        let x = std::fs::read_to_string(d.join("s_0001.pvtu")).unwrap();
        assert!(x.contains("type=\"PUnstructuredGrid\""));
        assert!(x.contains("<PUnstructuredGrid GhostLevel=\"0\">"));
        assert!(x.contains("<PPointData Scalars=\"density\" Vectors=\"velocity\">"));
        for a in [
            "type=\"Float64\" Name=\"density\"/>",
            "type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\"/>",
            "type=\"Int32\" Name=\"body\"/>",
            "type=\"Int64\" Name=\"id\"/>",
            "type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"/>",
        ] {
            assert!(x.contains(a), "{a}\n{x}");
        }
        assert_eq!(x.matches("<Piece Source=").count(), 2);
        assert!(x.contains("<Piece Source=\"rank-0001/s_0001.vtu\"/>"));
        // the piece has the arrays the .pvtu names, in the same order, with the ids
        let p = std::fs::read_to_string(d.join("rank-0000/s_0001.vtu")).unwrap();
        let names = |t: &str, tag: &str| -> Vec<String> {
            t.lines()
                .filter(|l| l.contains(tag))
                .filter_map(|l| l.split("Name=\"").nth(1))
                .map(|r| r.split('"').next().unwrap().to_string())
                .filter(|n| {
                    !["TIME", "CYCLE", "connectivity", "offsets", "types"].contains(&&n[..])
                })
                .collect()
        };
        assert_eq!(names(&p, "<DataArray"), names(&x, "<PDataArray"));
        let ids = crate::output::vtu::base64_decode(
            p.split("Name=\"id\" format=\"binary\">")
                .nth(1)
                .unwrap()
                .split("</DataArray>")
                .next()
                .unwrap(),
        );
        assert_eq!(i64::from_le_bytes(ids[16..24].try_into().unwrap()), 9);
        std::fs::remove_dir_all(&d).unwrap();
    }
}
