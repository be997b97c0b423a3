//! Checks a library file before the dynamic loader maps it.
//!
//! The loader maps every loadable segment of an ELF file as its program headers
//! describe it, and a page of a mapping that lies beyond the end of the file raises
//! SIGBUS when it is touched: a library cut short (an interrupted copy or download)
//! would kill the process that opens it instead of failing to open. Reading the ELF
//! header and program headers first, and refusing a file shorter than any of its
//! segments, turns that into an error. Files in other formats are left to the loader.

use std::{io::Read, path::Path};

use object::{
    elf::{FileHeader64, PT_LOAD},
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

/// Refuses an ELF file whose loadable segments reach beyond its end, or whose headers
/// cannot be read.
pub fn check_library_file(path: &Path) -> Result<()> {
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
        return Ok(());
    }
    let truncated = |what: String| {
        Error::new(format!(
            "{shown} is a damaged library ({what}): copy or build it again"
        ))
    };
    match loadable_end(&head) {
        Ok(end) if end <= size => Ok(()),
        Ok(end) => Err(truncated(format!(
            "{size} bytes long, but a loadable segment ends at byte {end}"
        ))),
        Err(why) => Err(truncated(why)),
    }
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
    fn other_files_are_left_to_the_loader() {
        let dir = tempfile::tempdir().unwrap();
        let text = dir.path().join("text");
        std::fs::write(&text, b"not a library").unwrap();
        check_library_file(&text).unwrap();
    }
}
