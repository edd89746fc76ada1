//! The FMU's `resources/` folder: one file, written by fmu_build and read by
//! fmi2Instantiate, that says which planet count and ports (and so which
//! variable table and GUID) the archive was made for: every FMU carries the
//! same binaries. An FMU whose resources are
//! missing, unreadable or from another build is refused at instantiation
//! with a message naming the file and what is wrong, instead of running
//! with a planet count it guessed.
//!
//! The in-process Rust API ([`super::Instance::new`]) takes the variant
//! directly and reads no resources.

use std::path::PathBuf;

use super::model_description::guid;
use super::variables::{Ports, Variant};

/// The file's name inside `resources/`.
pub const RESOURCES_FILE: &str = "build.txt";

/// The file's text for the FMU `variant`: the planet count, the ports and
/// the GUID of this binary's model description for them.
pub fn resources_text(variant: impl Into<Variant>) -> String {
    let variant = variant.into();
    format!(
        "# Written by fmu_build; fmi2Instantiate checks these lines against its binary.\nplanet.count = {}\nports = {}\nguid = {}\n",
        variant.planets,
        variant.ports.name(),
        guid(variant)
    )
}

/// The variant (planet count and ports) an FMU's resources were made for,
/// checked against this binary, from fmi2Instantiate's
/// `fmuResourceLocation` (a `file:` URI); or the reason the instance cannot
/// be made.
pub fn variant_from_resources(location: Option<&str>) -> Result<Variant, String> {
    let what = "fmi2Instantiate: fmuResourceLocation";
    let uri = match location {
        None => return Err(format!("{what} is NULL: this FMU needs its resources folder (resources/{RESOURCES_FILE}: planet count and GUID of the build)")),
        Some("") => return Err(format!("{what} is empty: this FMU needs its resources folder (resources/{RESOURCES_FILE}: planet count and GUID of the build)")),
        Some(u) => u,
    };
    let dir = path_of_uri(uri)
        .ok_or_else(|| format!("{what} = \"{uri}\" is not a file: URI of a local folder"))?;
    let file = dir.join(RESOURCES_FILE);
    let text = read_small(&file).map_err(|e| {
        format!(
            "fmi2Instantiate: cannot read {} ({e}): the FMU's resources are missing or incomplete (fmuResourceLocation = \"{uri}\")",
            file.display()
        )
    })?;
    let bad = |why: String| format!("fmi2Instantiate: {}: {why}", file.display());
    let field = |key: &str| {
        text.lines()
            .filter_map(|l| l.split_once('='))
            .find(|(k, _)| k.trim() == key)
            .map(|(_, v)| v.trim().to_string())
            .ok_or_else(|| {
                bad(format!(
                    "no `{key} = ...` line (not written by this FMU's build)"
                ))
            })
    };
    let count = field("planet.count")?;
    let planets: usize = count
        .parse()
        .ok()
        .filter(|n| (1..=12).contains(n))
        .ok_or_else(|| {
            bad(format!(
                "planet.count = {count} is not a planet count from 1 to 12"
            ))
        })?;
    let named = field("ports")?;
    let ports = Ports::from_name(&named).ok_or_else(|| {
        let known: Vec<&str> = Ports::NAMES.iter().map(|(_, n)| *n).collect();
        bad(format!(
            "ports = {named} is not one of {}",
            known.join(", ")
        ))
    })?;
    let variant = Variant { planets, ports };
    let recorded = field("guid")?;
    let expected = guid(variant);
    if recorded != expected {
        return Err(bad(format!(
            "written for GUID {recorded}, but this binary's GUID for {planets} planets and {} ports is {expected}: the resources come from another build of the FMU",
            ports.name()
        )));
    }
    Ok(variant)
}

/// A small text file, read with plain open and read calls: `fs::read_to_string`
/// asks for the file's size first, through std's statx probe, whose cached
/// answer (a relaxed atomic shared by all threads) helgrind reports as a race
/// between instances made on two threads at once.
fn read_small(path: &std::path::Path) -> std::io::Result<String> {
    use std::io::Read;
    let mut file = std::fs::File::open(path)?;
    let (mut text, mut buf) = (Vec::new(), [0u8; 1024]);
    loop {
        let n = file.read(&mut buf)?;
        if n == 0 {
            break;
        }
        text.extend_from_slice(&buf[..n]);
        if text.len() > 64 * 1024 {
            return Err(std::io::Error::other("larger than 64 KiB"));
        }
    }
    String::from_utf8(text).map_err(|_| std::io::Error::other("not UTF-8 text"))
}

/// The local path of a `file:` URI (`file:///p`, `file://localhost/p`,
/// `file:/p`), percent-decoded; `None` for other schemes and hosts.
fn path_of_uri(uri: &str) -> Option<PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let path = if let Some(after) = rest.strip_prefix("//") {
        // An authority: empty or localhost.
        let slash = after.find('/')?;
        let host = &after[..slash];
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return None;
        }
        &after[slash..]
    } else {
        rest
    };
    let decoded = percent_decode(path)?;
    // file:///C:/dir on Windows.
    let decoded = match decoded.as_bytes() {
        [b'/', drive, b':', ..] if cfg!(windows) && drive.is_ascii_alphabetic() => {
            decoded[1..].to_string()
        }
        _ => decoded,
    };
    (!decoded.is_empty()).then(|| PathBuf::from(decoded))
}

/// Percent-decoding; `None` for a malformed escape or a non-UTF-8 result.
fn percent_decode(s: &str) -> Option<String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = s.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uris_map_to_paths() {
        for uri in [
            "file:///a/b%20c/resources",
            "file://localhost/a/b%20c/resources",
            "file:/a/b%20c/resources",
        ] {
            assert_eq!(
                path_of_uri(uri),
                Some(PathBuf::from("/a/b c/resources")),
                "{uri}"
            );
        }
        for uri in [
            "http://x/a",
            "file://elsewhere/a",
            "/a/b",
            "file:///a%zz",
            "file:///a%4",
        ] {
            assert_eq!(path_of_uri(uri), None, "{uri}");
        }
    }

    #[test]
    fn resources_name_their_problem() {
        let err = |loc: Option<&str>| variant_from_resources(loc).unwrap_err();
        assert!(
            err(None).contains("fmuResourceLocation is NULL"),
            "{}",
            err(None)
        );
        assert!(err(Some("")).contains("is empty"));
        assert!(err(Some("http://x/r")).contains("not a file: URI"));
        let dir = std::env::temp_dir().join(format!("pgbx-resources-unit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let uri = format!("file://{}", dir.display());
        let missing = err(Some(&uri));
        assert!(
            missing.contains(RESOURCES_FILE) && missing.contains("missing"),
            "{missing}"
        );
        let file = dir.join(RESOURCES_FILE);
        std::fs::write(&file, resources_text(4)).unwrap();
        assert_eq!(variant_from_resources(Some(&uri)), Ok(Variant::from(4)));
        let torque = Variant {
            planets: 5,
            ports: Ports::Torque,
        };
        std::fs::write(&file, resources_text(torque)).unwrap();
        assert_eq!(variant_from_resources(Some(&uri)), Ok(torque));
        std::fs::write(&file, resources_text(4).replace("prescribed", "torque")).unwrap();
        assert!(err(Some(&uri)).contains("another build"));
        std::fs::write(&file, resources_text(4).replace("prescribed", "torques")).unwrap();
        assert!(err(Some(&uri)).contains("ports = torques is not one of prescribed, torque, speed"));
        std::fs::write(&file, resources_text(3).replace(&guid(3), &guid(4))).unwrap();
        let foreign = err(Some(&uri));
        assert!(foreign.contains("another build"), "{foreign}");
        std::fs::write(&file, "3\n").unwrap();
        assert!(err(Some(&uri)).contains("no `planet.count = ...` line"));
        std::fs::write(&file, "planet.count = 40\nguid = x\n").unwrap();
        assert!(err(Some(&uri)).contains("planet.count = 40 is not"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
