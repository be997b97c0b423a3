//! Checks a library file before the dynamic loader maps it.
//!
//! The loader maps every loadable segment of an ELF file as its program headers
//! describe it, and a page of a mapping that lies beyond the end of the file raises
//! SIGBUS when it is touched: a library cut short (an interrupted copy or download)
//! would kill the process that opens it instead of failing to open. Reading the ELF
//! header and program headers first, and refusing a file shorter than any of its
//! segments, turns that into an error. Files in other formats are left to the loader.
//!
//! The libraries it needs are mapped the same way, so those the loader would take
//! from the library's own search path (its `DT_RUNPATH` or `DT_RPATH`, with `$ORIGIN`,
//! and its own folder), libtorch beside the GC plugin for one, are checked too, and
//! theirs in turn. Libraries of the system's own folders are left to the system.

use std::{
    collections::HashSet,
    io::{Read, Seek, SeekFrom},
    path::{Path, PathBuf},
};

use object::{
    elf::{FileHeader64, PT_DYNAMIC, PT_LOAD},
    read::elf::{FileHeader, ProgramHeader},
    Endianness,
};

use crate::{Error, Result};

/// How much of the file's start is read to find its program headers: linkers put them
/// right after the ELF header, within the first page.
const HEAD_BYTES: u64 = 1 << 20;

/// The ELF magic number.
const ELF_MAGIC: &[u8; 4] = b"\x7fELF";

/// The identification byte (at offset 4) of a 64-bit ELF file.
const ELF_CLASS_64: u8 = 2;

/// The dynamic section's tags read (the ELF specification's numbers).
const DT_NULL: u64 = 0;
const DT_NEEDED: u64 = 1;
const DT_STRTAB: u64 = 5;
const DT_STRSZ: u64 = 10;
const DT_RPATH: u64 = 15;
const DT_RUNPATH: u64 = 29;

/// The most libraries one check follows, dependencies of dependencies included.
const MAX_CHECKED: usize = 256;

/// The largest dynamic section or string table read.
const MAX_DYNAMIC_BYTES: u64 = 16 << 20;

/// Refuses an ELF file whose loadable segments reach beyond its end, or whose headers
/// cannot be read, and one that needs such a library from its own search path.
pub fn check_library_file(path: &Path) -> Result<()> {
    let mut checked = HashSet::new();
    check_with_dependencies(path, &mut checked).map(drop)
}

/// Checks `path` and, once each, the libraries it needs from its own search path.
fn check_with_dependencies(path: &Path, checked: &mut HashSet<PathBuf>) -> Result<()> {
    let key = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
    if !checked.insert(key) || checked.len() > MAX_CHECKED {
        return Ok(());
    }
    let Some(head) = check_one(path)? else {
        return Ok(());
    };
    for needed in dependencies(path, &head) {
        check_with_dependencies(&needed, checked).map_err(|e| {
            Error::new(format!(
                "{} needs {}: {}",
                path.display(),
                needed.display(),
                e.message()
            ))
        })?;
    }
    Ok(())
}

/// Checks one file's segments; returns its first bytes if it is a 64-bit ELF file.
fn check_one(path: &Path) -> Result<Option<Vec<u8>>> {
    let shown = path.display();
    let file = std::fs::File::open(path).map_err(|e| {
        Error::new(format!(
            "cannot load {shown} ({e}): give the path of a plugin library"
        ))
    })?;
    let size = file
        .metadata()
        .map_err(|e| Error::new(format!("cannot read {shown}: {e}")))?
        .len();
    let mut head = Vec::new();
    file.take(HEAD_BYTES)
        .read_to_end(&mut head)
        .map_err(|e| Error::new(format!("cannot read {shown}: {e}")))?;
    if !head.starts_with(ELF_MAGIC) || head.get(4) != Some(&ELF_CLASS_64) {
        return Ok(None);
    }
    let truncated = |what: String| {
        Error::new(format!(
            "{shown} is a damaged library ({what}): copy or build it again"
        ))
    };
    match loadable_end(&head) {
        Ok(end) if end <= size => Ok(Some(head)),
        Ok(end) => Err(truncated(format!(
            "{size} bytes long, but a loadable segment ends at byte {end}"
        ))),
        Err(why) => Err(truncated(why)),
    }
}

/// The libraries (`DT_NEEDED`) of the ELF file at `path`, whose first bytes are
/// `head`, that its own search path finds: each directory of its `DT_RUNPATH` (or
/// `DT_RPATH`), `$ORIGIN` read as its folder, then its folder. A name found in none
/// is the system's, and left out; so is everything of a file whose dynamic section
/// cannot be read (the loader reports that itself).
fn dependencies(path: &Path, head: &[u8]) -> Vec<PathBuf> {
    let origin = path.parent().unwrap_or(Path::new("."));
    let Some(dynamic) = dynamic_strings(path, head) else {
        return Vec::new();
    };
    let mut dirs: Vec<PathBuf> = (dynamic.runpath.split(':'))
        .filter(|d| !d.is_empty())
        .map(|d| {
            let origin = origin.to_string_lossy();
            PathBuf::from(d.replace("${ORIGIN}", &origin).replace("$ORIGIN", &origin))
        })
        .collect();
    dirs.push(origin.to_path_buf());
    (dynamic.needed.iter())
        .filter(|name| !name.contains('/'))
        .filter_map(|name| dirs.iter().map(|d| d.join(name)).find(|p| p.is_file()))
        .collect()
}

/// What the dynamic section names: the libraries needed and the search path.
struct DynamicStrings {
    needed: Vec<String>,
    runpath: String,
}

/// Reads the dynamic section of a little-endian 64-bit ELF file and the strings it
/// points at; `None` where any part of it cannot be read.
fn dynamic_strings(path: &Path, head: &[u8]) -> Option<DynamicStrings> {
    let header = FileHeader64::<Endianness>::parse(head).ok()?;
    let endian = header.endian().ok()?;
    if endian != Endianness::Little {
        return None;
    }
    let segments = header.program_headers(endian, head).ok()?;
    let dynamic = segments.iter().find(|s| s.p_type(endian) == PT_DYNAMIC)?;
    let mut file = std::fs::File::open(path).ok()?;
    let mut read = |offset: u64, size: u64| -> Option<Vec<u8>> {
        if size > MAX_DYNAMIC_BYTES {
            return None;
        }
        file.seek(SeekFrom::Start(offset)).ok()?;
        let mut bytes = vec![0; size as usize];
        file.read_exact(&mut bytes).ok()?;
        Some(bytes)
    };
    let entries = read(dynamic.p_offset(endian), dynamic.p_filesz(endian))?;
    let (mut needed, mut runpath, mut rpath) = (Vec::new(), None, None);
    let (mut strtab, mut strsz) = (None, None);
    for entry in entries.chunks_exact(16) {
        let tag = u64::from_le_bytes(entry[..8].try_into().ok()?);
        let value = u64::from_le_bytes(entry[8..].try_into().ok()?);
        match tag {
            DT_NULL => break,
            DT_NEEDED => needed.push(value),
            DT_RUNPATH => runpath = Some(value),
            DT_RPATH => rpath = Some(value),
            DT_STRTAB => strtab = Some(value),
            DT_STRSZ => strsz = Some(value),
            _ => {}
        }
    }
    // The string table's address, as a place in the file.
    let address = strtab?;
    let offset = segments.iter().find_map(|s| {
        let start = s.p_vaddr(endian);
        let inside =
            s.p_type(endian) == PT_LOAD && address >= start && address - start < s.p_filesz(endian);
        inside.then(|| address - start + s.p_offset(endian))
    })?;
    let strings = read(offset, strsz?)?;
    let string = |at: u64| -> Option<String> {
        let rest = strings.get(usize::try_from(at).ok()?..)?;
        let end = rest.iter().position(|&b| b == 0)?;
        String::from_utf8(rest[..end].to_vec()).ok()
    };
    Some(DynamicStrings {
        needed: needed.into_iter().filter_map(string).collect(),
        runpath: runpath.or(rpath).and_then(string).unwrap_or_default(),
    })
}

/// Where the last loadable segment of the 64-bit ELF file starting with `head` ends.
fn loadable_end(head: &[u8]) -> std::result::Result<u64, String> {
    let header = FileHeader64::<Endianness>::parse(head)
        .map_err(|e| format!("its ELF header is unreadable: {e}"))?;
    let endian = header
        .endian()
        .map_err(|e| format!("its ELF header is unreadable: {e}"))?;
    let segments = header
        .program_headers(endian, head)
        .map_err(|e| format!("its program headers are unreadable: {e}"))?;
    let mut last = 0u64;
    for segment in segments.iter().filter(|s| s.p_type(endian) == PT_LOAD) {
        let end = (segment.p_offset(endian))
            .checked_add(segment.p_filesz(endian))
            .ok_or("a loadable segment ends beyond 2^64 bytes")?;
        last = last.max(end);
    }
    Ok(last)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// This test binary: an ELF file whose segments all lie within it.
    fn own_executable() -> Vec<u8> {
        std::fs::read(std::env::current_exe().unwrap()).unwrap()
    }

    #[test]
    fn a_whole_elf_file_passes_and_a_truncated_one_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let bytes = own_executable();
        let end = loadable_end(&bytes).unwrap() as usize;
        assert!(end > 4096 && end <= bytes.len());
        let whole = dir.path().join("whole");
        std::fs::write(&whole, &bytes[..end]).unwrap();
        check_library_file(&whole).unwrap();
        let cut = dir.path().join("cut");
        std::fs::write(&cut, &bytes[..end - 1]).unwrap();
        let message = check_library_file(&cut).unwrap_err().to_string();
        assert!(message.contains("is a damaged library"), "{message}");
        assert!(
            message.contains(&format!(
                "{} bytes long, but a loadable segment ends at byte {end}",
                end - 1
            )),
            "{message}"
        );
        let header_only = dir.path().join("header");
        std::fs::write(&header_only, &bytes[..40]).unwrap();
        let message = check_library_file(&header_only).unwrap_err().to_string();
        assert!(message.contains("ELF header is unreadable"), "{message}");
    }

    #[test]
    fn a_damaged_library_beside_the_file_that_needs_it_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let bytes = own_executable();
        let program = dir.path().join("program");
        std::fs::write(&program, &bytes).unwrap();
        let needed = dynamic_strings(&program, &bytes).unwrap().needed;
        let name = needed.first().expect("the test binary needs the C library");
        // Found in its own folder, the library would be mapped from there: whole, it
        // passes; cut short, the program is refused and the library named.
        let beside = dir.path().join(name);
        std::fs::write(&beside, &bytes).unwrap();
        check_library_file(&program).unwrap();
        let end = loadable_end(&bytes).unwrap() as usize;
        std::fs::write(&beside, &bytes[..end - 1]).unwrap();
        let message = check_library_file(&program).unwrap_err().to_string();
        assert!(
            message.contains(&format!("needs {}", beside.display())),
            "{message}"
        );
        assert!(message.contains("is a damaged library"), "{message}");
        // Not beside it, the name is the system's.
        std::fs::remove_file(&beside).unwrap();
        check_library_file(&program).unwrap();
    }

    #[test]
    fn other_files_are_left_to_the_loader() {
        let dir = tempfile::tempdir().unwrap();
        let text = dir.path().join("text");
        std::fs::write(&text, b"not a library").unwrap();
        check_library_file(&text).unwrap();
    }
}
