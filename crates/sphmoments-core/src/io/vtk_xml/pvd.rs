//! Reading a ParaView `.pvd` collection: the `(time, file)` of each `<DataSet>`, in file order
//! (the writer is [`super::write_pvd`]).

use crate::error::Error;
use std::path::{Path, PathBuf};

/// The `(timestep, file)` entries of a `.pvd`, in the order they are listed; relative files are
/// resolved against the collection's directory. An entry without a finite `timestep` or without
/// a `file`, a collection with several `part`s, or one without any data set is an error naming
/// the line.
pub fn read_pvd(path: &Path) -> Result<Vec<(f64, PathBuf)>, Error> {
    if path.is_dir() {
        return Err(Error::io(
            path,
            std::io::Error::other("is a directory, expected a file"),
        ));
    }
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse_pvd(&text, path)
}

/// [`read_pvd`] of text already read (`path` names it in errors and resolves relative files).
pub fn parse_pvd(text: &str, path: &Path) -> Result<Vec<(f64, PathBuf)>, Error> {
    let dir = path.parent().unwrap_or(Path::new(""));
    let bad = |line: usize, message: String| Error::Parse {
        path: path.to_path_buf(),
        line,
        column: String::new(),
        message,
    };
    if !text.contains("<VTKFile") || !text.contains("Collection") {
        return Err(bad(0, "not a VTK collection (.pvd) file".into()));
    }
    let mut entries = Vec::new();
    let mut parts = Vec::<String>::new();
    let mut rest = text;
    while let Some(start) = rest.find("<DataSet") {
        let line = 1 + text[..text.len() - rest.len() + start]
            .matches('\n')
            .count();
        let tag = &rest[start + "<DataSet".len()..];
        let end = tag
            .find('>')
            .ok_or_else(|| bad(line, "a <DataSet> tag is not closed".into()))?;
        let attrs = attributes(&tag[..end]).map_err(|m| bad(line, m))?;
        let attr = |key: &str| {
            attrs
                .iter()
                .find(|(k, _)| k == key)
                .map(|(_, v)| v.as_str())
        };
        let time =
            attr("timestep").ok_or_else(|| bad(line, "a <DataSet> without timestep=".into()))?;
        let t: f64 = time
            .trim()
            .parse()
            .ok()
            .filter(|t: &f64| t.is_finite())
            .ok_or_else(|| bad(line, format!("timestep `{time}` is not a finite number")))?;
        let file = attr("file").ok_or_else(|| bad(line, "a <DataSet> without file=".into()))?;
        if file.is_empty() {
            return Err(bad(line, "a <DataSet> with an empty file=".into()));
        }
        let part = attr("part").unwrap_or("0").to_string();
        if !parts.contains(&part) {
            parts.push(part);
        }
        if parts.len() > 1 {
            return Err(bad(
                line,
                "several parts per time step (part=) are not supported; give each part as a \
                 series of its own"
                    .into(),
            ));
        }
        entries.push((t, dir.join(file)));
        rest = &tag[end..];
    }
    if entries.is_empty() {
        return Err(bad(0, "the collection lists no <DataSet>".into()));
    }
    Ok(entries)
}

/// The `key="value"` (or `key='value'`) pairs of a tag's inside, values unescaped.
fn attributes(s: &str) -> Result<Vec<(String, String)>, String> {
    let mut out = Vec::new();
    let mut rest = s.trim_start().trim_end_matches('/');
    while !rest.trim().is_empty() {
        let eq = rest
            .find('=')
            .ok_or_else(|| format!("cannot read the attributes `{}`", s.trim()))?;
        let key = rest[..eq].trim().to_string();
        let value = rest[eq + 1..].trim_start();
        let quote = value
            .chars()
            .next()
            .filter(|c| *c == '"' || *c == '\'')
            .ok_or_else(|| format!("the attribute `{key}` has no quoted value"))?;
        let close = value[1..]
            .find(quote)
            .ok_or_else(|| format!("the attribute `{key}` is not closed"))?;
        out.push((key, unescape(&value[1..1 + close])));
        rest = value[close + 2..].trim_start();
    }
    Ok(out)
}

fn unescape(s: &str) -> String {
    s.replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn what_write_pvd_writes_reads_back() {
        let dir = std::env::temp_dir().join(format!("sphm_pvd_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let pvd = dir.join("s.pvd");
        let entries = vec![
            (0.0, dir.join("a&b.vtu")),
            (0.25, dir.join("sub/c.vtu")),
            (1e-3, dir.join("d.vtu")),
        ];
        super::super::write_pvd(&pvd, &entries).unwrap();
        assert_eq!(read_pvd(&pvd).unwrap(), entries);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn bad_collections_name_the_line() {
        let p = Path::new("x/s.pvd");
        let head = "<VTKFile type=\"Collection\">\n<Collection>\n";
        let e = parse_pvd(
            &format!("{head}<DataSet timestep=\"a\" file=\"f.vtu\"/>"),
            p,
        );
        assert!(e.unwrap_err().to_string().contains("x/s.pvd:3"));
        let e = parse_pvd(&format!("{head}<DataSet timestep=\"1\"/>"), p).unwrap_err();
        assert!(e.to_string().contains("without file="), "{e}");
        let e = parse_pvd(head, p).unwrap_err();
        assert!(e.to_string().contains("no <DataSet>"), "{e}");
        let two = format!(
            "{head}<DataSet timestep=\"0\" part=\"0\" file=\"a.vtu\"/>\n\
             <DataSet timestep=\"0\" part=\"1\" file=\"b.vtu\"/>"
        );
        assert!(
            parse_pvd(&two, p)
                .unwrap_err()
                .to_string()
                .contains("parts")
        );
        assert!(parse_pvd("x,y\n1,2\n", p).is_err());
        let ok = parse_pvd(&format!("{head}<DataSet file='a.vtu' timestep='2.5'/>"), p).unwrap();
        assert_eq!(ok, vec![(2.5, PathBuf::from("x/a.vtu"))]);
    }
}
