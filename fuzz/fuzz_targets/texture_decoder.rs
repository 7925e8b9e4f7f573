//! The texture decoder as texstage calls it: from a file (header size
//! check, then the PNG decode), so the bytes go through a temporary file.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let dir = std::env::temp_dir().join(format!("texstage-fuzz-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let path = dir.join("input.png");
    if std::fs::write(&path, data).is_err() {
        return;
    }
    if let Ok(t) = texstage::textures::load_texture(&path, 0, "fuzz") {
        assert!((1..=8192).contains(&t.width) && (1..=8192).contains(&t.height));
        assert_eq!(t.rgba8.len(), t.width as usize * t.height as usize * 4);
    }
});
