//! The grid world's JSON Lines problem files (`data=path`): any text is read or
//! refused with a message, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&size, rest)) = data.split_first() else {
        return;
    };
    let Ok(text) = std::str::from_utf8(rest) else {
        return;
    };
    // Odd sizes from 5 to 13, as the domains accept.
    let size = 5 + 2 * (size as usize % 5);
    let _ = opof_grid2d::dataset::parse_lines(text, size);
});
