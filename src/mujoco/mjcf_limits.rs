//! What an MJCF document may ask of MuJoCo's compiler, checked before `mj_loadXML` sees it.
//!
//! MuJoCo allocates what `<size>` asks for (`nuser_body="100000000"` takes gigabytes before the
//! compiler refuses it), its compile time grows with the square of the number of bodies and geoms
//! (16 000 bodies: 3.4 s; 64 000 geoms: 21 s on this tool's reference machine), and it opens
//! `<include>`d files and assets (meshes, height fields, textures, skins) without asking what
//! they are (a named pipe blocks it for good). The document and every file it includes are read
//! here, bounded, and parsed, and each of these is refused with the element and attribute that
//! asks for it. What is left to MuJoCo: a document this parser cannot read (MuJoCo reports its own
//! error for it), an asset's contents (a mesh of many vertices), and files that are missing.

use std::path::{Path, PathBuf};

/// Largest model file loaded, bytes (a model and the files it includes, together).
pub const MAX_MODEL_BYTES: u64 = 16 << 20;

/// Most elements a model (its document and what it includes) may hold: compile time grows with
/// their square, to about 2 s at this bound.
pub const MAX_ELEMENTS: usize = 20_000;

/// Most `<include>`d files.
const MAX_INCLUDES: usize = 100;

/// Largest asset file (mesh, height field, texture, skin), bytes.
pub const MAX_ASSET_BYTES: u64 = 256 << 20;

/// The `<size>` attributes that make MuJoCo allocate, and the largest value allowed. The
/// `nuser_*` arrays are per element (8 bytes each); `nstack` is in 8-byte numbers (MuJoCo 2.x);
/// `memory` (MuJoCo 3 and later) is in bytes, with an optional K, M, G suffix.
const SIZE_LIMITS: [(&str, u64); 14] = [
    ("nuser_body", 1000),
    ("nuser_jnt", 1000),
    ("nuser_geom", 1000),
    ("nuser_site", 1000),
    ("nuser_cam", 1000),
    ("nuser_tendon", 1000),
    ("nuser_actuator", 1000),
    ("nuser_sensor", 1000),
    ("nkey", 10_000),
    ("nuserdata", 10_000_000),
    ("nstack", 125_000_000),
    ("njmax", 100_000),
    ("nconmax", 100_000),
    ("memory", 1 << 30),
];

/// Why a document was refused before MuJoCo read it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Refusal {
    /// The file that holds the element (the model or a file it includes).
    pub file: PathBuf,
    /// What was asked for and what is allowed.
    pub what: String,
}

/// Checks the model at `path` (a regular file of at most [`MAX_MODEL_BYTES`]) and what it
/// includes. `Ok` also when a document cannot be parsed here: MuJoCo then says why.
///
/// # Errors
/// The document or an included file is not a regular file, is too large, holds too many
/// elements or an out-of-bounds `<size>`; an asset that exists is not a regular file or too large.
pub fn check_file(path: &Path) -> Result<(), Refusal> {
    let base = path.parent().map_or_else(PathBuf::new, Path::to_path_buf);
    let mut scan = Scan {
        base,
        elements: 0,
        includes: 0,
        bytes: 0,
        dirs: AssetDirs::default(),
        assets: Vec::new(),
    };
    scan.file(path)?;
    scan.check_assets()
}

/// Checks a document held in memory (no includes or assets are read: a document given as text
/// reaches MuJoCo through its virtual file system, which holds only it).
///
/// # Errors
/// As [`check_file`], for the document's own elements.
pub fn check_text(name: &Path, text: &str) -> Result<(), Refusal> {
    let mut scan = Scan {
        base: PathBuf::new(),
        elements: 0,
        includes: MAX_INCLUDES,
        bytes: 0,
        dirs: AssetDirs::default(),
        assets: Vec::new(),
    };
    scan.text(name, text)
}

#[derive(Default)]
struct AssetDirs {
    mesh: Option<String>,
    texture: Option<String>,
    asset: Option<String>,
}

struct Scan {
    /// The main document's folder: relative includes and asset folders start there.
    base: PathBuf,
    elements: usize,
    includes: usize,
    bytes: u64,
    dirs: AssetDirs,
    /// (the file naming it, the element, the file name as written).
    assets: Vec<(PathBuf, String, String)>,
}

impl Scan {
    fn file(&mut self, path: &Path) -> Result<(), Refusal> {
        let refuse = |what: String| Refusal {
            file: path.to_path_buf(),
            what,
        };
        let left = MAX_MODEL_BYTES.saturating_sub(self.bytes);
        let bytes = match crate::files::read_bounded(path, left, "a model file") {
            Ok(bytes) => bytes,
            // Missing or unreadable: MuJoCo names it (for an include, with the including line).
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
            Err(e) if e.kind() == std::io::ErrorKind::InvalidData => {
                return Err(refuse(format!(
                    "{e} (a model and the files it includes hold at most {} MiB together)",
                    MAX_MODEL_BYTES >> 20
                )))
            }
            Err(e) => return Err(refuse(e.to_string())),
        };
        self.bytes += bytes.len() as u64;
        match std::str::from_utf8(&bytes) {
            Ok(text) => self.text(path, text),
            Err(_) => Ok(()),
        }
    }

    fn text(&mut self, file: &Path, text: &str) -> Result<(), Refusal> {
        let refuse = |what: String| Refusal {
            file: file.to_path_buf(),
            what,
        };
        let Ok(doc) = roxmltree::Document::parse(text) else {
            return Ok(());
        };
        for node in doc.descendants().filter(roxmltree::Node::is_element) {
            self.elements += 1;
            if self.elements > MAX_ELEMENTS {
                return Err(refuse(format!(
                    "more than {MAX_ELEMENTS} elements (MuJoCo's compile time grows with the \
                     square of their number)"
                )));
            }
            // Only on a refusal: the position is found by counting lines from the start.
            let line = || doc.text_pos_at(node.range().start).row;
            match node.tag_name().name() {
                "size" => {
                    if let Some(what) = size_refusal(&node) {
                        return Err(refuse(format!("line {}: {what}", line())));
                    }
                }
                "compiler" => {
                    let dir = |key: &str| node.attribute(key).map(str::to_string);
                    self.dirs.mesh = dir("meshdir").or(self.dirs.mesh.take());
                    self.dirs.texture = dir("texturedir").or(self.dirs.texture.take());
                    self.dirs.asset = dir("assetdir").or(self.dirs.asset.take());
                }
                "include" => {
                    let Some(name) = node.attribute("file") else {
                        continue;
                    };
                    self.includes += 1;
                    if self.includes > MAX_INCLUDES {
                        return Err(refuse(format!(
                            "line {}: more than {MAX_INCLUDES} <include> elements",
                            line()
                        )));
                    }
                    let path = self.base.join(name);
                    self.file(&path)?;
                }
                tag @ ("mesh" | "hfield" | "texture" | "skin") => {
                    for key in [
                        "file",
                        "fileright",
                        "fileleft",
                        "fileup",
                        "filedown",
                        "filefront",
                        "fileback",
                    ] {
                        if let Some(name) = node.attribute(key) {
                            self.assets.push((
                                file.to_path_buf(),
                                tag.to_string(),
                                name.to_string(),
                            ));
                        }
                    }
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// Every asset file that exists where MuJoCo looks for it is a regular file of bounded size.
    fn check_assets(&self) -> Result<(), Refusal> {
        for (file, tag, name) in &self.assets {
            let dir = match tag.as_str() {
                "mesh" | "skin" => self.dirs.mesh.as_ref().or(self.dirs.asset.as_ref()),
                _ => self.dirs.texture.as_ref().or(self.dirs.asset.as_ref()),
            };
            let path = match dir {
                Some(dir) if !Path::new(name).is_absolute() => self.base.join(dir).join(name),
                _ => self.base.join(name),
            };
            let kind = match std::fs::metadata(&path) {
                Err(_) => continue,
                Ok(m) if m.is_file() && m.len() <= MAX_ASSET_BYTES => continue,
                Ok(m) if m.is_file() => format!(
                    "{} MiB, more than the {} MiB an asset may be",
                    m.len() >> 20,
                    MAX_ASSET_BYTES >> 20
                ),
                Ok(m) => crate::files::kind_of(m.file_type()).to_string(),
            };
            return Err(Refusal {
                file: file.clone(),
                what: format!(
                    "<{tag}> file {}: {kind}, expected a regular file",
                    short(&path.display().to_string())
                ),
            });
        }
        Ok(())
    }
}

/// What of `<size>`'s allocating attributes is outside [`SIZE_LIMITS`], if any (values that are
/// not numbers are left to MuJoCo, which refuses them).
fn size_refusal(node: &roxmltree::Node<'_, '_>) -> Option<String> {
    for (key, limit) in SIZE_LIMITS {
        let Some(text) = node.attribute(key) else {
            continue;
        };
        let Some(value) = parse_count(text.trim(), key == "memory") else {
            continue;
        };
        if value > limit as f64 {
            return Some(format!(
                "<size {key}=\"{}\">: more than the {limit} this tool lets MuJoCo allocate \
                 for it",
                short(text)
            ));
        }
    }
    None
}

/// A count as MuJoCo reads it: an integer (negative = automatic), and for `memory` an optional
/// K, M, G, T, P or E suffix (powers of 1024). As f64, so that huge values compare.
fn parse_count(text: &str, suffixed: bool) -> Option<f64> {
    let (digits, scale) = match text.chars().last() {
        Some(c) if suffixed && c.is_ascii_alphabetic() => {
            let power = "KMGTPE".find(c.to_ascii_uppercase())? + 1;
            (&text[..text.len() - 1], 1024f64.powi(power as i32))
        }
        _ => (text, 1.0),
    };
    let value: f64 = digits.trim().parse().ok()?;
    value.is_finite().then_some(value * scale)
}

/// At most 60 characters of what the user wrote.
fn short(text: &str) -> String {
    match text.char_indices().nth(60) {
        Some((at, _)) => format!("{}…", &text[..at]),
        None => text.to_string(),
    }
}
