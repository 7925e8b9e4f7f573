//! Every example of `docs/tss-format.md` (this module's documentation)
//! parses: ```c blocks are pasted Direct3D code, ```tss blocks the native
//! syntax, and no other kind of block is allowed, so none goes untested.

use std::path::Path;

use super::{detect_syntax, parse_tss, Syntax};

#[test]
fn every_example_in_tss_format_md_parses_in_its_syntax() {
    let doc = include_str!("../../../../docs/tss-format.md");
    let blocks = crate::doc_blocks::fenced_blocks(doc);
    assert!(blocks.len() >= 8, "{} blocks", blocks.len());
    for (line, info, body) in blocks {
        let want = match info.as_str() {
            "c" => Syntax::Direct3D,
            "tss" => Syntax::Native,
            other => panic!("docs/tss-format.md:{line}: a ```{other} block; mark it ```c (Direct3D code) or ```tss (native)"),
        };
        assert_eq!(
            detect_syntax(&body),
            want,
            "docs/tss-format.md:{line}: read as the other syntax"
        );
        if let Err(e) = parse_tss(&body, Path::new("docs/tss-format.md")) {
            panic!("docs/tss-format.md: the block at line {line} does not parse: {e}\n{body}");
        }
    }
}
