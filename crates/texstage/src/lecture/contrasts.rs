//! The lecture's contrasts, one sheet each (`texstage sheet`): which two
//! shipped scenes stand side by side, at which animation frame, what the
//! sheet's notes say, and which measurement joins the difference panel.

/// One side of a contrast.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Side {
    /// The scene's file stem in scenes/.
    pub scene: &'static str,
    /// The figure's title.
    pub label: &'static str,
    /// The animation frame drawn.
    pub frame: u32,
}

/// What a contrast measures besides the two pictures' difference.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Measure {
    /// Nothing more.
    Nothing,
    /// Heat maps of the light vector's per-pixel length on the first
    /// side's geometry, in the diffuse colour and from the cube map
    /// ([`super::numbers::light_vector_error`]).
    LightLength,
    /// The two sides' CPU reference frames against each other
    /// ([`super::numbers::image_difference`]), printed in the notes.
    ReferenceDifference,
}

/// One of the lecture's contrasts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contrast {
    /// The sheet's file stem (docs/sheets/NAME.png).
    pub name: &'static str,
    /// The sheet's title.
    pub title: &'static str,
    /// The two sides, the first the one the difference is measured against.
    pub sides: [Side; 2],
    /// What the sheet says under the pictures.
    pub notes: &'static [&'static str],
    /// The extra measurement.
    pub measure: Measure,
    /// A part of both pictures also shown magnified: (x, y, width,
    /// height) as fractions of the picture, and the magnification.
    pub zoom: Option<([f32; 4], u32)>,
}

const fn side(scene: &'static str, label: &'static str) -> Side {
    Side {
        scene,
        label,
        frame: 0,
    }
}

const fn at_frame(scene: &'static str, label: &'static str, frame: u32) -> Side {
    Side { scene, label, frame }
}

/// Every contrast, in the lecture's order (emboss, then DOT3).
pub const CONTRASTS: [Contrast; 8] = [
    Contrast {
        name: "contrast_emboss_scale",
        title: "Emboss Scale 0.002 | 0.006 (lecture 1, its own two pictures)",
        sides: [
            side("emboss_scale_0002", "Scale 0.002"),
            side("emboss", "Scale 0.006"),
        ],
        notes: &[
            "The larger Scale shifts the second height lookup three times as far towards the light. In \
             the full pictures the two look alike; magnified, the 0.002 bricks have thin dark lines on \
             their lower and left edges, the 0.006 bricks wide dark bands there and a lighter rim along the \
             top; the brick faces keep their red. The ring at the top right corner marks the \
             point light, outside the picture.",
        ],
        measure: Measure::Nothing,
        zoom: Some(([0.375, 0.5, 0.25, 0.25], 4)),
    },
    Contrast {
        name: "contrast_emboss_add",
        title: "Emboss ADD in two passes | ADDSIGNED in one (the bump term alone)",
        sides: [
            side("emboss_bump_add", "ADD, two passes"),
            side("emboss_bump_addsigned", "ADDSIGNED, one pass"),
        ],
        notes: &[
            "Pass 1 writes H0/2, pass 2 adds (1 - H1)/2 with ONE/ONE blending; the one-pass ADDSIGNED of \
             H0/2 and the complement of H1/2 is the same term. The pictures look identical; the \
             difference panel shows where the half textures' rounding leaves one step.",
        ],
        measure: Measure::ReferenceDifference,
        zoom: Some(([0.375, 0.5, 0.25, 0.25], 4)),
    },
    Contrast {
        name: "contrast_light_vector",
        title: "DOT3 light vector in the diffuse colour | renormalised by a cube map (lecture 3)",
        sides: [
            side("dot3_diffuse", "in the diffuse colour"),
            side("dot3_normcube", "normalisation cube 32x32"),
        ],
        notes: &[
            "A close point light over a coarse 4x4 grid. Interpolated between vertices, the diffuse \
             colour's vector shortens, so the left picture's light pool is dimmer and blotchier than the \
             right one's; the length maps show where (black at |L| = 0.70, white at 1.00).",
        ],
        measure: Measure::LightLength,
        zoom: None,
    },
    Contrast {
        name: "contrast_rotation",
        title: "DOT3 on a turned quad: light in tangent space | left in world space (lecture 3)",
        sides: [
            side("dot3_rotated", "tangent space"),
            side("dot3_rotated_world", "world space"),
        ],
        notes: &[
            "The quad is turned 120 degrees in its plane; the arrow points towards the directional light. \
             With the light transformed into the surface's tangent space the bricks' lit edges face the \
             arrow; left in world space they face another way: the lecture's rotation problem.",
        ],
        measure: Measure::Nothing,
        zoom: None,
    },
    Contrast {
        name: "contrast_spin",
        title: "DOT3 on a spinning sphere, frame 2 (turned 60 degrees): tangent | world space (lecture 3)",
        sides: [
            at_frame("dot3_spin_tangent", "tangent space, updated", 2),
            at_frame("dot3_spin_world", "computed at rest", 2),
        ],
        notes: &[
            "At frame 0 the two are the same picture (the animations below). Turned 60 degrees about its \
             vertical axis, the sphere lit in tangent space is still bright on the side towards the light \
             (the ring on the right edge: the point light is outside the picture); with the vector computed \
             for the sphere at rest the lighting has turned away with the bricks and the front is nearly \
             dark.",
        ],
        measure: Measure::Nothing,
        zoom: None,
    },
    Contrast {
        name: "contrast_embm_water",
        title:
            "EMBM: a sky looked up with the quad's own coordinates | a view-dependent reflection (lecture 2)",
        sides: [
            side("embm", "embm: texture coordinates"),
            side("embm_water", "embm_water: reflection vector"),
        ],
        notes: &[
            "Left, the sky is mapped onto the quad like a decal and the ripples only show where they bend \
             the sun. Right, the reflection vector picks what a mirror at each point would see: sky overhead \
             near the eye, the lit skyline at the far edge, and the ripple map bends all of it; its bump \
             matrix turns 30 degrees a frame (the animation below).",
        ],
        measure: Measure::Nothing,
        zoom: None,
    },
    Contrast {
        name: "contrast_subdivision",
        title: "Emboss on a sphere: coarse | fine subdivision (lecture 1, curved surfaces)",
        sides: [
            side("emboss_sphere_coarse", "8 x 4 segments"),
            side("emboss_sphere_fine", "64 x 32 segments"),
        ],
        notes: &[
            "The emboss offset is computed per vertex and interpolated. On the coarse sphere the facets \
             show as bands where the shift changes direction, and the outline is a polygon; the fine \
             sphere's relief turns smoothly with the surface.",
        ],
        measure: Measure::Nothing,
        zoom: None,
    },
    Contrast {
        name: "contrast_bump_term",
        title: "Emboss: the bump term alone | with the surface texture (lecture 1, the resulting bump map)",
        sides: [
            side("emboss_bump_add", "bump term, 0.5 + (H0 - H1)/2"),
            side("emboss_add_passes", "a third pass: times the bricks"),
        ],
        notes: &[
            "Left: grey where the height is flat, light on the edges facing the light and dark on the far \
             ones. Right: the same two passes and a third that blends the bricks in with DESTCOLOR/SRCCOLOR \
             (2 x src x dest, MODULATE2X); mid-grey 0.5 leaves the bricks' own colour.",
        ],
        measure: Measure::Nothing,
        zoom: None,
    },
];
