//! Error tests: exact `file:line:col`, message and help.

use super::tests_d3d::{parse_err, parse_ok, warned};

/// Asserts `src` fails at `at` ("line:col") with a message containing `msg` and help containing `help`.
fn fails(src: &str, at: &str, msg: &str, help: &str) {
    let e = parse_err(src);
    let head = format!("setup.tss:{at}: error: ");
    assert!(e.starts_with(&head), "want {head}…{msg}\n got {e}");
    let (first, rest) = e.split_once('\n').unwrap_or((&e, ""));
    assert!(first.contains(msg), "want message {msg:?}\n got {e}");
    assert!(rest.contains(help), "want help {help:?}\n got {e}");
}

#[test]
fn unknown_op_suggests_the_closest_name() {
    fails(
        "// setup\nSetTexture(0, \"a.png\");\npDevice->SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_MODULTE);",
        "3:50",
        "unknown texture op `D3DTOP_MODULTE`",
        "did you mean `D3DTOP_MODULATE`?",
    );
    fails(
        "stage 0 {\n  color = modulte(texture, current)\n}",
        "2:11",
        "unknown texture op `modulte`",
        "did you mean `modulate`?",
    );
    fails(
        "stage 0 { colorop = frobnicate }",
        "1:21",
        "unknown texture op `frobnicate`",
        "expected one of disable, selectarg1",
    );
    fails(
        "SetTextureStageState(0, D3DTSS_COLOROP, D3DTA_TEXTURE);",
        "1:41",
        "`D3DTA_TEXTURE` is an argument (D3DTA_*), not a texture op",
        "D3DTOP_*",
    );
    fails(
        "SetTextureStageState(0, D3DTSS_COLOROP, 99);",
        "1:41",
        "99 is not a texture op code",
        "26 (D3DTOP_LERP)",
    );
}

#[test]
fn unknown_arg() {
    fails(
        "SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TEXTUR);",
        "1:43",
        "unknown argument `D3DTA_TEXTUR`",
        "did you mean `D3DTA_TEXTURE`?",
    );
    fails(
        "stage 1 {\n    color = modulate(texure, current)\n}",
        "2:22",
        "unknown argument `texure`",
        "did you mean `texture`?",
    );
    fails(
        "SetTextureStageState(0, D3DTSS_COLORARG1, 0x47);",
        "1:43",
        "argument 0x47 has unknown bits 0x40",
        "D3DTA_COMPLEMENT",
    );
    fails(
        "SetTextureStageState(0, D3DTSS_COLORARG1, 7);",
        "1:43",
        "argument 0x7 selects no source",
        "D3DTA_DIFFUSE",
    );
    fails(
        "SetTextureStageState(0, D3DTSS_RESULTARG, D3DTA_TEXTURE);",
        "1:43",
        "RESULTARG must be D3DTA_CURRENT or D3DTA_TEMP, found D3DTA_TEXTURE",
        "temporary",
    );
    fails(
        "stage 0 { result = 1-temp }",
        "1:20",
        "RESULTARG must be D3DTA_CURRENT or D3DTA_TEMP",
        "temporary",
    );
    fails(
        "stage 0 { color = add(texture.b, current) }",
        "1:31",
        "expected `a` or `alpha` after `.`",
        "",
    );
}

#[test]
fn missing_paren_and_semicolon() {
    fails(
        "SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_MODULATE;",
        "1:56",
        "expected `)` to close the call to `SetTextureStageState`, found the end of the statement",
        "",
    );
    fails(
        "SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_ADD)\nSetTextureStageState(1, D3DTSS_COLOROP, D3DTOP_ADD);",
        "1:52",
        "expected `;` after the call, found `SetTextureStageState`",
        "end each statement with `;`",
    );
    fails(
        "SetTexture(0, NULL)",
        "1:20",
        "expected `;` at the end of this statement",
        "`;`",
    );
    fails(
        "{ SetTexture(0, NULL) }",
        "1:22",
        "expected `;` before `}`",
        "`;`",
    );
    fails(
        "V(pDev->SetTexture(0, NULL);",
        "1:28",
        "expected `)` to close the parenthesis around the call",
        "",
    );
    fails(
        "pDev->SetTexture(0, NULL));",
        "1:26",
        "unmatched `)`",
        "remove it",
    );
    fails(
        "SetTextureStageState(0, D3DTSS_COLOROP);",
        "1:39",
        "expected `,` after the state, found `)`",
        "takes (stage, state, value)",
    );
    fails(
        "SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_ADD, 1);",
        "1:51",
        "too many arguments",
        "SetTextureStageState(stage, state, value)",
    );
    fails(
        "stage 2 {\n    color = modulate(texture, current\n    alpha = texture\n}",
        "2:38",
        "expected `)` to close `modulate(`, found `alpha`",
        "",
    );
    fails(
        "stage 0 {\n  color = texture\n\nstage 1 {}",
        "1:9",
        "unclosed `{` of `stage 0`",
        "before the next `stage`",
    );
    fails(
        "stage 0 { color = texture",
        "1:9",
        "unclosed `{` of `stage 0`",
        "add `}`",
    );
    fails(
        "stage 0 { color texture }",
        "1:17",
        "expected `=` after `color`, found `texture`",
        "",
    );
}

#[test]
fn stage_out_of_range() {
    fails(
        "pDev->SetTextureStageState(9, D3DTSS_COLOROP, D3DTOP_ADD);",
        "1:28",
        "stage 9 is out of range",
        "stages 0 to 7",
    );
    fails(
        "SetTexture(8, \"a.png\");",
        "1:12",
        "stage 8 is out of range",
        "0 to 7",
    );
    fails(
        "# native\nstage 9 { color = disable }",
        "2:7",
        "stage 9 is out of range",
        "0 to 7",
    );
    fails(
        "SetTextureStageState(4294967295, D3DTSS_COLOROP, D3DTOP_ADD);",
        "1:22",
        "stage 4294967295 is out of range",
        "0 to 7",
    );
}

#[test]
fn non_finite_floats() {
    fails(
        "SetTextureStageState(0, D3DTSS_BUMPENVMAT00, 0x7fc00000);",
        "1:46",
        "BUMPENVMAT00 must be finite, found NaN (the DWORD 0x7fc00000",
        "F2DW(1.0f)",
    );
    fails(
        "SetTextureStageState(0, D3DTSS_BUMPENVMAT11, F2DW(NAN));",
        "1:46",
        "BUMPENVMAT11 must be finite, found NaN",
        "finite",
    );
    fails(
        "SetTextureStageState(0, D3DTSS_BUMPENVLSCALE, F2DW(1e39f));",
        "1:47",
        "BUMPENVLSCALE must be finite, found inf",
        "finite",
    );
    fails(
        "float f = INFINITY;\nSetTextureStageState(0, D3DTSS_BUMPENVLOFFSET, *(DWORD*)&f);",
        "2:48",
        "BUMPENVLOFFSET must be finite, found inf",
        "finite",
    );
    fails(
        "stage 0 {\n  lscale = nan\n}",
        "2:12",
        "BUMPENVLSCALE must be finite, found NaN",
        "finite number",
    );
    fails(
        "stage 0 { bumpenvmat = [1, 0, -inf, 1] }",
        "1:31",
        "BUMPENVMAT10 must be finite, found -inf",
        "finite",
    );
}

#[test]
fn lexical_errors() {
    fails(
        "SetTexture(0, NULL);\n  /* never closed\nSetTexture(1, NULL);",
        "2:3",
        "unterminated block comment",
        "`*/`",
    );
    fails(
        "SetTexture(0, \"bricks.png);",
        "1:15",
        "unterminated string",
        "`\"`",
    );
    fails(
        "SetRenderState(D3DRS_TEXTUREFACTOR, 0x100000000);",
        "1:37",
        "number `0x100000000` does not fit in 32 bits",
        "0xFFFFFFFF",
    );
    fails(
        "SetRenderState(D3DRS_TEXTUREFACTOR, 4294967296);",
        "1:37",
        "does not fit in 32 bits",
        "DWORD",
    );
    fails(
        "SetTexture(0, NULL); @",
        "1:22",
        "unexpected character `@`",
        "remove it",
    );
    fails(
        "stage 0 { color = texture } é",
        "1:29",
        "unexpected character `é`",
        "",
    );
    fails(
        "SetRenderState(D3DRS_TEXTUREFACTOR, 0xffzz);",
        "1:37",
        "malformed number `0xffzz`",
        "hexadecimal",
    );
    fails(
        "SetRenderState(D3DRS_TEXTUREFACTOR, 09);",
        "1:37",
        "`09` is not an octal number",
        "leading 0",
    );
    fails("stage 0 { lscale = 1e }", "1:20", "malformed number `1e`", "");
}

#[test]
fn other_located_errors() {
    fails(
        "SetTextureStageState(0, D3DTSS_COLOROPP, D3DTOP_ADD);",
        "1:25",
        "unknown texture stage state `D3DTSS_COLOROPP`",
        "did you mean `D3DTSS_COLOROP`?",
    );
    fails(
        "SetTextureStageState(0, COLOROP, D3DTOP_ADD);",
        "1:25",
        "expected a texture stage state (D3DTSS_*), found `COLOROP`",
        "did you mean `D3DTSS_COLOROP`?",
    );
    fails(
        "SetTextureStageState(0, 99, 1);",
        "1:25",
        "unknown texture stage state 99",
        "COLOROP=1",
    );
    fails(
        "SetRenderState(TEXTUREFACTOR, 1);",
        "1:16",
        "expected a render state (D3DRS_*)",
        "D3DRS_TEXTUREFACTOR",
    );
    fails(
        "SetRenderState(D3DRS_TEXTUREFACTOR, D3DCOLOR_ARGB(1, 2, 3));",
        "1:37",
        "`D3DCOLOR_ARGB` takes 4 arguments (a, r, g, b), found 3",
        "D3DCOLOR_ARGB(a, r, g, b)",
    );
    fails(
        "SetRenderState(D3DRS_TEXTUREFACTOR, D3DCOLOR_XRGB(1, 256, 3));",
        "1:54",
        "colour component 256 is outside 0..255",
        "one byte",
    );
    fails(
        "SetRenderState(D3DRS_TEXTUREFACTOR, D3DCOLOR_COLORVALUE(1.5, 0, 0, 1));",
        "1:57",
        "colour component 1.5 is outside 0..1",
        "0.0 to 1.0",
    );
    fails(
        "SetRenderState(D3DRS_TEXTUREFACTOR, VectorToRGBA(&v));",
        "1:37",
        "unknown function `VectorToRGBA`",
        "D3DCOLOR_ARGB",
    );
    fails(
        "SetRenderState(D3DRS_TEXTUREFACTOR, dwFactor);",
        "1:37",
        "unknown name `dwFactor`",
        "DWORD dwFactor",
    );
    fails(
        "SetTextureStageState(0, D3DTSS_BUMPENVMAT00, *(DWORD*)&fScale);",
        "1:56",
        "unknown variable `fScale`",
        "float fScale = 0.5f;",
    );
    fails(
        "SetTextureStageState(0, D3DTSS_BUMPENVMAT00, -1);",
        "1:46",
        "a negative integer is not a Direct3D value here",
        "-1.0f",
    );
    fails(
        "SetTextureStageState(0, D3DTSS_TEXCOORDINDEX, 0x50000);",
        "1:47",
        "unknown texture-coordinate flags 0x50000",
        "PASSTHRU",
    );
    fails(
        "SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TEXTURE | D3DTOP_ADD);",
        "1:59",
        "cannot combine `D3DTOP_ADD`",
        "one kind",
    );
    fails(
        "SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TEXTURE | 0.5f);",
        "1:57",
        "`|` combines integers",
        "",
    );
    fails(
        "SetTextureStageState(0, D3DTSS_CONSTANT, \"red\");",
        "1:42",
        "expected a D3DCOLOR value such as 0x80ff8040",
        "",
    );
    fails(
        "SetTexture(0, );",
        "1:15",
        "expected a texture: a file name in quotes, or NULL, found `)`",
        "",
    );
    fails(
        &format!(
            "SetRenderState(D3DRS_TEXTUREFACTOR, {}1{});",
            "(".repeat(200),
            ")".repeat(200)
        ),
        "1:70",
        "nested too deeply",
        "parentheses",
    );
}

#[test]
fn unevaluable_declarations_warn_then_error_when_used() {
    let ok = parse_ok("float f = sinf(x);\nDWORD d = 3, e = 4 + 1;\nfloat g = 1.0f; g = 2.0f;");
    assert!(warned(
        &ok,
        1,
        "cannot evaluate the value of `f` (unknown function `sinf`)"
    ));
    assert!(warned(&ok, 2, "cannot evaluate the value of `e`"));
    assert!(warned(&ok, 3, "assignment to `g` is not modelled"));
    fails(
        "float f = sinf(x);\nSetTextureStageState(0, D3DTSS_BUMPENVMAT00, F2DW(f));",
        "2:51",
        "the value of `f` is unknown",
        "line 1",
    );
    fails(
        "float g = 1.0f; g = 2.0f;\nSetTextureStageState(0, D3DTSS_BUMPENVMAT00, F2DW(g));",
        "2:51",
        "the value of `g` is unknown",
        "line 1",
    );
    let d = parse_ok(
        "DWORD dw = D3DTA_TEXTURE | D3DTA_COMPLEMENT; SetTextureStageState(0, D3DTSS_COLORARG1, dw);",
    );
    assert!(d.stages[0].color.args[1].complement);
}

#[test]
fn native_setting_errors() {
    fails(
        "stage 0 {\n  colr = texture\n}",
        "2:3",
        "unknown stage setting `colr`",
        "did you mean `color`?",
    );
    fails(
        "color = texture",
        "1:1",
        "`color` must be inside a `stage N { ... }` block",
        "stage 0 {",
    );
    fails(
        "tfactor = 1\nfactor = 2",
        "2:1",
        "unknown setting `factor`",
        "did you mean `tfactor`?",
    );
    fails(
        "stage 0 { texcoord = 9 }",
        "1:22",
        "texture-coordinate set 9 is out of range",
        "0 to 7",
    );
    fails(
        "stage 0 { color = modulate(texture) }",
        "1:19",
        "`modulate` takes 2 arguments (arg1, arg2), found 1",
        "modulate(arg1, arg2)",
    );
    fails(
        "stage 0 { color = disable(texture) }",
        "1:19",
        "`disable` takes no arguments, found 1",
        "",
    );
    fails(
        "stage 0 { alpha = lerp(texture, current) }",
        "1:19",
        "`lerp` takes 3 arguments (arg0, arg1, arg2)",
        "",
    );
    fails(
        "stage 0 { color = selectarg2(a, b) }",
        "1:30",
        "unknown argument `a`",
        "",
    );
    fails(
        "stage 0 { bumpenvmat = [1, 0, 0] }",
        "1:24",
        "bumpenvmat takes 4 numbers",
        "[1.0, 0.0, 0.0, 1.0]",
    );
    fails(
        "stage 0 { texture = bricks.png }",
        "1:21",
        "expected a file name in quotes, or `none`",
        "",
    );
    fails(
        "tfactor = 1\nstage x { }",
        "2:7",
        "expected a stage number after `stage`",
        "",
    );
    fails(
        "stage 0 { color = 2-texture }",
        "1:19",
        "expected an argument, found the number 2",
        "1-texture",
    );
    fails(
        "tfactor = argb(1, 2, 3, 4, 5)",
        "1:11",
        "`argb` takes 4 arguments",
        "",
    );
}

#[test]
fn warnings_past_fifty_are_counted_in_one_summary() {
    // Before: 10 MB of unknown calls gave 903 274 warnings, each printed.
    let calls = 20_000;
    let text = "pDev->FrobnicateWidget(0, 1);\n".repeat(calls);
    let setup = crate::tss::parse_tss(&text, std::path::Path::new("many.tss")).unwrap();
    let max = crate::tss::MAX_WARNINGS_PER_FILE;
    assert_eq!(setup.warnings.len(), max + 1);
    let summary = setup.warnings.last().unwrap().to_string();
    assert!(
        summary.starts_with(&format!("many.tss:{}:", max + 1))
            && summary.contains(&format!("{} more warnings from here on not shown", calls - max))
            && summary.contains("the first 50 warnings"),
        "{summary}"
    );
}

#[test]
fn an_empty_setup_warns_that_it_sets_nothing() {
    for text in ["", "\n\n", "  \t\r\n"] {
        let setup = crate::tss::parse_tss(text, std::path::Path::new("empty.tss")).unwrap();
        assert_eq!(setup.warnings.len(), 1, "{text:?}");
        let w = setup.warnings[0].to_string();
        assert!(w.starts_with("empty.tss:1:1: warning: the file is empty"), "{w}");
    }
    // A file that sets something does not.
    let setup = crate::tss::parse_tss(
        "SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_MODULATE);",
        std::path::Path::new("x.tss"),
    )
    .unwrap();
    assert!(setup.warnings.is_empty());
}

#[test]
fn a_long_file_without_defines_is_not_a_macro_expansion_error() {
    // Before: 300 000 plain tokens were reported as "#defines expand this
    // setup past 250 000 tokens" though nothing was defined.
    let text = "SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_MODULATE);\n".repeat(40_000);
    let setup = crate::tss::parse_tss(&text, std::path::Path::new("long.tss")).unwrap();
    assert!(setup.warnings.is_empty());
}

/// The `file:line:col` heads of every error in `e`, in order.
fn heads(e: &str) -> Vec<&str> {
    e.lines()
        .filter_map(|l| l.strip_prefix("setup.tss:"))
        .filter_map(|l| l.split_once(": error: ").map(|(at, _)| at))
        .collect()
}

#[test]
fn every_bad_statement_in_pasted_code_is_reported_with_its_line() {
    let src = "SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_MODULTE);\n\
               SetTextureStageState(0, D3DTSS_COLORARG1, D3DTA_TEXTURE);\n\
               SetTextureStageState(0, D3DTSS_COLORARG2, D3DTA_DIFUSE);\n\
               SetTextureStageState(1, D3DTSS_FROB, 0);\n";
    let e = parse_err(src);
    assert_eq!(heads(&e), ["1:41", "3:43", "4:25"], "{e}");
    assert!(e.ends_with("3 errors in setup.tss"), "{e}");
    // Each error shows its line and a caret under the column.
    assert!(
        e.contains(" 3 | SetTextureStageState(0, D3DTSS_COLORARG2, D3DTA_DIFUSE);\n   | "),
        "{e}"
    );
    let caret_line = e
        .lines()
        .find(|l| l.trim_end().ends_with('^'))
        .unwrap_or_default();
    assert_eq!(caret_line.find('^'), Some(" 1 | ".len() + 40), "{e}");
}

#[test]
fn every_bad_native_setting_is_reported_without_cascades() {
    let src = "stage 0 {\n  color = modulte(texture, current)\n  alpha = selectarg1(texture)\n  \
               colorarg9 = texture\n}\nfrobnicate = 3\nstage 1 { color = modulate(current, diffuse) }\n";
    let e = parse_err(src);
    assert_eq!(heads(&e), ["2:11", "4:3", "6:1"], "{e}");
}

#[test]
fn a_file_of_errors_stops_after_the_cap_and_says_so() {
    let src: String = (0..30)
        .map(|i| format!("SetTextureStageState(0, D3DTSS_COLOROP, D3DTOP_BAD{i});\n"))
        .collect();
    let e = parse_err(&src);
    assert_eq!(heads(&e).len(), crate::diag::MAX_ERRORS_PER_FILE + 1, "{e}");
    assert!(e.contains("stopped after 20 errors"), "{e}");
}
