//! The contact sheet end to end on synthetic panels: built, written with
//! `output::write_png`, read back from the file. Set
//! `TEXSTAGE_SHEET_EXAMPLE=<folder>` to keep the PNGs there and look at them.

use std::path::{Path, PathBuf};

use texstage::output::{write_png, Replace};
use texstage::sheet::{
    contact_sheet, difference, html_report, CardReport, DifferenceSummary, HtmlReport, Layout, Panel,
    SheetImage,
};
use texstage::textures::PngChannels;

const W: u32 = 256;
const H: u32 = 192;

/// A lit-checkerboard stand-in for a render: squares of 32 pixels under a
/// left-to-right ramp.
fn checker(w: u32, h: u32) -> Vec<u8> {
    (0..w * h)
        .flat_map(|i| {
            let (x, y) = (i % w, i / w);
            let light = 80 + (x * 150 / w) as u8;
            let dark = (x / 32 + y / 32) % 2 == 0;
            if dark {
                [light / 3, light / 2, light, 255]
            } else {
                [light, light, light / 2 + 60, 255]
            }
        })
        .collect()
}

/// `checker` with a disc of radius 40 at (160, 96) brighter by up to 17 in
/// red (most at its centre), as a card with a coarser blend would draw it.
fn checker_with_disc(w: u32, h: u32) -> Vec<u8> {
    let mut rgba8 = checker(w, h);
    for (i, p) in rgba8.chunks_exact_mut(4).enumerate() {
        let (x, y) = ((i as u32 % w) as f64, (i as u32 / w) as f64);
        let r = ((x - 160.0).powi(2) + (y - 96.0).powi(2)).sqrt();
        if r < 40.0 {
            let add = (17.0 * (1.0 - r / 40.0)).round() as u8;
            p[0] = p[0].saturating_add(add);
        }
    }
    rgba8
}

fn three_panels() -> Vec<Panel> {
    vec![
        Panel::rendered(
            "GeForce 3 (reference)",
            vec!["technique: dot3".into(), "1 pass".into()],
            W,
            H,
            checker(W, H),
        ),
        Panel::rendered(
            "Voodoo3",
            vec!["technique: emboss (fallback)".into(), "2 passes".into()],
            W,
            H,
            checker_with_disc(W, H),
        ),
        Panel::refused(
            "Rage 128",
            vec!["refused: D3DERR_UNSUPPORTEDCOLOROPERATION".into()],
            W,
            H,
        ),
    ]
}

/// Writes `sheet` to `dir/name` and reads it back.
fn round_trip(sheet: &SheetImage, dir: &Path, name: &str) -> image::RgbImage {
    let path = dir.join(name);
    write_png(
        &path,
        sheet.width,
        sheet.height,
        &sheet.rgba8,
        PngChannels::Rgb,
        Replace::Allowed,
    )
    .unwrap();
    if let Some(keep) = std::env::var_os("TEXSTAGE_SHEET_EXAMPLE") {
        let keep = PathBuf::from(keep);
        std::fs::create_dir_all(&keep).unwrap();
        std::fs::copy(&path, keep.join(name)).unwrap();
    }
    image::open(&path).unwrap().to_rgb8()
}

#[test]
fn three_panel_sheet_round_trips_through_a_png() {
    let panels = three_panels();
    let sheet = contact_sheet(&panels).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let png = round_trip(&sheet, dir.path(), "three.png");
    assert_eq!(png.dimensions(), (sheet.width, sheet.height));

    // One row of three columns; each column is the minimum width (a
    // 256-pixel render plus frame is narrower).
    assert_eq!(sheet.width, 24 + 3 * 312 + 2 * 24 + 24);
    // The second card's render sits where the layout puts it under the
    // most header lines any card has: Voodoo3's four ("Voodoo3",
    // "technique: emboss", "(fallback)", "2 passes"; 26 characters a line).
    let layout = Layout::new(3, (W, H), 4, 1, 1);
    let (rx, ry) = layout.render_origin(1);
    let expected = &checker_with_disc(W, H)[(96 * W as usize + 160) * 4..][..3];
    assert_eq!(png.get_pixel(rx + 160, ry + 96).0, expected);

    // Its heat map is white at the disc's centre (the max, 17) and black
    // outside the disc.
    let d = difference(&panels[0], &panels[1]).unwrap();
    assert_eq!(d.max, 17);
    let (hx, hy) = layout.heat_origin(1);
    assert_eq!(png.get_pixel(hx + 160, hy + 96).0, [255, 255, 255]);
    assert_eq!(png.get_pixel(hx + 20, hy + 20).0, [0, 0, 0]);
}

#[test]
fn fourteen_cards_wrap_into_three_rows_of_five() {
    let mut panels = three_panels();
    for i in 0..11 {
        let mut rgba8 = checker(W, H);
        rgba8[(i * 4000) * 4] ^= 0xff;
        panels.push(Panel::rendered(
            format!("card {i}"),
            vec!["1 pass".into()],
            W,
            H,
            rgba8,
        ));
    }
    let sheet = contact_sheet(&panels).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let png = round_trip(&sheet, dir.path(), "fourteen.png");
    // Four header lines as above, one caption line each.
    let layout = Layout::new(14, (W, H), 4, 1, 1);
    assert_eq!((layout.columns, layout.rows), (5, 3));
    assert_eq!(png.width(), 24 + 5 * 312 + 4 * 24 + 24);
    // The last card is the fourth of the third row.
    assert_eq!(layout.cell_origin(13).0, layout.cell_origin(3).0);
    let (rx, ry) = layout.render_origin(13);
    assert_eq!(
        png.get_pixel(rx + 100, ry + 50).0,
        &checker(W, H)[(50 * W as usize + 100) * 4..][..3]
    );
}

#[test]
fn report_page_links_the_sheet_beside_it() {
    let panels = three_panels();
    let sheet = contact_sheet(&panels).unwrap();
    let dir = tempfile::tempdir().unwrap();
    round_trip(&sheet, dir.path(), "three.png");
    let d = difference(&panels[0], &panels[1]).unwrap();
    let card = |name: &str, technique: &str, passes, validate: &str, difference| CardReport {
        name: name.into(),
        technique: technique.into(),
        passes,
        validate: validate.into(),
        difference,
    };
    let report = HtmlReport {
        scene: "scenes/bump.toml".into(),
        sheet_image: "three.png".into(),
        cards: vec![
            card("GeForce 3 (reference)", "dot3", Some(1), "D3D_OK", None),
            card(
                "Voodoo3",
                "emboss (fallback)",
                Some(2),
                "D3D_OK",
                Some(DifferenceSummary::from(&d)),
            ),
            card(
                "Rage 128",
                "refused",
                None,
                "D3DERR_UNSUPPORTEDCOLOROPERATION",
                None,
            ),
        ],
        differing_caps: vec![
            (
                "MaxTextureBlendStages".into(),
                vec!["8".into(), "2".into(), "3".into()],
            ),
            (
                "TextureOpCaps & D3DTEXOPCAPS_DOTPRODUCT3".into(),
                vec!["yes".into(), "no".into(), "no".into()],
            ),
        ],
    };
    let page = html_report(&report).unwrap();
    let path = dir.path().join("three.html");
    std::fs::write(&path, &page).unwrap();
    if let Some(keep) = std::env::var_os("TEXSTAGE_SHEET_EXAMPLE") {
        std::fs::copy(&path, PathBuf::from(keep).join("three.html")).unwrap();
    }
    // The page names the sheet relative to itself, and that file is there.
    let src = page
        .split("<img src=\"")
        .nth(1)
        .and_then(|rest| rest.split('"').next())
        .unwrap();
    assert!(dir.path().join(src).is_file(), "{src}");
    // The disc's added red, summed from its definition, over every pixel.
    let added: u32 = (0..W * H)
        .map(|i| {
            let (x, y) = (f64::from(i % W), f64::from(i / W));
            let r = ((x - 160.0).powi(2) + (y - 96.0).powi(2)).sqrt();
            if r < 40.0 {
                (17.0 * (1.0 - r / 40.0)).round() as u32
            } else {
                0
            }
        })
        .sum();
    assert_eq!(d.mean, f64::from(added) / f64::from(W * H));
    let mean = format!("{:.2}", f64::from(added) / f64::from(W * H));
    assert!(
        page.contains(&format!("<td class=\"num\">{mean}</td><td class=\"num\">17</td>")),
        "{page}"
    );
    assert!(page.contains("TextureOpCaps &amp; D3DTEXOPCAPS_DOTPRODUCT3"));
}
