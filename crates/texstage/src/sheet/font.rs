//! The contact sheet's own bitmap font: one 5×9 glyph for each printable
//! ASCII character (drawn for this project, one row per space-separated
//! group of `#` and `.` below), and [`draw_text`] to put a string on a
//! [`SheetImage`] at an integer scale.
//!
//! A glyph's rows 0–6 hold capitals and digits (the baseline is under row
//! 6), lowercase letters sit in rows 2–6 and descenders use rows 7–8. Any
//! character outside printable ASCII is drawn as a hollow box.

use super::SheetImage;

/// Width of a glyph's bitmap, in font pixels.
pub const GLYPH_WIDTH: u32 = 5;
/// Height of a glyph's bitmap, in font pixels (cap height 7 + descender 2).
pub const GLYPH_HEIGHT: u32 = 9;
/// How far the pen moves per character, in font pixels: the glyph and one
/// blank column.
pub const ADVANCE: u32 = GLYPH_WIDTH + 1;
/// How far the pen moves per line, in font pixels: the glyph and two
/// blank rows.
pub const LINE_HEIGHT: u32 = GLYPH_HEIGHT + 2;

const GLYPH_ROWS: usize = GLYPH_HEIGHT as usize;
const FIRST: u8 = b' ';
const LAST: u8 = b'~';
const COUNT: usize = (LAST - FIRST) as usize + 1;

/// The glyphs from `' '` to `'~'`, each as rows of `#` (ink) and `.`
/// (paper) separated by spaces; rows left out at the end are blank.
const GLYPH_ART: [&str; COUNT] = [
    /*   */ "..... ..... ..... ..... ..... ..... .....",
    /* ! */ "..#.. ..#.. ..#.. ..#.. ..#.. ..... ..#..",
    /* " */ ".#.#. .#.#. .#.#.",
    /* # */ ".#.#. .#.#. ##### .#.#. ##### .#.#. .#.#.",
    /* $ */ "..#.. .#### #.#.. .###. ..#.# ####. ..#..",
    /* % */ "##... ##..# ...#. ..#.. .#... #..## ...##",
    /* & */ ".##.. #..#. #.#.. .#... #.#.# #..#. .##.#",
    /* ' */ "..#.. ..#.. ..#..",
    /* ( */ "...#. ..#.. .#... .#... .#... ..#.. ...#.",
    /* ) */ ".#... ..#.. ...#. ...#. ...#. ..#.. .#...",
    /* * */ "..... ..#.. #.#.# .###. #.#.# ..#.. .....",
    /* + */ "..... ..#.. ..#.. ##### ..#.. ..#.. .....",
    /* , */ "..... ..... ..... ..... ..... .##.. .##.. ..#.. .#...",
    /* - */ "..... ..... ..... ##### ..... ..... .....",
    /* . */ "..... ..... ..... ..... ..... .##.. .##..",
    /* / */ "....# ....# ...#. ..#.. .#... #.... #....",
    /* 0 */ ".###. #...# #..## #.#.# ##..# #...# .###.",
    /* 1 */ "..#.. .##.. ..#.. ..#.. ..#.. ..#.. .###.",
    /* 2 */ ".###. #...# ....# ...#. ..#.. .#... #####",
    /* 3 */ "##### ...#. ..#.. ...#. ....# #...# .###.",
    /* 4 */ "...#. ..##. .#.#. #..#. ##### ...#. ...#.",
    /* 5 */ "##### #.... ####. ....# ....# #...# .###.",
    /* 6 */ "..##. .#... #.... ####. #...# #...# .###.",
    /* 7 */ "##### ....# ...#. ..#.. .#... .#... .#...",
    /* 8 */ ".###. #...# #...# .###. #...# #...# .###.",
    /* 9 */ ".###. #...# #...# .#### ....# ...#. .##..",
    /* : */ "..... .##.. .##.. ..... .##.. .##.. .....",
    /* ; */ "..... .##.. .##.. ..... .##.. .##.. ..#.. .#...",
    /* < */ "...#. ..#.. .#... #.... .#... ..#.. ...#.",
    /* = */ "..... ..... ##### ..... ##### ..... .....",
    /* > */ ".#... ..#.. ...#. ....# ...#. ..#.. .#...",
    /* ? */ ".###. #...# ....# ...#. ..#.. ..... ..#..",
    /* @ */ ".###. #...# #.### #.#.# #.### #.... .####",
    /* A */ ".###. #...# #...# ##### #...# #...# #...#",
    /* B */ "####. #...# #...# ####. #...# #...# ####.",
    /* C */ ".###. #...# #.... #.... #.... #...# .###.",
    /* D */ "###.. #..#. #...# #...# #...# #..#. ###..",
    /* E */ "##### #.... #.... ####. #.... #.... #####",
    /* F */ "##### #.... #.... ####. #.... #.... #....",
    /* G */ ".###. #...# #.... #.### #...# #...# .####",
    /* H */ "#...# #...# #...# ##### #...# #...# #...#",
    /* I */ ".###. ..#.. ..#.. ..#.. ..#.. ..#.. .###.",
    /* J */ "..### ...#. ...#. ...#. ...#. #..#. .##..",
    /* K */ "#...# #..#. #.#.. ##... #.#.. #..#. #...#",
    /* L */ "#.... #.... #.... #.... #.... #.... #####",
    /* M */ "#...# ##.## #.#.# #.#.# #...# #...# #...#",
    /* N */ "#...# #...# ##..# #.#.# #..## #...# #...#",
    /* O */ ".###. #...# #...# #...# #...# #...# .###.",
    /* P */ "####. #...# #...# ####. #.... #.... #....",
    /* Q */ ".###. #...# #...# #...# #.#.# #..#. .##.#",
    /* R */ "####. #...# #...# ####. #.#.. #..#. #...#",
    /* S */ ".#### #.... #.... .###. ....# ....# ####.",
    /* T */ "##### ..#.. ..#.. ..#.. ..#.. ..#.. ..#..",
    /* U */ "#...# #...# #...# #...# #...# #...# .###.",
    /* V */ "#...# #...# #...# #...# #...# .#.#. ..#..",
    /* W */ "#...# #...# #...# #.#.# #.#.# #.#.# .#.#.",
    /* X */ "#...# #...# .#.#. ..#.. .#.#. #...# #...#",
    /* Y */ "#...# #...# .#.#. ..#.. ..#.. ..#.. ..#..",
    /* Z */ "##### ....# ...#. ..#.. .#... #.... #####",
    /* [ */ ".###. .#... .#... .#... .#... .#... .###.",
    /* \ */ "#.... #.... .#... ..#.. ...#. ....# ....#",
    /* ] */ ".###. ...#. ...#. ...#. ...#. ...#. .###.",
    /* ^ */ "..#.. .#.#. #...#",
    /* _ */ "..... ..... ..... ..... ..... ..... ..... #####",
    /* ` */ ".#... ..#..",
    /* a */ "..... ..... .###. ....# .#### #...# .####",
    /* b */ "#.... #.... #.##. ##..# #...# #...# ####.",
    /* c */ "..... ..... .###. #.... #.... #...# .###.",
    /* d */ "....# ....# .##.# #..## #...# #...# .####",
    /* e */ "..... ..... .###. #...# ##### #.... .###.",
    /* f */ "..##. .#..# .#... ###.. .#... .#... .#...",
    /* g */ "..... ..... .#### #...# #...# #...# .#### ....# .###.",
    /* h */ "#.... #.... #.##. ##..# #...# #...# #...#",
    /* i */ "..#.. ..... .##.. ..#.. ..#.. ..#.. .###.",
    /* j */ "...#. ..... ..##. ...#. ...#. ...#. ...#. #..#. .##..",
    /* k */ "#.... #.... #..#. #.#.. ##... #.#.. #..#.",
    /* l */ ".##.. ..#.. ..#.. ..#.. ..#.. ..#.. .###.",
    /* m */ "..... ..... ##.#. #.#.# #.#.# #.#.# #.#.#",
    /* n */ "..... ..... #.##. ##..# #...# #...# #...#",
    /* o */ "..... ..... .###. #...# #...# #...# .###.",
    /* p */ "..... ..... ####. #...# #...# #...# ####. #.... #....",
    /* q */ "..... ..... .#### #...# #...# #...# .#### ....# ....#",
    /* r */ "..... ..... #.##. ##..# #.... #.... #....",
    /* s */ "..... ..... .#### #.... .###. ....# ####.",
    /* t */ ".#... .#... ###.. .#... .#... .#..# ..##.",
    /* u */ "..... ..... #...# #...# #...# #..## .##.#",
    /* v */ "..... ..... #...# #...# #...# .#.#. ..#..",
    /* w */ "..... ..... #...# #...# #.#.# #.#.# .#.#.",
    /* x */ "..... ..... #...# .#.#. ..#.. .#.#. #...#",
    /* y */ "..... ..... #...# #...# #...# #...# .#### ....# .###.",
    /* z */ "..... ..... ##### ...#. ..#.. .#... #####",
    /* { */ "...## ..#.. ..#.. .#... ..#.. ..#.. ...##",
    /* | */ "..#.. ..#.. ..#.. ..#.. ..#.. ..#.. ..#.. ..#.. ..#..",
    /* } */ "##... ..#.. ..#.. ...#. ..#.. ..#.. ##...",
    /* ~ */ "..... ..... .#... #.#.# ...#.",
];

/// What a character outside printable ASCII is drawn as: a hollow box.
const REPLACEMENT_ART: &str = "##### #...# #...# #...# #...# #...# #####";

/// One glyph: a row per entry, bit 4 the leftmost pixel.
pub type Glyph = [u8; GLYPH_ROWS];

/// Parses one glyph's art; a malformed entry stops the build, since every
/// caller evaluates it in a constant.
#[allow(clippy::panic)] // a compile-time check of the font table
const fn parse_glyph(art: &str) -> Glyph {
    let bytes = art.as_bytes();
    let mut rows = [0u8; GLYPH_ROWS];
    let (mut row, mut col, mut i) = (0usize, 0u32, 0usize);
    while i < bytes.len() {
        match bytes[i] {
            b' ' => {
                assert!(col == GLYPH_WIDTH, "a glyph row is 5 pixels wide");
                row += 1;
                col = 0;
            }
            c @ (b'#' | b'.') => {
                assert!(row < GLYPH_ROWS && col < GLYPH_WIDTH, "a glyph is at most 5×9");
                if c == b'#' {
                    rows[row] |= 1 << (GLYPH_WIDTH - 1 - col);
                }
                col += 1;
            }
            _ => panic!("glyph art is '#', '.' and spaces"),
        }
        i += 1;
    }
    assert!(col == GLYPH_WIDTH, "a glyph row is 5 pixels wide");
    rows
}

const fn parse_all(art: [&str; COUNT]) -> [Glyph; COUNT] {
    let mut glyphs = [[0u8; GLYPH_ROWS]; COUNT];
    let mut i = 0;
    while i < COUNT {
        glyphs[i] = parse_glyph(art[i]);
        i += 1;
    }
    glyphs
}

static GLYPHS: [Glyph; COUNT] = parse_all(GLYPH_ART);
static REPLACEMENT: Glyph = parse_glyph(REPLACEMENT_ART);

/// The glyph `c` is drawn with: its own for printable ASCII, the hollow box
/// for anything else (control characters and non-ASCII alike).
pub fn glyph(c: char) -> &'static Glyph {
    match u8::try_from(c) {
        Ok(b) if (FIRST..=LAST).contains(&b) => &GLYPHS[usize::from(b - FIRST)],
        _ => &REPLACEMENT,
    }
}

/// Whether font pixel (`col`, `row`) of `glyph` is ink.
pub fn ink(glyph: &Glyph, col: u32, row: u32) -> bool {
    col < GLYPH_WIDTH
        && (row as usize) < GLYPH_ROWS
        && glyph[row as usize] & (1 << (GLYPH_WIDTH - 1 - col)) != 0
}

/// Width in image pixels of `line` (one line, no wrapping) at `scale`,
/// without the blank column after its last character.
pub fn text_width(line: &str, scale: u32) -> u32 {
    let chars = line.chars().count() as u32;
    (chars * ADVANCE).saturating_sub(1) * scale
}

/// Height in image pixels of `lines` lines of text at `scale`.
pub fn text_height(lines: u32, scale: u32) -> u32 {
    lines * LINE_HEIGHT * scale
}

/// Draws `text` with its top-left corner at (`x`, `y`), each font pixel a
/// `scale`×`scale` square of `colour`; `'\n'` starts a new line. Pixels
/// outside the image are dropped. Returns the width drawn of the widest line.
pub fn draw_text(image: &mut SheetImage, x: u32, y: u32, scale: u32, colour: [u8; 3], text: &str) -> u32 {
    let mut widest = 0;
    for (line_index, line) in text.split('\n').enumerate() {
        let top = y + line_index as u32 * LINE_HEIGHT * scale;
        for (i, c) in line.chars().enumerate() {
            let left = x + i as u32 * ADVANCE * scale;
            let g = glyph(c);
            for row in 0..GLYPH_HEIGHT {
                for col in 0..GLYPH_WIDTH {
                    if ink(g, col, row) {
                        image.fill_rect(left + col * scale, top + row * scale, scale, scale, colour);
                    }
                }
            }
        }
        widest = widest.max(text_width(line, scale));
    }
    widest
}

/// Splits `text` into lines at most `max_width` image pixels wide at
/// `scale`, breaking at spaces where it can; a word too long for a line of
/// its own (an error code) is broken after a `_`, `-`, `/`, `,` or `.` where
/// one falls within the line, else at the line's end. An empty text is one
/// empty line.
pub fn wrap(text: &str, max_width: u32, scale: u32) -> Vec<String> {
    let per_line = ((max_width / scale + 1) / ADVANCE).max(1) as usize;
    let mut lines = Vec::new();
    let mut current: Vec<char> = Vec::new();
    for word in text.split(' ') {
        let mut word: Vec<char> = word.chars().collect();
        loop {
            let room = if current.is_empty() {
                per_line
            } else {
                per_line.saturating_sub(current.len() + 1)
            };
            if word.len() <= room {
                if !current.is_empty() {
                    current.push(' ');
                }
                current.append(&mut word);
                break;
            }
            if word.len() <= per_line {
                lines.push(current.drain(..).collect());
                continue;
            }
            // Too long for any line: put as much as fits here, up to a break.
            let piece = word[..room]
                .iter()
                .rposition(|c| "_-/,.".contains(*c))
                .map(|at| at + 1);
            match (piece, current.is_empty()) {
                (Some(n), _) => {
                    if !current.is_empty() {
                        current.push(' ');
                    }
                    current.extend(word.drain(..n));
                }
                (None, true) => current.extend(word.drain(..per_line)),
                (None, false) => {}
            }
            lines.push(current.drain(..).collect());
        }
    }
    lines.push(current.into_iter().collect());
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    fn printable() -> impl Iterator<Item = char> {
        (FIRST..=LAST).map(char::from)
    }

    fn ink_count(g: &Glyph) -> u32 {
        g.iter().map(|row| row.count_ones()).sum()
    }

    #[test]
    fn every_printable_glyph_but_space_has_ink() {
        for c in printable() {
            let n = ink_count(glyph(c));
            if c == ' ' {
                assert_eq!(n, 0, "space is blank");
            } else {
                assert!(n > 0, "{c:?} has no ink");
            }
        }
    }

    #[test]
    fn printable_glyphs_are_distinct_from_each_other_and_the_box() {
        let all: Vec<char> = printable().collect();
        for (i, &a) in all.iter().enumerate() {
            assert_ne!(glyph(a), &REPLACEMENT, "{a:?} looks like the replacement box");
            for &b in &all[i + 1..] {
                assert_ne!(glyph(a), glyph(b), "{a:?} and {b:?} share a bitmap");
            }
        }
    }

    #[test]
    fn only_descenders_reach_below_the_baseline() {
        let below = |c: char| glyph(c)[7..].iter().any(|&row| row != 0);
        let descenders: String = printable().filter(|&c| below(c)).collect();
        assert_eq!(descenders, ",;_gjpqy|");
    }

    #[test]
    fn anything_outside_printable_ascii_is_the_box() {
        for c in ['é', '\u{7f}', '\t', '\u{0}', '→', '😀'] {
            assert_eq!(glyph(c), &REPLACEMENT, "{c:?}");
        }
    }

    #[test]
    fn parse_glyph_reads_rows_left_to_right() {
        let g = parse_glyph("#.... ....# ..#..");
        assert_eq!(&g[..4], &[0b10000, 0b00001, 0b00100, 0]);
    }

    #[test]
    fn draw_text_puts_scaled_ink_where_the_glyph_has_it() {
        // 'L' is the left column and the bottom row; at scale 2 starting at
        // (3, 4) that is x 3..5 for rows 4..18 and y 16..18 for x 3..13.
        let mut image = SheetImage::new(30, 30, [0, 0, 0]);
        let width = draw_text(&mut image, 3, 4, 2, [255, 0, 0], "L");
        assert_eq!(width, 10);
        for y in 0..30 {
            for x in 0..30 {
                let in_stem = (3..5).contains(&x) && (4..18).contains(&y);
                let in_foot = (3..13).contains(&x) && (16..18).contains(&y);
                let expected = if in_stem || in_foot {
                    [255, 0, 0, 255]
                } else {
                    [0, 0, 0, 255]
                };
                assert_eq!(image.pixel(x, y), expected, "({x}, {y})");
            }
        }
    }

    #[test]
    fn draw_text_advances_and_starts_new_lines() {
        let mut image = SheetImage::new(40, 40, [0, 0, 0]);
        // Two 'I's on the first line, one on the second; 'I' has ink in
        // column 1 of row 0 (the serif), so that pixel marks each glyph.
        draw_text(&mut image, 0, 0, 1, [9, 9, 9], "II\nI");
        assert_eq!(image.pixel(1, 0)[0], 9);
        assert_eq!(image.pixel(ADVANCE + 1, 0)[0], 9);
        assert_eq!(image.pixel(1, LINE_HEIGHT)[0], 9);
        assert_eq!(
            image.pixel(ADVANCE + 1, LINE_HEIGHT)[0],
            0,
            "the second line has one glyph"
        );
        assert_eq!(image.pixel(0, 0)[0], 0, "column 0 of 'I' is paper");
    }

    #[test]
    fn draw_text_clips_at_the_edge() {
        let mut image = SheetImage::new(8, 8, [0, 0, 0]);
        draw_text(&mut image, 5, 5, 3, [1, 2, 3], "WW");
        assert_eq!(image.rgba8.len(), 8 * 8 * 4);
        assert_eq!(image.pixel(5, 5), [1, 2, 3, 255], "'W' has ink top-left");
    }

    #[test]
    fn non_ascii_draws_the_box() {
        let mut image = SheetImage::new(5, 9, [0, 0, 0]);
        draw_text(&mut image, 0, 0, 1, [255, 255, 255], "é");
        for y in 0..9 {
            for x in 0..5 {
                let edge = x == 0 || x == 4 || y == 0 || y == 6;
                let expected = if edge && y <= 6 { 255 } else { 0 };
                assert_eq!(image.pixel(x, y)[0], expected, "({x}, {y})");
            }
        }
    }

    #[test]
    fn text_width_counts_advances_without_the_last_gap() {
        assert_eq!(text_width("", 2), 0);
        assert_eq!(text_width("a", 1), 5);
        assert_eq!(text_width("abc", 2), (3 * 6 - 1) * 2);
    }

    #[test]
    fn wrap_breaks_at_spaces_then_inside_long_words() {
        // At scale 1, 29 pixels hold 5 characters (5·6 − 1).
        assert_eq!(wrap("ab cd efghijklm", 29, 1), ["ab cd", "efghi", "jklm"]);
        assert_eq!(
            wrap("x D3DERR_INVALIDCALL", 58, 1),
            ["x D3DERR_", "INVALIDCA", "LL"]
        );
        assert_eq!(
            wrap("refused: D3DERR_UNSUPPORTEDCOLOROPERATION", 312, 2),
            ["refused: D3DERR_", "UNSUPPORTEDCOLOROPERATION"]
        );
        assert_eq!(wrap("", 29, 1), [""]);
        assert_eq!(wrap("short", 1000, 2), ["short"]);
        for line in wrap("refused: D3DERR_UNSUPPORTEDCOLOROPERATION on stage 0", 200, 2) {
            assert!(text_width(&line, 2) <= 200, "{line:?}");
        }
    }
}
