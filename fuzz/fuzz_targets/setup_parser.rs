//! The stage-setup parser, both syntaxes and the preprocessor: the first
//! byte picks Direct3D calls as written or a native `stage 0 { ... }`
//! block around the rest, so both parsers see every input.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&pick, rest)) = data.split_first() else {
        return;
    };
    let text = String::from_utf8_lossy(rest);
    let text = if pick & 1 == 1 {
        format!("stage 0 {{\n{text}\n}}")
    } else {
        text.into_owned()
    };
    let _ = texstage_model::tss::parse_tss(&text, std::path::Path::new("fuzz.tss"));
});
