//! A copy of a URDF whose meshes are plain binary STL files on absolute paths, for tools that
//! read neither `package://` URIs nor COLLADA (MuJoCo's URDF import reads STL, OBJ and MSH files
//! by plain path). Feature `std`.
//!
//! [`export_resolved`] writes, into an output folder:
//!
//! - `meshes/STEM.stl`: one binary STL per distinct source mesh file (the path it resolves to by
//!   [`crate::mesh::resolve`]; `STEM_2.stl`, `STEM_3.stl`, ... when two sources share a stem). A
//!   binary STL is copied byte for byte; an ASCII STL, a COLLADA (.dae) or an OBJ file is written
//!   as the triangles `mesh-loader` reads of it (the reader of [`crate::mesh::vertices`], so the
//!   simulator and the exported file see the same vertices), each triangle's normal computed
//!   from its vertices.
//! - the URDF, under its own file name, as the source text byte for byte except the value of
//!   every `filename` attribute of a `<mesh>` element (visual and collision), which becomes the
//!   absolute path of its STL. Nothing else changes: **a mesh's `scale` attribute stays** as it
//!   is, and the STL keeps the source file's units (so the exported URDF means what the source
//!   means to any URDF reader). Commented-out elements are left alone.
//!
//! Every file is written to a temporary file in its folder and renamed into place; the URDF is
//! written last, after every mesh was read and converted, so a URDF in the output folder names
//! only meshes that exist. Any error (a mesh not found or unreadable, a URDF urdf-rs does not
//! parse) leaves the output folder as it was, but for meshes of a previous export.

use std::format;
use std::path::{Path, PathBuf};
use std::string::{String, ToString};
use std::vec::Vec;

use crate::mesh::MeshError;

/// Why a URDF could not be exported.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The URDF could not be read.
    #[error("reading {}: {source}", path.display())]
    Read {
        /// The URDF.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The URDF is not one urdf-rs parses (so no gaitmix tool would read it either).
    #[error("{}: not a URDF: {source}", path.display())]
    Urdf {
        /// The URDF.
        path: PathBuf,
        /// What urdf-rs said.
        source: urdf_rs::UrdfError,
    },
    /// The URDF's XML could not be scanned for its `<mesh>` elements (an unterminated tag,
    /// comment or attribute), or the meshes found differ from the ones urdf-rs reads.
    #[error("{}: {message}", path.display())]
    Xml {
        /// The URDF.
        path: PathBuf,
        /// What is wrong, and where (byte offset).
        message: String,
    },
    /// A mesh file could not be found, or is too large.
    #[error("link `{link}`, {element} mesh `{uri}`: {source}")]
    Mesh {
        /// The link whose `<visual>` or `<collision>` names the mesh.
        link: String,
        /// `visual` or `collision`.
        element: &'static str,
        /// The `filename` as the URDF has it.
        uri: String,
        /// Why.
        #[source]
        source: MeshError,
    },
    /// A mesh file was found but its format reader could not read it.
    #[error("link `{link}`, {element} mesh `{uri}` ({}): {source}", path.display())]
    Parse {
        /// The link whose `<visual>` or `<collision>` names the mesh.
        link: String,
        /// `visual` or `collision`.
        element: &'static str,
        /// The `filename` as the URDF has it.
        uri: String,
        /// The file it resolved to.
        path: PathBuf,
        /// What mesh-loader said.
        source: std::io::Error,
    },
    /// A mesh file was read but has no usable triangles.
    #[error("link `{link}`, {element} mesh `{uri}` ({}): {message}", path.display())]
    Convert {
        /// The link whose `<visual>` or `<collision>` names the mesh.
        link: String,
        /// `visual` or `collision`.
        element: &'static str,
        /// The `filename` as the URDF has it.
        uri: String,
        /// The file it resolved to.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// An output file or folder could not be written.
    #[error("writing {}: {source}", path.display())]
    Write {
        /// The file or folder.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// An output path is not UTF-8, so it cannot be written into the URDF's text.
    #[error("{}: the path is not UTF-8 and cannot be written into a URDF", path.display())]
    NotUtf8 {
        /// The path.
        path: PathBuf,
    },
    /// The exported URDF would overwrite the source URDF.
    #[error("{}: the exported URDF would overwrite the source; choose another output folder", path.display())]
    SameFile {
        /// The source URDF.
        path: PathBuf,
    },
}

/// One `filename` attribute of a `<mesh>` element in the URDF's text.
#[derive(Debug, Clone, PartialEq, Eq)]
struct MeshAttr {
    /// Byte range of the attribute's value, without its quotes.
    value: std::ops::Range<usize>,
    /// The quote character around the value.
    quote: u8,
    /// The value with its character references decoded.
    uri: String,
    /// The enclosing link's name ("?" outside a link).
    link: String,
    /// `visual` or `collision` (or `geometry` outside both).
    element: &'static str,
}

/// Writes into `out_dir` a copy of the URDF at `urdf_path` whose `<mesh filename>`s are
/// absolute paths to binary STL files in `out_dir/meshes/` (see the module docs: the `scale`
/// attributes stay, the STL files keep the source units); returns the written URDF's path
/// (`out_dir` / the URDF's file name). `out_dir` is created if it does not exist.
pub fn export_resolved(urdf_path: &Path, out_dir: &Path) -> Result<PathBuf, ExportError> {
    let text = crate::load::read_text_at_most(urdf_path, crate::load::MAX_URDF_BYTES as u64)
        .map_err(|source| ExportError::Read {
            path: urdf_path.to_path_buf(),
            source,
        })?;
    let robot = urdf_rs::read_from_string(&text).map_err(|source| ExportError::Urdf {
        path: urdf_path.to_path_buf(),
        source,
    })?;
    let attrs = scan_meshes(&text).map_err(|message| ExportError::Xml {
        path: urdf_path.to_path_buf(),
        message,
    })?;
    check_against_urdf_rs(&robot, &attrs).map_err(|message| ExportError::Xml {
        path: urdf_path.to_path_buf(),
        message,
    })?;

    // Read and convert every mesh before anything is written.
    let mut sources: Vec<PathBuf> = Vec::new(); // canonical source paths, in first-use order
    let mut contents: Vec<Vec<u8>> = Vec::new();
    let mut names: Vec<String> = Vec::new(); // output file names
    let mut which: Vec<usize> = Vec::with_capacity(attrs.len()); // attr -> index in sources
    for a in &attrs {
        let found =
            crate::mesh::resolve(&a.uri, urdf_path).map_err(|source| ExportError::Mesh {
                link: a.link.clone(),
                element: a.element,
                uri: a.uri.clone(),
                source,
            })?;
        let canon = std::fs::canonicalize(&found).unwrap_or(found);
        if let Some(i) = sources.iter().position(|s| *s == canon) {
            which.push(i);
            continue;
        }
        let convert_err = |fault: Fault| match fault {
            Fault::Read(source) => ExportError::Parse {
                link: a.link.clone(),
                element: a.element,
                uri: a.uri.clone(),
                path: canon.clone(),
                source,
            },
            Fault::Bad(message) => ExportError::Convert {
                link: a.link.clone(),
                element: a.element,
                uri: a.uri.clone(),
                path: canon.clone(),
                message,
            },
        };
        let bytes = read_limited(&canon).map_err(|source| ExportError::Mesh {
            link: a.link.clone(),
            element: a.element,
            uri: a.uri.clone(),
            source,
        })?;
        let stl = to_binary_stl(bytes, &canon).map_err(convert_err)?;
        let stem = canon
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .filter(|s| !s.is_empty())
            .unwrap_or_else(|| "mesh".to_string());
        let mut name = format!("{stem}.stl");
        let mut k = 2;
        while names.iter().any(|n| n.eq_ignore_ascii_case(&name)) {
            name = format!("{stem}_{k}.stl");
            k += 1;
        }
        which.push(sources.len());
        sources.push(canon);
        contents.push(stl);
        names.push(name);
    }

    // Where everything goes.
    let write_err = |path: &Path| {
        let path = path.to_path_buf();
        move |source| ExportError::Write { path, source }
    };
    std::fs::create_dir_all(out_dir).map_err(write_err(out_dir))?;
    let out_dir = std::fs::canonicalize(out_dir).map_err(write_err(out_dir))?;
    let file_name = urdf_path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_else(|| "robot.urdf".into());
    let out_urdf = out_dir.join(file_name);
    if let Ok(src) = std::fs::canonicalize(urdf_path)
        && std::fs::canonicalize(&out_urdf).is_ok_and(|o| o == src)
    {
        return Err(ExportError::SameFile { path: src });
    }
    let mesh_dir = out_dir.join("meshes");
    let mut out_paths: Vec<String> = Vec::with_capacity(names.len());
    for n in &names {
        let p = mesh_dir.join(n);
        let s = p
            .to_str()
            .ok_or_else(|| ExportError::NotUtf8 { path: p.clone() })?;
        out_paths.push(s.to_string());
    }

    // The new text: only the filename values change.
    let mut out = String::with_capacity(text.len() + attrs.len() * 64);
    let mut at = 0;
    for (a, &i) in attrs.iter().zip(&which) {
        out.push_str(&text[at..a.value.start]);
        out.push_str(&escape_attr(&out_paths[i], a.quote));
        at = a.value.end;
    }
    out.push_str(&text[at..]);

    std::fs::create_dir_all(&mesh_dir).map_err(write_err(&mesh_dir))?;
    for (i, bytes) in contents.iter().enumerate() {
        let p = mesh_dir.join(&names[i]);
        if sources[i] == p {
            continue; // the source is already there
        }
        write_atomic(&p, bytes).map_err(write_err(&p))?;
    }
    write_atomic(&out_urdf, out.as_bytes()).map_err(write_err(&out_urdf))?;
    Ok(out_urdf)
}

/// The file's bytes, at most [`crate::mesh::MAX_MESH_BYTES`].
fn read_limited(path: &Path) -> Result<Vec<u8>, MeshError> {
    let read = |source: std::io::Error| MeshError::Read {
        path: path.to_path_buf(),
        source,
    };
    let len = std::fs::metadata(path).map_err(read)?.len();
    if len > crate::mesh::MAX_MESH_BYTES {
        return Err(MeshError::TooLarge {
            path: path.to_path_buf(),
            len,
        });
    }
    std::fs::read(path).map_err(read)
}

/// True when `bytes` are a binary STL: 80 bytes of header, a triangle count, 50 bytes per
/// triangle, and nothing else (an ASCII STL starts with `solid`, but so may a binary header).
pub fn is_binary_stl(bytes: &[u8]) -> bool {
    if bytes.len() < 84 {
        return false;
    }
    let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
    84 + 50 * n == bytes.len() as u64
}

/// Why [`to_binary_stl`] failed: the reader's error, or what is wrong with the triangles it read.
enum Fault {
    Read(std::io::Error),
    Bad(String),
}

/// A binary STL of the mesh file `bytes` (read from `path`, whose extension names the format):
/// the bytes themselves for a binary STL whose vertices are all finite, else the triangles
/// `mesh-loader` reads.
fn to_binary_stl(bytes: Vec<u8>, path: &Path) -> Result<Vec<u8>, Fault> {
    let loader = mesh_loader::Loader::default().merge_meshes(true);
    let scene = loader.load_from_slice(&bytes, path).map_err(Fault::Read)?;
    let mut triangles: Vec<[[f32; 3]; 3]> = Vec::new();
    for m in &scene.meshes {
        for f in &m.faces {
            let mut t = [[0.0f32; 3]; 3];
            for (k, &i) in f.iter().enumerate() {
                t[k] = *m.vertices.get(i as usize).ok_or_else(|| {
                    Fault::Bad(format!(
                        "a face names vertex {i} of a mesh of {} vertices",
                        m.vertices.len()
                    ))
                })?;
            }
            triangles.push(t);
        }
    }
    if triangles.is_empty() {
        return Err(Fault::Bad("no triangles".into()));
    }
    if triangles.iter().flatten().flatten().any(|v| !v.is_finite()) {
        return Err(Fault::Bad("a vertex is NaN or infinite".into()));
    }
    let is_stl = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("stl"));
    if is_stl && is_binary_stl(&bytes) {
        return Ok(bytes);
    }
    if triangles.len() > u32::MAX as usize {
        return Err(Fault::Bad(format!(
            "{} triangles, more than an STL holds",
            triangles.len()
        )));
    }
    Ok(binary_stl(&triangles))
}

/// A binary STL of `triangles` (counter-clockwise seen from outside): an 80-byte header, the
/// count, and per triangle its unit normal (zero for a degenerate one), its three vertices and
/// a zero attribute count, all little-endian.
pub fn binary_stl(triangles: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut out = Vec::with_capacity(84 + 50 * triangles.len());
    let mut header = [b' '; 80];
    let tag = b"binary STL written by gaitmix";
    header[..tag.len()].copy_from_slice(tag);
    out.extend_from_slice(&header);
    out.extend_from_slice(&(triangles.len() as u32).to_le_bytes());
    for t in triangles {
        let [a, b, c] = t.map(|v| v.map(f64::from));
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let w = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let n = [
            u[1] * w[2] - u[2] * w[1],
            u[2] * w[0] - u[0] * w[2],
            u[0] * w[1] - u[1] * w[0],
        ];
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        let n = if len > 0.0 && len.is_finite() {
            n.map(|x| (x / len) as f32)
        } else {
            [0.0; 3]
        };
        for v in [n, t[0], t[1], t[2]] {
            for x in v {
                out.extend_from_slice(&x.to_le_bytes());
            }
        }
        out.extend_from_slice(&0u16.to_le_bytes());
    }
    out
}

/// Writes `bytes` to a temporary file beside `path`, then renames it to `path`.
fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write as _;
    let dir = path.parent().unwrap_or(Path::new("."));
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    // Unique in the process too (two threads may export into one folder).
    static NEXT: core::sync::atomic::AtomicU64 = core::sync::atomic::AtomicU64::new(0);
    let k = NEXT.fetch_add(1, core::sync::atomic::Ordering::Relaxed);
    let tmp = dir.join(format!(".{name}.{}.{k}.tmp", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// `s` as an XML attribute value between `quote`s.
fn escape_attr(s: &str, quote: u8) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '"' if quote == b'"' => out.push_str("&quot;"),
            '\'' if quote == b'\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// An attribute value with its character references (`&amp;`, `&#38;`, `&#x26;`, ...) decoded.
fn unescape(s: &str) -> Result<String, String> {
    let mut out = String::with_capacity(s.len());
    let mut rest = s;
    while let Some(i) = rest.find('&') {
        out.push_str(&rest[..i]);
        let after = &rest[i + 1..];
        let end = after
            .find(';')
            .ok_or_else(|| format!("unterminated character reference in `{s}`"))?;
        let name = &after[..end];
        let c = match name {
            "amp" => '&',
            "lt" => '<',
            "gt" => '>',
            "quot" => '"',
            "apos" => '\'',
            _ => {
                let code = if let Some(h) = name.strip_prefix("#x") {
                    u32::from_str_radix(h, 16).ok()
                } else if let Some(d) = name.strip_prefix('#') {
                    d.parse().ok()
                } else {
                    None
                };
                code.and_then(char::from_u32)
                    .ok_or_else(|| format!("unknown character reference `&{name};` in `{s}`"))?
            }
        };
        out.push(c);
        rest = &after[end + 1..];
    }
    out.push_str(rest);
    Ok(out)
}

/// Every `filename` attribute of a `<mesh>` start tag in `text`, in document order, skipping
/// comments, CDATA sections, processing instructions and declarations; with the link and the
/// `<visual>`/`<collision>` each is in.
fn scan_meshes(text: &str) -> Result<Vec<MeshAttr>, String> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut link = String::from("?");
    let mut element: &'static str = "geometry";
    let mut i = 0;
    let find = |from: usize, pat: &str| text[from..].find(pat).map(|k| from + k);
    while let Some(lt) = find(i, "<") {
        let rest = &text[lt..];
        let skip_to = |end: &str, what: &str| {
            find(lt, end)
                .map(|k| k + end.len())
                .ok_or_else(|| format!("byte {lt}: unterminated {what}"))
        };
        if rest.starts_with("<!--") {
            i = skip_to("-->", "comment")?;
            continue;
        }
        if rest.starts_with("<![CDATA[") {
            i = skip_to("]]>", "CDATA section")?;
            continue;
        }
        if rest.starts_with("<?") {
            i = skip_to("?>", "processing instruction")?;
            continue;
        }
        if rest.starts_with("<!") || rest.starts_with("</") {
            i = skip_to(">", "tag")?;
            if rest.starts_with("</visual") || rest.starts_with("</collision") {
                element = "geometry";
            }
            continue;
        }
        // A start tag: its name, then attributes up to `>` (quoted values may hold `>`).
        let name_end = lt
            + 1
            + rest[1..]
                .find(|c: char| c.is_ascii_whitespace() || c == '/' || c == '>')
                .ok_or_else(|| format!("byte {lt}: unterminated tag"))?;
        let tag = &text[lt + 1..name_end];
        let mut j = name_end;
        let mut attrs: Vec<(&str, std::ops::Range<usize>, u8)> = Vec::new();
        loop {
            while j < b.len() && b[j].is_ascii_whitespace() {
                j += 1;
            }
            if j >= b.len() {
                return Err(format!("byte {lt}: unterminated tag <{tag}"));
            }
            if b[j] == b'>' {
                j += 1;
                break;
            }
            if b[j] == b'/' {
                j += 1;
                continue;
            }
            let an_start = j;
            while j < b.len() && !(b[j].is_ascii_whitespace() || b[j] == b'=' || b[j] == b'>') {
                j += 1;
            }
            let an = &text[an_start..j];
            while j < b.len() && b[j].is_ascii_whitespace() {
                j += 1;
            }
            if j >= b.len() || b[j] != b'=' {
                return Err(format!(
                    "byte {an_start}: attribute `{an}` of <{tag}> has no value"
                ));
            }
            j += 1;
            while j < b.len() && b[j].is_ascii_whitespace() {
                j += 1;
            }
            let q = *b
                .get(j)
                .ok_or_else(|| format!("byte {lt}: unterminated tag <{tag}"))?;
            if q != b'"' && q != b'\'' {
                return Err(format!(
                    "byte {j}: the value of `{an}` of <{tag}> is not quoted"
                ));
            }
            let v_start = j + 1;
            let v_end = b[v_start..]
                .iter()
                .position(|&c| c == q)
                .map(|k| v_start + k)
                .ok_or_else(|| format!("byte {j}: unterminated value of `{an}` of <{tag}>"))?;
            attrs.push((an, v_start..v_end, q));
            j = v_end + 1;
        }
        let value = |name: &str| attrs.iter().find(|a| a.0 == name);
        match tag {
            "link" => {
                link = match value("name") {
                    Some((_, r, _)) => unescape(&text[r.clone()])?,
                    None => "?".to_string(),
                };
                element = "geometry";
            }
            "visual" => element = "visual",
            "collision" => element = "collision",
            "mesh" => {
                let (_, r, q) = value("filename").ok_or_else(|| {
                    format!("byte {lt}: a <mesh> of link `{link}` has no filename")
                })?;
                out.push(MeshAttr {
                    value: r.clone(),
                    quote: *q,
                    uri: unescape(&text[r.clone()])?,
                    link: link.clone(),
                    element,
                });
            }
            _ => {}
        }
        i = j;
    }
    Ok(out)
}

/// Checks that the scanned meshes are the ones urdf-rs reads (the same filenames, as many
/// times), so that the text edit cannot miss a mesh or touch something that is not one.
fn check_against_urdf_rs(robot: &urdf_rs::Robot, attrs: &[MeshAttr]) -> Result<(), String> {
    let mut want: Vec<&str> = Vec::new();
    for l in &robot.links {
        let geoms = l
            .visual
            .iter()
            .map(|v| &v.geometry)
            .chain(l.collision.iter().map(|c| &c.geometry));
        for g in geoms {
            if let urdf_rs::Geometry::Mesh { filename, .. } = g {
                want.push(filename);
            }
        }
    }
    let mut got: Vec<&str> = attrs.iter().map(|a| a.uri.as_str()).collect();
    want.sort_unstable();
    got.sort_unstable();
    if want != got {
        return Err(format!(
            "the <mesh> elements found in the text ({}) are not the ones urdf-rs reads ({})",
            got.len(),
            want.len()
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scans_single_and_double_quotes_and_skips_comments() {
        let t = "<robot name='r'><link name=\"a&amp;b\"><!-- <mesh filename=\"x\"/> -->\
                 <visual><geometry><mesh scale=\"1 1 1\"\n filename = 'p&amp;q.stl'/></geometry></visual>\
                 <collision><geometry><mesh filename=\"c.dae\"></mesh></geometry></collision></link></robot>";
        let a = scan_meshes(t).unwrap();
        assert_eq!(a.len(), 2);
        assert_eq!(
            (a[0].uri.as_str(), a[0].link.as_str(), a[0].element),
            ("p&q.stl", "a&b", "visual")
        );
        assert_eq!(&t[a[0].value.clone()], "p&amp;q.stl");
        assert_eq!(a[0].quote, b'\'');
        assert_eq!((a[1].uri.as_str(), a[1].element), ("c.dae", "collision"));
    }

    #[test]
    fn binary_stl_layout() {
        let s = binary_stl(&[[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]]);
        assert_eq!(s.len(), 84 + 50);
        assert!(is_binary_stl(&s));
        assert_eq!(u32::from_le_bytes(s[80..84].try_into().unwrap()), 1);
        let f = |k: usize| f32::from_le_bytes(s[84 + 4 * k..88 + 4 * k].try_into().unwrap());
        assert_eq!([f(0), f(1), f(2)], [0.0, 0.0, 1.0]);
        assert_eq!([f(6), f(7), f(8)], [1.0, 0.0, 0.0]);
    }
}
